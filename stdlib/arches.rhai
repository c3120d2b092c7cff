// Arches of voussoirs (dry joints unless the blocks are put in a bonded group).

/// A circular arch of `n` voussoirs centred at (cx, cy) with intrinsic radius r_in and
/// ring depth `ring`, from angle `a0` to `a1` (degrees, 0 = springing on the right).
/// A semicircular arch is a0 = 0, a1 = 180; a segmental arch spans a smaller angle.
/// Options: material, size, thickness, prefix, group (optional). Returns n.
fn voussoirs(s, o, cx, cy, r_in, ring, a0, a1, n) {
    let pi = 3.141592653589793;
    let r_out = r_in + ring;
    for k in 0..n {
        let t0 = (a0 + (a1 - a0) * k / n) * pi / 180.0;
        let t1 = (a0 + (a1 - a0) * (k + 1) / n) * pi / 180.0;
        let pts = [[cx + r_out * cos(t0), cy + r_out * sin(t0)], [cx + r_in * cos(t0), cy + r_in * sin(t0)],
                   [cx + r_in * cos(t1), cy + r_in * sin(t1)], [cx + r_out * cos(t1), cy + r_out * sin(t1)]];
        let opts = #{ material: o.material, size: o.size, thickness: o.thickness, tag: "voussoir" };
        if "group" in o { opts.group = o.group; }
        s.block(`${o.prefix}${k}`, polygon(pts), opts);
    }
    n
}

/// A semicircular arch of `n` voussoirs springing from (x0, y0) with clear span `span`.
fn semicircular(s, o, x0, y0, span, ring, n) {
    voussoirs(s, o, x0 + span / 2.0, y0, span / 2.0, ring, 0.0, 180.0, n)
}

/// A segmental arch of clear span `span` and rise `rise` (< span/2) springing at y0.
fn segmental(s, o, x0, y0, span, rise, ring, n) {
    let r = (span * span / 4.0 + rise * rise) / (2.0 * rise);
    let half = asin(span / (2.0 * r)) * 180.0 / 3.141592653589793;
    voussoirs(s, o, x0 + span / 2.0, y0 + rise - r, r, ring, 90.0 - half, 90.0 + half, n)
}
