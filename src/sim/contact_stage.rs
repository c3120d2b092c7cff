//! Contact stages: broad phase when the buffer is used up, then pair forces.
use super::state::Simulation;
use crate::contact::pair_forces;
use rayon::prelude::*;

/// Smallest number of contact pairs handed to one parallel task: a pair costs about ten
/// times a triangle (≈ 100 ns), so J4D's few hundred pairs still split over two threads.
const MIN_PAIRS: usize = 64;

impl Simulation {
    /// Stage 0: re-detects contact pairs when a crack opened or nodes may have
    /// travelled further than the buffer since the last detection.
    pub(crate) fn update_contacts(&mut self) {
        if !(self.contacts.dirty || self.contacts.drift > self.contacts.buffer) {
            return;
        }
        let mut grid = std::mem::take(&mut self.grid);
        let mut new_pairs = std::mem::take(&mut self.contacts.new_pairs);
        {
            let this = &*self;
            let (x, tris, tri_body) = (&this.x, &this.model.tris, &this.model.tri_body);
            let (joined, opened, broken) = (
                &this.contacts.joined,
                &this.contacts.opened,
                &this.joint_broken,
            );
            let bodies = &this.model.bodies;
            let tri_box = |t: u32| {
                let n = tris[t as usize];
                let (a, b, d) = (x[n[0] as usize], x[n[1] as usize], x[n[2] as usize]);
                [
                    a[0].min(b[0]).min(d[0]),
                    a[1].min(b[1]).min(d[1]),
                    a[0].max(b[0]).max(d[0]),
                    a[1].max(b[1]).max(d[1]),
                ]
            };
            // Pairs joined by an intact crack element interact through it, not by contact.
            // Within one fracturable block, pairs interact across a broken element, or when
            // both sit next to opened faces; elastic blocks never touch themselves.
            let accept = |a: u32, b: u32| {
                let lo = joined.partition_point(|j| (j.0, j.1) < (a, b));
                let mut k = lo;
                while k < joined.len() && (joined[k].0, joined[k].1) == (a, b) {
                    if !broken[joined[k].2 as usize] {
                        return false;
                    }
                    k += 1;
                }
                let body = tri_body[a as usize];
                if body != tri_body[b as usize] {
                    return true;
                }
                bodies[body as usize].fidelity == crate::model::Fidelity::Fracturable
                    && (k > lo || opened[a as usize] && opened[b as usize])
            };
            grid.detect(
                &this.contacts.list,
                tri_box,
                this.contacts.buffer,
                accept,
                &mut new_pairs,
            );
        }
        self.grid = grid;
        let tris = &self.model.tris;
        let c = &mut self.contacts;
        c.dirty = false;
        c.drift = 0.0;
        c.detections += 1;
        // carry friction history over to pairs that persist (both lists sorted)
        let c = &mut self.contacts;
        c.new_slip.clear();
        let mut k = 0;
        for p in &new_pairs {
            while k < c.pairs.len() && c.pairs[k] < *p {
                k += 1;
            }
            c.new_slip.push(if k < c.pairs.len() && c.pairs[k] == *p {
                c.slip[k]
            } else {
                0.0
            });
        }
        std::mem::swap(&mut c.pairs, &mut new_pairs);
        std::mem::swap(&mut c.slip, &mut c.new_slip);
        c.new_pairs = new_pairs;
        c.forces.resize(c.pairs.len(), [0.0; 12]);
        c.friction.resize(c.pairs.len(), 0.0);
        c.normal.resize(c.pairs.len(), 0.0);
        // node → pair-slot map
        let nn = self.x.len();
        c.slot_start.clear();
        c.slot_start.resize(nn + 1, 0);
        for p in &c.pairs {
            for t in p {
                for n in tris[*t as usize] {
                    c.slot_start[n as usize + 1] += 1;
                }
            }
        }
        for i in 0..nn {
            c.slot_start[i + 1] += c.slot_start[i];
        }
        c.slots.clear();
        c.slots.resize(c.slot_start[nn] as usize, 0);
        c.fill.clear();
        c.fill.extend_from_slice(&c.slot_start[..nn]);
        for (pi, p) in c.pairs.iter().enumerate() {
            for (side, t) in p.iter().enumerate() {
                for (k, n) in tris[*t as usize].iter().enumerate() {
                    c.slots[c.fill[*n as usize] as usize] = (6 * pi + 3 * side + k) as u32;
                    c.fill[*n as usize] += 1;
                }
            }
        }
    }

    /// Stage 3: potential contact forces with friction for every pair.
    pub(crate) fn contact_forces(&mut self) {
        let (x, v, tris, dt) = (&self.x, &self.v, &self.model.tris, self.dt);
        let (solid, thick, tmass) = (&self.tri_solid, &self.tri_thick, &self.tri_mass);
        let ns = self.laws.len();
        let c = &mut self.contacts;
        let (pairs, laws, free) = (&c.pairs, &c.laws, &c.free_edges);
        c.forces
            .par_iter_mut()
            .zip(c.slip.par_iter_mut())
            .zip(c.friction.par_iter_mut().zip(c.normal.par_iter_mut()))
            .enumerate()
            .with_min_len(MIN_PAIRS)
            .for_each(|(i, ((f, slip), (fw, fnorm)))| {
                let [a, b] = pairs[i];
                let (ta, tb) = (tris[a as usize], tris[b as usize]);
                let get = |arr: &Vec<[f64; 2]>, t: [u32; 3]| {
                    [arr[t[0] as usize], arr[t[1] as usize], arr[t[2] as usize]]
                };
                let law = &laws[solid[a as usize] as usize * ns + solid[b as usize] as usize];
                let o = pair_forces(
                    get(x, ta),
                    get(x, tb),
                    [free[a as usize], free[b as usize]],
                    get(v, ta),
                    get(v, tb),
                    [tmass[a as usize], tmass[b as usize]],
                    thick[a as usize].min(thick[b as usize]),
                    law,
                    *slip,
                    dt,
                );
                *f = o.forces;
                *slip = o.slip;
                *fw = o.friction_work;
                *fnorm = o.normal;
            });
    }
}
