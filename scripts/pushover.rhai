// The default main job: a small running-bond wall between steel beams, pre-compressed
// at 0.30 MPa, then pushed horizontally at its top beam until the force has dropped
// well past its peak. The beam's horizontal motion is prescribed on all its nodes, so it
// cannot rotate; it stays free vertically and keeps carrying the pre-compression.
// Materials after Lourenço (1996) for the TU Eindhoven walls, see fdem-formulas §7.
import "bonds" as bonds;

let s = scene();
s.material("brick", #{ Ex: 7520*MPa, Ey: 3960*MPa, nu: 0.09, density: 1800*kg_m3,
                       ft: 2.0*MPa, fs: 2.8*MPa, GfI: 80*N_m, GfII: 500*N_m, mu: 1.0,
                       friction: 0.75, damping: 0.05 });
s.material("mortar", #{ E: 7520*MPa, nu: 0.09, density: 1800*kg_m3,
                        ft: 0.25*MPa, fs: 0.35*MPa, GfI: 18*N_m, GfII: 125*N_m, mu: 0.75 });
s.material("steel", #{ E: 210*GPa, nu: 0.3, density: 7850*kg_m3, ft: 400*MPa, GfI: 1e5,
                       friction: 0.75, damping: 0.05 });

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
