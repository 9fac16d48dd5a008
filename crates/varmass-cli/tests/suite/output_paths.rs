//! The `--out` path is checked before the solve: a path naming the current
//! folder (`.`), a parent (`..`) or an ancestor of the current folder is
//! refused with exit code 2 and nothing written; `.` components are
//! dropped (`new/.` is the folder `new`); and the folders a failed run
//! created on the way to DIR are removed again.

use std::fs;
use std::path::Path;

use crate::common::{example, scratch, varmass_in};

/// The names in `dir`, sorted (hidden ones included).
fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn out_naming_the_current_folder_or_a_parent_is_refused_before_the_solve() {
    let dir = scratch("out-dot");
    let inner = dir.join("inner");
    fs::create_dir_all(&inner).unwrap();
    let path = example("ode-oscillator");
    let path = path.to_str().unwrap();
    for (out, why) in [
        (".", "the current folder"),
        ("./.", "the current folder"),
        ("..", "a parent folder"),
        ("../inner", "the current folder or one of its parents"),
    ] {
        let ran = varmass_in(&inner, &["run", path, "--out", out]);
        assert_eq!(ran.code, 2, "{out}: {}", ran.stderr);
        assert!(ran.stderr.contains(why), "{out}: {}", ran.stderr);
        // Refused before the solve: no summary printed, nothing written.
        assert!(ran.stdout.is_empty(), "{out}: {}", ran.stdout);
        assert!(names(&inner).is_empty(), "{out}: {:?}", names(&inner));
        assert_eq!(names(&dir), vec!["inner".to_string()], "{out}");
    }
}

#[test]
fn dot_components_of_out_name_the_folder_itself() {
    let dir = scratch("out-dot-parts");
    let path = example("ode-oscillator");
    let path = path.to_str().unwrap();
    for (out, folder) in [("new/.", "new"), ("a/b/.", "a/b"), ("./c/./d", "c/d")] {
        let ran = varmass_in(&dir, &["run", path, "--out", out]);
        assert_eq!(ran.code, 0, "{out}: {}", ran.stderr);
        assert!(dir.join(folder).join("summary.json").is_file(), "{out}");
        // Run again: the previous output is replaced.
        let ran = varmass_in(&dir, &["run", path, "--out", out]);
        assert_eq!(ran.code, 0, "{out}: {}", ran.stderr);
    }
    assert_eq!(names(&dir), vec!["a", "c", "new"]);
    assert_eq!(names(&dir.join("a")), vec!["b"]);
}

#[test]
fn a_failed_run_removes_the_folders_it_created_on_the_way_to_out() {
    // x' = 1 / (1 - t) is not finite at t = 1: the solve fails (exit 1).
    let failing = r#"[scenario]
name = "fails"
kind = "ode"

[ode]
variables = ["x"]
initial = [0.0]
rhs = ["1 / (1 - t)"]
span = [0.0, 2.0]
"#;
    let dir = scratch("out-failed-parents");
    fs::write(dir.join("s.toml"), failing).unwrap();
    fs::create_dir_all(dir.join("kept")).unwrap();
    for out in ["a/b/c", "a/b/c/.", "kept/new/out"] {
        let ran = varmass_in(&dir, &["run", "s.toml", "--out", out]);
        assert_eq!(ran.code, 1, "{out}: {}", ran.stderr);
        assert_eq!(names(&dir), vec!["kept", "s.toml"], "{out}");
        assert!(names(&dir.join("kept")).is_empty(), "{out}");
    }
}
