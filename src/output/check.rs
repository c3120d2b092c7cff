//! `fdem check`: what a model holds and what it will cost, and a picture of its mesh.
use super::plot::register_font;
use crate::error::{FdemError, Result};
use crate::sim::Simulation;
use plotters::prelude::*;
use std::path::Path;

/// A first guess of one step's cost on one thread, `a + b E` for E elements (triangles and
/// crack elements counted alike), fitted on 2 threads to J4D on the [4, 2] grid with the
/// lumped mass (2,938 elements, 161 µs per step) and the façade (108,294 elements, 2.78 ms
/// per step), docs/performance.md; the element part is shared by the threads at 85 %
/// parallel efficiency per extra thread, the fixed part is not. It only sizes the timed
/// steps of [`timed_step_cost`]: models with selective mass or crushing cost more per
/// element (J4D on [6, 3] with β = 31: 0.5 ms per step, where it guesses 0.25 ms).
const STEP_FIXED_S: f64 = 88e-6;
const STEP_PER_ELEMENT_S: f64 = 46e-9;

/// Estimated wall time (s) of `steps` steps of a model of `elements` elements on `threads`.
pub fn run_time_estimate(steps: f64, elements: usize, threads: usize) -> f64 {
    let share = 1.0 + 0.85 * (threads.max(1) as f64 - 1.0);
    steps * (STEP_FIXED_S + STEP_PER_ELEMENT_S * elements as f64 / share)
}

/// Seconds per step of `sim` on the current pool, timed over steps from its initial state
/// (about 0.15 s of them, at least 5, after 5 untimed ones), and how many were timed;
/// None if the model went unstable. The state is stepped: time it after anything that
/// needs the initial one. The first steps have none of the crushing and contacts that
/// cracks bring, so a run's later steps can cost more: J4D to collapse took 20–22 s on
/// 2 threads where its first steps gave 13–18 s; the dry-stone wall 189 s for 190–266 s
/// (with the lumped mass it had then; on its selective mass since, one check gave 132 s
/// for a 132 s run).
pub fn timed_step_cost(sim: &mut Simulation) -> Option<(f64, u64)> {
    let elements = sim.model.tris.len() + sim.model.joints.len();
    let guess = run_time_estimate(1.0, elements, rayon::current_num_threads());
    let n = (0.15 / guess).clamp(5.0, 2000.0) as u64;
    sim.steps(5).ok()?;
    let start = std::time::Instant::now();
    sim.steps(n).ok()?;
    Some((start.elapsed().as_secs_f64() / n as f64, n))
}

/// A few lines describing the model, its time step and the expected cost: the cost per
/// step of [`timed_step_cost`] (`timed`), or the guess of [`run_time_estimate`] without it.
pub fn check_report(name: &str, sim: &Simulation, timed: Option<(f64, u64)>) -> String {
    let m = &sim.model;
    let (inside, between) = m.joint_counts();
    let duration: f64 = m.phases.iter().map(|p| p.duration).sum();
    let steps = sim.planned_steps();
    let threads = rayon::current_num_threads();
    let (seconds, basis) = match timed {
        Some((per_step, n)) => (
            steps * per_step,
            format!("from {n} timed steps of the intact model: cracks and contacts can make a run up to 1.6 × longer"),
        ),
        None => (
            run_time_estimate(steps, m.tris.len() + m.joints.len(), threads),
            "estimate".to_string(),
        ),
    };
    let l = &sim.limit;
    let auto = m
        .bodies
        .iter()
        .filter(|b| b.fidelity == crate::model::Fidelity::Auto)
        .count();
    let early = sim.unpromoted_dt();
    let auto = if auto > 0 && !early.is_empty() {
        let fewer: f64 = (m.phases.iter().zip(&early))
            .map(|(p, dt)| (p.duration / dt).ceil())
            .sum();
        format!(
            "\n{name}: {auto} of {} blocks of fidelity auto (elastic until promoted near their strength): Δt is the elastic blocks' until the first promotion and full fidelity's after it, so the run takes between {fewer:.3e} steps (about {:.0} s, if no block is promoted) and the steps above (a step costs about the same at either fidelity)",
            m.bodies.len(),
            seconds * fewer / steps
        )
    } else if auto > 0 {
        format!(
            "\n{name}: {auto} of {} blocks of fidelity auto (elastic until promoted near their strength): Δt and the steps are those of full fidelity, and so is the cost of a step within about 10 % (studies/auto_fidelity.rhai), so the estimate holds for both",
            m.bodies.len()
        )
    } else {
        String::new()
    };
    format!(
        "{name}: {} blocks, {} nodes, {} triangles, {inside} crack elements in units, {between} bonded joints\n\
         {name}: dt = {:.3e} s = {:.2} dt_crit (triangles {:.3e} s, with crack elements {:.3e} s, contact {:.3e} s; limited by {}{}{}{})\n\
         {name}: {} phases, {:.4} s simulated = {:.3e} steps; about {:.0} s on {} threads ({basis}, and a script that stops the push at collapse shorter){auto}",
        m.bodies.len(),
        m.nodes.len(),
        m.tris.len(),
        sim.dt,
        sim.dt / l.dt_crit,
        l.dt_triangles,
        l.dt_elements,
        l.dt_contact,
        l.limited_by,
        l.capped_note(),
        sim.later_phase_steps(),
        sim.unpromoted_note(),
        m.phases.len(),
        duration,
        steps,
        seconds,
        threads
    )
}

/// Draws the mesh: triangles in grey, crack elements inside units in blue, bed joints
/// in red, head joints in orange, supported nodes in green.
pub fn write_mesh_png(path: &Path, sim: &Simulation) -> Result<()> {
    register_font();
    let m = &sim.model;
    let b = crate::geometry::bounds(&m.nodes);
    let (w, h) = ((b[2] - b[0]).max(1e-9), (b[3] - b[1]).max(1e-9));
    let px = 1400.0 / w.max(h);
    let size = ((w * px) as u32 + 120, (h * px) as u32 + 120);
    let fail = |e: String| FdemError::Io {
        path: path.display().to_string(),
        source: std::io::Error::other(e),
    };
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
    let pad = 0.04 * w.max(h);
    let mut chart = ChartBuilder::on(&root)
        .caption("mesh: grey triangles, blue crack elements, red bed joints, orange head joints, green supports", ("sans-serif", 16))
        .margin(10)
        .build_cartesian_2d((b[0] - pad)..(b[2] + pad), (b[1] - pad)..(b[3] + pad))
        .map_err(|e| fail(e.to_string()))?;
    let grey = RGBColor(170, 170, 170);
    let tri_lines = m.tris.iter().map(|t| {
        let p: Vec<(f64, f64)> = t
            .iter()
            .chain(std::iter::once(&t[0]))
            .map(|&n| (m.nodes[n as usize][0], m.nodes[n as usize][1]))
            .collect();
        PathElement::new(p, grey.stroke_width(1))
    });
    chart
        .draw_series(tri_lines)
        .map_err(|e| fail(e.to_string()))?;
    let joint_lines = m.joints.iter().map(|j| {
        let (p, q) = (m.nodes[j.nodes[0] as usize], m.nodes[j.nodes[1] as usize]);
        let between = m.tri_body[j.tris[0] as usize] != m.tri_body[j.tris[1] as usize];
        let color = match (between, (q[0] - p[0]).abs() >= (q[1] - p[1]).abs()) {
            (false, _) => RGBColor(90, 140, 230).stroke_width(1),
            (true, true) => RED.stroke_width(3),
            (true, false) => RGBColor(255, 150, 0).stroke_width(3),
        };
        PathElement::new(vec![(p[0], p[1]), (q[0], q[1])], color)
    });
    chart
        .draw_series(joint_lines)
        .map_err(|e| fail(e.to_string()))?;
    let mut held = vec![false; m.nodes.len()];
    if let Some(first) = m.phases.first() {
        for mo in &first.motions {
            if mo.dof.iter().any(|d| d.is_some()) {
                mo.nodes.iter().for_each(|&n| held[n as usize] = true);
            }
        }
    }
    let dots = (0..m.nodes.len())
        .filter(|&i| held[i])
        .map(|i| Circle::new((m.nodes[i][0], m.nodes[i][1]), 3, GREEN.filled()));
    chart.draw_series(dots).map_err(|e| fail(e.to_string()))?;
    root.present().map_err(|e| fail(e.to_string()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::run_time_estimate;

    /// The fit reproduces its two 2-thread points and the runs it was not fitted to within
    /// a fifth: J4D on 1 thread (13.7–14.6 s) and the dry-stone wall (122 s).
    #[test]
    fn the_run_time_estimate_matches_measured_runs() {
        let close = |est: f64, measured: f64, tol: f64| (est / measured - 1.0).abs() < tol;
        assert!(close(run_time_estimate(60935.0, 2938, 2), 9.8, 0.05));
        assert!(close(run_time_estimate(72323.0, 108294, 2), 201.0, 0.05));
        assert!(close(run_time_estimate(60935.0, 2938, 1), 14.1, 0.2));
        assert!(close(run_time_estimate(421200.0, 7154, 2), 122.0, 0.2));
    }
}
