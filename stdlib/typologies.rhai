// Reusable walls. Each registers its materials (stdlib/materials.rhai), lays its blocks,
// supports, loads and measures, and returns a map with the load ids and key sizes.
import "bonds" as bonds;
import "materials" as materials;
import "openings" as openings;
import "arches" as arches;
import "stone" as stone;

/// A running-bond wall between two steel beams, bonded by mortar. Options:
/// length, courses, unit_w, unit_h, thickness, size (mesh: an element size in m, or
/// [nx, ny] per unit), variant ("J4D"...), law ("nonlinear" | "linear"), precompression
/// (Pa), window (optional [x, y, w, h]) or windows (a list of them), each under a steel
/// lintel one course high bearing half a unit on each side, rig (optional vertical
/// stiffness of a loading rig over the beam, N/m), fracturable, unit_cracks and fidelity
/// (of the units: "fracturable", "auto" or "elastic"; as for bonds::running_bond).
/// Measures: displacement_m and force_N (the top beam, horizontal), uplift_m.
fn beam_wall(s, o) {
    check_options(o, "typologies::beam_wall", ["length", "courses", "unit_w", "unit_h",
                  "thickness", "size", "variant", "law", "precompression"],
                  ["window", "windows", "fracturable", "rig", "unit_cracks", "fidelity"]);
    materials::tu_eindhoven(s, o.variant, o.law);
    materials::steel(s);
    let h = o.courses * o.unit_h;
    let beam_h = 0.05;
    let b = #{ x0: 0.0, y0: 0.0, length: o.length, courses: o.courses, unit_w: o.unit_w, unit_h: o.unit_h,
               material: "brick", thickness: o.thickness, group: "wall", prefix: "b" };
    let steel = #{ material: "steel", fidelity: "elastic", thickness: o.thickness, group: "wall" };
    if "fracturable" in o { b.fracturable = o.fracturable; }
    if "unit_cracks" in o { b.unit_cracks = o.unit_cracks; }
    if "fidelity" in o { b.fidelity = o.fidelity; }
    if type_of(o.size) == "array" {
        // structured units; the beams' grid lines meet every unit vertex, which needs an
        // even nx: a half unit gets nx/2 cells (with an odd nx the beams' nodes would land
        // a fraction of a millimetre from the units', and those slivers set Δt)
        if o.size[0] % 2 != 0 {
            throw `mesh [${o.size[0]}, ${o.size[1]}]: a running-bond wall on beams needs an even nx, so that a half unit has nx/2 cells and the beams' grid meets every unit vertex`;
        }
        b.unit_grid = o.size;
        steel.grid = [(o.length / (o.unit_w / o.size[0])).round().to_int(), 1];
    } else {
        b.size = o.size;
        steel.size = 1.2 * o.size;
    }
    s.block("base", rect(0.0, -beam_h, o.length, beam_h), steel);
    s.block("beam", rect(0.0, h, o.length, beam_h), steel);
    let loaded = "beam";
    if "rig" in o {
        // a rig of vertical stiffness k (N/m) over the beam: an elastic layer 50 mm high,
        // E = k h / (L t), that carries the pre-compression onto the beam
        let k = o.rig;
        if !(k > 0.0) { throw `rig: the vertical stiffness must be positive (N/m), got ${k}`; }
        let hr = 0.05;
        s.material("rig", #{ E: k * hr / (o.length * o.thickness), nu: 0.0, density: 100.0,
                             ft: 1e12, GfI: 1e9, friction: 0.75, damping: 0.05 });
        let layer = steel + #{ material: "rig" };
        s.block("rig", rect(0.0, h + beam_h, o.length, hr), layer);
        loaded = "rig";
    }
    let windows = if "windows" in o { o.windows } else { [] };
    if "window" in o { windows.push(o.window); }
    let bearing = o.unit_w / 2.0;
    for (w, k) in windows {
        b = openings::with_window(b, w[0], w[1], w[2], w[3], o.unit_h, bearing);
        // a structured lintel keeps the units' grid lines: [nx, ny] over its whole width
        let mesh = if type_of(o.size) == "array" {
            [((w[2] + 2.0 * bearing) / (o.unit_w / o.size[0])).round().to_int(), o.size[1]]
        } else { o.size };
        let name = if windows.len() == 1 { "lintel" } else { `lintel${k}` };
        openings::lintel(s, name, w[0], w[1], w[2], w[3], o.unit_h, bearing, "steel", mesh, o.thickness, "wall");
    }
    bonds::running_bond(s, b);
    s.bond("wall", "mortar");
    s.fix(#{ body: "base" });
    s.gravity(9.81);
    let pre = s.pressure(#{ body: loaded, side: "top" }, o.precompression);
    s.measure("displacement_m", "displacement_x", #{ body: "beam" });
    s.measure("force_N", "reaction_x", #{ body: "beam" });
    s.measure("uplift_m", "displacement_y", #{ body: "beam" });
    #{ precompression: pre, height: h }
}

/// The TU Eindhoven shear wall J4D, J5D or J7D (Raijmakers & Vermeltfoort 1992):
/// 990 x 1000 mm, 18 courses of 210 x 52 mm bricks with 10 mm joints; the top and bottom
/// courses are clamped in the steel beams, so 16 courses are active here. `size` is an
/// element size (m, Delaunay) or `[nx, ny]`, a structured grid per unit.
fn tu_eindhoven_wall(s, variant, law, size) {
    beam_wall(s, tu_eindhoven_geometry(variant, law, size))
}

/// The beam_wall options of the TU Eindhoven walls: 990 mm long, 16 active courses of
/// 220 x 62.5 mm units (joints included), 100 mm thick, 0.30 MPa (J4D, J5D) or 2.12 MPa (J7D).
fn tu_eindhoven_geometry(variant, law, size) {
    let sigma = if variant == "J7D" { 2.12e6 } else { 0.30e6 };
    #{ length: 0.99, courses: 16, unit_w: 0.22, unit_h: 0.0625, thickness: 0.1,
       size: size, variant: variant, law: law, precompression: sigma }
}

/// The TU Eindhoven test: pre-compression over 10 ms, held, then the top beam is pushed
/// horizontally with its rotation prevented. Options (all optional): law ("nonlinear"),
/// mesh ([6, 3] per unit, the coarsest grid on which J4D's peak has settled; or an
/// element size in m), rate (m/s, 0.1), push (m, 8 mm),
/// vertical ("hold": the top beam cannot move vertically, as in the test; "free": the
/// pre-compression stays constant; a number: the vertical stiffness of the rig in N/m,
/// an elastic layer between the beam and a held top), damping (mass damping of the push, 1/s, 20),
/// fracturable (unit names that may split; the others
/// stay elastic; default all), unit_cracks ("everywhere", or "middle": only the vertical
/// middle line of each unit, Lourenço's potential cracks), peak_strain (k: the units'
/// peak compressive strains k fc/E, default 2, assumed), precompression (Pa, instead of
/// the variant's 0.30 MPa, or 2.12 MPa for J7D), numerics (a map for s.numerics; here
/// penalty defaults to 40 and selective_mass to "auto", from the penalty study and the
/// selective mass section of docs/validation.md (F(2 mm) 2.6 % below its stiff limit on
/// the [4, 2] grid, a few per cent on [6, 3]; "auto" takes the smallest β of 3, 7, 15,
/// 31, … with which the triangles, or contact at its floor, set Δt: 63 on the [6, 3] grid),
/// contact_floor to 0.1 (contact between units may be lowered to a tenth of its penalty,
/// so that the push, whose step the held beams no longer set, runs at 1.1e-5 s; see
/// docs/performance.md), and dt_safety to 0.8
/// and mass_scaling to 2, both from the speed–accuracy
/// sweep of docs/speed-accuracy.md (the steel–steel contact penalty is lowered so that
/// contact does not set Δt; J4D's peak moved by under 0.5 % between dt_safety 0.3 and 0.8,
/// and by 2 % without the mass scaling); insert_cracks keeps the lumped mass and 10 E
/// unless given). Measures
/// displacement_m, force_N, vertical_N (the beam's vertical reaction: compression added
/// by the restraint); with works: true also the work absorbed by the crack elements by
/// kind (J): bottom_bed_work_J and top_bed_work_J (the bed joints on the base and under
/// the beam), bed_joint_work_J (every bed joint), head_joint_work_J, unit_crack_work_J.
fn tu_eindhoven_test(s, variant, o) {
    check_options(o, "typologies::tu_eindhoven_test", [],
                  ["law", "mesh", "rate", "push", "vertical", "damping", "fracturable", "numerics", "works",
                   "unit_cracks", "peak_strain", "precompression"]);
    // joint penalty 40 E: the plateau lies within a few per cent of its stiff limit
    // (docs/validation.md, "Joint penalty"); selective mass "auto": the node copies'
    // relative motion carries (1 + β) × its mass with the smallest β of the ladder that lets
    // the triangles, not that penalty, set Δt (docs/method.md, docs/validation.md,
    // "Selective mass scaling"); contact_floor 0.1: the push's step is the units' once the
    // held beams no longer set it, and brick contact would need a tenth (docs/method.md)
    let numerics = #{ dt_safety: 0.8, mass_scaling: 2.0, penalty: 40.0, selective_mass: "auto", contact_floor: 0.1 };
    if "numerics" in o {
        numerics += o.numerics;
        // inserted cracks tie the node copies instead, with the lumped mass, and keep the
        // penalty 10 E of their study unless given (at 40 E their Δt would halve)
        if "insert_cracks" in o.numerics && o.numerics.insert_cracks {
            if !("selective_mass" in o.numerics) { numerics.selective_mass = 0.0; }
            if !("penalty" in o.numerics) { numerics.penalty = 10.0; }
        }
    }
    s.numerics(numerics);
    let law = if "law" in o { o.law } else { "nonlinear" };
    // [6, 3]: the coarsest structured grid on which the held J4D peak has settled
    // (docs/validation.md, "Mesh convergence"; [4, 2] before 16 December 2026)
    let mesh = if "mesh" in o { o.mesh } else { [6, 3] };
    let rate = if "rate" in o { o.rate } else { 0.1 };
    let push = if "push" in o { o.push } else { 0.008 };
    let vertical = if "vertical" in o { o.vertical } else { "hold" };
    let damping = if "damping" in o { o.damping } else { 20.0 };
    let wall = tu_eindhoven_geometry(variant, law, mesh);
    if "fracturable" in o && type_of(o.fracturable) == "array" { wall.fracturable = o.fracturable; }
    if "unit_cracks" in o { wall.unit_cracks = o.unit_cracks; }
    if "precompression" in o && type_of(o.precompression) != "()" { wall.precompression = o.precompression; }
    if type_of(vertical) != "string" { wall.rig = vertical; }
    let w = beam_wall(s, wall);
    if "peak_strain" in o {
        // the units' peak compressive strains k fc/E (default k = 2, assumed): for the
        // sensitivity study of docs/validation.md
        s.material("brick", materials::tu_eindhoven_brick(law, o.peak_strain));
    }
    if "works" in o && o.works {
        // where the work goes: crack elements by kind (J, absorbed so far: stored +
        // dissipated); booked element by element, which costs J4D about 10-20 % more time
        s.measure("bottom_bed_work_J", "bed_joint_work", #{ body: "base" });
        s.measure("top_bed_work_J", "bed_joint_work", #{ body: "beam" });
        s.measure("bed_joint_work_J", "bed_joint_work", #{});
        s.measure("head_joint_work_J", "head_joint_work", #{});
        s.measure("unit_crack_work_J", "unit_crack_work", #{});
    }
    let moves = [];
    if type_of(vertical) == "string" {
        s.measure("vertical_N", "reaction_y", #{ body: "beam" });
        moves.push(#{ nodes: #{ body: "beam" }, x: rate, y: vertical });
    } else {
        // a rig of finite vertical stiffness k (N/m): an elastic layer on the beam, 50 mm
        // high, E = k h / (L t), moved along x with the beam and held at its top
        s.measure("vertical_N", "reaction_y", #{ body: "rig", side: "top" });
        moves.push(#{ nodes: #{ body: "beam" }, x: rate });
        moves.push(#{ nodes: #{ body: "rig" }, x: rate });
        moves.push(#{ nodes: #{ body: "rig", side: "top" }, y: "hold" });
    }
    s.phase("precompress", #{ duration: 0.015, ramp: [#{ load: w.precompression, to: 1.0, over: 0.01 }], mass_damping: 400.0 });
    s.phase("push", #{
        duration: push / rate,
        move: moves,
        velocity_ramp: 0.005,
        mass_damping: damping
    });
    w
}

/// A pier: a running-bond column `width` wide and `courses` high on a steel base, with a
/// steel cap carrying `precompression` (Pa); the same measures as beam_wall.
fn pier(s, width, courses, size, precompression) {
    beam_wall(s, #{ length: width, courses: courses, unit_w: 0.22, unit_h: 0.062, thickness: 0.1,
                    size: size, variant: "J4D", law: "nonlinear", precompression: precompression })
}

/// The dry-stone shear wall after Oliveira (2003) with stones meshed at 30 mm (see the
/// form with `size`).
fn dry_stone_wall(s, length, height, thickness, seed, vertical) {
    dry_stone_wall(s, length, height, thickness, seed, vertical, 0.03)
}

/// The dry-stone shear wall after Oliveira (2003): granite stones in dry joints on a
/// steel base, a steel beam on top carrying `vertical` (N); the stones meshed at `size`
/// (m; 30 mm resolves the splitting of the toe stone, 60 mm does not: docs/validation.md).
/// Measures displacement_m and force_N of the beam. Returns #{ vertical: load id }.
fn dry_stone_wall(s, length, height, thickness, seed, vertical, size) {
    materials::granite(s, "nonlinear");
    materials::steel(s);
    s.block("base", rect(-0.05, -0.1, length + 0.1, 0.1), #{ material: "steel", fidelity: "elastic", size: 0.1, thickness: thickness });
    stone::courses(s, #{ x0: 0.0, y0: 0.0, length: length, height: height, stone_w: 0.25, stone_h: 0.15,
                         scatter: 0.2, slant: 0.0, seed: seed, material: "granite", size: size,
                         thickness: thickness, prefix: "g" });
    s.block("beam", rect(0.0, height, length, 0.1), #{ material: "steel", fidelity: "elastic", size: 0.1, thickness: thickness });
    s.fix(#{ body: "base" });
    s.gravity(9.81);
    let n = s.pressure(#{ body: "beam", side: "top" }, vertical / (length * thickness));
    s.measure("displacement_m", "displacement_x", #{ body: "beam" });
    s.measure("force_N", "reaction_x", #{ body: "beam" });
    #{ vertical: n }
}

/// A semicircular granite arch of `n` voussoirs on two piers, on rigid ground.
/// Measures ground_reaction_N and crown_drop_m (the key stone).
fn arch_on_piers(s, span, ring, pier_w, pier_h, thickness, n) {
    materials::granite(s, "nonlinear");
    materials::steel(s);
    s.block("ground", rect(-0.1, -0.1, span + 2.0 * pier_w + 0.2, 0.1), #{ material: "steel", fidelity: "rigid", size: 0.1, thickness: thickness });
    s.block("pier_l", rect(0.0, 0.0, pier_w, pier_h), #{ material: "granite", size: 0.08, thickness: thickness });
    s.block("pier_r", rect(pier_w + span, 0.0, pier_w, pier_h), #{ material: "granite", size: 0.08, thickness: thickness });
    arches::semicircular(s, #{ material: "granite", size: 0.05, thickness: thickness, prefix: "v" }, pier_w, pier_h, span, ring, n);
    s.fix(#{ body: "ground" });
    s.gravity(9.81);
    s.measure("ground_reaction_N", "reaction_y", #{ body: "ground" });
    s.measure("crown_drop_m", "displacement_y", #{ body: `v${n / 2}` });
}
