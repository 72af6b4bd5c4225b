//! What README.md and REPORT.md name exists: every repository path they mention, every
//! `--example` they tell a user to run; and each example builds (`cargo test` builds
//! them) and runs, shortened.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn doc(name: &str) -> String {
    std::fs::read_to_string(root().join(name)).expect("the document exists")
}

/// Repository paths in `text`: words starting with one of the project's top folders
/// (or `.ci/`), up to the first character that cannot be part of a path. Placeholders
/// (`NAME`, `task-NNNNN`, `<…>`, globs) and output folders are left out.
fn paths(text: &str) -> BTreeSet<String> {
    const TOP: [&str; 9] = [
        "src/",
        "tests/",
        "scenes/",
        "benches/",
        "examples/",
        "golden/",
        "validation/",
        "figures/",
        ".ci/",
    ];
    let ok = |c: char| c.is_ascii_alphanumeric() || "_-./".contains(c);
    let mut out = BTreeSet::new();
    let chars: Vec<(usize, char)> = text.char_indices().collect();
    for (k, &(i, _)) in chars.iter().enumerate() {
        let before = if k == 0 { ' ' } else { chars[k - 1].1 };
        if ok(before) {
            continue;
        }
        let Some(top) = TOP.iter().find(|t| text[i..].starts_with(*t)) else {
            continue;
        };
        let end = text[i..]
            .char_indices()
            .find(|&(_, c)| !ok(c))
            .map_or(text.len(), |(j, _)| i + j);
        let p = text[i..end].trim_end_matches(['.', '-']);
        let after = text[end..].chars().next().unwrap_or(' ');
        let placeholder = p.contains("NNNNN")
            || p.chars().any(|c| c.is_ascii_uppercase()) && p.len() > top.len() && {
                // An upper-case word stands for a name (`scenes/NAME.toml`), except in
                // real file names (README.md, REPORT.md).
                let last = p.rsplit('/').next().unwrap_or("");
                last.chars().filter(|c| c.is_ascii_uppercase()).count() > 1
                    && !["README.md", "REPORT.md"].contains(&last)
            };
        if p.len() > top.len() && !placeholder && !"*<{".contains(after) {
            out.insert(p.to_string());
        }
    }
    out
}

/// The names after `--example` in `text`.
fn examples(text: &str) -> BTreeSet<String> {
    text.split("--example ")
        .skip(1)
        .filter_map(|rest| {
            let name: String = rest
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            (!name.is_empty()).then_some(name)
        })
        .collect()
}

#[test]
fn path_finder_reads_paths_and_skips_placeholders() {
    let p = paths(
        "see `src/core/engine.rs`, scenes/fig2-r0.95.toml and (tests/scenes/bad/); \
         not out/x, figures/*.svg, scenes/NAME.toml, task-NNNNN, xsrc/a.rs",
    );
    let want: BTreeSet<String> = [
        "src/core/engine.rs",
        "scenes/fig2-r0.95.toml",
        "tests/scenes/bad/",
    ]
    .map(String::from)
    .into();
    assert_eq!(p, want);
    assert_eq!(
        examples("run `cargo run --release --example mixture_in_code -- quick`"),
        ["mixture_in_code".to_string()].into()
    );
}

#[test]
fn every_path_the_documents_name_exists() {
    let mut missing = vec![];
    for name in ["README.md", "REPORT.md"] {
        let named = paths(&doc(name));
        assert!(named.len() > 20, "{name}: only {} paths found", named.len());
        for p in named {
            if !root().join(&p).exists() {
                missing.push(format!("{name}: {p}"));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "named but missing:\n{}",
        missing.join("\n")
    );
}

#[test]
fn every_example_the_documents_name_exists() {
    let mut named = BTreeSet::new();
    for name in ["README.md", "REPORT.md"] {
        named.extend(examples(&doc(name)));
    }
    assert!(
        named.contains("mixture_in_code"),
        "README names the front door"
    );
    for e in &named {
        assert!(
            root().join("examples").join(format!("{e}.rs")).exists(),
            "--example {e} is named but examples/{e}.rs does not exist"
        );
    }
}

/// The built example `name` beside this test binary (`target/<profile>/examples/`).
fn example_binary(name: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("test binary path");
    let profile = exe
        .parent()
        .and_then(Path::parent)
        .expect("target/<profile>/deps/");
    let bin = profile
        .join("examples")
        .join(format!("{name}{}", std::env::consts::EXE_SUFFIX));
    assert!(
        bin.exists(),
        "{} is not built: `cargo test --release` builds the examples with the tests \
         (or `cargo build --release --examples`)",
        bin.display()
    );
    bin
}

/// Each example, shortened, exits 0 and prints what its documentation says.
#[test]
fn each_example_runs_shortened() {
    let runs: &[(&str, &[&str], &str)] = &[
        ("mixture_in_code", &["quick"], "pressure tensor"),
        (
            "flow_modes",
            &["haff", "64", "2", "0.9", "0", "4"],
            "K =  1",
        ),
        (
            "flow_modes",
            &["gamma", "40", "4", "40", "2", "0.9"],
            "T_L/T_S",
        ),
        (
            "rough_hcs",
            &["engine", "0.95", "0", "64", "0.2", "2"],
            "mean field",
        ),
        (
            "rough_hcs",
            &["dsmc", "0.95", "0", "2000", "1"],
            "mean field",
        ),
    ];
    let mut ran = BTreeSet::new();
    for (name, args, want) in runs {
        let o = Command::new(example_binary(name))
            .current_dir(root())
            .args(*args)
            .output()
            .expect("run the example");
        let out = String::from_utf8_lossy(&o.stdout);
        assert!(
            o.status.success(),
            "{name} {args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(out.contains(want), "{name} {args:?} printed:\n{out}");
        ran.insert(name.to_string());
    }
    // Every example in examples/ is run above.
    for f in std::fs::read_dir(root().join("examples")).unwrap() {
        let f = f.unwrap().path();
        if f.extension().is_some_and(|e| e == "rs") {
            let stem = f.file_stem().unwrap().to_string_lossy().into_owned();
            assert!(ran.contains(&stem), "examples/{stem}.rs is not run here");
        }
    }
}
