//! A semicircular arch of rigid voussoirs on fixed springings, run by fdem: does it
//! stand under its own weight (and a horizontal acceleration `λ g`)? Bisection on the
//! thickness or on λ finds the limit, to compare with [`super::limit`].
use super::limit::voussoir_outline;
use super::scene::{body, solid};
use crate::fem::Orthotropic;
use crate::geometry::{Mesher, Polygon};
use crate::model::builder::{BlockSpec, LoadSpec, MotionSpec, PhaseSpec};
use crate::model::{Dof, Fidelity, ModelBuilder};
use crate::Simulation;
use std::sync::Arc;

const G: f64 = 9.81;

/// One arch run: mean radius `radius`, thickness `thickness`, `voussoirs` equal
/// voussoirs with radial joints, under gravity `g` down and `lambda · g` along +x.
#[derive(Clone, Debug)]
pub struct ArchCase {
    pub radius: f64,
    pub thickness: f64,
    pub voussoirs: usize,
    pub lambda: f64,
    /// Element size of the voussoirs as a share of the thickness.
    pub size_share: f64,
    /// The loads grow from 0 over this time (s), so that they do not strike the arch.
    pub ramp: f64,
    /// How long the arch is watched after the ramp (s).
    pub duration: f64,
    /// A voussoir that moves more than this share of the thickness has collapsed.
    pub collapse_share: f64,
    pub numerics: crate::model::Numerics,
}

/// What an arch run measured.
#[derive(Clone, Copy, Debug)]
pub struct ArchOutcome {
    pub stands: bool,
    /// The largest displacement of a voussoir's node at the end, or when it fell (m).
    pub displacement: f64,
    /// When the collapse was seen (s), or the duration.
    pub time: f64,
    pub steps: u64,
    pub wall_time: f64,
}

impl ArchCase {
    pub fn new(thickness_ratio: f64, voussoirs: usize, lambda: f64) -> Self {
        ArchCase {
            radius: 1.0,
            thickness: thickness_ratio,
            voussoirs,
            lambda,
            size_share: 1.0,
            ramp: 0.3,
            duration: 1.0,
            collapse_share: 0.25,
            numerics: Default::default(),
        }
    }

    /// The scene: the voussoirs on two held springing blocks.
    pub fn builder(&self) -> ModelBuilder {
        let (r, t, n) = (self.radius, self.thickness, self.voussoirs);
        let (r_in, r_out) = (r - 0.5 * t, r + 0.5 * t);
        let mut m = ModelBuilder::new();
        m.numerics = self.numerics.clone();
        m.solid(solid(
            "stone",
            2400.0,
            Orthotropic::isotropic(10e9, 0.2),
            0.8,
        ));
        let size = self.size_share * t;
        let block = |name: String, outline: Polygon| {
            BlockSpec::new(
                &name,
                outline,
                "stone",
                Fidelity::Rigid,
                Mesher::Delaunay { size },
                1.0,
            )
        };
        for (k, x) in [(0, r_in), (1, -r_out)] {
            m.block(block(
                format!("springing{k}"),
                Polygon::rectangle(x, -t, t, t),
            ));
        }
        let chords = (2.0 * (r_out * std::f64::consts::PI / n as f64) / size)
            .ceil()
            .max(2.0) as usize;
        for k in 0..n {
            let a = |j: usize| std::f64::consts::PI * j as f64 / n as f64;
            let outline = voussoir_outline(r_in, r_out, a(k), a(k + 1), chords);
            m.block(block(format!("v{k}"), Polygon::new(outline)));
        }
        let held = Some(Dof::Velocity(0.0));
        for k in 0..2 {
            m.support(MotionSpec {
                nodes: body(&format!("springing{k}")),
                dof: [held, held],
            });
        }
        // the factor is ramped by `run`, step by step
        m.load(LoadSpec::Gravity([self.lambda * G, -G]), 0.0);
        m.phase(PhaseSpec::new("stand", self.ramp + self.duration));
        m
    }

    /// Runs the arch until it falls or the duration ends.
    pub fn run(&self) -> crate::Result<ArchOutcome> {
        let clock = std::time::Instant::now();
        let model = Arc::new(self.builder().build()?);
        let mut sim = Simulation::new(model)?;
        sim.begin_phase(0);
        let nodes: Vec<usize> = sim
            .model
            .bodies
            .iter()
            .filter(|b| b.name.starts_with('v'))
            .flat_map(|b| b.nodes.start as usize..b.nodes.end as usize)
            .collect();
        let limit = self.collapse_share * self.thickness;
        let steps = ((self.ramp + self.duration) / sim.dt).ceil() as u64;
        let moved = |sim: &Simulation| {
            nodes
                .iter()
                .map(|&i| {
                    let (x, x0) = (sim.state.x[i], sim.model.nodes[i]);
                    (x[0] - x0[0]).hypot(x[1] - x0[1])
                })
                .fold(0.0, f64::max)
        };
        let mut displacement = 0.0;
        for k in 0..steps {
            let factor = (sim.state.time / self.ramp).min(1.0);
            if sim.loading.load_factor[0] != factor {
                sim.loading.load_factor[0] = factor;
                sim.loading.apply_load_factors(&sim.model);
            }
            sim.step().map_err(crate::FdemError::Invalid)?;
            if k % 200 == 0 || k + 1 == steps {
                displacement = moved(&sim);
                if displacement > limit {
                    break;
                }
            }
        }
        Ok(ArchOutcome {
            stands: displacement <= limit,
            displacement,
            time: sim.state.time,
            steps: sim.state.step,
            wall_time: clock.elapsed().as_secs_f64(),
        })
    }
}

/// The bracket a search ends with, and every run `(value, outcome)` it made.
pub type Search = ([f64; 2], Vec<(f64, ArchOutcome)>);

/// A search for the value where the arch turns from falling to standing (`stands_above`:
/// it stands above the limit, as with the thickness) or from standing to falling (as
/// with λ), in `[lo, hi]`: each of `rounds` rounds runs two values at the thirds of the
/// bracket at once and keeps the third where the answer changes. The bracket at the end
/// and every run.
pub fn trisect(
    mut lo: f64,
    mut hi: f64,
    rounds: usize,
    stands_above: bool,
    run: impl Fn(f64) -> crate::Result<ArchOutcome> + Sync,
) -> crate::Result<Search> {
    let mut runs = vec![];
    for _ in 0..rounds {
        let values = [lo + (hi - lo) / 3.0, lo + 2.0 * (hi - lo) / 3.0];
        let outcomes = super::page::run_all(&values, |&v| run(v))?;
        let (a, b) = (outcomes[0], outcomes[1]);
        (lo, hi) = match (a.stands == stands_above, b.stands == stands_above) {
            (true, _) => (lo, values[0]),
            (false, true) => (values[0], values[1]),
            (false, false) => (values[1], hi),
        };
        runs.extend(values.into_iter().zip([a, b]));
    }
    Ok(([lo, hi], runs))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One run from the environment (T, N, LAMBDA, DUR), printed.
    #[test]
    #[ignore]
    fn one_arch() {
        let env = super::super::scene::env_or;
        let mut c = ArchCase::new(env("T", 0.12), env("N", 20.0) as usize, env("LAMBDA", 0.0));
        c.duration = env("DUR", c.duration);
        c.ramp = env("RAMP", c.ramp);
        c.size_share = env("SIZE", c.size_share);
        c.numerics.contact_penalty_factor = env("CP", c.numerics.contact_penalty_factor);
        println!("{:?}", c.run().unwrap());
    }
}
