// A three-storey façade of 300,000 triangles at full fidelity: a running-bond wall of
// 54 × 144 units of 220 × 62.5 mm (11.9 m long, 9 m high, TU Eindhoven materials, J4D's
// mortar) with five windows of 5 × 20 units per storey under steel lintels, between a
// steel base and a steel beam; pre-compressed at 0.30 MPa, then the beam pushed
// horizontally until the force drops below 60 % of its peak, as scripts/facade.rhai.
// The scene that issue 40 asks full fidelity cannot afford: what it costs is in
// docs/performance.md ("A façade of 300,000 triangles"), from
//   fdem check studies/scenes/large_facade.rhai [--set 'numerics=#{ fidelity: "auto" }']
// Variants: --set storeys=1, --set bays=2, --set 'mesh=[4, 2]'.
import "typologies" as walls;
import "protocols" as protocols;

let s = scene();
let unit_w = 220*mm;
let unit_h = 62.5*mm;
let storeys = param("storeys", 3);
let bays = param("bays", 5);
// a storey of 48 courses (3 m); per bay a pier of 5 units and a window of 5, from course
// 12 of the storey, 20 courses high; 4 units of wall beyond the last window
let windows = [];
for st in 0..storeys {
    for b in 0..bays {
        windows.push([(3.5 + 10.0 * b) * unit_w, (12.0 + 48.0 * st) * unit_h, 5.0 * unit_w, 20.0 * unit_h]);
    }
}
let w = walls::beam_wall(s, #{
    length: (10.0 * bays + 4.0) * unit_w, courses: 48 * storeys, unit_w: unit_w, unit_h: unit_h,
    thickness: 100*mm, size: param("mesh", [8, 3]), variant: "J4D", law: "nonlinear",
    precompression: 0.30*MPa, windows: windows
});
let numerics = #{ dt_safety: 0.8, selective_mass: "auto" };
numerics += param("numerics", #{});
s.numerics(numerics);
s.phase("precompress", #{ duration: 15*ms, ramp: [#{ load: w.precompression, to: 1.0, over: 10*ms }], mass_damping: 400.0 });
protocols::pushover(s, "push", #{ body: "beam" }, param("rate", 100*mm_s), param("push", 30*mm), "force_N", 0.6, param("damping", 20.0));
let r = s.run();
print(`large façade: ${r.state}, peak force ${r.peak("force_N") / 1000.0} kN`);
