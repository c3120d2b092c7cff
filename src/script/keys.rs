//! The keys of every options map of the scene language: type, unit and default (or
//! "required"). The functions check their maps against these lists, and `fdem api` prints
//! them, so that the reference and the checks cannot disagree.

/// One key of an options map.
pub struct Key {
    pub name: &'static str,
    pub kind: &'static str,
    pub unit: &'static str,
    /// `"required"`, or what an absent key means.
    pub default: &'static str,
}

const fn k(
    name: &'static str,
    kind: &'static str,
    unit: &'static str,
    default: &'static str,
) -> Key {
    Key {
        name,
        kind,
        unit,
        default,
    }
}

/// The names of `keys`, for `check_keys`.
pub fn names(keys: &[Key]) -> Vec<&'static str> {
    keys.iter().map(|k| k.name).collect()
}

pub const MATERIAL: &[Key] = &[
    k("E", "number", "Pa", "required unless `Ex` is given"),
    k("Ex", "number", "Pa", "`E`"),
    k("Ey", "number", "Pa", "`E`, else `Ex`"),
    k("nu", "number", "–", "0.2"),
    k("G", "number", "Pa", "min(Ex, Ey) / (2 (1 + nu))"),
    k(
        "plane",
        "string",
        "`stress` | `strain` (isotropic: `E`, `nu`)",
        "stress",
    ),
    k("density", "number", "kg/m³", "required"),
    k("ft", "number", "Pa", "required"),
    k("fs", "number", "Pa", "1.4 ft"),
    k("GfI", "number", "N/m", "required"),
    k("GfII", "number", "N/m", "10 GfI"),
    k("mu", "number", "–", "0.75 (crack elements)"),
    k("friction", "number", "–", "0.6 (contact)"),
    k("damping", "number", "fraction of critical", "0"),
    k(
        "law",
        "string",
        "`linear` | `nonlinear`",
        "nonlinear when `fc`, `fcx` or `fcy` is given",
    ),
    k("fc", "number", "Pa", "none: no crushing"),
    k("fcx", "number", "Pa", "`fc`"),
    k("fcy", "number", "Pa", "`fc`"),
    k("Gfc", "number", "N/m", "required with `fc`"),
    k("Gfcx", "number", "N/m", "`Gfc`"),
    k("Gfcy", "number", "N/m", "`Gfc`"),
    k("eps_c", "number", "–", "2 fc / E"),
    k("eps_cx", "number", "–", "`eps_c`, else 2 fcx / Ex"),
    k("eps_cy", "number", "–", "`eps_c`, else 2 fcy / Ey"),
    k("hill_beta", "number", "–", "−1"),
    k("hill_gamma", "number", "–", "3"),
    k("mu_r", "number", "–", "`mu`"),
    k("kt_kc_crack", "number", "–", "0.73"),
    k("GfII_per_MPa", "number", "N/m per MPa", "0"),
];

pub const BLOCK: &[Key] = &[
    k("material", "string", "", "required"),
    k(
        "fidelity",
        "string",
        "`fracturable` | `elastic` | `rigid` | `auto`",
        "fracturable",
    ),
    k("size", "number", "m", "required unless `grid` is given"),
    k("grid", "[nx, ny]", "cells", "none: Delaunay to `size`"),
    k("thickness", "number", "m", "required"),
    k("tag", "string", "", "none"),
    k("group", "string", "", "none: not bonded"),
    k("axes", "number", "degrees", "0"),
    k(
        "cracks",
        "[[x0, y0, x1, y1], …]",
        "m",
        "none: a fracturable block may crack on every interior edge",
    ),
];

pub const SELECTION: &[Key] = &[
    k("body", "string", "", "any block"),
    k("tag", "string", "", "any tag"),
    k(
        "side",
        "string",
        "`bottom` | `top` | `left` | `right`",
        "the whole block",
    ),
    k("region", "[xmin, ymin, xmax, ymax]", "m", "everywhere"),
    k("name_prefix", "string", "", "any name"),
];

pub const MOTION: &[Key] = &[
    k("nodes", "selection map", "", "required"),
    k(
        "x",
        "number | `fixed` | `hold` | `free` | #{ history }",
        "m/s",
        "unchanged",
    ),
    k(
        "y",
        "number | `fixed` | `hold` | `free` | #{ history }",
        "m/s",
        "unchanged",
    ),
];

pub const HISTORY: &[Key] = &[k("history", "whole number", "id", "required")];

/// The options of `s.ground_motion(file, #{ … })`.
pub const GROUND_MOTION: &[Key] = &[
    k(
        "kind",
        "string",
        "`acceleration` | `velocity` | `displacement` (CSV)",
        "acceleration; a PEER file says its own",
    ),
    k(
        "scale",
        "number",
        "× the file's values into SI",
        "1 for CSV; PEER: from its header (g, cm/s, cm)",
    ),
    k(
        "pga",
        "number",
        "m/s²: scale the record to this peak",
        "none",
    ),
    k("factor", "number", "× the record", "none"),
    k(
        "baseline",
        "bool",
        "remove the cubic drift of the displacement",
        "false",
    ),
    k(
        "start",
        "phase name | number",
        "s",
        "0: the analysis's start",
    ),
];

/// Rayleigh damping of a phase: the ratios at two frequencies.
pub const RAYLEIGH: &[Key] = &[
    k(
        "ratios",
        "[ξ1, ξ2]",
        "fraction of critical, in [0, 1)",
        "required",
    ),
    k("frequencies", "[f1, f2]", "Hz", "required"),
];

pub const PHASE: &[Key] = &[
    k("duration", "number", "s", "required"),
    k("ramp", "array of ramp maps", "", "none"),
    k("move", "array of motion maps", "", "none"),
    k(
        "mass_damping",
        "number",
        "1/s (on velocities relative to the ground)",
        "0",
    ),
    k("rayleigh", "#{ ratios, frequencies }", "", "none"),
    k(
        "velocity_ramp",
        "number",
        "s",
        "0: prescribed velocities start at once",
    ),
    k(
        "stop_when",
        "array of stop maps",
        "",
        "none: the phase runs its duration",
    ),
];

pub const RAMP: &[Key] = &[
    k("load", "whole number", "load id", "required"),
    k("to", "number", "load factor", "required"),
    k("over", "number", "s", "0"),
];

pub const STOP_WHEN: &[Key] = &[
    k(
        "measure",
        "string",
        "",
        "required with `reaches` or `drops_below`",
    ),
    k("reaches", "number", "the measure's unit", "none"),
    k(
        "drops_below",
        "number",
        "fraction of the measure's peak",
        "none",
    ),
    k("collapse", "number", "m/s", "none"),
];

pub const NUMERICS: &[Key] = &[
    k("dt_safety", "number", "× Δt_crit", "0.5"),
    k("dt", "number", "s", "dt_safety × Δt_crit"),
    k("penalty", "number", "× E", "10"),
    k("contact_penalty", "number", "× E", "1"),
    k("cap_contact_penalty", "bool", "", "true"),
    k(
        "contact_floor",
        "number",
        "× contact penalty",
        "none: 0.1 (touching at the start) or 0.02, not clamped",
    ),
    k("tangential", "number", "× normal contact penalty", "0.5"),
    k(
        "contact_damping",
        "number",
        "fraction of critical of rigid bodies' contact modes",
        "2",
    ),
    k(
        "node_contact_damping",
        "number",
        "fraction of critical of deformable nodes' contact modes",
        "0.2",
    ),
    k("buffer", "number", "m", "0.1 × the smallest element"),
    k("samples", "whole number", "curve rows per phase", "500"),
    k("mass_scaling", "number", "× inertia", "1"),
    k("max_triangles", "number", "triangles", "4e6"),
    k("insert_cracks", "bool", "", "false"),
    k("insert_at", "number", "× strength", "1"),
    k("promote_at", "number", "× strength", "0.3"),
    k(
        "fidelity",
        "\"block\", \"auto\", \"elastic\" or \"rigid\"",
        "",
        "\"block\"",
    ),
    k(
        "selective_mass",
        "number or \"auto\"",
        "× mass of relative motion",
        "0",
    ),
];

pub const RUN: &[Key] = &[
    k("name", "string", "", "`run1`, `run2`, …"),
    k("mcap", "string", "file in the output folder", "none"),
    k("rrd", "string", "file in the output folder", "none"),
    k("every", "whole number", "curve rows per frame", "5"),
    k(
        "fps",
        "number",
        "frames per simulated second",
        "none (use `every`)",
    ),
];

/// Every options map, `(what it is, its keys)`, in the order of the reference.
pub const MAPS: &[(&str, &[Key])] = &[
    ("s.material(name, #{ … })", MATERIAL),
    ("s.block(name, shape, #{ … })", BLOCK),
    (
        "selections (s.fix, s.pressure, s.force, s.measure, `nodes`)",
        SELECTION,
    ),
    (
        "s.support(#{ … }) and the `move` entries of a phase",
        MOTION,
    ),
    ("`x` / `y` given as a velocity history", HISTORY),
    ("s.phase(name, #{ … })", PHASE),
    ("the `ramp` entries of a phase", RAMP),
    ("the `rayleigh` map of a phase", RAYLEIGH),
    ("s.ground_motion(file, #{ … })", GROUND_MOTION),
    ("the `stop_when` entries of a phase", STOP_WHEN),
    ("s.numerics(#{ … })", NUMERICS),
    ("s.run(#{ … })", RUN),
];

/// The tables of every options map, as markdown.
pub fn markdown() -> String {
    let mut out = String::from("## Options maps\n\nEvery key a map accepts; any other key is refused with the nearest valid one.\n\n");
    for (what, keys) in MAPS {
        out += &format!("### {what}\n\n| key | type | unit | default |\n|---|---|---|---|\n");
        for key in *keys {
            out += &format!(
                "| `{}` | {} | {} | {} |\n",
                key.name, key.kind, key.unit, key.default
            );
        }
        out += "\n";
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_map_names_each_key_once_with_a_default() {
        for (what, keys) in MAPS {
            let mut seen = std::collections::HashSet::new();
            for key in *keys {
                assert!(seen.insert(key.name), "{what}: `{}` twice", key.name);
                assert!(
                    !key.default.is_empty() && !key.kind.is_empty(),
                    "{what}: `{}`",
                    key.name
                );
            }
        }
        assert!(markdown().contains("| `hill_gamma` | number | – | 3 |"));
    }
}
