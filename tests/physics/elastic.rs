//! Constant-strain triangles: patch test, rigid rotation, axial vibration of a bar.
use super::common::*;
use fdem::geometry::{Mesher, Polygon};
use fdem::model::builder::Side;
use fdem::model::{Fidelity, ModelBuilder};

fn square(fidelity: Fidelity) -> ModelBuilder {
    let mut b = ModelBuilder::new();
    b.solid(solid("s", 10e9, 0.25, 2000.0));
    let poly = Polygon::new(vec![
        [0.0, 0.0],
        [0.3, 0.0],
        [0.35, 0.2],
        [0.1, 0.3],
        [-0.05, 0.15],
    ]);
    b.block(block(
        "p",
        poly,
        "s",
        fidelity,
        Mesher::Delaunay { size: 0.05 },
    ));
    b
}

/// A uniform strain imposed on every node is reproduced exactly in every triangle,
/// and interior nodes are in equilibrium.
#[test]
fn patch_test_reproduces_uniform_strain() {
    let mut s = sim(&square(Fidelity::Elastic));
    let (ex, ey, gxy) = (1e-4, -3e-5, 4e-5);
    for (x, x0) in s.state.x.iter_mut().zip(&s.model.nodes) {
        *x = [
            x0[0] * (1.0 + ex) + 0.5 * gxy * x0[1],
            x0[1] * (1.0 + ey) + 0.5 * gxy * x0[0],
        ];
    }
    let law = fdem::fem::Orthotropic::isotropic(10e9, 0.25);
    let expect = law.stress([ex, ey, 0.5 * gxy]);
    // small-strain stress of the co-rotational element differs from Hooke's at second order
    for (st, _) in s.triangle_stress() {
        for k in 0..3 {
            assert!(
                (st[k] - expect[k]).abs() < 2e-4 * expect[0].abs(),
                "{st:?} vs {expect:?}"
            );
        }
    }
    let f = s.internal_forces();
    let scale = expect[0].abs() * 0.05 * 0.1;
    let outline = s.model.nodes.iter().enumerate().filter(|(_, p)| {
        let poly = Polygon::new(vec![
            [0.0, 0.0],
            [0.3, 0.0],
            [0.35, 0.2],
            [0.1, 0.3],
            [-0.05, 0.15],
        ]);
        let inset = |q: [f64; 2]| poly.contains(q);
        let d = 1e-3;
        !(inset([p[0] + d, p[1]])
            && inset([p[0] - d, p[1]])
            && inset([p[0], p[1] + d])
            && inset([p[0], p[1] - d]))
    });
    let boundary: std::collections::HashSet<usize> = outline.map(|(i, _)| i).collect();
    let mut interior = 0;
    for (i, fi) in f.iter().enumerate() {
        if !boundary.contains(&i) {
            interior += 1;
            assert!(fi[0].hypot(fi[1]) < 1e-6 * scale, "node {i}: {fi:?}");
        }
    }
    assert!(interior > 5);
}

/// A large rigid rotation of a fracturable block gives no force in triangles or crack elements.
#[test]
fn rigid_rotation_is_stress_free() {
    let mut s = sim(&square(Fidelity::Fracturable));
    let th: f64 = 1.1;
    for (x, x0) in s.state.x.iter_mut().zip(&s.model.nodes) {
        *x = [
            th.cos() * x0[0] - th.sin() * x0[1] + 2.0,
            th.sin() * x0[0] + th.cos() * x0[1] - 1.0,
        ];
    }
    let f = s.internal_forces();
    // a force scale: E · thickness · 1e-9 m of stretch
    let scale = 10e9 * 0.1 * 1e-9;
    for (i, fi) in f.iter().enumerate() {
        assert!(fi[0].hypot(fi[1]) < scale, "node {i}: {fi:?}");
    }
    for (st, e) in s.triangle_stress() {
        assert!(
            st.iter().all(|v| v.abs() < 1.0) && e.abs() < 1e-12,
            "{st:?}"
        );
    }
}

/// A fixed–free bar 1 m × 0.05 m (E = 1 GPa, ν = 0, ρ = 1000 kg/m³, 40 × 2 grid), held
/// at its left end, with one free phase of 1 s and the joint penalty `penalty` × E.
fn fixed_free_bar(fidelity: Fidelity, penalty: f64) -> ModelBuilder {
    let mut b = bar(fidelity, 40, 2);
    b.support(hold(side("bar", Side::Left)));
    b.phase(fdem::model::builder::PhaseSpec::new("free", 1.0));
    b.numerics.penalty_factor = penalty;
    b
}

/// First axial period of a fixed–free bar, 4L/c, and the step Δt of the run.
fn bar_period(fidelity: Fidelity, penalty: f64, insert: bool, beta: f64) -> (f64, f64, f64) {
    // the bar of fixed_free_bar
    let (l, e, rho): (f64, f64, f64) = (1.0, 1e9, 1000.0);
    let mut b = fixed_free_bar(fidelity, penalty);
    b.numerics.insert_unit_cracks = insert;
    b.numerics.selective_mass = beta;
    b.numerics.dt_safety = 0.5;
    let mut s = sim(&b);
    s.begin_phase(0);
    // first mode shape u = A sin(π X / 2L)
    let a = 1e-5;
    for (x, x0) in s.state.x.iter_mut().zip(&s.model.nodes) {
        x[0] = x0[0] + a * (std::f64::consts::PI * x0[0] / (2.0 * l)).sin();
    }
    let tip: Vec<usize> = (0..s.state.x.len())
        .filter(|&i| (s.model.nodes[i][0] - l).abs() < 1e-9)
        .collect();
    let u = |s: &fdem::Simulation| {
        tip.iter().map(|&i| s.state.x[i][0] - l).sum::<f64>() / tip.len() as f64
    };
    let mut crossings = vec![];
    let mut prev = u(&s);
    let expected = 4.0 * l / (e / rho).sqrt();
    while crossings.len() < 7 && s.state.time < 5.0 * expected {
        s.step().unwrap();
        let now = u(&s);
        if prev > 0.0 && now <= 0.0 || prev < 0.0 && now >= 0.0 {
            crossings.push(s.state.time - s.dt * now / (now - prev));
        }
        prev = now;
    }
    let period = (crossings[6] - crossings[0]) / 3.0;
    (period, expected, s.dt)
}

/// Fixed–free bar: first axial period 4L/c, c = sqrt(E/ρ) (ν = 0).
#[test]
fn bar_first_mode_period_matches_4l_over_c() {
    let (t, expect, _) = bar_period(Fidelity::Elastic, 10.0, false, 0.0);
    assert!(
        (t / expect - 1.0).abs() < 0.01,
        "period {t:.6e} s, expected {expect:.6e} s"
    );
}

/// With crack elements in every edge the bar is softened by the joint penalty only:
/// with p = 1000 E the period stays within 1 %.
#[test]
fn fracturable_bar_period_with_stiff_penalty() {
    let (t, expect, _) = bar_period(Fidelity::Fracturable, 1000.0, false, 0.0);
    assert!(
        (t / expect - 1.0).abs() < 0.01,
        "period {t:.6e} s, expected {expect:.6e} s"
    );
}

/// With crack elements inserted on demand the fracturable bar below its strength is the
/// continuum: at the default penalty p = 10 E its period is the elastic bar's within
/// 0.3 % (measured +0.18 %: the crack elements at the held end stay intrinsic), while
/// crack elements elastic from the start lengthen it by 9.4 %.
#[test]
fn inserted_cracks_leave_a_bar_as_stiff_as_the_continuum() {
    let (elastic, expect, _) = bar_period(Fidelity::Elastic, 10.0, false, 0.0);
    let (inserted, ..) = bar_period(Fidelity::Fracturable, 10.0, true, 0.0);
    let (intrinsic, ..) = bar_period(Fidelity::Fracturable, 10.0, false, 0.0);
    eprintln!(
        "bar periods over 4L/c: elastic {:.5}, inserted {:.5}, intrinsic {:.5}",
        elastic / expect,
        inserted / expect,
        intrinsic / expect
    );
    // the column of crack elements at the held end stays intrinsic (its nodes are held)
    assert!(
        (inserted / elastic - 1.0).abs() < 3e-3,
        "inserted {inserted:.6e} s vs elastic {elastic:.6e} s"
    );
    assert!(
        intrinsic / elastic - 1.0 > 5e-3,
        "intrinsic {intrinsic:.6e} s vs elastic {elastic:.6e} s"
    );
}

/// Selective mass scaling leaves the low mode alone and lifts the step that the crack
/// elements' penalty sets: the fracturable bar at p = 1000 E keeps its first period within
/// 1 % of 4L/c with β = 3 (the mode moves the node copies together), and Δt doubles:
/// the relative motion of the copies carries 4 × its mass, also at the held end, whose
/// copies share their groups with the held nodes (measured 2.000 ×; the power iteration
/// estimates each Δt to about 1e-6).
#[test]
fn selective_mass_keeps_the_bar_period_and_lifts_the_step() {
    let (lumped, expect, dt0) = bar_period(Fidelity::Fracturable, 1000.0, false, 0.0);
    let (selective, _, dt3) = bar_period(Fidelity::Fracturable, 1000.0, false, 3.0);
    eprintln!(
        "bar periods over 4L/c: lumped {:.5}, selective {:.5}; Δt {dt0:.3e} → {dt3:.3e} s",
        lumped / expect,
        selective / expect
    );
    assert!(
        (selective / expect - 1.0).abs() < 0.01,
        "period {selective:.6e} s, expected {expect:.6e} s"
    );
    assert!(
        (selective / lumped - 1.0).abs() < 1e-3,
        "selective {selective:.6e} s vs lumped {lumped:.6e} s"
    );
    assert!((dt3 / dt0 - 2.0).abs() < 2e-3, "Δt {dt0:.3e} → {dt3:.3e} s");
}

/// `selective_mass: "auto"` on a fracturable bar whose crack elements (40 E) set Δt:
/// it takes the first β of the ladder 3, 7, 15, … at which the triangles set Δt, and the
/// β below it on the ladder still leaves the crack elements in charge.
#[test]
fn automatic_selective_mass_takes_the_first_beta_that_frees_the_step() {
    let limit = |beta: f64, auto: bool| {
        let mut b = fixed_free_bar(Fidelity::Fracturable, 40.0);
        (b.numerics.selective_mass, b.numerics.selective_auto) = (beta, auto);
        sim(&b).limit
    };
    let auto = limit(3.0, true);
    let chosen = auto.selective_mass_chosen.expect("auto reports its β");
    let below = (chosen - 1.0) / 2.0;
    eprintln!(
        "auto: β = {chosen}, Δt_crit {:.4e} s ({}); β = {below}: {}",
        auto.dt_crit,
        auto.limited_by,
        limit(below, false).limited_by
    );
    assert!(
        [7.0, 15.0, 31.0, 63.0, 127.0, 255.0].contains(&chosen),
        "β = {chosen}"
    );
    assert_eq!(auto.limited_by, "triangles");
    assert_eq!(limit(below, false).limited_by, "crack elements");
    let fixed = limit(chosen, false);
    assert_eq!(
        (fixed.dt_crit, fixed.selective_mass_chosen),
        (auto.dt_crit, None)
    );
}

/// Golden check of the co-rotational CST against an independent nalgebra formulation
/// (polar decomposition by SVD), on random triangles and large deformations.
#[test]
fn cst_matches_svd_polar_decomposition() {
    use nalgebra::{Matrix2, Vector2};
    let law = fdem::fem::Orthotropic::new(7.52e9, 3.96e9, 0.09, 2.0e9);
    let mut seed = 7u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut checked = 0;
    for _ in 0..200 {
        let x0 = [[rnd(), rnd()], [1.0 + rnd(), rnd()], [rnd(), 1.0 + rnd()]];
        let Some(r) = fdem::fem::cst_reference(x0) else {
            continue;
        };
        checked += 1;
        let th = 3.0 * rnd();
        let stretch = Matrix2::new(1.0 + 0.01 * rnd(), 0.01 * rnd(), 0.0, 1.0 + 0.01 * rnd());
        let rot = Matrix2::new(th.cos(), -th.sin(), th.sin(), th.cos());
        let f = rot * stretch;
        let x: Vec<[f64; 2]> = x0
            .iter()
            .map(|p| {
                let q = f * Vector2::new(p[0], p[1]);
                [q.x + 0.3, q.y - 0.2]
            })
            .collect();
        let out = fdem::fem::cst_forces(
            [x[0], x[1], x[2]],
            [[0.0; 2]; 3],
            &r,
            &law,
            0.1,
            0.0,
            0.0,
            None,
            Default::default(),
        );
        // reference: F = U Σ Vᵀ, R = U Vᵀ, U_s = V Σ Vᵀ
        let svd = f.svd(true, true);
        let (u, vt) = (svd.u.unwrap(), svd.v_t.unwrap());
        let mut rr = u * vt;
        let mut us = vt.transpose() * Matrix2::from_diagonal(&svd.singular_values) * vt;
        if rr.determinant() < 0.0 {
            let flip = Matrix2::new(1.0, 0.0, 0.0, -1.0);
            rr = u * flip * vt;
            us = vt.transpose() * flip * Matrix2::from_diagonal(&svd.singular_values) * vt;
        }
        let eps = us - Matrix2::identity();
        let t = law.stress([eps[(0, 0)], eps[(1, 1)], eps[(0, 1)]]);
        let tm = Matrix2::new(t[0], t[2], t[2], t[1]);
        let p = rr * tm;
        let dm = Matrix2::new(
            x0[1][0] - x0[0][0],
            x0[2][0] - x0[0][0],
            x0[1][1] - x0[0][1],
            x0[2][1] - x0[0][1],
        );
        let dmi = dm.try_inverse().unwrap();
        let g1 = Vector2::new(dmi[(0, 0)], dmi[(0, 1)]);
        let g2 = Vector2::new(dmi[(1, 0)], dmi[(1, 1)]);
        let a0 = 0.5 * dm.determinant();
        let f1 = -0.1 * a0 * p * g1;
        let f2 = -0.1 * a0 * p * g2;
        let scale = 1e-2 * 7.52e9 * 0.1 * a0;
        for (got, want) in [
            (out.forces[2], f1.x),
            (out.forces[3], f1.y),
            (out.forces[4], f2.x),
            (out.forces[5], f2.y),
        ] {
            assert!((got - want).abs() < 1e-9 * scale, "{got} vs {want}");
        }
    }
    assert!(checked > 150, "{checked}");
}

/// A cantilever of CSTs converges to Timoshenko's tip deflection from below (the
/// triangles lock in bending): 0.860 of it with 4 layers and 0.960 with 8 (measured
/// by `fdem verify --only statics`; 16 layers give 0.989).
#[test]
fn a_cantilever_converges_to_timoshenko_from_below() {
    let coarse = fdem::verify::statics::cantilever(4).unwrap();
    let fine = fdem::verify::statics::cantilever(8).unwrap();
    let (a, b) = (
        coarse.deflection / coarse.timoshenko,
        fine.deflection / fine.timoshenko,
    );
    assert!(
        (a - 0.860).abs() < 0.005 && (b - 0.960).abs() < 0.005,
        "{a} {b}"
    );
}
