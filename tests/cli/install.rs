//! fdem away from its checkout: the embedded stdlib, one's own module folders, limits.
use super::scripts::BASE;

/// The stdlib is embedded: a copy of the binary in an empty folder imports `typologies`
/// and a module of the script's own; `fdem stdlib --out` writes the modules the binary
/// carries (the repository's); a folder in `FDEM_STDLIB` replaces a module by name.
#[test]
fn the_stdlib_travels_with_the_binary() {
    let dir = std::env::temp_dir().join(format!("fdem-copy-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let bin = dir.join("fdem");
    std::fs::copy(env!("CARGO_BIN_EXE_fdem"), &bin).unwrap();
    std::fs::write(dir.join("mywalls.rhai"), "fn answer() { 42 }\n").unwrap();
    std::fs::write(
        dir.join("t.rhai"),
        "import \"typologies\" as walls;\nimport \"mywalls\" as mine;\nlet s = scene();\nwalls::tu_eindhoven_wall(s, \"J4D\", \"nonlinear\", [2, 1]);\nprint(`answer ${mine::answer()}`);\n",
    )
    .unwrap();
    let run = |envs: &[(&str, &std::path::Path)]| {
        let mut c = std::process::Command::new(&bin);
        c.current_dir(&dir).args(["script", "t.rhai", "--quiet"]);
        c.env_remove("FDEM_STDLIB");
        for (k, v) in envs {
            c.env(k, v);
        }
        c.output().unwrap()
    };
    let o = run(&[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("answer 42"));
    // the modules written out are the repository's
    let o = std::process::Command::new(&bin)
        .current_dir(&dir)
        .args(["stdlib", "--out", "sl"])
        .output()
        .unwrap();
    assert!(o.status.success());
    let repo = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("stdlib");
    for f in std::fs::read_dir(&repo).unwrap().flatten() {
        let written = std::fs::read_to_string(dir.join("sl").join(f.file_name())).unwrap();
        assert_eq!(written, std::fs::read_to_string(f.path()).unwrap());
    }
    // an override folder replaces `typologies` alone
    let over = dir.join("office");
    std::fs::create_dir_all(&over).unwrap();
    std::fs::write(
        over.join("typologies.rhai"),
        "fn tu_eindhoven_wall(s, v, l, m) { throw \"the office's own typologies\"; }\n",
    )
    .unwrap();
    let o = run(&[("FDEM_STDLIB", &over)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("the office's own typologies"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// An office keeps its modules in folders of its own: `--import-path` (repeatable) and
/// `FDEM_PATH` (a list like PATH) are searched after the script's folder, in order;
/// a missing folder is an error, and `--max-triangles` refuses a mesh before meshing.
#[test]
fn import_paths_and_the_triangle_limit() {
    let dir = std::env::temp_dir().join(format!("fdem-path-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    for sub in ["proj", "lib1", "lib2"] {
        std::fs::create_dir_all(dir.join(sub)).unwrap();
    }
    std::fs::write(dir.join("lib1/office.rhai"), "fn who() { \"lib1\" }\n").unwrap();
    std::fs::write(dir.join("lib2/office.rhai"), "fn who() { \"lib2\" }\n").unwrap();
    std::fs::write(dir.join("lib2/extra.rhai"), "fn more() { 7 }\n").unwrap();
    let script = dir.join("proj/t.rhai");
    std::fs::write(
        &script,
        "import \"office\" as o;\nimport \"extra\" as e;\nprint(`from ${o::who()} ${e::more()}`);\n",
    )
    .unwrap();
    let run = |args: &[&str], path: Option<&std::path::Path>| {
        let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_fdem"));
        c.args(["script", script.to_str().unwrap(), "--quiet"])
            .args(args);
        c.env_remove("FDEM_PATH");
        if let Some(p) = path {
            c.env("FDEM_PATH", p);
        }
        c.output().unwrap()
    };
    let (l1, l2) = (dir.join("lib1"), dir.join("lib2"));
    let o = run(
        &[
            "--import-path",
            l1.to_str().unwrap(),
            "--import-path",
            l2.to_str().unwrap(),
        ],
        None,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("from lib1 7"));
    let list = std::env::join_paths([&l2, &l1]).unwrap();
    let o = run(&[], Some(std::path::Path::new(&list)));
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("from lib2 7"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // the command line comes before FDEM_PATH
    let o = run(&["--import-path", l1.to_str().unwrap()], Some(&l2));
    assert!(String::from_utf8_lossy(&o.stdout).contains("from lib1 7"));
    let o = run(&[], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("office"));
    let o = run(&["--import-path", dir.join("nope").to_str().unwrap()], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("is not a folder"));
    // a 1 x 1 m block of 20 mm elements makes about 5,800 triangles
    std::fs::write(&script, format!("{BASE}s.block(\"b\", rect(0, 0, 1, 1), #{{ material: \"stone\", size: 0.02, thickness: 0.1 }});\ns.fix(#{{ body: \"base\" }});\ns.phase(\"p\", #{{ duration: 1e-5 }});\ns.run();\n")).unwrap();
    let o = run(&["--max-triangles", "1000"], None);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("past the limit of 1e3"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let o = run(&["--max-triangles", "1e5"], None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}
