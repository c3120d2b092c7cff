// Speed against accuracy: J4D (scripts/j4d.rhai) pushed to 6 mm, and the dry-stone wall
// (scripts/dry_stone_wall.rhai) to 4 mm, one setting changed at a time from a base; the
// error of each run's peak and of its force at 2 mm against a reference run, against its
// wall time, with the Pareto front and the stability map. `fdem sweep --docs` runs it
// one case at a time on every thread (the wall times are those of a user's single run)
// and writes docs/speed-accuracy.md; `fdem study studies/speed_accuracy.rhai` writes the
// page into out/speed_accuracy/.

// ---- J4D: the reference (finest) run first, then one change at a time from the base:
// the [4, 2] grid with the selective mass β = 15 (the walls' defaults until the [6, 3]
// switch of 16 December 2026, and the cheapest grid of the front). Rows that set
// `numerics` keep β = 15 unless they study β, so that "auto" cannot change with them.
let j4d = study("../scripts/j4d.rhai");
j4d.set("push", 6*mm);
let base = #{ mesh: [4, 2] };
let beta = #{ selective_mass: 15.0 };
let row = |name, label, values| base + values + #{ _name: name, _label: label };
j4d.add(#{ mesh: [6, 3], numerics: #{ mass_scaling: 1.0, selective_mass: 0.0 }, _name: "mesh_6x3",
           _label: "reference: [6, 3] grid per unit, joint penalty 40 E, dt_safety 0.8, 100 mm/s, no mass scaling, lumped mass" });
j4d.add(row.call("default", "sweep base: [4, 2] grid, dt_safety 0.8, mass scaling 2, joint penalty 40 E, selective mass 15 (the defaults until the [6, 3] switch of 16 Dec 2026), 100 mm/s, contact 1", #{}));
j4d.add(row.call("mesh_2x1", "mesh: [2, 1] grid per unit", #{ mesh: [2, 1], numerics: beta }));
j4d.add(row.call("mesh_delaunay_60", "mesh: Delaunay 60 mm", #{ mesh: 60*mm, numerics: beta }));
j4d.add(row.call("mesh_delaunay", "mesh: Delaunay 40 mm", #{ mesh: 40*mm, numerics: beta }));
j4d.add(row.call("mesh_delaunay_27", "mesh: Delaunay 27 mm", #{ mesh: 27*mm, numerics: beta }));
for v in [50, 200, 400, 800] {
    j4d.add(row.call(`rate_${v}`, `loading rate ${v} mm/s`, #{ rate: v * mm_s }));
}
for v in [0.3, 0.5, 1.0] {
    j4d.add(row.call(`safety_${v}`, `dt_safety ${v}`, #{ numerics: beta + #{ dt_safety: v } }));
}
for v in [5, 10, 20, 80] {
    j4d.add(row.call(`penalty_${v}`, `joint penalty ${v} E`, #{ numerics: beta + #{ penalty: v.to_float() } }));
}
j4d.add(row.call("inserted", "unit cracks inserted on demand (insert_cracks; lumped mass, joint penalty 10 E)", #{ numerics: #{ insert_cracks: true } }));
j4d.add(row.call("inserted_penalty_40", "unit cracks inserted on demand, joint penalty 40 E", #{ numerics: #{ insert_cracks: true, penalty: 40.0 } }));
j4d.add(row.call("contact_0.3", "contact penalty 0.3 E", #{ numerics: beta + #{ contact_penalty: 0.3 } }));
j4d.add(row.call("contact_10", "contact penalty 10 E", #{ numerics: beta + #{ contact_penalty: 10.0 } }));
j4d.add(row.call("elastic_units", "fidelity: every unit elastic (only mortar joints crack)", #{ fracturable: [], numerics: beta }));
j4d.add(row.call("auto", "fidelity auto: every unit starts elastic and is promoted to fracturable at 0.3 of its strength (studies/auto_fidelity.rhai)", #{ numerics: #{ fidelity: "auto" } }));
j4d.add(row.call("mass_1", "no mass scaling (Δt / 1.41)", #{ numerics: beta + #{ mass_scaling: 1.0 } }));
j4d.add(row.call("selective_0", "lumped mass (selective mass 0)", #{ numerics: #{ selective_mass: 0.0 } }));
j4d.add(row.call("selective_3", "selective mass 3", #{ numerics: #{ selective_mass: 3.0 } }));
j4d.add(row.call("penalty_10_selective_3", "joint penalty 10 E, selective mass 3 (the defaults until 16 Dec 2026)", #{ numerics: #{ penalty: 10.0, selective_mass: 3.0 } }));
j4d.add(row.call("penalty_10_lumped", "joint penalty 10 E, lumped mass (the defaults until 15 Dec 2026)", #{ numerics: #{ penalty: 10.0, selective_mass: 0.0 } }));
j4d.add(row.call("mass_4", "mass scaling 4 (Δt × 1.41)", #{ numerics: beta + #{ mass_scaling: 4.0 } }));
j4d.add(row.call("mass_16", "mass scaling 16 (Δt × 2.83)", #{ numerics: beta + #{ mass_scaling: 16.0 } }));
j4d.add(row.call("damping_0", "no mass damping in the push (default 20 /s)", #{ damping: 0.0 }));
for v in [5, 100, 400] {
    j4d.add(row.call(`damping_${v}`, `mass damping ${v} /s`, #{ damping: v.to_float() }));
}
// the stability map's forced steps: 2 and 4 times the base run's own Δt_crit, declared
// once that run has told it
j4d.after(|r| {
    let k = r.param("_name").index_of("default");
    let dt_crit = r.summary("dt_crit_s")[k];
    let out = [];
    for f in [2, 4] {
        out.push(#{ mesh: [4, 2], numerics: #{ dt: f * dt_crit, selective_mass: 15.0 },
                    _name: `dt_${f}x`, _label: `Δt = ${f} × Δt_crit (forced)` });
    }
    out
});
let screened = study("../scripts/j4d_screened.rhai");
screened.add(base + #{ push: 6*mm, numerics: beta, threshold: 0.8, _run: "analysis", _name: "screened_0.8",
    _label: "fidelity: fracturable only where an elastic screening run reached 0.8 × the strength (time includes the screening run)" });

// ---- the dry-stone wall, its stones at 60 mm (the script's default is 30 mm, about 9
// times the cost): it measures rate, Δt and contact, not the mesh. The script's numerics
// (selective mass "auto", dt_safety 0.8) take a `numerics` map as additions, so the rows
// that leave them set them back. The reference (slowest, smallest step) first.
let dry = study("../scripts/dry_stone_wall.rhai");
dry.set("push", 4*mm);
dry.set("mesh", 60*mm);
dry.add(#{ rate: 25*mm_s, numerics: #{ selective_mass: 0.0, dt_safety: 0.3 }, _name: "dry_ref", _label: "reference: 25 mm/s, lumped mass, dt_safety 0.3" });
dry.add(#{ _name: "dry_default", _label: "defaults but stones at 60 mm: 50 mm/s, selective mass auto, dt_safety 0.8, contact penalty 1 E" });
for v in [100, 200] {
    dry.add(#{ rate: v * mm_s, _name: `dry_rate_${v}`, _label: `loading rate ${v} mm/s` });
}
dry.add(#{ numerics: #{ selective_mass: 0.0, dt_safety: 0.5 }, _name: "dry_lumped", _label: "lumped mass, dt_safety 0.5 (the defaults until 16 December 2026)" });
dry.add(#{ numerics: #{ selective_mass: 0.0 }, _name: "dry_lumped_0.8", _label: "lumped mass, dt_safety 0.8" });
dry.add(#{ numerics: #{ fidelity: "auto" }, _name: "dry_auto", _label: "fidelity auto: stones start elastic, promoted to fracturable at 0.3 of their strength" });
dry.add(#{ numerics: #{ mass_scaling: 4.0 }, _name: "dry_mass_4", _label: "mass scaling 4 (Δt × 2)" });
dry.add(#{ numerics: #{ contact_penalty: 0.3 }, _name: "dry_contact_0.3", _label: "contact penalty 0.3 E" });
dry.add(#{ numerics: #{ contact_penalty: 3.0 }, _name: "dry_contact_3", _label: "contact penalty 3 E" });

// ---- the page

// the checks a run's warnings come from
fn warning_kinds(list) {
    if type_of(list) != "array" || list.is_empty() { return "–"; }
    join(list.map(|w| if w.contains("kinetic energy") { "inertia" }
        else if w.contains("joint penalty") { "compliance" }
        else if w.contains("overlap") { "overlap" } else { "other" }), ", ")
}

fn pct(x) { if x.is_nan() { "–" } else { signed(x, 1) + " %" } }
fn kn(x) { if x.is_nan() { "–" } else { fixed(x, 1) } }
fn error_pct(v, reference) { 100.0 * (v / reference - 1.0) }

// the rows `ks` of the measures `m`: their table, with errors against row `ks[0]`
fn rows_table(m, ks, with_experiment) {
    let p0 = m.peak[ks[0]];
    let f0 = m.f2[ks[0]];
    let head = "| run | change | steps | wall time (s) | end | warnings | peak (kN) | against reference |";
    let rule = "|---|---|---|---|---|---|---|---|";
    if with_experiment { head += " against experiment |"; rule += "---|"; }
    let md = head + " F(2 mm) (kN) | against reference | ringing |\n" + rule + "---|---|---|\n";
    for k in ks {
        let p = m.peak[k];
        md += `| ${m.name[k]} | ${m.label[k]} | ${fixed(m.steps[k], 0)} | ${fixed(m.wall[k], 1)} | ${m.state[k]} | ${warning_kinds(m.warnings[k])} | ${kn(p)} | ${pct(error_pct(p, p0))} |`;
        if with_experiment {
            md += if p.is_nan() { " – |" } else { " " + signed(error_pct(p, m.experiment_kn), 0) + " % |" };
        }
        let f = m.f2[k];
        md += ` ${kn(f)} | ${pct(error_pct(f, f0))} | ${if m.ringing[k].is_nan() { "–" } else { fixed(m.ringing[k], 1) + " %" }} |` + "\n";
    }
    md
}

// the rows `ks` that completed and `keep` accepts, for a Pareto chart of `of` (peak, f2)
fn front(m, ks, of, keep_warned) {
    let out = #{ labels: [], cost: [], error: [] };
    let k0 = ks[0];
    for k in ks {
        if m.state[k] != "completed" || (!keep_warned && warning_kinds(m.warnings[k]) != "–") { continue; }
        out.labels.push(m.name[k]);
        out.cost.push(m.wall[k]);
        out.error.push(error_pct(m[of][k], m[of][k0]));
    }
    out
}

// labelled points of the rows named in `xs` (`[name, x]`), y from `y(k)`; failed runs
// hollow at 0
fn points(m, xs, y) {
    let out = #{ labels: [], x: [], y: [], hollow: [] };
    for p in xs {
        let k = m.name.index_of(p[0]);
        let ok = m.state[k] == "completed";
        out.labels.push(if ok { p[0] } else { p[0] + " (stopped: unstable)" });
        out.x.push(p[1]);
        out.y.push(if ok { y.call(k) } else { 0.0 });
        out.hollow.push(!ok);
    }
    out
}

fn reduce(r) {
    let plateau = 0.002;     // m: J4D's plateau, before the force first drops
    let inertia_pct = 5.0;   // the inertia warning's threshold (src/sim/checks.rs)
    let m = #{
        experiment_kn: 50.0, // the J4D test's peak, tests/data/validation_peaks.csv
        name: r.param("_name"), label: r.param("_label"), state: r.state(),
        steps: r.summary("steps"), wall: r.wall_time(), warnings: r.summary("warnings"),
        peak: r.smoothed_peak("force_N", "displacement_m").map(|v| v / 1e3),
        f2: r.value_at("force_N", "displacement_m", plateau).map(|v| v / 1e3),
        ringing: r.ringing("force_N", "displacement_m", 1),
        kinetic: r.kinetic_ratio(1), ratio: r.summary("dt_over_dt_crit")
    };
    // J4D's rows in the order declared, the forced steps after dt_safety 1.0
    let scenes = r.scene();
    let walls = [];
    let dry = [];
    let forced = [];
    for k in 0..r.len() {
        if scenes[k] == "dry_stone_wall" { dry.push(k) }
        else if m.name[k].starts_with("dt_") { forced.push(k) }
        else { walls.push(k) }
    }
    let at = walls.index_of(m.name.index_of("safety_1.0")) + 1;
    let j4d = walls.extract(0, at) + forced + walls.extract(at);
    let reference = m.peak[j4d[0]];
    let minutes = 0.0;
    for t in m.wall { minutes += t / 60.0; }

    r.pareto_chart("img/speed_accuracy.png", front(m, j4d, "peak", false) + #{
        title: "J4D to 6 mm: peak error against wall time", quantity: "peak" });
    r.pareto_chart("img/speed_accuracy_2mm.png", front(m, j4d, "f2", false) + #{
        title: "J4D: error of the force at 2 mm (on the plateau) against wall time", quantity: "force at 2 mm" });
    let err_of = |k| 100.0 * (m.peak[k] / reference - 1.0);
    let dts = [];
    for n in ["safety_0.3", "safety_0.5", "default", "safety_1.0", "dt_2x", "dt_4x"] {
        dts.push([n, m.ratio[m.name.index_of(n)]]);
    }
    r.scatter("img/stability_dt.png", points(m, dts, err_of) + #{
        title: "J4D: peak error against Δt/Δt_crit (hollow: run stopped as unstable)",
        x_axis: "Δt / Δt_crit", y_axis: "peak error against the reference (%)" });
    let rates = [["rate_50", 50.0], ["default", 100.0], ["rate_200", 200.0], ["rate_400", 400.0], ["rate_800", 800.0]];
    r.scatter("img/stability_rate.png", points(m, rates, err_of) + #{
        title: "J4D: peak error against the loading rate",
        x_axis: "loading rate (mm/s)", y_axis: "peak error against the reference (%)" });
    let kinetic = points(m, rates, |k| 100.0 * m.kinetic[k]);
    kinetic.labels = rates.map(|p| p[0]);
    r.scatter("img/stability_kinetic.png", kinetic + #{
        title: "J4D: kinetic over stored energy (median of the push) against the loading rate",
        x_axis: "loading rate (mm/s)", y_axis: "kinetic / stored energy (%)",
        threshold: #{ label: `warning threshold (${inertia_pct} %)`, y: inertia_pct } });
    // two measures of the same runs on one chart, each label tagged with its measure
    let both = |xs, a, ya, b, yb| {
        let p = points(m, xs, ya);
        let q = points(m, xs, yb);
        #{ labels: p.labels.map(|l| a + " " + l) + q.labels.map(|l| b + " " + l),
           x: p.x + q.x, y: p.y + q.y, hollow: p.hollow + q.hollow }
    };
    let damping = [["damping_0", 0.0], ["damping_5", 5.0], ["default", 20.0], ["damping_100", 100.0], ["damping_400", 400.0]];
    r.scatter("img/stability_damping.png", both.call(damping, "peak error", err_of, "ringing", |k| m.ringing[k]) + #{
        title: "J4D: peak error and ringing (RMS about the ±0.125 mm mean, % of peak) against mass damping",
        x_axis: "mass damping of the push α (1/s)", y_axis: "%" });
    let mass = [["mass_1", 1.0], ["default", 2.0], ["mass_4", 4.0], ["mass_16", 16.0]];
    r.scatter("img/stability_mass.png", both.call(mass, "peak error", err_of, "kinetic/stored", |k| 100.0 * m.kinetic[k]) + #{
        title: "J4D: peak error and kinetic over stored energy against mass scaling",
        x_axis: "mass scaling s", y_axis: "%",
        threshold: #{ label: `inertia warning threshold (${inertia_pct} %)`, y: inertia_pct } });
    // a sliding wall is a driven rigid motion: every run carries the inertia warning, so
    // the chart keeps all completed runs and the table says which warned
    r.pareto_chart("img/speed_accuracy_dry.png", front(m, dry, "peak", true) + #{
        title: "dry-stone wall to 4 mm: peak error against wall time", quantity: "peak" });

    let md = "# Speed against accuracy (J4D)\n\n" +
        `Generated by ``fdem sweep --docs`` (the study ``studies/speed_accuracy.rhai``; it reruns every analysis, about ${fixed(minutes, 0)} minutes on the 2-core VM; ``--reuse`` only redraws). ` +
        "Each run is `scripts/j4d.rhai` pushed to 6 mm (past the peak) with one setting changed from the sweep's base: the walls' defaults on the [4, 2] grid per unit with the selective mass β = 15, as they were until the [6, 3] switch of 16 December 2026 (the scripts now default to the [6, 3] grid with `selective_mass: \"auto\"`, on which the held peak has settled, `docs/validation.md`; the sweep stays on the cheaper grid, so that each row's cost and error read against it). " +
        `The error is that of the peak (force averaged over ±0.125 mm of displacement, as on the validation page) against the reference run, the finest mesh; the error against the experiment (${fixed(m.experiment_kn, 0)} kN, see ``docs/validation.md``) is given too. Wall times are single runs on 2 threads and vary by about ±10 % from run to run on this VM.` + "\n\n" +
        "![speed against accuracy](img/speed_accuracy.png)\n\n" +
        "Red line and labels: the Pareto front (no other run is both faster and closer to the reference). Runs that did not complete, or that carry a warning (inertia), are left off the chart: their peak is not a quasi-static one, however close it lands.\n\n" +
        rows_table(m, j4d, true) +
        "\n### The force at 2 mm\n\n" +
        "The peak of J4D comes after its force first drops (at 2.3–2.8 mm, as head joints, interior bed joints and units begin to break), when the held beam's vertical reaction has grown to several times the pre-compression, and the path it takes from there depends on the mesh (`docs/validation.md`, \"Mesh convergence\"). The force at 2 mm of top displacement, on the plateau before that drop, is the point of the curve that the meshes agree on; its error against the reference run, the F(2 mm) columns of the table, measures the numerics without that bifurcation:\n\n" +
        "![error of the force at 2 mm against wall time](img/speed_accuracy_2mm.png)\n\n" +
        "\n## Stability map\n\n" +
        "Where the method fails, from the same runs. Hollow markers: runs stopped as unstable (drawn at 0 error). Δt/Δt_crit is the run's own ratio; Δt_crit is the smaller of the elements' estimate and the contact bound; here the elements' estimate sets it (the steel–steel contact penalty is lowered so that contact does not).\n\n" +
        "![peak error against dt](img/stability_dt.png)\n\n![peak error against the loading rate](img/stability_rate.png)\n\n![kinetic energy against the loading rate](img/stability_kinetic.png)\n\n" +
        "![peak error and ringing against mass damping](img/stability_damping.png)\n\n![peak error and kinetic energy against mass scaling](img/stability_mass.png)\n\n" +
        "## Second case: the dry-stone wall\n\n" +
        "`scripts/dry_stone_wall.rhai` pushed to 4 mm (its peak comes at 1–3 mm) with its stones meshed at 60 mm (the script's default is 30 mm, `docs/validation.md`; 60 mm keeps this sweep short), one setting changed at a time; the reference is the slowest run with the smallest step. No experimental peak is known for it (`docs/validation.md`).\n\n" +
        "![dry-stone speed against accuracy](img/speed_accuracy_dry.png)\n\n" +
        rows_table(m, dry, false) + "\n" + include("speed_accuracy_notes.md");
    r.write("speed-accuracy.md", md);
}
