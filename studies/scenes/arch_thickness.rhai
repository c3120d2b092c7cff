// A semicircular arch of rigid voussoirs with radial dry joints on two held springings,
// under its own weight, ramped in over 0.3 s and then held for 1 s: does it stand?
// `thickness` is t/R (R = 1 m mean radius), `voussoirs` their number. Heyman's and
// Milankovitch's least thickness of a continuous arch is t/R = 0.1075; for 20 voussoirs
// the four-hinge calculation of docs/verification.md gives 0.10745.
// Bisection over t/R: fdem study studies/arch_least_thickness.rhai
let t = param("thickness", 0.12);
let n = param("voussoirs", 20);
let r_in = 1.0 - 0.5 * t;
let r_out = 1.0 + 0.5 * t;
let s = scene();
s.material("stone", #{ E: 10*GPa, nu: 0.2, density: 2400*kg_m3, ft: 3*MPa, GfI: 100*N_m, friction: 0.8 });
let rigid = #{ material: "stone", fidelity: "rigid", size: t, thickness: 1.0 };
s.block("springing0", rect(r_in, -t, t, t), rigid);
s.block("springing1", rect(-r_out, -t, t, t), rigid);
// each voussoir's arcs as chords about as long as the mesh size t (finer chords would
// make smaller triangles and a shorter step)
let pi = 3.141592653589793;
let chords = (2.0 * r_out * pi / n / t).ceiling().to_int().max(2);
if chords > 64 { throw `${chords} chords per voussoir: give fewer, thicker voussoirs`; }
for k in 0..n {
    let a0 = pi * k / n;
    let a1 = pi * (k + 1) / n;
    let pts = [];
    for j in 0..=chords {
        let a = a0 + (a1 - a0) * j / chords;
        pts.push([r_out * a.cos(), r_out * a.sin()]);
    }
    for j in 0..=chords {
        let a = a1 - (a1 - a0) * j / chords;
        pts.push([r_in * a.cos(), r_in * a.sin()]);
    }
    s.block(`v${k}`, polygon(pts), rigid);
}
s.fix(#{ body: "springing0" });
s.fix(#{ body: "springing1" });
let g = s.gravity(g_earth, 0.0);
// the crown's drop: the voussoir left of the crown (the middle one for an odd number)
s.measure("crown_drop_m", "displacement_y", #{ body: `v${n / 2}` });
s.phase("weight", #{ duration: 0.3, ramp: [#{ load: g, to: 1.0, over: 0.3 }] });
s.phase("stand", #{ duration: 1.0, stop_when: [#{ measure: "crown_drop_m", reaches: 0.25 * t }] });
let r = s.run();
print(`arch t/R = ${t}: crown drop ${r.peak("crown_drop_m") * 1000.0} mm`);
