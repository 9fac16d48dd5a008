//! Issue 4 (review): `varmass run --out DIR` replaces DIR only when DIR is
//! varmass's own output — empty, or nothing but trajectory.csv,
//! summary.json, plot.svg and plot.png with a summary.json that is a
//! varmass summary — and refuses anything else with exit code 2, losing
//! nothing.

use std::fs;
use std::path::Path;

use crate::common::{example, scratch, varmass_in};

/// Every file under `folder` with its content, sorted, to compare a folder
/// before and after.
fn snapshot(folder: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files = Vec::new();
    let mut pending = vec![folder.to_path_buf()];
    while let Some(dir) = pending.pop() {
        for entry in fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                pending.push(path);
            } else {
                let name = path.strip_prefix(folder).unwrap().display().to_string();
                files.push((name, fs::read(&path).unwrap()));
            }
        }
    }
    files.sort();
    files
}

/// The hidden `.NAME.varmass-*` folders in `dir`.
fn hidden(dir: &Path) -> Vec<String> {
    fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".varmass-"))
        .collect()
}

#[test]
fn out_refuses_a_project_with_a_foreign_summary() {
    // The review's case: a project folder with its own summary.json.
    let dir = scratch("project");
    let project = dir.join("proj");
    fs::create_dir_all(project.join("src")).unwrap();
    fs::write(project.join("summary.json"), "{\"tool\":\"other\"}\n").unwrap();
    fs::write(project.join("src/main.rs"), "x\n").unwrap();
    let before = snapshot(&project);
    let path = example("two-stage");
    let ran = varmass_in(&dir, &["run", path.to_str().unwrap(), "--out", "proj"]);
    assert_eq!(ran.code, 2, "{}", ran.stderr);
    assert!(
        ran.stderr.contains("not a varmass output"),
        "{}",
        ran.stderr
    );
    assert!(ran.stderr.contains("`src/`"), "{}", ran.stderr);
    assert!(ran.stdout.is_empty(), "{}", ran.stdout);
    assert_eq!(snapshot(&project), before, "the project is untouched");
    assert!(hidden(&dir).is_empty(), "{:?}", hidden(&dir));
}

#[test]
fn out_refuses_only_varmass_names_with_a_foreign_summary() {
    // Only varmass's file names, but the summary is someone else's.
    let dir = scratch("foreign-summary");
    let out = dir.join("result");
    fs::create_dir_all(&out).unwrap();
    fs::write(out.join("summary.json"), "{\"tool\":\"other\"}\n").unwrap();
    fs::write(out.join("trajectory.csv"), "a,b\n1,2\n").unwrap();
    let before = snapshot(&out);
    let path = example("ode-oscillator");
    let ran = varmass_in(&dir, &["run", path.to_str().unwrap(), "--out", "result"]);
    assert_eq!(ran.code, 2, "{}", ran.stderr);
    assert!(
        ran.stderr
            .contains("its summary.json is not a varmass summary"),
        "{}",
        ran.stderr
    );
    assert_eq!(snapshot(&out), before);
    // Not JSON at all, and no summary.json: refused as well.
    fs::write(out.join("summary.json"), "not json").unwrap();
    let ran = varmass_in(&dir, &["run", path.to_str().unwrap(), "--out", "result"]);
    assert_eq!(ran.code, 2, "{}", ran.stderr);
    fs::remove_file(out.join("summary.json")).unwrap();
    let ran = varmass_in(&dir, &["run", path.to_str().unwrap(), "--out", "result"]);
    assert_eq!(ran.code, 2, "{}", ran.stderr);
    assert!(
        ran.stderr.contains("holds no summary.json"),
        "{}",
        ran.stderr
    );
    assert_eq!(
        fs::read_to_string(out.join("trajectory.csv")).unwrap(),
        "a,b\n1,2\n"
    );
    assert!(hidden(&dir).is_empty(), "{:?}", hidden(&dir));
}

#[test]
fn out_refuses_a_previous_output_with_a_file_added() {
    let dir = scratch("added");
    let out = dir.join("result");
    let path = example("ode-oscillator");
    let ran = varmass_in(&dir, &["run", path.to_str().unwrap(), "--out", "result"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    fs::write(out.join("notes.txt"), "my notes").unwrap();
    fs::create_dir_all(out.join("figures")).unwrap();
    fs::write(out.join("figures/fig1.png"), "png").unwrap();
    let before = snapshot(&out);
    let ran = varmass_in(&dir, &["run", path.to_str().unwrap(), "--out", "result"]);
    assert_eq!(ran.code, 2, "{}", ran.stderr);
    assert!(
        ran.stderr.contains("`figures/`") && ran.stderr.contains("`notes.txt`"),
        "{}",
        ran.stderr
    );
    assert_eq!(snapshot(&out), before);
    // Taken out again, the folder is an output and is replaced.
    fs::remove_file(out.join("notes.txt")).unwrap();
    fs::remove_dir_all(out.join("figures")).unwrap();
    let other = example("ode-tsiolkovsky-burn");
    let ran = varmass_in(&dir, &["run", other.to_str().unwrap(), "--out", "result"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let summary = fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(summary.contains("burnout"), "{summary}");
    assert!(hidden(&dir).is_empty(), "{:?}", hidden(&dir));
}

#[test]
fn out_fills_an_empty_folder_and_refuses_a_file_or_link() {
    let dir = scratch("empty");
    let out = dir.join("result");
    fs::create_dir_all(&out).unwrap();
    let path = example("ode-oscillator");
    let ran = varmass_in(&dir, &["run", path.to_str().unwrap(), "--out", "result"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    assert!(out.join("summary.json").is_file());
    fs::write(dir.join("a-file"), "text").unwrap();
    let ran = varmass_in(&dir, &["run", path.to_str().unwrap(), "--out", "a-file"]);
    assert_eq!(ran.code, 2, "{}", ran.stderr);
    assert_eq!(fs::read_to_string(dir.join("a-file")).unwrap(), "text");
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink(&out, dir.join("link")).unwrap();
        let ran = varmass_in(&dir, &["run", path.to_str().unwrap(), "--out", "link"]);
        assert_eq!(ran.code, 2, "{}", ran.stderr);
        assert!(ran.stderr.contains("symbolic link"), "{}", ran.stderr);
        assert!(out.join("summary.json").is_file());
    }
}
