//! Crack elements in a mesh: traction–separation in tension and the energy it absorbs.
use super::common::*;
use fdem::geometry::{Mesher, Polygon};
use fdem::model::builder::{MeasureSpec, MotionSpec, PhaseSpec, Side};
use fdem::model::{Dof, Fidelity, ModelBuilder};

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
    b.block(block("bar", Polygon::rectangle(0.0, 0.0, w, 0.2), "s", Fidelity::Fracturable, Mesher::Grid { nx: 1, ny: 2 }));
    let ot = gf1 / (fdem::joint::SOFTENING_INTEGRAL * ft);
    let speed = 0.02;
    b.support(hold(side("bar", Side::Bottom)));
    b.support(MotionSpec { nodes: side("bar", Side::Top), dof: [Some(Dof::Velocity(0.0)), Some(Dof::Velocity(speed))] });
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
    assert!(s.joint_broken.iter().any(|&b| b), "the crack must break");
    assert!((peak / (ft * area) - 1.0).abs() < 0.02, "peak traction {:.4e} Pa vs ft {ft:e}", peak / area);
    let absorbed = s.energy.joint / area;
    assert!((absorbed / gf1 - 1.0).abs() < 0.02, "absorbed {absorbed:.3} N/m vs GfI {gf1}");
}
