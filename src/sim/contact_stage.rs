//! Contact detection: the broad phase, when a crack opened or the buffer is used up.
use super::state::Simulation;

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
}
