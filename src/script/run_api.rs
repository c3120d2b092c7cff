//! `s.run(...)`: validates the scene and hands the model to the runner, once per call.
use super::api::{RunHandle, Scene};
use super::convert::*;
use super::runner::Context;
use crate::model::Dof;
use rhai::Map;
use std::cell::RefCell;
use std::rc::Rc;

pub(super) fn run(ctx: &Rc<RefCell<Context>>, s: &Scene, name: Option<&str>) -> RResult<RunHandle> {
    run_with(ctx, s, name, None)
}

/// `s.run(#{ name, mcap, rrd, every, fps })`: a named run recorded to `mcap` and/or `rrd`
/// (file names inside the output folder), a frame every `every` curve rows or `fps` frames
/// per simulated second.
pub(super) fn run_options(ctx: &Rc<RefCell<Context>>, s: &Scene, o: &Map) -> RResult<RunHandle> {
    check_keys(o, &super::keys::names(super::keys::RUN), "run")?;
    let name = get_str(o, "name")?;
    let inside = |key: &str| -> RResult<Option<std::path::PathBuf>> {
        let Some(file) = get_str(o, key)? else {
            return Ok(None);
        };
        let rel = std::path::Path::new(&file);
        if rel.is_absolute()
            || rel
                .components()
                .any(|c| matches!(c, std::path::Component::ParentDir))
        {
            return err(format!(
                "run: `{key}: {file}` must be a file name inside the output folder"
            ));
        }
        Ok(Some(ctx.borrow().out_dir().join(rel)))
    };
    let (mcap, rrd) = (inside("mcap")?, inside("rrd")?);
    let rate = match (o.contains_key("every"), o.contains_key("fps")) {
        (true, true) => return err("run: give either `every` or `fps`, not both"),
        (_, true) => {
            let f = num_or(o, "fps", 0.0)?;
            if !(f > 0.0) {
                return err(format!("run: `fps: {f}` must be positive"));
            }
            crate::record::FrameRate::PerSecond(f)
        }
        _ => crate::record::FrameRate::Rows(num_or(o, "every", 5.0)?.max(1.0) as usize),
    };
    let rec = (mcap.is_some() || rrd.is_some()).then_some(super::RecordSpec { mcap, rrd, rate });
    run_with(ctx, s, name.as_deref(), rec)
}

fn run_with(
    ctx: &Rc<RefCell<Context>>,
    s: &Scene,
    name: Option<&str>,
    record: Option<super::RecordSpec>,
) -> RResult<RunHandle> {
    if let Some(n) = ctx.borrow().opts.max_triangles {
        s.0.borrow_mut().numerics.max_triangles = n;
    }
    let model = {
        let b = s.0.borrow();
        b.build().map_err(|e| at_origin(&b, &e))?
    };
    if model.phases.is_empty() {
        return err("the analysis has no phase, so it would never end: add s.phase(name, #{ duration: ... })");
    }
    if model.phases.iter().all(|p| {
        p.motions.iter().all(|m| {
            m.dof
                .iter()
                .all(|d| !matches!(d, Some(Dof::Velocity(_) | Dof::History(_))))
        })
    }) {
        return err("nothing is supported, so the model is a mechanism: hold a base with s.fix(#{ body: ... }) or a phase's `move`");
    }
    let result = ctx
        .borrow_mut()
        .run_model(model, name, record)
        .map_err(|e| at_origin(&s.0.borrow(), &e))?;
    Ok(RunHandle(result))
}

/// A build or run error at the script line that made what it names (a block, a material,
/// a selection, a phase, the numerics), or at the `run` call when that is not known.
fn at_origin(b: &crate::ModelBuilder, e: &crate::FdemError) -> Box<rhai::EvalAltResult> {
    use crate::FdemError as E;
    let named = |msg: &str, kind: &str| {
        msg.strip_prefix(&format!("{kind} `"))
            .and_then(|rest| rest.split('`').next())
            .map(|n| format!("{kind} `{n}`"))
    };
    let key = match e {
        E::Mesh { block, .. } => Some(format!("block `{block}`")),
        E::Overlap { b: second, .. } => Some(format!("block `{second}`")),
        E::UnknownSolid { block, .. } => Some(format!("block `{block}`")),
        E::EmptySelection(sel, _) => Some(format!(
            "selection {}",
            sel.trim_start_matches("pressure edges of ")
        )),
        E::Invalid(msg) => named(msg, "block")
            .or_else(|| named(msg, "material"))
            .or_else(|| named(msg, "phase"))
            .or_else(|| msg.starts_with("numerics").then(|| "numerics".to_string()))
            .or_else(|| {
                // "support on #{ … }: …"
                let rest = msg.strip_prefix("support on ")?;
                let end = rest.find("}: ")?;
                Some(format!("selection {}", &rest[..=end]))
            }),
        _ => None,
    };
    let origin = key.and_then(|k| b.origins.get(&k));
    let pos = origin.map_or(rhai::Position::NONE, |o| {
        rhai::Position::new(o.line as u16, o.col as u16)
    });
    let mut msg = e.to_string();
    if let Some(o) = origin.filter(|o| !o.via.is_empty()) {
        msg += &format!(" (through {})", o.via.join(", "));
    }
    Box::new(rhai::EvalAltResult::ErrorRuntime(msg.into(), pos))
}
