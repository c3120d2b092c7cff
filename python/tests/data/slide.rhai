// A rigid block on a rigid base, pushed sideways by `push` times its weight with friction
// `mu`: it slides when push > mu, at (push − mu)·g. `duration` of the push (s).
let mu = param("mu", 0.3);
let push = param("push", 0.7);
let duration = param("duration", 0.05);
if push < 0.0 { throw "push must not be negative"; }
let s = scene();
s.material("stone", #{ E: 1*GPa, nu: 0.2, density: 2000*kg_m3, ft: 3*MPa, GfI: 100*N_m, friction: mu });
s.block("base", rect(-0.3, -0.05, 0.6, 0.05), #{ material: "stone", fidelity: "rigid", grid: [6, 1], thickness: 0.1 });
s.block("stone", rect(-0.05, 0.0, 0.1, 0.05), #{ material: "stone", fidelity: "rigid", grid: [2, 1], thickness: 0.1 });
s.fix(#{ body: "base" });
s.gravity(g_earth);
let f = s.force(#{ body: "stone" }, push * 0.1 * 0.05 * 0.1 * 2000 * g_earth, 0);
s.measure("slide_m", "displacement_x", #{ body: "stone" });
s.phase("settle", #{ duration: 0.02, mass_damping: 200.0 });
s.phase("push", #{ duration: duration, ramp: [#{ load: f, to: 1.0, over: 0.0001 }] });
s.run();
