//! Option maps of scripts and stdlib functions: unknown keys refused with the nearest
//! valid one, required keys asked for by name.
use super::convert::{err, RResult};
use super::docs::named;
use rhai::{Array, Engine, Map};

/// The valid key nearest to `key`: by edit distance if it is close enough to be a typo
/// (at most a third of its length, and at least 1, away), else the longest valid key
/// that `key` contains (a doubled or run-on word).
pub fn nearest<'a>(key: &str, valid: impl IntoIterator<Item = &'a str> + Clone) -> Option<&'a str> {
    valid
        .clone()
        .into_iter()
        .map(|v| (strsim::levenshtein(key, v), v))
        .filter(|(d, _)| *d <= (key.chars().count() / 3).max(1))
        .min_by_key(|(d, _)| *d)
        .map(|(_, v)| v)
        .or_else(|| {
            valid
                .into_iter()
                .filter(|v| v.len() >= 3 && key.contains(v))
                .max_by_key(|v| v.len())
        })
}

/// The message for an unknown key `key` of `ctx`, with the nearest valid key if any.
pub fn unknown_key(ctx: &str, key: &str, valid: &[&str]) -> String {
    match nearest(key, valid.iter().copied()) {
        Some(v) => format!("{ctx}: unknown option `{key}` (did you mean `{v}`?)"),
        None => format!(
            "{ctx}: unknown option `{key}` (expected one of: {})",
            valid.join(", ")
        ),
    }
}

/// Checks that `o` has every key of `required` and no key outside `required` and
/// `optional`.
pub fn check_options(o: &Map, ctx: &str, required: &[&str], optional: &[&str]) -> RResult<()> {
    let valid: Vec<&str> = required.iter().chain(optional).copied().collect();
    for k in o.keys() {
        if !valid.contains(&k.as_str()) {
            return err(unknown_key(ctx, k, &valid));
        }
    }
    for r in required {
        if !o.contains_key(*r) {
            return err(format!("{ctx}: missing option `{r}`"));
        }
    }
    Ok(())
}

/// `check_options(o, name, required, optional)` for stdlib modules and user scripts.
pub fn register(engine: &mut Engine) {
    named(
        engine,
        "check_options",
        &[
            "o: map",
            "name: string",
            "required: array",
            "optional: array",
        ],
        |o: Map, name: &str, required: Array, optional: Array| -> RResult<()> {
            let names = |a: &Array| -> RResult<Vec<String>> {
                a.iter()
                    .map(|v| {
                        v.clone()
                            .into_string()
                            .or_else(|_| err("check_options: keys must be strings"))
                    })
                    .collect()
            };
            let (req, opt) = (names(&required)?, names(&optional)?);
            let req: Vec<&str> = req.iter().map(String::as_str).collect();
            let opt: Vec<&str> = opt.iter().map(String::as_str).collect();
            check_options(&o, name, &req, &opt)
        },
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typos_find_the_nearest_key() {
        let valid = ["courses", "length", "unit_w", "unit_h"];
        assert_eq!(nearest("coursescourses", valid), Some("courses"));
        assert_eq!(nearest("cuorses", valid), Some("courses"));
        assert_eq!(nearest("lenght", valid), Some("length"));
        assert_eq!(nearest("zzz", valid), None);
        assert!(unknown_key("bond", "unit_wd", &valid).contains("did you mean `unit_w`"));
    }
}
