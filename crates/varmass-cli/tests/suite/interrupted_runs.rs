//! Issue 4 (review): an interrupted `varmass run --out DIR` leaves no hidden
//! `.DIR.varmass-tmp-PID/` folder. SIGTERM and SIGINT remove it before the
//! process exits (code 130); folders left by processes that are gone (a
//! SIGKILL) are tidied by the next run into DIR, and an old output that an
//! interruption left moved aside goes back into DIR. Nothing else is touched.

use std::fs;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::common::{example, scratch, varmass_in};

/// A PID above Linux's largest (`pid_max` is at most 2^22), so no process has it.
const DEAD_PID: u32 = 4_194_999;

fn hidden(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".varmass-"))
        .collect();
    names.sort();
    names
}

/// An ODE that takes many seconds: a fast oscillator over a long span.
const SLOW: &str = "[scenario]\nkind = \"ode\"\n[ode]\nvariables = [\"x\", \"v\"]\ninitial = [1.0, 0.0]\nrhs = [\"v\", \"-1e6 * x\"]\nspan = [0.0, 1e5]\n[integrator]\nrtol = 1e-12\natol = 1e-12\nmax_steps = 1000000000\n[output]\ngrid_step = 100.0\n";

#[cfg(target_os = "linux")]
#[test]
fn a_signal_during_the_run_removes_the_temporary_folder() {
    for signal in ["TERM", "INT"] {
        let dir = scratch("signal");
        fs::write(dir.join("slow.toml"), SLOW).unwrap();
        let child = Command::new(env!("CARGO_BIN_EXE_varmass"))
            .args(["run", "slow.toml", "--out", "result"])
            .current_dir(&dir)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let temporary = dir.join(format!(".result.varmass-tmp-{}", child.id()));
        let start = Instant::now();
        while !temporary.join("trajectory.csv").exists() {
            assert!(
                start.elapsed() < Duration::from_secs(30),
                "no temporary folder"
            );
            std::thread::sleep(Duration::from_millis(10));
        }
        std::thread::sleep(Duration::from_millis(100));
        let killed = Command::new("kill")
            .args([format!("-{signal}"), child.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let output = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(130), "SIG{signal}: {stderr}");
        assert!(stderr.contains("interrupted"), "{stderr}");
        assert!(hidden(&dir).is_empty(), "SIG{signal}: {:?}", hidden(&dir));
        assert!(!dir.join("result").exists());
    }
}

#[test]
fn the_next_run_tidies_what_dead_runs_left() {
    let dir = scratch("stale");
    let path = example("ode-oscillator");
    let path = path.to_str().unwrap();
    // A previous output, moved aside by a run killed in the middle of its
    // swap (so `result` is missing), and that run's finished temporary folder.
    let ran = varmass_in(&dir, &["run", path, "--out", "result"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let old = dir.join(format!(".result.varmass-old-{DEAD_PID}"));
    fs::rename(dir.join("result"), &old).unwrap();
    let temporary = dir.join(format!(".result.varmass-tmp-{DEAD_PID}"));
    fs::create_dir_all(&temporary).unwrap();
    fs::write(temporary.join("trajectory.csv"), "t [s]\n0\n").unwrap();
    // A dead run's folder holding a file varmass does not write: kept.
    let foreign = dir.join(format!(".result.varmass-tmp-{}", DEAD_PID - 1));
    fs::create_dir_all(&foreign).unwrap();
    fs::write(foreign.join("mine.txt"), "keep").unwrap();
    // A folder of a process that is running (this test): kept.
    let live = dir.join(format!(".result.varmass-tmp-{}", std::process::id()));
    fs::create_dir_all(&live).unwrap();
    // Another DIR's folder: not this run's business.
    let other = dir.join(format!(".other.varmass-tmp-{DEAD_PID}"));
    fs::create_dir_all(&other).unwrap();

    let burn = example("ode-tsiolkovsky-burn");
    let ran = varmass_in(&dir, &["run", burn.to_str().unwrap(), "--out", "result"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    assert!(ran.stderr.contains("restored"), "{}", ran.stderr);
    assert!(ran.stderr.contains("removed"), "{}", ran.stderr);
    let summary = fs::read_to_string(dir.join("result/summary.json")).unwrap();
    assert!(summary.contains("burnout"), "{summary}");
    let mut left = vec![
        format!(".other.varmass-tmp-{DEAD_PID}"),
        format!(".result.varmass-tmp-{}", DEAD_PID - 1),
        format!(".result.varmass-tmp-{}", std::process::id()),
    ];
    left.sort();
    assert_eq!(hidden(&dir), left);
    assert_eq!(
        fs::read_to_string(foreign.join("mine.txt")).unwrap(),
        "keep"
    );
}

#[test]
fn a_stale_old_output_is_removed_when_the_folder_is_back() {
    // The swap was cut after the new output went in: the old one is removed.
    let dir = scratch("stale-old");
    let path = example("ode-oscillator");
    let path = path.to_str().unwrap();
    let ran = varmass_in(&dir, &["run", path, "--out", "result"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let ran = varmass_in(&dir, &["run", path, "--out", "kept"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let old = dir.join(format!(".result.varmass-old-{DEAD_PID}"));
    fs::rename(dir.join("kept"), &old).unwrap();
    let ran = varmass_in(&dir, &["run", path, "--out", "result"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    assert!(hidden(&dir).is_empty(), "{:?}", hidden(&dir));
    assert!(dir.join("result/summary.json").is_file());
}
