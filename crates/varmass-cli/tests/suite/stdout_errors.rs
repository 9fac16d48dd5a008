//! Issue 4 (review): no panic when stdout cannot be written. A reader that
//! closed the pipe (`varmass run X --json | head -1`) ends the command
//! quietly with exit code 0; any other write error (`> /dev/full`) gives
//! exit code 1 and a message on stderr.

use std::fmt::Write as _;
use std::fs;
use std::process::{Command, Stdio};

use crate::common::{example, repository, scratch};

/// Runs `varmass args` with its stdout a pipe that is closed before the
/// command writes; returns (exit code, stderr).
fn with_closed_stdout(args: &[&str]) -> (i32, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_varmass"))
        .args(args)
        .current_dir(repository())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the varmass binary runs");
    drop(child.stdout.take());
    let output = child.wait_with_output().expect("varmass ends");
    (
        output.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

/// A scenario whose text summary is far larger than a pipe's buffer
/// (64 KiB), so that writing it fails on a closed pipe whenever it closes.
fn large_summary_scenario() -> String {
    let n = 32;
    let mut text = String::from("[scenario]\nkind = \"ode\"\n[ode]\n");
    let names: Vec<String> = (0..n)
        .map(|i| format!("\"long_variable_name_{i}\""))
        .collect();
    let ones = vec!["1.0"; n].join(", ");
    let zeros = vec!["\"0\""; n].join(", ");
    writeln!(text, "variables = [{}]", names.join(", ")).unwrap();
    writeln!(
        text,
        "initial = [{ones}]\nrhs = [{zeros}]\nspan = [0.0, 300.0]"
    )
    .unwrap();
    for k in 0..250 {
        writeln!(text, "[[events]]\nname = \"mark_{k}\"\nat = {}.5", k).unwrap();
    }
    text
}

#[test]
fn closed_stdout_ends_quietly_with_code_0() {
    let dir = scratch("pipe");
    let big = dir.join("big.toml");
    fs::write(&big, large_summary_scenario()).unwrap();
    let big = big.to_str().unwrap();
    let oscillator = example("ode-oscillator");
    let oscillator = oscillator.to_str().unwrap();
    for args in [
        vec!["run", big],
        vec!["run", big, "--json"],
        vec!["run", oscillator, "--json"],
        vec!["examples"],
        vec!["examples", "ascent-3dof"],
        vec!["check", oscillator],
    ] {
        let (code, stderr) = with_closed_stdout(&args);
        assert_eq!(code, 0, "{args:?}: {stderr}");
        assert!(stderr.is_empty(), "{args:?}: {stderr}");
    }
}

#[cfg(target_os = "linux")]
#[test]
fn full_stdout_fails_with_code_1_and_a_message() {
    let oscillator = example("ode-oscillator");
    let oscillator = oscillator.to_str().unwrap();
    for args in [
        vec!["run", oscillator],
        vec!["run", oscillator, "--json"],
        vec!["examples"],
        vec!["examples", "two-stage"],
        vec!["check", oscillator],
        vec!["bench", oscillator, "--repeat", "2"],
    ] {
        let full = fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let output = Command::new(env!("CARGO_BIN_EXE_varmass"))
            .args(&args)
            .current_dir(repository())
            .stdout(Stdio::from(full))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(
            stderr.starts_with("error: cannot write to standard output"),
            "{args:?}: {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert_eq!(
            stderr.matches("No space left on device").count(),
            1,
            "the cause is said once: {args:?}: {stderr}"
        );
    }
}
