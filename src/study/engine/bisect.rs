//! Bisection on one parameter: cases declared round by round, each from the outcome of
//! the last (a threshold such as the least thickness at which an arch stands).
use super::declare::StudyBuilder;
use super::execute::{CaseResult, Executor};
use super::reduce::Results;
use crate::error::{FdemError, Result};
use rhai::{Dynamic, Engine, FnPtr, Map, AST};
use std::path::Path;

/// `st.bisect(#{ param, low, high, rounds, holds })`: `holds(r)` says whether the case
/// `r` (one case's results) holds; `low` must fail and `high` hold, or the other way round.
#[derive(Clone, Debug)]
pub struct BisectSpec {
    pub param: String,
    pub low: f64,
    pub high: f64,
    pub rounds: usize,
    pub holds: FnPtr,
}

/// The bracket a bisection ended with: the parameter, and its values that failed and
/// held last.
#[derive(Clone, Debug, PartialEq)]
pub struct Bracket {
    pub param: String,
    pub fails: f64,
    pub holds: f64,
}

impl BisectSpec {
    pub fn parse(m: &Map) -> std::result::Result<Self, String> {
        let num = |k: &str| {
            m.get(k)
                .and_then(|v| {
                    v.as_float()
                        .ok()
                        .or_else(|| v.as_int().ok().map(|i| i as f64))
                })
                .ok_or_else(|| format!("bisect: `{k}` must be a number"))
        };
        for k in m.keys() {
            if !["param", "low", "high", "rounds", "holds"].contains(&k.as_str()) {
                return Err(format!(
                    "bisect: unknown key `{k}` (param, low, high, rounds, holds)"
                ));
            }
        }
        let param = m
            .get("param")
            .and_then(|v| v.clone().into_string().ok())
            .ok_or("bisect: `param` must be the name of a parameter")?;
        let holds = m
            .get("holds")
            .and_then(|v| v.clone().try_cast::<FnPtr>())
            .ok_or("bisect: `holds` must be a function of one case's results, |r| …")?;
        let (low, high, rounds) = (num("low")?, num("high")?, num("rounds")?);
        if !(low.is_finite() && high.is_finite() && low != high) {
            return Err(format!(
                "bisect: low {low} and high {high} must be two finite values"
            ));
        }
        if !(1.0..=60.0).contains(&rounds) || rounds.fract() != 0.0 {
            return Err(format!(
                "bisect: rounds {rounds} must be a whole number from 1 to 60"
            ));
        }
        Ok(BisectSpec {
            param,
            low,
            high,
            rounds: rounds as usize,
            holds,
        })
    }
}

/// Runs the bisection on `template`'s scene and shared values: each round runs the
/// middle of the bracket and keeps the half where `holds` changes. The two ends are not
/// run (the caller states which fails); the cases are reused like any other.
pub fn run_bisection(
    (engine, ast): (&Engine, &AST),
    b: &BisectSpec,
    template: &StudyBuilder,
    out: &Path,
    exec: &dyn Executor,
) -> Result<(Vec<CaseResult>, Bracket)> {
    let (mut fails, mut holds) = (b.low, b.high);
    let mut done = vec![];
    for _ in 0..b.rounds {
        let mid = 0.5 * (fails + holds);
        let case = template.case_with(&b.param, &format!("{mid:?}"));
        let r = exec.run(std::slice::from_ref(&case), out)?.remove(0);
        let one = Results::new(std::slice::from_ref(&r), out, &[]);
        let verdict: Dynamic = b.holds.call(engine, ast, (one,)).map_err(|e| {
            FdemError::Study(format!("bisect `{}`: holds(r) at {mid}: {e}", b.param))
        })?;
        let Ok(ok) = verdict.as_bool() else {
            return Err(FdemError::Study(format!(
                "bisect `{}`: holds(r) gave `{verdict}`, not true or false",
                b.param
            )));
        };
        if ok {
            holds = mid;
        } else {
            fails = mid;
        }
        done.push(r);
    }
    Ok((
        done,
        Bracket {
            param: b.param.clone(),
            fails,
            holds,
        },
    ))
}
