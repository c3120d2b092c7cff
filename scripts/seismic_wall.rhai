// A free-standing dry-stone wall shaken out of its plane by a ground motion until it
// falls: the model is the wall's cross-section, 0.5 m thick and 1.8 m high, granite
// stones (rigid: they rock, slide and strike, they do not crack) laid two to a course in
// irregular courses on a granite footing that follows the record, scaled to a PGA; the
// wall settles under its
// weight first, then the record starts with the phase `shake` (one clock for the whole
// run). Recorded to MCAP and Rerun. The record, scripts/records/synthetic_01.AT2, is
// synthetic and public domain (make_synthetic.py beside it says how it was made).
// Variants: --set pga=0.3*g_earth (default 0.6 g; at 0.3 g it stands), --set record=records/other.AT2,
// --set height=0.9 (a lower wall),
// --set fidelity=fracturable (stones that may split: slower), --set seed=7.
import "materials" as materials;
import "stone" as stone;

let s = scene();
s.numerics(param("numerics", #{}));
materials::granite(s, "linear");
let length = 0.5;
let height = param("height", 1.8);
// the length of wall the section stands for (m)
let thickness = 1.0;
let n = stone::courses(s, #{ x0: 0.0, y0: 0.0, length: length, height: height,
    stone_w: 0.25, stone_h: 0.15, scatter: 0.25, slant: 0.04, seed: param("seed", 2003),
    material: "granite", size: param("mesh", 250*mm), thickness: thickness, prefix: "w",
    fidelity: param("fidelity", "rigid") });
s.block("footing", rect(-0.75, -0.1, length + 1.5, 0.1),
    #{ material: "granite", fidelity: "rigid", grid: [20, 1], thickness: thickness });
let quake = s.ground_motion(param("record", "records/synthetic_01.AT2"),
    #{ pga: param("pga", 0.6*g_earth), start: "shake" });
s.support(#{ nodes: #{ body: "footing" }, x: #{ history: quake }, y: "fixed" });
s.gravity(g_earth);
let top = #{ tag: "stone", region: [-2.0, height - 0.1, length + 2.0, height + 0.5] };
s.measure("top_x_m", "displacement_x", top);
s.measure("top_y_m", "displacement_y", top);
s.measure("ground_x_m", "displacement_x", #{ body: "footing" });
s.phase("settle", #{ duration: 0.2, mass_damping: param("settle_damping", 100.0) });
s.phase("shake", #{ duration: param("duration", 12.0),
    stop_when: [#{ collapse: param("collapse_speed", 2.0) }] });
// --set rrd=false records MCAP only (a build without the `rerun` feature cannot write .rrd);
// --set mcap=false no MCAP (a study's cases, which would all write the same file)
let recording = #{ fps: 50.0 };
if param("mcap", true) { recording.mcap = "seismic.mcap"; }
if param("rrd", true) { recording.rrd = "seismic.rrd"; }
let r = s.run(recording);
print(`seismic wall (${n} stones): ${r.state} after ${r.steps} steps; energy error ${r.energy_error}`);
