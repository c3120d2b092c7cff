// A semicircular arch of 15 voussoirs on two piers, dry joints (friction only), under its
// own weight and a point load at the quarter span raised until the arch turns into a mechanism.
import "materials" as materials;
import "protocols" as protocols;

let s = scene();
materials::granite(s, "nonlinear");
materials::steel(s);
let span = 1.0;
let ring = 0.12;
let pier_h = 0.4;
let pier_w = 0.2;
let t = 0.2;
let r_in = span / 2.0;
let r_out = r_in + ring;
let cx = pier_w + r_in;
let n = 15;
s.block("ground", rect(-0.1, -0.1, span + 2.0 * pier_w + 0.2, 0.1), #{ material: "steel", fidelity: "elastic", size: 0.1, thickness: t });
s.block("pier_l", rect(0.0, 0.0, pier_w, pier_h), #{ material: "granite", size: 0.08, thickness: t });
s.block("pier_r", rect(pier_w + span, 0.0, pier_w, pier_h), #{ material: "granite", size: 0.08, thickness: t });
let pi = 3.141592653589793;
for k in 0..n {
    let a0 = pi * k / n;
    let a1 = pi * (k + 1) / n;
    let pts = [[cx + r_out * cos(a0), pier_h + r_out * sin(a0)], [cx + r_in * cos(a0), pier_h + r_in * sin(a0)],
               [cx + r_in * cos(a1), pier_h + r_in * sin(a1)], [cx + r_out * cos(a1), pier_h + r_out * sin(a1)]];
    s.block(`v${k}`, polygon(pts), #{ material: "granite", size: 0.05, thickness: t, tag: "voussoir" });
}
s.fix(#{ body: "ground" });
s.gravity(g_earth);
let q = s.force(#{ body: "v11", side: "top" }, 0.0, -20*kN);
s.measure("ground_reaction_N", "reaction_y", #{ body: "ground" });
s.measure("crown_drop_m", "displacement_y", #{ body: "v7" });
protocols::settle(s, "settle", 30*ms, 300.0);
protocols::force_ramp(s, "load", q, 100*ms, 50.0);
let r = s.run();
print(`arch: ${r.state}, crown displacement ${r.peak("crown_drop_m") * 1000.0} mm`);
