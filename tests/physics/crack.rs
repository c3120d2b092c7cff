//! Crack elements in a mesh: traction–separation in tension and the energy it absorbs.
use super::common::*;
use fdem::geometry::{Mesher, Polygon};
use fdem::model::builder::{MeasureSpec, MotionSpec, PhaseSpec, Selector, Side};
use fdem::model::{Dof, Fidelity, JointKind, ModelBuilder};

/// Two cells stacked and pulled apart: peak traction ft, absorbed work GfI per area.
#[test]
fn mode_one_crack_peaks_at_ft_and_absorbs_gf1() {
    let (ft, gf1, w, t) = (1e6, 50.0, 0.1, 0.1);
    let mut b = ModelBuilder::new();
    let mut m = solid("s", 10e9, 0.0, 2000.0);
    m.crack.ft = ft;
    m.crack.fs = 3.0 * ft;
    m.crack.gf1 = gf1;
    m.crack.gf2 = 10.0 * gf1;
    b.solid(m);
    b.block(block(
        "bar",
        Polygon::rectangle(0.0, 0.0, w, 0.2),
        "s",
        Fidelity::Fracturable,
        Mesher::Grid { nx: 1, ny: 2 },
    ));
    let ot = gf1 / (fdem::joint::SOFTENING_INTEGRAL * ft);
    let speed = 0.02;
    b.support(hold(side("bar", Side::Bottom)));
    b.support(MotionSpec {
        nodes: side("bar", Side::Top),
        dof: [Some(Dof::Velocity(0.0)), Some(Dof::Velocity(speed))],
    });
    let mut pull = PhaseSpec::new("pull", 1.2 * ot / speed);
    pull.velocity_ramp = 0.1 * ot / speed;
    pull.mass_damping = 1000.0;
    b.phase(pull);
    b.measure("force_N", MeasureSpec::Reaction(side("bar", Side::Top), 1));
    b.numerics.samples_per_phase = 2000;
    let mut s = sim(&b);
    let r = s.run(&mut ());
    assert_eq!(r.end, fdem::sim::EndState::Completed);
    let peak = r.peak("force_N").unwrap();
    let area = w * t;
    assert!(
        s.state.joint_broken.iter().any(|&b| b),
        "the crack must break"
    );
    assert!(
        (peak / (ft * area) - 1.0).abs() < 0.02,
        "peak traction {:.4e} Pa vs ft {ft:e}",
        peak / area
    );
    let absorbed = s.ledger.energy.joint / area;
    assert!(
        (absorbed / gf1 - 1.0).abs() < 0.02,
        "absorbed {absorbed:.3} N/m vs GfI {gf1}"
    );
}

/// A unit bonded to a base by a mortar bed joint, pre-compressed and slid three element
/// lengths: the peak is the Mohr–Coulomb strength (c + μσ)·A, the residual the friction
/// μσ·A all along the slide, the work above the residual GfII(σ)·A with van der Pluijm's
/// GfII(σ) = GfII0 + 106.31 N/m per MPa, and the unit does not rise (no dilation).
#[test]
fn bed_joint_slides_at_mohr_coulomb_then_friction() {
    use fdem::model::builder::LoadSpec;
    let (c, mu, sigma, l, t) = (0.35e6, 0.75, 0.3e6, 0.2, 0.1);
    let (gf2, gf2_per_mpa) = (125.0, 106.31);
    let mut b = ModelBuilder::new();
    let mut unit = solid("unit", 7.5e9, 0.1, 1800.0);
    unit.friction = mu;
    unit.damping_ratio = 0.05;
    b.solid(unit);
    let mut mortar = solid("mortar", 7.5e9, 0.1, 1800.0);
    mortar.crack.ft = 0.25e6;
    mortar.crack.fs = c;
    mortar.crack.gf1 = 18.0;
    mortar.crack.gf2 = gf2;
    mortar.crack.gf2_per_pa = gf2_per_mpa * 1e-6;
    mortar.crack.mu = mu;
    mortar.crack.mu_residual = mu;
    b.solid(mortar);
    let mut base = block(
        "base",
        Polygon::rectangle(-0.05, -0.05, 0.4, 0.05),
        "unit",
        Fidelity::Elastic,
        Mesher::Delaunay { size: 0.025 },
    );
    base.group = Some("wall".into());
    let mut brick = block(
        "brick",
        Polygon::rectangle(0.0, 0.0, l, 0.05),
        "unit",
        Fidelity::Elastic,
        Mesher::Delaunay { size: 0.025 },
    );
    brick.group = Some("wall".into());
    b.block(base);
    b.block(brick);
    b.bond("wall", "mortar", "mortar");
    b.support(hold(on("base")));
    let p = b.load(
        LoadSpec::Pressure {
            on: side("brick", Side::Top),
            pressure: sigma,
        },
        0.0,
    );
    let mut pre = PhaseSpec::new("precompress", 0.004);
    pre.ramps.push(fdem::model::LoadRamp {
        load: p,
        to: 1.0,
        over: 0.002,
    });
    pre.mass_damping = 500.0;
    b.phase(pre);
    // 75 mm: three lengths of the 25 mm elements
    let (slide, speed) = (0.075, 0.2);
    let mut push = PhaseSpec::new("slide", slide / speed);
    push.motions.push(MotionSpec {
        nodes: on("brick"),
        dof: [Some(Dof::Velocity(speed)), None],
    });
    push.velocity_ramp = 0.002;
    push.mass_damping = 100.0;
    b.phase(push);
    b.measure("force_N", MeasureSpec::Reaction(on("brick"), 0));
    b.measure("slip_m", MeasureSpec::Displacement(on("brick"), 0));
    b.measure("lift_m", MeasureSpec::Displacement(on("brick"), 1));
    b.numerics.samples_per_phase = 1500;
    let mut s = sim(&b);
    let r = s.run(&mut ());
    assert_eq!(r.end, fdem::sim::EndState::Completed);
    let area = l * t;
    let peak = r.peak("force_N").unwrap().abs();
    let expect = (c + mu * sigma) * area;
    assert!(
        (peak / expect - 1.0).abs() < 0.05,
        "peak {peak:.0} N vs (c + μσ)A = {expect:.0} N"
    );
    let (f, x, y) = (
        r.column("force_N").unwrap(),
        r.column("slip_m").unwrap(),
        r.column("lift_m").unwrap(),
    );
    let friction = mu * sigma * area;
    // the residual over every third of the slide past the softening
    for third in 1..3 {
        let (a, z) = (third as f64 * slide / 3.0, (third + 1) as f64 * slide / 3.0);
        let v: Vec<f64> = (0..f.len())
            .filter(|&k| x[k] > a && x[k] <= z)
            .map(|k| f[k].abs())
            .collect();
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        assert!(
            (mean / friction - 1.0).abs() < 0.03,
            "residual {mean:.0} N over {:.0}–{:.0} mm vs μσA = {friction:.0} N",
            a * 1e3,
            z * 1e3
        );
    }
    // work above the residual: the cohesion's fracture energy at this compression
    let mut work = 0.0;
    for k in 1..f.len() {
        if x[k] > 0.0 && x[k - 1] >= 0.0 {
            work += 0.5 * (f[k].abs() + f[k - 1].abs() - 2.0 * friction) * (x[k] - x[k - 1]);
        }
    }
    let gf2_sigma = gf2 + gf2_per_mpa * sigma * 1e-6;
    eprintln!(
        "bed joint: peak {:.3} (c + μσ)A, work above the residual {:.3} GfII(σ)A",
        peak / expect,
        work / (gf2_sigma * area)
    );
    assert!(
        (work / (gf2_sigma * area) - 1.0).abs() < 0.10,
        "work above the residual {:.2} J vs GfII(σ) A = {:.2} J",
        work,
        gf2_sigma * area
    );
    // no dilation: the unit's height after the slide is that before it (within 2 µm)
    let start = x.iter().position(|&v| v > 1e-6).unwrap_or(0);
    let rise = y[y.len() - 1] - y[start];
    eprintln!("bed joint: rise over the slide {:.3} µm", rise * 1e6);
    assert!(rise.abs() < 2e-6, "the unit rose by {:.2} µm", rise * 1e6);
    assert!(
        s.state.joint_broken.iter().all(|&b| b),
        "the bed joint has failed along its length"
    );
}

/// Bed joints (horizontal) and head joints (vertical) of a bond take their own materials.
#[test]
fn bed_and_head_joints_take_their_own_materials() {
    let mut b = ModelBuilder::new();
    for name in ["unit", "bed", "head"] {
        b.solid(solid(name, 7.5e9, 0.1, 1800.0));
    }
    for (name, x, y) in [("a", 0.0, 0.0), ("b", 0.2, 0.0), ("c", 0.1, 0.05)] {
        let mut blk = block(
            name,
            Polygon::rectangle(x, y, 0.2, 0.05),
            "unit",
            Fidelity::Fracturable,
            Mesher::Delaunay { size: 0.03 },
        );
        blk.group = Some("wall".into());
        b.block(blk);
    }
    b.bond("wall", "bed", "head");
    let m = b.build().unwrap();
    let id = |n: &str| m.solids.iter().position(|s| s.name == n).unwrap() as u32;
    let (mut bed, mut head) = (0.0, 0.0);
    for j in &m.joints {
        let (ba, bb) = (
            m.tri_body[j.tris[0] as usize],
            m.tri_body[j.tris[1] as usize],
        );
        if ba == bb {
            assert_eq!(j.solid, id("unit"));
            continue;
        }
        let (p, q) = (m.nodes[j.nodes[0] as usize], m.nodes[j.nodes[1] as usize]);
        if (q[1] - p[1]).abs() < 1e-12 {
            assert_eq!(j.solid, id("bed"));
            bed += j.length;
        } else {
            assert_eq!(j.solid, id("head"));
            head += j.length;
        }
    }
    // the bed joint under c spans 0.2 m, the head joint between a and b 0.05 m
    assert!(
        (bed - 0.2).abs() < 1e-9 && (head - 0.05).abs() < 1e-9,
        "bed {bed} head {head}"
    );
}

/// A mortar bed joint between two bonded units, pulled apart: it absorbs GfI per area.
#[test]
fn bonded_interface_in_tension_absorbs_gf1() {
    let (ft, gf1, w, t) = (0.25e6, 18.0, 0.1, 0.1);
    let mut b = ModelBuilder::new();
    b.solid(solid("unit", 7.5e9, 0.0, 1800.0));
    let mut mortar = solid("mortar", 7.5e9, 0.0, 1800.0);
    mortar.crack = fdem::joint::CrackLaw::new(ft, 0.35e6, gf1, 125.0, 0.75);
    b.solid(mortar);
    for (name, y) in [("low", 0.0), ("high", 0.05)] {
        let mut blk = block(
            name,
            Polygon::rectangle(0.0, y, w, 0.05),
            "unit",
            Fidelity::Elastic,
            Mesher::Delaunay { size: 0.03 },
        );
        blk.group = Some("wall".into());
        b.block(blk);
    }
    b.bond("wall", "mortar", "mortar");
    let ot = gf1 / (fdem::joint::SOFTENING_INTEGRAL * ft);
    let speed = 0.01;
    b.support(hold(on("low")));
    b.support(MotionSpec {
        nodes: on("high"),
        dof: [Some(Dof::Velocity(0.0)), Some(Dof::Velocity(speed))],
    });
    let mut pull = PhaseSpec::new("pull", 1.2 * ot / speed);
    pull.velocity_ramp = 0.1 * ot / speed;
    b.phase(pull);
    b.measure("force_N", MeasureSpec::Reaction(on("high"), 1));
    let mut s = sim(&b);
    let r = s.run(&mut ());
    assert_eq!(r.end, fdem::sim::EndState::Completed);
    assert!(s.state.joint_broken.iter().all(|&b| b));
    let peak = r.peak("force_N").unwrap();
    assert!(
        (peak / (ft * w * t) - 1.0).abs() < 0.02,
        "peak {:.4e} Pa",
        peak / (w * t)
    );
    let absorbed = s.ledger.energy.joint / (w * t);
    assert!(
        (absorbed / gf1 - 1.0).abs() < 0.02,
        "absorbed {absorbed:.3} N/m vs GfI {gf1}"
    );
}

/// A fracturable bar 0.2 × 0.05 m (20 × 5 grid) pulled apart along x at `speed` (m/s),
/// cracking everywhere or only on `lines`, its crack elements intrinsic (`insert` None)
/// or inserted at a fraction of their strength; returns the simulation after the run.
fn pulled_bar(
    speed: f64,
    lines: Option<Vec<[[f64; 2]; 2]>>,
    insert: Option<f64>,
    beta: f64,
) -> (fdem::Simulation, f64) {
    let (ft, l) = (2e6, 0.2);
    let mut b = ModelBuilder::new();
    let mut m = solid("unit", 7.5e9, 0.0, 1800.0);
    m.crack.ft = ft;
    m.crack.fs = 1.4 * ft;
    m.crack.gf1 = 80.0;
    m.crack.gf2 = 500.0;
    m.damping_ratio = 0.05;
    b.solid(m);
    let mut bar = block(
        "bar",
        Polygon::rectangle(0.0, 0.0, l, 0.05),
        "unit",
        Fidelity::Fracturable,
        Mesher::Grid { nx: 20, ny: 5 },
    );
    bar.crack_lines = lines;
    b.block(bar);
    b.numerics.insert_unit_cracks = insert.is_some();
    b.numerics.insert_at = insert.unwrap_or(1.0);
    b.numerics.selective_mass = beta;
    b.support(MotionSpec {
        nodes: side("bar", Side::Left),
        dof: [Some(Dof::Velocity(0.0)), None],
    });
    b.support(hold(node_at("bar", 0.0, 0.0)));
    let travel = l * ft / 7.5e9 + 0.4e-3;
    let mut pull = PhaseSpec::new("pull", travel / speed);
    pull.motions.push(MotionSpec {
        nodes: side("bar", Side::Right),
        dof: [Some(Dof::Velocity(speed)), None],
    });
    pull.velocity_ramp = 0.05 * travel / speed;
    b.phase(pull);
    b.measure(
        "force_N",
        MeasureSpec::Reaction(side("bar", Side::Right), 0),
    );
    let mut s = sim(&b);
    let r = s.run(&mut ());
    assert_eq!(r.end, fdem::sim::EndState::Completed);
    let peak = r.peak("force_N").unwrap().abs();
    (s, peak)
}

/// The bar cracking everywhere (19 columns of crack elements) forms one crack; the
/// columns that do not open still soften a little before the unloading reaches them, so
/// the absorbed work exceeds GfI by an amount that falls with the loading rate (measured
/// 1.84, 1.25, 1.15 and 1.07 GfI at 0.1, 0.02, 0.005 and 0.001 m/s). At 5 mm/s it must
/// stay within 20 % of GfI and one column break.
#[test]
fn a_unit_split_in_tension_absorbs_about_gf1_when_pulled_slowly() {
    let (s, peak) = pulled_bar(0.005, None, None, 0.0);
    let area = 0.05 * 0.1;
    let broken = s.state.joint_broken.iter().filter(|&&b| b).count();
    assert_eq!(broken, 5, "one column of five crack elements breaks");
    let ratio = s.ledger.energy.joint / (80.0 * area);
    eprintln!("unit split at 5 mm/s: absorbed {ratio:.3} GfI");
    assert!(ratio > 0.97 && ratio < 1.2, "absorbed {ratio:.3} × GfI");
    assert!(
        (peak / area / 2e6 - 1.0).abs() < 0.02,
        "peak {peak:.4e} N vs ft"
    );
}

/// The same split with selective mass scaling (β = 3): the node copies' groups split as
/// the column breaks, and the bar still peaks at ft, absorbs about GfI, breaks one
/// column and balances its energy, kinetic energy of the relative motion included.
#[test]
fn a_unit_split_with_selective_mass_absorbs_about_gf1() {
    let (s, peak) = pulled_bar(0.005, None, None, 3.0);
    let area = 0.05 * 0.1;
    let broken = s.state.joint_broken.iter().filter(|&&b| b).count();
    let ratio = s.ledger.energy.joint / (80.0 * area);
    let balance = s.ledger.energy.balance_error();
    eprintln!("unit split, β = 3: absorbed {ratio:.3} GfI, {broken} broken, balance {balance:.2e}");
    assert_eq!(broken, 5, "one column of five crack elements breaks");
    assert!(ratio > 0.97 && ratio < 1.2, "absorbed {ratio:.3} × GfI");
    assert!(
        (peak / area / 2e6 - 1.0).abs() < 0.02,
        "peak {peak:.4e} N vs ft"
    );
    assert!(balance.abs() < 0.01, "energy balance {balance:.3e}");
}

/// A node prescribed through `Simulation::set_dof`, which no phase of the model names,
/// constrains its selective-mass group as a phase's motion does: the bar pulled at its
/// right end that way follows the run whose phase prescribes the same pull bit for bit.
#[test]
fn a_node_prescribed_later_constrains_its_group_like_a_phase() {
    let bar = |pull_in_phase: bool| {
        let mut b = ModelBuilder::new();
        let mut m = solid("unit", 7.5e9, 0.0, 1800.0);
        m.crack.ft = 2e6;
        b.solid(m);
        b.block(block(
            "bar",
            Polygon::rectangle(0.0, 0.0, 0.2, 0.05),
            "unit",
            Fidelity::Fracturable,
            Mesher::Grid { nx: 8, ny: 2 },
        ));
        b.numerics.selective_mass = 3.0;
        // one Δt for both: the phase's own bound would hold its pulled end
        b.numerics.dt = Some(2e-7);
        b.support(hold(side("bar", Side::Left)));
        let mut pull = PhaseSpec::new("pull", 1.0);
        if pull_in_phase {
            pull.motions.push(MotionSpec {
                nodes: side("bar", Side::Right),
                dof: [Some(Dof::Velocity(0.01)), None],
            });
        }
        b.phase(pull);
        let mut s = sim(&b);
        s.begin_phase(0);
        if !pull_in_phase {
            let right: Vec<u32> = (0..s.model.nodes.len() as u32)
                .filter(|&n| (s.model.nodes[n as usize][0] - 0.2).abs() < 1e-9)
                .collect();
            for n in right {
                s.set_dof(n, 0, Dof::Velocity(0.01));
            }
        }
        s.steps(2000).unwrap();
        s
    };
    let (by_phase, later) = (bar(true), bar(false));
    assert!(
        by_phase.state.x.iter().any(|p| p[0] > 0.2 + 1e-7),
        "the bar is pulled"
    );
    assert_eq!(by_phase.state.x, later.state.x);
    // the ledger's strain energy is booked at curve rows; stepping by hand, book it here
    let mut e = later.ledger.energy;
    e.strain = later.strain_energy();
    let balance = e.balance_error();
    eprintln!("prescribed later: energy balance {balance:.2e}");
    assert!(balance.abs() < 1e-3, "energy balance {balance:.3e}");
}

/// The same bar with one crack line, its middle: the two halves share their nodes, the
/// five crack elements on the line are the only ones, and even pulled 20 times faster
/// (0.1 m/s, where cracking everywhere absorbs 1.84 GfI) it absorbs GfI; pulled at
/// 5 mm/s it peaks at ft (at 0.1 m/s the bar's inertia adds 8 % to the reaction).
#[test]
fn a_bar_with_one_crack_line_absorbs_gf1_at_any_rate() {
    let line = || Some(vec![[[0.1, 0.0], [0.1, 0.05]]]);
    let (slow, peak) = pulled_bar(0.005, line(), None, 0.0);
    let area = 0.05 * 0.1;
    assert!(
        (peak / area / 2e6 - 1.0).abs() < 0.02,
        "peak {peak:.4e} N vs ft"
    );
    let slow_ratio = slow.ledger.energy.joint / (80.0 * area);
    assert!(
        (slow_ratio - 1.0).abs() < 0.03,
        "absorbed {slow_ratio:.4} × GfI at 5 mm/s"
    );
    let (s, _) = pulled_bar(0.1, line(), None, 0.0);
    let m = &s.model;
    assert_eq!(m.joints.len(), 5);
    // each half a 10 × 5 grid of shared nodes
    assert_eq!(m.nodes.len(), 2 * 11 * 6);
    assert!(m.joints.iter().all(|j| {
        let (p, q) = (m.nodes[j.nodes[0] as usize], m.nodes[j.nodes[1] as usize]);
        (p[0] - 0.1).abs() < 1e-12 && (q[0] - 0.1).abs() < 1e-12
    }));
    assert!(s.state.joint_broken.iter().all(|&b| b));
    let ratio = s.ledger.energy.joint / (80.0 * area);
    eprintln!("one crack line: absorbed {slow_ratio:.4} GfI at 5 mm/s, {ratio:.4} GfI at 0.1 m/s");
    assert!((ratio - 1.0).abs() < 0.03, "absorbed {ratio:.4} × GfI");
}

/// The bar cracking everywhere with its crack elements inserted on demand. Under its
/// uniform stress most edges of the vertical columns reach ft within a few steps and are
/// inserted at the peak of their curve; one column breaks, and the others unload, giving
/// back the pre-peak elastic energy ⅔ ft op that an inserted element never stored
/// (0.9 % of GfI each here). Measured: 0.956 GfI at 5 mm/s and 1.66 GfI at 0.1 m/s,
/// against 1.15 and 1.84 with every crack element elastic from the start.
#[test]
fn an_inserted_unit_split_breaks_one_column_and_absorbs_about_gf1() {
    let area = 0.05 * 0.1;
    for (speed, low, high) in [(0.005, 0.93, 1.03), (0.1, 1.0, 1.75)] {
        let (s, peak) = pulled_bar(speed, None, Some(1.0), 0.0);
        let broken = s.state.joint_broken.iter().filter(|&&b| b).count();
        let ratio = s.ledger.energy.joint / (80.0 * area);
        let inserted = (s.state.joint_state.iter())
            .filter(|p| p[1].o_shift != 0.0 || p[1].slip != 0.0)
            .count();
        eprintln!(
            "inserted split at {speed} m/s: absorbed {ratio:.4} GfI, {broken} broken, {inserted} inserted, peak {:.4} ft",
            peak / area / 2e6
        );
        assert_eq!(
            broken, 5,
            "one column of five crack elements breaks at {speed} m/s"
        );
        assert!(
            s.state.inserted_count() >= inserted,
            "every element taking part was inserted"
        );
        assert!(
            ratio > low && ratio < high,
            "absorbed {ratio:.4} × GfI at {speed} m/s"
        );
        assert!(
            (peak / area / 2e6 - 1.0).abs() < 0.03,
            "peak {peak:.4e} N vs ft"
        );
        assert!(
            s.ledger.energy.balance_error().abs() < 0.01,
            "energy balance"
        );
    }
}

/// Inserted at half their strength (`insert_at` 0.5), the crack elements of the bar start
/// on their curve with the traction they take over, so the bar still splits at ft, in one
/// column, and the energy balances; more elements take part than at the strength (110
/// against 93), and they absorb 1.119 GfI, between the 0.956 of insertion at ft and the
/// 1.15 of elements elastic from the start: each stores its curve above half the strength.
#[test]
fn inserting_at_half_the_strength_still_splits_the_bar_at_its_strength() {
    let area = 0.05 * 0.1;
    let taking_part = |s: &fdem::Simulation| {
        (s.state.joint_state.iter())
            .filter(|p| p[1].o_shift != 0.0 || p[1].slip != 0.0)
            .count()
    };
    let (full, _) = pulled_bar(0.005, None, Some(1.0), 0.0);
    let (s, peak) = pulled_bar(0.005, None, Some(0.5), 0.0);
    let broken = s.state.joint_broken.iter().filter(|&&b| b).count();
    let ratio = s.ledger.energy.joint / (80.0 * area);
    eprintln!(
        "inserted at 0.5 ft: absorbed {ratio:.4} GfI, {broken} broken, {} inserted against {} at ft, peak {:.4} ft",
        taking_part(&s),
        taking_part(&full),
        peak / area / 2e6
    );
    assert_eq!(broken, 5, "one column of five crack elements breaks");
    assert!(
        (peak / area / 2e6 - 1.0).abs() < 0.03,
        "peak {peak:.4e} N vs ft"
    );
    assert!(ratio > 1.0 && ratio < 1.17, "absorbed {ratio:.4} × GfI");
    assert!(
        taking_part(&s) > taking_part(&full),
        "more take part below the strength"
    );
    assert!(
        s.ledger.energy.balance_error().abs() < 0.01,
        "energy balance"
    );
}

/// A crack line off every mesh edge is refused with the block's name.
#[test]
fn a_crack_line_off_the_mesh_is_refused() {
    let mut b = ModelBuilder::new();
    b.solid(solid("unit", 7.5e9, 0.0, 1800.0));
    let mut bar = block(
        "bar",
        Polygon::rectangle(0.0, 0.0, 0.2, 0.05),
        "unit",
        Fidelity::Fracturable,
        Mesher::Grid { nx: 20, ny: 5 },
    );
    bar.crack_lines = Some(vec![[[0.105, 0.0], [0.105, 0.05]]]);
    b.block(bar);
    b.phase(PhaseSpec::new("rest", 1e-3));
    let e = b.build().unwrap_err().to_string();
    assert!(
        e.contains("block `bar`") && e.contains("lies on no edge"),
        "{e}"
    );
}

/// Work measures by kind: two fracturable units side by side under a third, bonded; the
/// left one held, the right one pulled away by its right side and the top one lifted and
/// slid by its top. The bed,
/// head and unit shares add up to all crack elements, and those to the ledger's joint
/// work, which books the same forces and velocities node by node (rounding apart); a
/// selection counts only the crack elements it touches.
#[test]
fn joint_work_measures_split_the_ledger_by_kind() {
    let mut b = ModelBuilder::new();
    b.solid(solid("unit", 7.5e9, 0.0, 1800.0));
    let mut mortar = solid("mortar", 7.5e9, 0.0, 1800.0);
    mortar.crack = fdem::joint::CrackLaw::new(0.25e6, 0.35e6, 18.0, 125.0, 0.75);
    b.solid(mortar);
    for (name, x, y, w) in [
        ("left", 0.0, 0.0, 0.1),
        ("right", 0.1, 0.0, 0.1),
        ("top", 0.05, 0.05, 0.1),
    ] {
        let mut blk = block(
            name,
            Polygon::rectangle(x, y, w, 0.05),
            "unit",
            Fidelity::Fracturable,
            Mesher::Grid { nx: 2, ny: 1 },
        );
        blk.group = Some("wall".into());
        b.block(blk);
    }
    b.bond("wall", "mortar", "mortar");
    b.support(hold(on("left")));
    // only an outer side of each unit is driven, so the units deform too
    let moved = |nodes: Selector, vx: f64, vy: f64| MotionSpec {
        nodes,
        dof: [Some(Dof::Velocity(vx)), Some(Dof::Velocity(vy))],
    };
    b.support(moved(side("right", Side::Right), 0.005, 0.0));
    b.support(moved(side("top", Side::Top), 0.004, 0.003));
    let mut pull = PhaseSpec::new("pull", 0.04);
    pull.velocity_ramp = 0.002;
    b.phase(pull);
    let all = Selector::default();
    for (name, kind) in [
        ("all_J", JointKind::All),
        ("bed_J", JointKind::Bed),
        ("head_J", JointKind::Head),
        ("unit_J", JointKind::Unit),
    ] {
        b.measure(name, MeasureSpec::JointWork(all.clone(), kind));
    }
    b.measure(
        "top_head_J",
        MeasureSpec::JointWork(on("top"), JointKind::Head),
    );
    let mut s = sim(&b);
    let r = s.run(&mut ());
    assert_eq!(r.end, fdem::sim::EndState::Completed);
    let last = |m: &str| *r.column(m).unwrap().last().unwrap();
    let (all, bed, head, unit) = (last("all_J"), last("bed_J"), last("head_J"), last("unit_J"));
    assert!(bed > 0.0 && head > 0.0 && unit > 0.0, "{bed} {head} {unit}");
    assert!(
        ((bed + head + unit) / all - 1.0).abs() < 1e-12,
        "{bed} + {head} + {unit} ≠ {all}"
    );
    let ledger = s.ledger.energy.joint;
    assert!(
        (all / ledger - 1.0).abs() < 1e-9,
        "{all} J by element, {ledger} J by node"
    );
    // the only head joint is between the bottom units: the top unit touches none
    assert_eq!(last("top_head_J"), 0.0);
    // the pulled joints broke and took at least their fracture energy with them
    assert!(s.state.joint_broken.iter().any(|&b| b));
}
