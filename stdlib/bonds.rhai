// Masonry bonds. Units are given with their joints included (simplified micro-model):
// a 210 x 52 mm brick with 10 mm joints is a 220 x 62 mm unit, and the joints are
// zero-thickness crack elements of the bond's mortar.

/// Running (stretcher) bond: courses offset by half a unit, half units at alternate ends.
/// Options (SI units): x0, y0, length, courses, unit_w, unit_h, material, size,
/// thickness, group, prefix. Returns the number of blocks added.
fn running_bond(s, o) {
    let n = 0;
    let x_end = o.x0 + o.length;
    for c in 0..o.courses {
        let y = o.y0 + c * o.unit_h;
        let x = o.x0;
        let k = 0;
        while x < x_end - 1e-9 {
            let w = if k == 0 && c % 2 == 1 { o.unit_w / 2.0 } else { o.unit_w };
            if x + w > x_end - 1e-9 { w = x_end - x; }
            let name = `${o.prefix}c${c}u${k}`;
            s.block(name, rect(x, y, w, o.unit_h), #{
                material: o.material, size: o.size, thickness: o.thickness,
                group: o.group, tag: "unit", fidelity: "fracturable"
            });
            x += w;
            k += 1;
            n += 1;
        }
    }
    n
}
