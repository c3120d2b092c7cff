// Openings cut out of any bond: add the window's voids to the bond options, lay the
// bond, then add the lintel.

/// Bond options with a window of width w and height h at (x, y) and a lintel of height
/// lintel_h bearing `bearing` on each side. y and y + h + lintel_h must lie on course lines.
fn with_window(o, x, y, w, h, lintel_h, bearing) {
    let voids = if "voids" in o { o.voids } else { [] };
    voids.push([x, y, x + w, y + h]);
    voids.push([x - bearing, y + h, x + w + bearing, y + h + lintel_h]);
    o.voids = voids;
    o
}

/// The lintel block over a window made by with_window; bonded to the wall's group.
/// `size`: an element size (m), or [nx, ny] for a structured grid over the lintel.
fn lintel(s, name, x, y, w, h, lintel_h, bearing, material, size, thickness, group) {
    let spec = #{ material: material, thickness: thickness, group: group,
                  tag: "lintel", fidelity: "elastic" };
    if type_of(size) == "array" { spec.grid = size; } else { spec.size = size; }
    s.block(name, rect(x - bearing, y + h, w + 2.0 * bearing, lintel_h), spec);
}
