//! The step of a scene whose auto blocks are not yet promoted, and its change at the first.
//!
//! Until an auto block is promoted its dormant crack elements carry nothing and its node
//! copies move as one, so it sets the step as an elastic block does. Without selective
//! mass (which already lifts the crack elements' bound), the run takes that longer step
//! until the first element wakes, then the step of full fidelity for the rest of the run;
//! the step whose position update changes Δt gives its velocity update the mean of the
//! two, `v⁺ = v⁻ + a (Δt_old + Δt_new)/2`, the central difference on uneven steps.
//!
//! The contact penalties are those full fidelity would have (capped against its step,
//! not the longer one), so contact may bound the longer step: a softer contact would
//! change the answer (the seismic wall's drift at 0.3 g grew 15 × with its penalty
//! × 0.12, `docs/method.md`).
use super::{Simulation, StepLimit};
use crate::model::Fidelity;

impl Simulation {
    /// The phases' step limits ([`Self::phase_limits`]) and, where a scene has auto
    /// blocks, no selective mass and no Δt of its own, those with every dormant element
    /// dormant and tied copies as one (at the contact penalties full fidelity set), if
    /// the step they allow is longer by more than 0.1 % (else `None`).
    pub(crate) fn step_limits(&mut self) -> (Vec<StepLimit>, Option<Vec<StepLimit>>) {
        let m = self.model.clone();
        let auto = m.bodies.iter().any(|b| b.fidelity == Fidelity::Auto);
        let plain = !(m.numerics.selective_auto || self.selective.on || m.numerics.dt.is_some());
        let full = self.phase_limits();
        if !(self.ties.on && auto && plain) {
            return (full, None);
        }
        self.bound_unpromoted = true;
        let mut early = self.phase_limits();
        self.bound_unpromoted = false;
        // the run keeps one set of penalties: those full fidelity lowered, and its note
        for (e, f) in early.iter_mut().zip(&full) {
            e.capped.clone_from(&f.capped);
        }
        let longer = early.iter().zip(&full).any(|(e, f)| e.dt > 1.001 * f.dt);
        (full, longer.then_some(early))
    }

    /// The step limits that hold now: the unpromoted ones until the first element wakes.
    pub(crate) fn limits_now(&self) -> &[StepLimit] {
        match &self.unpromoted_limits {
            Some(l) if self.step_change.is_none() => l,
            _ => &self.phase_limits,
        }
    }

    /// Once an element has woken (an auto block promoted, a crack inserted, a dormant
    /// element made intrinsic at a support), the run takes full fidelity's step from
    /// this step on; it records when.
    pub(crate) fn follow_promotions(&mut self) {
        if self.unpromoted_limits.is_none() || self.step_change.is_some() || !self.ties.woke {
            return;
        }
        let before = self.dt;
        if let Some(l) = self.phase_limits.get(self.phase) {
            (self.limit, self.dt) = (l.clone(), l.dt);
        }
        self.step_change = Some(StepChange {
            step: self.state.step,
            time_s: self.state.time,
            dt_before_s: before,
            dt_after_s: self.dt,
        });
    }

    /// Δt of each phase before the first promotion, if the run has such a step.
    pub fn unpromoted_dt(&self) -> Vec<f64> {
        (self.unpromoted_limits.iter().flatten())
            .map(|l| l.dt)
            .collect()
    }

    /// The span of this step's velocity update, `(Δt_last + Δt)/2` (s): Δt itself while
    /// the step does not change.
    #[inline(always)]
    pub(crate) fn kick_step(&self) -> f64 {
        0.5 * (self.dt_last + self.dt)
    }

    /// "; until the first promotion (then dt = 3.453e-6 s, limited by crack elements)"
    /// while the unpromoted step holds, or "".
    pub fn unpromoted_note(&self) -> String {
        match (&self.unpromoted_limits, self.phase_limits.get(self.phase)) {
            (Some(_), Some(l)) if self.step_change.is_none() => format!(
                "; until the first promotion (then dt = {:.3e} s, limited by {})",
                l.dt, l.limited_by
            ),
            _ => String::new(),
        }
    }

    /// For the step bound with tied copies: `u ← M⁻¹ K u` of the tied system, each group
    /// moving with the sum of its members' `K u` over the sum of their masses.
    pub(crate) fn tied_update(&self, ku: &[[f64; 2]], u: &mut [[f64; 2]]) {
        let t = &self.ties;
        for (i, ui) in u.iter_mut().enumerate() {
            let f = t.group_force(ku, i);
            *ui = [f[0] * t.inv_mass[i], f[1] * t.inv_mass[i]];
        }
    }
}

/// When the run's step changed at the first woken element (`summary.json`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct StepChange {
    pub step: u64,
    pub time_s: f64,
    pub dt_before_s: f64,
    pub dt_after_s: f64,
}
