//! `varmass-fuzz [--seed S] [--count N] [--example NAME]... [--save DIR]
//! [--max-steps M] [--verbose]`: runs cases 0..N of seed S (default 0
//! and 1000), each solve limited to M integrator steps (default
//! `varmass_fuzz::MAX_STEPS`; a huge M keeps the file's own limit), with
//! `--trajectory` keeping the trajectory's rows in memory as `--out` writes them (see the library's docs), prints
//! the tally and each finding and slow case; with `--save`, writes each
//! finding and slow case to DIR as a `.toml` reproducer. Exit code 0 when
//! there was no finding, 1 when there was, 2 for bad arguments.
//!
//! `varmass-fuzz --replay FILE...` runs saved reproducers (each as if it
//! were in the examples' folder, so the files it names are found) and
//! prints each one's class and time.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use varmass_cli::examples::{Example, EXAMPLES};
use varmass_fuzz::{fuzz, quietly, reproducer, run_text, Case, Outcome, Settings};

const USAGE: &str = "usage: varmass-fuzz [--seed S] [--count N] [--example NAME]... [--save DIR] [--max-steps M] [--trajectory] [--verbose]\n       varmass-fuzz --replay FILE...";

fn main() -> ExitCode {
    match main_inner() {
        Ok(code) => code,
        Err(message) => {
            eprintln!("error: {message}\n{USAGE}");
            ExitCode::from(2)
        }
    }
}

fn value<T: std::str::FromStr>(
    args: &mut impl Iterator<Item = String>,
    flag: &str,
) -> Result<T, String> {
    let text = args.next().ok_or(format!("{flag} needs a value"))?;
    text.parse()
        .map_err(|_| format!("{flag}: bad value `{text}`"))
}

fn main_inner() -> Result<ExitCode, String> {
    let mut seed = 0u64;
    let mut count = 1000u64;
    let mut examples: Vec<Example> = Vec::new();
    let mut save: Option<PathBuf> = None;
    let mut verbose = false;
    let mut settings = Settings::default();
    let mut replay: Vec<PathBuf> = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--seed" => seed = value(&mut args, "--seed")?,
            "--count" => count = value(&mut args, "--count")?,
            "--example" => {
                let name: String = value(&mut args, "--example")?;
                let found = EXAMPLES
                    .iter()
                    .find(|e| e.name == name)
                    .ok_or(format!("no bundled example `{name}`"))?;
                examples.push(*found);
            }
            "--save" => save = Some(value(&mut args, "--save")?),
            "--verbose" => verbose = true,
            "--max-steps" => settings.max_steps = value(&mut args, "--max-steps")?,
            "--trajectory" => settings.trajectory = true,
            "--replay" => {
                replay.extend(args.by_ref().map(PathBuf::from));
            }
            "--help" | "-h" => {
                println!("{USAGE}");
                return Ok(ExitCode::SUCCESS);
            }
            other => return Err(format!("unknown argument `{other}`")),
        }
    }
    if !replay.is_empty() {
        return replay_files(&replay, settings);
    }
    if let Some(dir) = &save {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    let start = Instant::now();
    let mut save_one = |case: &Case, outcome: &Outcome| {
        let finding = outcome.class.is_finding();
        if verbose || finding || outcome.is_slow() {
            eprintln!(
                "case {} ({}): {} in {:.3} s{}",
                case.index,
                case.example,
                outcome.class.name(),
                outcome.elapsed.as_secs_f64(),
                outcome
                    .class
                    .detail()
                    .filter(|_| finding)
                    .map(|d| format!("\n  {}", d.lines().next().unwrap_or("")))
                    .unwrap_or_default()
            );
        }
        if let Some(dir) = &save {
            if finding || outcome.is_slow() {
                let tag = if finding { "finding" } else { "slow" };
                let path = dir.join(format!(
                    "{tag}-seed{seed}-case{}-{}.toml",
                    case.index, case.example
                ));
                if let Err(e) = std::fs::write(&path, reproducer(seed, case, outcome)) {
                    eprintln!("cannot write {}: {e}", path.display());
                }
            }
        }
    };
    let tally = fuzz(seed, count, &examples, settings, &mut save_one);
    print!("seed: {seed}\n{}", tally.to_text());
    println!("wall time: {:.1} s", start.elapsed().as_secs_f64());
    Ok(if tally.findings.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn replay_files(files: &[PathBuf], settings: Settings) -> Result<ExitCode, String> {
    let mut any = false;
    for file in files {
        let text = std::fs::read_to_string(file)
            .map_err(|e| format!("cannot read {}: {e}", file.display()))?;
        // A reproducer's first line names its example; its files are found there.
        let example = text
            .lines()
            .next()
            .and_then(|l| l.split("from examples/").nth(1))
            .map_or_else(|| "replayed.toml".to_string(), str::to_string);
        let path = varmass_fuzz::examples_folder().join(example);
        let outcome = quietly(|| run_text(&path, &text, settings));
        any |= outcome.class.is_finding();
        println!(
            "{}: {} in {:.3} s{}",
            file.display(),
            outcome.class.name(),
            outcome.elapsed.as_secs_f64(),
            outcome
                .class
                .detail()
                .map(|d| format!("\n  {}", d.lines().next().unwrap_or("")))
                .unwrap_or_default()
        );
    }
    Ok(if any {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}
