//! The force stages: triangles, crack elements and contact pairs into per-element buffers.
//!
//! Each stage is its own parallel loop over fixed-size tasks: running the three as one
//! region was tried and was slower on two threads (a node's forces then come from the
//! other core's cache more often).
use super::contacts::side_inertia;
use super::team::{for_each_chunk, Chunks};
use super::ties::{dormant_strength_reached, may_reach_strength, DORMANT, WAITING};
use super::Simulation;
use crate::contact::{pair_forces, ContactLaw};
use crate::fem::{
    cst_forces, global_stress, CstReference, HillCompression, Orthotropic, PlasticState,
};
use crate::joint::{
    crack_forces, intact_crack_forces, intact_crack_forces_lanes, point_is_intact, CrackLaw,
    CrackPoint, PointState, LANES,
};
use crate::model::Joint;

/// Triangles per chunk: small chunks let J4D's 1,224 triangles split evenly over two
/// threads.
const TRI_TASK: usize = 64;
/// Crack elements per chunk, whatever the lane width (whole groups of [`LANES`]).
const JOINT_TASK: usize = 64;
const _: () = assert!(JOINT_TASK.is_multiple_of(LANES));
/// Contact pairs per chunk: a pair costs about ten triangles (≈ 100 ns).
const PAIR_TASK: usize = 16;

/// What the force stages read.
struct Inputs<'a> {
    x: &'a [[f64; 2]],
    v: &'a [[f64; 2]],
    tris: &'a [[u32; 3]],
    tri_ref: &'a [CstReference],
    tri_solid: &'a [u32],
    tri_thick: &'a [f64],
    tri_visc: &'a [f64],
    tri_rigid: &'a [bool],
    tri_curve: &'a [u32],
    curves: &'a [HillCompression],
    laws: &'a [Orthotropic],
    damping: bool,
    /// Rayleigh's stiffness-proportional damping β of the phase (s), 0 without damping.
    stiffness_damping: f64,
    joints: &'a [Joint],
    crack_laws: &'a [CrackLaw],
    joint_thick: &'a [f64],
    joint_points: &'a [CrackPoint],
    pairs: &'a [[u32; 2]],
    /// What the contact damping sees of each side ([`side_inertia`]).
    inertia: super::contacts::Inertias<'a>,
    pair_laws: &'a [ContactLaw],
    free_edges: &'a [u8],
    /// How each crack element takes part, and the triangles' stresses it is checked with.
    joint_status: &'a [u8],
    /// Fraction of the strength at which each dormant crack element is inserted (or
    /// promotes its block).
    dormant_at: &'a [f64],
    tri_sigma: &'a [[f64; 3]],
    dt: f64,
}

/// What the force stages write, per element.
struct Outputs<'a> {
    tri_f: &'a mut [[f64; 6]],
    tri_power: &'a mut [f64],
    tri_plastic: &'a mut [PlasticState],
    joint_f: &'a mut [[f64; 8]],
    joint_state: &'a mut [[PointState; 3]],
    joint_intact: &'a mut [bool],
    joint_broken: &'a mut [bool],
    joint_new_break: &'a mut [bool],
    joint_request: &'a mut [bool],
    pair_f: &'a mut [[f64; 12]],
    history: &'a mut [crate::contact::PairHistory],
    friction: &'a mut [[f64; 2]],
    normal: &'a mut [f64],
    pair_k: &'a mut [[f64; 6]],
}

type JointChunk<'a> = (
    &'a mut [[f64; 8]],
    &'a mut [[PointState; 3]],
    &'a mut [bool],
    &'a mut [bool],
    &'a mut [bool],
    &'a mut [bool],
);
type PairChunk<'a> = (
    &'a mut [[f64; 12]],
    &'a mut [crate::contact::PairHistory],
    &'a mut [[f64; 2]],
    &'a mut [f64],
    &'a mut [[f64; 6]],
);

impl Simulation {
    /// Splits the simulation into what the force stages read and what they write.
    fn force_stage_parts(&mut self, damping: bool) -> (Inputs<'_>, Outputs<'_>) {
        let (a, st, c) = (&self.arrays, &mut self.state, &mut self.contacts);
        let inputs = Inputs {
            x: &st.x,
            v: &st.v,
            tris: &self.model.tris,
            tri_ref: &a.tri_ref,
            tri_solid: &a.tri_solid,
            tri_thick: &a.tri_thick,
            tri_visc: &a.tri_visc,
            tri_rigid: &a.tri_rigid,
            tri_curve: &a.tri_curve,
            curves: &a.curves,
            laws: &a.laws,
            damping,
            stiffness_damping: if damping {
                self.loading.stiffness_damping
            } else {
                0.0
            },
            joints: &self.model.joints,
            crack_laws: &a.crack_laws,
            joint_thick: &a.joint_thick,
            joint_points: &a.joint_points,
            pairs: &c.pairs,
            inertia: (
                &c.node_inv_mass,
                &c.node_stiffness,
                &c.tri_rigid_body,
                &c.rigid,
                &c.rigid_stiffness,
            ),
            pair_laws: &c.laws,
            free_edges: &c.free_edges,
            joint_status: &st.joint_status,
            dormant_at: &self.ties.at,
            tri_sigma: &st.tri_sigma,
            dt: self.dt,
        };
        let outputs = Outputs {
            tri_f: &mut st.tri_f,
            tri_power: &mut st.tri_power,
            tri_plastic: &mut st.tri_plastic,
            joint_f: &mut st.joint_f,
            joint_state: &mut st.joint_state,
            joint_intact: &mut st.joint_intact,
            joint_broken: &mut st.joint_broken,
            joint_new_break: &mut st.joint_new_break,
            joint_request: &mut st.joint_request,
            pair_f: &mut c.forces,
            history: &mut c.history,
            friction: &mut c.friction,
            normal: &mut c.normal,
            pair_k: &mut c.stiffness,
        };
        (inputs, outputs)
    }

    /// Stage 1: co-rotational CST forces, with viscous damping if `damping`; the global
    /// stresses too when crack elements are inserted on demand.
    pub(crate) fn triangle_forces(&mut self, damping: bool) {
        let mut sigma = std::mem::take(&mut self.state.tri_sigma);
        let (inp, out) = self.force_stage_parts(damping);
        let chunks = (
            Chunks::new(out.tri_f, TRI_TASK),
            Chunks::new(out.tri_power, TRI_TASK),
            Chunks::new(out.tri_plastic, TRI_TASK),
        );
        if sigma.is_empty() {
            for_each_chunk(chunks, |c, (f, p, h)| {
                inp.triangles(c * TRI_TASK, f, p, h, None)
            });
        } else {
            let (f, p, h) = chunks;
            for_each_chunk(
                (f, p, h, Chunks::new(&mut sigma, TRI_TASK)),
                |c, (f, p, h, s)| inp.triangles(c * TRI_TASK, f, p, h, Some(s)),
            );
        }
        self.state.tri_sigma = sigma;
    }

    /// Stage 2, then the faces of elements that broke become contact candidates.
    pub(crate) fn joint_forces(&mut self) {
        self.crack_stage();
        let broke = self
            .contacts
            .open_faces_of_new_breaks(&self.model, &self.state.joint_new_break);
        if broke && self.selective.on {
            let st = &self.state;
            let (m, mass) = (&self.model, &self.arrays.mass);
            self.selective.regroup(m, mass, &st.joint_broken, &st.v);
        }
    }

    /// Crack elements, with irreversible damage and breakage.
    fn crack_stage(&mut self) {
        let (inp, out) = self.force_stage_parts(true);
        let chunks = (
            Chunks::new(out.joint_f, JOINT_TASK),
            Chunks::new(out.joint_state, JOINT_TASK),
            Chunks::new(out.joint_intact, JOINT_TASK),
            Chunks::new(out.joint_broken, JOINT_TASK),
            Chunks::new(out.joint_new_break, JOINT_TASK),
            Chunks::new(out.joint_request, JOINT_TASK),
        );
        for_each_chunk(chunks, |c, chunk| inp.cracks(c * JOINT_TASK, chunk));
    }

    /// Stage 3: potential contact forces with friction for every pair.
    pub(crate) fn contact_forces(&mut self) {
        let (inp, out) = self.force_stage_parts(true);
        let chunks = (
            Chunks::new(out.pair_f, PAIR_TASK),
            Chunks::new(out.history, PAIR_TASK),
            Chunks::new(out.friction, PAIR_TASK),
            Chunks::new(out.normal, PAIR_TASK),
            Chunks::new(out.pair_k, PAIR_TASK),
        );
        for_each_chunk(chunks, |c, chunk| inp.pairs(c * PAIR_TASK, chunk));
        self.contacts.gather_stiffness(&self.arrays.rigid);
    }
}

impl Inputs<'_> {
    /// Triangles `first..`: forces, viscous power and plastic state.
    fn triangles(
        &self,
        first: usize,
        f: &mut [[f64; 6]],
        pw: &mut [f64],
        h: &mut [PlasticState],
        mut sigma: Option<&mut [[f64; 3]]>,
    ) {
        for (k, ((f, pw), hist)) in f.iter_mut().zip(pw).zip(h).enumerate() {
            let i = first + k;
            if self.tri_rigid[i] {
                *f = [0.0; 6];
                *pw = 0.0;
                continue;
            }
            let t = self.tris[i];
            let at = |a: &[[f64; 2]]| t.map(|n| a[n as usize]);
            let eta = if self.damping { self.tri_visc[i] } else { 0.0 };
            // linear units neither read nor write a plastic state
            let hill = self.curves.get(self.tri_curve[i] as usize);
            let plastic = if hill.is_some() {
                *hist
            } else {
                PlasticState::default()
            };
            let o = cst_forces(
                at(self.x),
                at(self.v),
                &self.tri_ref[i],
                &self.laws[self.tri_solid[i] as usize],
                self.tri_thick[i],
                eta,
                self.stiffness_damping,
                hill,
                plastic,
            );
            *f = o.forces;
            *pw = o.damping_power;
            if let Some(sig) = sigma.as_deref_mut() {
                sig[k] = global_stress(o.stress, o.rotation);
            }
            // a non-finite result keeps the state it came from, for the report of the step
            if hill.is_some() && o.plastic.kappa.is_finite() {
                *hist = o.plastic;
            }
        }
    }

    /// Crack elements `first..`: intact ones [`LANES`] at a time with no state read or
    /// written; the others, and those that leave the elastic limits, one by one.
    fn cracks(&self, first: usize, (f, d, intact, broken, fresh, request): JointChunk<'_>) {
        let nodes_of = |i: usize| self.joints[i].nodes.map(|n| self.x[n as usize]);
        for g in (0..f.len()).step_by(LANES) {
            let mut done = [false; LANES];
            if g + LANES <= f.len() && intact[g..g + LANES].iter().any(|&b| b) {
                let e = |l: usize| first + g + l;
                let (forces, inside) = intact_crack_forces_lanes(
                    &std::array::from_fn(|l| nodes_of(e(l))),
                    std::array::from_fn(|l| &self.joint_points[e(l)]),
                    std::array::from_fn(|l| self.joint_thick[e(l)]),
                    std::array::from_fn(|l| &self.crack_laws[self.joints[e(l)].solid as usize]),
                );
                for l in 0..LANES {
                    if intact[g + l] && inside[l] {
                        f[g + l] = forces[l];
                        fresh[g + l] = false;
                        done[l] = true;
                    }
                }
            }
            for k in (g..(g + LANES).min(f.len())).filter(|&k| !done[k - g]) {
                let i = first + k;
                fresh[k] = false;
                if broken[k] {
                    f[k] = [0.0; 8];
                    continue;
                }
                let j = &self.joints[i];
                match self.joint_status[i] {
                    DORMANT => {
                        let [a, b] = j.tris.map(|t| self.tri_sigma[t as usize]);
                        let law = &self.crack_laws[j.solid as usize];
                        let at = self.dormant_at[i];
                        request[k] = may_reach_strength(a, b, law, at)
                            && dormant_strength_reached(nodes_of(i), a, b, law, at);
                        continue;
                    }
                    WAITING => continue,
                    _ => {}
                }
                let xs = nodes_of(i);
                let (pt, law, t) = (
                    &self.joint_points[i],
                    &self.crack_laws[j.solid as usize],
                    self.joint_thick[i],
                );
                if intact[k] {
                    if let Some(forces) = intact_crack_forces(xs, pt, t, law) {
                        f[k] = forces;
                        continue;
                    }
                }
                let o = crack_forces(xs, d[k], j.length, pt, t, law);
                d[k] = o.state;
                intact[k] = o.state.iter().all(|q| point_is_intact(q, pt));
                if o.state.iter().filter(|q| q.damage >= 1.0).count() >= 2 {
                    broken[k] = true;
                    fresh[k] = true;
                    f[k] = [0.0; 8];
                } else {
                    f[k] = o.forces;
                }
            }
        }
    }

    /// Contact pairs `first..`: forces, slip history, friction work and normal force.
    fn pairs(&self, first: usize, (f, history, fw, fnorm, kc): PairChunk<'_>) {
        let ns = self.laws.len();
        for k in 0..f.len() {
            let [a, b] = self.pairs[first + k];
            let (a, b) = (a as usize, b as usize);
            let free = [self.free_edges[a], self.free_edges[b]];
            if free == [0, 0] {
                // neither triangle has an edge that can touch (both bonded or intact all
                // round): what `pair_forces` would return, without reading the nodes
                (f[k], history[k], fw[k], fnorm[k], kc[k]) =
                    ([0.0; 12], Default::default(), [0.0; 2], 0.0, [0.0; 6]);
                continue;
            }
            let (ta, tb) = (self.tris[a], self.tris[b]);
            let at = |arr: &[[f64; 2]], t: [u32; 3]| t.map(|n| arr[n as usize]);
            let law = &self.pair_laws[self.tri_solid[a] as usize * ns + self.tri_solid[b] as usize];
            let o = pair_forces(
                at(self.x, ta),
                at(self.x, tb),
                free,
                at(self.v, ta),
                at(self.v, tb),
                [a, b].map(|t| side_inertia(self.tris, self.inertia, t)),
                self.tri_thick[a].min(self.tri_thick[b]),
                law,
                history[k],
                self.dt,
            );
            f[k] = o.forces;
            history[k] = o.history;
            fw[k] = [o.friction_work, o.damping_work];
            fnorm[k] = o.normal;
            kc[k] = o.stiffness;
        }
    }
}
