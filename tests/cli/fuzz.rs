//! Mutants of the shipped scripts through `fdem check` and a few steps of `fdem script`:
//! whatever a mutant does, fdem ends within a time limit, with an exit code of its own,
//! never a panic.
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// Mutants per shipped script (ten scripts); `FDEM_FUZZ_MUTANTS` asks for more.
fn mutants_per_script() -> usize {
    std::env::var("FDEM_FUZZ_MUTANTS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(30)
}
/// Longest a mutant may take per command; a hang is a failure.
const LIMIT: Duration = Duration::from_secs(120);

/// Byte spans of the tokens of a Rhai source: names and numbers, string literals (`"…"`
/// and `` `…` ``), and any other character on its own; comments and blanks are skipped.
fn tokens(src: &str) -> Vec<(usize, usize)> {
    let b = src.as_bytes();
    let (mut out, mut i) = (Vec::new(), 0);
    while i < b.len() {
        let c = b[i];
        let start = i;
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        if src[i..].starts_with("//") {
            i += src[i..].find('\n').unwrap_or(src.len() - i);
            continue;
        }
        if c.is_ascii_alphanumeric() || c == b'_' {
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_' || b[i] == b'.') {
                i += 1;
            }
        } else if c == b'"' || c == b'`' {
            i += 1;
            while i < b.len() && b[i] != c {
                i += if b[i] == b'\\' { 2 } else { 1 };
            }
            i = (i + 1).min(b.len());
        } else {
            i += src[i..].chars().next().map_or(1, char::len_utf8);
        }
        out.push((start, i));
    }
    out
}

/// A deterministic generator of numbers in [0, n) (64-bit LCG, high bits).
struct Lcg(u64);
impl Lcg {
    fn below(&mut self, n: usize) -> usize {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 33) % n as u64) as usize
    }
}

/// Values a number may be replaced by: zero, negative, huge, tiny, not a number.
const ODD_NUMBERS: [&str; 7] = ["0", "0.0", "-1.0", "1e30", "1e-9", "(0.0/0.0)", "3"];

/// One mutant: half of them change a value (a number into another number of the script
/// or an odd one, a string into another string of the script), the others change the
/// text (a token deleted, duplicated, swapped with the next, or replaced by any other).
fn mutate(src: &str, toks: &[(usize, usize)], r: &mut Lcg) -> (String, String) {
    let text = |t: (usize, usize)| &src[t.0..t.1];
    let is_number = |t: &str| t.as_bytes()[0].is_ascii_digit();
    let is_string = |t: &str| t.starts_with('"');
    let replace = |k: usize, by: &str| {
        let (a, b) = toks[k];
        (
            format!("{}{by}{}", &src[..a], &src[b..]),
            format!("replace `{}` by `{by}`", text(toks[k])),
        )
    };
    if r.below(2) == 0 {
        let kind = if r.below(2) == 0 {
            is_number
        } else {
            is_string
        };
        let of_kind: Vec<usize> = (0..toks.len()).filter(|&k| kind(text(toks[k]))).collect();
        if of_kind.len() >= 2 {
            let k = of_kind[r.below(of_kind.len())];
            if is_number(text(toks[k])) && r.below(2) == 0 {
                return replace(k, ODD_NUMBERS[r.below(ODD_NUMBERS.len())]);
            }
            let mut other = of_kind[r.below(of_kind.len())];
            for _ in 0..8 {
                if text(toks[other]) != text(toks[k]) {
                    break;
                }
                other = of_kind[r.below(of_kind.len())];
            }
            return replace(k, text(toks[other]));
        }
    }
    let k = r.below(toks.len() - 1);
    let (a, b) = toks[k];
    match r.below(4) {
        0 => (
            format!("{}{}", &src[..a], &src[b..]),
            format!("delete `{}`", text(toks[k])),
        ),
        1 => (
            format!("{}{} {}", &src[..b], text(toks[k]), &src[b..]),
            format!("duplicate `{}`", text(toks[k])),
        ),
        2 => {
            let (c, d) = toks[k + 1];
            (
                format!(
                    "{}{}{}{}{}",
                    &src[..a],
                    &src[c..d],
                    &src[b..c],
                    &src[a..b],
                    &src[d..]
                ),
                format!("swap `{}` `{}`", text(toks[k]), text(toks[k + 1])),
            )
        }
        _ => replace(k, text(toks[r.below(toks.len())])),
    }
}

/// Runs fdem with `args`; `Err` when it outlives `LIMIT` (it is killed then).
fn run_limited(args: &[&str]) -> Result<(Option<i32>, String), String> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_fdem"))
        .args(args)
        .env_remove("FDEM_PATH")
        .env_remove("FDEM_STDLIB")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let err = super::take_stderr(&mut child);
            return Ok((status.code(), err));
        }
        if start.elapsed() > LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!("still running after {LIMIT:?}"));
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Checks one mutant; returns the exit codes of `check` and `script`, or a description of
/// what went wrong.
fn try_mutant(file: &Path, out: &Path) -> Result<[i32; 2], String> {
    let (f, o) = (file.to_str().unwrap(), out.to_str().unwrap());
    let limits = ["--max-triangles", "2e5", "--max-operations", "20000000"];
    let check = [&["check", f, "--out", o][..], &limits].concat();
    let script = [
        &["script", f, "--out", o, "--quiet", "--max-steps", "40"][..],
        &limits,
    ]
    .concat();
    let mut codes = [0; 2];
    for (i, args) in [check, script].into_iter().enumerate() {
        let (code, err) = run_limited(&args).map_err(|e| format!("{}: {e}", args[0]))?;
        codes[i] = code.unwrap_or(-1);
        let fine = matches!(code, Some(0..=3));
        if !fine || err.contains("panicked") || err.contains("internal error") {
            return Err(format!("{}: exit {code:?}: {err}", args[0]));
        }
        if code != Some(0) && !err.lines().any(|l| l.starts_with("error: ")) {
            return Err(format!(
                "{}: exit {code:?} without an `error:` line: {err}",
                args[0]
            ));
        }
    }
    Ok(codes)
}

/// Scripts left out of the fuzz: each of their mutants would mesh tens of thousands of
/// triangles (the façade: 44,000, 4 s) for what the smaller walls test with the same
/// stdlib functions.
const TOO_LARGE_TO_FUZZ: &[&str] = &["facade.rhai"];

/// A few hundred mutants of `scripts/*.rhai`, the same ones every run (fixed seed).
#[test]
fn mutants_of_the_shipped_scripts_never_panic_or_hang() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut scripts: Vec<PathBuf> = std::fs::read_dir(root.join("scripts"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "rhai"))
        .filter(|p| !TOO_LARGE_TO_FUZZ.iter().any(|n| p.ends_with(n)))
        .collect();
    scripts.sort();
    let mut mutants = Vec::new();
    let mut r = Lcg(2026);
    for path in &scripts {
        let src = std::fs::read_to_string(path).unwrap();
        let toks = tokens(&src);
        for _ in 0..mutants_per_script() {
            let (text, what) = mutate(&src, &toks, &mut r);
            mutants.push((
                path.file_name().unwrap().to_string_lossy().to_string(),
                text,
                what,
            ));
        }
    }
    let dir = std::env::temp_dir().join(format!("fdem-fuzz-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let next = AtomicUsize::new(0);
    let results: Vec<(Vec<String>, usize)> = std::thread::scope(|s| {
        let workers: Vec<_> = (0..2)
            .map(|w| {
                let (mutants, next, dir) = (&mutants, &next, &dir);
                s.spawn(move || {
                    let (mut bad, mut ran) = (Vec::new(), 0);
                    loop {
                        let k = next.fetch_add(1, Ordering::Relaxed);
                        let Some((name, text, what)) = mutants.get(k) else {
                            break;
                        };
                        let file = dir.join(format!("m{k}-{name}"));
                        std::fs::write(&file, text).unwrap();
                        match try_mutant(&file, &dir.join(format!("out{w}"))) {
                            Ok(codes) => ran += usize::from(codes[1] == 0),
                            Err(e) => bad.push(format!("{name} mutant {k} ({what}): {e}")),
                        }
                    }
                    (bad, ran)
                })
            })
            .collect();
        workers.into_iter().map(|w| w.join().unwrap()).collect()
    });
    let failures: Vec<&str> = results
        .iter()
        .flat_map(|r| &r.0)
        .map(|f| f.as_str())
        .collect();
    let ran: usize = results.iter().map(|r| r.1).sum();
    eprintln!("{ran} of {} mutants ran to their step limit", mutants.len());
    assert_eq!(mutants.len(), scripts.len() * mutants_per_script());
    assert!(scripts.len() >= 10, "{} scripts", scripts.len());
    let _ = std::fs::remove_dir_all(&dir);
    assert!(
        failures.is_empty(),
        "{} of {} mutants failed:\n{}",
        failures.len(),
        mutants.len(),
        failures.join("\n")
    );
    // a fuzz that only ever meets syntax errors would test the parser alone
    assert!(
        ran * 5 >= mutants.len(),
        "only {ran} of {} mutants got to run",
        mutants.len()
    );
}

/// The tokenizer and the mutations do what they say.
#[test]
fn tokens_and_mutations() {
    let src = "let a = f(1.5, \"x y\"); // note\nb`c`";
    let toks: Vec<&str> = tokens(src).iter().map(|&(a, b)| &src[a..b]).collect();
    assert_eq!(
        toks,
        ["let", "a", "=", "f", "(", "1.5", ",", "\"x y\"", ")", ";", "b", "`c`"]
    );
    let mut r = Lcg(1);
    let t = tokens(src);
    let (mut kinds, mut changed) = (std::collections::BTreeSet::new(), 0);
    for _ in 0..200 {
        let (m, what) = mutate(src, &t, &mut r);
        changed += usize::from(m != src);
        kinds.insert(what.split(' ').next().unwrap().to_string());
    }
    assert_eq!(kinds.len(), 4, "{kinds:?}");
    assert!(
        changed >= 190,
        "{changed} of 200 mutants differ from the script"
    );
}
