//! Crack elements inserted on demand: a unit's node copies move as one until the stress
//! on an edge reaches its strength.
//!
//! Every crack element inside a unit starts *dormant*: the two node pairs it joins are
//! *tied* (one velocity, the sum of their forces over the sum of their masses), so the
//! unit is a continuum without the penalty's compliance. Nodes are tied through dormant
//! elements only, so a node copy stays tied to its neighbours until cracks cut it off
//! from them: one crack ending at an interior vertex leaves it whole (a crack tip), two
//! split it. When the stress of the two triangles on a dormant edge reaches the crack
//! law's strength ([`strength_reached`]), the element is *inserted*; once one of its node
//! pairs is cut loose it takes part with the traction the continuum had there
//! ([`inserted_point_state`]), and from then on it is an ordinary crack element.
//!
//! A block of fidelity `Auto` is tied the same way whether insertion is on or not, but
//! it is *promoted* as a whole: when any of its dormant elements reaches
//! `numerics.promote_at` of its strength, every dormant element of the block is inserted
//! at once, so all its node copies are cut loose in the same step and each element
//! takes over the traction the continuum had on its edge.
use super::arrays::CHUNK;
use super::{Arrays, State};
use crate::joint::{
    crack_edge_frame, crack_forces, inserted_point_state, strength_reached, CrackLaw,
};
use crate::model::{Fidelity, Model};

/// Evaluated every step from the start (mortar joints, or insertion off).
pub(crate) const INTRINSIC: u8 = 0;
/// Its node pairs are tied; the crack stage checks its strength.
pub(crate) const DORMANT: u8 = 1;
/// Strength reached, both node pairs still tied to each other: it carries nothing.
pub(crate) const WAITING: u8 = 2;
/// Inserted and cut loose at one end at least: evaluated like an intrinsic element.
pub(crate) const LIVE: u8 = 3;

/// The groups of tied nodes and the per-node force sums of the integration.
#[derive(Clone, Debug, Default)]
pub(crate) struct Ties {
    /// Whether any element was ever dormant (otherwise every other field is empty).
    pub on: bool,
    /// Smallest node of each node's group (itself when it is not tied).
    pub root: Vec<u32>,
    /// Next node of the group: a cycle that starts at the root, in ascending order.
    pub next: Vec<u32>,
    /// `1 / Σ m` over each node's group (1/kg).
    pub inv_mass: Vec<f64>,
    /// Total, crack-element and contact force on every node in this step (N); empty with
    /// selective mass, whose gather the groups read instead.
    pub f: Vec<[f64; 2]>,
    pub f_joint: Vec<[f64; 2]>,
    pub f_contact: Vec<[f64; 2]>,
    /// Force on each tied group (N), at its root: [`Self::sum_groups`] of this step.
    pub group_f: Vec<[f64; 2]>,
    /// Fraction of the strength at which each dormant element is inserted (`insert_at`)
    /// or promotes its block (`promote_at`).
    pub at: Vec<f64>,
    /// The dormant elements of each auto block: `auto_joints[auto_start[b]..auto_start[b + 1]]`.
    auto_start: Vec<u32>,
    auto_joints: Vec<u32>,
    /// The auto blocks promoted so far, in order, and how many auto blocks there are.
    pub promotions: Vec<Promotion>,
    auto_blocks: usize,
    /// Whether any element has left the dormant state (inserted, promoted, or made
    /// intrinsic at a support).
    pub woke: bool,
    scratch: Vec<u32>,
    queue: Vec<u32>,
}

/// An auto block promoted to fracturable.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Promotion {
    /// Block index and name.
    pub block: u32,
    pub name: String,
    /// Step and analysis time (s) of the promotion.
    pub step: u64,
    pub time_s: f64,
    /// The crack element that reached `promote_at` and what it reached: `"tension"`
    /// (`σ/ft`) or `"shear"` (`(|τ| − μ (−σ)⁺)/fs`).
    pub element: u32,
    pub mode: String,
    pub ratio: f64,
}

impl Ties {
    /// Ties every unit's node copies when `m.numerics.insert_unit_cracks` is on, and
    /// those of every auto block. Crack elements between blocks, and those at a node that
    /// a phase prescribes or that belongs to a rigid body, stay intrinsic. Sets
    /// `st.joint_status`.
    pub fn new(m: &Model, a: &Arrays, st: &mut State) -> Self {
        if !m.has_dormant_cracks() {
            return Self::default();
        }
        let nn = m.nodes.len();
        let excluded = a.prescribed_or_rigid(m);
        let auto = |j: usize| {
            m.bodies[m.tri_body[m.joints[j].tris[0] as usize] as usize].fidelity == Fidelity::Auto
        };
        let mut at = vec![m.numerics.insert_at; m.joints.len()];
        let mut of_block = vec![];
        for (j, e) in m.joints.iter().enumerate() {
            let eligible = m.numerics.insert_unit_cracks || auto(j);
            if eligible
                && !m.joint_between_blocks(j)
                && !e.nodes.iter().any(|&n| excluded[n as usize])
            {
                st.joint_status[j] = DORMANT;
                st.joint_intact[j] = false;
                if auto(j) {
                    at[j] = m.numerics.promote_at;
                    of_block.push((m.tri_body[e.tris[0] as usize], j as u32));
                }
            }
        }
        let (auto_start, auto_joints) = super::arrays::csr(m.bodies.len(), of_block.into_iter());
        // with selective mass the groups read its gather (`sum_groups`), not one of their own
        let own = if m.numerics.selective_mass > 0.0 {
            0
        } else {
            nn
        };
        let own_gather = || vec![[0.0; 2]; own];
        let mut t = Ties {
            on: st.joint_status.contains(&DORMANT),
            root: (0..nn as u32).collect(),
            next: (0..nn as u32).collect(),
            inv_mass: a.inv_mass.clone(),
            f: own_gather(),
            f_joint: own_gather(),
            f_contact: own_gather(),
            group_f: vec![[0.0; 2]; nn],
            at,
            auto_blocks: auto_start.windows(2).filter(|w| w[1] > w[0]).count(),
            auto_start,
            auto_joints,
            ..Default::default()
        };
        if !t.on {
            return Self::default();
        }
        let seeds: Vec<u32> = (0..nn as u32).collect();
        t.regroup(m, a, &st.joint_status, &seeds);
        t
    }

    /// Whether node `i` moves with others.
    #[inline(always)]
    pub fn is_tied(&self, i: usize) -> bool {
        self.next[i] as usize != i
    }

    /// Sum of the node forces `f` over node `i`'s group, from its root along the cycle
    /// (the same order for every member, so all of them get the same velocity bit for
    /// bit).
    #[inline(always)]
    pub fn group_force(&self, f: &[[f64; 2]], i: usize) -> [f64; 2] {
        let r = self.root[i];
        let mut s = f[r as usize];
        let mut n = self.next[r as usize];
        while n != r {
            s[0] += f[n as usize][0];
            s[1] += f[n as usize][1];
            n = self.next[n as usize];
        }
        s
    }

    /// Sums the node forces of every tied group once, into [`Self::group_f`] at its root
    /// (the order of [`Self::group_force`]): those of the selective mass's gather when it
    /// ran (`f`), else this one's own; chunks of roots on the team.
    pub fn sum_groups(&mut self, f: Option<&[[f64; 2]]>) {
        let mut out = std::mem::take(&mut self.group_f);
        let this = &*self;
        let f = f.unwrap_or(&this.f);
        super::team::for_each_chunk((super::team::Chunks::new(&mut out, CHUNK),), |c, (g,)| {
            for (k, gk) in g.iter_mut().enumerate() {
                let i = c * CHUNK + k;
                if this.root[i] as usize == i && this.next[i] as usize != i {
                    *gk = this.group_force(f, i);
                }
            }
        });
        self.group_f = out;
    }

    /// Every node that shares a group with one of `seeds`, ascending, into `out`.
    fn groups_of(&self, seeds: &[u32], out: &mut Vec<u32>) {
        out.clear();
        for &s in seeds {
            let mut n = s;
            loop {
                out.push(n);
                n = self.next[n as usize];
                if n == s {
                    break;
                }
            }
        }
        out.sort_unstable();
        out.dedup();
    }

    /// Rebuilds the groups of the nodes that share a group with one of `seeds`: the
    /// connected components of the links that dormant crack elements make between the
    /// node pairs they join (nodes 0–3 and 1–2).
    fn regroup(&mut self, m: &Model, a: &Arrays, status: &[u8], seeds: &[u32]) {
        let mut members = std::mem::take(&mut self.scratch);
        self.groups_of(seeds, &mut members);
        // every member starts alone; a component takes the smallest node as its root
        for &n in &members {
            self.root[n as usize] = u32::MAX;
        }
        let mut queue = std::mem::take(&mut self.queue);
        for &start in &members {
            if self.root[start as usize] != u32::MAX {
                continue;
            }
            queue.clear();
            queue.push(start);
            self.root[start as usize] = start;
            let mut k = 0;
            while k < queue.len() {
                let n = queue[k] as usize;
                k += 1;
                let slots = a.joint_slot_start[n] as usize..a.joint_slot_start[n + 1] as usize;
                for &s in &a.joint_slots[slots] {
                    let (j, local) = (s as usize / 4, s as usize % 4);
                    if status[j] != DORMANT {
                        continue;
                    }
                    let partner = m.joints[j].nodes[3 - local];
                    if self.root[partner as usize] == u32::MAX {
                        self.root[partner as usize] = start;
                        queue.push(partner);
                    }
                }
            }
            // members were visited in ascending order, so `start` is the smallest
            queue.sort_unstable();
            let mass: f64 = queue.iter().map(|&n| a.mass[n as usize]).sum();
            for (k, &n) in queue.iter().enumerate() {
                self.next[n as usize] = queue[(k + 1) % queue.len()];
                self.inv_mass[n as usize] = 1.0 / mass;
            }
        }
        self.scratch = members;
        self.queue = queue;
    }

    /// Inserts the elements the crack stage asked for (in element order), regroups their
    /// nodes, and brings every element at those nodes that is now cut loose to life with
    /// the stress its triangles carry. Between steps, serial.
    pub fn insert_requested(&mut self, m: &Model, a: &Arrays, st: &mut State) {
        if !st.joint_request.contains(&true) {
            return;
        }
        self.woke = true;
        let mut seeds = vec![];
        for j in 0..st.joint_request.len() {
            if !(std::mem::take(&mut st.joint_request[j]) && st.joint_status[j] == DORMANT) {
                continue;
            }
            let b = m.tri_body[m.joints[j].tris[0] as usize];
            let whole = &self.auto_joints
                [self.auto_start[b as usize] as usize..self.auto_start[b as usize + 1] as usize];
            if m.bodies[b as usize].fidelity == Fidelity::Auto && !whole.is_empty() {
                self.promotions.push(promotion(m, a, st, b, j));
                for &k in whole {
                    if st.joint_status[k as usize] == DORMANT {
                        st.joint_status[k as usize] = WAITING;
                        let n = m.joints[k as usize].nodes;
                        seeds.extend([n[0], n[1]]);
                    }
                }
            } else {
                st.joint_status[j] = WAITING;
                let n = m.joints[j].nodes;
                seeds.extend([n[0], n[1]]);
            }
        }
        self.wake(m, a, st, &seeds);
    }

    /// Auto blocks promoted so far, and auto blocks in all.
    pub fn promoted(&self) -> (usize, usize) {
        (self.promotions.len(), self.auto_blocks)
    }

    /// Makes the dormant elements at node `n` intrinsic (a support now holds it, so it
    /// must move on its own) and regroups it.
    pub fn release_node(&mut self, m: &Model, a: &Arrays, st: &mut State, n: u32) {
        if !self.on || !self.is_tied(n as usize) {
            return;
        }
        let slots =
            a.joint_slot_start[n as usize] as usize..a.joint_slot_start[n as usize + 1] as usize;
        for &s in &a.joint_slots[slots] {
            let j = s as usize / 4;
            if st.joint_status[j] == DORMANT {
                // at rest relative to each other: the intrinsic law starts at zero opening
                st.joint_status[j] = INTRINSIC;
                st.joint_intact[j] = true;
                self.woke = true;
            }
        }
        self.wake(m, a, st, &[n]);
    }

    /// Regroups the groups of `seeds`, then gives every waiting element at their nodes
    /// whose node pairs were cut apart the traction of the continuum there.
    fn wake(&mut self, m: &Model, a: &Arrays, st: &mut State, seeds: &[u32]) {
        // the members before regrouping: every node whose group may change
        let mut touched = vec![];
        self.groups_of(seeds, &mut touched);
        self.regroup(m, a, &st.joint_status, seeds);
        let mut waking = vec![];
        for &n in &touched {
            let slots = a.joint_slot_start[n as usize] as usize
                ..a.joint_slot_start[n as usize + 1] as usize;
            for &s in &a.joint_slots[slots] {
                let j = s as usize / 4;
                if st.joint_status[j] != WAITING {
                    continue;
                }
                let e = m.joints[j].nodes;
                let r = |k: usize| self.root[e[k] as usize];
                if r(0) != r(3) || r(1) != r(2) {
                    waking.push(j);
                }
            }
        }
        waking.sort_unstable();
        waking.dedup();
        for j in waking {
            let e = &m.joints[j];
            let [ta, tb] = e.tris.map(|t| st.tri_sigma[t as usize]);
            let sig = std::array::from_fn::<f64, 3, _>(|k| 0.5 * (ta[k] + tb[k]));
            let x = e.nodes.map(|n| st.x[n as usize]);
            let (u, nrm) = crack_edge_frame(x);
            let (sn, tau) = edge_traction(sig, u, nrm);
            let (law, pt) = (&a.crack_laws[e.solid as usize], &a.joint_points[j]);
            let point = inserted_point_state(sn, tau, law, pt);
            // its forces of this step, so that the nodes just cut loose feel them at once
            let o = crack_forces(x, [point; 3], e.length, pt, a.joint_thick[j], law);
            st.joint_f[j] = o.forces;
            st.joint_state[j] = o.state;
            st.joint_status[j] = LIVE;
            st.joint_intact[j] = false;
        }
    }
}

/// The promotion of auto block `b` by its dormant element `j`: what `j` reached, from the
/// mean stress of its two triangles on its edge.
fn promotion(m: &Model, a: &Arrays, st: &State, b: u32, j: usize) -> Promotion {
    let e = &m.joints[j];
    let [ta, tb] = e.tris.map(|t| st.tri_sigma[t as usize]);
    let sig = std::array::from_fn::<f64, 3, _>(|k| 0.5 * (ta[k] + tb[k]));
    let (u, n) = crack_edge_frame(e.nodes.map(|n| st.x[n as usize]));
    let (sn, tau) = edge_traction(sig, u, n);
    let law = &a.crack_laws[e.solid as usize];
    let tension = sn / law.ft;
    let shear = (tau.abs() - law.mu * (-sn).max(0.0)) / law.fs;
    let (mode, ratio) = if tension >= shear {
        ("tension", tension)
    } else {
        ("shear", shear)
    };
    Promotion {
        block: b,
        name: m.bodies[b as usize].name.clone(),
        step: st.step,
        time_s: st.time,
        element: j as u32,
        mode: mode.into(),
        ratio,
    }
}

/// Normal and shear stress `(n·σ n, ê·σ n)` on an edge of tangent `ê` and normal `n`
/// from a global stress `σ = [σxx, σyy, σxy]` (Pa).
#[inline(always)]
pub(crate) fn edge_traction(s: [f64; 3], u: [f64; 2], n: [f64; 2]) -> (f64, f64) {
    let t = [s[0] * n[0] + s[2] * n[1], s[2] * n[0] + s[1] * n[1]];
    (t[0] * n[0] + t[1] * n[1], t[0] * u[0] + t[1] * u[1])
}

/// Whether the mean of the stresses `sa`, `sb` can reach the fraction `at` of the
/// strength of `law` on any plane: no plane carries a normal or shear stress above the
/// largest principal magnitude `|c| + r ≤ |c| + |d| + |σxy|` (`c`, `d` the half sum and
/// half difference of σxx and σyy), and reaching it needs `σ ≥ at ft` or `|τ| ≥ at fs`.
/// A cheap test that spares most dormant elements the edge frame; it never says no where
/// [`dormant_strength_reached`] would say yes.
#[inline(always)]
pub(crate) fn may_reach_strength(sa: [f64; 3], sb: [f64; 3], law: &CrackLaw, at: f64) -> bool {
    let (sx, sy, sxy) = (
        0.5 * (sa[0] + sb[0]),
        0.5 * (sa[1] + sb[1]),
        0.5 * (sa[2] + sb[2]),
    );
    let bound = (0.5 * (sx + sy)).abs() + (0.5 * (sx - sy)).abs() + sxy.abs();
    bound >= at * law.ft.min(law.fs)
}

/// Whether a dormant element on the edge `x` between triangles of stresses `sa`, `sb`
/// has reached the fraction `at` of the strength of `law`: `σ ≥ at ft` or
/// `|τ| ≥ at fs + μ (−σ)⁺` (the cohesion and tensile strength scaled, the friction not).
#[inline(always)]
pub(crate) fn dormant_strength_reached(
    x: [[f64; 2]; 4],
    sa: [f64; 3],
    sb: [f64; 3],
    law: &CrackLaw,
    at: f64,
) -> bool {
    let sig = [
        0.5 * (sa[0] + sb[0]),
        0.5 * (sa[1] + sb[1]),
        0.5 * (sa[2] + sb[2]),
    ];
    let (u, n) = crack_edge_frame(x);
    let (sn, tau) = edge_traction(sig, u, n);
    strength_reached(sn, tau, law, at)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::Orthotropic;
    use crate::geometry::{Mesher, Polygon};
    use crate::model::builder::{BlockSpec, PhaseSpec};
    use crate::model::{Fidelity, ModelBuilder, Solid};
    use crate::sim::Simulation;
    use std::sync::Arc;

    /// A fracturable 0.1 × 0.1 m unit on a 2 × 2 grid, its crack elements dormant.
    fn unit() -> Simulation {
        let mut b = ModelBuilder::new();
        b.solid(Solid {
            name: "u".into(),
            density: 2000.0,
            elastic: Orthotropic::isotropic(1e9, 0.2),
            crack: CrackLaw::new(1e6, 1e6, 50.0, 50.0, 0.5),
            friction: 0.5,
            damping_ratio: 0.0,
            compression: None,
        });
        b.block(BlockSpec {
            name: "unit".into(),
            tag: String::new(),
            outline: Polygon::rectangle(0.0, 0.0, 0.1, 0.1),
            solid: "u".into(),
            fidelity: Fidelity::Fracturable,
            mesher: Mesher::Grid { nx: 2, ny: 2 },
            thickness: 0.1,
            group: None,
            axes: 0.0,
            crack_lines: None,
        });
        b.phase(PhaseSpec::new("rest", 1e-3));
        b.numerics.insert_unit_cracks = true;
        Simulation::new(Arc::new(b.build().unwrap())).unwrap()
    }

    /// Distinct groups of the node copies at `p`.
    fn groups_at(s: &Simulation, p: [f64; 2]) -> usize {
        let mut roots: Vec<u32> = (0..s.model.nodes.len())
            .filter(|&i| s.model.nodes[i] == p)
            .map(|i| s.ties.root[i])
            .collect();
        roots.sort_unstable();
        roots.dedup();
        roots.len()
    }

    /// The crack elements on the segment `a`–`b` of the mesh.
    fn joints_on(s: &Simulation, a: [f64; 2], b: [f64; 2]) -> Vec<usize> {
        (0..s.model.joints.len())
            .filter(|&j| {
                let n = s.model.joints[j].nodes;
                let (p, q) = (s.model.nodes[n[0] as usize], s.model.nodes[n[1] as usize]);
                (p == a && q == b) || (p == b && q == a)
            })
            .collect()
    }

    fn insert(s: &mut Simulation, joints: &[usize]) {
        for &j in joints {
            s.state.joint_request[j] = true;
        }
        s.ties.insert_requested(&s.model, &s.arrays, &mut s.state);
    }

    /// Every vertex starts as one group; a crack from the edge to the centre cuts the edge
    /// vertex in two and leaves the centre whole (a crack tip, its element still waiting);
    /// continued across, it cuts the centre too, and both elements take part.
    #[test]
    fn a_crack_tip_leaves_a_vertex_whole_and_a_through_crack_cuts_it() {
        let mut s = unit();
        let (left, centre, right) = ([0.0, 0.05], [0.05, 0.05], [0.1, 0.05]);
        assert_eq!(groups_at(&s, left), 1);
        assert_eq!(groups_at(&s, centre), 1);
        assert!(s.state.joint_status.iter().all(|&st| st == DORMANT));
        let first = joints_on(&s, left, centre);
        assert_eq!(first.len(), 1);
        insert(&mut s, &first);
        assert_eq!(groups_at(&s, left), 2, "the edge vertex is cut");
        assert_eq!(groups_at(&s, centre), 1, "the crack tip stays whole");
        assert_eq!(
            s.state.joint_status[first[0]], LIVE,
            "cut loose at its edge end"
        );
        let second = joints_on(&s, centre, right);
        insert(&mut s, &second);
        assert_eq!(groups_at(&s, centre), 2);
        assert_eq!(groups_at(&s, right), 2);
        assert_eq!(s.state.joint_status[second[0]], LIVE);
        let inserted = s
            .state
            .joint_status
            .iter()
            .filter(|&&st| st != DORMANT)
            .count();
        assert_eq!(inserted, 2);
        // a group's copies all carry its mass: 1/Σm is the same for every member
        let m: f64 = s.arrays.mass.iter().sum();
        let total: f64 = (0..s.model.nodes.len())
            .filter(|&i| s.ties.root[i] as usize == i)
            .map(|i| 1.0 / s.ties.inv_mass[i])
            .sum();
        assert!((total / m - 1.0).abs() < 1e-12, "{total} vs {m}");
    }

    /// The cheap bound never rules out a stress that reaches the strength (or a fraction
    /// `at` of it) on the edge (random stresses and edge directions), and does rule out
    /// small ones.
    #[test]
    fn may_reach_strength_is_a_bound() {
        let law = CrackLaw::new(1e6, 1.5e6, 50.0, 50.0, 0.8);
        let mut r = crate::testing::uniform01(7);
        let mut ruled_out = 0;
        for k in 0..20_000 {
            let at = [1.0, 0.5, 0.1][k % 3];
            let mut s = || [4e6 * (r() - 0.5), 4e6 * (r() - 0.5), 2e6 * (r() - 0.5)];
            let (sa, sb) = (s(), s());
            let a = std::f64::consts::TAU * r();
            let (c, sn) = (a.cos(), a.sin());
            let x = [[0.0, 0.0], [c, sn], [c, sn], [0.0, 0.0]];
            if dormant_strength_reached(x, sa, sb, &law, at) {
                assert!(
                    may_reach_strength(sa, sb, &law, at),
                    "{sa:?} {sb:?} at {a}, {at}"
                );
            }
            ruled_out += usize::from(!may_reach_strength(sa, sb, &law, 1.0));
        }
        assert!(ruled_out > 1000, "the bound ruled out only {ruled_out}");
        let small = [0.3e6, -0.4e6, 0.2e6];
        assert!(!may_reach_strength(small, small, &law, 1.0));
        // at half the strength the same stress may reach it (its bound is 0.6e6 Pa)
        assert!(may_reach_strength(small, small, &law, 0.5));
    }

    /// The traction on an edge from a global stress: a pure shear σxy on a horizontal
    /// edge (normal −y, tangent +x) is a shear −σxy and no normal stress.
    #[test]
    fn edge_traction_resolves_the_stress() {
        let (sn, tau) = edge_traction([0.0, 0.0, 2.0], [1.0, 0.0], [0.0, -1.0]);
        assert_eq!((sn, tau), (0.0, -2.0));
        let (sn, _) = edge_traction([3.0, -1.0, 0.0], [0.0, 1.0], [1.0, 0.0]);
        assert_eq!(sn, 3.0);
    }
}
