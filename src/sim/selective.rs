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
//! breaks; nodes that a phase prescribes or that belong to a rigid body are never grouped.
use super::Arrays;
use crate::model::Model;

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
    /// Whether a node may join a group at all.
    eligible: Vec<bool>,
    /// Scratch of [`Self::regroup`]: union-find parents (then roots), group sizes, fill
    /// positions.
    parent: Vec<u32>,
    size: Vec<u32>,
    fill: Vec<u32>,
    /// Per group in this step: its force `F_g` (N), and its mass-weighted velocity before
    /// and after the step (m/s).
    pub group_force: Vec<[f64; 2]>,
    pub velocity_before: Vec<[f64; 2]>,
    pub velocity_after: Vec<[f64; 2]>,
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
        let eligible = a.prescribed_or_rigid(m).iter().map(|&x| !x).collect();
        let mut s = Self {
            on: true,
            beta,
            blend: 1.0 / (1.0 + beta),
            eligible,
            f: vec![[0.0; 2]; nn],
            f_joint: vec![[0.0; 2]; nn],
            f_contact: vec![[0.0; 2]; nn],
            ..Default::default()
        };
        s.regroup(m, &a.mass, broken);
        s
    }

    /// Rebuilds every group: the connected components of the links that unbroken crack
    /// elements make between the node pairs they join (nodes 0–3 and 1–2), numbered by
    /// their smallest node.
    pub fn regroup(&mut self, m: &Model, mass: &[f64], broken: &[bool]) {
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
        self.inv_group_mass.clear();
        self.inv_group_mass.extend((0..ng).map(|g| {
            let of = &members[start[g] as usize..start[g + 1] as usize];
            1.0 / of.iter().map(|&n| mass[n as usize]).sum::<f64>()
        }));
        for v in [
            &mut self.group_force,
            &mut self.velocity_before,
            &mut self.velocity_after,
        ] {
            v.clear();
            v.resize(ng, [0.0; 2]);
        }
        (self.parent, self.size, self.fill) = (parent, size, fill);
    }

    /// The members of group `g`.
    #[inline(always)]
    pub fn of(&self, g: usize) -> &[u32] {
        &self.members[self.start[g] as usize..self.start[g + 1] as usize]
    }

    /// `a_i = (f_i/m_i + β F_g/m_g)/(1 + β)` of a node of group `g` with total force `f`
    /// and inverse mass `inv_mass`, from the group sums of this step.
    #[inline(always)]
    pub fn acceleration(&self, g: usize, f: [f64; 2], inv_mass: f64) -> [f64; 2] {
        let (fg, im) = (self.group_force[g], self.inv_group_mass[g]);
        std::array::from_fn(|d| self.blend * (f[d] * inv_mass + self.beta * fg[d] * im))
    }

    /// Sums of the step for the groups `first..first + out.0.len()`: `F_g` of the forces
    /// `f`, and the mass-weighted velocity of `v` before and after the step,
    /// `v̄' = c_v v̄ + c_f F_g/m_g`.
    #[allow(clippy::type_complexity)]
    pub fn sum_groups(
        &self,
        first: usize,
        (f, v, mass): (&[[f64; 2]], &[[f64; 2]], &[f64]),
        (c_v, c_f): (f64, f64),
        (fg, vb, va): (&mut [[f64; 2]], &mut [[f64; 2]], &mut [[f64; 2]]),
    ) {
        for k in 0..fg.len() {
            let g = first + k;
            let (mut sf, mut sp) = ([0.0; 2], [0.0; 2]);
            for &n in self.of(g) {
                let n = n as usize;
                for d in 0..2 {
                    sf[d] += f[n][d];
                    sp[d] += mass[n] * v[n][d];
                }
            }
            let im = self.inv_group_mass[g];
            fg[k] = sf;
            vb[k] = [sp[0] * im, sp[1] * im];
            va[k] = std::array::from_fn(|d| c_v * vb[k][d] + c_f * sf[d] * im);
        }
    }

    /// `M⁻¹ f` for every node (`inv_mass` per node), serially: for the power iteration.
    pub fn solve(&mut self, f: &[[f64; 2]], inv_mass: &[f64], out: &mut [[f64; 2]]) {
        let (mut fg, mut vb, mut va) = (
            std::mem::take(&mut self.group_force),
            std::mem::take(&mut self.velocity_before),
            std::mem::take(&mut self.velocity_after),
        );
        let rest = vec![[0.0; 2]; f.len()];
        let unit = vec![1.0; f.len()];
        self.sum_groups(
            0,
            (f, &rest, &unit),
            (1.0, 0.0),
            (&mut fg, &mut vb, &mut va),
        );
        (self.group_force, self.velocity_before, self.velocity_after) = (fg, vb, va);
        for (i, o) in out.iter_mut().enumerate() {
            *o = match self.group_of[i] {
                ALONE => [f[i][0] * inv_mass[i], f[i][1] * inv_mass[i]],
                g => self.acceleration(g as usize, f[i], inv_mass[i]),
            };
        }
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
                let (mut rel, mut p, mut mg) = (0.0, [0.0; 2], 0.0);
                for &n in self.of(g as usize) {
                    let (un, m) = (u[n as usize], mass[n as usize]);
                    rel += m * sq(un);
                    p = [p[0] + m * un[0], p[1] + m * un[1]];
                    mg += m;
                }
                s += self.beta * (rel - sq(p) / mg);
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A group of three nodes by hand: the closed-form inverse against `M a = f`.
    #[test]
    fn the_closed_form_inverts_the_group_mass_matrix() {
        let mass = [1.0, 2.0, 3.0];
        let mut s = SelectiveMass {
            on: true,
            beta: 2.5,
            blend: 1.0 / 3.5,
            group_of: vec![0, 0, 0],
            start: vec![0, 3],
            members: vec![0, 1, 2],
            inv_group_mass: vec![1.0 / 6.0],
            group_force: vec![[0.0; 2]],
            velocity_before: vec![[0.0; 2]],
            velocity_after: vec![[0.0; 2]],
            ..Default::default()
        };
        let f = [[1.0, -2.0], [0.5, 4.0], [-3.0, 1.0]];
        let mut a = [[0.0; 2]; 3];
        s.solve(&f, &mass.map(|m| 1.0 / m), &mut a);
        // M = (1 + β) D − β m mᵀ / m_g
        for i in 0..3 {
            for d in 0..2 {
                let mut ma = (1.0 + s.beta) * mass[i] * a[i][d];
                for j in 0..3 {
                    ma -= s.beta * mass[i] * mass[j] / 6.0 * a[j][d];
                }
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
}
