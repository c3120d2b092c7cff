//! `fdem api`: the reference of the scene language, generated from the registered
//! functions and the stdlib's `///` comments, so that docs/dsl.md cannot drift.
use super::api::{register, UNITS};
use super::runner::{Context, ScriptOptions};
use rhai::Engine;
use std::cell::RefCell;
use std::path::Path;
use std::rc::Rc;

/// Registers `f` as the script function `name` with its parameters named for the
/// reference: `"x: m"` per parameter (the receiver included), then the return type when
/// there is one, so that `fdem api` reads `rect(x: m, y: m, width: m, height: m) -> Shape`.
pub(crate) fn named<A: 'static, const N: usize, const X: bool, R, const F: bool, FUNC>(
    engine: &mut Engine,
    name: &str,
    params: &[&str],
    f: FUNC,
) where
    R: rhai::Variant + Clone,
    FUNC: rhai::RhaiNativeFunc<A, N, X, R, F> + 'static,
{
    debug_assert!(
        params.len() == N || params.len() == N + 1,
        "{name}: {N} parameters"
    );
    rhai::FuncRegistration::new(name)
        .with_params_info(params)
        .register_into_engine(engine, f);
}

/// What each registered function does, its units, and an example.
pub const API_DOCS: &[(&str, &str)] = &[
    ("scene", "A new, empty scene. `let s = scene();`"),
    ("rect", "An axis-aligned rectangle from its lower-left corner and size (m). `rect(0, 0, 220*mm, 62*mm)`"),
    ("polygon", "A simple polygon, convex or not, from `[[x, y], ...]` (m). `polygon([[0, 0], [1, 0], [0.5, 0.4]])`"),
    ("circle", "A circle about `cx, cy` of radius `r` (m), flattened by lyon into chords that stay within `tolerance` (m, default 0.2 mm) of the arc. A chord of a circle of radius r at tolerance t is about 2√(2 r t) long; chords much shorter than the mesh size refine the mesh along the curve (and so shorten Δt), so give a coarse mesh a coarser tolerance. `circle(0.5, 0.3, 0.1)`"),
    ("rounded_rect", "A rectangle from its lower-left corner and size with corners rounded to radius `r` (m, at most half the shorter side), arcs within `tolerance` (m, default 0.2 mm). `rounded_rect(0, 0, 0.3, 0.2, 0.03)`"),
    ("ring_sector", "A ring sector, a voussoir with curved intrados and extrados: radii `r_in` < `r_out` about `cx, cy` (m), from angle `a0` to `a1` (degrees, counter-clockwise from +x), arcs within `tolerance` (m, default 0.2 mm). `ring_sector(0, 0, 1.0, 1.2, 80, 92)`"),
    ("rounded_polygon", "A rounded, irregular stone: a smooth closed outline through the midpoints of the polygon's edges, each corner replaced by a quadratic Bézier segment with the corner as control point, flattened by lyon within `tolerance` (m, default 0.2 mm). `rounded_polygon([[0, 0], [0.3, 0.02], [0.28, 0.2], [0.02, 0.17]])`"),
    ("translate", "A copy moved by `dx, dy` (m). `rect(0, 0, 1, 1).translate(0.5, 0)`"),
    ("rotate", "A copy rotated by `degrees` about `cx, cy` (m). `shape.rotate(30, 0, 0)`"),
    ("area", "Area of a shape (m²). `rect(0, 0, 2, 1).area`"),
    ("material", "Adds a material: `E | Ex, Ey` (Pa), `nu`, `G` (Pa), `plane` (`stress` by default, or `strain` for an isotropic material), `density` (kg/m³), `ft`, `fs` (Pa), `GfI`, `GfII` (N/m), `mu`, `mu_r`, `GfII_per_MPa`, `kt_kc_crack`, `friction`, `damping`, and the compression law `law`, `fc | fcx, fcy` (Pa), `Gfc | Gfcx, Gfcy` (N/m), `eps_c | eps_cx, eps_cy`, and the Hill surface's `hill_beta` (−1), `hill_gamma` (3). `s.material(\"brick\", #{ E: 7.5*GPa, density: 1800*kg_m3, ft: 2*MPa, GfI: 80*N_m })`"),
    ("block", "Adds a block: `material`, `fidelity` (`fracturable` | `elastic` | `rigid` | `auto`: meshed as fracturable, starts elastic and is promoted to fracturable as a whole when one of its crack elements reaches `numerics.promote_at` of its strength), `size` (m, Delaunay target edge) or `grid: [nx, ny]`, `thickness` (m), `tag`, `group` (blocks of a group are meshed together and bonded), `axes` (degrees: the angle of the material x axis from the global x axis, counter-clockwise; 0 by default). Returns its index. `s.block(\"u1\", rect(0, 0, 0.22, 0.062), #{ material: \"brick\", size: 40*mm, thickness: 100*mm })`"),
    ("bond", "Bonds the blocks of a group with crack elements of a mortar material; with three arguments, separate bed and head joint materials. `s.bond(\"wall\", \"mortar\")`"),
    ("fix", "Holds the selected nodes in both directions for the whole analysis. Selections are maps of `body`, `tag`, `side` (`bottom`, `top`, `left`, `right` of the block's box), `region` ([xmin, ymin, xmax, ymax], m) and `name_prefix` (the bonds name units `<prefix>c<course>u<k>`, so `\"bc3u\"` is course 3). `s.fix(#{ body: \"base\" })`"),
    ("support", "A support for the whole analysis: `nodes` (selection), `x`, `y` each a velocity (m/s), `\"fixed\"`, `\"hold\"`, `\"free\"` or `#{ history: id }` (a record follows the analysis clock from time 0, across phases). `s.support(#{ nodes: #{ body: \"beam\" }, y: \"fixed\" })`"),
    ("gravity", "Gravity of `g` (m/s²) downwards; returns the load id. A third argument is its starting factor (default 1; 0: a phase ramps it in, so that a structure built without contact forces is not struck by its own weight). `s.gravity(g_earth)`"),
    ("pressure", "A pressure (Pa) on the outline edges of the selected nodes, pointing into the block; factor 0 until a phase ramps it; returns the load id. `let p = s.pressure(#{ body: \"beam\", side: \"top\" }, 0.3*MPa)`"),
    ("force", "A total force `fx, fy` (N) shared by the selected nodes; factor 0 until ramped; returns the load id. `s.force(#{ body: \"v11\" }, 0, -20*kN)`"),
    ("ground_motion", "A ground motion from a record next to the script, as the velocity history that a support follows with `#{ history: id }`; returns its id. PEER NGA `.AT2` (acceleration in g), `.VT2` (cm/s) and `.DT2` (cm), with 4 header lines, `NPTS=` and `DT=` on the fourth; or a two-column CSV of time (s) and `kind` times `scale`. Scaled to a peak (`pga`, m/s²) or by a `factor`; `baseline: true` removes the cubic drift of its displacement; `start`: a phase's name (the record begins when that phase does, on one clock across the later phases) or a time (s). Prints the record's PGA, duration and Arias intensity. `let q = s.ground_motion(\"records/synthetic.AT2\", #{ pga: 0.3*g_earth, start: \"shake\" })`"),
    ("acceleration_csv", "A ground motion from a two-column CSV of time (s) and acceleration (times `scale`, m/s²) next to the script, integrated to a velocity history (the same as `ground_motion(file, #{ scale })`); returns its id for `#{ history: id }`. `let q = s.acceleration_csv(\"el_centro.csv\", g_earth)`"),
    ("phase", "Adds a stage: `duration` (s), `ramp: [#{ load, to, over }]`, `move: [#{ nodes, x, y }]`, `mass_damping` (1/s, on the velocities relative to the ground), `rayleigh: #{ ratios: [ξ1, ξ2], frequencies: [f1, f2] }` (Rayleigh damping α M + β K with those ratios at those frequencies, Hz; β on the triangles, α as `mass_damping`, and Δt shortened for β), `velocity_ramp` (s), `stop_when: [#{ measure, reaches } | #{ measure, drops_below } | #{ collapse: speed }]`. `s.phase(\"push\", #{ duration: 0.05, move: [#{ nodes: #{ body: \"beam\" }, x: 80*mm_s }] })`"),
    ("measure", "A curve column: `reaction_x`, `reaction_y` (N, summed over the selection, averaged per row), `displacement_x`, `displacement_y` (m, mean); `joint_work`, `unit_crack_work`, `bed_joint_work`, `head_joint_work` (J: the work absorbed so far, stored plus dissipated, by the crack elements of that kind with a node in the selection; inside units, or mortar joints closer to horizontal or to vertical). Name it with its unit. `s.measure(\"force_N\", \"reaction_x\", #{ body: \"beam\" })`"),
    ("numerics", "Numerical settings: `dt_safety`, `dt` (s), `penalty` (joint penalty, × E, default 10), `contact_penalty` (× E, default 1), `cap_contact_penalty` (default true: a solid pair whose contact would set Δt below the elements' limit gets the penalty that limit allows, and the run says so; false: contact sets Δt), `contact_floor` (with the cap: the fraction of the contact penalty a pair may be lowered to, and is lowered to when it would need less, its bound there then setting Δt; default none: 0.1 for pairs whose free faces touch at the start, such as dry joints, 0.02 for the others, and a pair that would need less keeps its penalty and sets Δt), `tangential`, `contact_damping`, `buffer` (m), `samples` (rows per phase), `mass_scaling` (inertia × s, gravity on the real mass; Δt grows by √s), `max_triangles` (the mesh size refused before meshing, default 4e6), `insert_cracks` (default false: the crack elements inside units are elastic from the start; true: units start as continua and a crack element is inserted where the stress on its edge reaches the strength), `insert_at` (default 1: the fraction of the strength at which a crack element is inserted, in (0, 1]; it starts on its curve with the traction it takes over), `promote_at` (default 0.3: the fraction of the strength at which a block of fidelity auto is promoted, in (0, 1]), `fidelity` (\"auto\": every fracturable block is built as auto; default \"block\": each block's own), `selective_mass` (β, default 0, or \"auto\": the smallest of 3, 7, 15, 31, 63 at which the crack elements no longer set Δt; the relative motion of the node copies that unbroken crack elements join carries (1 + β) times its mass and their common motion none more, so Δt grows where the crack elements' penalty sets it; not with `insert_cracks`). `s.numerics(#{ dt_safety: 0.4 })`"),
    ("run", "Validates, meshes and runs the scene; writes curve.csv, curve.png and summary.json (later runs, or a named run after the first, into sub-folders). Returns a result. With a map, `#{ name, mcap, rrd, every, fps }` also records the run to the MCAP file `mcap` and/or the Rerun file `rrd` in the output folder, a frame every `every` curve rows (default 5) or `fps` frames per simulated second. `let r = s.run(#{ name: \"push\", mcap: \"push.mcap\" });`"),
    ("peak", "Value of largest magnitude of a measure. `r.peak(\"force_N\")`"),
    ("column", "A measure's values, one per curve row. `r.column(\"displacement_m\")`"),
    ("blocks_near_strength", "Names of the blocks whose triangles reached `threshold` × their strength at some curve row of the run: `max(σ1/ft, −σ3/fc)`, principal stresses, `fc` only with a compression law. For screening which units need to be fracturable. `let hot = r.blocks_near_strength(0.5);`"),
    ("state", "How the run ended: `completed`, `stopped` (step limit) or `unstable`. `r.state`"),
    ("steps", "Steps taken. `r.steps`"),
    ("dt", "Time step used (s). `r.dt`"),
    ("energy", "The final energy ledger as a map of `<term>_J`. `r.energy.kinetic_J`"),
    ("energy_error", "Largest relative energy-balance error over the rows. `r.energy_error`"),
    ("block_count", "Blocks in a scene so far. `s.block_count`"),
    ("blocks", "The scene's blocks as maps of `name`, `tag`, `area` (m²), `bounds` ([xmin, ymin, xmax, ymax], m). `s.blocks()`"),
    ("param", "A value given on the command line with `fdem script FILE --set name=value` (a Rhai expression such as `0.5*MPa`, `[4, 2]` or `\"linear\"`, else a bare word as a string), or `default`. `let law = param(\"law\", \"nonlinear\");`"),
    ("check_options", "Checks an options map for a function of your own: every key of `required` present, no key outside `required` and `optional`; a misspelled key is refused with the nearest valid one. The stdlib bonds, stones and typologies check theirs this way, so a typo fails at the calling line. `check_options(o, \"my_wall\", [\"length\", \"courses\"], [\"size\"]);`"),
    ("csv_row", "Appends a row to `<out>/<table>.csv` (header from the first row). `csv_row(\"sweep\", #{ size_m: 0.04, peak_N: r.peak(\"force_N\") })`"),
    ("out_dir", "The output folder of the script. `print(out_dir())`"),
];

fn engine() -> Engine {
    let opts = ScriptOptions {
        check: true,
        ..ScriptOptions::new(".")
    };
    let ctx = Rc::new(RefCell::new(Context::new(opts, Path::new("."))));
    let mut e = Engine::new();
    register(&mut e, ctx);
    e
}

/// Names of the functions and properties registered with the engine.
pub fn registered_names() -> Vec<String> {
    let mut names: Vec<String> = engine()
        .gen_fn_signatures(false)
        .into_iter()
        .map(|s| {
            let n = s.split('(').next().unwrap_or("").to_string();
            n.trim_start_matches("get$")
                .trim_start_matches("set$")
                .to_string()
        })
        .collect();
    names.sort();
    names.dedup();
    names
}

/// A signature with Rust paths shortened for readers.
pub(crate) fn readable(sig: &str) -> String {
    let mut s = sig
        .replace("get$", "")
        .replace("fdem::script::api::", "")
        .replace("types::dynamic::Dynamic", "value");
    while let Some(i) = s.find("core::result::Result<") {
        let inner_start = i + "core::result::Result<".len();
        let Some(comma) =
            s[inner_start..].find(",alloc::boxed::Box<rhai::types::error::EvalAltResult>>")
        else {
            break;
        };
        let inner = s[inner_start..inner_start + comma].to_string();
        let end =
            inner_start + comma + ",alloc::boxed::Box<rhai::types::error::EvalAltResult>>".len();
        s.replace_range(i..end, &inner);
    }
    s
}

/// The whole reference as markdown.
pub fn api_markdown() -> String {
    let mut out = String::from(
        "# The scene language\n\nGenerated by `fdem api` from the registered functions and the stdlib's `///` comments; \
         a test keeps this file equal to that output. Units are SI; these constants multiply into SI:\n\n",
    );
    let units: Vec<String> = UNITS.iter().map(|(n, v)| format!("`{n}` = {v}")).collect();
    out += &units.join(", ");
    out += "\n\n## Functions\n\n";
    let sigs = engine().gen_fn_signatures(false);
    for (name, doc) in API_DOCS {
        let mut own: Vec<&String> = sigs
            .iter()
            .filter(|s| {
                let n = s.split('(').next().unwrap_or("");
                n == *name || n == format!("get${name}")
            })
            .collect();
        own.sort();
        out += &format!("### `{name}`\n\n");
        for s in own {
            out += &format!("- `{}`\n", readable(s));
        }
        let (text, example) = doc
            .rsplit_once(" `")
            .map(|(t, e)| (t, format!("`{e}")))
            .unwrap_or((doc, String::new()));
        out += &format!("\n{text}\n\nExample: {example}\n\n");
    }
    out += &super::keys::markdown();
    out += &crate::study::engine::study_markdown();
    out += "## Stdlib modules\n\nImport by name: `import \"bonds\" as bonds;`.\n\n";
    let e = engine();
    for (stem, src) in super::stdlib::MODULES {
        out += &format!("### `{stem}`\n\n");
        let Ok(ast) = e.compile(*src) else {
            out += "(does not compile)\n\n";
            continue;
        };
        let mut fns: Vec<_> = ast
            .iter_functions()
            .filter(|f| !f.comments.is_empty())
            .collect();
        // overloads (same name, other arity) come in no fixed order from the AST
        fns.sort_by_key(|f| (f.name, f.params.len()));
        for func in fns {
            let doc: Vec<String> = func
                .comments
                .iter()
                .flat_map(|c| c.lines())
                .map(|l| l.trim().trim_start_matches("///").trim().to_string())
                .collect();
            out += &format!(
                "- `{stem}::{}({})`: {}\n",
                func.name,
                func.params.join(", "),
                doc.join(" ")
            );
        }
        out += "\n";
    }
    out
}
