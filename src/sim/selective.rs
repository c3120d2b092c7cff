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

/// The groups and the per-node sums that the integration reads.
#[derive(Clone, Debug, Default)]
pub(crate) struct SelectiveMass {
    /// Whether β > 0 (otherwise every other field is empty).
    pub on: bool,
    /// β: the extra inertia of relative motion, over the lumped mass.
    pub beta: f64,
    /// `1 / (1 + β)`.
    pub blend: f64,
    /// Smallest node of each node's group (itself when it is alone).
    pub root: Vec<u32>,
    /// Next node of the group: a cycle that starts at the root, in ascending order.
    pub next: Vec<u32>,
    /// `1 / m_g`, at the root of each group (1/kg).
    pub inv_group_mass: Vec<f64>,
    /// Whether a node may join a group at all.
    eligible: Vec<bool>,
    /// The group's force `F_g` and mass-weighted velocity `v̄_g` before the step, at the
    /// root of each group (N, m/s).
    pub group_force: Vec<[f64; 2]>,
    pub group_velocity: Vec<[f64; 2]>,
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
        let mut eligible = vec![true; nn];
        for p in &m.phases {
            for mo in &p.motions {
                for &n in &mo.nodes {
                    eligible[n as usize] = false;
                }
            }
        }
        for (t, tri) in m.tris.iter().enumerate() {
            if a.tri_rigid[t] {
                for &n in tri {
                    eligible[n as usize] = false;
                }
            }
        }
        let mut s = Self {
            on: true,
            beta,
            blend: 1.0 / (1.0 + beta),
            root: vec![],
            next: vec![],
            inv_group_mass: vec![0.0; nn],
            eligible,
            group_force: vec![[0.0; 2]; nn],
            group_velocity: vec![[0.0; 2]; nn],
            f: vec![[0.0; 2]; nn],
            f_joint: vec![[0.0; 2]; nn],
            f_contact: vec![[0.0; 2]; nn],
        };
        s.regroup(m, &a.mass, broken);
        s
    }

    /// Whether node `i` shares a group with others.
    #[inline(always)]
    pub fn is_grouped(&self, i: usize) -> bool {
        self.next[i] as usize != i
    }

    /// Rebuilds every group: the connected components of the links that unbroken crack
    /// elements make between the node pairs they join (nodes 0–3 and 1–2).
    pub fn regroup(&mut self, m: &Model, mass: &[f64], broken: &[bool]) {
        let nn = m.nodes.len();
        let mut parent: Vec<u32> = (0..nn as u32).collect();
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
                    // the smaller node becomes the root
                    if ra != rb {
                        let (lo, hi) = (ra.min(rb), ra.max(rb));
                        parent[hi as usize] = lo;
                    }
                }
            }
        }
        // root = smallest member; cycle in ascending order, closed back to the root
        self.root = (0..nn as u32).map(|i| find(&mut parent, i)).collect();
        self.next = (0..nn as u32).collect();
        let mut last: Vec<u32> = (0..nn as u32).collect();
        for i in 0..nn as u32 {
            let r = self.root[i as usize];
            if r != i {
                self.next[last[r as usize] as usize] = i;
                last[r as usize] = i;
            }
        }
        for (r, &tail) in last.iter().enumerate() {
            if self.root[r] as usize == r {
                self.next[tail as usize] = r as u32;
                let mut sum = 0.0;
                self.each_member(r, |k| sum += mass[k]);
                self.inv_group_mass[r] = 1.0 / sum;
            }
        }
    }

    /// Calls `visit` for every member of the group rooted at `r`, the root first.
    #[inline(always)]
    pub fn each_member(&self, r: usize, mut visit: impl FnMut(usize)) {
        let mut n = r;
        loop {
            visit(n);
            n = self.next[n] as usize;
            if n == r {
                break;
            }
        }
    }

    /// `a_i = (f_i/m_i + β F_g/m_g)/(1 + β)` of a grouped node `i` with total force `f`
    /// and inverse mass `inv_mass`, from the group sums of this step.
    #[inline(always)]
    pub fn acceleration(&self, i: usize, f: [f64; 2], inv_mass: f64) -> [f64; 2] {
        let r = self.root[i] as usize;
        let (fg, im) = (self.group_force[r], self.inv_group_mass[r]);
        std::array::from_fn(|d| self.blend * (f[d] * inv_mass + self.beta * fg[d] * im))
    }

    /// The group's mass-weighted velocity after the step, `c_v v̄_g + c_f F_g/m_g`.
    #[inline(always)]
    pub fn group_velocity_after(&self, i: usize, c_v: f64, c_f: f64) -> [f64; 2] {
        let r = self.root[i] as usize;
        let (fg, vg, im) = (
            self.group_force[r],
            self.group_velocity[r],
            self.inv_group_mass[r],
        );
        std::array::from_fn(|d| c_v * vg[d] + c_f * fg[d] * im)
    }

    /// Group sums of the step for the roots `first..first + fg.len()`: the force of `f`
    /// and the mass-weighted velocity of `v` (zero for nodes that are not roots).
    pub fn sum_groups(
        &self,
        first: usize,
        f: &[[f64; 2]],
        v: &[[f64; 2]],
        mass: &[f64],
        (fg, vg): (&mut [[f64; 2]], &mut [[f64; 2]]),
    ) {
        for (k, (fk, vk)) in fg.iter_mut().zip(vg).enumerate() {
            let r = first + k;
            if self.root[r] as usize != r || !self.is_grouped(r) {
                continue;
            }
            let (mut sf, mut sp) = ([0.0; 2], [0.0; 2]);
            self.each_member(r, |n| {
                for d in 0..2 {
                    sf[d] += f[n][d];
                    sp[d] += mass[n] * v[n][d];
                }
            });
            let im = self.inv_group_mass[r];
            (*fk, *vk) = (sf, [sp[0] * im, sp[1] * im]);
        }
    }

    /// `M⁻¹ f` for every node (`inv_mass` per node), serially: for the power iteration.
    pub fn solve(&mut self, f: &[[f64; 2]], inv_mass: &[f64], out: &mut [[f64; 2]]) {
        for r in 0..f.len() {
            if self.root[r] as usize == r && self.is_grouped(r) {
                let mut sf = [0.0; 2];
                self.each_member(r, |n| sf = [sf[0] + f[n][0], sf[1] + f[n][1]]);
                self.group_force[r] = sf;
            }
        }
        for (i, o) in out.iter_mut().enumerate() {
            *o = if self.is_grouped(i) {
                self.acceleration(i, f[i], inv_mass[i])
            } else {
                [f[i][0] * inv_mass[i], f[i][1] * inv_mass[i]]
            };
        }
    }

    /// `uᵀ M u = Σ m |u|² + β Σ m (|u|² − |ū_g|²)` with `ū_g` each group's mass-weighted
    /// mean.
    pub fn norm2(&self, u: &[[f64; 2]], mass: &[f64]) -> f64 {
        let mut s = 0.0;
        for (i, ui) in u.iter().enumerate() {
            s += mass[i] * (ui[0] * ui[0] + ui[1] * ui[1]);
            if self.root[i] as usize == i && self.is_grouped(i) {
                let (mut rel, mut p, mut mg) = (0.0, [0.0; 2], 0.0);
                self.each_member(i, |n| {
                    rel += mass[n] * (u[n][0] * u[n][0] + u[n][1] * u[n][1]);
                    p = [p[0] + mass[n] * u[n][0], p[1] + mass[n] * u[n][1]];
                    mg += mass[n];
                });
                s += self.beta * (rel - (p[0] * p[0] + p[1] * p[1]) / mg);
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
        let s = SelectiveMass {
            on: true,
            beta: 2.5,
            blend: 1.0 / 3.5,
            root: vec![0, 0, 0],
            next: vec![1, 2, 0],
            inv_group_mass: vec![1.0 / 6.0, 0.0, 0.0],
            group_force: vec![[0.0; 2]; 3],
            group_velocity: vec![[0.0; 2]; 3],
            ..Default::default()
        };
        let mass = [1.0, 2.0, 3.0];
        let f = [[1.0, -2.0], [0.5, 4.0], [-3.0, 1.0]];
        let mut s = s;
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
