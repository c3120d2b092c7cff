use fdem::geometry::*;
use fdem::model::*;
use fdem::model::builder::*;
fn main() {
    let mut b = ModelBuilder::new();
    b.solid(Solid { name: "s".into(), density: 2000.0, elastic: fdem::fem::Orthotropic::isotropic(1e9, 0.2),
        crack: fdem::joint::CrackLaw { ft: 1e6, fs: 1e6, gf1: 50.0, gf2: 50.0, mu: 0.5, penalty: 1.0 }, friction: std::env::var("MU").map(|v| v.parse().unwrap()).unwrap_or(0.4), damping_ratio: 0.0 });
    let blk = |n: &str, r: Polygon, f, m| BlockSpec { name: n.into(), tag: "".into(), outline: r, solid: "s".into(), fidelity: f, mesher: m, thickness: 0.1 };
    b.block(blk("base", Polygon::rectangle(-0.1, -0.05, 0.6, 0.05), Fidelity::Elastic, Mesher::Grid{nx:24, ny:2}));
    b.block(blk("blk", Polygon::rectangle(0.0, 0.0, 0.1, 0.05), Fidelity::Elastic, Mesher::Grid{nx:4, ny:2}));
    let v = Some(Dof::Velocity(0.0));
    b.support(MotionSpec { nodes: Selector { body: Some("base".into()), ..Default::default() }, dof: [v, v] });
    b.load(LoadSpec::Gravity([0.0, -9.81]), 1.0);
    b.phase(PhaseSpec::new("s", 1.0));
    if let Ok(v) = std::env::var("TF") { b.numerics.tangential_factor = v.parse().unwrap(); }
    if let Ok(v) = std::env::var("CD") { b.numerics.contact_damping = v.parse().unwrap(); }
    if let Ok(v) = std::env::var("SF") { b.numerics.dt_safety = v.parse().unwrap(); }
    let mut s = fdem::Simulation::new(std::sync::Arc::new(b.build().unwrap())).unwrap();
    s.begin_phase(0);
    s.set_mass_damping(200.0);
    for _ in 0..((0.03 / s.dt) as usize) { s.step().unwrap(); }
    s.set_mass_damping(0.0);
    let r = s.model.bodies[1].nodes.clone();
    let base = s.model.bodies[0].nodes.clone();
    for i in r.clone() { s.v[i as usize] = [std::env::var("V0").map(|v| v.parse().unwrap()).unwrap_or(0.5), 0.0]; }
    let mut k = 0;
    let (mut sx, mut sy, mut n, mut ymin, mut ymax) = (0.0, 0.0, 0, f64::INFINITY, f64::NEG_INFINITY);
    while s.time < 0.17 {
        let xprev = s.x.clone();
        s.step().unwrap();
        k += 1;
        let cx: f64 = r.clone().map(|i| s.contact_force_on(i as usize)[0]).sum();
        let cy: f64 = r.clone().map(|i| s.contact_force_on(i as usize)[1]).sum();
        if cx.abs() > 100.0 && std::env::var("DUMP").is_ok() {
            for (p, f) in s.contact_pair_forces() {
                let fx: f64 = (3..6).map(|k| f[2 * k]).sum();
                let fy: f64 = (3..6).map(|k| f[2 * k + 1]).sum();
                if fx.abs() > 10.0 {
                    let ta = s.model.tris[p[0] as usize].map(|n| xprev[n as usize]);
                    let tb = s.model.tris[p[1] as usize].map(|n| xprev[n as usize]);
                    println!("pair {p:?} on b fx {fx:.3} fy {fy:.3}\n a {ta:?}\n b {tb:?}");
                }
            }
            break;
        }
        sx += cx; sy += cy; n += 1; ymin = ymin.min(cy); ymax = ymax.max(cy);
        if k % (std::env::var("EVERY").map(|v| v.parse().unwrap()).unwrap_or(20000)) == 0 {
            let vx: f64 = r.clone().map(|i| s.v[i as usize][0]).sum::<f64>() / r.len() as f64;
            println!("t {:.4} vx {:.4} mean contact x {:.4} y {:.4} ratio {:.4} y range {ymin:.3}..{ymax:.3}", s.time, vx, sx / n as f64, sy / n as f64, sx / sy);
            sx = 0.0; sy = 0.0; n = 0; ymin = f64::INFINITY; ymax = f64::NEG_INFINITY;
        }
    }
}
