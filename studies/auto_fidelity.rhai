// fidelity "auto" against full fidelity, on the same mesh and settings, side by side: every
// fracturable block starts elastic (node copies tied, crack elements dormant) and is
// promoted to fracturable as a whole when one of its crack elements reaches promote_at of
// its strength (docs/method.md, "Blocks of fidelity auto"). J4D for promote_at 0.3–0.9 and
// the façade on the [4, 2] grid for 0.1–0.7 (the peak against the threshold), J7D, the
// dry-stone wall. Each scene also with every fracturable block elastic (auto's ceiling:
// no unit is ever promoted) and, for the façade and the dry-stone wall, rigid.
// Run with
//   fdem study studies/auto_fidelity.rhai
// and read out/auto_fidelity/auto_fidelity.md (the last run: docs/studies/).
let auto = |k| #{ numerics: #{ fidelity: "auto", promote_at: k }, _name: `auto ${k}` };
let full = #{ numerics: #{}, _name: "full" };
// the scatter of a peak that nothing should move: full fidelity with Δt 1 % shorter
let nudged = #{ numerics: #{ dt_safety: 0.792 }, _name: "full, Δt − 1 %" };
// the most auto can save: no block ever promoted; and rigid blocks
let elastic = #{ numerics: #{ fidelity: "elastic" }, _name: "elastic" };
let rigid = #{ numerics: #{ fidelity: "rigid" }, _name: "rigid" };
let j4d = study("../scripts/j4d.rhai");
j4d.set("push", param("push", 8*mm));
j4d.add(full);
for k in [0.3, 0.5, 0.7, 0.9] { j4d.add(auto.call(k)); }
j4d.add(elastic);
let j7d = study("../scripts/j7d.rhai");
j7d.set("push", param("push_j7d", 4*mm));
// J7D, the dry-stone wall and the façade's recorded run at the default promote_at, 0.3
j7d.add(full);
j7d.add(auto.call(0.3));
let facade = study("../scripts/facade.rhai");
facade.set("mesh", [4, 2]);
facade.add(full + #{ _record: true });
facade.add(auto.call(0.3) + #{ _record: true });
for k in [0.1, 0.2, 0.5, 0.7] { facade.add(auto.call(k)); }
facade.add(nudged);
facade.add(elastic);
facade.add(rigid);
let dry = study("../scripts/dry_stone_wall.rhai");
dry.add(full);
dry.add(auto.call(0.3));
dry.add(nudged);
dry.add(elastic);
dry.add(rigid);

fn reduce(r) {
    let scene = r.scene();
    let name = r.param("_name");
    let peak = r.smoothed_peak("force_N", "displacement_m").map(|v| v / 1e3);
    let wall = r.wall_time();
    let steps = r.summary("steps");
    let blocks = r.summary("auto_fidelity.blocks");
    let promoted = r.summary("auto_fidelity.promoted");
    let energy = r.summary("energy_balance_error");
    let state = r.state();
    let dt = r.summary("dt_s");
    let cols = #{ scene: [], run: [], state: [], steps: [], dt: [], wall: [], per_step: [], speed: [], peak: [], err: [], promoted: [], energy: [] };
    let full_of = #{};
    for k in 0..r.len() { if name[k] == "full" { full_of[scene[k]] = k; } }
    let sweep = #{ j4d: #{ k: [], err: [] }, facade: #{ k: [], err: [] } };
    for k in 0..r.len() {
        let f = full_of[scene[k]];
        cols.scene.push(scene[k]);
        cols.run.push(name[k]);
        cols.state.push(state[k]);
        cols.steps.push(steps[k]);
        cols.dt.push(fixed(dt[k] * 1e6, 2));
        cols.wall.push(fixed(wall[k], 1));
        cols.per_step.push(fixed(wall[k] / steps[k] * 1e6, 0));
        cols.speed.push(fixed(wall[f] / wall[k], 2));
        cols.peak.push(fixed(peak[k], 1));
        cols.err.push(signed(100.0 * (peak[k] / peak[f] - 1.0), 1));
        cols.promoted.push(if !name[k].starts_with("auto") { "–" } else { `${fixed(promoted[k], 0)} of ${fixed(blocks[k], 0)}` });
        cols.energy.push(fixed(100.0 * energy[k], 2));
        if (scene[k] == "j4d" || scene[k] == "facade") && name[k].starts_with("auto") {
            sweep[scene[k]].k.push(r.param("numerics")[k].promote_at);
            sweep[scene[k]].err.push(100.0 * (peak[k] / peak[f] - 1.0));
        }
    }
    r.chart("img/auto_fidelity_threshold.png", #{
        title: "fidelity auto: peak against the promotion threshold",
        x: "promote_at (× strength)", y: "smoothed peak against full fidelity (%)",
        series: [#{ label: "J4D", x: sweep.j4d.k, y: sweep.j4d.err, style: "markers" },
                 #{ label: "façade ([4, 2] grid)", x: sweep.facade.k, y: sweep.facade.err, style: "markers" }] });
    // the façade's collapse at full fidelity and with auto, and where auto refined it
    let facade_full = -1;
    let facade_auto = -1;
    for k in 0..r.len() {
        if scene[k] == "facade" && name[k] == "full" { facade_full = k; }
        if scene[k] == "facade" && name[k] == "auto 0.3" { facade_auto = k; }
    }
    r.render(facade_full, "img/auto_facade_full.png");
    r.render(facade_auto, "img/auto_facade_auto.png");
    r.render(facade_auto, "img/auto_facade_fidelity.png", #{ colour: "fidelity" });
    let text = "# fidelity \"auto\" against full fidelity\n\n" +
        "Each scene at full fidelity and with `numerics: #{ fidelity: \"auto\" }` on the same mesh and settings " +
        "(`fdem study studies/auto_fidelity.rhai`, one case at a time on this machine's cores). " +
        "\"speed\" is the full run's wall time over this run's; \"peak\" the smoothed peak of force_N against displacement_m; " +
        "\"promoted\" the auto blocks promoted to fracturable by the end; \"energy\" the energy balance error. " +
        "Wall times are single runs and vary by ±15–50 % on this VM between runs of the same case (J4D at full fidelity took 3.8 s and 6.6 s in two runs of this study on the same day), so the speed column says no more than \"about the same\". " +
        "\"elastic\" builds every fracturable block elastic (`numerics: #{ fidelity: \"elastic\" }`): what auto would cost if no block were ever promoted, the most it can save on a scene; \"rigid\" builds them rigid (`fidelity: \"rigid\"`). " +
        "\"full, Δt − 1 %\" is full fidelity with dt_safety 0.792 instead of 0.8: how far a peak moves when nothing but the rounding of the run changes, the floor against which the auto rows' differences read.\n\n" +
        table([["scene", cols.scene], ["run", cols.run], ["end", cols.state], ["steps", cols.steps],
               ["Δt (µs)", cols.dt], ["wall time (s)", cols.wall], ["µs per step", cols.per_step], ["speed", cols.speed], ["peak (kN)", cols.peak],
               ["peak vs full (%)", cols.err], ["promoted", cols.promoted], ["energy error (%)", cols.energy]]) +
        "\n![peak against promote_at](img/auto_fidelity_threshold.png)\n\n" +
        "## The façade's collapse\n\nThe last frame (the push stops when the force drops below 60 % of its peak) at full fidelity, with auto, " +
        "and with auto coloured by each block's fidelity then (brick: promoted to fracturable; blue: still elastic; the steel beams and lintels are elastic blocks):\n\n" +
        "![façade at full fidelity](img/auto_facade_full.png)\n\n![façade with auto](img/auto_facade_auto.png)\n\n" +
        "![façade with auto, blocks by fidelity](img/auto_facade_fidelity.png)\n\n" + include("auto_fidelity_notes.md");
    r.write("auto_fidelity.md", text);
}
