//! A running simulation: the model, the arrays derived from it, and the parts the step changes.
use super::{Arrays, Contacts, Ledger, Loading, State, StepLimit};
use crate::model::Model;
use std::sync::Arc;

/// The most steps an analysis may plan (a day of the reference scene at 1e7 element-steps/s
/// for 1,000 triangles is about 1e9): more is refused before the run starts.
pub const MAX_STEPS: f64 = 1e10;

/// Elements per task of the evaluations of a curve row (stresses, stored energies).
pub(crate) const SAMPLE_CHUNK: usize = 256;

/// Wall time spent in each stage of the step, when [`Simulation::time_stages`] is on.
#[derive(Clone, Debug)]
pub struct StageClock {
    pub(crate) last: std::time::Instant,
    /// Seconds per stage, in the order of [`StageClock::NAMES`].
    pub seconds: [f64; 8],
}

impl StageClock {
    /// The stages of one step, in order.
    pub const NAMES: [&str; 8] = [
        "between steps (loads, curve rows)",
        "contact detection",
        "triangles",
        "crack elements",
        "contact forces",
        "node gather for groups",
        "integration",
        "energy ledger and checks",
    ];

    /// One line per stage: seconds and share of the total.
    pub fn report(&self) -> String {
        let total: f64 = self.seconds.iter().sum();
        Self::NAMES
            .iter()
            .zip(self.seconds)
            .map(|(name, t)| format!("  {name:<34} {t:>8.3} s {:>5.1} %\n", 100.0 * t / total))
            .collect()
    }
}

/// A running simulation. Built from a [`Model`]; the model itself never changes.
#[derive(Clone)]
pub struct Simulation {
    pub model: Arc<Model>,
    /// What the step reads but never writes.
    pub arrays: Arrays,
    /// What the step changes.
    pub state: State,
    /// Supports, histories and load factors, set by the phases.
    pub(crate) loading: Loading,
    pub(crate) contacts: Contacts,
    pub ledger: Ledger,
    pub dt: f64,
    /// The step limit of the current phase (its `dt` is [`Self::dt`]).
    pub limit: StepLimit,
    /// The step limit of every phase, from the directions each holds.
    pub phase_limits: Vec<StepLimit>,
    /// The step limit of every phase while no auto block has been promoted, where it is
    /// longer: dormant crack elements carry nothing and tied copies move as one, so the
    /// auto blocks set the step as elastic blocks do. It holds until [`Self::step_change`]
    /// ([`Self::follow_promotions`]).
    pub unpromoted_limits: Option<Vec<StepLimit>>,
    /// The phase running now.
    pub(crate) phase: usize,
    /// Δt of the last step's position update (s): a step's velocity update spans half of
    /// it and half of its own ([`Self::kick_step`]).
    pub(crate) dt_last: f64,
    /// While set, the step bounds keep dormant elements dormant and tied copies as one.
    pub(crate) bound_unpromoted: bool,
    /// When the step changed at the first woken element, if it did.
    pub step_change: Option<super::unpromoted::StepChange>,
    /// Per-stage wall time, off unless [`Simulation::time_stages`] turned it on.
    pub(crate) clock: Option<StageClock>,
    /// Tied node groups of the crack elements inserted on demand.
    pub(crate) ties: super::ties::Ties,
    /// Groups of node copies whose relative motion carries extra mass.
    pub(crate) selective: super::selective::SelectiveMass,
}

impl Simulation {
    /// Allocates every array from the model and picks the time step.
    pub fn new(model: Arc<Model>) -> crate::Result<Self> {
        let m = &*model;
        let arrays = Arrays::new(m)?;
        let h_min = arrays.h_node.iter().copied().fold(f64::INFINITY, f64::min);
        let mut state = State::at_rest(m, arrays.keeps_previous());
        let ties = super::ties::Ties::new(m, &arrays, &mut state);
        let selective = super::selective::SelectiveMass::new(m, &arrays, &state.joint_broken);
        let mut sim = Simulation {
            state,
            ties,
            selective,
            loading: Loading::new(m),
            contacts: Contacts::new(m, h_min),
            ledger: Ledger::new(
                m.nodes.len(),
                m.tris.len(),
                arrays.work_joints.len(),
                arrays.noise_energy(),
            ),
            arrays,
            dt: 0.0,
            limit: Default::default(),
            phase_limits: vec![],
            unpromoted_limits: None,
            phase: 0,
            dt_last: 0.0,
            bound_unpromoted: false,
            step_change: None,
            clock: None,
            model: model.clone(),
        };
        sim.contacts
            .set_inertia(m, &sim.arrays, &sim.loading.prescribed);
        (sim.phase_limits, sim.unpromoted_limits) = sim.step_limits();
        sim.limit = sim.limits_now()[0].clone();
        sim.dt = sim.limit.dt;
        sim.dt_last = sim.dt;
        let steps = sim.planned_steps();
        if !(steps <= MAX_STEPS) {
            // named by its longest phase, so that a script error can point at it
            let longest = m
                .phases
                .iter()
                .max_by(|a, b| a.duration.total_cmp(&b.duration));
            let name = longest.map_or(String::new(), |p| {
                format!("phase `{}` ({:.3e} s): ", p.name, p.duration)
            });
            return Err(crate::FdemError::Invalid(format!(
                "{name}the phases would take {steps:.3e} steps of Δt = {:.3e} s (at most {MAX_STEPS:.0e}): shorten the phases or raise Δt",
                sim.dt
            )));
        }
        Ok(sim)
    }

    /// Steps the whole analysis will take at the current Δt (a float, so that an absurd
    /// duration is counted, not saturated).
    pub fn planned_steps(&self) -> f64 {
        self.model
            .phases
            .iter()
            .zip(&self.phase_limits)
            .map(|(p, l)| (p.duration / l.dt).ceil())
            .sum()
    }

    /// "; phase `push`: dt = 1.373e-5 s (limited by triangles)" for every phase whose
    /// step differs from the first phase's by more than 0.1 % (the directions it holds
    /// differ), or "".
    pub fn later_phase_steps(&self) -> String {
        let first = self.phase_limits.first().map_or(0.0, |l| l.dt);
        self.model
            .phases
            .iter()
            .zip(&self.phase_limits)
            .filter(|(_, l)| (l.dt - first).abs() > 1e-3 * first)
            .map(|(p, l)| {
                format!(
                    "; phase `{}`: dt = {:.3e} s (limited by {})",
                    p.name, l.dt, l.limited_by
                )
            })
            .collect()
    }

    /// Internal forces per node (N): triangles and crack elements, without damping.
    pub fn internal_forces(&mut self) -> Vec<[f64; 2]> {
        self.triangle_forces(false);
        self.joint_forces();
        let mut out = vec![[0.0; 2]; self.state.x.len()];
        self.gather_internal(true, &mut out);
        out
    }

    /// Sets mass-proportional damping α (1/s) for the following steps.
    pub fn set_mass_damping(&mut self, alpha: f64) {
        self.loading.mass_damping = alpha;
    }

    /// Starts phase `p` of the model: applies its boundary-condition changes.
    pub fn begin_phase(&mut self, p: usize) {
        self.start_phase(p);
    }

    /// Number of nodes, triangles and crack elements.
    pub fn counts(&self) -> (usize, usize, usize) {
        (
            self.state.x.len(),
            self.arrays.tri_ref.len(),
            self.state.joint_f.len(),
        )
    }

    /// Turns per-stage timing on (from the next step) and resets it.
    pub fn time_stages(&mut self) {
        self.clock = Some(StageClock {
            last: std::time::Instant::now(),
            seconds: [0.0; 8],
        });
    }

    /// The per-stage wall times, if timing is on.
    pub fn stage_times(&self) -> Option<&StageClock> {
        self.clock.as_ref()
    }

    /// Number of contact pairs from the last detection.
    pub fn contact_pairs(&self) -> usize {
        self.contacts.pairs.len()
    }

    /// Number of broad-phase detections so far.
    pub fn detections(&self) -> u64 {
        self.contacts.detections
    }

    /// Sets a prescribed velocity on one degree of freedom, or frees it.
    pub fn set_dof(&mut self, node: u32, dir: usize, dof: crate::model::Dof) {
        if dof != crate::model::Dof::Free {
            self.ties
                .release_node(&self.model, &self.arrays, &mut self.state, node);
            self.selective.anchor(node);
        }
        self.loading
            .set_dof(&mut self.state.reaction, node, dir, dof);
    }

    /// The largest stress-over-strength ratio reached in each body.
    pub fn body_strength(&self) -> Vec<f64> {
        self.ledger.body_strength(&self.model)
    }

    /// Evaluates triangle `i` at positions `x`, at rest, without changing its history.
    pub(crate) fn triangle_at(&self, i: usize, x: [[f64; 2]; 3]) -> crate::fem::CstOutput {
        let a = &self.arrays;
        crate::fem::cst_forces(
            x,
            [[0.0; 2]; 3],
            &a.tri_ref[i],
            &a.laws[a.tri_solid[i] as usize],
            a.tri_thick[i],
            0.0,
            0.0,
            a.curves.get(a.tri_curve[i] as usize),
            self.state.tri_plastic[i],
        )
    }

    /// Current Biot stress `[σx, σy, τxy]` of every triangle (Pa) and its elastic energy (J).
    /// Computed in chunks on the run's team of threads (rayon outside a run).
    pub fn triangle_stress(&self) -> Vec<([f64; 3], f64)> {
        let m = &self.model;
        super::team::map_indices(self.arrays.tri_ref.len(), SAMPLE_CHUNK, |i| {
            let r = self.triangle_at(i, m.tris[i].map(|n| self.state.x[n as usize]));
            (r.stress, r.strain_energy)
        })
    }
}
