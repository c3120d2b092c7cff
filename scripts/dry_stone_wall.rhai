// A dry-stone shear wall after Oliveira (2003): granite stones in dry joints
// (friction μ = 0.62), 100 kN of vertical load on a steel beam, then pushed horizontally.
import "typologies" as walls;

let s = scene();
s.numerics(param("numerics", #{}));
let w = walls::dry_stone_wall(s, 1.0, 1.0, 0.2, 2003, 100*kN);
s.phase("load", #{ duration: 20*ms, ramp: [#{ load: w.vertical, to: 1.0, over: 10*ms }], mass_damping: 300.0 });
// pushed to `push` (default 10 mm) with no end condition: dry walls shed and regain load
// in stick-slip while they slide, so a drop-below stop would end the run at the first slip
let push = param("push", 10*mm);
// 50 mm/s: at 100 mm/s the sliding wall is inertial (docs/speed-accuracy.md: +7.5 %)
let rate = param("rate", 50*mm_s);
s.phase("push", #{ duration: push / rate, move: [#{ nodes: #{ body: "beam" }, x: rate }],
                   velocity_ramp: 3*ms, mass_damping: param("damping", 30.0) });
let r = s.run();
print(`dry-stone wall: ${r.state}, peak force ${r.peak("force_N") / 1000.0} kN`);
