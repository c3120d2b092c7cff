// A small running-bond wall under a cyclic horizontal displacement protocol:
// one cycle at ±0.3 mm and one at ±0.6 mm, after a 0.30 MPa pre-compression.
import "typologies" as walls;
import "protocols" as protocols;

let s = scene();
let w = walls::beam_wall(s, #{ length: 660*mm, courses: 6, unit_w: 220*mm, unit_h: 62*mm, thickness: 100*mm,
                               size: 40*mm, variant: "J4D", law: "nonlinear", precompression: 0.30*MPa });
s.phase("precompress", #{ duration: 10*ms, ramp: [#{ load: w.precompression, to: 1.0, over: 6*ms }], mass_damping: 500.0 });
protocols::cyclic(s, "cycle", #{ body: "beam" }, [0.3*mm, 0.6*mm], 1, 80*mm_s, 30.0);
let r = s.run();
print(`cyclic wall: ${r.state}, peak force ${r.peak("force_N") / 1000.0} kN`);
