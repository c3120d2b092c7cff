// A dry-stone shear wall after Oliveira (2003): granite stones in dry joints
// (friction μ = 0.62), 100 kN of vertical load on a steel beam, then pushed horizontally.
import "materials" as materials;
import "stone" as stone;
import "protocols" as protocols;

let s = scene();
materials::granite(s, "nonlinear");
materials::steel(s);
let L = 1.0;
let H = 1.0;
let t = 0.2;
s.block("base", rect(-0.05, -0.1, L + 0.1, 0.1), #{ material: "steel", fidelity: "elastic", size: 0.1, thickness: t });
stone::courses(s, #{ x0: 0.0, y0: 0.0, length: L, height: H, stone_w: 0.25, stone_h: 0.15,
                     scatter: 0.2, slant: 0.0, seed: 2003, material: "granite", size: 0.06,
                     thickness: t, prefix: "g" });
s.block("beam", rect(0.0, H, L, 0.1), #{ material: "steel", fidelity: "elastic", size: 0.1, thickness: t });
s.fix(#{ body: "base" });
s.gravity(g_earth);
let n = s.pressure(#{ body: "beam", side: "top" }, 100*kN / (L * t));
s.measure("displacement_m", "displacement_x", #{ body: "beam" });
s.measure("force_N", "reaction_x", #{ body: "beam" });
s.phase("load", #{ duration: 20*ms, ramp: [#{ load: n, to: 1.0, over: 10*ms }], mass_damping: 300.0 });
protocols::pushover(s, "push", #{ body: "beam" }, 100*mm_s, 10*mm, "force_N", 0.5, 30.0);
let r = s.run();
print(`dry-stone wall: ${r.state}, peak force ${r.peak("force_N") / 1000.0} kN`);
