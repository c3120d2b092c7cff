// A semicircular arch of 15 granite voussoirs on two piers, dry joints (friction only),
// under its own weight and then a point load on a haunch voussoir, raised over 100 ms.
import "typologies" as walls;
import "protocols" as protocols;

let s = scene();
walls::arch_on_piers(s, 1.0, 0.12, 0.2, 0.4, 0.2, 15);
let q = s.force(#{ body: "v11", side: "top" }, 0.0, -20*kN);
protocols::settle(s, "settle", 30*ms, 300.0);
protocols::force_ramp(s, "load", q, 100*ms, 50.0);
let r = s.run();
print(`arch: ${r.state}, crown displacement ${r.peak("crown_drop_m") * 1000.0} mm`);
