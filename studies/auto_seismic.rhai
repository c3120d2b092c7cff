// fidelity "auto" against full fidelity under a ground motion: the seismic wall
// (scripts/seismic_wall.rhai, 35 granite stones of the default mesh, the synthetic record)
// with stones that may split (fracturable) and with auto stones, on the same mesh and
// settings, shaken for 4 s: at 0.3 g (it stands) for three stone layouts (seeds), at 0.6 g
// (it falls) for one. Two floors: full fidelity and auto with Δt 1 % shorter (seed 7, the
// scatter of a peak that nothing should move), and full fidelity with the contact penalty
// × 0.12, the cap that a step 3 × longer would need (what auto does not do).
// Run with
//   fdem study studies/auto_seismic.rhai
// and read out/auto_seismic/auto_seismic.md (the last run: docs/studies/).
let wall = study("../scripts/seismic_wall.rhai");
wall.set("duration", param("duration", 4.0));
wall.set("rrd", false);
wall.set("mcap", false);
let full = #{ fidelity: "fracturable", _name: "full" };
let auto = #{ fidelity: "auto", _name: "auto" };
for seed in [2003, 7, 11] {
    wall.add(full + #{ seed: seed, pga: 0.3*g_earth });
    wall.add(auto + #{ seed: seed, pga: 0.3*g_earth });
}
let shorter = #{ numerics: #{ dt_safety: 0.495 }, seed: 7, pga: 0.3*g_earth };
wall.add(full + shorter + #{ _name: "full, Δt − 1 %" });
wall.add(auto + shorter + #{ _name: "auto, Δt − 1 %" });
wall.add(full + #{ seed: 2003, pga: 0.3*g_earth, numerics: #{ contact_penalty: 0.12 }, _name: "full, contact × 0.12" });
for name in ["full", "auto"] {
    let base = if name == "full" { full } else { auto };
    wall.add(base + #{ seed: 2003, pga: 0.6*g_earth });
}

/// The largest top drift relative to the footing (m), and the time of the last row (s).
fn drift_of(r, k) {
    let top = r.column(k, "top_x_m");
    let ground = r.column(k, "ground_x_m");
    let worst = 0.0;
    for i in 0..top.len() { worst = max(worst, (top[i] - ground[i]).abs()); }
    worst
}

fn reduce(r) {
    let name = r.param("_name");
    let seed = r.param("seed");
    let pga = r.param("pga");
    let wall = r.wall_time();
    let steps = r.summary("steps");
    let promoted = r.summary("auto_fidelity.promoted");
    let energy = r.summary("energy_balance_error");
    let cols = #{ seed: [], pga: [], run: [], end: [], steps: [], wall: [], speed: [], drift: [], err: [], promoted: [], energy: [] };
    // the full run of the same seed and PGA
    let full_of = |k| {
        let f = k;
        for j in 0..r.len() { if name[j] == "full" && seed[j] == seed[k] && pga[j] == pga[k] { f = j; } }
        f
    };
    let series = [];
    for k in 0..r.len() {
        let f = full_of.call(k);
        let time = r.column(k, "time_s");
        let last = time[time.len() - 1];
        let d = drift_of(r, k);
        cols.seed.push(seed[k]);
        cols.pga.push(fixed(pga[k] / g_earth, 1));
        cols.run.push(name[k]);
        cols.end.push(if last < r.param("duration")[k] + 0.15 { `collapse at ${fixed(last, 2)} s` } else { "stands" });
        cols.steps.push(steps[k]);
        cols.wall.push(fixed(wall[k], 1));
        cols.speed.push(fixed(wall[f] / wall[k], 2));
        cols.drift.push(fixed(1000.0 * d, 2));
        cols.err.push(if last < r.param("duration")[k] + 0.15 { "–" } else { signed(100.0 * (d / drift_of(r, f) - 1.0), 0) });
        cols.promoted.push(if name[k].starts_with("auto") { `${fixed(promoted[k], 0)} of 35` } else { "–" });
        cols.energy.push(fixed(100.0 * energy[k], 3));
        if seed[k] == 2003 && pga[k] < 0.4 * g_earth {
            let top = r.column(k, "top_x_m");
            let ground = r.column(k, "ground_x_m");
            let y = [];
            for i in 0..top.len() { y.push(1000.0 * (top[i] - ground[i])); }
            series.push(#{ label: name[k], x: time, y: y, style: "line" });
        }
    }
    r.chart("img/auto_seismic_drift.png", #{
        title: "seismic wall, seed 2003, 0.3 g: top drift relative to the footing",
        x: "time (s)", y: "top drift (mm)", series: series });
    let text = "# fidelity \"auto\" under a ground motion\n\n" +
        "The seismic wall (`scripts/seismic_wall.rhai`, default mesh) with fracturable stones (\"full\") and with `fidelity: \"auto\"` stones, " +
        "the same mesh and settings, 0.2 s of settling and 4 s of the synthetic record (`fdem study studies/auto_seismic.rhai`, one case at a time). " +
        "\"drift\" is the largest top displacement relative to the footing; \"vs full\" against the full run of the same seed and PGA; " +
        "\"speed\" the full run's wall time over this run's (single runs, ±15–50 % on this VM); \"energy\" the energy balance error. " +
        "A wall that falls stops when a stone reaches 2 m/s.\n\n" +
        table([["seed", cols.seed], ["PGA (g)", cols.pga], ["run", cols.run], ["end", cols.end], ["steps", cols.steps],
               ["wall time (s)", cols.wall], ["speed", cols.speed], ["drift (mm)", cols.drift], ["vs full (%)", cols.err],
               ["promoted", cols.promoted], ["energy error (%)", cols.energy]]) +
        "\n![top drift, seed 2003](img/auto_seismic_drift.png)\n\n" + include("auto_seismic_notes.md");
    r.write("auto_seismic.md", text);
}
