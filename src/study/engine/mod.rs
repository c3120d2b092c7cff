//! Studies as scripts: a study file declares its cases, fdem runs them (in parallel, each
//! in its own folder), writes `results.csv`, and hands the results to the file's
//! `reduce(r)` for its tables, charts and page.
mod bisect;
mod curves;
mod declare;
mod execute;
mod fit;
mod pages;
mod recordings;
mod reduce;

pub use bisect::{BisectSpec, Bracket};
pub use curves::{pareto_front, ringing};
pub use declare::{literal, CaseSpec, Study, StudyBuilder, StudySpec, MAX_CASES};
pub use execute::{
    case_dir, finished, run_case, run_cases, write_results, CaseResult, ExecOptions, Executor,
};
pub use fit::{fit_lognormal, normal_cdf, Fragility};
pub use reduce::{fit_line, markdown_table, richardson, Results};

use crate::error::{FdemError, Result};
use rhai::{Dynamic, Engine, Map, Scope, AST};
use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::rc::Rc;

/// How `fdem study` runs a study file.
#[derive(Clone, Debug)]
pub struct StudyOptions {
    pub out: PathBuf,
    pub exec: ExecOptions,
    /// `--set name=value`: values the study file reads with `param(name, default)`.
    pub params: Vec<(String, String)>,
    /// Allow more than [`MAX_CASES`] cases.
    pub yes: bool,
    /// Where the reduction's `write` and `chart` go (default: `out`).
    pub pages: Option<PathBuf>,
}

/// What a study left: its results in the declared order (bisections last), and the
/// brackets its bisections ended with.
pub struct StudyReport {
    pub results: Vec<CaseResult>,
    pub brackets: Vec<Bracket>,
    pub out: PathBuf,
}

/// A study file evaluated up to its declarations: the engine and AST (for `reduce`) and
/// the declared cases.
struct Declared {
    engine: Engine,
    scope: Scope<'static>,
    ast: AST,
    spec: StudySpec,
    /// Each study's bisections, with the study they run on.
    bisections: Vec<(StudyBuilder, BisectSpec)>,
    /// Each study's `after` functions, with the study whose cases they declare.
    afters: Vec<(StudyBuilder, rhai::FnPtr)>,
    file: String,
}

fn script_error(file: &str) -> impl Fn(Box<rhai::EvalAltResult>) -> FdemError + '_ {
    move |e| crate::script::script_error(&e, file)
}

/// The study functions: `study(scene)`, its `set`, `grid` and `add`, and `param`.
fn register_declaring(
    engine: &mut Engine,
    dir: PathBuf,
    studies: Rc<RefCell<Vec<Study>>>,
    params: Rc<RefCell<Map>>,
    limit: usize,
) {
    use crate::script::named;
    type R<T> = std::result::Result<T, Box<rhai::EvalAltResult>>;
    engine.register_type_with_name::<Study>("Study");
    named(
        engine,
        "study",
        &["scene: string", "Study"],
        move |scene: &str| -> R<Study> {
            let path = declare::scene_path(&dir, scene).map_err(|e| e.to_string())?;
            let s = Study(Rc::new(RefCell::new(StudyBuilder::new(path))));
            studies.borrow_mut().push(s.clone());
            Ok(s)
        },
    );
    named(
        engine,
        "set",
        &["study: Study", "name: string", "value: value"],
        |s: &mut Study, name: &str, v: Dynamic| -> R<()> { Ok(s.0.borrow_mut().set(name, &v)?) },
    );
    named(
        engine,
        "add",
        &["study: Study", "values: map"],
        |s: &mut Study, m: Map| -> R<()> { Ok(s.0.borrow_mut().case(&m)?) },
    );
    named(
        engine,
        "bisect",
        &["study: Study", "spec: map"],
        |s: &mut Study, m: Map| -> R<()> {
            let b = bisect::BisectSpec::parse(&m)?;
            s.0.borrow_mut().bisections.push(b);
            Ok(())
        },
    );
    named(
        engine,
        "after",
        &["study: Study", "declare: Fn"],
        |s: &mut Study, f: rhai::FnPtr| {
            s.0.borrow_mut().afters.push(f);
        },
    );
    named(
        engine,
        "grid",
        &["study: Study", "axes: map"],
        move |s: &mut Study, m: Map| -> R<()> { Ok(s.0.borrow_mut().grid(&m, limit)?) },
    );
    named(
        engine,
        "sample",
        &["study: Study", "n: int", "seed: int", "ranges: map"],
        move |s: &mut Study, n: i64, seed: i64, m: Map| -> R<()> {
            if n < 1 {
                return Err(format!("sample: n = {n} must be at least 1").into());
            }
            Ok(s.0
                .borrow_mut()
                .sample(n as usize, seed as u64, &m, limit)?)
        },
    );
    named(
        engine,
        "param",
        &["name: string", "default: value", "value"],
        move |name: &str, d: Dynamic| -> Dynamic {
            params.borrow().get(name).cloned().unwrap_or(d)
        },
    );
}

/// What each study function does, with an example (for `fdem api`).
pub const STUDY_DOCS: &[(&str, &str)] = &[
    ("study", "A study of a scene script (its path relative to the study file): the cases declared on it run that script with their values for its `param(name, default)` calls. `let st = study(\"../scripts/j4d.rhai\");`"),
    ("grid", "Declares the product of the value lists (keys by name, the first varying slowest): one case per combination. At most 10,000 cases without `--yes`. `st.grid(#{ vertical: [0.3*MPa, 0.6*MPa], mesh: [[6, 3], [12, 6]] })`"),
    ("sample", "Declares `n` cases with values drawn uniformly from the ranges `[low, high]` (keys by name) from `seed`: the same seed gives the same cases. `st.sample(50, 7, #{ friction: [0.5, 0.8], vertical: [50*kN, 150*kN] })`"),
    ("bisect", "Declares a bisection on one parameter, run after the other cases: `param`, `low`, `high` (one fails, the other holds), `rounds`, and `holds`, a function of one case's results that says whether it holds; each round runs the middle of the bracket. `st.bisect(#{ param: \"thickness\", low: 0.09, high: 0.13, rounds: 6, holds: |r| r.peak(\"crown_drop_m\")[0].abs() < 0.02 })`"),
    ("after", "Declares more cases from the results of those before (the study's declared cases and bisections), run last: a function of the results `r` that returns a list of cases (maps of values; the study's shared values fill in the rest). `st.after(|r| [#{ dt: 2.0 * r.summary(\"dt_crit_s\")[0] }])`"),
    ("bracket", "The bracket a bisection on `param` ended with: `#{ fails, holds }`. `r.bracket(\"thickness\").holds`"),
    ("add", "Declares one case with these values; a name starting with `_` is a label the study reads (`r.param(\"_label\")`) but the scene does not get, and not part of the case's id. `st.add(#{ law: \"linear\", _label: \"linear law\" })`"),
    ("set", "A value every case of the study gets unless it sets its own (with no case declared: one case). `st.set(\"push\", 10*mm)`"),
    ("param", "In a study file: a value given with `fdem study FILE --set name=value`, or `default`; on the results `r`: every case's value of a parameter. `let n = param(\"n\", 4);`"),
    ("len", "Number of cases. `r.len()`"),
    ("id", "Each case's id, the name of its folder under `cases/`. `r.id()[0]`"),
    ("sets", "Each case's scene values as `--set name=value` text (labels left out), for a table of runs. `r.sets()`"),
    ("scene", "Each case's scene, by its file's stem. `r.scene()`"),
    ("state", "Each case's end: `completed`, `stopped`, `unstable` or `error` (its message is in results.csv). `r.state()`"),
    ("wall_time", "Each case's wall time (s). `r.wall_time()`"),
    ("peak", "Each case's value of largest magnitude of a curve column (NaN for a case without it). `r.peak(\"force_N\")`"),
    ("smoothed_peak", "Each case's peak of a force column averaged over ±0.125 mm of a displacement column (m), as the validation page reports peaks. `r.smoothed_peak(\"force_N\", \"displacement_m\")`"),
    ("smoothed_peak_at", "Where each case's smoothed peak is: the displacement (m) of its row. `r.smoothed_peak_at(\"force_N\", \"displacement_m\")`"),
    ("value_near", "Each case's value of a column at the row whose `key` column is nearest to a value (the first of equal ones; NaN without rows): the beam's reaction at a displacement, the displacement at a force. `r.value_near(\"vertical_N\", \"displacement_m\", 4*mm)`"),
    ("value_at", "Each case's force column averaged over ±0.125 mm of a displacement column (m) at the row nearest to a displacement (m): a point of the curve rather than its peak (NaN for a case that stopped short of it). `r.value_at(\"force_N\", \"displacement_m\", 2*mm)`"),
    ("ringing", "Each case's ringing of a force column in one phase (by its number, from 0): the RMS of its departure from the ±0.125 mm average over that average's largest value (%). `r.ringing(\"force_N\", \"displacement_m\", 1)`"),
    ("summary", "Each case's value of its summary.json by key, or a dotted path inside (`()` for a case without it): Δt (`dt_s`), `dt_over_dt_crit`, `dt_limited_by`, `energy_balance_error`, `warnings` (a list), `broken_crack_elements`, … `r.summary(\"energy_balance_error\")`"),
    ("kinetic_ratio", "Each case's median over the rows of one phase (by its number, from 0) of kinetic energy over stored energy (strain and joint work), the quantity of the inertia warning. `r.kinetic_ratio(1)`"),
    ("pareto", "Which points are on the Pareto front of cost against error (both to be small): `true` where no other point is as cheap and as accurate and better in one. `pareto(r.wall_time(), errors)`"),
    ("column", "One case's curve column (case by its index, from 0). `r.column(0, \"displacement_m\")`"),
    ("pareto_chart", "Draws error against cost on log axes with the Pareto front joined and its points labelled: `title`, `quantity` (what the error is of), and per point `labels`, `cost` (wall time, s) and `error` (%). `r.pareto_chart(\"img/front.png\", #{ title: \"J4D\", quantity: \"peak\", labels: names, cost: r.wall_time(), error: errors })`"),
    ("scatter", "Draws labelled points on linear axes: `title`, `x_axis`, `y_axis`, per point `labels`, `x`, `y` and, if given, `hollow` (`true` for a point drawn open, a run that failed); `threshold: #{ label, y }` adds a horizontal line. `r.scatter(\"dt.png\", #{ title: \"error\", x_axis: \"dt / dt_crit\", y_axis: \"%\", labels: names, x: ratio, y: errors, hollow: failed })`"),
    ("fixed", "A number as text with this many decimals. `fixed(69.96, 1)`"),
    ("signed", "A number as text with this many decimals and its sign, `+` too. `signed(1.5, 1) + \" %\"`"),
    ("compare_chart", "Draws curves over shaded horizontal bands (reference values known as a range): `title`, `x`, `y` (axis labels), `curves: [#{ label, x, y }]`, `bands: [#{ label, low, high }]`. `r.compare_chart(\"j4d.png\", #{ title: \"J4D\", x: \"δ (mm)\", y: \"H (kN)\", curves: [#{ label: \"fdem\", x: d, y: f }], bands: [#{ label: \"test\", low: 45.0, high: 55.0 }] })`"),
    ("read_table", "A CSV file beside the study file (reference data), as a map of its columns by name: numbers where every cell is one, else text; `#` lines are comments. `read_table(\"../tests/data/validation_peaks.csv\").peak_kN`"),
    ("crack_sequence", "Case `k`'s crack elements by kind (`crack through a unit`, `bottom bed joint` and `top bed joint` against the blocks named `base` and `beam`, `interior bed joint`, `head joint`) in the order the first of each broke, with the top displacement then: `[#{ kind, at_m }]`, from its recording (a case declared with `_record: true`). `r.crack_sequence(0)[0].kind`"),
    ("render", "Draws case `k`'s recorded frame nearest to a top displacement (m), or its last frame, as a PNG (broken crack elements red, damaged orange); with a map, `at_m` (optional) and `colour` (`blocks`, `displacement`, `velocity` or `fidelity`: each block's at that frame). `r.render(0, \"after_peak.png\", 4.4*mm)`"),
    ("join", "The texts of a list joined by a separator. `join([\"a\", \"b\"], \", then \")`"),
    ("include", "The text of a file beside the study file (hand-written notes for its page). `include(\"notes.md\")`"),
    ("sig", "A number as text with `digits` significant digits. `sig(0.1096875, 3)`"),
    ("table", "A Markdown table from `[[header, values], …]`, numbers to four significant digits. `table([[\"mu\", r.param(\"mu\")], [\"peak (kN)\", peaks]])`"),
    ("fit_line", "The least-squares line through the points: `#{ slope, intercept }`. `fit_line(x, y).slope`"),
    ("fit_lognormal", "The lognormal fragility curve of collapse (`true`) / no-collapse outcomes at positive intensities (PGA, scale factor) by maximum likelihood: `#{ median, beta }` of P(collapse | x) = Φ(ln(x/median)/beta), with the 95 % interval of the median (`median_lo`, `median_hi`), `beta_se`, and the covariance of (ln median, beta) from the observed information (`var_ln_median`, `cov_ln_median_beta`, `var_beta`); an error when every collapse lies above every survival (no maximum). `fit_lognormal(r.param(\"pga\"), collapsed).median`"),
    ("fragility", "A fitted fragility curve at intensities `x`: `#{ p, lo, hi }`, the probability of collapse and its 95 % band: the least and largest probability over the 95 % confidence ellipse of (ln median, ln beta) (the delta method where that is linear; bounded by 0 and 1 when beta is uncertain). `fragility(fit, [0.2, 0.4, 0.8])`"),
    ("richardson", "Richardson's extrapolation from three mesh sizes refined by a constant ratio and their values: `#{ order, limit }` (p = ln((f₁ − f₂)/(f₂ − f₃))/ln r, f₀ = f₃ + (f₃ − f₂)/(rᵖ − 1)); an error where it does not apply (values that do not converge monotonically). `richardson([40*mm, 20*mm, 10*mm], peaks).limit`"),
    ("write", "Writes text into a file of the study's output folder (or of `--pages DIR`), making its folders. `r.write(\"page.md\", \"# Envelope\\n\" + t)`"),
    ("chart", "Draws a PNG into the study's output folder (or `--pages DIR`): `title`, `x`, `y` (axis labels) and `series: [#{ label, x, y, style }]`, style `line`, `reference` (dashed) or `markers`. `r.chart(\"peaks.png\", #{ title: \"peak\", x: \"σ (MPa)\", y: \"H (kN)\", series: [#{ label: \"fdem\", x: s, y: h, style: \"markers\" }] })`"),
];

/// The study functions' reference as Markdown: signatures from the registered functions.
pub fn study_markdown() -> String {
    let mut engine = Engine::new();
    let none = Rc::new(RefCell::new(vec![]));
    register_declaring(
        &mut engine,
        PathBuf::from("."),
        none,
        Default::default(),
        MAX_CASES,
    );
    reduce::register(&mut engine);
    curves::register(&mut engine);
    pages::register(&mut engine, PathBuf::from("."));
    recordings::register(&mut engine);
    let sigs = engine.gen_fn_signatures(false);
    let mut out = String::from(
        "## Study files\n\n`fdem study FILE.rhai [--out DIR] [--jobs N] [--reuse] [--set k=v] [--yes]` (docs/studies.md). \
         The file's top level declares cases on `study(scene)`; after they ran, its `fn reduce(r)` (if any) gets their results `r`.\n\n",
    );
    for (name, doc) in STUDY_DOCS {
        let mut own: Vec<String> = sigs
            .iter()
            .filter(|s| s.split('(').next() == Some(name))
            .map(|s| {
                s.replace("fdem::study::engine::declare::", "")
                    .replace("fdem::study::engine::reduce::", "")
            })
            .collect();
        own.sort();
        out += &format!("### `{name}`\n\n");
        for s in own {
            out += &format!("- `{}`\n", crate::script::readable(&s));
        }
        let (text, example) = doc
            .rsplit_once(" `")
            .map(|(t, e)| (t, format!("`{e}")))
            .unwrap_or((doc, String::new()));
        out += &format!("\n{text}\n\nExample: {example}\n\n");
    }
    out
}

/// Evaluates the study file's top level: its declarations.
fn declare(path: &Path, opts: &StudyOptions) -> Result<Declared> {
    let file = path.display().to_string();
    let source = std::fs::read_to_string(path).map_err(|source| FdemError::Io {
        path: file.clone(),
        source,
    })?;
    let mut engine = Engine::new();
    engine.set_max_operations(
        crate::script::MAX_OPERATIONS.load(std::sync::atomic::Ordering::Relaxed),
    );
    let studies = Rc::new(RefCell::new(vec![]));
    let params = Rc::new(RefCell::new(Map::new()));
    let dir = path.parent().unwrap_or(Path::new(".")).to_path_buf();
    let limit = if opts.yes { usize::MAX } else { MAX_CASES };
    register_declaring(
        &mut engine,
        dir.clone(),
        studies.clone(),
        params.clone(),
        limit,
    );
    reduce::register(&mut engine);
    curves::register(&mut engine);
    pages::register(&mut engine, dir);
    recordings::register(&mut engine);
    let mut scope = Scope::new();
    for (name, v) in crate::script::UNITS {
        scope.push_constant(*name, *v);
    }
    for (name, text) in &opts.params {
        let v = engine
            .eval_expression_with_scope::<Dynamic>(&mut scope, text)
            .unwrap_or_else(|_| text.clone().into());
        params.borrow_mut().insert(name.into(), v);
    }
    let ast = engine
        .compile(&source)
        .map_err(|e| script_error(&file)(e.into()))?;
    engine
        .run_ast_with_scope(&mut scope, &ast)
        .map_err(script_error(&file))?;
    let mut spec = StudySpec::default();
    let mut bisections = vec![];
    let mut afters = vec![];
    for s in studies.borrow().iter() {
        let b = s.0.borrow();
        for f in &b.afters {
            afters.push((b.clone(), f.clone()));
        }
        for x in &b.bisections {
            bisections.push((b.clone(), x.clone()));
            if !spec.parameters.contains(&x.param) {
                spec.parameters.push(x.param.clone());
            }
        }
        let one = b.spec();
        for p in one.parameters {
            if !spec.parameters.contains(&p) {
                spec.parameters.push(p);
            }
        }
        spec.cases.extend(one.cases);
    }
    if spec.cases.is_empty() && bisections.is_empty() {
        return Err(FdemError::Study(format!(
            "{file}: the study declares no case (call study(\"scene.rhai\") and its grid, sample, add, set or bisect)"
        )));
    }
    let mut ids = std::collections::HashSet::new();
    if let Some(c) = spec.cases.iter().find(|c| !ids.insert(c.id())) {
        return Err(FdemError::Study(format!(
            "{file}: the case {:?} of {} is declared twice",
            c.params,
            c.scene.display()
        )));
    }
    Ok(Declared {
        engine,
        scope,
        ast,
        spec,
        bisections,
        afters,
        file,
    })
}

/// Builds (without running) the first case of every scene with its parameters, so that
/// a parameter the scene never reads is an error before any case runs.
fn check_parameters(d: &Declared, out: &Path) -> Result<()> {
    let mut seen = std::collections::HashSet::new();
    let firsts = d
        .bisections
        .iter()
        .map(|(b, x)| b.case_with(&x.param, &format!("{:?}", x.high)));
    for c in d.spec.cases.iter().cloned().chain(firsts) {
        let names: std::collections::BTreeSet<String> =
            c.params.iter().map(|(k, _)| k.clone()).collect();
        if !seen.insert((c.scene.clone(), names)) {
            continue;
        }
        let opts = crate::script::ScriptOptions {
            check: true,
            build_only: true,
            silent: true,
            strict_params: true,
            params: c.scene_params(),
            ..crate::script::ScriptOptions::new(out.join("check"))
        };
        crate::script::run_script(&c.scene, opts)
            .map_err(|e| FdemError::Study(format!("{}: {e}", d.file)))?;
    }
    Ok(())
}

/// Declares a study file's cases and builds the first case of every scene (a typo in a
/// parameter is an error), without running any: the cases declared before any ran (not
/// those of `bisect` and `after`, which depend on results).
pub fn check_study(path: &Path, opts: &StudyOptions) -> Result<Vec<CaseSpec>> {
    let d = declare(path, opts)?;
    std::fs::create_dir_all(&opts.out).map_err(|source| FdemError::Io {
        path: opts.out.display().to_string(),
        source,
    })?;
    check_parameters(&d, &opts.out)?;
    Ok(d.spec.cases)
}

/// Runs a study file: declares, checks, runs (or reuses) the cases, writes results.csv,
/// and calls the file's `reduce(r)` if it has one.
pub fn run_study(path: &Path, opts: &StudyOptions) -> Result<StudyReport> {
    run_study_with(path, opts, &opts.exec)
}

/// [`run_study`] with the cases run by `exec` (`opts.exec` is then unused).
pub fn run_study_with(
    path: &Path,
    opts: &StudyOptions,
    exec: &dyn Executor,
) -> Result<StudyReport> {
    let mut d = declare(path, opts)?;
    std::fs::create_dir_all(&opts.out).map_err(|source| FdemError::Io {
        path: opts.out.display().to_string(),
        source,
    })?;
    check_parameters(&d, &opts.out)?;
    let mut results = exec.run(&d.spec.cases, &opts.out)?;
    let mut brackets = vec![];
    for (template, b) in &d.bisections {
        let (cases, bracket) =
            bisect::run_bisection((&d.engine, &d.ast), b, template, &opts.out, exec)?;
        results.extend(cases);
        brackets.push(bracket);
    }
    let mut parameters = d.spec.parameters.clone();
    for (template, f) in &d.afters {
        let so_far = Results::new(&results, &opts.out, &brackets);
        let file = &d.file;
        let bad = |e: String| FdemError::Study(format!("{file}: after(r): {e}"));
        let v: Dynamic = f
            .call(&d.engine, &d.ast, (so_far,))
            .map_err(|e| bad(e.to_string()))?;
        let Some(list) = v.clone().try_cast::<rhai::Array>() else {
            return Err(bad(format!("gave `{v}`, not a list of cases (maps)")));
        };
        let mut cases = vec![];
        for m in list {
            let Some(m) = m.clone().try_cast::<Map>() else {
                return Err(bad(format!("`{m}` is not a case (a map of values)")));
            };
            cases.push(template.derived(&m).map_err(bad)?);
        }
        for c in &cases {
            for (k, _) in &c.params {
                if !parameters.contains(k) {
                    parameters.push(k.clone());
                }
            }
        }
        results.extend(exec.run(&cases, &opts.out)?);
    }
    write_results(&opts.out, &parameters, &results)?;
    if d.ast
        .iter_functions()
        .any(|f| f.name == "reduce" && f.params.len() == 1)
    {
        let pages = opts.pages.as_deref().unwrap_or(&opts.out);
        let r = Results::new(&results, &opts.out, &brackets).with_pages(pages);
        let file = d.file.clone();
        let _: Dynamic = d
            .engine
            .call_fn::<Dynamic>(&mut d.scope, &d.ast, "reduce", (r,))
            .map_err(script_error(&file))?;
    }
    Ok(StudyReport {
        results,
        brackets,
        out: opts.out.clone(),
    })
}
