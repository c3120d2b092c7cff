// A fragility curve of a free-standing dry-stone wall (scripts/seismic_wall.rhai: granite
// stones in irregular courses, rigid, on a footing that follows a ground motion): walls of
// `seeds` random stone layouts shaken by the synthetic record scaled to each PGA. A wall
// has collapsed when its top drifted, relative to the ground, by more than `drift_limit`
// of its height at any time; the probability of collapse against the PGA is fitted by a
// lognormal curve by maximum likelihood (median, β, 95 % bands). Run with
//   fdem study studies/fragility.rhai --jobs 2
// or from Python on Dask: examples/fragility.py. `--set seeds=2 --set duration=1.0
// --set height=0.45` is the small version of the tests.
let seeds = param("seeds", 4);
let pgas = param("pgas", [0.2, 0.4, 0.6, 0.8, 1.0]);
let height = param("height", 1.8);
let st = study("../scripts/seismic_wall.rhai");
st.set("duration", param("duration", 4.0));
st.set("height", height);
st.set("mcap", false);
st.set("rrd", false);
let seed_list = [];
for k in 0..seeds { seed_list.push(2003 + 17 * k); }
let pga_list = [];
for a in pgas { pga_list.push(a * g_earth); }
st.grid(#{ pga: pga_list, seed: seed_list });

fn reduce(r) {
    let height = param("height", 1.8);
    let limit = param("drift_limit", 0.1);
    let pga = r.param("pga");
    let collapsed = [];
    let drift = [];
    let x = [];
    for k in 0..r.len() {
        let top = r.column(k, "top_x_m");
        let ground = r.column(k, "ground_x_m");
        let d = 0.0;
        for i in 0..top.len() {
            d = max(d, (top[i] - ground[i]).abs());
        }
        drift.push(d / height);
        collapsed.push(d / height > limit);
        x.push(pga[k] / g_earth);
    }
    // per PGA level: walls, collapses, the observed share
    let levels = [];
    for v in x { if !levels.contains(v) { levels.push(v); } }
    levels.sort();
    let counts = [];
    let shares = [];
    for v in levels {
        let n = 0;
        let c = 0;
        for k in 0..x.len() {
            if x[k] == v { n += 1; if collapsed[k] { c += 1; } }
        }
        counts.push(`${c} of ${n}`);
        shares.push(c.to_float() / n.to_float());
    }
    let page = "# Fragility of a free-standing dry-stone wall\n\n" + `${r.len()} runs of scripts/seismic_wall.rhai (height ${height} m): ` +
        `collapse is a top drift relative to the ground above ${limit} of the height.` + "\n\n" +
        table([["PGA (g)", levels], ["collapsed", counts], ["P(collapse)", shares]]) + "\n";
    let series = [#{ label: "observed share", x: levels, y: shares, style: "markers" }];
    let fit = ();
    try {
        fit = fit_lognormal(x, collapsed);
    } catch (e) {
        page += "\nNo lognormal fit: " + e + "\n";
    }
    if fit != () {
        let xs = [];
        for i in 1..=60 { xs.push(levels[levels.len() - 1] * 1.5 * i.to_float() / 60.0); }
        let f = fragility(fit, xs);
        series += [#{ label: "lognormal fit", x: xs, y: f.p, style: "line" },
            #{ label: "95 % band", x: xs, y: f.lo, style: "reference" },
            #{ label: "", x: xs, y: f.hi, style: "reference" }];
        page += "\n" + `Lognormal fit by maximum likelihood: median ${sig(fit.median, 3)} g ` +
            `(95 %: ${sig(fit.median_lo, 3)}–${sig(fit.median_hi, 3)} g), β ${sig(fit.beta, 3)} ± ${sig(fit.beta_se, 2)}.` + "\n";
        r.write("fit.csv", "median_g,median_lo_g,median_hi_g,beta,beta_se\n" + `${fit.median},${fit.median_lo},${fit.median_hi},${fit.beta},${fit.beta_se}` + "\n");
    }
    r.chart("fragility.png", #{ title: "P(collapse) against PGA", x: "PGA (g)", y: "P(collapse)", series: series });
    page += "\n![fragility](fragility.png)\n\n" + table([["PGA (g)", x], ["seed", r.param("seed")], ["peak drift / height", drift], ["end", r.state()]]);
    r.write("fragility.md", page);
}
