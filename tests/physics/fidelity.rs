//! Blocks of fidelity auto: promoted mid-run with their state carried over.
use super::common::*;
use fdem::geometry::Mesher;
use fdem::model::builder::{LoadSpec, MeasureSpec, MotionSpec, PhaseSpec, Side};
use fdem::model::{Dof, Fidelity, LoadRamp, ModelBuilder};

/// A bar 1 m × 0.05 m (E = 1 GPa, ν = 0, ρ = 1000 kg/m³, ft = 1 MPa, 20 × 2 grid) held
/// at its left end and pulled at its right end by 0.36 mm (0.36 ft) in 20 ms,
/// with the joint penalty `penalty` × E and mass damping 2000 /s (0.6 of critical for
/// its first mode: the pull is nearly quasi-static).
fn pulled_bar(fidelity: Fidelity, penalty: f64) -> ModelBuilder {
    let mut b = bar(fidelity, 20, 2);
    let (duration, stretch) = (0.02, 4e-4);
    b.support(hold(side("bar", Side::Left)));
    b.support(MotionSpec {
        nodes: side("bar", Side::Right),
        dof: [
            Some(Dof::Velocity(stretch / duration)),
            Some(Dof::Velocity(0.0)),
        ],
    });
    let mut pull = PhaseSpec::new("pull", duration);
    pull.velocity_ramp = 0.2 * duration;
    pull.mass_damping = 2000.0;
    b.phase(pull);
    b.measure(
        "force_N",
        MeasureSpec::Reaction(side("bar", Side::Right), 0),
    );
    b.numerics.penalty_factor = penalty;
    b.numerics.promote_at = 0.2;
    b.numerics.samples_per_phase = 200;
    b
}

fn run(f: Fidelity, penalty: f64) -> fdem::sim::RunResult {
    let mut s = sim(&pulled_bar(f, penalty));
    let r = s.run(&mut ());
    assert_eq!(r.end, fdem::sim::EndState::Completed);
    r
}

fn force(r: &fdem::sim::RunResult) -> Vec<f64> {
    let k = r.measures.iter().position(|m| m == "force_N").unwrap();
    r.samples.iter().map(|s| s.values[k]).collect()
}

/// `value(k)` of run `r`'s rows at time `t`, linear between its rows.
fn at_time(r: &fdem::sim::RunResult, t: f64, value: impl Fn(usize) -> f64) -> f64 {
    let s = &r.samples;
    let k = s
        .iter()
        .position(|s| s.time >= t)
        .unwrap_or(s.len() - 1)
        .max(1);
    let (t0, t1) = (s[k - 1].time, s[k].time);
    value(k - 1) + (value(k) - value(k - 1)) * ((t - t0) / (t1 - t0)).clamp(0.0, 1.0)
}

/// The auto run follows full fidelity: its largest difference (`worst`, a fraction of the
/// peak) and its energy error both under 1 %.
fn assert_follows(auto: &fdem::sim::RunResult, worst: f64) {
    assert!(
        worst < 0.01,
        "largest difference {:.3} % of the peak",
        100.0 * worst
    );
    assert!(
        auto.energy_error() < 0.01,
        "energy error {}",
        auto.energy_error()
    );
}

/// At the default penalty 10 E the crack elements make the fracturable bar softer than
/// the continuum. The auto bar is the continuum until its promotion (the elastic bar's
/// slope within 1 %), its force does not jump there (no step between
/// rows more than 1.2 × the steady increment: an element that started at zero traction
/// would let the bar drop by the penalty's compliance), and after it its slope is the
/// fracturable bar's within 2 %.
#[test]
fn a_promoted_bar_keeps_its_force_and_takes_the_fracturable_slope() {
    let (full, auto, elastic) = (
        run(Fidelity::Fracturable, 10.0),
        run(Fidelity::Auto, 10.0),
        run(Fidelity::Elastic, 10.0),
    );
    let a = force(&auto);
    let t = |k: usize| auto.samples[k].time;
    let at = auto.promotions[0].time_s;
    let cut = (0..a.len()).position(|k| t(k) >= at).unwrap();
    // the curve's count of fracturable blocks: 0 before the promotion, 1 after
    let k = auto
        .measures
        .iter()
        .position(|m| m == "fracturable_blocks")
        .unwrap();
    let count = |j: usize| auto.samples[j].values[k];
    assert!(count(cut - 1) == 0.0 && count(cut) == 1.0 && count(a.len() - 1) == 1.0);
    assert!(!full.measures.iter().any(|m| m == "fracturable_blocks"));
    // the slope of a run's force over 4 ms (one period of the bar) before the time `to`
    let slope = |r: &fdem::sim::RunResult, to: f64| {
        let (c, k) = (
            force(r),
            r.samples.iter().position(|s| s.time >= to).unwrap(),
        );
        let j = r.samples.iter().position(|s| s.time >= to - 0.004).unwrap();
        (c[k] - c[j]) / (r.samples[k].time - r.samples[j].time)
    };
    let before = slope(&auto, at) / slope(&elastic, at);
    // rows 30..cut-1 lie past the velocity ramp and its ringing
    let steady = (a[cut - 1] - a[cut - 11]) / 10.0;
    let jump =
        (cut - 2..cut + 3)
            .map(|k| (a[k + 1] - a[k]) / steady)
            .fold(f64::NAN, |m: f64, r| {
                if m.is_nan() || (r - 1.0).abs() > (m - 1.0).abs() {
                    r
                } else {
                    m
                }
            });
    let ratio = slope(&auto, 0.0199) / slope(&full, 0.0199);
    let soft = slope(&full, at) / slope(&elastic, at);
    assert!(
        soft < 0.95,
        "the fracturable bar is {soft:.3} × as stiff as the elastic one"
    );
    assert!(
        (before - 1.0).abs() < 0.01,
        "before the promotion {before:.4} × the continuum's slope"
    );
    assert!(
        (jump - 1.0).abs() < 0.2,
        "a step across the promotion of {jump:.3} × the steady one"
    );
    assert!(
        (ratio - 1.0).abs() < 0.02,
        "slope after the promotion {ratio:.4} × the fracturable bar's"
    );
}

/// An auto bar promoted half way through the pull (at 0.2 ft of its 0.36 ft) gives the
/// curve of the bar fracturable from the start within 1 % of the peak force at every row:
/// each crack element starts with the traction its triangles carried, so the force does
/// not jump at the promotion, and the energy ledger still balances (measured: 0.05 % of the
/// peak at most, energy error 2e-5; at this penalty an element started at zero traction
/// passes too, which the test above does not let through). The rows are compared at the
/// same times (the crack elements at the held ends stay intrinsic, so they set Δt before
/// the promotion too, but less of it than all of them).
#[test]
fn a_bar_promoted_mid_run_follows_the_fracturable_bar() {
    let (full, auto) = (
        run(Fidelity::Fracturable, 1000.0),
        run(Fidelity::Auto, 1000.0),
    );
    assert_eq!(auto.auto_blocks, 1);
    assert_eq!(auto.promotions.len(), 1, "{:?}", auto.promotions);
    let p = &auto.promotions[0];
    assert!(
        (0.4..0.65).contains(&(p.time_s / 0.02)),
        "promoted at {} s, {} {}",
        p.time_s,
        p.mode,
        p.ratio
    );
    assert!((p.ratio - 0.2).abs() < 0.02, "{p:?}");
    let b = force(&full);
    let peak = b.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let worst = (auto.samples.iter().zip(force(&auto)))
        .map(|(s, x)| (x - at_time(&full, s.time, |k| b[k])).abs() / peak)
        .fold(0.0, f64::max);
    // the continuum's E A / L times the end's travel, v (T − ramp/2) = 0.36 mm
    assert!(
        (peak / (1e9 * 0.005 * 3.6e-4) - 1.0).abs() < 0.05,
        "peak {peak} N"
    );
    assert_follows(&auto, worst);
}

/// A free bar (no supports) stretched by equal and opposite end pressures that rise to
/// 0.36 ft in 20 ms (mass damping 2000 /s), penalty 1000 E. Until its promotion at 0.2 ft
/// the auto bar's elements bound the step as the elastic bar's do (the bound of its tied
/// copies is the continuum's within 0.5 %, measured 0.09 %; without the ties it would be
/// a lone triangle's, far shorter), and its own contact bound at full fidelity's penalty
/// (the elastic bar's cap lowers it; auto keeps full fidelity's), so it steps more than
/// 3 × longer than the fracturable bar (measured 12 ×, contact-bound), and from the step of
/// its promotion at the fracturable bar's (the velocity update of that step spans the
/// mean of the two). Its elongation follows the fracturable bar's within 1 % of the
/// largest at every row (compared at the same times; measured 0.11 %) and its energy
/// balances.
#[test]
fn an_unpromoted_bar_takes_the_elastic_step_and_the_full_one_at_promotion() {
    let free_bar = |f: Fidelity| {
        let mut b = bar(f, 20, 2);
        let sigma = 0.36 * b.solids[0].crack.ft;
        let mut pull = PhaseSpec::new("pull", 0.02);
        for s in [Side::Left, Side::Right] {
            let on = side("bar", s);
            let l = b.load(
                LoadSpec::Pressure {
                    on,
                    pressure: -sigma,
                },
                0.0,
            );
            pull.ramps.push(LoadRamp {
                load: l,
                to: 1.0,
                over: 0.02,
            });
        }
        pull.mass_damping = 2000.0;
        b.phase(pull);
        for (name, s) in [("left_m", Side::Left), ("right_m", Side::Right)] {
            b.measure(name, MeasureSpec::Displacement(side("bar", s), 0));
        }
        b.numerics.penalty_factor = 1000.0;
        b.numerics.promote_at = 0.2;
        b.numerics.samples_per_phase = 200;
        let mut s = sim(&b);
        let bounds = (s.limit.clone(), s.unpromoted_limits.clone());
        let r = s.run(&mut ());
        assert_eq!(r.end, fdem::sim::EndState::Completed);
        (r, bounds)
    };
    let ((full, full_bound), (auto, auto_bound), (_, elastic_bound)) = (
        free_bar(Fidelity::Fracturable),
        free_bar(Fidelity::Auto),
        free_bar(Fidelity::Elastic),
    );
    assert_eq!(auto.promotions.len(), 1, "{:?}", auto.promotions);
    let change = auto.step_change.expect("the step changes at the promotion");
    let early = &auto_bound.1.expect("an unpromoted step")[0];
    assert!(
        (early.dt_elements / elastic_bound.0.dt_elements - 1.0).abs() < 5e-3,
        "unpromoted elements' bound {:.4e} s, the elastic bar's {:.4e} s",
        early.dt_elements,
        elastic_bound.0.dt_elements
    );
    // the bar's own contact bound at full fidelity's penalty (the elastic bar's is lowered)
    assert_eq!(early.dt_contact, full_bound.0.dt_contact);
    assert!(elastic_bound.0.dt_contact > full_bound.0.dt_contact);
    assert_eq!(
        early.dt_crit,
        early.dt_elements.min(early.dt_contact),
        "{early:?}"
    );
    assert!(full_bound.1.is_none());
    assert!(
        change.dt_before_s == auto.unpromoted_dt[0]
            && change.dt_before_s > 3.0 * change.dt_after_s
            && change.dt_after_s == full.limit.dt,
        "{change:?}, the fracturable bar's Δt {:.4e} s",
        full.limit.dt
    );
    assert_eq!(change.step, auto.promotions[0].step);
    assert!(full.step_change.is_none() && full.unpromoted_dt.is_empty());
    let stretch =
        |r: &fdem::sim::RunResult, k: usize| r.samples[k].values[1] - r.samples[k].values[0];
    let peak = (0..full.samples.len())
        .map(|k| stretch(&full, k))
        .fold(0.0, f64::max);
    // E = 1 GPa, L = 1 m: 0.36 MPa stretches the bar by 0.36 mm
    assert!(
        (peak / 3.6e-4 - 1.0).abs() < 0.05,
        "peak elongation {peak} m"
    );
    let worst = (0..auto.samples.len())
        .map(|k| {
            let t = auto.samples[k].time;
            (stretch(&auto, k) - at_time(&full, t, |j| stretch(&full, j))).abs() / peak
        })
        .fold(0.0, f64::max);
    assert_follows(&auto, worst);
}

/// Bad input: fidelity auto on a material without a finite strength (a script cannot make
/// one: `ft` must be finite there), and a promotion threshold outside (0, 1].
#[test]
fn auto_needs_a_strength_and_a_threshold_in_range() {
    let mut b = pulled_bar(Fidelity::Auto, 10.0);
    b.solids[0].crack.ft = f64::INFINITY;
    let e = b.build().unwrap_err().to_string();
    assert!(
        e.contains("block `bar`: fidelity auto needs a material with a finite strength"),
        "{e}"
    );
    for k in [0.0, 1.5, f64::NAN] {
        let mut b = pulled_bar(Fidelity::Auto, 10.0);
        b.numerics.promote_at = k;
        let e = b.build().unwrap_err().to_string();
        assert!(
            e.contains("promote_at") && e.contains("must lie in (0, 1]"),
            "{e}"
        );
    }
}

/// A promotion leaves the run bit-identical for any thread count, with selective mass too:
/// a finer auto bar (100 × 4 grid, selective mass β = 3) pulled through its promotion on
/// 1 and 3 threads gives the same rows and the same final positions, bit for bit.
#[test]
fn promotion_is_bit_identical_for_any_thread_count() {
    let run = |threads: usize| {
        on_threads(threads, || {
            let mut b = pulled_bar(Fidelity::Auto, 10.0);
            b.blocks[0].mesher = Mesher::Grid { nx: 100, ny: 4 };
            b.numerics.selective_mass = 3.0;
            let mut s = sim(&b);
            let r = s.run(&mut ());
            assert_eq!(r.promotions.len(), 1);
            (force(&r), s.state.x.clone())
        })
    };
    let (one, three) = (run(1), run(3));
    assert!(one
        .0
        .iter()
        .zip(&three.0)
        .all(|(a, b)| a.to_bits() == b.to_bits()));
    assert!(one.1 == three.1, "positions differ between 1 and 3 threads");
}
