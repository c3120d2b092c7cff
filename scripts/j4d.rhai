// TU Eindhoven shear wall J4D (Raijmakers & Vermeltfoort 1992), as in the reference paper:
// 990 x 1000 mm, 16 active courses between steel beams, pre-compression first and held,
// then the top beam is pushed horizontally with its vertical motion and rotation held.
// Writes displacement_m (top beam, horizontal) and force_N (its horizontal reaction).
// Variants: fdem script scripts/j4d.rhai --set law=linear --set push=8*mm --set rate=50*mm_s
//           --set mesh=40*mm --set vertical=free --set 'numerics=#{ dt_safety: 0.3 }'
//           --set 'numerics=#{ selective_mass: 0.0 }' (lumped mass; the default is "auto", β = 63 on the [6, 3] grid at the penalty 40 E)
//           --set precompression=1.2*MPa (instead of the test's 0.30 MPa)
//           --set vertical=1.5e8 (a rig of finite vertical stiffness, N/m, instead of the held beam;
//           the rig study of docs/validation.md: the test's rig stiffness is not known)
//           (see docs/validation.md and docs/speed-accuracy.md)
import "typologies" as walls;

let s = scene();
walls::tu_eindhoven_test(s, "J4D", #{
    law: param("law", "nonlinear"),
    mesh: param("mesh", [6, 3]),
    rate: param("rate", 100*mm_s),
    push: param("push", 24*mm),
    vertical: param("vertical", "hold"),
    numerics: param("numerics", #{}),
    damping: param("damping", 20.0),
    fracturable: param("fracturable", ()),
    unit_cracks: param("unit_cracks", "everywhere"),
    peak_strain: param("peak_strain", 2.0),
    works: param("works", false),
    precompression: param("precompression", ())
});
let r = s.run();
print(`J4D: ${r.state}, peak force ${r.peak("force_N") / 1000.0} kN`);
