// Masonry bonds. Units are given with their joints included (simplified micro-model):
// a 210 x 52 mm brick with 10 mm joints is a 220 x 62 mm unit, and the joints are
// zero-thickness crack elements of the bond's mortar (s.bond(group, bed, head)).
//
// Options shared by every bond (SI units):
//   x0, y0        lower-left corner of the wall (m)
//   length        wall length (m); courses: number of courses
//   unit_w, unit_h  stretcher length and course height, joints included (m); or
//   brick_w, brick_h, joint   the brick and the joint thickness, so unit = brick + joint
//   material, size, thickness, group, prefix   as for s.block
//   unit_grid     optional [nx, ny]: a structured grid for every unit instead of `size`
//                 (nx scaled to the width of partial units)
//   fracturable   optional list of unit names that may split; the others are elastic
//   fidelity      of the units that may split: "fracturable" (default), "auto" (start
//                 elastic, promoted to fracturable near their strength) or "elastic"
//                 (see typologies::tu_eindhoven_test and r.blocks_near_strength)
//   unit_cracks   "everywhere" (default: crack elements on every interior edge of a unit)
//                 or "middle": only on the unit's vertical middle line, its other
//                 triangles sharing nodes (Lourenço's potential cracks); needs unit_grid,
//                 and a unit whose grid has an odd nx (a half unit of [2, 1]) cannot crack
//   voids         optional [[x0, y0, x1, y1], ...]: rectangles left empty (openings,
//                 lintels); their bottom and top must lie on course lines
// Every bond returns the number of units it added.

/// Running (stretcher) bond: courses offset by half a unit, half units at alternate ends.
fn running_bond(s, o) {
    let o = units(o);
    let w = o.unit_w;
    lay(s, o, |c| if c % 2 == 0 { [0.0, [w]] } else { [w / 2.0, [w]] })
}

/// Stack bond: units above each other, continuous head joints.
fn stack_bond(s, o) {
    let o = units(o);
    let w = o.unit_w;
    lay(s, o, |c| [0.0, [w]])
}

/// Header bond: all headers (half units), courses offset by a quarter unit.
fn header_bond(s, o) {
    let o = units(o);
    let w = o.unit_w;
    lay(s, o, |c| if c % 2 == 0 { [0.0, [w / 2.0]] } else { [w / 4.0, [w / 2.0]] })
}

/// English bond: stretcher courses alternate with header courses; a queen closer
/// (quarter unit) starts each header course.
fn english_bond(s, o) {
    let o = units(o);
    let w = o.unit_w;
    lay(s, o, |c| if c % 2 == 0 { [0.0, [w]] } else { [w / 4.0, [w / 2.0]] })
}

/// Flemish bond: stretchers and headers alternate in every course, headers centred on
/// the stretchers below; a queen closer starts every other course.
fn flemish_bond(s, o) {
    let o = units(o);
    let w = o.unit_w;
    lay(s, o, |c| if c % 2 == 0 { [0.0, [w, w / 2.0]] } else { [w / 4.0, [w / 2.0, w]] })
}

/// Checks the options (every bond's, above), then the unit sizes from `unit_w, unit_h`,
/// or from `brick_w, brick_h` and `joint`.
fn units(o) {
    check_options(o, "bond", ["x0", "y0", "length", "courses", "material", "thickness"],
                  ["unit_w", "unit_h", "brick_w", "brick_h", "joint", "size", "unit_grid",
                   "group", "prefix", "fracturable", "voids", "unit_cracks", "fidelity"]);
    if !("size" in o) && !("unit_grid" in o) { throw "bond: give `size` (m) or `unit_grid` ([nx, ny])"; }
    if "joint" in o {
        check_options(o, "bond", ["brick_w", "brick_h", "joint"],
                      ["x0", "y0", "length", "courses", "material", "thickness", "size",
                       "unit_grid", "group", "prefix", "fracturable", "voids", "unit_cracks", "fidelity"]);
    } else if !("unit_w" in o) || !("unit_h" in o) {
        throw "bond: give `unit_w` and `unit_h` (m), or `brick_w`, `brick_h` and `joint`";
    }
    if !("prefix" in o) { o.prefix = ""; }
    if !("fidelity" in o) { o.fidelity = "fracturable"; }
    if o.fidelity != "fracturable" && o.fidelity != "auto" && o.fidelity != "elastic" {
        throw `bond: fidelity is "fracturable", "auto" or "elastic", not "${o.fidelity}"`;
    }
    if !("unit_cracks" in o) { o.unit_cracks = "everywhere"; }
    if o.unit_cracks != "everywhere" && o.unit_cracks != "middle" {
        throw `bond: unit_cracks is "everywhere" or "middle", not "${o.unit_cracks}"`;
    }
    if o.unit_cracks == "middle" && !("unit_grid" in o) {
        throw "bond: unit_cracks \"middle\" needs unit_grid, so that the middle of every unit is a grid line";
    }
    if "joint" in o {
        o.unit_w = o.brick_w + o.joint;
        o.unit_h = o.brick_h + o.joint;
    }
    o
}

/// Lays the courses: `pattern(c)` gives [closer width, [repeating unit widths]].
fn lay(s, o, pattern) {
    let n = 0;
    let x_end = o.x0 + o.length;
    let voids = if "voids" in o { o.voids } else { [] };
    for c in 0..o.courses {
        let y = o.y0 + c * o.unit_h;
        let p = pattern.call(c);
        let first = p[0];
        let widths = p[1];
        let x = o.x0;
        let k = 0;
        while x < x_end - 1e-9 {
            let w = if k == 0 && first > 0.0 { first } else { widths[(if first > 0.0 { k - 1 } else { k }) % widths.len()] };
            if x + w > x_end - 1e-9 { w = x_end - x; }
            for piece in cut(x, x + w, y, y + o.unit_h, voids) {
                let name = `${o.prefix}c${c}u${k}` + (if piece[2] > 0 { `p${piece[2]}` } else { "" });
                // units in `fracturable` (when given) may split; the others stay elastic
                let fidelity = if "fracturable" in o && !(name in o.fracturable) { "elastic" } else { o.fidelity };
                let spec = #{ material: o.material, thickness: o.thickness,
                              tag: "unit", fidelity: fidelity };
                if "group" in o { spec.group = o.group; }
                if "unit_grid" in o {
                    // a structured grid scaled to the piece: [nx, ny] for a whole unit
                    let nx = max(1, ((piece[1] - piece[0]) / o.unit_w * o.unit_grid[0]).round().to_int());
                    spec.grid = [nx, o.unit_grid[1]];
                    if o.unit_cracks == "middle" && fidelity != "elastic" {
                        let xm = (piece[0] + piece[1]) / 2.0;
                        spec.cracks = if nx % 2 == 0 { [[xm, y, xm, y + o.unit_h]] } else { [] };
                    }
                } else {
                    spec.size = o.size;
                }
                s.block(name, rect(piece[0], y, piece[1] - piece[0], o.unit_h), spec);
                n += 1;
            }
            x += w;
            k += 1;
        }
    }
    n
}

/// The parts of [xa, xb] left outside the voids on the course [ya, yb]:
/// a list of [x0, x1, part index].
fn cut(xa, xb, ya, yb, voids) {
    let parts = [[xa, xb]];
    for v in voids {
        let inside = v[1] <= ya + 1e-9 && v[3] >= yb - 1e-9;
        let outside = v[3] <= ya + 1e-9 || v[1] >= yb - 1e-9;
        if !inside && !outside {
            throw `the void [${v[0]}, ${v[1]}, ${v[2]}, ${v[3]}] cuts the course ${ya}..${yb}: put its bottom and top on course lines`;
        }
        if inside {
            let next = [];
            for p in parts {
                if v[0] > p[0] + 1e-9 { next.push([p[0], min(p[1], v[0])]); }
                if v[2] < p[1] - 1e-9 { next.push([max(p[0], v[2]), p[1]]); }
            }
            parts = next;
        }
    }
    let out = [];
    for (p, i) in parts { if p[1] - p[0] > 1e-6 { out.push([p[0], p[1], i]); } }
    out
}
