//! Runs the phases of a model: boundary-condition changes, load ramps, sampling, end conditions.
use super::{Energy, Simulation, StepLimit};
use crate::model::{EndCondition, MeasureKind};
use crate::record::{Frame, FrameRate, Recorder};

/// One row of the curve.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    pub step: u64,
    pub time: f64,
    pub phase: usize,
    /// Measures, in the model's order (reactions averaged since the previous row).
    pub values: Vec<f64>,
    pub energy: Energy,
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum EndState {
    Completed,
    /// Stopped at the step limit of the run options.
    Stopped,
    /// Stopped by Ctrl-C.
    Interrupted,
    Unstable(String),
    /// Stopped by an error outside the physics, e.g. a full disk while recording.
    Error(String),
}

impl EndState {
    pub fn label(&self) -> &'static str {
        match self {
            EndState::Completed => "completed",
            EndState::Stopped => "stopped",
            EndState::Interrupted => "interrupted",
            EndState::Error(_) => "error",
            EndState::Unstable(_) => "unstable",
        }
    }
}

/// Everything a run produced.
#[derive(Clone, Debug)]
pub struct RunResult {
    pub measures: Vec<String>,
    pub samples: Vec<Sample>,
    pub end: EndState,
    pub steps: u64,
    pub wall_time: f64,
    pub limit: StepLimit,
    /// `(nodes, triangles, crack elements)`; the crack elements split into those inside
    /// units and the mortar joints between blocks in `joint_counts`.
    pub counts: (usize, usize, usize),
    pub joint_counts: (usize, usize),
    /// Crack elements broken by the end of the run.
    pub broken: usize,
    /// Contact pairs in the last broad-phase list, and how many detections ran.
    pub contact_pairs: usize,
    pub detections: u64,
    /// Checks that passed the run but whose results deserve a second look.
    pub warnings: Vec<String>,
    /// `(block name, largest stress over strength reached)` for every body.
    pub block_strength: Vec<(String, f64)>,
}

impl RunResult {
    /// Column of a measure by name.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.measures.iter().position(|m| m == name)?;
        Some(self.samples.iter().map(|s| s.values[i]).collect())
    }

    /// Value of largest magnitude of a measure (0 for a run without rows).
    pub fn peak(&self, name: &str) -> Option<f64> {
        self.column(name)
            .map(|c| crate::output::peak::largest(&c).map_or(0.0, |k| c[k]))
    }

    /// Largest energy residual over the rows relative to the largest energy term reached
    /// in the run (so that the first steps, where every term is nearly zero, do not count
    /// as large relative errors).
    pub fn energy_error(&self) -> f64 {
        let residual = self
            .samples
            .iter()
            .map(|s| s.energy.residual().abs())
            .fold(0.0, f64::max);
        let scale = self
            .samples
            .iter()
            .map(|s| s.energy.scale())
            .fold(0.0, f64::max);
        if scale > 0.0 {
            residual / scale
        } else {
            0.0
        }
    }
}

/// Receives progress as the fraction of the planned duration that has run.
pub trait Progress: Send {
    fn update(&mut self, _fraction: f64, _sim: &Simulation) {}
}

impl Progress for () {}

impl Simulation {
    pub(crate) fn start_phase(&mut self, p: usize) {
        let model = self.model.clone();
        let phase = &model.phases[p];
        for m in &phase.motions {
            for &n in &m.nodes {
                for d in 0..2 {
                    if let Some(dof) = m.dof[d] {
                        self.set_dof(n, d, dof);
                    }
                }
            }
        }
        self.mass_damping = phase.mass_damping;
        self.history_dofs.clear();
        for (n, h) in self.node_history.iter().enumerate() {
            for (d, &k) in h.iter().enumerate() {
                if k != u32::MAX {
                    self.history_dofs.push((n as u32, d, k as usize));
                }
            }
        }
    }

    /// Sets the velocity of directions that follow a history to its value at time `t`.
    fn follow_histories(&mut self, t: f64) {
        for &(n, d, k) in &self.history_dofs {
            self.target_v[n as usize][d] = interpolate(&self.model.histories[k], t);
        }
    }

    fn measure_values(&self, reaction_sum: &[f64], window: u64) -> Vec<f64> {
        self.model
            .measures
            .iter()
            .enumerate()
            .map(|(k, m)| match &m.kind {
                MeasureKind::Reaction(..) => reaction_sum[k] / window.max(1) as f64,
                MeasureKind::Displacement(nodes, d) => {
                    nodes
                        .iter()
                        .map(|&n| self.x[n as usize][*d] - self.model.nodes[n as usize][*d])
                        .sum::<f64>()
                        / nodes.len() as f64
                }
            })
            .collect()
    }

    /// Runs every phase of the model. Stops early on an end condition or instability.
    pub fn run(&mut self, progress: &mut dyn Progress) -> RunResult {
        self.run_recorded(progress, None, FrameRate::Rows(1))
    }

    /// Runs every phase, sending the topology, every curve row and the frames that `rate`
    /// asks for to `recorder`. The recording is finished however the run ends.
    pub fn run_recorded(
        &mut self,
        progress: &mut dyn Progress,
        mut recorder: Option<&mut dyn Recorder>,
        rate: FrameRate,
    ) -> RunResult {
        let timed = std::env::var_os("FDEM_STAGE_TIMES").is_some();
        if timed && self.stage_clock.is_none() {
            self.time_stages();
        }
        let mut result =
            super::warm::with_warm_pool(|| self.run_phases(progress, &mut recorder, rate));
        if let (true, Some(c)) = (timed, &self.stage_clock) {
            eprint!("stage times (FDEM_STAGE_TIMES):\n{}", c.report());
        }
        if let Some(r) = recorder.as_mut() {
            let closing = self.record_frame(*r).and_then(|_| r.finish());
            if let (Err(e), EndState::Completed | EndState::Stopped) = (closing, &result.end) {
                result.end = EndState::Error(e.to_string());
            }
        }
        result
    }

    fn record_frame(&self, r: &mut dyn Recorder) -> crate::Result<()> {
        let stress: Vec<[f64; 3]> = self.triangle_stress().into_iter().map(|(s, _)| s).collect();
        let c = &self.contacts;
        let contact: Vec<[f64; 2]> = (0..self.x.len())
            .map(|i| super::state::gather(&c.slot_start, &c.slots, &c.forces, i))
            .collect();
        r.frame(&Frame {
            step: self.step,
            time: self.time,
            positions: &self.x,
            joint_state: &self.joint_state,
            broken: &self.joint_broken,
            stress: &stress,
            compression: &self.tri_plastic,
            contact: &contact,
        })
    }

    fn record_row(&self, r: &mut dyn Recorder, s: &Sample, frame: bool) -> crate::Result<()> {
        let mut values: Vec<(&str, f64)> = self
            .model
            .measures
            .iter()
            .map(|m| m.name.as_str())
            .zip(s.values.iter().copied())
            .collect();
        let e = &s.energy;
        values.extend([
            ("kinetic_J", e.kinetic),
            ("strain_J", e.strain),
            ("external_work_J", e.external),
            ("support_work_J", e.support),
            ("joint_work_J", e.joint),
            ("contact_work_J", e.contact),
            ("crushing_J", e.crushing),
            ("dt_s", self.dt),
        ]);
        r.scalars(s.step, s.time, &values)?;
        if frame {
            self.record_frame(r)?;
        }
        Ok(())
    }

    fn run_phases(
        &mut self,
        progress: &mut dyn Progress,
        recorder: &mut Option<&mut dyn Recorder>,
        rate: FrameRate,
    ) -> RunResult {
        let clock = std::time::Instant::now();
        let model = self.model.clone();
        let total: f64 = model.phases.iter().map(|p| p.duration).sum();
        let nm = model.measures.len();
        let mut samples = vec![];
        let mut end = EndState::Completed;
        if let Some(r) = recorder.as_mut() {
            if let Err(e) = r.topology(&model).and_then(|_| self.record_frame(*r)) {
                end = EndState::Error(e.to_string());
            }
        }
        let mut rows_total = 0usize;
        let mut last_frame = self.time;
        let mut frame_due = |rows: usize, time: f64| match rate {
            FrameRate::Rows(n) => rows % n.max(1) == 0,
            FrameRate::PerSecond(f) => {
                let due = time - last_frame >= 1.0 / f;
                if due {
                    last_frame = time;
                }
                due
            }
        };
        let mut before = 0.0;
        'phases: for (pi, phase) in model.phases.iter().enumerate() {
            self.start_phase(pi);
            let t0 = self.time;
            let from: Vec<f64> = self.load_factor.clone();
            let steps = (phase.duration / self.dt).ceil() as u64;
            let every = (steps / model.numerics.samples_per_phase.max(1) as u64).max(1);
            let mut sums = vec![0.0; nm];
            let mut window = 0u64;
            let mut peak = vec![0.0_f64; nm];
            let mut rows = 0usize;
            for k in 1..=steps {
                let tau = self.time - t0;
                self.velocity_factor = if phase.velocity_ramp > 0.0 {
                    (tau / phase.velocity_ramp).min(1.0)
                } else {
                    1.0
                };
                if !phase.ramps.is_empty() && phase.ramps.iter().any(|r| tau <= r.over + self.dt) {
                    for r in &phase.ramps {
                        let s = if r.over > 0.0 {
                            (tau / r.over).min(1.0)
                        } else {
                            1.0
                        };
                        self.load_factor[r.load] = from[r.load] + (r.to - from[r.load]) * s;
                    }
                    self.apply_load_factors();
                }
                // Ctrl-C is looked at every 64 steps, so a run stops within milliseconds
                // even between curve rows
                let interrupted = k % 64 == 0
                    && crate::record::INTERRUPTED.load(std::sync::atomic::Ordering::Relaxed);
                if interrupted || self.max_steps.is_some_and(|m| self.step >= m) {
                    end = if interrupted {
                        EndState::Interrupted
                    } else {
                        EndState::Stopped
                    };
                    let s = self.sample(pi, &sums, window);
                    if let Some(r) = recorder.as_mut() {
                        let _ = self.record_row(*r, &s, false);
                    }
                    samples.push(s);
                    break 'phases;
                }
                if !self.history_dofs.is_empty() {
                    // records follow the analysis clock: one that spans several phases
                    // plays on, it does not restart with each
                    self.follow_histories(self.time + 0.5 * self.dt);
                }
                let res = self.step();
                for (j, m) in model.measures.iter().enumerate() {
                    if let MeasureKind::Reaction(nodes, d) = &m.kind {
                        sums[j] += nodes
                            .iter()
                            .map(|&n| self.reaction[n as usize][*d])
                            .sum::<f64>();
                    }
                }
                window += 1;
                if let Err(reason) = res {
                    end = EndState::Unstable(reason);
                    let s = self.sample(pi, &sums, window);
                    if let Some(r) = recorder.as_mut() {
                        let _ = self.record_row(*r, &s, false);
                    }
                    samples.push(s);
                    break 'phases;
                }
                if k % every == 0 || k == steps {
                    let s = self.sample(pi, &sums, window);
                    if let Some(reason) = self.passive_work_violation(&s.energy) {
                        end = EndState::Unstable(reason);
                        samples.push(s);
                        break 'phases;
                    }
                    sums.iter_mut().for_each(|v| *v = 0.0);
                    window = 0;
                    rows += 1;
                    let mut stop = false;
                    for (j, v) in s.values.iter().enumerate() {
                        peak[j] = peak[j].max(v.abs());
                    }
                    for u in &phase.until {
                        let idx =
                            |n: &str| model.measures.iter().position(|m| m.name == n).unwrap();
                        stop |= match u {
                            EndCondition::Reaches(n, v) => s.values[idx(n)].abs() >= *v,
                            EndCondition::DropsBelow(n, f) => {
                                rows >= 20 && s.values[idx(n)].abs() < f * peak[idx(n)]
                            }
                            EndCondition::Collapse(speed) => self.vmax > *speed,
                        };
                    }
                    rows_total += 1;
                    if let Some(r) = recorder.as_mut() {
                        if let Err(e) = self.record_row(*r, &s, frame_due(rows_total, s.time)) {
                            end = EndState::Error(e.to_string());
                            samples.push(s);
                            break 'phases;
                        }
                    }
                    if crate::record::INTERRUPTED.load(std::sync::atomic::Ordering::Relaxed) {
                        end = EndState::Interrupted;
                        samples.push(s);
                        break 'phases;
                    }
                    samples.push(s);
                    progress.update((before + (self.time - t0)) / total, self);
                    if stop {
                        break;
                    }
                }
            }
            before += phase.duration;
        }
        let completed = matches!(end, EndState::Completed);
        RunResult {
            measures: model.measures.iter().map(|m| m.name.clone()).collect(),
            end,
            steps: self.step,
            wall_time: clock.elapsed().as_secs_f64(),
            limit: self.limit.clone(),
            counts: self.counts(),
            joint_counts: self.model.joint_counts(),
            broken: self.joint_broken.iter().filter(|&&b| b).count(),
            contact_pairs: self.contact_pairs(),
            detections: self.detections(),
            warnings: super::checks::inertia_warnings(&model, &samples)
                .into_iter()
                .chain(super::checks::compliance_warnings(&model, &samples))
                .chain(super::checks::ringing_warnings(
                    &model,
                    &samples,
                    completed,
                    self.noise_energy,
                ))
                .chain(super::checks::overlap_warning(self.max_overlap))
                .collect(),
            block_strength: model
                .bodies
                .iter()
                .map(|b| b.name.clone())
                .zip(self.body_strength())
                .collect(),
            samples,
        }
    }

    /// Recomputes the state parts of the ledger: the strain energy, and the crushing
    /// dissipation from the compression law, `Σ w_p A0 t` over the triangles (the plastic
    /// work per volume each one has dissipated), so the balance checks the triangles too.
    pub fn refresh_energy(&mut self) {
        let tri = self.triangle_stress();
        self.refresh_energy_from(&tri);
    }

    /// [`Self::refresh_energy`] from a triangle pass already made.
    fn refresh_energy_from(&mut self, tri: &[([f64; 3], f64)]) {
        self.energy.strain = self.strain_energy_of(tri);
        self.energy.crushing = self.crushing_work();
    }

    /// The result of a model that was built but not run (`fdem check`).
    pub fn unrun_result(&self) -> RunResult {
        RunResult {
            measures: self.model.measures.iter().map(|m| m.name.clone()).collect(),
            samples: vec![],
            end: EndState::Stopped,
            steps: 0,
            wall_time: 0.0,
            limit: self.limit.clone(),
            counts: self.counts(),
            joint_counts: self.model.joint_counts(),
            broken: 0,
            contact_pairs: 0,
            detections: 0,
            warnings: vec![],
            block_strength: vec![],
        }
    }

    fn sample(&mut self, phase: usize, sums: &[f64], window: u64) -> Sample {
        // one triangle pass serves the energy ledger and the strength tracking
        let tri = self.triangle_stress();
        self.refresh_energy_from(&tri);
        self.track_strength(&tri);
        self.track_overlap();
        self.energy.joint_elastic = self.joint_elastic_energy();
        Sample {
            step: self.step,
            time: self.time,
            phase,
            values: self.measure_values(sums, window),
            energy: self.energy,
        }
    }
}

/// Piecewise-linear value of `(t, v)` samples at `t`, held constant outside them.
fn interpolate(h: &[[f64; 2]], t: f64) -> f64 {
    let k = h.partition_point(|p| p[0] <= t);
    if k == 0 {
        return h[0][1];
    }
    if k == h.len() {
        return h[k - 1][1];
    }
    let (a, b) = (h[k - 1], h[k]);
    a[1] + (b[1] - a[1]) * (t - a[0]) / (b[0] - a[0])
}
