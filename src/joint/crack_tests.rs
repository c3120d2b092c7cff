//! Tests of the crack element law and its forces.
use super::*;

fn law() -> CrackLaw {
    CrackLaw {
        penalty: 1e11,
        ..CrackLaw::new(2e6, 2.8e6, 80.0, 500.0, 0.75)
    }
}

#[test]
fn mode_one_energy_equals_gf1() {
    let l = law();
    let pt = l.point(0.02);
    let (mut w, mut st, mut prev) = (0.0, PointState::default(), 0.0);
    let n = 400_000;
    let omax = pt.op + pt.ot;
    for i in 1..=n {
        let o = omax * i as f64 / n as f64;
        let (sig, _, new) = crack_point_traction(o, 0.0, 0.02, st, &l, &pt);
        let (sig0, _, _) = crack_point_traction(prev, 0.0, 0.02, st, &l, &pt);
        w += 0.5 * (sig + sig0) * (o - prev);
        st = new;
        prev = o;
    }
    assert!((w - l.gf1).abs() < 0.002 * l.gf1, "{w}");
}

/// An element inserted at a stress `(σ, τ)` carries it at zero opening and sliding
/// (its shift added to the opening, as `crack_forces` does), the shear capped at the
/// Mohr–Coulomb limit.
#[test]
fn inserted_state_carries_the_stress_it_was_inserted_at() {
    let (l, h) = (law(), 0.02);
    let pt = l.point(h);
    for (sig, tau, expect) in [
        (0.5e6, 0.3e6, 0.3e6),
        (2e6, 0.0, 0.0),
        (-1e6, 1.5e6, 1.5e6),
        (0.0, -2.8e6, -2.8e6),
        (-1e6, 5e6, 2.8e6 + 0.75e6),
    ] {
        let st = inserted_point_state(sig, tau, &l, &pt);
        let (s2, t2, _) = crack_point_traction(st.o_shift, 0.0, h, st, &l, &pt);
        assert!((s2 - sig).abs() < 1e-6 * l.ft, "σ {s2} vs {sig}");
        assert!((t2 - expect).abs() < 1e-6 * l.fs, "τ {t2} vs {expect}");
        assert!(!point_is_intact(&st, &pt) || (sig == 0.0 && tau == 0.0));
    }
}

/// Uniform closure `o < 0` of an intact element of length h: `½ (p/h) o² h t`.
#[test]
fn stored_energy_of_uniform_closure() {
    let l = law();
    let (h, t, o) = (0.02, 0.1, -1e-7);
    let pt = l.point(h);
    // n = (u_y, −u_x) points from A down to B: B moved up by |o| closes the element
    let x = [[0.0, 0.0], [h, 0.0], [h, -o], [0.0, -o]];
    let e = crack_stored_energy(x, [PointState::default(); 3], h, &pt, t, &l);
    let expect = 0.5 * (l.penalty / h) * o * o * h * t;
    assert!((e / expect - 1.0).abs() < 1e-9, "{e} vs {expect}");
}

/// The intact path gives the general path's forces bit for bit inside the elastic
/// limits, and hands over (None) as soon as one point opens past `op` or slides past
/// the Mohr–Coulomb limit.
#[test]
fn intact_path_matches_general_path() {
    let l = law();
    let (h, t) = (0.02, 0.1);
    let pt = l.point(h);
    let mut rnd = crate::joint::random::uniform(7);
    let (mut inside, mut outside) = (0, 0);
    for _ in 0..2000 {
        let x = crate::joint::random::element(&mut rnd, h, pt.op);
        let general = crack_forces(x, [PointState::default(); 3], h, &pt, t, &l);
        let stays = general.state.iter().all(|q| point_is_intact(q, &pt));
        match intact_crack_forces(x, &pt, t, &l) {
            Some(f) => {
                assert!(stays, "intact path taken where a point left the limits");
                assert_eq!(f, general.forces);
                inside += 1;
            }
            None => {
                assert!(!stays, "intact path refused an elastic state");
                outside += 1;
            }
        }
    }
    assert!(
        inside > 100 && outside > 100,
        "{inside} inside, {outside} outside"
    );
}

#[test]
fn peak_traction_is_ft() {
    let l = law();
    let pt = l.point(0.02);
    let (sig, _, st) = crack_point_traction(pt.op, 0.0, 0.02, PointState::default(), &l, &pt);
    assert!((sig - l.ft).abs() < 1e-9 * l.ft && st.damage == 0.0);
}

/// Pure shear without compression dissipates GfII; the peak is fs.
#[test]
fn mode_two_energy_equals_gf2() {
    let l = law();
    let h = 0.02;
    let pt = l.point(h);
    let (mut st, mut w, mut prev_s, mut prev_t, mut peak) =
        (PointState::default(), 0.0, 0.0, 0.0, 0.0_f64);
    let n = 400_000;
    let smax = 1.2 * pt.st;
    for i in 1..=n {
        let s = smax * i as f64 / n as f64;
        let (_, tau, new) = crack_point_traction(0.0, s, h, st, &l, &pt);
        w += 0.5 * (tau + prev_t) * (s - prev_s);
        peak = peak.max(tau);
        st = new;
        prev_s = s;
        prev_t = tau;
    }
    assert!(st.damage >= 1.0);
    assert!((peak - l.fs).abs() < 1e-6 * l.fs, "{peak}");
    assert!((w / l.gf2 - 1.0).abs() < 0.002, "{w}");
}

/// Under compression the shear limit is fs + μ|σ|, and on reversal friction
/// opposes the new slip direction.
#[test]
fn mohr_coulomb_limit_and_reversal() {
    let l = law();
    let h = 0.02;
    let pt = l.point(h);
    let o = -1e-7;
    let sigma = 2.0 * o * l.ft / pt.op;
    let limit = l.fs + l.mu * -sigma;
    let s1 = 2.0 * limit * h / l.penalty;
    let (_, tau, st) = crack_point_traction(o, s1, h, PointState::default(), &l, &pt);
    assert!((tau - limit).abs() < 0.01 * limit, "{tau} vs {limit}");
    // reverse: the traction drops elastically and changes sign
    let back = s1 - 3.0 * limit * h / l.penalty;
    let (_, tau2, _) = crack_point_traction(o, back, h, st, &l, &pt);
    assert!(tau2 < 0.0, "{tau2}");
}

/// Under constant compression σ, the cohesion dissipates GfII0 + 106.31 N/m/MPa · |σ|,
/// and friction decays from μ0 to μr.
#[test]
fn pluijm_growth_and_friction_decay() {
    let l = CrackLaw {
        mu_residual: 0.5,
        gf2_per_pa: 106.31e-6,
        penalty: 1e11,
        ..CrackLaw::new(0.25e6, 0.35e6, 18.0, 50.0, 0.9)
    };
    let h = 0.02;
    let pt = l.point(h);
    let sigma = -0.5e6;
    let o = sigma * pt.op / (2.0 * l.ft);
    let (mut st, mut w, mut prev_s, mut prev_t) = (PointState::default(), 0.0, 0.0, 0.0);
    let mut s = 0.0;
    let mut first_mu = None;
    while st.damage < 1.0 && s < 1.0 {
        s += 1e-7;
        let (_, tau, new) = crack_point_traction(o, s, h, st, &l, &pt);
        // cohesive part of the work: traction above the current friction
        let mu = l.mu - (l.mu - l.mu_residual) * new.damage;
        first_mu.get_or_insert(mu);
        w += (0.5 * (tau + prev_t) - mu * -sigma).max(0.0) * (s - prev_s);
        st = new;
        prev_s = s;
        prev_t = tau;
    }
    let expect = 50.0 + 106.31 * 0.5;
    assert!(
        (w / expect - 1.0).abs() < 0.02,
        "cohesive work {w:.2} N/m vs {expect:.2}"
    );
    assert!((first_mu.unwrap() - 0.9).abs() < 1e-3);
    let worn = PointState {
        damage: 0.999_999,
        slip: 0.0,
        kappa: 0.0,
        o_max: 0.0,
        o_shift: 0.0,
    };
    let (_, tau_end, _) = crack_point_traction(o, 1e-3, h, worn, &l, &pt);
    assert!(
        (tau_end / (0.5 * -sigma) - 1.0).abs() < 0.01,
        "residual friction {tau_end}"
    );
}

/// After softening began, unloading and reloading in opening follow a slope of
/// 0.73 p/h, and reloading returns to the envelope.
#[test]
fn opening_unloads_at_kt_over_kc() {
    let l = law();
    let h = 0.02;
    let pt = l.point(h);
    let mut st = PointState::default();
    let o1 = pt.op + 0.3 * pt.ot;
    let n = 1000;
    for k in 1..=n {
        st = crack_point_traction(o1 * k as f64 / n as f64, 0.0, h, st, &l, &pt).2;
    }
    let (s1, _, st1) = crack_point_traction(o1, 0.0, h, st, &l, &pt);
    let d = 0.2 * s1 / (l.penalty / h);
    let (s2, _, st2) = crack_point_traction(o1 - d, 0.0, h, st1, &l, &pt);
    assert!((((s1 - s2) / d) / (l.penalty / h) - 0.73).abs() < 1e-6);
    let (s3, _, _) = crack_point_traction(o1, 0.0, h, st2, &l, &pt);
    assert!((s3 - s1).abs() < 1e-6 * s1, "reload returns to {s1}: {s3}");
    assert_eq!(st2.damage, st1.damage);
}
