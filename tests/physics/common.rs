//! Scene helpers shared by the physics tests.
use fdem::fem::Orthotropic;
use fdem::geometry::{Mesher, Polygon};
use fdem::joint::CrackLaw;
use fdem::model::builder::{BlockSpec, MotionSpec, Selector, Side};
use fdem::model::{Dof, Fidelity, ModelBuilder, Solid};
use fdem::Simulation;
use std::sync::Arc;

pub fn solid(name: &str, e: f64, nu: f64, rho: f64) -> Solid {
    Solid {
        name: name.into(),
        density: rho,
        elastic: Orthotropic::isotropic(e, nu),
        crack: CrackLaw {
            penalty: 1.0,
            ..CrackLaw::new(1e6, 1e6, 50.0, 50.0, 0.5)
        },
        friction: 0.5,
        damping_ratio: 0.0,
        compression: None,
    }
}

pub fn block(
    name: &str,
    outline: Polygon,
    solid: &str,
    fidelity: Fidelity,
    mesher: Mesher,
) -> BlockSpec {
    BlockSpec::new(name, outline, solid, fidelity, mesher, 0.1)
}

/// A bar `"bar"` 1 m × 0.05 m of solid `"s"` (E = 1 GPa, ν = 0, ρ = 1000 kg/m³), on an
/// `nx` × `ny` grid, with nothing holding it.
pub fn bar(fidelity: Fidelity, nx: usize, ny: usize) -> ModelBuilder {
    let mut b = ModelBuilder::new();
    b.solid(solid("s", 1e9, 0.0, 1000.0));
    b.block(block(
        "bar",
        Polygon::rectangle(0.0, 0.0, 1.0, 0.05),
        "s",
        fidelity,
        Mesher::Grid { nx, ny },
    ));
    b
}

/// `f` run on a pool of `threads` threads.
pub fn on_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

pub fn on(body: &str) -> Selector {
    Selector {
        body: Some(body.into()),
        ..Default::default()
    }
}

pub fn side(body: &str, s: Side) -> Selector {
    Selector {
        body: Some(body.into()),
        side: Some(s),
        ..Default::default()
    }
}

/// The node of `body` at the point `(x, y)` (within 1 nm).
pub fn node_at(body: &str, x: f64, y: f64) -> Selector {
    Selector {
        body: Some(body.into()),
        region: Some([x - 1e-9, y - 1e-9, x + 1e-9, y + 1e-9]),
        ..Default::default()
    }
}

pub fn hold(sel: Selector) -> MotionSpec {
    MotionSpec {
        nodes: sel,
        dof: [Some(Dof::Velocity(0.0)), Some(Dof::Velocity(0.0))],
    }
}

pub fn sim(b: &ModelBuilder) -> Simulation {
    Simulation::new(Arc::new(b.build().expect("model builds"))).expect("simulation starts")
}

/// Nodes of a body.
pub fn nodes_of(s: &Simulation, body: &str) -> std::ops::Range<usize> {
    let b = s.model.bodies.iter().find(|b| b.name == body).unwrap();
    b.nodes.start as usize..b.nodes.end as usize
}

pub fn mean(s: &Simulation, r: std::ops::Range<usize>, d: usize) -> f64 {
    let n = r.len() as f64;
    r.map(|i| s.state.x[i][d]).sum::<f64>() / n
}
