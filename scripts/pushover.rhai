// The default main job: a small running-bond wall between steel beams, pre-compressed
// at 0.30 MPa, then pushed horizontally at its top beam until the force has dropped
// well past its peak. The beam's horizontal motion is prescribed on all its nodes, so it
// cannot rotate; it stays free vertically and keeps carrying the pre-compression.
// Materials: the J4D presets of stdlib/materials.rhai (paper Table 1, Lourenço 1996).
import "bonds" as bonds;
import "materials" as materials;

let s = scene();
materials::tu_eindhoven(s, "J4D", "nonlinear");
materials::steel(s);

let L = 660*mm;        // three units long
let courses = 6;
let unit_h = 62*mm;
let H = courses * unit_h;
let t = 100*mm;

s.block("base", rect(0, -50*mm, L, 50*mm), #{ material: "steel", fidelity: "elastic", size: 40*mm, thickness: t, group: "wall" });
s.block("beam", rect(0, H, L, 50*mm), #{ material: "steel", fidelity: "elastic", size: 40*mm, thickness: t, group: "wall" });
bonds::running_bond(s, #{ x0: 0.0, y0: 0.0, length: L, courses: courses, unit_w: 220*mm, unit_h: unit_h,
                          material: "brick", size: 40*mm, thickness: t, group: "wall", prefix: "b" });
s.bond("wall", "mortar");

s.fix(#{ body: "base" });
s.gravity(g_earth);
let pre = s.pressure(#{ body: "beam", side: "top" }, 0.30*MPa);

s.measure("displacement_m", "displacement_x", #{ body: "beam" });
s.measure("force_N", "reaction_x", #{ body: "beam" });
s.measure("uplift_m", "displacement_y", #{ body: "beam" });

s.phase("precompress", #{ duration: 10*ms, ramp: [#{ load: pre, to: 1.0, over: 6*ms }], mass_damping: 500.0 });
s.phase("push", #{
    duration: 50*ms,
    move: [#{ nodes: #{ body: "beam" }, x: 80*mm_s }],
    velocity_ramp: 5*ms,
    mass_damping: 30.0,
    stop_when: [#{ measure: "force_N", drops_below: 0.6 }, #{ measure: "displacement_m", reaches: 3*mm }]
});

let r = s.run();
print(`pushover: ${r.state}, peak force ${r.peak("force_N") / 1000.0} kN, ${r.steps} steps`);
