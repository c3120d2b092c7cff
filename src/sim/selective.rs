//! Selective mass scaling: more inertia for the relative motion of the node copies that
//! crack elements join, none for their motion together.
//!
//! The node copies that crack elements join (at a vertex inside a unit, and across a
//! mortar joint) are held together by the elements' stiff penalty, and the vibration of
//! one copy against the others sets the critical time step. Within every *group*, the
//! nodes linked through unbroken crack elements, the mass matrix becomes
//!
//! ```text
//! M = (1 + β) D − β m mᵀ / m_g,      D = diag(m_i),  m_g = Σ m_i
//! ```
//! so `M 1 = m`: the group's momentum, its motion as one body and the pull of gravity are
//! those of the lumped masses, while a motion of the copies against each other carries
//! `(1 + β)` times its mass. The inverse is closed-form (Sherman–Morrison):
//!
//! ```text
//! a_i = (f_i / m_i + β F_g / m_g) / (1 + β),     F_g = Σ f_i
//! ½ vᵀ M v = ½ Σ m_i |v_i|² + ½ β Σ m_i (|v_i|² − |v̄_g|²),   v̄_g = Σ m_i v_i / m_g
//! ```
//! a blend of each node's own acceleration and its group's as one body (β = 0 is the
//! lumped mass, β → ∞ ties the group). Mass damping acts as `α M v`, so the central
//! difference keeps its closed form. A group splits when an element between its members
//! breaks; nodes of rigid bodies are never grouped.
//!
//! A group may hold nodes whose motion a phase prescribes (a mortar joint on a held beam).
//! Per direction, their generalised accelerations `ã_p = (v'_p − c_v v_p)/c_f` are given,
//! and the free members solve `M_ff ã_f = f_f − M_fp ã_p`, again closed-form:
//!
//! ```text
//! ã_i = (f_i/m_i + β q/m_g + β B/(m_g + β m_P)) / (1 + β),
//! q = Σ_P m_p ã_p,   B = Σ_F f_i + β m_F q/m_g,   m_P + m_F = m_g
//! ```
//! (`m_P = 0` gives the formula above), and a prescribed member's reaction gains the
//! coupling `β m_p (ã_p − ā_g)`, `ā_g = Σ m ã / m_g`, so that the energy balance holds.
use super::arrays::{prescribed_in_a_phase, CHUNK};
use super::Arrays;
use crate::model::Model;

/// The directions a phase prescribes in this step and their velocities
/// `target × factor` (m/s).
#[derive(Clone, Copy)]
pub(crate) struct Prescribed<'a> {
    pub on: &'a [[bool; 2]],
    pub target: &'a [[f64; 2]],
    pub factor: f64,
}

/// What the group sums read: every node's force (N), velocity before the step (m/s) and
/// mass (kg), and the prescribed directions.
pub(crate) type GroupInputs<'a> = (&'a [[f64; 2]], &'a [[f64; 2]], &'a [f64], Prescribed<'a>);

/// Marks a node that belongs to no group in [`SelectiveMass::group_of`].
pub(crate) const ALONE: u32 = u32::MAX;

/// The groups and the per-group sums that the integration reads.
#[derive(Clone, Debug, Default)]
pub(crate) struct SelectiveMass {
    /// Whether β > 0 (otherwise every other field is empty).
    pub on: bool,
    /// β: the extra inertia of relative motion, over the lumped mass.
    pub beta: f64,
    /// `1 / (1 + β)`.
    pub blend: f64,
    /// Group of each node, or [`ALONE`].
    pub group_of: Vec<u32>,
    /// Members of group `g`: `members[start[g]..start[g + 1]]`, ascending.
    pub start: Vec<u32>,
    pub members: Vec<u32>,
    /// `1 / m_g` per group (1/kg).
    pub inv_group_mass: Vec<f64>,
    /// Whether a group holds a node that some phase prescribes.
    pub constrained: Vec<bool>,
    /// The groups whose smallest node lies in node chunk `c` are
    /// `chunk_groups[c]..chunk_groups[c + 1]`: a stage over groups cuts its tasks where
    /// the node stages cut theirs, so each thread sums the groups of its own nodes.
    pub chunk_groups: Vec<u32>,
    /// Whether a node may join a group at all, and whether some phase prescribes it.
    eligible: Vec<bool>,
    anchored: Vec<bool>,
    /// Scratch of [`Self::regroup`]: union-find parents (then roots), group sizes, fill
    /// positions.
    parent: Vec<u32>,
    size: Vec<u32>,
    fill: Vec<u32>,
    /// Per group in this step: the shift `s` of its members' accelerations,
    /// `ã_i = (f_i/m_i + s)/(1 + β)` (`s = β F_g/m_g` without prescribed members; m/s²),
    /// the mass-weighted acceleration `ā_g` (m/s²; with prescribed members only), and the
    /// mass-weighted velocity before and after the step (m/s).
    pub shift: Vec<[f64; 2]>,
    pub mean_acceleration: Vec<[f64; 2]>,
    pub velocity_before: Vec<[f64; 2]>,
    pub velocity_after: Vec<[f64; 2]>,
    /// Relative kinetic energy the groups lost when they last split, not yet booked (J).
    pub split_loss: f64,
    /// Total, crack-element and contact force on every node in this step (N).
    pub f: Vec<[f64; 2]>,
    pub f_joint: Vec<[f64; 2]>,
    pub f_contact: Vec<[f64; 2]>,
}

impl SelectiveMass {
    /// Groups the nodes that crack elements join when `m.numerics.selective_mass` is
    /// positive.
    pub fn new(m: &Model, a: &Arrays, broken: &[bool]) -> Self {
        let beta = m.numerics.selective_mass;
        if beta <= 0.0 {
            return Self::default();
        }
        let nn = m.nodes.len();
        let eligible = a.rigid_nodes(m).iter().map(|&x| !x).collect();
        let mut s = Self {
            on: true,
            beta,
            blend: 1.0 / (1.0 + beta),
            eligible,
            anchored: prescribed_in_a_phase(m),
            f: vec![[0.0; 2]; nn],
            f_joint: vec![[0.0; 2]; nn],
            f_contact: vec![[0.0; 2]; nn],
            ..Default::default()
        };
        s.regroup(m, &a.mass, broken, &vec![[0.0; 2]; nn]);
        s
    }

    /// Sets β for the following steps (the groups stay).
    pub fn set_beta(&mut self, beta: f64) {
        (self.beta, self.blend) = (beta, 1.0 / (1.0 + beta));
    }

    /// Lets node `n`, prescribed from now on, constrain its group (nodes that no phase of
    /// the model prescribes are not marked at the start).
    pub fn anchor(&mut self, n: u32) {
        if !self.on {
            return;
        }
        self.anchored[n as usize] = true;
        if let Some(c) = self.constrained.get_mut(self.group_of[n as usize] as usize) {
            *c = true;
        }
    }

    /// `½ β Σ_g (Σ m |v|² − m_g |v̄_g|²)`: the kinetic energy of the relative motion
    /// within the groups beyond the lumped mass's (J), summed group by group.
    pub fn relative_kinetic(&self, v: &[[f64; 2]], mass: &[f64]) -> f64 {
        let groups = 0..self.inv_group_mass.len();
        0.5 * self.beta * groups.map(|g| self.relative_norm2(g, v, mass)).sum::<f64>()
    }

    /// Rebuilds every group: the connected components of the links that unbroken crack
    /// elements make between the node pairs they join (nodes 0–3 and 1–2), numbered by
    /// their smallest node. The relative kinetic energy at velocities `v` that the split
    /// takes away (the subgroups' is never more) goes to [`Self::split_loss`].
    pub fn regroup(&mut self, m: &Model, mass: &[f64], broken: &[bool], v: &[[f64; 2]]) {
        let before = self.relative_kinetic(v, mass);
        // the scratch buffers and the groups' own vectors keep their capacity: a step in
        // which an element breaks rebuilds the groups without allocating
        let nn = m.nodes.len();
        let mut parent = std::mem::take(&mut self.parent);
        parent.clear();
        parent.extend(0..nn as u32);
        fn find(p: &mut [u32], mut i: u32) -> u32 {
            while p[i as usize] != i {
                p[i as usize] = p[p[i as usize] as usize];
                i = p[i as usize];
            }
            i
        }
        for (j, e) in m.joints.iter().enumerate() {
            if broken[j] {
                continue;
            }
            for (a, b) in [(e.nodes[0], e.nodes[3]), (e.nodes[1], e.nodes[2])] {
                if self.eligible[a as usize] && self.eligible[b as usize] {
                    let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
                    if ra != rb {
                        parent[ra.max(rb) as usize] = ra.min(rb);
                    }
                }
            }
        }
        // from here on `parent` holds each node's root
        for i in 0..nn {
            parent[i] = find(&mut parent, i as u32);
        }
        let mut size = std::mem::take(&mut self.size);
        size.clear();
        size.resize(nn, 0);
        for &r in &parent {
            size[r as usize] += 1;
        }
        // groups in the order of their smallest node, members ascending
        self.group_of.clear();
        self.group_of.resize(nn, ALONE);
        self.start.clear();
        self.start.push(0);
        for r in 0..nn {
            if parent[r] as usize == r && size[r] > 1 {
                self.group_of[r] = (self.start.len() - 1) as u32;
                let end = self.start.last().unwrap() + size[r];
                self.start.push(end);
            }
        }
        let ng = self.start.len() - 1;
        let mut fill = std::mem::take(&mut self.fill);
        fill.clear();
        fill.extend_from_slice(&self.start[..ng]);
        self.members.clear();
        self.members.resize(self.start[ng] as usize, 0);
        for (i, &r) in parent.iter().enumerate() {
            let g = self.group_of[r as usize];
            if g != ALONE {
                self.group_of[i] = g;
                self.members[fill[g as usize] as usize] = i as u32;
                fill[g as usize] += 1;
            }
        }
        let (start, members) = (&self.start, &self.members);
        self.chunk_groups.clear();
        let mut g = 0;
        for c in 0..nn.div_ceil(CHUNK) {
            while g < ng && (members[start[g] as usize] as usize) < c * CHUNK {
                g += 1;
            }
            self.chunk_groups.push(g as u32);
        }
        self.chunk_groups.push(ng as u32);
        self.inv_group_mass.clear();
        self.inv_group_mass.extend((0..ng).map(|g| {
            let of = &members[start[g] as usize..start[g + 1] as usize];
            1.0 / of.iter().map(|&n| mass[n as usize]).sum::<f64>()
        }));
        let anchored = &self.anchored;
        self.constrained.clear();
        self.constrained.extend((0..ng).map(|g| {
            let of = &members[start[g] as usize..start[g + 1] as usize];
            of.iter().any(|&n| anchored[n as usize])
        }));
        for v in [
            &mut self.shift,
            &mut self.mean_acceleration,
            &mut self.velocity_before,
            &mut self.velocity_after,
        ] {
            v.clear();
            v.resize(ng, [0.0; 2]);
        }
        (self.parent, self.size, self.fill) = (parent, size, fill);
        self.split_loss += before - self.relative_kinetic(v, mass);
    }

    /// The members of group `g`.
    #[inline(always)]
    pub fn of(&self, g: usize) -> &[u32] {
        &self.members[self.start[g] as usize..self.start[g + 1] as usize]
    }

    /// `ã_i = (f_i/m_i + s)/(1 + β)` of a free node of group `g` with total force `f` and
    /// inverse mass `inv_mass`, from the group's shift `s` of this step.
    #[inline(always)]
    pub fn acceleration(&self, g: usize, f: [f64; 2], inv_mass: f64) -> [f64; 2] {
        let s = self.shift[g];
        std::array::from_fn(|d| self.blend * (f[d] * inv_mass + s[d]))
    }

    /// The coupling `β m (ã_p − ā_g)` that the group mass matrix adds to the reaction of a
    /// prescribed node of mass `m` with generalised acceleration `acc` (N).
    #[inline(always)]
    pub fn reaction_coupling(&self, g: usize, d: usize, m: f64, acc: f64) -> f64 {
        self.beta * m * (acc - self.mean_acceleration[g][d])
    }

    /// Sums of the step for the groups `first..first + out.0.len()`, from the forces `f`,
    /// the velocities `v` before the step and the prescribed velocities `p`: each group's
    /// shift and mean acceleration, and its mass-weighted velocity before and after the
    /// step, `v̄' = c_v v̄ + c_f ā_g`.
    #[allow(clippy::type_complexity)]
    pub fn sum_groups(
        &self,
        first: usize,
        (f, v, mass, p): GroupInputs,
        (c_v, c_f): (f64, f64),
        out: (
            &mut [[f64; 2]],
            &mut [[f64; 2]],
            &mut [[f64; 2]],
            &mut [[f64; 2]],
        ),
    ) {
        let (shift, mean, vb, va) = out;
        for k in 0..shift.len() {
            let g = first + k;
            let im = self.inv_group_mass[g];
            if self.constrained[g] {
                for d in 0..2 {
                    let (s, a, b) = self.constrained_sums(g, d, (f, v, mass, p), (c_v, c_f));
                    (shift[k][d], mean[k][d], vb[k][d]) = (s, a, b);
                    va[k][d] = c_v * b + c_f * a;
                }
                continue;
            }
            let (mut sf, mut sp) = ([0.0; 2], [0.0; 2]);
            for &n in self.of(g) {
                let n = n as usize;
                for d in 0..2 {
                    sf[d] += f[n][d];
                    sp[d] += mass[n] * v[n][d];
                }
            }
            shift[k] = [self.beta * sf[0] * im, self.beta * sf[1] * im];
            vb[k] = [sp[0] * im, sp[1] * im];
            va[k] = std::array::from_fn(|d| c_v * vb[k][d] + c_f * sf[d] * im);
        }
    }

    /// Direction `d` of a group with prescribed members (formula of the module doc):
    /// its shift `β q/m_g + β B/(m_g + β m_P)`, its mean acceleration
    /// `ā_g = (B m_g/(m_g + β m_P) + q)/m_g` and its mass-weighted velocity.
    fn constrained_sums(
        &self,
        g: usize,
        d: usize,
        (f, v, mass, p): GroupInputs,
        (c_v, c_f): (f64, f64),
    ) -> (f64, f64, f64) {
        let (im, beta) = (self.inv_group_mass[g], self.beta);
        let (mut m_p, mut q, mut f_free, mut sp) = (0.0, 0.0, 0.0, 0.0);
        for &n in self.of(g) {
            let (n, m) = (n as usize, mass[n as usize]);
            sp += m * v[n][d];
            if p.on[n][d] {
                m_p += m;
                q += m * (p.target[n][d] * p.factor - c_v * v[n][d]) / c_f;
            } else {
                f_free += f[n][d];
            }
        }
        let m_g = 1.0 / im;
        let b = f_free + beta * (m_g - m_p) * q * im;
        let denom = m_g + beta * m_p;
        let shift = beta * q * im + beta * b / denom;
        let mean = (b * m_g / denom + q) * im;
        (shift, mean, sp * im)
    }

    /// `M⁻¹ f` for every node (`inv_mass` per node, masses `mass`), serially, with the
    /// directions `on` held (zero): for the power iteration.
    pub fn solve(
        &mut self,
        (f, inv_mass, mass): (&[[f64; 2]], &[f64], &[f64]),
        on: &[[bool; 2]],
        out: &mut [[f64; 2]],
    ) {
        let mut sums = self.sums_scratch();
        let rest = vec![[0.0; 2]; f.len()];
        let held = Prescribed {
            on,
            target: &rest,
            factor: 0.0,
        };
        let (s, a, vb, va) = &mut sums;
        self.sum_groups(0, (f, &rest, mass, held), (1.0, 1.0), (s, a, vb, va));
        (
            self.shift,
            self.mean_acceleration,
            self.velocity_before,
            self.velocity_after,
        ) = sums;
        for (i, o) in out.iter_mut().enumerate() {
            *o = match self.group_of[i] {
                ALONE => [f[i][0] * inv_mass[i], f[i][1] * inv_mass[i]],
                g => self.acceleration(g as usize, f[i], inv_mass[i]),
            };
            for d in 0..2 {
                if on[i][d] {
                    o[d] = 0.0;
                }
            }
        }
    }

    /// Takes the four per-group vectors of this step's sums out, to be filled and put back.
    #[allow(clippy::type_complexity)]
    pub fn sums_scratch(&mut self) -> (Vec<[f64; 2]>, Vec<[f64; 2]>, Vec<[f64; 2]>, Vec<[f64; 2]>) {
        (
            std::mem::take(&mut self.shift),
            std::mem::take(&mut self.mean_acceleration),
            std::mem::take(&mut self.velocity_before),
            std::mem::take(&mut self.velocity_after),
        )
    }

    /// `uᵀ M u = Σ m |u|² + β Σ_g (Σ m |u|² − m_g |ū_g|²)` with `ū_g` each group's
    /// mass-weighted mean, summed node by node with each group's term at its smallest
    /// node.
    pub fn norm2(&self, u: &[[f64; 2]], mass: &[f64]) -> f64 {
        let sq = |p: [f64; 2]| p[0] * p[0] + p[1] * p[1];
        let mut s = 0.0;
        for (i, ui) in u.iter().enumerate() {
            s += mass[i] * sq(*ui);
            let g = self.group_of[i];
            if g != ALONE && self.of(g as usize)[0] as usize == i {
                s += self.beta * self.relative_norm2(g as usize, u, mass);
            }
        }
        s
    }

    /// `Σ m |u|² − m_g |ū_g|²` over the members of group `g`: the mass-weighted square of
    /// their motion relative to the group's mean.
    fn relative_norm2(&self, g: usize, u: &[[f64; 2]], mass: &[f64]) -> f64 {
        let sq = |p: [f64; 2]| p[0] * p[0] + p[1] * p[1];
        let (mut rel, mut p, mut mg) = (0.0, [0.0; 2], 0.0);
        for &n in self.of(g) {
            let (un, m) = (u[n as usize], mass[n as usize]);
            rel += m * sq(un);
            p = [p[0] + m * un[0], p[1] + m * un[1]];
            mg += m;
        }
        rel - sq(p) / mg
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One group of three nodes with masses 1, 2 and 3 kg, β = 2.5.
    fn three_nodes() -> SelectiveMass {
        let v = vec![[0.0; 2]];
        SelectiveMass {
            on: true,
            beta: 2.5,
            blend: 1.0 / 3.5,
            group_of: vec![0, 0, 0],
            start: vec![0, 3],
            members: vec![0, 1, 2],
            inv_group_mass: vec![1.0 / 6.0],
            constrained: vec![false],
            shift: v.clone(),
            mean_acceleration: v.clone(),
            velocity_before: v.clone(),
            velocity_after: v,
            ..Default::default()
        }
    }

    /// `(M a)_i` with `M = (1 + β) D − β m mᵀ / m_g`.
    fn mass_times(
        s: &SelectiveMass,
        mass: &[f64; 3],
        a: &[[f64; 2]; 3],
        i: usize,
        d: usize,
    ) -> f64 {
        let mut ma = (1.0 + s.beta) * mass[i] * a[i][d];
        for j in 0..3 {
            ma -= s.beta * mass[i] * mass[j] / 6.0 * a[j][d];
        }
        ma
    }

    /// The closed-form inverse against `M a = f`.
    #[test]
    #[allow(clippy::needless_range_loop)]
    fn the_closed_form_inverts_the_group_mass_matrix() {
        let mass = [1.0, 2.0, 3.0];
        let mut s = three_nodes();
        let f = [[1.0, -2.0], [0.5, 4.0], [-3.0, 1.0]];
        let mut a = [[0.0; 2]; 3];
        let free = [[false; 2]; 3];
        s.solve((&f, &mass.map(|m| 1.0 / m), &mass), &free, &mut a);
        for i in 0..3 {
            for d in 0..2 {
                let ma = mass_times(&s, &mass, &a, i, d);
                assert!(
                    (ma - f[i][d]).abs() < 1e-12,
                    "node {i}: {ma} vs {}",
                    f[i][d]
                );
            }
        }
        // the group's momentum sees the lumped masses: Σ m a = Σ f
        let p: f64 = (0..3).map(|i| mass[i] * a[i][0]).sum();
        assert!((p - (1.0 + 0.5 - 3.0)).abs() < 1e-12);
        // uᵀ M u of a rigid motion is its lumped kinetic term; of a relative one, (1 + β) ×
        let rigid = [[1.0, 0.0]; 3];
        assert!((s.norm2(&rigid, &mass) - 6.0).abs() < 1e-12);
        let rel = [[3.0, 0.0], [0.0, 0.0], [-1.0, 0.0]];
        assert!((s.norm2(&rel, &mass) - 3.5 * 12.0).abs() < 1e-9);
    }

    /// Node 1 prescribed along x: the free members solve `M_ff ã_f = f_f − M_fp ã_p`, the
    /// reaction's coupling is the rest of `(M ã)_p`, and the mean velocity after the step
    /// is that of the updated velocities.
    #[test]
    #[allow(clippy::needless_range_loop)]
    fn a_prescribed_member_enters_the_group_solve() {
        let mass = [1.0, 2.0, 3.0];
        let mut s = three_nodes();
        s.constrained = vec![true];
        let f = [[1.0, -2.0], [0.5, 4.0], [-3.0, 1.0]];
        let v = [[0.2, 0.1], [-0.4, 0.3], [0.1, -0.2]];
        let on = [[false; 2], [true, false], [false; 2]];
        let target = [[0.0; 2], [0.7, 0.0], [0.0; 2]];
        let p = Prescribed {
            on: &on,
            target: &target,
            factor: 0.5,
        };
        let (c_v, c_f) = (0.9, 1e-3);
        let mut out = s.sums_scratch();
        let (sh, me, vb, va) = &mut out;
        s.sum_groups(0, (&f, &v, &mass, p), (c_v, c_f), (sh, me, vb, va));
        (
            s.shift,
            s.mean_acceleration,
            s.velocity_before,
            s.velocity_after,
        ) = out;
        let mut a = [[0.0; 2]; 3];
        for i in 0..3 {
            a[i] = s.acceleration(0, f[i], 1.0 / mass[i]);
        }
        a[1][0] = (0.7 * 0.5 - c_v * v[1][0]) / c_f;
        for i in 0..3 {
            for d in 0..2 {
                let ma = mass_times(&s, &mass, &a, i, d);
                if on[i][d] {
                    let coupling = s.reaction_coupling(0, d, mass[i], a[i][d]);
                    let want = ma - mass[i] * a[i][d];
                    assert!(
                        (coupling - want).abs() < 1e-9 * want.abs(),
                        "{coupling} vs {want}"
                    );
                } else {
                    assert!(
                        (ma - f[i][d]).abs() < 1e-9,
                        "node {i}, {d}: {ma} vs {}",
                        f[i][d]
                    );
                }
            }
        }
        for d in 0..2 {
            let after: f64 = (0..3)
                .map(|i| mass[i] * (c_v * v[i][d] + c_f * a[i][d]))
                .sum();
            assert!((s.velocity_after[0][d] - after / 6.0).abs() < 1e-12);
        }
    }
}
