//! The declaring half of a study file: `study(scene)` and its `set`, `grid` and `add`
//! calls fill a [`StudySpec`] before anything runs.
use crate::error::{FdemError, Result};
use rhai::{Array, Dynamic, Map};
use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::rc::Rc;

/// Cases a study may declare without `--yes`.
pub const MAX_CASES: usize = 10_000;

/// One case: a scene script and the `--set` values it runs with (name, Rhai literal).
#[derive(Clone, Debug, PartialEq)]
pub struct CaseSpec {
    pub scene: PathBuf,
    pub params: Vec<(String, String)>,
}

impl CaseSpec {
    /// The values the scene gets: all but the labels (names starting with `_`, which
    /// only the study reads, `r.param("_label")`).
    pub fn scene_params(&self) -> Vec<(String, String)> {
        self.params
            .iter()
            .filter(|(k, _)| !k.starts_with('_'))
            .cloned()
            .collect()
    }

    /// A stable id from the scene's file name and the parameters but the labels,
    /// whatever order they were given in: `<scene stem>-<16 hex digits of FNV-1a>`.
    pub fn id(&self) -> String {
        let stem = self
            .scene
            .file_stem()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_default();
        let mut sorted = self.scene_params();
        sorted.sort();
        let mut text = stem.clone();
        for (k, v) in &sorted {
            text += &format!("\n{k}={v}");
        }
        format!("{stem}-{:016x}", fnv1a(text.as_bytes()))
    }
}

/// The next number of Vigna's splitmix64 sequence from `state`.
fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// 64-bit FNV-1a of `bytes`.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Everything a study file declared: its cases, in order, with their parameter names.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StudySpec {
    pub cases: Vec<CaseSpec>,
    /// The parameters any case sets, in the order first declared: results.csv's columns.
    pub parameters: Vec<String>,
}

/// A study being declared in a script: its scene, the values every case shares, and the
/// cases so far.
#[derive(Clone, Debug)]
pub struct StudyBuilder {
    scene: PathBuf,
    shared: Vec<(String, String)>,
    cases: Vec<CaseSpec>,
    /// Bisections declared on the study, run after its other cases.
    pub bisections: Vec<super::bisect::BisectSpec>,
    /// `after(|r| [cases])`: functions of the results so far that declare more cases,
    /// run last.
    pub afters: Vec<rhai::FnPtr>,
}

/// The script's handle on a [`StudyBuilder`].
#[derive(Clone)]
pub struct Study(pub Rc<RefCell<StudyBuilder>>);

/// A Rhai value as the literal that `--set` reads back to the same value.
pub fn literal(v: &Dynamic) -> std::result::Result<String, String> {
    if let Ok(f) = v.as_float() {
        if !f.is_finite() {
            return Err(format!("{f} is not a finite number"));
        }
        return Ok(format!("{f:?}"));
    }
    if let Ok(i) = v.as_int() {
        return Ok(i.to_string());
    }
    if let Ok(b) = v.as_bool() {
        return Ok(b.to_string());
    }
    if v.is_string() {
        return Ok(format!("{:?}", v.clone().into_string().unwrap_or_default()));
    }
    if let Some(a) = v.read_lock::<Array>() {
        let items: std::result::Result<Vec<String>, String> = a.iter().map(literal).collect();
        return Ok(format!("[{}]", items?.join(", ")));
    }
    if let Some(m) = v.read_lock::<Map>() {
        let mut items = vec![];
        for (k, v) in m.iter() {
            items.push(format!("{k:?}: {}", literal(v)?));
        }
        return Ok(format!("#{{{}}}", items.join(", ")));
    }
    Err(format!(
        "a {} cannot be a parameter (numbers, strings, booleans, arrays and maps of them can)",
        v.type_name()
    ))
}

impl StudyBuilder {
    pub fn new(scene: PathBuf) -> Self {
        Self {
            scene,
            shared: vec![],
            cases: vec![],
            bisections: vec![],
            afters: vec![],
        }
    }

    /// A value every case gets (cases declared before the call too), unless a case sets it.
    pub fn set(&mut self, name: &str, v: &Dynamic) -> std::result::Result<(), String> {
        let text = literal(v).map_err(|e| format!("set(\"{name}\"): {e}"))?;
        self.shared.retain(|(k, _)| k != name);
        self.shared.push((name.to_string(), text));
        Ok(())
    }

    /// One case with the values of `values`.
    pub fn case(&mut self, values: &Map) -> std::result::Result<(), String> {
        let mut params = vec![];
        for (k, v) in values {
            params.push((k.to_string(), literal(v).map_err(|e| format!("{k}: {e}"))?));
        }
        self.cases.push(CaseSpec {
            scene: self.scene.clone(),
            params,
        });
        Ok(())
    }

    /// A case of this study with the values of `values` and the shared ones it does not
    /// set (a case declared by `after`).
    pub fn derived(&self, values: &Map) -> std::result::Result<CaseSpec, String> {
        let mut params = vec![];
        for (k, v) in values {
            params.push((k.to_string(), literal(v).map_err(|e| format!("{k}: {e}"))?));
        }
        for (k, v) in &self.shared {
            if !params.iter().any(|(n, _)| n == k) {
                params.push((k.clone(), v.clone()));
            }
        }
        Ok(CaseSpec {
            scene: self.scene.clone(),
            params,
        })
    }

    /// The product of the value lists of `axes`, the first key varying slowest (keys in
    /// the map's order, which is by name).
    pub fn grid(&mut self, axes: &Map, limit: usize) -> std::result::Result<(), String> {
        let mut lists: Vec<(String, Vec<String>)> = vec![];
        let mut count = 1usize;
        for (k, v) in axes {
            let Some(a) = v.read_lock::<Array>() else {
                return Err(format!("grid: `{k}` needs a list of values"));
            };
            if a.is_empty() {
                return Err(format!("grid: `{k}` has no values"));
            }
            let items: std::result::Result<Vec<String>, String> = a.iter().map(literal).collect();
            count = count.saturating_mul(a.len());
            lists.push((k.to_string(), items.map_err(|e| format!("grid: {k}: {e}"))?));
        }
        if self.cases.len().saturating_add(count) > limit {
            return Err(format!(
                "grid: {count} cases (a study takes at most {limit} without --yes)"
            ));
        }
        for n in 0..count {
            let mut rest = n;
            let mut params = vec![(String::new(), String::new()); lists.len()];
            for (slot, (k, values)) in params.iter_mut().zip(&lists).rev() {
                *slot = (k.clone(), values[rest % values.len()].clone());
                rest /= values.len();
            }
            self.cases.push(CaseSpec {
                scene: self.scene.clone(),
                params,
            });
        }
        Ok(())
    }

    /// `n` cases whose values are drawn uniformly from the ranges `[low, high]` of
    /// `ranges` (keys by name), from the seed `seed`: the same seed gives the same cases.
    pub fn sample(
        &mut self,
        n: usize,
        seed: u64,
        ranges: &Map,
        limit: usize,
    ) -> std::result::Result<(), String> {
        if self.cases.len().saturating_add(n) > limit {
            return Err(format!(
                "sample: {n} cases (a study takes at most {limit} without --yes)"
            ));
        }
        let mut bounds = vec![];
        for (k, v) in ranges {
            let pair = v
                .read_lock::<Array>()
                .map(|a| a.clone())
                .unwrap_or_default();
            let num = |d: &Dynamic| {
                d.as_float()
                    .ok()
                    .or_else(|| d.as_int().ok().map(|i| i as f64))
            };
            match (
                pair.len(),
                pair.first().and_then(num),
                pair.get(1).and_then(num),
            ) {
                (2, Some(lo), Some(hi)) if lo < hi && lo.is_finite() && hi.is_finite() => {
                    bounds.push((k.to_string(), lo, hi))
                }
                _ => {
                    return Err(format!(
                        "sample: `{k}` needs a range [low, high] with low < high"
                    ))
                }
            }
        }
        let mut state = seed;
        for _ in 0..n {
            let params = bounds
                .iter()
                .map(|(k, lo, hi)| {
                    let u = (splitmix64(&mut state) >> 11) as f64 / (1u64 << 53) as f64;
                    (k.clone(), format!("{:?}", lo + u * (hi - lo)))
                })
                .collect();
            self.cases.push(CaseSpec {
                scene: self.scene.clone(),
                params,
            });
        }
        Ok(())
    }

    /// A case of the scene with the shared values and `name` set to the literal `value`.
    pub fn case_with(&self, name: &str, value: &str) -> CaseSpec {
        let mut params = vec![(name.to_string(), value.to_string())];
        params.extend(self.shared.iter().filter(|(k, _)| k != name).cloned());
        CaseSpec {
            scene: self.scene.clone(),
            params,
        }
    }

    /// The declared cases with the shared values filled in.
    pub fn spec(&self) -> StudySpec {
        let mut spec = StudySpec::default();
        let cases =
            if self.cases.is_empty() && !self.shared.is_empty() && self.bisections.is_empty() {
                // only shared values: one case with them
                vec![CaseSpec {
                    scene: self.scene.clone(),
                    params: vec![],
                }]
            } else {
                self.cases.clone()
            };
        for mut c in cases {
            for (k, v) in &self.shared {
                if !c.params.iter().any(|(n, _)| n == k) {
                    c.params.push((k.clone(), v.clone()));
                }
            }
            for (k, _) in &c.params {
                if !spec.parameters.contains(k) {
                    spec.parameters.push(k.clone());
                }
            }
            spec.cases.push(c);
        }
        spec
    }
}

/// The scene path of `study(scene)`, relative to the study file's folder.
pub fn scene_path(study_dir: &Path, scene: &str) -> Result<PathBuf> {
    let p = study_dir.join(scene);
    if !p.is_file() {
        return Err(FdemError::Study(format!(
            "study(\"{scene}\"): no scene script at {}",
            p.display()
        )));
    }
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map(pairs: &[(&str, Dynamic)]) -> Map {
        pairs
            .iter()
            .map(|(k, v)| ((*k).into(), v.clone()))
            .collect()
    }

    /// A grid is the product of its lists, first key slowest, and the shared values join
    /// every case; the ids do not depend on the order the values were given in.
    #[test]
    fn a_grid_is_the_product_with_shared_values() {
        let mut b = StudyBuilder::new("walls/j4d.rhai".into());
        let list = |v: &[f64]| Dynamic::from_array(v.iter().map(|&x| x.into()).collect());
        b.grid(
            &map(&[("a", list(&[1.0, 2.0])), ("b", list(&[0.5, 0.25, 0.125]))]),
            100,
        )
        .unwrap();
        b.set("size", &Dynamic::from(0.05)).unwrap();
        let s = b.spec();
        assert_eq!(s.cases.len(), 6);
        assert_eq!(s.parameters, ["a", "b", "size"]);
        let p: Vec<_> = s.cases.iter().map(|c| c.params.clone()).collect();
        assert_eq!(
            p[0],
            [
                ("a".into(), "1.0".into()),
                ("b".into(), "0.5".into()),
                ("size".into(), "0.05".into())
            ]
        );
        assert_eq!(p[4][0].1, "2.0");
        assert_eq!(p[4][1].1, "0.25");
        let mut swapped = s.cases[4].clone();
        swapped.params.reverse();
        assert_eq!(swapped.id(), s.cases[4].id());
        let ids: std::collections::BTreeSet<_> = s.cases.iter().map(CaseSpec::id).collect();
        assert_eq!(ids.len(), 6);
        assert!(s.cases[0].id().starts_with("j4d-"));
    }

    /// Samples lie in their ranges, repeat with their seed and differ with another.
    #[test]
    fn samples_are_uniform_in_their_ranges_and_seeded() {
        let range = |lo: f64, hi: f64| Dynamic::from_array(vec![lo.into(), hi.into()]);
        let draw = |seed| {
            let mut b = StudyBuilder::new("x.rhai".into());
            b.sample(
                400,
                seed,
                &map(&[("e", range(0.9, 1.1)), ("mu", range(0.5, 0.8))]),
                MAX_CASES,
            )
            .unwrap();
            b.spec().cases
        };
        let (a, again, other) = (draw(1), draw(1), draw(2));
        assert_eq!(a, again);
        assert_ne!(a, other);
        let e: Vec<f64> = a.iter().map(|c| c.params[0].1.parse().unwrap()).collect();
        assert!(e.iter().all(|v| (0.9..1.1).contains(v)));
        let mean = e.iter().sum::<f64>() / e.len() as f64;
        assert!((mean - 1.0).abs() < 0.01, "{mean}");
        let mut b = StudyBuilder::new("x.rhai".into());
        let e = b
            .sample(3, 0, &map(&[("e", range(1.0, 1.0))]), MAX_CASES)
            .unwrap_err();
        assert!(e.contains("low < high"), "{e}");
    }

    /// Too many cases, an empty list and a value that is no literal are refused.
    #[test]
    fn bad_declarations_are_refused() {
        let mut b = StudyBuilder::new("x.rhai".into());
        let list = |n: usize| Dynamic::from_array((0..n).map(|i| (i as f64).into()).collect());
        let e = b.grid(&map(&[("a", list(1000)), ("b", list(1000))]), MAX_CASES);
        assert!(e.unwrap_err().contains("1000000 cases"));
        assert!(b
            .grid(&map(&[("a", list(0))]), MAX_CASES)
            .unwrap_err()
            .contains("no values"));
        let e = b
            .set("f", &Dynamic::from(std::time::Duration::ZERO))
            .unwrap_err();
        assert!(e.contains("cannot be a parameter"), "{e}");
        let mut m = Map::new();
        m.insert("dt_safety".into(), 0.4.into());
        assert_eq!(literal(&Dynamic::from(m)).unwrap(), "#{\"dt_safety\": 0.4}");
        assert_eq!(literal(&Dynamic::from("linear")).unwrap(), "\"linear\"");
        assert_eq!(literal(&Dynamic::from(3_i64)).unwrap(), "3");
        assert_eq!(literal(&Dynamic::from(3e5)).unwrap(), "300000.0");
    }
}
