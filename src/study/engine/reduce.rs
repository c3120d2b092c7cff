//! The reducing half of a study file: `fn reduce(r)` reads the cases' results through
//! [`Results`] and writes tables, charts and a page with the helpers registered here.
use super::execute::CaseResult;
use rhai::{Array, Dynamic, Engine, EvalAltResult, Map};
use std::path::PathBuf;
use std::rc::Rc;

pub(super) type RResult<T> = std::result::Result<T, Box<EvalAltResult>>;

/// The cases' results, in the order they were declared, and the study's output folder.
#[derive(Clone)]
pub struct Results {
    pub cases: Rc<Vec<CaseResult>>,
    pub out: PathBuf,
    /// Where `write` and `chart` put their files: `out`, or `--pages DIR`.
    pub pages: PathBuf,
    /// The brackets of the study's bisections.
    pub brackets: Rc<Vec<super::bisect::Bracket>>,
    /// The recordings read so far, by case id.
    pub(super) recordings:
        Rc<std::cell::RefCell<std::collections::HashMap<String, Rc<crate::record::Recording>>>>,
}

pub(super) fn err<T>(msg: String) -> RResult<T> {
    Err(msg.into())
}

pub(super) fn floats(a: &Array, what: &str) -> RResult<Vec<f64>> {
    a.iter()
        .map(|v| {
            v.as_float()
                .or_else(|_| v.as_int().map(|i| i as f64))
                .or_else(|_| err(format!("{what}: `{v}` is not a number")))
        })
        .collect()
}

/// A map of named numbers, for results such as `#{ slope, intercept }`.
fn numbers<const N: usize>(pairs: [(&str, f64); N]) -> Map {
    pairs
        .into_iter()
        .map(|(k, v)| (k.into(), v.into()))
        .collect()
}

pub(super) fn to_array(v: impl IntoIterator<Item = f64>) -> Array {
    v.into_iter().map(Dynamic::from_float).collect()
}

impl Results {
    /// The results of `cases` (a study's so far), with its folder and brackets.
    pub fn new(
        cases: &[CaseResult],
        out: &std::path::Path,
        brackets: &[super::bisect::Bracket],
    ) -> Self {
        Results {
            cases: Rc::new(cases.to_vec()),
            out: out.to_path_buf(),
            pages: out.to_path_buf(),
            brackets: Rc::new(brackets.to_vec()),
            recordings: Default::default(),
        }
    }

    /// These results with their pages written into `pages` rather than the study's
    /// folder.
    pub fn with_pages(self, pages: &std::path::Path) -> Self {
        Results {
            pages: pages.to_path_buf(),
            ..self
        }
    }

    /// `file` in the pages' folder, its folders made.
    pub(super) fn page_path(&self, file: &str) -> RResult<PathBuf> {
        let p = self.pages.join(file);
        if let Some(dir) = p.parent() {
            std::fs::create_dir_all(dir).or_else(|e| err(format!("{}: {e}", dir.display())))?;
        }
        Ok(p)
    }

    /// A curve column of every case (an empty list for a case without it).
    pub(super) fn columns(&self, name: &str) -> RResult<Vec<Vec<f64>>> {
        let known = self.cases.iter().any(|c| {
            c.outcome
                .as_ref()
                .is_some_and(|o| o.header.iter().any(|h| h == name))
        });
        if !known && self.cases.iter().any(|c| c.outcome.is_some()) {
            let some = self.cases.iter().find_map(|c| c.outcome.as_ref());
            let names = some.map(|o| o.header.join(", ")).unwrap_or_default();
            return err(format!(
                "no run wrote a column `{name}` (they wrote: {names})"
            ));
        }
        Ok(self
            .cases
            .iter()
            .map(|c| {
                c.outcome
                    .as_ref()
                    .and_then(|o| o.column(name))
                    .unwrap_or_default()
            })
            .collect())
    }
}

/// A Markdown table from `[[header, values], …]`; numbers with four significant digits.
pub fn markdown_table(columns: &Array) -> RResult<String> {
    let mut heads = vec![];
    let mut cells: Vec<Vec<String>> = vec![];
    for c in columns {
        let pair = c
            .read_lock::<Array>()
            .map(|a| a.clone())
            .unwrap_or_default();
        let (Some(h), Some(v)) = (pair.first(), pair.get(1)) else {
            return err("table: give [[header, values], …]".into());
        };
        heads.push(h.to_string());
        let values = v
            .read_lock::<Array>()
            .map(|a| a.clone())
            .unwrap_or_default();
        cells.push(
            values
                .iter()
                .map(|x| match x.as_float() {
                    Ok(f) if f.is_nan() => "–".to_string(),
                    Ok(f) => four_digits(f),
                    Err(_) => x.to_string(),
                })
                .collect(),
        );
    }
    let rows = cells.iter().map(Vec::len).max().unwrap_or(0);
    let mut out = format!(
        "| {} |\n|{}\n",
        heads.join(" | "),
        "---|".repeat(heads.len())
    );
    for k in 0..rows {
        let row: Vec<&str> = cells
            .iter()
            .map(|c| c.get(k).map_or("", |s| s.as_str()))
            .collect();
        out += &format!("| {} |\n", row.join(" | "));
    }
    Ok(out)
}

/// `f` with four significant digits, in scientific notation outside 10⁻³…10⁶.
fn four_digits(f: f64) -> String {
    significant(f, 4)
}

/// `f` with `n` significant digits (at least 1), in scientific notation outside
/// 10⁻³…10⁶.
pub fn significant(f: f64, n: usize) -> String {
    let (mag, n) = (f.abs(), n.max(1));
    if f == 0.0 || !f.is_finite() {
        format!("{f}")
    } else if !(1e-3..1e6).contains(&mag) {
        format!("{f:.*e}", n - 1)
    } else {
        let decimals = (n as i32 - 1 - mag.log10().floor() as i32).max(0) as usize;
        format!("{f:.decimals$}")
    }
}

/// The least-squares line through `(x, y)`: `#{ slope, intercept }`.
pub fn fit_line(x: &[f64], y: &[f64]) -> Option<(f64, f64)> {
    let n = x.len().min(y.len()) as f64;
    if n < 2.0 {
        return None;
    }
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    (sxx > 0.0).then(|| (sxy / sxx, my - sxy / sxx * mx))
}

/// Richardson's extrapolation of values `f` on three meshes of sizes `h` (any order) with
/// a constant refinement ratio `r = h₁/h₂ = h₂/h₃`: the observed order and the limit
///
/// ```text
/// p = ln((f₁ − f₂)/(f₂ − f₃)) / ln r,    f₀ = f₃ + (f₃ − f₂)/(r^p − 1)
/// ```
///
/// `Err` when it does not apply: sizes not in a constant ratio (within 1 %), or values
/// that do not converge monotonically (the differences change sign or grow).
pub fn richardson(h: &[f64], f: &[f64]) -> std::result::Result<(f64, f64), String> {
    if h.len() != 3 || f.len() != 3 {
        return Err("richardson: give three mesh sizes and three values".into());
    }
    let mut k = [0, 1, 2];
    k.sort_by(|&a, &b| h[b].total_cmp(&h[a]));
    let (h, f) = (k.map(|i| h[i]), k.map(|i| f[i]));
    let r = h[0] / h[1];
    if !(r > 1.0) || ((h[1] / h[2]) / r - 1.0).abs() > 0.01 {
        return Err(format!(
            "richardson: the sizes {h:?} are not refined by a constant ratio"
        ));
    }
    let (d1, d2) = (f[0] - f[1], f[1] - f[2]);
    if d1 == 0.0 || d2 == 0.0 || d1.signum() != d2.signum() || d2.abs() >= d1.abs() {
        return Err(format!(
            "richardson: the values {f:?} do not converge monotonically (differences {d1:.4e}, {d2:.4e})"
        ));
    }
    let p = (d1 / d2).ln() / r.ln();
    Ok((p, f[2] + (f[2] - f[1]) / (r.powf(p) - 1.0)))
}

/// Registers the reduction's functions.
pub fn register(engine: &mut Engine) {
    use crate::script::named;
    engine.register_type_with_name::<Results>("Results");
    named(engine, "len", &["r: Results", "int"], |r: &mut Results| {
        r.cases.len() as i64
    });
    named(
        engine,
        "param",
        &["r: Results", "name: string", "array"],
        |r: &mut Results, name: &str| -> RResult<Array> {
            let e = Engine::new();
            r.cases
                .iter()
                .map(|c| match c.case.params.iter().find(|(k, _)| k == name) {
                    Some((_, v)) => e
                        .eval_expression::<Dynamic>(v)
                        .or_else(|_| Ok(v.clone().into())),
                    None => err(format!("no case sets the parameter `{name}`")),
                })
                .collect()
        },
    );
    named(
        engine,
        "scene",
        &["r: Results", "array"],
        |r: &mut Results| -> Array {
            r.cases
                .iter()
                .map(|c| {
                    let stem = c.case.scene.file_stem().unwrap_or_default();
                    Dynamic::from(stem.to_string_lossy().to_string())
                })
                .collect()
        },
    );
    named(
        engine,
        "id",
        &["r: Results", "array"],
        |r: &mut Results| -> Array {
            r.cases
                .iter()
                .map(|c| Dynamic::from(c.id.clone()))
                .collect()
        },
    );
    named(
        engine,
        "sets",
        &["r: Results", "array"],
        |r: &mut Results| -> Array {
            let text = |c: &CaseResult| {
                let sets: Vec<String> = c
                    .case
                    .scene_params()
                    .iter()
                    .map(|(k, v)| format!("--set {k}={v}"))
                    .collect();
                sets.join(" ")
            };
            r.cases.iter().map(|c| Dynamic::from(text(c))).collect()
        },
    );
    named(
        engine,
        "state",
        &["r: Results", "array"],
        |r: &mut Results| -> Array {
            r.cases
                .iter()
                .map(|c| Dynamic::from(c.state.clone()))
                .collect()
        },
    );
    named(
        engine,
        "wall_time",
        &["r: Results", "array"],
        |r: &mut Results| -> Array {
            to_array(
                r.cases
                    .iter()
                    .map(|c| c.outcome.as_ref().map_or(f64::NAN, |o| o.wall_time)),
            )
        },
    );
    named(
        engine,
        "peak",
        &["r: Results", "column: string", "array"],
        |r: &mut Results, name: &str| -> RResult<Array> {
            let cols = r.columns(name)?;
            Ok(to_array(cols.iter().map(|v| {
                crate::sim::peak::largest(v).map_or(f64::NAN, |k| v[k])
            })))
        },
    );
    named(
        engine,
        "column",
        &["r: Results", "case: int", "column: string", "array"],
        |r: &mut Results, k: i64, name: &str| -> RResult<Array> {
            let cols = r.columns(name)?;
            match cols.get(k as usize) {
                Some(v) => Ok(to_array(v.iter().copied())),
                None => err(format!("case {k}: the study has {} cases", cols.len())),
            }
        },
    );
    named(
        engine,
        "table",
        &["columns: array", "string"],
        |c: Array| markdown_table(&c),
    );
    named(
        engine,
        "fit_line",
        &["x: array", "y: array", "map"],
        |x: Array, y: Array| -> RResult<Map> {
            let (x, y) = (floats(&x, "fit_line x")?, floats(&y, "fit_line y")?);
            let Some((slope, intercept)) = fit_line(&x, &y) else {
                return err("fit_line: needs two points or more with distinct x".into());
            };
            Ok(numbers([("slope", slope), ("intercept", intercept)]))
        },
    );
    named(
        engine,
        "fit_lognormal",
        &["intensity: array", "collapsed: array", "map"],
        |x: Array, y: Array| -> RResult<Map> {
            let x = floats(&x, "fit_lognormal intensity")?;
            let y: Vec<bool> = y
                .iter()
                .map(|v| {
                    v.as_bool()
                        .or_else(|_| err(format!("fit_lognormal: `{v}` is not true or false")))
                })
                .collect::<RResult<_>>()?;
            let f = super::fit::fit_lognormal(&x, &y)?;
            let se = f.cov[0][0].sqrt();
            Ok(numbers([
                ("median", f.median),
                ("beta", f.beta),
                ("median_lo", (f.median.ln() - 1.96 * se).exp()),
                ("median_hi", (f.median.ln() + 1.96 * se).exp()),
                ("beta_se", f.cov[1][1].sqrt()),
                ("var_ln_median", f.cov[0][0]),
                ("cov_ln_median_beta", f.cov[0][1]),
                ("var_beta", f.cov[1][1]),
            ]))
        },
    );
    named(
        engine,
        "fragility",
        &["fit: map", "intensity: array", "map"],
        |m: Map, x: Array| -> RResult<Map> {
            let get = |k: &str| -> RResult<f64> {
                let v = m.get(k).cloned().unwrap_or(Dynamic::UNIT);
                Ok(floats(&vec![v], &format!("fragility: the fit's `{k}`"))?[0])
            };
            let (c01, c11) = (get("cov_ln_median_beta")?, get("var_beta")?);
            let f = super::fit::Fragility {
                median: get("median")?,
                beta: get("beta")?,
                cov: [[get("var_ln_median")?, c01], [c01, c11]],
            };
            let x = floats(&x, "fragility intensity")?;
            let (mut p, mut lo, mut hi) = (Array::new(), Array::new(), Array::new());
            for &v in &x {
                let (l, h) = f.band(v, 1.96);
                p.push(f.probability(v).into());
                lo.push(l.into());
                hi.push(h.into());
            }
            let mut out = Map::new();
            out.insert("p".into(), p.into());
            out.insert("lo".into(), lo.into());
            out.insert("hi".into(), hi.into());
            Ok(out)
        },
    );
    named(
        engine,
        "sig",
        &["x: number", "digits: int", "string"],
        |x: Dynamic, n: i64| -> RResult<String> {
            let x = floats(&vec![x], "sig")?[0];
            Ok(significant(x, n.max(1) as usize))
        },
    );
    named(
        engine,
        "bracket",
        &["r: Results", "param: string", "map"],
        |r: &mut Results, name: &str| -> RResult<Map> {
            let Some(b) = r.brackets.iter().find(|b| b.param == name) else {
                return err(format!("no bisection on `{name}`"));
            };
            Ok(numbers([("fails", b.fails), ("holds", b.holds)]))
        },
    );
    named(
        engine,
        "richardson",
        &["h: array", "values: array", "map"],
        |h: Array, f: Array| -> RResult<Map> {
            let (h, f) = (
                floats(&h, "richardson h")?,
                floats(&f, "richardson values")?,
            );
            let (order, limit) = richardson(&h, &f)?;
            Ok(numbers([("order", order), ("limit", limit)]))
        },
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_through_points_on_a_line() {
        let x = [0.0, 1.0, 2.0, 4.0];
        let y: Vec<f64> = x.iter().map(|x| 3.0 * x - 1.5).collect();
        let (a, b) = fit_line(&x, &y).unwrap();
        assert!((a - 3.0).abs() < 1e-12 && (b + 1.5).abs() < 1e-12);
        assert!(fit_line(&[1.0, 1.0], &[0.0, 2.0]).is_none());
    }

    /// f = 2 + 3 h² on h = 0.4, 0.2, 0.1 (given out of order): order 2, limit 2; values
    /// that oscillate or sizes out of ratio are refused.
    #[test]
    fn richardson_finds_the_order_and_the_limit() {
        let h = [0.1, 0.4, 0.2];
        let f: Vec<f64> = h.iter().map(|h| 2.0 + 3.0 * h * h).collect();
        let (p, f0) = richardson(&h, &f).unwrap();
        assert!(
            (p - 2.0).abs() < 1e-9 && (f0 - 2.0).abs() < 1e-9,
            "{p} {f0}"
        );
        assert!(richardson(&h, &[1.0, 2.0, 1.5])
            .unwrap_err()
            .contains("monotonically"));
        assert!(richardson(&[0.4, 0.2, 0.15], &f)
            .unwrap_err()
            .contains("constant ratio"));
    }

    #[test]
    fn a_markdown_table_of_columns() {
        let col =
            |h: &str, v: Vec<Dynamic>| Dynamic::from_array(vec![h.into(), Dynamic::from_array(v)]);
        let t = markdown_table(&vec![
            col("case", vec!["a".into(), "b".into()]),
            col("peak (kN)", vec![70.04123.into(), f64::NAN.into()]),
        ])
        .unwrap();
        assert_eq!(
            t,
            "| case | peak (kN) |\n|---|---|\n| a | 70.04 |\n| b | – |\n"
        );
    }
}
