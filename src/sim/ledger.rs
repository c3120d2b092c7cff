//! The energy ledger and what a run tracks for its checks: strength and contact overlap.
use super::{Arrays, Contacts, Energy};
use crate::model::Model;

/// Per-chunk partial sums of the node loop: powers (W) where the ledger keeps works,
/// `vmax` and `worst` squared; `account_step` turns them into works, speeds and ratios.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Partial {
    pub kinetic: f64,
    pub w_joint: f64,
    pub w_contact: f64,
    pub w_ext: f64,
    pub w_sup: f64,
    pub w_mass: f64,
    pub vmax: f64,
    pub worst: f64,
    pub worst_node: u32,
}

/// Energies and works of the run, and the largest ratios the checks look at.
#[derive(Clone, Debug)]
pub struct Ledger {
    pub energy: Energy,
    /// One partial sum per chunk of nodes, summed in order after the node loop.
    pub(crate) partials: Vec<Partial>,
    /// Powers of the step on free rigid bodies' nodes, less what the node loop booked
    /// with the nodes' own velocities (W): the works follow the bodies' motion.
    pub(crate) rigid_power: Partial,
    /// The elastic energy of the whole model at a strain of 1e-6 (J): the scale below
    /// which energies are rounding noise, for the passive-work check.
    pub(crate) noise_energy: f64,
    /// Largest stress over strength reached by each triangle at a curve row:
    /// `max(σ1/ft, −σ3/fc)` (principal stresses; fc only for units with a compression law).
    pub tri_strength: Vec<f64>,
    /// Largest estimated contact overlap over element size seen at a curve row.
    pub max_overlap: f64,
    /// Work absorbed by each crack element of `Arrays::work_joints` (J).
    pub joint_work: Vec<f64>,
}

impl Ledger {
    pub(crate) fn new(nodes: usize, triangles: usize, tracked: usize, noise_energy: f64) -> Self {
        Ledger {
            joint_work: vec![0.0; tracked],
            energy: Energy::default(),
            partials: vec![Partial::default(); nodes.div_ceil(super::arrays::CHUNK)],
            rigid_power: Partial::default(),
            noise_energy,
            tri_strength: vec![0.0; triangles],
            max_overlap: 0.0,
        }
    }

    /// The chunks' partial sums and the rigid bodies' share, in order.
    pub(crate) fn sum_partials(&self) -> Partial {
        let mut s = Partial::default();
        for p in self
            .partials
            .iter()
            .chain(std::iter::once(&self.rigid_power))
        {
            s.kinetic += p.kinetic;
            s.w_joint += p.w_joint;
            s.w_contact += p.w_contact;
            s.w_ext += p.w_ext;
            s.w_sup += p.w_sup;
            s.w_mass += p.w_mass;
            s.vmax = s.vmax.max(p.vmax);
            if p.worst > s.worst {
                s.worst = p.worst;
                s.worst_node = p.worst_node;
            }
        }
        s
    }

    /// Raises each triangle's largest stress over strength to that of `tri`'s stresses.
    pub(crate) fn track_strength(&mut self, m: &Model, a: &Arrays, tri: &[([f64; 3], f64)]) {
        for (i, (s, _)) in tri.iter().enumerate() {
            let solid = &m.solids[a.tri_solid[i] as usize];
            let fc = solid.compression.as_ref().map(|c| c.x.fc.min(c.y.fc));
            let r = super::checks::strength_ratio(*s, solid.crack.ft, fc);
            if r > self.tri_strength[i] {
                self.tri_strength[i] = r;
            }
        }
    }

    /// Raises `max_overlap` to the current largest contact overlap over element size,
    /// estimated per pair from the potential: a face pressed by `d` into a triangle of
    /// height `h` over a length ≈ `h` carries `f_n ≈ 3 p_c t d`, so `d/h ≈ f_n/(3 p_c t h)`.
    pub(crate) fn track_overlap(&mut self, m: &Model, a: &Arrays, c: &Contacts) {
        let ns = a.laws.len();
        for (k, &[ta, tb]) in c.pairs.iter().enumerate() {
            let fnorm = c.normal.get(k).copied().unwrap_or(0.0);
            if fnorm <= 0.0 {
                continue;
            }
            let (sa, sb) = (
                a.tri_solid[ta as usize] as usize,
                a.tri_solid[tb as usize] as usize,
            );
            let p = c.laws[sa * ns + sb].penalty;
            let t = a.tri_thick[ta as usize].min(a.tri_thick[tb as usize]);
            let h = a.tri_size(&m.tris, ta).min(a.tri_size(&m.tris, tb));
            let ratio = fnorm / (3.0 * p * t * h);
            if ratio > self.max_overlap {
                self.max_overlap = ratio;
            }
        }
    }

    /// The largest stress over strength of every body's triangles.
    pub fn body_strength(&self, m: &Model) -> Vec<f64> {
        let mut out = vec![0.0_f64; m.bodies.len()];
        for (t, &b) in m.tri_body.iter().enumerate() {
            out[b as usize] = out[b as usize].max(self.tri_strength[t]);
        }
        out
    }
}

/// Below this many tracked crack elements their work is booked on one thread.
const SEQUENTIAL_WORK_BOOKING: usize = 8192;

impl super::Simulation {
    /// Adds the step's work of every tracked crack element, `−Δt Σ_k f_k · (v_k⁻ + v_k⁺)/2`
    /// over its four nodes: the ledger's joint work (booked per node), element by element.
    pub(crate) fn book_joint_work(&mut self) {
        let (ids, st, dt) = (&self.arrays.work_joints, &self.state, self.dt);
        if ids.is_empty() {
            return;
        }
        let joints = &self.model.joints;
        let book = |work: &mut [f64], ids: &[u32]| {
            for (w, &j) in work.iter_mut().zip(ids) {
                let f = &st.joint_f[j as usize];
                let mut p = 0.0;
                for (k, &n) in joints[j as usize].nodes.iter().enumerate() {
                    let (v0, v1) = (st.v_prev[n as usize], st.v[n as usize]);
                    p += f[2 * k] * 0.5 * (v0[0] + v1[0]) + f[2 * k + 1] * 0.5 * (v0[1] + v1[1]);
                }
                *w -= p * dt;
            }
        };
        // a parallel region costs a thread wake-up, more than a few thousand elements take
        if ids.len() < SEQUENTIAL_WORK_BOOKING {
            book(&mut self.ledger.joint_work, ids);
        } else {
            let size = super::arrays::CHUNK;
            let work = super::team::Chunks::new(&mut self.ledger.joint_work, size);
            super::team::for_each_chunk((work,), |c, (work,)| book(work, &ids[c * size..]));
        }
    }

    /// Work absorbed so far by the crack elements `ids`, all of them tracked (J).
    pub(crate) fn joint_work_of(&self, ids: &[u32]) -> f64 {
        let tracked = &self.arrays.work_joints;
        ids.iter()
            .map(|j| {
                tracked
                    .binary_search(j)
                    .map_or(0.0, |k| self.ledger.joint_work[k])
            })
            .sum()
    }
}
