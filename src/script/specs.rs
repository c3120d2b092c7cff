//! Script maps into the model builder's specs: materials, blocks, supports and phases,
//! each key checked and converted to SI.
use super::api::Shape;
use super::convert::*;
use super::keys::{self, names};
use crate::fem::{CompressionSpec, HillSpec, Orthotropic};
use crate::geometry::Mesher;
use crate::joint::CrackLaw;
use crate::model::builder::{BlockSpec, MotionSpec, PhaseSpec};
use crate::model::{Dof, EndCondition, Fidelity, LoadRamp, Solid};
use rhai::{Array, Dynamic, Map};

pub(super) fn material(name: &str, m: &Map) -> RResult<Solid> {
    let keys = names(keys::MATERIAL);
    if m.contains_key("kt_kc") {
        return err(format!(
            "material `{name}`: `kt_kc` is gone: the Hill-type compression law unloads along the elastic moduli (docs/materials.md)"
        ));
    }
    check_keys(m, &keys, &format!("material `{name}`"))?;
    let e = get_num(m, "E")?;
    let ex = get_num(m, "Ex")?.or(e).map_or_else(
        || err(format!("material `{name}`: give `E` or `Ex`/`Ey`")),
        Ok,
    )?;
    let ey = get_num(m, "Ey")?.or(e).unwrap_or(ex);
    let nu = num_or(m, "nu", 0.2)?;
    let g = get_num(m, "G")?.unwrap_or(ex.min(ey) / (2.0 * (1.0 + nu)));
    let elastic = match get_str(m, "plane")?.as_deref() {
        None | Some("stress") => Orthotropic::new(ex, ey, nu, g),
        Some("strain") => {
            if ex != ey || m.contains_key("G") {
                return err(format!(
                    "material `{name}`: plane strain takes an isotropic material (`E` and `nu`, no `Ex`/`Ey`/`G`)"
                ));
            }
            if !(nu < 0.5 && nu > -1.0) {
                return err(format!(
                    "material `{name}`: plane strain needs −1 < nu < 0.5, got {nu}"
                ));
            }
            Orthotropic::plane_strain(ex, nu)
        }
        Some(p) => {
            return err(format!(
                "material `{name}`: plane `{p}` is not `stress` or `strain`"
            ))
        }
    };
    let ft = need_num(m, "ft", &format!("material `{name}`"))?;
    let fs = num_or(m, "fs", 1.4 * ft)?;
    Ok(Solid {
        name: name.into(),
        density: need_num(m, "density", &format!("material `{name}`"))?,
        elastic,
        crack: CrackLaw {
            ft,
            fs,
            gf1: need_num(m, "GfI", &format!("material `{name}`"))?,
            gf2: num_or(m, "GfII", 10.0 * need_num(m, "GfI", "")?)?,
            mu: num_or(m, "mu", 0.75)?,
            mu_residual: num_or(m, "mu_r", num_or(m, "mu", 0.75)?)?,
            gf2_per_pa: num_or(m, "GfII_per_MPa", 0.0)? * 1e-6,
            unload_ratio: num_or(m, "kt_kc_crack", 0.73)?,
            penalty: 1.0,
        },
        friction: num_or(m, "friction", 0.6)?,
        damping_ratio: num_or(m, "damping", 0.0)?,
        compression: compression(name, m, ex, ey)?,
    })
}

/// The unit compression law: `fcx`/`fcy` (or `fc`), `Gfcx`/`Gfcy` (or `Gfc`), peak strains
/// `eps_cx`/`eps_cy` (or `eps_c`, default 2 fc/E), the surface's `hill_beta` (−1) and
/// `hill_gamma` (3); `law: "linear"` switches it off.
pub(super) fn compression(name: &str, m: &Map, ex: f64, ey: f64) -> RResult<Option<HillSpec>> {
    let law = get_str(m, "law")?;
    let fc = get_num(m, "fc")?;
    let any = ["fc", "fcx", "fcy"].iter().any(|k| m.contains_key(*k));
    match law.as_deref() {
        Some("linear") => return Ok(None),
        None if !any => return Ok(None),
        Some("nonlinear") | None => {}
        Some(l) => {
            return err(format!(
                "material `{name}`: law `{l}` is not `linear` or `nonlinear`"
            ))
        }
    }
    let ctx = format!("material `{name}`");
    let axis = |suffix: &str, e: f64| -> RResult<CompressionSpec> {
        let fc = get_num(m, &format!("fc{suffix}"))?
            .or(fc)
            .map_or_else(|| err(format!("{ctx}: missing `fc{suffix}` (or `fc`)")), Ok)?;
        let gfc = get_num(m, &format!("Gfc{suffix}"))?
            .or(get_num(m, "Gfc")?)
            .map_or_else(
                || err(format!("{ctx}: missing `Gfc{suffix}` (or `Gfc`)")),
                Ok,
            )?;
        let peak = get_num(m, &format!("eps_c{suffix}"))?
            .or(get_num(m, "eps_c")?)
            .unwrap_or(2.0 * fc / e);
        let s = CompressionSpec::new(fc, peak, gfc);
        // checked with a nominal 1 mm element here; each element's own size is checked at run
        crate::fem::CompressionCurve::new(&s, e, 1e-3)
            .or_else(|e| err(format!("{ctx}, compression along {suffix}: {e}")))?;
        Ok(s)
    };
    let mut spec = HillSpec::new(axis("x", ex)?, axis("y", ey)?);
    spec.beta = num_or(m, "hill_beta", spec.beta)?;
    spec.gamma = num_or(m, "hill_gamma", spec.gamma)?;
    spec.check_shape().or_else(|e| err(format!("{ctx}: {e}")))?;
    Ok(Some(spec))
}

/// `[[x0, y0, x1, y1], …]`: the segments a fracturable block may crack along (m).
fn crack_lines(name: &str, v: &Dynamic) -> RResult<Vec<[[f64; 2]; 2]>> {
    let bad = format!("block `{name}`: `cracks` must be a list of [x0, y0, x1, y1] (m)");
    let Ok(list) = v.clone().into_array() else {
        return err(bad);
    };
    let mut lines = Vec::with_capacity(list.len());
    for seg in list {
        let a = seg.into_array().unwrap_or_default();
        if a.len() != 4 {
            return err(bad);
        }
        let c = |i: usize| num(&a[i], "cracks");
        let line = [[c(0)?, c(1)?], [c(2)?, c(3)?]];
        if line[0] == line[1] {
            return err(format!("block `{name}`: a crack line has zero length"));
        }
        lines.push(line);
    }
    Ok(lines)
}

pub(super) fn block(name: &str, shape: &Shape, m: &Map) -> RResult<BlockSpec> {
    check_keys(m, &names(keys::BLOCK), &format!("block `{name}`"))?;
    let fidelity = match get_str(m, "fidelity")?.as_deref().unwrap_or("fracturable") {
        "fracturable" => Fidelity::Fracturable,
        "elastic" => Fidelity::Elastic,
        "rigid" => Fidelity::Rigid,
        "auto" => Fidelity::Auto,
        f => {
            return err(format!(
                "block `{name}`: fidelity `{f}` is not `fracturable`, `elastic`, `rigid` or `auto`"
            ))
        }
    };
    let mesher = match m.get("grid") {
        Some(g) => {
            let a = g
                .clone()
                .into_array()
                .or_else(|_| err("`grid` must be [nx, ny]"))?;
            let n = |i: usize| whole(&a[i], "grid", 1);
            if a.len() != 2 {
                return err("`grid` must be [nx, ny]");
            }
            Mesher::Grid {
                nx: n(0)?,
                ny: n(1)?,
            }
        }
        None => Mesher::Delaunay {
            size: need_num(m, "size", &format!("block `{name}`"))?,
        },
    };
    if m.contains_key("cracks") && !fidelity.cracks() {
        return err(format!(
            "block `{name}`: `cracks` needs fidelity `fracturable` or `auto`"
        ));
    }
    Ok(BlockSpec {
        name: name.into(),
        tag: get_str(m, "tag")?.unwrap_or_default(),
        outline: shape.0.clone(),
        solid: get_str(m, "material")?
            .map_or_else(|| err(format!("block `{name}`: missing `material`")), Ok)?,
        fidelity,
        mesher,
        thickness: need_num(m, "thickness", &format!("block `{name}`"))?,
        group: get_str(m, "group")?,
        axes: num_or(m, "axes", 0.0)?.to_radians(),
        crack_lines: m.get("cracks").map(|v| crack_lines(name, v)).transpose()?,
    })
}

pub(super) fn dof(v: Option<&Dynamic>) -> RResult<Option<Dof>> {
    if let Some(m) = v.and_then(|v| v.clone().try_cast::<Map>()) {
        check_keys(&m, &names(keys::HISTORY), "motion")?;
        return Ok(Some(Dof::History(need_whole(&m, "history", "motion", 0)?)));
    }
    let Some(v) = v else { return Ok(None) };
    if let Ok(s) = v.clone().into_string() {
        return match s.as_str() {
            "fixed" | "hold" => Ok(Some(Dof::Velocity(0.0))),
            "free" => Ok(Some(Dof::Free)),
            _ => err(format!(
                "motion `{s}`: use \"fixed\", \"hold\", \"free\" or a velocity in m/s"
            )),
        };
    }
    Ok(Some(Dof::Velocity(num(v, "velocity")?)))
}

pub(super) fn motion(m: &Map) -> RResult<MotionSpec> {
    check_keys(m, &names(keys::MOTION), "motion")?;
    let sel = m
        .get("nodes")
        .and_then(|v| v.clone().try_cast::<Map>())
        .map_or_else(|| err("motion: missing `nodes` selection map"), Ok)?;
    Ok(MotionSpec {
        nodes: selector(&sel)?,
        dof: [dof(m.get("x"))?, dof(m.get("y"))?],
    })
}

pub(super) fn phase(name: &str, m: &Map) -> RResult<PhaseSpec> {
    check_keys(m, &names(keys::PHASE), &format!("phase `{name}`"))?;
    let mut p = PhaseSpec::new(name, need_num(m, "duration", &format!("phase `{name}`"))?);
    p.mass_damping = num_or(m, "mass_damping", 0.0)?;
    if let Some(r) = m.get("rayleigh") {
        if m.contains_key("mass_damping") {
            return err(format!(
                "phase `{name}`: give `rayleigh` or `mass_damping`, not both (rayleigh sets the mass-proportional part)"
            ));
        }
        let r = r.clone().try_cast::<Map>().map_or_else(
            || {
                err(format!(
                    "phase `{name}`: `rayleigh` is #{{ ratios: [ξ1, ξ2], frequencies: [f1, f2] }}"
                ))
            },
            Ok,
        )?;
        check_keys(&r, &names(keys::RAYLEIGH), "rayleigh")?;
        let pair = |k: &str| -> RResult<[f64; 2]> {
            let a = r
                .get(k)
                .map_or_else(|| err(format!("rayleigh: missing `{k}`")), Ok)?;
            let a = a
                .clone()
                .into_array()
                .or_else(|_| err(format!("rayleigh: `{k}` must be [a, b]")))?;
            if a.len() != 2 {
                return err(format!(
                    "rayleigh: `{k}` must hold two numbers, got {}",
                    a.len()
                ));
            }
            Ok([num(&a[0], k)?, num(&a[1], k)?])
        };
        let (alpha, beta) = crate::model::builder::rayleigh(pair("ratios")?, pair("frequencies")?)
            .or_else(|e| err(format!("phase `{name}`: rayleigh: {e}")))?;
        p.mass_damping = alpha;
        p.stiffness_damping = beta;
    }
    p.velocity_ramp = num_or(m, "velocity_ramp", 0.0)?;
    let list = |k: &str| -> RResult<Array> {
        m.get(k).map_or(Ok(vec![]), |v| {
            v.clone()
                .into_array()
                .or_else(|_| err(format!("`{k}` must be an array")))
        })
    };
    for r in list("ramp")? {
        let r = r
            .try_cast::<Map>()
            .map_or_else(|| err("ramp entries are #{ load, to, over }"), Ok)?;
        check_keys(&r, &names(keys::RAMP), "ramp")?;
        p.ramps.push(LoadRamp {
            load: need_whole(&r, "load", "ramp", 0)?,
            to: need_num(&r, "to", "ramp")?,
            over: num_or(&r, "over", 0.0)?,
        });
    }
    for mv in list("move")? {
        p.motions.push(motion(
            &mv.try_cast::<Map>()
                .map_or_else(|| err("move entries are maps"), Ok)?,
        )?);
    }
    for u in list("stop_when")? {
        let u = u.try_cast::<Map>().map_or_else(
            || err("stop_when entries are #{ measure, reaches | drops_below }"),
            Ok,
        )?;
        check_keys(&u, &names(keys::STOP_WHEN), "stop_when")?;
        if let Some(speed) = get_num(&u, "collapse")? {
            p.until.push(EndCondition::Collapse(speed));
            continue;
        }
        let n = get_str(&u, "measure")?.map_or_else(|| err("stop_when: missing `measure`"), Ok)?;
        if let Some(v) = get_num(&u, "reaches")? {
            p.until.push(EndCondition::Reaches(n.clone(), v));
        }
        if let Some(f) = get_num(&u, "drops_below")? {
            p.until.push(EndCondition::DropsBelow(n, f));
        }
    }
    Ok(p)
}
