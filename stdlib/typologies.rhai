// Reusable walls. Each registers its materials (stdlib/materials.rhai), lays its blocks,
// supports, loads and measures, and returns a map with the load ids and key sizes.
import "bonds" as bonds;
import "materials" as materials;
import "openings" as openings;

/// A running-bond wall between two steel beams, bonded by mortar. Options:
/// length, courses, unit_w, unit_h, thickness, size (mesh, m), variant ("J4D"...),
/// law ("nonlinear" | "linear"), precompression (Pa), window (optional [x, y, w, h]).
/// Measures: displacement_m and force_N (the top beam, horizontal), uplift_m.
fn beam_wall(s, o) {
    materials::tu_eindhoven(s, o.variant, o.law);
    materials::steel(s);
    let h = o.courses * o.unit_h;
    let beam_h = 0.05;
    s.block("base", rect(0.0, -beam_h, o.length, beam_h), #{ material: "steel", fidelity: "elastic", size: 1.2 * o.size, thickness: o.thickness, group: "wall" });
    s.block("beam", rect(0.0, h, o.length, beam_h), #{ material: "steel", fidelity: "elastic", size: 1.2 * o.size, thickness: o.thickness, group: "wall" });
    let b = #{ x0: 0.0, y0: 0.0, length: o.length, courses: o.courses, unit_w: o.unit_w, unit_h: o.unit_h,
               material: "brick", size: o.size, thickness: o.thickness, group: "wall", prefix: "b" };
    if "window" in o {
        let w = o.window;
        b = openings::with_window(b, w[0], w[1], w[2], w[3], o.unit_h, o.unit_w / 2.0);
        openings::lintel(s, "lintel", w[0], w[1], w[2], w[3], o.unit_h, o.unit_w / 2.0, "steel", o.size, o.thickness, "wall");
    }
    bonds::running_bond(s, b);
    s.bond("wall", "mortar");
    s.fix(#{ body: "base" });
    s.gravity(9.81);
    let pre = s.pressure(#{ body: "beam", side: "top" }, o.precompression);
    s.measure("displacement_m", "displacement_x", #{ body: "beam" });
    s.measure("force_N", "reaction_x", #{ body: "beam" });
    s.measure("uplift_m", "displacement_y", #{ body: "beam" });
    #{ precompression: pre, height: h }
}

/// The TU Eindhoven shear wall J4D, J5D or J7D (Raijmakers & Vermeltfoort 1992):
/// 990 x 1000 mm, 18 courses of 210 x 52 mm bricks with 10 mm joints; the top and bottom
/// courses are clamped in the steel beams, so 16 courses are active here.
fn tu_eindhoven_wall(s, variant, law, size) {
    let sigma = if variant == "J7D" { 2.12e6 } else { 0.30e6 };
    beam_wall(s, #{ length: 0.99, courses: 16, unit_w: 0.22, unit_h: 0.0625, thickness: 0.1,
                    size: size, variant: variant, law: law, precompression: sigma })
}
