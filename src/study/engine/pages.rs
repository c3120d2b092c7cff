//! What a reduction writes: text files, line charts, Pareto and scatter charts, numbers
//! as text, and text kept beside the study file.
use super::reduce::{err, floats, RResult, Results};
use crate::output::{markers_png, pareto_png, Marker, Trial};
use crate::script::named;
use crate::verify::chart::{lines_png, Series, Style};
use rhai::{Array, Dynamic, Engine, Map};
use std::path::PathBuf;

/// A number as text with `decimals` digits after the point; with `sign`, `+` before a
/// positive one (`+1.5`, `-0.3`).
pub fn fixed(x: f64, decimals: usize, sign: bool) -> String {
    if sign {
        format!("{x:+.decimals$}")
    } else {
        format!("{x:.decimals$}")
    }
}

/// The list `spec[key]` of a chart, as numbers (an error naming the chart and the key).
fn list(spec: &Map, key: &str, what: &str) -> RResult<Vec<f64>> {
    let a = spec
        .get(key)
        .and_then(|v| v.read_lock::<Array>().map(|a| a.clone()));
    match a {
        Some(a) => floats(&a, &format!("{what} {key}")),
        None => err(format!("{what}: `{key}` is missing (a list of numbers)")),
    }
}

/// The list `spec[key]` as text, one entry per point.
fn labels(spec: &Map, key: &str, what: &str) -> RResult<Vec<String>> {
    let a = spec
        .get(key)
        .and_then(|v| v.read_lock::<Array>().map(|a| a.clone()));
    match a {
        Some(a) => Ok(a.iter().map(|v| v.to_string()).collect()),
        None => err(format!("{what}: `{key}` is missing (a list of labels)")),
    }
}

fn text(spec: &Map, key: &str) -> String {
    spec.get(key).map(|v| v.to_string()).unwrap_or_default()
}

/// Every list of a chart has one entry per point.
fn same_length(what: &str, lens: &[(&str, usize)]) -> RResult<()> {
    match lens.iter().find(|l| l.1 != lens[0].1) {
        Some((k, n)) => err(format!(
            "{what}: `{k}` has {n} entries but `{}` has {}",
            lens[0].0, lens[0].1
        )),
        None => Ok(()),
    }
}

/// The line chart's series `#{ label, x, y, style }`.
fn series(spec: &Map) -> RResult<Vec<Series>> {
    let list_of = spec
        .get("series")
        .and_then(|v| v.read_lock::<Array>().map(|a| a.clone()));
    let mut out = vec![];
    for s in list_of.unwrap_or_default() {
        let Some(m) = s.read_lock::<Map>().map(|m| m.clone()) else {
            return err("chart: each series is #{ label, x, y, style }".into());
        };
        let style = match m.get("style").map(|v| v.to_string()).as_deref() {
            Some("reference") => Style::Reference,
            Some("markers") => Style::Markers,
            _ => Style::Line,
        };
        let points = list(&m, "x", "chart series")?
            .into_iter()
            .zip(list(&m, "y", "chart series")?)
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        out.push(Series::new(text(&m, "label"), points, style));
    }
    Ok(out)
}

/// Registers the page functions; `include` reads files beside the study file in `dir`.
pub fn register(engine: &mut Engine, dir: PathBuf) {
    named(
        engine,
        "write",
        &["r: Results", "file: string", "text: string"],
        |r: &mut Results, file: &str, text: &str| -> RResult<()> {
            let p = r.page_path(file)?;
            std::fs::write(&p, text).or_else(|e| err(format!("{}: {e}", p.display())))
        },
    );
    named(
        engine,
        "chart",
        &["r: Results", "file: string", "spec: map"],
        |r: &mut Results, file: &str, spec: Map| -> RResult<()> {
            let s = series(&spec)?;
            let p = r.page_path(file)?;
            lines_png(&p, &text(&spec, "title"), (&text(&spec, "x"), &text(&spec, "y")), &s)
                .or_else(|e| err(e.to_string()))
        },
    );
    named(
        engine,
        "pareto_chart",
        &["r: Results", "file: string", "spec: map"],
        |r: &mut Results, file: &str, spec: Map| -> RResult<()> {
            let what = "pareto_chart";
            let (names, cost, error) = (
                labels(&spec, "labels", what)?,
                list(&spec, "cost", what)?,
                list(&spec, "error", what)?,
            );
            let lens = [("labels", names.len()), ("cost", cost.len()), ("error", error.len())];
            same_length(what, &lens)?;
            let trials: Vec<Trial> = (0..names.len())
                .map(|k| (names[k].clone(), cost[k], error[k]))
                .collect();
            let p = r.page_path(file)?;
            pareto_png(&p, &text(&spec, "title"), &text(&spec, "quantity"), &trials)
                .or_else(|e| err(e.to_string()))
        },
    );
    named(
        engine,
        "scatter",
        &["r: Results", "file: string", "spec: map"],
        |r: &mut Results, file: &str, spec: Map| -> RResult<()> {
            let what = "scatter";
            let (names, x, y) = (
                labels(&spec, "labels", what)?,
                list(&spec, "x", what)?,
                list(&spec, "y", what)?,
            );
            let hollow: Vec<bool> = match spec.get("hollow") {
                None => vec![false; names.len()],
                Some(v) => v
                    .read_lock::<Array>()
                    .map(|a| a.iter().map(|b| b.as_bool().unwrap_or(false)).collect())
                    .unwrap_or_default(),
            };
            let lens = [
                ("labels", names.len()),
                ("x", x.len()),
                ("y", y.len()),
                ("hollow", hollow.len()),
            ];
            same_length(what, &lens)?;
            let markers: Vec<Marker> = (0..names.len())
                .filter(|&k| x[k].is_finite() && y[k].is_finite())
                .map(|k| (names[k].clone(), x[k], y[k], !hollow[k]))
                .collect();
            let threshold = match spec.get("threshold") {
                None => None,
                Some(t) => {
                    let Some(m) = t.read_lock::<Map>().map(|m| m.clone()) else {
                        return err("scatter: `threshold` is #{ label, y }".into());
                    };
                    let y = floats(&vec![m.get("y").cloned().unwrap_or_default()], "scatter threshold y")?[0];
                    Some((text(&m, "label"), y))
                }
            };
            let p = r.page_path(file)?;
            let axes = (text(&spec, "x_axis"), text(&spec, "y_axis"));
            let t = threshold.as_ref().map(|(l, y)| (l.as_str(), *y));
            markers_png(&p, &text(&spec, "title"), (&axes.0, &axes.1), &markers, t)
                .or_else(|e| err(e.to_string()))
        },
    );
    for (name, sign) in [("fixed", false), ("signed", true)] {
        let sig = [
            "x: number",
            "decimals: int",
            "string",
        ];
        named(engine, name, &sig, move |x: Dynamic, d: i64| -> RResult<String> {
            let x = floats(&vec![x], name)?[0];
            Ok(fixed(x, d.clamp(0, 17) as usize, sign))
        });
    }
    named(
        engine,
        "include",
        &["file: string", "string"],
        move |file: &str| -> RResult<String> {
            let p = dir.join(file);
            std::fs::read_to_string(&p).or_else(|e| err(format!("{}: {e}", p.display())))
        },
    );
}

#[cfg(test)]
mod tests {
    use super::fixed;

    #[test]
    fn fixed_and_signed_numbers() {
        assert_eq!(fixed(1.25, 1, false), "1.2");
        assert_eq!(fixed(-0.04, 1, true), "-0.0");
        assert_eq!(fixed(3.0, 0, true), "+3");
        assert_eq!(fixed(69.96, 1, false), "70.0");
    }
}
