//! Runs a shipped wall script from Rust with a parameter changed, and reads its curve.
//!
//! `cargo run --release --example run_script` (about 10 s): the TU Eindhoven wall J4D
//! pushed 2 mm instead of 24 mm, its peak and the force at every millimetre.
fn main() -> Result<(), fdem::FdemError> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let runs = fdem::Script::new(root.join("scripts/j4d.rhai"))
        .set("push", "2*mm")
        .out(std::env::temp_dir().join("fdem-example-j4d"))
        .run()?;
    let run = &runs[0];
    let r = &run.result;
    println!(
        "run `{}`: {} after {} steps, outputs in {}",
        run.name,
        r.end.label(),
        r.steps,
        run.out.display()
    );
    let (d, f) = (
        r.column("displacement_m").unwrap(),
        r.column("force_N").unwrap(),
    );
    for mm in [0.5, 1.0, 1.5] {
        if let Some(i) = d.iter().position(|&x| x >= mm * 1e-3) {
            println!("  at {mm} mm: {:.1} kN", f[i] / 1e3);
        }
    }
    println!("peak {:.1} kN", r.peak("force_N").unwrap() / 1e3);
    Ok(())
}
