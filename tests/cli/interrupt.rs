//! Stopping runs from outside: Ctrl-C and a kill keep what the run had reached.
use super::scripts::{write_script, BASE};

/// A run of 100 s of a block on a base, sampled very often: it runs until stopped.
const ENDLESS: &str = "s.block(\"stone\", rect(0.1, 0, 0.2, 0.1), #{ material: \"stone\", size: 0.04, thickness: 0.1 });\ns.fix(#{ body: \"base\" });\ns.gravity(9.81);\ns.numerics(#{ samples: 100000 });\ns.phase(\"long\", #{ duration: 100.0 });\ns.run();\n";

/// Rows of `curve.csv` after its header that end in a newline and have the header's
/// number of cells (a torn last line does not count).
fn whole_rows(curve: &std::path::Path) -> usize {
    let Ok(text) = std::fs::read_to_string(curve) else {
        return 0;
    };
    let mut lines = text.split_inclusive('\n');
    let Some(header) = lines.next() else {
        return 0;
    };
    let cells = header.split(',').count();
    lines
        .filter(|l| l.ends_with('\n') && l.trim_end().split(',').count() == cells)
        .count()
}

/// Waits (at most 20 s) until the running child has written `n` rows; returns how many.
fn wait_for_rows(child: &mut std::process::Child, curve: &std::path::Path, n: usize) -> usize {
    let start = std::time::Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let err = super::take_stderr(child);
            panic!("the run ended ({status}) before it was stopped: {err}");
        }
        let rows = whole_rows(curve);
        if rows >= n {
            return rows;
        }
        if start.elapsed() > std::time::Duration::from_secs(20) {
            let _ = child.kill();
            panic!("only {rows} rows after 20 s: curve.csv is not written as the run goes");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

/// A run killed outright (SIGKILL, no handler runs) leaves every row written before.
#[test]
fn a_killed_run_keeps_its_rows() {
    let (file, out) = write_script("sigkill_run", &format!("{BASE}{ENDLESS}"));
    let mut child = spawn_fdem(&file, &out);
    let curve = out.join("curve.csv");
    let before = wait_for_rows(&mut child, &curve, 5);
    child.kill().unwrap();
    child.wait().unwrap();
    let after = whole_rows(&curve);
    assert!(
        after >= before,
        "{after} rows after the kill, {before} before"
    );
    let text = std::fs::read_to_string(&curve).unwrap();
    assert!(
        text.starts_with("step,time_s,phase,"),
        "{}",
        &text[..text.len().min(80)]
    );
}

/// Sends SIGINT to `child` and returns how long it took to exit with code 130; `None`
/// when there is no `kill` command to send it with.
fn interrupt(child: &mut std::process::Child) -> Option<std::time::Duration> {
    let sent = std::time::Instant::now();
    let kill = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status();
    if !kill.is_ok_and(|s| s.success()) {
        let _ = child.kill();
        eprintln!("skipped: no `kill` to send SIGINT with");
        return None;
    }
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            assert_eq!(status.code(), Some(130));
            return Some(sent.elapsed());
        }
        if sent.elapsed() > std::time::Duration::from_secs(5) {
            let _ = child.kill();
            panic!("still going 5 s after Ctrl-C");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

fn spawn_fdem(file: &std::path::Path, out: &std::path::Path) -> std::process::Child {
    std::process::Command::new(env!("CARGO_BIN_EXE_fdem"))
        .args([
            "script",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .args(["--quiet", "--max-operations", "100000000000"])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap()
}

/// Ctrl-C (SIGINT) stops a runaway script's evaluation at once, with exit code 130.
#[test]
fn ctrl_c_stops_a_script_at_once() {
    let (file, out) = write_script("sigint", "let s = scene();\nlet i = 0;\nloop { i += 1; }\n");
    let mut child = spawn_fdem(&file, &out);
    std::thread::sleep(std::time::Duration::from_millis(500));
    if let Some(took) = interrupt(&mut child) {
        assert!(took < std::time::Duration::from_secs(2), "{took:?}");
    }
}

/// Ctrl-C during a run stops it within moments (every 64 steps), exit code 130, and the
/// curve, written row by row as the run goes, holds the rows sampled until then.
#[test]
fn ctrl_c_stops_a_run_and_keeps_its_rows() {
    let (file, out) = write_script("sigint_run", &format!("{BASE}{ENDLESS}"));
    let mut child = spawn_fdem(&file, &out);
    let curve = out.join("curve.csv");
    let before = wait_for_rows(&mut child, &curve, 3);
    if let Some(took) = interrupt(&mut child) {
        assert!(took < std::time::Duration::from_secs(2), "{took:?}");
        let after = whole_rows(&curve);
        assert!(
            after >= before,
            "the rows sampled before Ctrl-C are kept: {after} < {before}"
        );
    }
}
