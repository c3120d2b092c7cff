//! Runs the phases of a model: boundary-condition changes, load ramps, curve rows, end
//! conditions, and what the sinks receive.
use super::run::{EndState, RunResult, Sample};
use super::sink::{Frame, FrameRate, Row, RunOptions, Sink, Status};
use super::Simulation;
use crate::model::{EndCondition, MeasureKind, Phase};

/// The run's bookkeeping between steps: rows so far, how it ends, when frames are due.
struct Runner<'a> {
    sink: &'a mut dyn Sink,
    opts: &'a RunOptions<'a>,
    samples: Vec<Sample>,
    end: EndState,
    rows_total: usize,
    last_frame: f64,
    phase_stops: Vec<(String, String, f64)>,
}

/// Reaction sums of the measures since the last row, and the phase's running peaks.
struct Window {
    sums: Vec<f64>,
    steps: u64,
    peak: Vec<f64>,
    rows: usize,
}

impl Simulation {
    /// Runs every phase of the model, reporting to `sink`. Stops early on an end condition
    /// or instability.
    pub fn run(&mut self, sink: &mut dyn Sink) -> RunResult {
        self.run_with(sink, &RunOptions::default())
    }

    /// Runs every phase: the sink receives the topology, every curve row, the frames that
    /// `opts.frames` asks for and progress; it is finished however the run ends.
    pub fn run_with(&mut self, sink: &mut dyn Sink, opts: &RunOptions) -> RunResult {
        let timed = std::env::var_os("FDEM_STAGE_TIMES").is_some();
        if timed && self.clock.is_none() {
            self.time_stages();
        }
        let mut runner = Runner {
            sink,
            opts,
            samples: vec![],
            end: EndState::Completed,
            rows_total: 0,
            last_frame: self.state.time,
            phase_stops: vec![],
        };
        let mut result = super::team::with_team(|| runner.run_phases(self));
        if let (true, Some(c)) = (timed, &self.clock) {
            eprint!("stage times (FDEM_STAGE_TIMES):\n{}", c.report());
        }
        let sink = runner.sink;
        let closing = if sink.wants_frames() {
            self.send_frame(sink)
        } else {
            Ok(())
        }
        .and_then(|_| sink.finish());
        if let (Err(e), EndState::Completed | EndState::Stopped) = (closing, &result.end) {
            result.end = EndState::Error(e.to_string());
        }
        result
    }

    /// Starts phase `p`: its boundary-condition changes and mass damping.
    pub(crate) fn start_phase(&mut self, p: usize) {
        let model = self.model.clone();
        let phase = &model.phases[p];
        if let Some(s) = self.loading.phase_start.get_mut(p) {
            *s = self.state.time;
        }
        self.phase = p;
        if let Some(l) = self.limits_now().get(p) {
            (self.limit, self.dt) = (l.clone(), l.dt);
        }
        for m in &phase.motions {
            for &n in &m.nodes {
                for d in 0..2 {
                    if let Some(dof) = m.dof[d] {
                        self.set_dof(n, d, dof);
                    }
                }
            }
        }
        self.loading.mass_damping = phase.mass_damping;
        self.loading.stiffness_damping = phase.stiffness_damping;
        self.loading.list_histories();
        let (m, a) = (&*self.model, &self.arrays);
        self.contacts.set_inertia(m, a, &self.loading.prescribed);
        // a support that made a dormant element intrinsic ends the unpromoted step
        self.follow_promotions();
    }

    fn measure_values(&self, reaction_sum: &[f64], window: u64) -> Vec<f64> {
        let x = &self.state.x;
        self.model
            .measures
            .iter()
            .enumerate()
            .map(|(k, m)| match &m.kind {
                MeasureKind::Reaction(..) => reaction_sum[k] / window.max(1) as f64,
                MeasureKind::JointWork(ids) => self.joint_work_of(ids),
                MeasureKind::FracturableBlocks => self.ties.promotions.len() as f64,
                MeasureKind::Displacement(nodes, d) => {
                    nodes
                        .iter()
                        .map(|&n| x[n as usize][*d] - self.model.nodes[n as usize][*d])
                        .sum::<f64>()
                        / nodes.len() as f64
                }
            })
            .collect()
    }

    fn send_frame(&self, sink: &mut dyn Sink) -> crate::Result<()> {
        let stress: Vec<[f64; 3]> = self.triangle_stress().into_iter().map(|(s, _)| s).collect();
        let c = &self.contacts;
        let contact: Vec<[f64; 2]> = (0..self.state.x.len())
            .map(|i| super::arrays::gather(&c.slot_start, &c.slots, &c.forces, i))
            .collect();
        let st = &self.state;
        let fidelity = self.fidelity_now();
        sink.frame(&Frame {
            step: st.step,
            time: st.time,
            positions: &st.x,
            joint_state: &st.joint_state,
            broken: &st.joint_broken,
            stress: &stress,
            compression: &st.tri_plastic,
            contact: &contact,
            fidelity: &fidelity,
        })
    }

    /// Each block's fidelity now, as [`Frame::fidelity`] codes.
    pub fn fidelity_now(&self) -> Vec<u8> {
        use super::sink::{FIDELITY_ELASTIC, FIDELITY_FRACTURABLE, FIDELITY_RIGID};
        use crate::model::Fidelity;
        let mut out: Vec<u8> = (self.model.bodies.iter())
            .map(|b| match b.fidelity {
                Fidelity::Rigid => FIDELITY_RIGID,
                Fidelity::Elastic | Fidelity::Auto => FIDELITY_ELASTIC,
                Fidelity::Fracturable => FIDELITY_FRACTURABLE,
            })
            .collect();
        for p in &self.ties.promotions {
            out[p.block as usize] = FIDELITY_FRACTURABLE;
        }
        out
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
        self.ledger.energy.strain = self.strain_energy_of(tri);
        self.ledger.energy.crushing = self.crushing_work();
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
            phase_dt: self.phase_limits.iter().map(|l| l.dt).collect(),
            counts: self.counts(),
            joint_counts: self.model.joint_counts(),
            broken: 0,
            inserted: 0,
            auto_blocks: self.ties.promoted().1,
            promotions: vec![],
            unpromoted_dt: self.unpromoted_dt(),
            step_change: None,
            contact_pairs: 0,
            detections: 0,
            phase_stops: vec![],
            warnings: vec![],
            block_strength: vec![],
        }
    }

    fn sample(&mut self, phase: usize, sums: &[f64], window: u64) -> Sample {
        // one triangle pass serves the energy ledger and the strength tracking
        let tri = self.triangle_stress();
        self.refresh_energy_from(&tri);
        self.ledger.track_strength(&self.model, &self.arrays, &tri);
        self.ledger
            .track_overlap(&self.model, &self.arrays, &self.contacts);
        self.ledger.energy.joint_elastic = self.joint_elastic_energy();
        Sample {
            step: self.state.step,
            time: self.state.time,
            phase,
            values: self.measure_values(sums, window),
            energy: self.ledger.energy,
        }
    }

    /// Sets the velocity factor and the load factors of phase time `tau` (s).
    fn ramp(&mut self, phase: &Phase, tau: f64, from: &[f64]) {
        self.loading.velocity_factor = if phase.velocity_ramp > 0.0 {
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
                self.loading.load_factor[r.load] = from[r.load] + (r.to - from[r.load]) * s;
            }
            self.loading.apply_load_factors(&self.model);
        }
    }
}

impl Runner<'_> {
    /// Sends a row (and a frame, if asked) to the sink.
    fn send_row(&mut self, sim: &Simulation, s: &Sample, frame: bool) -> crate::Result<()> {
        let row = Row {
            sample: s,
            measures: &sim.model.measures,
            dt: sim.dt,
        };
        self.sink.row(&row)?;
        if frame {
            sim.send_frame(self.sink)?;
        }
        Ok(())
    }

    /// Ends the run with `end` at the current state: its last row is kept and sent.
    fn stop(&mut self, sim: &mut Simulation, end: EndState, phase: usize, w: &Window) {
        self.end = end;
        let s = sim.sample(phase, &w.sums, w.steps);
        let _ = self.send_row(sim, &s, false);
        self.samples.push(s);
    }

    fn frame_due(&mut self, time: f64) -> bool {
        match self.opts.frames {
            FrameRate::Rows(n) => self.rows_total.is_multiple_of(n.max(1)),
            FrameRate::PerSecond(f) => {
                let due = time - self.last_frame >= 1.0 / f;
                if due {
                    self.last_frame = time;
                }
                due
            }
        }
    }

    fn run_phases(&mut self, sim: &mut Simulation) -> RunResult {
        let clock = std::time::Instant::now();
        let model = sim.model.clone();
        let total: f64 = model.phases.iter().map(|p| p.duration).sum();
        let nm = model.measures.len();
        let frames = self.sink.wants_frames();
        let opened = self.sink.topology(&model).and_then(|_| {
            if frames {
                sim.send_frame(self.sink)
            } else {
                Ok(())
            }
        });
        if let Err(e) = opened {
            self.end = EndState::Error(e.to_string());
        }
        let mut before = 0.0;
        'phases: for (pi, phase) in model.phases.iter().enumerate() {
            sim.start_phase(pi);
            let t0 = sim.state.time;
            let from: Vec<f64> = sim.loading.load_factor.clone();
            let mut steps = (phase.duration / sim.dt).ceil() as u64;
            let mut every = (steps / model.numerics.samples_per_phase.max(1) as u64).max(1);
            let (mut k, mut since_row) = (0, 0);
            let mut w = Window {
                sums: vec![0.0; nm],
                steps: 0,
                peak: vec![0.0_f64; nm],
                rows: 0,
            };
            while k < steps {
                k += 1;
                since_row += 1;
                sim.ramp(phase, sim.state.time - t0, &from);
                // the interrupt flag is looked at every 64 steps, so a run stops within
                // milliseconds even between curve rows
                let interrupted = k % 64 == 0 && self.opts.interrupted();
                if interrupted || self.opts.max_steps.is_some_and(|m| sim.state.step >= m) {
                    let end = if interrupted {
                        EndState::Interrupted
                    } else {
                        EndState::Stopped
                    };
                    self.stop(sim, end, pi, &w);
                    break 'phases;
                }
                if !sim.loading.history_dofs.is_empty() {
                    // records follow the analysis clock: one that spans several phases
                    // plays on, it does not restart with each
                    let t = sim.state.time + 0.5 * sim.dt;
                    sim.loading.follow_histories(&model, t);
                }
                let dt = sim.dt;
                let res = sim.step();
                if sim.dt != dt {
                    // the step changed (the first promotion): the phase keeps its end time
                    // and its rows their spacing in time
                    let left = t0 + phase.duration - sim.state.time;
                    steps = k + (left / sim.dt).ceil().max(0.0) as u64;
                    every = ((every as f64 * dt / sim.dt).round() as u64).max(1);
                }
                for (j, m) in model.measures.iter().enumerate() {
                    if let MeasureKind::Reaction(nodes, d) = &m.kind {
                        w.sums[j] += nodes
                            .iter()
                            .map(|&n| sim.state.reaction[n as usize][*d])
                            .sum::<f64>();
                    }
                }
                w.steps += 1;
                if let Err(reason) = res {
                    self.stop(sim, EndState::Unstable(reason), pi, &w);
                    break 'phases;
                }
                if since_row >= every || k == steps {
                    since_row = 0;
                    let s = sim.sample(pi, &w.sums, w.steps);
                    if let Some(reason) = sim.passive_work_violation(&s.energy) {
                        self.end = EndState::Unstable(reason);
                        let _ = self.send_row(sim, &s, false);
                        self.samples.push(s);
                        break 'phases;
                    }
                    w.sums.iter_mut().for_each(|v| *v = 0.0);
                    w.steps = 0;
                    w.rows += 1;
                    for (j, v) in s.values.iter().enumerate() {
                        w.peak[j] = w.peak[j].max(v.abs());
                    }
                    let stop = phase.until.iter().find(|u| {
                        let idx =
                            |n: &str| model.measures.iter().position(|m| m.name == n).unwrap();
                        match u {
                            EndCondition::Reaches(n, v) => s.values[idx(n)].abs() >= *v,
                            EndCondition::DropsBelow(n, f) => {
                                w.rows >= 20 && s.values[idx(n)].abs() < f * w.peak[idx(n)]
                            }
                            EndCondition::Collapse(speed) => sim.state.vmax > *speed,
                        }
                    });
                    self.rows_total += 1;
                    let frame = frames && self.frame_due(s.time);
                    if let Err(e) = self.send_row(sim, &s, frame) {
                        self.end = EndState::Error(e.to_string());
                        self.samples.push(s);
                        break 'phases;
                    }
                    if self.opts.interrupted() {
                        self.end = EndState::Interrupted;
                        self.samples.push(s);
                        break 'phases;
                    }
                    self.samples.push(s);
                    self.sink.progress(&Status {
                        fraction: (before + (sim.state.time - t0)) / total,
                        step: sim.state.step,
                        time: sim.state.time,
                        contact_pairs: sim.contact_pairs(),
                        promoted: sim.ties.promoted(),
                    });
                    if let Some(u) = stop {
                        self.phase_stops
                            .push((phase.name.clone(), u.describe(), sim.state.time));
                        break;
                    }
                }
            }
            before += phase.duration;
        }
        self.result(sim, clock.elapsed().as_secs_f64())
    }

    /// The run's result: rows, end state, counts and the checks' warnings.
    fn result(&mut self, sim: &Simulation, wall_time: f64) -> RunResult {
        let model = &sim.model;
        let samples = std::mem::take(&mut self.samples);
        let completed = matches!(self.end, EndState::Completed);
        let checks = super::checks::inertia_warnings(model, &samples)
            .into_iter()
            .chain(super::checks::compliance_warnings(model, &samples))
            .chain(super::checks::ringing_warnings(
                model,
                &samples,
                completed,
                sim.ledger.noise_energy,
            ))
            .chain(super::checks::overlap_warning(sim.ledger.max_overlap));
        RunResult {
            measures: model.measures.iter().map(|m| m.name.clone()).collect(),
            end: self.end.clone(),
            steps: sim.state.step,
            wall_time,
            limit: sim.limit.clone(),
            phase_dt: sim.phase_limits.iter().map(|l| l.dt).collect(),
            counts: sim.counts(),
            joint_counts: model.joint_counts(),
            broken: sim.state.broken_count(),
            inserted: sim.state.inserted_count(),
            auto_blocks: sim.ties.promoted().1,
            promotions: sim.ties.promotions.clone(),
            unpromoted_dt: sim.unpromoted_dt(),
            step_change: sim.step_change,
            contact_pairs: sim.contact_pairs(),
            detections: sim.detections(),
            phase_stops: std::mem::take(&mut self.phase_stops),
            warnings: checks.collect(),
            block_strength: model
                .bodies
                .iter()
                .map(|b| b.name.clone())
                .zip(sim.body_strength())
                .collect(),
            samples,
        }
    }
}
