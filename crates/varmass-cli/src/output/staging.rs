//! The output folder of `varmass run --out DIR`, written beside DIR and
//! swapped in only when everything is written ([`Staging`]), so that an
//! existing DIR is never left half-written.
//!
//! DIR is replaced only when it is varmass's own output: empty, or holding
//! nothing but [`OUTPUT_FILES`] with a `summary.json` that parses as a
//! varmass summary ([`refusal`]). Anything else is refused (exit code 2)
//! before the run, as is a DIR whose parent is a file or may not be written
//! to (the temporary folder cannot be made there), and nothing is deleted: an old output is taken apart
//! file by file ([`remove_output`]), never with a recursive delete, so a
//! file that appeared in it meanwhile stops the removal instead of being
//! lost.
//!
//! The temporary folder is `.DIR.varmass-tmp-PID` and the old output, while
//! the new one is moved in, `.DIR.varmass-old-PID`, both beside DIR. Such
//! folders of processes that are no longer running (killed, say) are tidied
//! at the next run into DIR ([`tidy_stale`]): a stale old output is moved
//! back into DIR if DIR is missing (the swap was cut between its two
//! renames), else removed like a stale temporary folder. SIGINT, SIGTERM and
//! SIGHUP remove the temporary folder of a running `varmass run` before it
//! exits with code 130 ([`interrupt`]).

use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{Context as _, Result};

use crate::error::InputError;
use crate::output::interrupt;

/// The file whose presence marks a folder as a varmass output folder.
pub const MARKER: &str = "summary.json";

/// Every file `varmass run --out` and `varmass motor --out` write: only
/// folders holding nothing else are replaced.
pub const OUTPUT_FILES: &[&str] = &[
    "trajectory.csv",
    "summary.json",
    "plot.svg",
    "plot.png",
    "path.svg",
    "path.png",
    "motor.json",
    "thrust.svg",
    "thrust.png",
    "samples.csv",
    // Written only by a build with the feature `parquet`, but listed in
    // every build, so any build may replace such a folder.
    "samples.parquet",
    "mc_summary.json",
    "mc_histograms.svg",
    "mc_histograms.png",
    "mc_landing.svg",
    "mc_landing.png",
    "mc_running_mean.svg",
    "mc_running_mean.png",
];

/// The file that marks a folder as a `varmass motor` output.
pub const MOTOR_MARKER: &str = "motor.json";

/// The file that marks a folder as a `varmass mc` output.
pub const MC_MARKER: &str = "mc_summary.json";

/// Keys every varmass summary has at its top level.
const SUMMARY_KEYS: &[&str] = &["scenario", "kind", "units", "events", "final", "stats"];

/// Largest `summary.json` read to decide whether a folder is an output, bytes.
const MAX_SUMMARY_BYTES: u64 = 64 << 20;

/// A folder being written next to its final place.
///
/// Dropped without [`commit`](Self::commit) (a failed run), it removes
/// itself and leaves the target as it was.
#[derive(Debug)]
pub struct Staging {
    target: PathBuf,
    temporary: PathBuf,
    /// The folders above `temporary` that [`Staging::new`] created, the
    /// outermost first: removed again (if still empty) when the run fails.
    created: Vec<PathBuf>,
    committed: bool,
}

/// `target` without its `.` components (`new/.` is `new`, `a/./b` is
/// `a/b`), so that its last component is the folder's own name; refused
/// when that name is not a folder's name: `.`, `..`, or a root, and when it
/// is the current folder or one of its ancestors, which a run cannot
/// replace from inside.
fn normalized(target: &Path) -> Result<PathBuf> {
    use std::path::Component;
    let normal: PathBuf = target
        .components()
        .filter(|c| !matches!(c, Component::CurDir))
        .collect();
    let refuse = |why: &str| -> anyhow::Error {
        InputError::without_position(
            target,
            format!("--out names {why}: name the folder to write, such as `out`"),
        )
        .into()
    };
    match normal.components().next_back() {
        Some(Component::Normal(_)) => {}
        None => return Err(refuse("the current folder")),
        Some(Component::ParentDir) => return Err(refuse("a parent folder")),
        Some(_) => return Err(refuse("a root folder")),
    }
    if let (Ok(folder), Ok(here)) = (normal.canonicalize(), std::env::current_dir()) {
        if here
            .canonicalize()
            .is_ok_and(|here| here.starts_with(&folder))
        {
            return Err(refuse("the current folder or one of its parents"));
        }
    }
    Ok(normal)
}

/// The folders of `path` and above it that do not exist, the outermost
/// first.
fn missing_ancestors(path: &Path) -> Vec<PathBuf> {
    let mut missing: Vec<PathBuf> = path
        .ancestors()
        .filter(|a| !a.as_os_str().is_empty())
        .take_while(|a| !a.exists())
        .map(Path::to_path_buf)
        .collect();
    missing.reverse();
    missing
}

/// `.NAME.varmass-` beside `target`: the start of its hidden siblings' names.
fn sibling_prefix(target: &Path) -> (PathBuf, String) {
    let name = target
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    let parent = target
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    (parent.to_path_buf(), format!(".{name}.varmass-"))
}

/// The hidden sibling of `target` of kind `tag` ("tmp" or "old") for `pid`.
fn sibling(target: &Path, tag: &str, pid: u32) -> PathBuf {
    let (parent, prefix) = sibling_prefix(target);
    parent.join(format!("{prefix}{tag}-{pid}"))
}

/// Whether a marker file's JSON is the summary it should be.
type SummaryCheck = fn(&serde_json::Value) -> bool;

/// Why `folder` may not be replaced by a new output, or `None` when it may:
/// it is empty, or it holds only [`OUTPUT_FILES`] (as plain files) and its
/// `summary.json` is a varmass summary.
pub fn refusal(folder: &Path) -> Result<Option<String>> {
    let mut foreign: Vec<String> = Vec::new();
    let mut count = 0usize;
    let mut has_marker = false;
    let mut has_motor_marker = false;
    let mut has_mc_marker = false;
    for entry in
        fs::read_dir(folder).with_context(|| format!("cannot read {}", folder.display()))?
    {
        let entry = entry.with_context(|| format!("cannot read {}", folder.display()))?;
        count += 1;
        let name = entry.file_name().to_string_lossy().into_owned();
        let is_file = entry.file_type().map(|t| t.is_file()).unwrap_or(false);
        if is_file && OUTPUT_FILES.contains(&name.as_str()) {
            has_marker |= name == MARKER;
            has_motor_marker |= name == MOTOR_MARKER;
            has_mc_marker |= name == MC_MARKER;
        } else {
            let shown = if entry.file_type().map(|t| t.is_dir()).unwrap_or(false) {
                format!("{name}/")
            } else {
                name
            };
            foreign.push(shown);
        }
    }
    if count == 0 {
        return Ok(None);
    }
    if !foreign.is_empty() {
        foreign.sort();
        let shown: Vec<String> = foreign.iter().take(5).map(|n| format!("`{n}`")).collect();
        let more = match foreign.len() {
            n if n > 5 => format!(" and {} more", n - 5),
            _ => String::new(),
        };
        return Ok(Some(format!(
            "it holds files that varmass does not write ({}{more})",
            shown.join(", ")
        )));
    }
    if !has_marker && !has_motor_marker && !has_mc_marker {
        return Ok(Some(format!(
            "it holds no {MARKER} (nor {MOTOR_MARKER}, nor {MC_MARKER})"
        )));
    }
    let markers: [(bool, &str, SummaryCheck); 3] = [
        (has_marker, MARKER, is_summary),
        (
            has_motor_marker,
            MOTOR_MARKER,
            crate::commands::motor::is_motor_summary,
        ),
        (has_mc_marker, MC_MARKER, crate::commands::mc::is_mc_summary),
    ];
    for (present, marker, check) in markers {
        if !present {
            continue;
        }
        let path = folder.join(marker);
        let size = fs::metadata(&path).map(|m| m.len()).unwrap_or(u64::MAX);
        if size > MAX_SUMMARY_BYTES {
            return Ok(Some(format!(
                "its {marker} is too large to be a varmass summary"
            )));
        }
        let valid = fs::read(&path)
            .ok()
            .and_then(|bytes| serde_json::from_slice::<serde_json::Value>(&bytes).ok())
            .is_some_and(|value| check(&value));
        if !valid {
            return Ok(Some(format!("its {marker} is not a varmass summary")));
        }
    }
    Ok(None)
}

/// Whether `value` has the shape of a varmass summary: an object with a
/// string `scenario` and `kind`, objects `units`, `final` and `stats`, and
/// an array `events`.
pub fn is_summary(value: &serde_json::Value) -> bool {
    let Some(object) = value.as_object() else {
        return false;
    };
    SUMMARY_KEYS.iter().all(|k| object.contains_key(*k))
        && object["scenario"].is_string()
        && object["kind"].is_string()
        && object["units"].is_object()
        && object["events"].is_array()
        && object["final"].is_object()
        && object["stats"].is_object()
}

/// Removes an output folder that holds only [`OUTPUT_FILES`] (a stale
/// temporary folder may hold some of them): each file, then the folder,
/// which fails, leaving everything else in place, if anything else is in it.
pub fn remove_output(folder: &Path) -> std::io::Result<()> {
    for name in OUTPUT_FILES {
        let path = folder.join(name);
        if fs::symlink_metadata(&path).is_ok_and(|m| m.is_file()) {
            fs::remove_file(&path)?;
        }
    }
    fs::remove_dir(folder)
}

/// Whether process `pid` is running. Known only where `/proc` lists the
/// processes (Linux); elsewhere every process counts as running, so that
/// nothing of a live run is tidied away.
fn is_running(pid: u32) -> bool {
    let proc = Path::new("/proc");
    if !proc.join("self").exists() {
        return true;
    }
    pid == std::process::id() || proc.join(pid.to_string()).exists()
}

/// Tidies the hidden siblings `.NAME.varmass-{tmp,old}-PID` of `target`
/// left by processes that are no longer running: a stale old output goes
/// back into `target` when `target` is missing, else it is removed, as is a
/// stale temporary folder — each only when it holds nothing but varmass's
/// files. Returns what was done, one line each, for the user.
pub fn tidy_stale(target: &Path) -> Vec<String> {
    let (parent, prefix) = sibling_prefix(target);
    let Ok(entries) = fs::read_dir(&parent) else {
        return Vec::new();
    };
    let mut stale: Vec<(String, PathBuf)> = Vec::new();
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(rest) = name.strip_prefix(&prefix) else {
            continue;
        };
        let Some((tag, pid)) = rest.split_once('-') else {
            continue;
        };
        let Ok(pid) = pid.parse::<u32>() else {
            continue;
        };
        if (tag == "tmp" || tag == "old") && !is_running(pid) {
            stale.push((tag.to_string(), entry.path()));
        }
    }
    // Old outputs first: one may have to go back into the target.
    stale.sort_by_key(|(tag, _)| tag != "old");
    let mut done = Vec::new();
    for (tag, path) in stale {
        if !path.is_dir() || path.is_symlink() {
            continue;
        }
        if tag == "old" && !target.exists() && fs::rename(&path, target).is_ok() {
            done.push(format!(
                "restored {} from {} (an interrupted run had moved it there)",
                target.display(),
                path.display()
            ));
        } else if remove_output(&path).is_ok() {
            done.push(format!(
                "removed {}, left by an interrupted run",
                path.display()
            ));
        }
    }
    done
}

impl Staging {
    /// Prepares to write `target`, after tidying what interrupted runs left
    /// beside it ([`tidy_stale`]; what it did is printed on stderr). An
    /// existing `target` must be a folder that [`refusal`] accepts: empty,
    /// or a previous varmass output.
    pub fn new(target: &Path) -> Result<Self> {
        let target = &normalized(target)?;
        for line in tidy_stale(target) {
            crate::console::note(&format!("note: {line}"));
        }
        if target.is_symlink() {
            return Err(InputError::without_position(
                target,
                "--out names a symbolic link: refusing to replace it (name the folder itself)"
                    .into(),
            )
            .into());
        }
        if target.exists() {
            if !target.is_dir() {
                return Err(InputError::without_position(
                    target,
                    "--out names a file, not a folder".into(),
                )
                .into());
            }
            if let Some(why) = refusal(target)? {
                return Err(InputError::without_position(
                    target,
                    format!(
                        "--out names a folder that is not a varmass output: {why}; \
                         refusing to replace it (choose a new or empty folder, or a previous varmass output)"
                    ),
                )
                .into());
            }
        }
        let temporary = sibling(target, "tmp", std::process::id());
        if temporary.exists() {
            remove_output(&temporary)
                .with_context(|| format!("cannot remove {}", temporary.display()))?;
        }
        let mut created = missing_ancestors(&temporary);
        created.pop(); // `temporary` itself, removed as the output
        if let Err(e) = fs::create_dir_all(&temporary) {
            // Folders made before the failure go again (if still empty).
            for folder in created.iter().rev() {
                let _ = fs::remove_dir(folder);
            }
            // A parent that is a file, or that may not be written to, is a bad
            // `--out` (exit code 2); nothing was written.
            let bad_argument = matches!(
                e.kind(),
                std::io::ErrorKind::PermissionDenied
                    | std::io::ErrorKind::NotADirectory
                    | std::io::ErrorKind::ReadOnlyFilesystem
            );
            let message = format!(
                "cannot create the output folder {}: {e}",
                temporary.display()
            );
            return Err(if bad_argument {
                InputError::without_position(
                    target,
                    format!(
                        "--out: {message} (its parent must be a folder that can be written to)"
                    ),
                )
                .into()
            } else {
                anyhow::anyhow!(message)
            });
        }
        interrupt::watch(&temporary);
        Ok(Self {
            target: target.to_path_buf(),
            temporary,
            created,
            committed: false,
        })
    }

    /// The temporary folder, to write into.
    pub fn path(&self) -> &Path {
        &self.temporary
    }

    /// Puts the finished folder in place: the old `target` (if any, checked
    /// again) is renamed away, the new one renamed in, then the old one
    /// removed file by file. An interruption waits until this is done.
    pub fn commit(mut self) -> Result<()> {
        let mut active = interrupt::hold();
        let old = sibling(&self.target, "old", std::process::id());
        let had_old = self.target.exists();
        if had_old {
            if let Some(why) = refusal(&self.target)? {
                return Err(anyhow::anyhow!(
                    "{} changed during the run ({why}): it was left as it is, and the new output is not written",
                    self.target.display()
                ));
            }
            if old.exists() {
                remove_output(&old).with_context(|| format!("cannot remove {}", old.display()))?;
            }
            fs::rename(&self.target, &old)
                .with_context(|| format!("cannot move the old {} aside", self.target.display()))?;
        }
        if let Err(e) = fs::rename(&self.temporary, &self.target) {
            if had_old {
                // Put the old output back; the new one is dropped with the temporary folder.
                let _ = fs::rename(&old, &self.target);
            }
            return Err(e).with_context(|| {
                format!("cannot move the new output into {}", self.target.display())
            });
        }
        self.committed = true;
        active.retain(|p| p != &self.temporary);
        if had_old {
            remove_output(&old).with_context(|| {
                format!(
                    "the new output is in {}, but the old one could not be removed from {}",
                    self.target.display(),
                    old.display()
                )
            })?;
        }
        Ok(())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.committed {
            let _ = remove_output(&self.temporary);
            interrupt::forget(&self.temporary);
            // Only empty folders go: one that got files meanwhile stays.
            for folder in self.created.iter().rev() {
                let _ = fs::remove_dir(folder);
            }
        }
    }
}
