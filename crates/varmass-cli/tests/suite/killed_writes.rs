//! `varmass run --out DIR` never leaves DIR half-written: killed (SIGKILL,
//! which no handler sees) at seven moments of a run that streams a 29 MB
//! trajectory and then writes its summary and plots, DIR is afterwards the
//! previous complete output, the new complete output, or absent (killed
//! between the swap's two renames, the previous output then waits beside it
//! and goes back at the next run), never a mix; the next run succeeds and
//! tidies everything. A parent of DIR that is a file, or that may not be
//! written to, is refused with exit code 2 and nothing is left behind.

use std::fs;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Instant;

use crate::common::{scratch, varmass_in};

/// An oscillator sampled every 1 ms for 600 s: a 29 MB trajectory.csv,
/// written in about 0.4 s, then its plots (SVG and PNG).
const LONG: &str = "[scenario]\nkind = \"ode\"\n[ode]\nvariables = [\"x\", \"v\"]\ninitial = [1.0, 0.0]\nrhs = [\"v\", \"-x\"]\nspan = [0.0, 600.0]\n[output]\ngrid_step = 0.001\n";

/// A short run of another oscillator: the previous output in DIR.
const SHORT: &str = "[scenario]\nkind = \"ode\"\n[ode]\nvariables = [\"x\", \"v\"]\ninitial = [2.0, 0.0]\nrhs = [\"v\", \"-x\"]\nspan = [0.0, 10.0]\n[output]\ngrid_step = 0.5\n";

/// Every file of `folder` (flat: an output folder has no subfolders) with
/// its bytes, sorted; `None` when it does not exist.
fn snapshot(folder: &Path) -> Option<Vec<(String, Vec<u8>)>> {
    let entries = fs::read_dir(folder).ok()?;
    let mut files: Vec<(String, Vec<u8>)> = entries
        .map(|e| {
            let path = e.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            (name, fs::read(&path).unwrap())
        })
        .collect();
    files.sort();
    Some(files)
}

fn names(files: &Option<Vec<(String, Vec<u8>)>>) -> Vec<(String, usize)> {
    files
        .iter()
        .flatten()
        .map(|(n, b)| (n.clone(), b.len()))
        .collect()
}

/// The names in `dir` other than the scenario files.
fn left_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !n.ends_with(".toml"))
        .collect();
    names.sort();
    names
}

/// The size of `path`, 0 if it is missing.
fn size(path: &Path) -> u64 {
    fs::metadata(path).map_or(0, |m| m.len())
}

/// Whether a moment is reached, from the run's temporary folder and the
/// place its old output is moved aside to.
type Reached = fn(&Path, &Path) -> bool;

/// The moments of a kill, each a condition on the run's temporary folder
/// and DIR's hidden siblings: as soon as the temporary folder exists, with
/// 1 MB, 10 MB and 25 MB of trajectory written, once the summary is
/// written (the plots then follow), once a plot is, and once the old output
/// is moved aside (the swap; the poll may miss it).
const MOMENTS: &[(&str, Reached)] = &[
    ("temporary folder made", |tmp, _| tmp.exists()),
    ("1 MB of trajectory", |tmp, _| {
        size(&tmp.join("trajectory.csv")) > 1 << 20
    }),
    ("10 MB of trajectory", |tmp, _| {
        size(&tmp.join("trajectory.csv")) > 10 << 20
    }),
    ("25 MB of trajectory", |tmp, _| {
        size(&tmp.join("trajectory.csv")) > 25 << 20
    }),
    ("summary written", |tmp, _| {
        tmp.join("summary.json").exists()
    }),
    ("a plot written", |tmp, _| {
        tmp.join("plot.svg").exists() || tmp.join("plot.png").exists()
    }),
    ("old output moved aside", |_, old| old.exists()),
];

#[cfg(target_os = "linux")]
#[test]
fn a_run_killed_at_any_moment_leaves_the_old_output_or_the_new_one() {
    let reference = scratch("killed-reference");
    fs::write(reference.join("long.toml"), LONG).unwrap();
    fs::write(reference.join("short.toml"), SHORT).unwrap();
    let ran = varmass_in(&reference, &["run", "short.toml", "--out", "old"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let ran = varmass_in(&reference, &["run", "long.toml", "--out", "new"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let old = snapshot(&reference.join("old")).unwrap();
    let new = snapshot(&reference.join("new")).unwrap();
    assert!(new
        .iter()
        .any(|(n, b)| n == "trajectory.csv" && b.len() > 27 << 20));
    assert!(new.iter().any(|(n, _)| n == "plot.png"));

    let mut seen = Vec::new();
    for (moment, reached) in MOMENTS {
        let dir = scratch("killed");
        fs::write(dir.join("long.toml"), LONG).unwrap();
        fs::write(dir.join("short.toml"), SHORT).unwrap();
        let ran = varmass_in(&dir, &["run", "short.toml", "--out", "result"]);
        assert_eq!(ran.code, 0, "{}", ran.stderr);
        let mut child = Command::new(env!("CARGO_BIN_EXE_varmass"))
            .args(["run", "long.toml", "--out", "result"])
            .current_dir(&dir)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let temporary = dir.join(format!(".result.varmass-tmp-{}", child.id()));
        let moved = dir.join(format!(".result.varmass-old-{}", child.id()));
        let start = Instant::now();
        while !reached(&temporary, &moved) && child.try_wait().unwrap().is_none() {
            assert!(start.elapsed().as_secs() < 60, "{moment}: never reached");
            std::thread::yield_now();
        }
        let killed_running = child.try_wait().unwrap().is_none();
        child.kill().unwrap(); // SIGKILL
        child.wait().unwrap();
        let after = snapshot(&dir.join("result"));
        let state = if after.is_none() {
            "absent"
        } else if after.as_ref() == Some(&old) {
            "old"
        } else if after.as_ref() == Some(&new) {
            "new"
        } else {
            panic!(
                "killed at `{moment}`: result/ is a mix: {:?}",
                names(&after)
            )
        };
        // Killed while writing, the previous output is all there is.
        if killed_running && *moment != "old output moved aside" {
            assert_eq!(state, "old", "killed at `{moment}`");
        }
        seen.push((*moment, killed_running, state));
        // The next run puts the new output in place and tidies what the dead one left.
        let ran = varmass_in(&dir, &["run", "long.toml", "--out", "result"]);
        assert_eq!(ran.code, 0, "{}", ran.stderr);
        assert_eq!(snapshot(&dir.join("result")).as_ref(), Some(&new));
        assert_eq!(left_in(&dir), ["result"], "after a kill at `{moment}`");
    }
    eprintln!("kills (moment, killed while running, result/ after): {seen:?}");
    // The kills during the trajectory and the summary did land on a running process.
    assert!(seen[..5].iter().all(|(_, running, _)| *running), "{seen:?}");
}

#[test]
fn a_parent_that_is_a_file_is_refused_and_nothing_is_left() {
    let dir = scratch("parent-file");
    fs::write(dir.join("short.toml"), SHORT).unwrap();
    fs::write(dir.join("plain"), "a file").unwrap();
    let ran = varmass_in(&dir, &["run", "short.toml", "--out", "plain/result"]);
    assert_eq!(ran.code, 2, "{}", ran.stderr);
    assert!(ran.stderr.contains("plain/result"), "{}", ran.stderr);
    assert_eq!(left_in(&dir), ["plain"]);
    assert_eq!(fs::read_to_string(dir.join("plain")).unwrap(), "a file");
}

/// Whether this process runs as root, for whom permissions are not enforced.
fn is_root() -> bool {
    Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
}

#[cfg(unix)]
#[test]
fn a_read_only_parent_is_refused_and_nothing_is_left() {
    use std::os::unix::fs::PermissionsExt;
    if is_root() {
        // Root writes into a read-only folder; sysfs refuses even root a new
        // folder (EPERM), so it stands for a parent that may not be written.
        let sys = std::path::Path::new("/sys/varmass-test-out");
        let refused = |e: std::io::Error| {
            matches!(
                e.kind(),
                std::io::ErrorKind::PermissionDenied | std::io::ErrorKind::ReadOnlyFilesystem
            )
        };
        if fs::create_dir(sys).is_err_and(refused) {
            let dir = scratch("parent-sysfs");
            fs::write(dir.join("short.toml"), SHORT).unwrap();
            let ran = varmass_in(&dir, &["run", "short.toml", "--out", sys.to_str().unwrap()]);
            assert_eq!(ran.code, 2, "{}", ran.stderr);
            assert!(!sys.exists());
        } else {
            // The parent that is a file, above, takes the same path of the code.
            eprintln!("running as root without sysfs: a read-only parent is not checked");
        }
        return;
    }
    let dir = scratch("parent-read-only");
    fs::write(dir.join("short.toml"), SHORT).unwrap();
    let parent = dir.join("locked");
    fs::create_dir(&parent).unwrap();
    fs::set_permissions(&parent, fs::Permissions::from_mode(0o555)).unwrap();
    let ran = varmass_in(&dir, &["run", "short.toml", "--out", "locked/result"]);
    fs::set_permissions(&parent, fs::Permissions::from_mode(0o755)).unwrap();
    assert_eq!(ran.code, 2, "{}", ran.stderr);
    assert!(fs::read_dir(&parent).unwrap().next().is_none());
}
