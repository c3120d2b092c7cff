//! What a reduction writes: text files, line charts, Pareto and scatter charts, numbers
//! as text, and text kept beside the study file.
use super::reduce::{err, floats, RResult, Results};
use crate::output::{comparison_png, markers_png, pareto_png, Band, Curve, Marker, Trial};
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

/// A CSV file's columns by name (`#` lines are comments): a column of numbers where
/// every cell is one, else of text.
fn read_columns(path: &std::path::Path) -> RResult<Map> {
    type Row = std::collections::BTreeMap<String, String>;
    let rows: Vec<Row> =
        crate::output::table::read_records(path).or_else(|e| err(e.to_string()))?;
    let mut out = Map::new();
    for name in rows
        .first()
        .map(|r| r.keys().cloned().collect::<Vec<_>>())
        .unwrap_or_default()
    {
        let cells: Vec<&str> = rows.iter().map(|r| r[&name].as_str()).collect();
        let numbers: Option<Vec<f64>> = cells.iter().map(|c| c.parse().ok()).collect();
        let column: Array = match numbers {
            Some(v) => v.into_iter().map(Dynamic::from_float).collect(),
            None => cells.iter().map(|c| Dynamic::from(c.to_string())).collect(),
        };
        out.insert(name.into(), column.into());
    }
    Ok(out)
}

/// The comparison chart's curves `#{ label, x, y }` and bands `#{ label, low, high }`.
fn curves_and_bands(spec: &Map) -> RResult<(Vec<Curve>, Vec<Band>)> {
    let maps = |key: &str| -> RResult<Vec<Map>> {
        let a = spec
            .get(key)
            .and_then(|v| v.read_lock::<Array>().map(|a| a.clone()))
            .unwrap_or_default();
        a.iter()
            .map(|v| match v.read_lock::<Map>() {
                Some(m) => Ok(m.clone()),
                None => err(format!("compare_chart: each of `{key}` is a map")),
            })
            .collect()
    };
    let mut curves = vec![];
    for m in maps("curves")? {
        let (x, y) = (
            list(&m, "x", "compare_chart curve")?,
            list(&m, "y", "compare_chart curve")?,
        );
        let pts = x
            .into_iter()
            .zip(y)
            .filter(|p| p.0.is_finite() && p.1.is_finite());
        curves.push((text(&m, "label"), pts.collect()));
    }
    let mut bands = vec![];
    for m in maps("bands")? {
        let v = |k: &str| -> RResult<f64> {
            floats(
                &vec![m.get(k).cloned().unwrap_or_default()],
                &format!("compare_chart band {k}"),
            )
            .map(|v| v[0])
        };
        bands.push((text(&m, "label"), v("low")?, v("high")?));
    }
    Ok((curves, bands))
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
            lines_png(
                &p,
                &text(&spec, "title"),
                (&text(&spec, "x"), &text(&spec, "y")),
                &s,
            )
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
            let lens = [
                ("labels", names.len()),
                ("cost", cost.len()),
                ("error", error.len()),
            ];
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
                    let y = floats(
                        &vec![m.get("y").cloned().unwrap_or_default()],
                        "scatter threshold y",
                    )?[0];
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
        let sig = ["x: number", "decimals: int", "string"];
        named(
            engine,
            name,
            &sig,
            move |x: Dynamic, d: i64| -> RResult<String> {
                let x = floats(&vec![x], name)?[0];
                Ok(fixed(x, d.clamp(0, 17) as usize, sign))
            },
        );
    }
    named(
        engine,
        "compare_chart",
        &["r: Results", "file: string", "spec: map"],
        |r: &mut Results, file: &str, spec: Map| -> RResult<()> {
            let (curves, bands) = curves_and_bands(&spec)?;
            let p = r.page_path(file)?;
            let axes = (text(&spec, "x"), text(&spec, "y"));
            comparison_png(
                &p,
                &text(&spec, "title"),
                (&axes.0, &axes.1),
                &curves,
                &bands,
            )
            .or_else(|e| err(e.to_string()))
        },
    );
    let d = dir.clone();
    named(
        engine,
        "read_table",
        &["file: string", "map"],
        move |file: &str| -> RResult<Map> { read_columns(&d.join(file)) },
    );
    named(
        engine,
        "join",
        &["list: array", "separator: string", "string"],
        |list: Array, sep: &str| -> String {
            let texts: Vec<String> = list.iter().map(|v| v.to_string()).collect();
            texts.join(sep)
        },
    );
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
    use super::{fixed, read_columns};
    use std::path::Path;

    fn shipped(file: &str) -> rhai::Map {
        read_columns(
            &Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("tests/data")
                .join(file),
        )
        .unwrap()
    }

    fn numbers(m: &rhai::Map, key: &str) -> Vec<f64> {
        let a = m[key].clone().into_array().unwrap();
        a.iter().map(|v| v.as_float().unwrap()).collect()
    }

    /// The shipped references (studies/validation.rhai reads them): the test peaks of the
    /// paper's walls, each inside its own band, each with a note on how reliable it is.
    #[test]
    fn shipped_references_hold_the_test_peaks() {
        let t = shipped("validation_peaks.csv");
        let text = |k: &str| -> Vec<String> {
            let a = t[k].clone().into_array().unwrap();
            a.iter().map(|v| v.to_string()).collect()
        };
        let (wall, source, note) = (text("wall"), text("source"), text("reliability"));
        let (peak, low, high) = (
            numbers(&t, "peak_kN"),
            numbers(&t, "low_kN"),
            numbers(&t, "high_kN"),
        );
        let find = |w: &str| {
            (0..wall.len())
                .find(|&i| wall[i] == w && source[i] == "experiment")
                .unwrap()
        };
        assert_eq!(peak[find("J4D")], 50.0);
        assert_eq!(peak[find("J7D")], 145.0);
        for i in 0..wall.len() {
            assert!(low[i] <= peak[i] && peak[i] <= high[i], "row {i}");
            assert!(
                !note[i].is_empty(),
                "{} {} has no reliability note",
                wall[i],
                source[i]
            );
        }
    }

    /// The peer's J4D curves (OOFEM): the peaks its README states.
    #[test]
    fn peer_peaks_are_those_of_its_readme() {
        let peak = |file: &str| {
            let t = shipped(&format!("peer-oofem-j4d/{file}"));
            let (d, f) = (numbers(&t, "displacement_mm"), numbers(&t, "force_kN"));
            let k = (0..f.len()).max_by(|&a, &b| f[a].total_cmp(&f[b])).unwrap();
            (f[k], d[k], *f.last().unwrap(), *d.last().unwrap())
        };
        let (f, d, _, _) = peak("free_set_L.csv");
        assert!(
            (f - 32.8).abs() < 0.05 && (d - 0.88).abs() < 0.05,
            "{f} {d}"
        );
        let (f, d, _, _) = peak("held_set_L_units_uncracked.csv");
        assert!((f - 73.1).abs() < 0.05 && (d - 4.8).abs() < 0.1, "{f} {d}");
        let (_, _, f, d) = peak("held_set_L.csv");
        assert!(
            (f - 50.5).abs() < 0.05 && (d - 1.17).abs() < 0.01,
            "{f} {d}"
        );
    }

    /// Comments, quoted cells and text columns; a column with one non-number is text.
    #[test]
    fn a_table_with_comments_quotes_and_text() {
        let dir = std::env::temp_dir().join(format!("fdem-table-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("t.csv");
        std::fs::write(
            &p,
            "# a comment\nwall,peak_kN,note\n X , 12.5,\"quoted, with a comma\"\nY,lots,n\n",
        )
        .unwrap();
        let t = read_columns(&p).unwrap();
        assert_eq!(t["wall"].clone().into_array().unwrap()[0].to_string(), "X");
        assert_eq!(
            t["note"].clone().into_array().unwrap()[0].to_string(),
            "quoted, with a comma"
        );
        assert!(t["peak_kN"].clone().into_array().unwrap()[0].is_string());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn fixed_and_signed_numbers() {
        assert_eq!(fixed(1.25, 1, false), "1.2");
        assert_eq!(fixed(-0.04, 1, true), "-0.0");
        assert_eq!(fixed(3.0, 0, true), "+3");
        assert_eq!(fixed(69.96, 1, false), "70.0");
    }
}
