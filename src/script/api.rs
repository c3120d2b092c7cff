//! Functions registered with Rhai. They only fill the builder; `run()` hands it over once.
use super::convert::*;
use super::docs::named;
use super::run_api::{run, run_options};
use super::runner::Context;
use super::specs::{block, material, motion, phase};
use crate::geometry::Polygon;
use crate::model::builder::{LoadSpec, MeasureSpec, MotionSpec, Origin};
use crate::model::{Dof, Fidelity, JointKind, ModelBuilder};
use rhai::{Array, Dynamic, Engine, Map, NativeCallContext};
use std::cell::RefCell;
use std::rc::Rc;

/// A scene under construction.
#[derive(Clone)]
pub struct Scene(pub Rc<RefCell<ModelBuilder>>);

/// A polygon outline.
#[derive(Clone)]
pub struct Shape(pub Polygon);

/// The results of one run, readable by the script.
#[derive(Clone)]
pub struct RunHandle(pub Rc<crate::sim::RunResult>);

/// Unit helpers pushed into the script scope: values are SI multipliers.
pub const UNITS: &[(&str, f64)] = &[
    ("m", 1.0),
    ("cm", 1e-2),
    ("mm", 1e-3),
    ("N", 1.0),
    ("kN", 1e3),
    ("MN", 1e6),
    ("Pa", 1.0),
    ("kPa", 1e3),
    ("MPa", 1e6),
    ("GPa", 1e9),
    ("N_m", 1.0),
    ("kg_m3", 1.0),
    ("m_s", 1.0),
    ("mm_s", 1e-3),
    ("ms", 1e-3),
    ("g_earth", 9.81),
];

/// Notes where the script made `key`, for errors found later at `build()`. A call made
/// inside a module function is noted at the script's own call into the module, with the
/// module lines it went through (from Rhai's call stack).
fn note_origin(ctx: &NativeCallContext, s: &Scene, key: String) {
    let line_col = |p: rhai::Position| Some([p.line()? as u32, p.position()? as u32]);
    // the frames after the script's own call lie in modules, never in the script
    let at = |src: &str, p: rhai::Position| source_place(src, p, "?");
    let origin = match ctx.call_source() {
        None => line_col(ctx.call_position()).map(|[line, col]| Origin {
            line,
            col,
            via: vec![],
        }),
        Some(_) => ctx.debugger().and_then(|dbg| {
            // each frame is a call, named with the source of the function called; a call's
            // position lies in its caller's source (the script's for the first frame)
            let frames = dbg.call_stack();
            let caller = |k: usize| {
                if k == 0 {
                    None
                } else {
                    frames[k - 1].source.as_deref()
                }
            };
            let first = (0..frames.len()).rev().find(|&k| caller(k).is_none())?;
            let [line, col] = line_col(frames[first].pos)?;
            let via = (first + 1..frames.len())
                .map(|k| {
                    format!(
                        "{} in {}",
                        at(caller(k).unwrap_or("?"), frames[k].pos),
                        frames[k - 1].fn_name
                    )
                })
                .collect();
            Some(Origin { line, col, via })
        }),
    };
    if let Some(o) = origin {
        s.0.borrow_mut().origins.entry(key).or_insert(o);
    }
}

/// Registers every scene function on the engine.
pub fn register(engine: &mut Engine, ctx: Rc<RefCell<Context>>) {
    super::options::register(engine);
    super::shapes::register(engine);
    engine.register_type_with_name::<Scene>("Scene");
    engine.register_type_with_name::<Shape>("Shape");
    engine.register_type_with_name::<RunHandle>("RunResult");
    let c0 = ctx.clone();
    named(engine, "scene", &["Scene"], move || {
        let s = Rc::new(RefCell::new(ModelBuilder::new()));
        c0.borrow_mut().scenes.push(s.clone());
        Scene(s)
    });
    let cp = ctx.clone();
    named(
        engine,
        "param",
        &["name: string", "default: value", "value"],
        move |name: &str, default: rhai::Dynamic| -> RResult<rhai::Dynamic> {
            let mut c = cp.borrow_mut();
            let Some((v, used)) = c.params.get_mut(name) else {
                return Ok(default);
            };
            *used = true;
            let numeric = |d: &rhai::Dynamic| d.is_float() || d.is_int();
            if numeric(&default) && !numeric(v) {
                return err(format!("--set {name}: `{v}` is not a number"));
            }
            Ok(v.clone())
        },
    );
    let c3 = ctx.clone();
    named(
        engine,
        "csv_row",
        &["table: string", "row: map"],
        move |table: &str, row: Map| -> RResult<()> {
            let cells: Vec<(String, String)> = row
                .iter()
                .map(|(k, v)| {
                    let text = if let Ok(f) = num(v, k) {
                        format!("{f:.9e}")
                    } else {
                        v.to_string()
                    };
                    (k.to_string(), text)
                })
                .collect();
            c3.borrow_mut()
                .append_row(table, &cells)
                .or_else(|e| err(e.to_string()))
        },
    );
    let c4 = ctx.clone();
    named(engine, "out_dir", &["string"], move || {
        c4.borrow().out_dir().display().to_string()
    });
    named(
        engine,
        "get$block_count",
        &["s: Scene", "int"],
        |s: &mut Scene| s.0.borrow().blocks.len() as i64,
    );
    named(
        engine,
        "blocks",
        &["s: Scene", "array"],
        |s: &mut Scene| -> Array {
            s.0.borrow()
                .blocks
                .iter()
                .map(|b| {
                    let bb = b.outline.bounds();
                    let mut m = Map::new();
                    m.insert("name".into(), b.name.clone().into());
                    m.insert("tag".into(), b.tag.clone().into());
                    m.insert("area".into(), Dynamic::from(b.outline.area()));
                    m.insert(
                        "bounds".into(),
                        Dynamic::from(bb.iter().map(|v| Dynamic::from(*v)).collect::<Array>()),
                    );
                    Dynamic::from(m)
                })
                .collect()
        },
    );
    named(
        engine,
        "rect",
        &["x: m", "y: m", "width: m", "height: m", "Shape"],
        |x: Dynamic, y: Dynamic, w: Dynamic, h: Dynamic| -> RResult<Shape> {
            let (x, y, w, h) = (
                num(&x, "x")?,
                num(&y, "y")?,
                num(&w, "width")?,
                num(&h, "height")?,
            );
            if !(w > 0.0 && h > 0.0) {
                return err(format!("rect: width {w} and height {h} must be positive"));
            }
            Ok(Shape(Polygon::rectangle(x, y, w, h)))
        },
    );
    named(
        engine,
        "polygon",
        &["points: [[m,m]]", "Shape"],
        |a: Array| -> RResult<Shape> { Ok(Shape(Polygon::new(points(&a)?))) },
    );
    named(
        engine,
        "translate",
        &["shape: Shape", "dx: m", "dy: m", "Shape"],
        |s: &mut Shape, dx: Dynamic, dy: Dynamic| -> RResult<Shape> {
            Ok(Shape(s.0.translated(num(&dx, "dx")?, num(&dy, "dy")?)))
        },
    );
    named(
        engine,
        "rotate",
        &["shape: Shape", "degrees: °", "cx: m", "cy: m", "Shape"],
        |s: &mut Shape, deg: Dynamic, cx: Dynamic, cy: Dynamic| -> RResult<Shape> {
            Ok(Shape(s.0.rotated(
                num(&deg, "angle")?.to_radians(),
                [num(&cx, "cx")?, num(&cy, "cy")?],
            )))
        },
    );
    named(
        engine,
        "get$area",
        &["shape: Shape", "m²"],
        |s: &mut Shape| s.0.area(),
    );
    named(
        engine,
        "material",
        &["s: Scene", "name: string", "properties: map"],
        |ctx: NativeCallContext, s: &mut Scene, name: &str, m: Map| -> RResult<()> {
            s.0.borrow_mut().solid(material(name, &m)?);
            note_origin(&ctx, s, format!("material `{name}`"));
            Ok(())
        },
    );
    named(
        engine,
        "block",
        &[
            "s: Scene",
            "name: string",
            "shape: Shape",
            "options: map",
            "int",
        ],
        |ctx: NativeCallContext, s: &mut Scene, name: &str, shape: Shape, m: Map| -> RResult<i64> {
            if s.0.borrow().blocks.iter().any(|b| b.name == name) {
                return err(format!(
                    "a block named `{name}` already exists: give each block its own name"
                ));
            }
            let k = s.0.borrow_mut().block(block(name, &shape, &m)?) as i64;
            note_origin(&ctx, s, format!("block `{name}`"));
            Ok(k)
        },
    );
    named(
        engine,
        "fix",
        &["s: Scene", "nodes: selection"],
        |ctx: NativeCallContext, s: &mut Scene, sel: Map| -> RResult<()> {
            let v = Some(Dof::Velocity(0.0));
            let nodes = selector(&sel)?;
            note_origin(&ctx, s, format!("selection {nodes}"));
            s.0.borrow_mut().support(MotionSpec { nodes, dof: [v, v] });
            Ok(())
        },
    );
    named(
        engine,
        "support",
        &["s: Scene", "support: map"],
        |ctx: NativeCallContext, s: &mut Scene, m: Map| -> RResult<()> {
            let spec = motion(&m)?;
            note_origin(&ctx, s, format!("selection {}", spec.nodes));
            s.0.borrow_mut().support(spec);
            Ok(())
        },
    );
    named(
        engine,
        "gravity",
        &["s: Scene", "g: m/s²", "int"],
        |s: &mut Scene, g: Dynamic| -> RResult<i64> {
            Ok(s.0
                .borrow_mut()
                .load(LoadSpec::Gravity([0.0, -num(&g, "g")?]), 1.0) as i64)
        },
    );
    named(
        engine,
        "gravity",
        &["s: Scene", "g: m/s²", "factor: number", "int"],
        |s: &mut Scene, g: Dynamic, factor: Dynamic| -> RResult<i64> {
            let f = num(&factor, "factor")?;
            if !(f.is_finite() && f >= 0.0) {
                return err(format!("gravity: the starting factor {f} must be ≥ 0"));
            }
            Ok(s.0
                .borrow_mut()
                .load(LoadSpec::Gravity([0.0, -num(&g, "g")?]), f) as i64)
        },
    );
    named(
        engine,
        "pressure",
        &["s: Scene", "nodes: selection", "pressure: Pa", "int"],
        |ctx: NativeCallContext, s: &mut Scene, sel: Map, p: Dynamic| -> RResult<i64> {
            let pressure = num(&p, "pressure")?;
            let on = selector(&sel)?;
            note_origin(&ctx, s, format!("selection {on}"));
            Ok(s.0
                .borrow_mut()
                .load(LoadSpec::Pressure { on, pressure }, 0.0) as i64)
        },
    );
    named(
        engine,
        "force",
        &["s: Scene", "nodes: selection", "fx: N", "fy: N", "int"],
        |s: &mut Scene, sel: Map, fx: Dynamic, fy: Dynamic| -> RResult<i64> {
            let force = [num(&fx, "fx")?, num(&fy, "fy")?];
            Ok(s.0.borrow_mut().load(
                LoadSpec::Force {
                    on: selector(&sel)?,
                    force,
                },
                0.0,
            ) as i64)
        },
    );
    super::ground_api::register(engine, ctx.clone());
    named(
        engine,
        "bond",
        &["s: Scene", "group: string", "mortar: string"],
        |s: &mut Scene, group: &str, material: &str| {
            s.0.borrow_mut().bond(group, material, material);
        },
    );
    named(
        engine,
        "bond",
        &["s: Scene", "group: string", "bed: string", "head: string"],
        |s: &mut Scene, group: &str, bed: &str, head: &str| {
            s.0.borrow_mut().bond(group, bed, head);
        },
    );
    named(
        engine,
        "phase",
        &["s: Scene", "name: string", "stage: map"],
        |ctx: NativeCallContext, s: &mut Scene, name: &str, m: Map| -> RResult<()> {
            note_origin(&ctx, s, format!("phase `{name}`"));
            s.0.borrow_mut().phase(phase(name, &m)?);
            Ok(())
        },
    );
    named(
        engine,
        "measure",
        &[
            "s: Scene",
            "name: string",
            "kind: string",
            "nodes: selection",
        ],
        |ctx: NativeCallContext, s: &mut Scene, name: &str, kind: &str, sel: Map| -> RResult<()> {
            let sel = selector(&sel)?;
            note_origin(&ctx, s, format!("selection {sel}"));
            let spec = match kind {
                "reaction_x" => MeasureSpec::Reaction(sel, 0),
                "reaction_y" => MeasureSpec::Reaction(sel, 1),
                "displacement_x" => MeasureSpec::Displacement(sel, 0),
                "displacement_y" => MeasureSpec::Displacement(sel, 1),
                "joint_work" => MeasureSpec::JointWork(sel, JointKind::All),
                "unit_crack_work" => MeasureSpec::JointWork(sel, JointKind::Unit),
                "bed_joint_work" => MeasureSpec::JointWork(sel, JointKind::Bed),
                "head_joint_work" => MeasureSpec::JointWork(sel, JointKind::Head),
                _ => {
                    return err(format!(
                        "measure `{name}`: kind `{kind}` is not reaction_x/y, displacement_x/y, joint_work, unit_crack_work, bed_joint_work or head_joint_work"
                    ))
                }
            };
            s.0.borrow_mut().measure(name, spec);
            Ok(())
        },
    );
    named(
        engine,
        "numerics",
        &["s: Scene", "settings: map"],
        |ctx: NativeCallContext, s: &mut Scene, m: Map| -> RResult<()> {
            check_keys(&m, &super::keys::names(super::keys::NUMERICS), "numerics")?;
            note_origin(&ctx, s, "numerics".to_string());
            let mut b = s.0.borrow_mut();
            let n = &mut b.numerics;
            n.dt_safety = num_or(&m, "dt_safety", n.dt_safety)?;
            n.dt = get_num(&m, "dt")?.or(n.dt);
            n.penalty_factor = num_or(&m, "penalty", n.penalty_factor)?;
            n.contact_penalty_factor = num_or(&m, "contact_penalty", n.contact_penalty_factor)?;
            n.cap_contact_penalty = bool_or(&m, "cap_contact_penalty", n.cap_contact_penalty)?;
            n.contact_floor = get_num(&m, "contact_floor")?.or(n.contact_floor);
            n.tangential_factor = num_or(&m, "tangential", n.tangential_factor)?;
            n.contact_damping = num_or(&m, "contact_damping", n.contact_damping)?;
            n.node_contact_damping = num_or(&m, "node_contact_damping", n.node_contact_damping)?;
            n.contact_buffer = get_num(&m, "buffer")?.or(n.contact_buffer);
            if let Some(v) = m.get("samples") {
                n.samples_per_phase = whole(v, "samples", 1)?;
            }
            n.mass_scaling = num_or(&m, "mass_scaling", n.mass_scaling)?;
            n.max_triangles = num_or(&m, "max_triangles", n.max_triangles)?;
            n.insert_unit_cracks = bool_or(&m, "insert_cracks", n.insert_unit_cracks)?;
            n.insert_at = num_or(&m, "insert_at", n.insert_at)?;
            n.promote_at = num_or(&m, "promote_at", n.promote_at)?;
            match get_str(&m, "fidelity")?.as_deref() {
                None => {}
                Some("block") => n.fracturable_as = Fidelity::Fracturable,
                Some("auto") => n.fracturable_as = Fidelity::Auto,
                Some("elastic") => n.fracturable_as = Fidelity::Elastic,
                Some("rigid") => n.fracturable_as = Fidelity::Rigid,
                Some(f) => {
                    return err(format!(
                        "numerics fidelity `{f}` is not `block` (each block's own), `auto` (every fracturable block starts elastic and is promoted), `elastic` or `rigid` (every fracturable block built so)"
                    ))
                }
            }
            match m.get("selective_mass") {
                Some(v) if v.is_string() => {
                    let s = v.clone().into_string().unwrap_or_default();
                    if s != "auto" {
                        return err(format!(
                            "`selective_mass` must be a number ≥ 0 or \"auto\", not \"{s}\""
                        ));
                    }
                    (n.selective_mass, n.selective_auto) = (3.0, true);
                }
                Some(_) => {
                    n.selective_mass = num_or(&m, "selective_mass", n.selective_mass)?;
                    n.selective_auto = false;
                }
                None => {}
            }
            Ok(())
        },
    );
    let c1 = ctx.clone();
    named(
        engine,
        "run",
        &["s: Scene", "RunResult"],
        move |s: &mut Scene| -> RResult<RunHandle> { run(&c1, s, None) },
    );
    let c6 = ctx.clone();
    named(
        engine,
        "run",
        &["s: Scene", "options: map", "RunResult"],
        move |s: &mut Scene, o: Map| -> RResult<RunHandle> { run_options(&c6, s, &o) },
    );
    let c2 = ctx;
    named(
        engine,
        "run",
        &["s: Scene", "name: string", "RunResult"],
        move |s: &mut Scene, name: &str| -> RResult<RunHandle> { run(&c2, s, Some(name)) },
    );
    named(
        engine,
        "peak",
        &["r: RunResult", "measure: string", "float"],
        |r: &mut RunHandle, name: &str| -> RResult<f64> {
            r.0.peak(name)
                .map_or_else(|| err(format!("no measure `{name}`")), Ok)
        },
    );
    named(
        engine,
        "column",
        &["r: RunResult", "measure: string", "array"],
        |r: &mut RunHandle, name: &str| -> RResult<Array> {
            r.0.column(name).map_or_else(
                || err(format!("no measure `{name}`")),
                |c| Ok(c.into_iter().map(Dynamic::from).collect()),
            )
        },
    );
    named(
        engine,
        "blocks_near_strength",
        &["r: RunResult", "threshold: fraction", "array"],
        |r: &mut RunHandle, threshold: f64| -> Array {
            r.0.block_strength
                .iter()
                .filter(|(_, s)| *s >= threshold)
                .map(|(n, _)| Dynamic::from(n.clone()))
                .collect()
        },
    );
    named(
        engine,
        "get$state",
        &["r: RunResult", "string"],
        |r: &mut RunHandle| r.0.end.label().to_string(),
    );
    named(
        engine,
        "get$steps",
        &["r: RunResult", "int"],
        |r: &mut RunHandle| r.0.steps as i64,
    );
    named(
        engine,
        "get$dt",
        &["r: RunResult", "s"],
        |r: &mut RunHandle| r.0.limit.dt,
    );
    named(
        engine,
        "get$energy_error",
        &["r: RunResult", "fraction"],
        |r: &mut RunHandle| r.0.energy_error(),
    );
    named(
        engine,
        "get$energy",
        &["r: RunResult", "map"],
        |r: &mut RunHandle| -> Map {
            let e = r.0.samples.last().map(|s| s.energy).unwrap_or_default();
            let v = serde_json::to_value(e).unwrap_or_default();
            let mut m = Map::new();
            if let serde_json::Value::Object(o) = v {
                for (k, x) in o {
                    m.insert(
                        format!("{k}_J").into(),
                        Dynamic::from(x.as_f64().unwrap_or(0.0)),
                    );
                }
            }
            m
        },
    );
}
