//! Every documented command, run on a fresh clone of the repository, leaves the tracked
//! files (and the list of untracked ones) as they were: outputs go under `out/` (ignored)
//! unless a command is given `--report`. The runs are shortened; what they write is the
//! same kind of file as at full length.

use std::path::{Path, PathBuf};
use std::process::Command;

fn git(dir: &Path, args: &[&str]) -> String {
    let o = Command::new("git")
        .current_dir(dir)
        .args(args)
        .output()
        .expect("git runs (the test needs git, as the repository does)");
    assert!(
        o.status.success(),
        "git {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A fresh clone of the repository's committed state, in a temporary folder of its own.
fn clone(name: &str) -> PathBuf {
    let src = Path::new(env!("CARGO_MANIFEST_DIR"));
    let d = std::env::temp_dir().join(format!("edmd-clean-tree-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    git(
        src,
        &[
            "clone",
            "--quiet",
            "--no-hardlinks",
            ".",
            d.to_str().unwrap(),
        ],
    );
    d
}

/// Runs each command (the built binary) in a fresh clone; after each, no tracked file
/// has changed and nothing lies outside `out/`; then the files the help texts name exist.
fn leaves_clean(name: &str, runs: &[&[&str]], outputs: &[&str]) {
    let d = clone(name);
    assert_eq!(
        git(&d, &["status", "--porcelain"]),
        "",
        "the clone starts clean"
    );
    for args in runs {
        let o = Command::new(env!("CARGO_BIN_EXE_edmd"))
            .current_dir(&d)
            .args(*args)
            .env("EDMD_LOG", "warn")
            .output()
            .expect("run edmd");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!err.contains("panicked"), "edmd {args:?} panicked: {err}");
        // `golden --check` at this length may disagree with the golden files (exit 1);
        // what matters here is where it writes.
        let ok = o.status.success() || (args[0] == "golden" && o.status.code() == Some(1));
        assert!(ok, "edmd {args:?} failed: {err}");
        assert_eq!(
            git(&d, &["status", "--porcelain", "--untracked-files=all"]),
            "",
            "edmd {args:?} changed tracked files or left files outside out/"
        );
    }
    for f in outputs {
        assert!(d.join(f).exists(), "{f} missing");
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn runs_plots_theory_and_sweeps_leave_a_fresh_clone_clean() {
    leaves_clean(
        "run",
        &[
            &["check", "scenes/fig2-r0.95.toml"],
            &[
                "run",
                "scenes/fig2-r0.95.toml",
                "--warmup",
                "2000",
                "--collisions",
                "20000",
            ],
            &["plot", "out/profiles.csv"],
            &["sweep", "run", "tests/sweeps/small.toml", "--jobs", "2"],
            &["merge", "out/small"],
            &["theory", "scenes/mono-lines-r0.95.toml", "--nodes", "100"],
            &[
                "theory",
                "scenes/fig3-t2.toml",
                "--compare",
                "golden/fig3-t2.json",
                "--nodes",
                "100",
            ],
        ],
        &[
            "out/summary.json",
            "out/plot/profiles.svg",
            "out/small/merged/profiles.csv",
            "out/theory/mono-lines-r0.95/profiles.csv",
            "out/theory/fig3-t2/compare.md",
        ],
    );
}

/// The quick suite itself runs in `tests/validation.rs`; here one group shows where
/// `edmd validate` writes.
#[test]
fn validation_and_report_leave_a_fresh_clone_clean() {
    leaves_clean(
        "validate",
        &[
            &["validate", "--quick", "--only", "equilibrium"],
            &[
                "report",
                "--snapshot-collisions",
                "2000",
                "--run-collisions",
                "20000",
            ],
        ],
        &[
            "out/validate/report.md",
            "out/validate/equilibrium.json",
            "out/report/report.md",
            "out/report/fig2.svg",
        ],
    );
}

#[test]
fn bench_accuracy_and_golden_leave_a_fresh_clone_clean() {
    leaves_clean(
        "bench",
        &[
            &["bench", "scenes/fig2-r0.95.toml", "--collisions", "50000"],
            &["bench", "--scale", "0.001", "--max-n", "1000"],
            &[
                "accuracy",
                "tests/scenes/good/minimal.toml",
                "--collisions",
                "40000",
                "--micro",
                "16",
                "--quick",
            ],
            &[
                "golden",
                "--check",
                "--collisions",
                "20000",
                "--warmup",
                "2000",
                "--cases",
                "fig2-r1.00",
            ],
            &[
                "golden",
                "--regenerate",
                "--collisions",
                "20000",
                "--warmup",
                "2000",
                "--cases",
                "fig2-r1.00",
            ],
        ],
        &[
            "out/bench/bench.json",
            "out/bench/report.md",
            "out/accuracy/report.md",
            "out/golden/fig2-r1.00.json",
        ],
    );
}

/// With `--report` the committed files do change (the section of REPORT.md).
#[test]
fn report_flag_changes_the_committed_record() {
    let d = clone("report");
    let o = Command::new(env!("CARGO_BIN_EXE_edmd"))
        .current_dir(&d)
        .args(["bench", "--scale", "0.001", "--max-n", "1000", "--report"])
        .env("EDMD_LOG", "warn")
        .output()
        .expect("run edmd");
    assert!(o.status.success());
    let st = git(&d, &["status", "--porcelain"]);
    assert!(
        st.contains("REPORT.md") && st.contains("validation/bench.json"),
        "{st}"
    );
    let _ = std::fs::remove_dir_all(&d);
}
