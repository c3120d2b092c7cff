// A running-bond wall with a window and a steel lintel, pre-compressed and pushed.
import "typologies" as walls;
import "protocols" as protocols;

let s = scene();
let w = walls::beam_wall(s, #{ length: 880*mm, courses: 8, unit_w: 220*mm, unit_h: 62*mm, thickness: 100*mm,
                               size: 40*mm, variant: "J4D", law: "nonlinear", precompression: 0.30*MPa,
                               window: [330*mm, 124*mm, 220*mm, 248*mm] });
s.phase("precompress", #{ duration: 10*ms, ramp: [#{ load: w.precompression, to: 1.0, over: 6*ms }], mass_damping: 500.0 });
protocols::pushover(s, "push", #{ body: "beam" }, 80*mm_s, 3*mm, "force_N", 0.6, 30.0);
let r = s.run();
print(`window wall: ${r.state}, peak force ${r.peak("force_N") / 1000.0} kN`);
