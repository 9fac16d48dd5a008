//! Helpers of the command-line tests: running the built `varmass` binary,
//! scratch folders, the repository's example files.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

use serde_json::Value;

/// What a run of the binary gave.
pub struct Ran {
    /// Exit code.
    pub code: i32,
    /// Standard output.
    pub stdout: String,
    /// Standard error.
    pub stderr: String,
}

fn collect(output: Output) -> Ran {
    Ran {
        code: output.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&output.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
    }
}

/// Runs `varmass` with `args` in `dir`.
pub fn varmass_in(dir: &Path, args: &[&str]) -> Ran {
    let output = Command::new(env!("CARGO_BIN_EXE_varmass"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the varmass binary runs");
    collect(output)
}

/// Runs `varmass` with `args` in the repository root.
pub fn varmass(args: &[&str]) -> Ran {
    varmass_in(&repository(), args)
}

/// The repository root.
pub fn repository() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A bundled example's path.
pub fn example(name: &str) -> PathBuf {
    repository().join("examples").join(format!("{name}.toml"))
}

/// A fresh, empty scratch folder, removed when dropped.
pub struct Scratch(PathBuf);

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A fresh, empty scratch folder.
pub fn scratch(tag: &str) -> Scratch {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let n = COUNTER.fetch_add(1, Ordering::SeqCst);
    let dir = std::env::temp_dir().join(format!("varmass-test-{}-{tag}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    Scratch(dir)
}

/// Relative difference |a - b| / |b|.
pub fn relative(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// Writes `text` as `s.toml` in a scratch folder named after `tag`, runs
/// `check` and `run` on it, and expects exit code 2 with the message at
/// `line`:`column` holding every one of `needles`, no panic, and nothing on
/// standard output.
pub fn refused_at(tag: &str, text: &str, line: usize, column: usize, needles: &[&str]) {
    let dir = scratch(tag);
    std::fs::write(dir.join("s.toml"), text).unwrap();
    for command in ["check", "run"] {
        let ran = varmass_in(&dir, &[command, "s.toml"]);
        assert_eq!(ran.code, 2, "{command}: {}", ran.stderr);
        let place = format!("s.toml:{line}:{column}: ");
        assert!(
            ran.stderr.contains(&place),
            "expected {place} in:\n{}",
            ran.stderr
        );
        for needle in needles {
            assert!(
                ran.stderr.contains(needle),
                "expected {needle:?} in:\n{}",
                ran.stderr
            );
        }
        assert!(!ran.stderr.contains("panicked"), "{}", ran.stderr);
        assert!(ran.stdout.is_empty(), "{}", ran.stdout);
    }
}

/// The 1-based line and column of the first `needle` in `text`.
pub fn place(text: &str, needle: &str) -> (usize, usize) {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle} not in the text"));
    let line = text[..at].matches('\n').count() + 1;
    let start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    (line, text[start..at].chars().count() + 1)
}

/// The `line:column` the first line of `stderr` names (`file:line:column: ...`).
pub fn position(stderr: &str) -> (usize, usize) {
    let first = stderr.lines().next().unwrap_or("");
    let mut parts = first.split(':').skip(2);
    let line = parts.next().and_then(|p| p.trim().parse().ok());
    let column = parts.next().and_then(|p| p.trim().parse().ok());
    (line.unwrap_or(0), column.unwrap_or(0))
}

/// Loads `text` in-process; true when it gives a scenario or an error, false
/// when it panics.
pub fn survives(text: &str) -> bool {
    let source = varmass_cli::source::Source::new("fuzz.toml", text.to_string());
    std::panic::catch_unwind(|| {
        let _ = varmass_cli::kinds::load_source(&source).map(|_| ());
    })
    .is_ok()
}

/// Asserts that every prefix of each text (cut at a character boundary),
/// and 400 copies of it with one byte replaced by a character that matters
/// to TOML and to formulas (chosen by a xorshift generator from `seed`),
/// load without a panic. Returns the number of texts tried.
pub fn assert_truncated_and_garbled_survive(texts: &[String], seed: u64) -> usize {
    let mut tried = 0;
    for text in texts {
        for end in (0..=text.len()).filter(|&i| text.is_char_boundary(i)) {
            assert!(
                survives(&text[..end]),
                "truncated at {end}:\n{}",
                &text[..end]
            );
            tried += 1;
        }
        let bytes = text.as_bytes();
        let mut state = seed;
        for _ in 0..400 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let at = (state % bytes.len() as u64) as usize;
            let alphabet = b"[]{}=\",'\n#^()-*/.0e9xk ";
            let mut garbled = bytes.to_vec();
            garbled[at] = alphabet[(state >> 32) as usize % alphabet.len()];
            let garbled = String::from_utf8_lossy(&garbled).into_owned();
            assert!(survives(&garbled), "garbled:\n{garbled}");
            tried += 1;
        }
    }
    tried
}

/// Runs the bundled example `name` with `--out` into a scratch folder named
/// after `tag`, and expects exit code 0. Returns the folder (keep it: it is
/// removed when dropped), the output folder and the run.
pub fn run_example_out(name: &str, tag: &str) -> (Scratch, PathBuf, Ran) {
    let dir = scratch(tag);
    let out = dir.join("out");
    let path = example(name);
    let ran = varmass(&[
        "run",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    (dir, out, ran)
}

/// A number in a JSON value at `pointer` (a JSON pointer), or a panic
/// naming it.
pub fn number(v: &Value, pointer: &str) -> f64 {
    v.pointer(pointer)
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("{pointer} in {v}"))
}

/// The event record named `name` in a summary JSON, or a panic naming it.
pub fn event<'a>(summary: &'a Value, name: &str) -> &'a Value {
    summary["events"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["name"] == name)
        .unwrap_or_else(|| panic!("no event {name} in {summary}"))
}

/// Runs the scenario `text` with `--json` in a scratch folder tagged
/// `tag`, asserts exit 0 and gives the summary JSON.
pub fn run_json_text(tag: &str, text: &str) -> Value {
    let dir = scratch(tag);
    std::fs::write(dir.join("s.toml"), text).unwrap();
    let ran = varmass_in(&dir, &["run", "s.toml", "--json"]);
    assert_eq!(ran.code, 0, "{tag}: {}", ran.stderr);
    serde_json::from_str(&ran.stdout).expect("--json prints JSON")
}

/// The Bella Lui weather profile, from the repository's root.
pub const BELLA_LUI_WEATHER: &str = "data/weather/bella_lui_weather_profile_2020-02-22T13Z.csv";

/// Runs the scenario `text` with `--json` in a scratch folder tagged `tag`,
/// the Bella Lui weather profile beside it as `weather.csv`; asserts exit 0
/// and gives the summary JSON.
pub fn run_json_with_weather(tag: &str, text: &str) -> Value {
    let dir = scratch(tag);
    std::fs::write(dir.join("s.toml"), text).unwrap();
    std::fs::copy(
        repository().join(BELLA_LUI_WEATHER),
        dir.join("weather.csv"),
    )
    .unwrap();
    let ran = varmass_in(&dir, &["run", "s.toml", "--json"]);
    assert_eq!(ran.code, 0, "{tag}: {}", ran.stderr);
    serde_json::from_str(&ran.stdout).expect("--json prints JSON")
}
