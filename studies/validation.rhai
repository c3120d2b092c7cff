// Validation: the walls of the reference paper, section 3 (the TU Eindhoven shear walls
// J4D, J5D and J7D, Raijmakers & Vermeltfoort 1992, and Oliveira's 2003 dry-stone wall)
// against the tests, the paper's own FDEM, and an independent code (OOFEM's J4D runs).
// `fdem validate --docs` runs it one case at a time on every thread and writes
// docs/validation.md with docs/img/validation/; `fdem study studies/validation.rhai`
// writes the page into out/validation/. Each case is a shipped script with `--set`
// values; `_name` and `_label` are the page's names for it.
let j4d = study("../scripts/j4d.rhai");
let j5d = study("../scripts/j5d.rhai");
let j7d = study("../scripts/j7d.rhai");
let dry = study("../scripts/dry_stone_wall.rhai");
let named = |name, label, values| values + #{ _name: name, _label: label };

j4d.add(named.call("j4d", "fdem, nonlinear units, top beam held vertically (as in the test), to 24 mm", #{ works: true, _record: true }));
j5d.add(named.call("j5d", "J5D (scripts/j5d.rhai), to 8 mm", #{}));
let push8 = #{ push: 8*mm };
j4d.add(named.call("j4d_linear", "linear units", push8 + #{ law: "linear" }));
j4d.add(named.call("j4d_slow", "half the loading rate (50 mm/s)", push8 + #{ rate: 50*mm_s }));
j4d.add(named.call("j4d_mass1", "no mass scaling (half the inertia of the default)", push8 + #{ numerics: #{ mass_scaling: 1.0 } }));
j4d.add(named.call("j4d_delaunay", "Delaunay mesh, 40 mm elements", push8 + #{ mesh: 40*mm }));
j4d.add(named.call("j4d_free", "constant pre-compression (top beam free vertically)", push8 + #{ vertical: "free" }));
for rig in [["1e9", 1e9], ["3e8", 3e8], ["1e8", 1e8]] {
    j4d.add(named.call(`j4d_rig_${rig[0]}`, `rig of vertical stiffness ${rig[0]} N/m`, push8 + #{ vertical: rig[1] }));
}
j4d.add(named.call("j4d_eps15", "units' peak compressive strain 1.5 fc/E", push8 + #{ peak_strain: 1.5 }));
j4d.add(named.call("j4d_eps3", "units' peak compressive strain 3 fc/E", push8 + #{ peak_strain: 3.0 }));

j7d.add(named.call("j7d", "fdem, nonlinear units, top beam held vertically", #{ works: true, _record: true }));
j7d.add(named.call("j7d_linear", "linear units", #{ law: "linear" }));
let push4 = #{ push: 4*mm };
j7d.add(named.call("j7d_slow", "a quarter of the loading rate (25 mm/s), to 4 mm", push4 + #{ rate: 25*mm_s }));
j7d.add(named.call("j7d_mass1", "no mass scaling (half the inertia of the default), to 4 mm", push4 + #{ numerics: #{ mass_scaling: 1.0 } }));
j7d.add(named.call("j7d_damped", "four times the mass damping of the push (80 1/s), to 4 mm", push4 + #{ damping: 80.0 }));
j7d.add(named.call("j7d_p20", "joint penalty 20 E", #{ numerics: #{ penalty: 20.0 } }));
j7d.add(named.call("j7d_p10", "joint penalty 10 E", #{ numerics: #{ penalty: 10.0 } }));
j7d.add(named.call("j7d_uncracked_units", "units that cannot crack (elastic, crushing kept)", #{ fracturable: [] }));
j7d.add(named.call("j7d_eps15", "units' peak compressive strain 1.5 fc/E", #{ peak_strain: 1.5 }));
j7d.add(named.call("j7d_eps3", "units' peak compressive strain 3 fc/E", #{ peak_strain: 3.0 }));

dry.add(named.call("dry_30", "30 kN (pushed at 25 mm/s)", #{ vertical: 30*kN, rate: 25*mm_s, push: 4*mm }));
dry.add(named.call("dry", "fdem, granite blocks, mu = 0.62, 100 kN", #{ push: 5*mm, _record: true }));
dry.add(named.call("dry_200", "200 kN", #{ vertical: 200*kN, push: 8*mm, _record: true }));
dry.add(named.call("dry_beam", "100 kN, beam rotation held (x prescribed on every beam node)", #{ load_at: "beam", push: 3*mm }));
dry.add(named.call("dry_60", "100 kN, stones meshed at 60 mm (the default before 15 December 2026)", #{ mesh: 60*mm, push: 5*mm }));

// ---- the page

// a number as the reference table gives it: no decimals when it has none
fn plain(x) { if x == x.floor() { fixed(x, 0) } else { x.to_string() } }

// an error in per cent: one decimal below 1 %, else none
fn err_pct(v, reference) {
    let e = 100.0 * (v / reference - 1.0);
    if e.abs() < 1.0 { signed(e, 1) + " %" } else { signed(e, 0) + " %" }
}

fn yes(b) { if b { "yes" } else { "**no**" } }

// the force (kN) against the top displacement (mm) of case `k`, from δ = 0 on
fn curve(r, m, k) {
    let d = r.column(k, "displacement_m");
    let f = r.column(k, "force_N");
    let c = #{ label: m.label[k], x: [], y: [] };
    for i in 0..d.len() {
        if d[i] >= 0.0 { c.x.push(d[i] * 1e3); c.y.push(f[i] / 1e3); }
    }
    c
}

// the reference row of `wall` from `source`, or ()
fn reference(refs, wall, source) {
    for i in 0..refs.wall.len() {
        if refs.wall[i] == wall && refs.source[i] == source {
            return #{ peak: refs.peak_kN[i], low: refs.low_kN[i], high: refs.high_kN[i] };
        }
    }
    ()
}

fn peer_peak(c) {
    let best = #{ f: 0.0, d: 0.0 };
    for i in 0..c.force_kN.len() {
        if c.force_kN[i] > best.f { best = #{ f: c.force_kN[i], d: c.displacement_mm[i] }; }
    }
    best
}

fn reduce(r) {
    let m = #{
        name: r.param("_name"), label: r.param("_label"), state: r.state(), sets: r.sets(),
        scene: r.scene(), steps: r.summary("steps"), wall: r.wall_time(),
        peak: r.smoothed_peak("force_N", "displacement_m").map(|v| v / 1e3),
        at: r.smoothed_peak_at("force_N", "displacement_m").map(|v| v * 1e3),
        raw: r.peak("force_N").map(|v| v.abs() / 1e3),
        f2: r.value_at("force_N", "displacement_m", 0.002).map(|v| v / 1e3),
        broken: r.summary("broken_crack_elements")
    };
    let k = |name| m.name.index_of(name);
    let pk = |name| m.peak[k.call(name)];
    let refs = read_table("../tests/data/validation_peaks.csv");
    let peer_dir = "tests/data/peer-oofem-j4d";
    let peer = #{
        free: read_table("../" + peer_dir + "/free_set_L.csv"),
        held: read_table("../" + peer_dir + "/held_set_L.csv"),
        uncracked: read_table("../" + peer_dir + "/held_set_L_units_uncracked.csv")
    };
    let minutes = 0.0;
    for t in m.wall { minutes += t / 60.0; }
    let j4 = pk.call("j4d");
    let j7 = pk.call("j7d");
    let kj4 = k.call("j4d");
    // the held beam's reaction on top of the pre-compression at J4D's peak (kN)
    let added = -r.value_near("vertical_N", "displacement_m", m.at[kj4] / 1e3)[kj4] / 1e3;
    let uncracked = pk.call("j7d_uncracked_units");
    let lin4 = pk.call("j4d_linear") / j4;
    let lin7 = pk.call("j7d_linear") / j7;

    let md = "# Validation\n\n" +
        `Generated by ``fdem validate --docs`` (the study ``studies/validation.rhai``; it reruns every analysis below, about ${fixed(minutes, 0)} minutes on the 2-core VM, and rewrites this page and ``docs/img/validation/``). ` +
        "The walls are those of the reference paper, section 3: the TU Eindhoven shear walls J4D, J5D and J7D (Raijmakers & Vermeltfoort 1992) and Oliveira's (2003) dry-stone wall. Scripts: `scripts/j4d.rhai`, `scripts/j5d.rhai`, `scripts/j7d.rhai`, `scripts/dry_stone_wall.rhai`; the variants are the same scripts with `--set` values (listed per run below). No parameter differs between walls except the pre-compression and the mortar values of Table 1.\n\n";
    // ---- in short
    md += "## In short\n\n";
    md += `- **The peaks miss their targets.** On the default mesh J4D peaks at ${fixed(j4, 1)} kN (${err_pct(j4, 50.0)} against the recalled 50 kN) and J7D at ${fixed(j7, 1)} kN (${err_pct(j7, 145.0)} against 145 kN), so J7D/J4D is ${fixed(j7 / j4, 2)} against the tests' 2.5–3.3. Linear units raise J4D by ${fixed(lin4, 2)} × and J7D by ${fixed(lin7, 2)} ×, which ${if lin4 >= 1.15 && lin4 <= 1.35 && lin7 >= 0.95 && lin7 <= 1.05 { "lie in" } else { "do not lie in" }} the targets drawn from the paper (1.15–1.35 and 0.95–1.05).` + "\n";
    md += `- **Why J4D is high.** The held beam adds ${fixed(added, 0)} kN of compression by J4D's peak, ${fixed(added / 29.7, 1)} times the pre-compression of 29.7 kN (section "Stiffness of the vertical restraint"). The rig's real stiffness is not known here. The paper's FDEM, with the vertical movements of the beams prevented (its section 3), agreed with the test and with Lourenço's micro-model. Two things here would let a model with that restraint land on the test: a rig of a finite stiffness, or crack elements whose penalty is only 1–2 E, which halves the wall's elastic stiffness (section "What the numbers say"). The paper gives neither its rig nor its penalty, so which of them, if either, explains its agreement is not found yet.` + "\n";
    md += `- **Why J7D is low.** Once the head joints fail, the cracks run on through the units beside them, in vertical shear and then tension. Units that cannot crack carry about ${fixed(uncracked, 0)} kN, ${if uncracked < 145.0 { "still below" } else { "above" }} the test (section "What the numbers say").` + "\n";
    let pf = peer_peak(peer.free);
    let pu = peer_peak(peer.uncracked);
    let n = peer.held.force_kN.len() - 1;
    let kf = k.call("j4d_free");
    md += `- **An independent code.** OOFEM with Lourenço's composite interface model (a peer's runs, ``${peer_dir}``: Lourenço's parameter set for the 0.30 MPa walls, not Table 1, so the two codes do not model the same material): with the top free to rise it peaks at ${fixed(pf.f, 1)} kN at ${fixed(pf.d, 2)} mm against fdem's ${fixed(m.peak[kf], 1)} kN at ${fixed(m.at[kf], 2)} mm; with the beam held and units that cannot crack at ${fixed(pu.f, 1)} kN at ${fixed(pu.d, 1)} mm (76.9 kN on its finer mesh) against fdem's ${fixed(j4, 1)} kN at ${fixed(m.at[kj4], 2)} mm with cracking units; its held run with cracking units stops converging at ${fixed(peer.held.force_kN[n], 1)} kN, ${fixed(peer.held.displacement_mm[n], 2)} mm. Both codes rise far above the test's ≈ 50 kN once the held beam adds compression. Their curves are drawn beside fdem's under the J4D chart.` + "\n";
    md += include("validation_sensitivity_short.md") + "\n";
    // ---- references
    md += "## Reference data and how reliable it is\n\nThe reference values are in `tests/data/validation_peaks.csv`. The paper's figures (the experimental curves and its own FDEM curves) are not available here, and no digitised curve could be found, so every reference is a **peak with a band**, drawn as a shaded band on the charts, never as a curve:\n\n| wall | source | peak (kN) | band (kN) | reliability |\n|---|---|---|---|---|\n";
    for i in 0..refs.wall.len() {
        md += `| ${refs.wall[i]} | ${refs.source[i]} | ${plain(refs.peak_kN[i])} | ${plain(refs.low_kN[i])}–${plain(refs.high_kN[i])} | ${refs.reliability[i]} |` + "\n";
    }
    md += "\n" + include("validation_peer.md");
    // ---- peaks
    md += "\n## Peak loads\n\n| wall | run | fdem peak (kN) | at δ (mm) | experiment, recalled (kN) | error | seed paper FDEM, derived (kN) | error | target | met |\n|---|---|---|---|---|---|---|---|---|---|\n";
    // the accuracy issue's targets against the experiment (%): none for the dry-stone wall
    for row in [["J4D", "j4d", -15.0, 15.0], ["J5D", "j5d", -15.0, 15.0], ["J7D", "j7d", -5.0, 20.0], ["DRY", "dry", (), ()]] {
        let kk = k.call(row[1]);
        let p = m.peak[kk];
        let e = reference(refs, row[0], "experiment");
        let f = reference(refs, row[0], "derived: seed paper FDEM");
        let exp = if type_of(e) == "()" { "not available | – | cannot be judged" } else {
            let x = 100.0 * (p / e.peak - 1.0);
            `${plain(e.peak)} (${plain(e.low)}–${plain(e.high)}) | ${err_pct(p, e.peak)} | ${yes(x >= row[2] && x <= row[3])}`
        };
        let parts = exp.split(" | ");
        let fd = if type_of(f) == "()" { "– | –" } else { `${plain(f.peak)} | ${err_pct(p, f.peak)}` };
        let target = if type_of(row[2]) == "()" { "–" } else { `${signed(row[2], 0)} … ${signed(row[3], 0)} %` };
        md += `| ${row[0]} | ${row[1]} | ${fixed(p, 1)} | ${fixed(m.at[kk], 2)} | ${parts[0]} | ${parts[1]} | ${fd} | ${target} | ${parts[2]} |` + "\n";
    }
    md += "\nRatios, which do not depend on the uncertain absolute values (targets of the accuracy issue, from the tests and the paper's relative findings):\n\n| ratio | fdem | target | met |\n|---|---|---|---|\n";
    for row in [["J7D / J4D peak", j7 / j4, 2.5, 3.3], ["J4D linear / nonlinear units", lin4, 1.15, 1.35], ["J7D linear / nonlinear units", lin7, 0.95, 1.05]] {
        md += `| ${row[0]} | ${fixed(row[1], 2)} | ${fixed(row[2], 2)}–${fixed(row[3], 2)} | ${yes(row[1] >= row[2] && row[1] <= row[3])} |` + "\n";
    }
    let f4 = m.f2[kj4];
    md += "\n" + `How much the J4D peak and the curve before it depend on the mesh is in the section "Mesh convergence" below. The force at 2 mm, on J4D's plateau, is ${fixed(f4, 1)} kN on the default mesh (${err_pct(f4, 50.0)} against 50 kN), and with it in place of the J4D peak the J7D/J4D ratio is ${fixed(j7 / f4, 2)} (the J7D peak is converged in the mesh).` + "\n\n";
    md += "Peaks are of the force averaged over a window of ±0.125 mm of top displacement, so that the short dynamic spikes at crack events are not counted; the single largest values are in the run table at the end.\n\nJ4D and J5D are nominally the same wall (same geometry, pre-compression and Table 1 values); J5D is run from its own script, `scripts/j5d.rhai`, so a difference between the two rows is numerical (the push length and the order in which cracks open), not physical.\n\n";
    // ---- charts
    let peer_curves = [
        peer.free + #{ label: "OOFEM (peer, Lourenço's set): top free" },
        peer.uncracked + #{ label: "OOFEM: held, units uncracked" },
        peer.held + #{ label: "OOFEM: held (stops converging)" }
    ].map(|c| #{ label: c.label, x: c.displacement_mm, y: c.force_kN });
    let title = "J4D: fdem and an independent code (OOFEM, Lourenço's interface model)";
    r.compare_chart("img/validation/j4d_peer.png", #{ title: title, x: "top displacement (mm)", y: "horizontal force (kN)",
        curves: [curve(r, m, kj4), curve(r, m, kf)] + peer_curves, bands: [] });
    md += `![${title}](img/validation/j4d_peer.png)` + "\n\n";
    for chart in [
        ["J4D", ["j4d", "j4d_linear", "j4d_slow", "j4d_delaunay", "j4d_free", "j4d_rig_1e9", "j4d_rig_3e8", "j4d_rig_1e8"], "j4d.png", "J4D / J5D: horizontal force against top displacement"],
        ["J7D", ["j7d", "j7d_linear"], "j7d.png", "J7D: horizontal force against top displacement"],
        ["DRY", ["dry_30", "dry", "dry_200", "dry_beam"], "dry.png", "Dry-stone wall: horizontal force against top displacement"]
    ] {
        let bands = [];
        for i in 0..refs.wall.len() {
            if refs.wall[i] != chart[0] { continue; }
            let lo = refs.low_kN[i];
            let hi = refs.high_kN[i];
            bands.push(#{ label: `${refs.source[i]} (${plain(lo)}–${plain(hi)} kN)`, low: lo, high: if hi > lo * 1.001 { hi } else { lo * 1.001 } });
        }
        r.compare_chart("img/validation/" + chart[2], #{ title: chart[3], x: "top displacement (mm)", y: "horizontal force (kN)",
            curves: chart[1].map(|id| curve(r, m, k.call(id))), bands: bands });
        md += `![${chart[3]}](img/validation/${chart[2]})` + "\n\n";
    }
    // ---- variants
    let pl = pk.call("j4d_linear");
    let ps = pk.call("j4d_slow");
    let pm = pk.call("j4d_mass1");
    let pc = pk.call("j4d_delaunay");
    let pfr = m.peak[kf];
    let p7l = pk.call("j7d_linear");
    md += `## Linear against nonlinear units` + "\n\n" + `The paper finds about +25 % peak for J4D/J5D with linear-elastic units and no significant difference for J7D.` + "\n\n| wall | nonlinear (kN) | linear (kN) | linear / nonlinear | paper |\n|---|---|---|---|---|\n" +
        `| J4D/J5D | ${fixed(j4, 1)} | ${fixed(pl, 1)} | ${signed(100.0 * (pl / j4 - 1.0), 0)} % | about +25 % |` + "\n" +
        `| J7D | ${fixed(j7, 1)} | ${fixed(p7l, 1)} | ${signed(100.0 * (p7l / j7 - 1.0), 0)} % | no significant difference |` + "\n\n" +
        "The same ratio on finer grids is in the section \"Mesh convergence\" below.\n\n";
    let vmax = -r.peak("vertical_N")[kj4] / 1e3;
    md += "## Loading rate, mesh and boundary condition (J4D)\n\n| change | peak (kN) | against the default run |\n|---|---|---|\n" +
        `| default: 100 mm/s, [6, 3] grid per unit, mass scaling 2, top beam held vertically | ${fixed(j4, 1)} | – |` + "\n" +
        `| half the loading rate, 50 mm/s | ${fixed(ps, 1)} | ${err_pct(ps, j4)} |` + "\n" +
        `| no mass scaling (half the inertia) | ${fixed(pm, 1)} | ${err_pct(pm, j4)} |` + "\n" +
        `| Delaunay mesh, 40 mm | ${fixed(pc, 1)} | ${err_pct(pc, j4)} |` + "\n" +
        `| top beam free vertically, pre-compression constant | ${fixed(pfr, 1)} (at ${fixed(m.at[kf], 2)} mm) | ${err_pct(pfr, j4)} |` + "\n\n" +
        `- **Loading rate and inertia.** Halving the rate changes the peak by ${err_pct(ps, j4)}, and halving the inertia (no mass scaling) by ${err_pct(pm, j4)}: inertia is not what sets the peak at 100 mm/s with the default mass scaling 2, so the default is quasi-static enough for the peak (the post-peak drops are dynamic either way).` + "\n" +
        `- **Mesh.** The structured [6, 3] grid per unit and a 40 mm Delaunay mesh differ by ${err_pct(pc, j4)} at the peak: cracks through units can only follow element edges, so the unit mesh changes the crack path and the peak. Over seven meshes the peak spreads more than that, while the curve before it does not (section "Mesh convergence" below): this is the largest numerical uncertainty of these runs.` + "\n" +
        `- **Boundary condition.** With the top beam held vertically, as the test is described, the wall cannot lift as it rocks and cracks, and the restraint adds compression: the beam's vertical reaction grows from 0 to ${fixed(vmax, 0)} kN on top of the 29.7 kN pre-compression. With the pre-compression held constant instead the peak is ${fixed(pfr, 1)} kN. The experimental peak lies between the two idealisations; the real test rig restrained the beam with a finite stiffness that is not known here, so neither idealisation is the test exactly.` + "\n\n";
    md += "## What the J7D peak does not depend on\n\nJ7D is below the test and further below the paper's FDEM. These runs change one numerical or modelling choice each:\n\n| change | J7D peak (kN) | against the default run |\n|---|---|---|\n" +
        `| default: 100 mm/s, mass damping 20 1/s, mass scaling 2, joint penalty 40 E, selective mass auto | ${fixed(j7, 1)} | – |` + "\n";
    let spread = 0.0;
    for id in ["j7d_slow", "j7d_mass1", "j7d_damped", "j7d_p20", "j7d_p10"] {
        let p = pk.call(id);
        md += `| ${m.label[k.call(id)]} | ${fixed(p, 1)} | ${signed(100.0 * (p / j7 - 1.0), 1)} % |` + "\n";
        spread = spread.max((p / j7 - 1.0).abs());
    }
    md += `| units that cannot crack (elastic, crushing kept) | ${fixed(uncracked, 1)} | ${err_pct(uncracked, j7)} |` + "\n\n" +
        `Rate, inertia, damping and joint penalty move the J7D peak by at most ${fixed(100.0 * spread, 1)} %: it is converged in them and quasi-static. Even with units that cannot crack the peak is ${fixed(uncracked, 1)} kN, so the cracks through units take ${fixed(100.0 * (1.0 - j7 / uncracked), 0)} % off it, and the joints alone carry ${if uncracked < 167.0 { "less" } else { "more" }} than the derived paper value of 167 kN.` + "\n\n";
    let eps = |a, b| `${fixed(pk.call(a), 1)} (${err_pct(pk.call(a), b)})`;
    md += "## An assumed value: the units' peak compressive strain\n\nThe paper gives no peak strain for the units' compression curves; fdem assumes εc = 2 fc/E per axis (`docs/materials.md`). `--set peak_strain=k` sets k fc/E:\n\n| εc | J4D peak (kN) | J7D peak (kN) |\n|---|---|---|\n" +
        `| 1.5 fc/E | ${eps.call("j4d_eps15", j4)} | ${eps.call("j7d_eps15", j7)} |` + "\n" +
        `| 2 fc/E (default) | ${fixed(j4, 1)} | ${fixed(j7, 1)} |` + "\n" +
        `| 3 fc/E | ${eps.call("j4d_eps3", j4)} | ${eps.call("j7d_eps3", j7)} |` + "\n\n" +
        "The assumption moves neither wall by more than a few per cent, so it does not explain their distance from the tests.\n\n";
    // ---- dry-stone wall
    md += "## Dry-stone wall: vertical load and loading\n\nThe beam is pushed at one point (its lower left corner) so that it may rotate and lift, with the vertical load constant. The sliding bound is μ (N + W) with the stones' and the beam's weight W = 6.7 kN.\n\n| vertical load (kN) | peak (kN) | sliding bound μ(N + W) (kN) | peak / bound |\n|---|---|---|---|\n";
    let below = true;
    let rising = true;
    let last = 0.0;
    for row in [["dry_30", 30.0], ["dry", 100.0], ["dry_200", 200.0]] {
        let p = pk.call(row[0]);
        let bound = 0.62 * (row[1] + 6.7);
        md += `| ${fixed(row[1], 0)} | ${fixed(p, 1)} | ${fixed(bound, 1)} | ${fixed(p / bound, 2)} |` + "\n";
        below = below && p < bound;
        rising = rising && p > last;
        last = p;
    }
    let d30 = k.call("dry");
    let d60 = k.call("dry_60");
    md += "\n" + `Targets of the accuracy issue: the peak stays below the sliding bound at every load: ${yes(below)}; it rises with the vertical load: ${yes(rising)}. With the beam's rotation held (x prescribed on every beam node, the loading of earlier versions) the 100 kN wall carries ${fixed(pk.call("dry_beam"), 1)} kN.` + "\n\n" +
        `Stone mesh (100 kN, pushed 5 mm): at 30 mm, the default, the peak is ${fixed(m.peak[d30], 1)} kN and ${fixed(m.broken[d30], 0)} crack elements inside stones have broken; at 60 mm, the mesh before 15 December 2026, ${fixed(m.peak[d60], 1)} kN and ${fixed(m.broken[d60], 0)} broken. A 60 mm mesh cannot resolve the stress under the rotating wall's toe, so its stones do not split at 100 kN.` + "\n\n";
    // ---- the sensitivity studies, kept as text
    md += include("validation_sensitivity.md") + "\n";
    // ---- crack sequence and pictures
    md += `## Crack sequence` + "\n\n" + `The paper: horizontal tensile cracks in the bottom and top bed joints first, then a diagonal stepped crack that runs through units and leads to collapse. First broken crack element of each kind, from the recording (` + "`" + `fdem replay out/validation/cases/${r.id()[kj4]}/run.mcap` + "`" + `):` + "\n\n";
    let beams_first = false;
    for id in ["j4d", "j7d"] {
        let seq = r.crack_sequence(k.call(id));
        if id == "j4d" {
            beams_first = seq.len() >= 2 && seq.extract(0, 2).all(|s| s.kind == "bottom bed joint" || s.kind == "top bed joint");
        }
        md += `- ${id.to_upper()}: ${join(seq.map(|s| s.kind + " at " + fixed(s.at_m * 1e3, 2) + " mm"), ", then ")}` + "\n";
    }
    md += "\n" + `The paper's sequence for J4D/J5D, bed joints against both beams before any other crack element: ${yes(beams_first)}.` + "\n\n";
    let after = m.at[kj4] + 0.3;
    r.render(kj4, "img/validation/j4d_breakdown.png", after / 1e3);
    md += `### J4D crack pattern just after the peak (${fixed(after, 1)} mm)` + "\n\nBroken crack elements red, damaged (D > 0.5) orange, deformation at true scale.\n\n![J4D after the peak](img/validation/j4d_breakdown.png)\n\n### J4D collapse sequence (the paper's Figure 8)\n\n";
    for mm in [18, 21, 24] {
        r.render(kj4, `img/validation/j4d_${mm}mm.png`, mm.to_float() / 1e3);
        md += `δ = ${mm} mm:` + "\n\n" + `![J4D at ${mm} mm](img/validation/j4d_${mm}mm.png)` + "\n\n";
    }
    let kj7 = k.call("j7d");
    r.render(kj7, "img/validation/j7d_breakdown.png", (m.at[kj7] + 0.3) / 1e3);
    md += "### J7D crack pattern just after the peak\n\n![J7D after the peak](img/validation/j7d_breakdown.png)\n\n";
    r.render(k.call("dry"), "img/validation/dry_failure.png");
    r.render(k.call("dry_200"), "img/validation/dry_200_failure.png");
    md += "### Dry-stone wall at the end of the push (100 kN, then 200 kN)\n\n![dry-stone wall, 100 kN](img/validation/dry_failure.png)\n\n![dry-stone wall, 200 kN](img/validation/dry_200_failure.png)\n\n";
    // ---- runs
    md += "## Runs\n\n| run | script and settings | steps | wall time (s) | end | peak, smoothed (kN) | largest single value (kN at mm) |\n|---|---|---|---|---|---|---|\n";
    for i in 0..r.len() {
        let at_raw = r.value_near("displacement_m", "force_N", r.peak("force_N")[i])[i] * 1e3;
        md += `| ${m.name[i]} | ``scripts/${m.scene[i]}.rhai ${m.sets[i]}`` | ${fixed(m.steps[i], 0)} | ${fixed(m.wall[i], 0)} | ${m.state[i]} | ${fixed(m.peak[i], 1)} | ${fixed(m.raw[i], 1)} at ${fixed(at_raw, 2)} |` + "\n";
    }
    md += include("validation_notes.md");
    r.write("validation.md", md);
}
