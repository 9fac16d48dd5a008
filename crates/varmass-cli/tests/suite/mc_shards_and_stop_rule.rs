//! `varmass mc --shard K/N` and `varmass mc-merge`: three shards merged are
//! byte for byte the single run, on 1 and 2 threads; bad shard arguments
//! and shards that do not make one run are bad input naming the argument,
//! with nothing already written lost. `--until-sem`: where the run stops
//! does not depend on the threads, and it stops at the first check whose
//! standard error is below the target. A sample's values are those of a
//! plain `varmass run` of the file with its drawn numbers written in.

use std::fs;
use std::path::Path;

use serde_json::Value;

use crate::common::{example, relative, scratch, varmass_in, Scratch};

/// The dispersed tsiolkovsky with a dry mass that is sometimes negative:
/// failing samples, whose quoted reasons hold commas, are in the table.
fn failing_text() -> String {
    fs::read_to_string(example("mc-tsiolkovsky")).unwrap()
        + "\n[[dispersion]]\nkey = \"parameters.dry\"\ndistribution = \"normal\"\nsd = 300.0\n"
}

fn ran_ok(dir: &Path, args: &[&str]) -> String {
    let ran = varmass_in(dir, args);
    assert_eq!(ran.code, 0, "{args:?}: {}", ran.stderr);
    ran.stdout
}

fn files(dir: &Path) -> (Vec<u8>, Vec<u8>) {
    (
        fs::read(dir.join("samples.csv")).unwrap(),
        fs::read(dir.join("mc_summary.json")).unwrap(),
    )
}

fn summary(dir: &Path) -> Value {
    serde_json::from_str(&fs::read_to_string(dir.join("mc_summary.json")).unwrap()).unwrap()
}

/// A folder with `s.toml` (the failing dispersion), its single run of 250
/// samples (seed 9) in `single`, and its three shards in `p1`..`p3`.
fn shards(tag: &str, threads: &str) -> Scratch {
    let dir = scratch(tag);
    fs::write(dir.join("s.toml"), failing_text()).unwrap();
    let common = ["--samples", "250", "--seed", "9", "--threads", threads];
    let mut single = vec!["mc", "s.toml", "--out", "single"];
    single.extend(common);
    ran_ok(&dir, &single);
    for k in 1..=3 {
        let (shard, out) = (format!("{k}/3"), format!("p{k}"));
        let mut args = vec!["mc", "s.toml", "--shard", &shard, "--out", &out];
        args.extend(common);
        ran_ok(&dir, &args);
    }
    dir
}

#[test]
fn merged_shards_are_byte_for_byte_the_single_run_on_one_and_two_threads() {
    for threads in ["1", "2"] {
        let dir = shards(&format!("merge{threads}"), threads);
        // In any order of the folders.
        let out = ran_ok(&dir, &["mc-merge", "p2", "p3", "p1", "--out", "merged"]);
        assert!(out.contains("merged 3 shards"), "{out}");
        let single = files(&dir.join("single"));
        assert_eq!(files(&dir.join("merged")), single);
        let s = summary(&dir.join("single"));
        let failed = s["failed"].as_u64().unwrap();
        assert!(failed > 5 && failed < 245, "{failed} failed");
        assert!(s.get("shard").is_none());
        // The shards split the indices into contiguous blocks.
        let ranges: Vec<(u64, u64)> = (1..=3)
            .map(|k| {
                let shard = &summary(&dir.join(format!("p{k}")))["shard"];
                (
                    shard["first"].as_u64().unwrap(),
                    shard["end"].as_u64().unwrap(),
                )
            })
            .collect();
        assert_eq!(ranges, [(0, 83), (83, 166), (166, 250)]);
        let rows = fs::read_to_string(dir.join("p2/samples.csv")).unwrap();
        let first = rows.lines().nth(1).unwrap();
        assert!(first.starts_with("83,"), "{first}");
    }
}

/// Runs `mc-merge` on `dirs` into the existing output `kept` and expects
/// exit 2 with every one of `needles` in the message, and `kept` unchanged.
fn merge_refused(dir: &Path, dirs: &[&str], needles: &[&str]) {
    let before = files(&dir.join("single"));
    let mut args = vec!["mc-merge"];
    args.extend(dirs);
    args.extend(["--out", "single"]);
    let ran = varmass_in(dir, &args);
    assert_eq!(ran.code, 2, "{dirs:?}: {}", ran.stderr);
    for n in needles {
        assert!(ran.stderr.contains(n), "expected {n:?} in {}", ran.stderr);
    }
    assert!(!ran.stderr.contains("panicked"), "{}", ran.stderr);
    assert_eq!(files(&dir.join("single")), before);
}

#[test]
fn shards_of_other_runs_duplicates_gaps_and_incomplete_shards_do_not_merge() {
    let dir = shards("refusals", "2");
    let run = |args: &[&str]| ran_ok(&dir, args);
    run(&[
        "mc",
        "s.toml",
        "--samples",
        "250",
        "--seed",
        "10",
        "--shard",
        "2/3",
        "--out",
        "seed10",
    ]);
    run(&[
        "mc",
        "s.toml",
        "--samples",
        "251",
        "--seed",
        "9",
        "--shard",
        "2/3",
        "--out",
        "n251",
    ]);
    run(&[
        "mc",
        "s.toml",
        "--samples",
        "250",
        "--seed",
        "9",
        "--shard",
        "2/4",
        "--out",
        "of4",
    ]);
    let changed = failing_text().replace("sd = 300.0", "sd = 301.0");
    fs::write(dir.join("t.toml"), changed).unwrap();
    run(&[
        "mc",
        "t.toml",
        "--samples",
        "250",
        "--seed",
        "9",
        "--shard",
        "2/3",
        "--out",
        "other",
    ]);
    merge_refused(
        &dir,
        &["p1", "seed10", "p3"],
        &["seed10", "the seed differs"],
    );
    merge_refused(
        &dir,
        &["p1", "n251", "p3"],
        &["n251", "the sample count differs"],
    );
    merge_refused(&dir, &["p1", "other", "p3"], &["other", "scenario file"]);
    merge_refused(&dir, &["p1", "of4", "p3"], &["of4", "a shard of 4"]);
    merge_refused(
        &dir,
        &["p1", "p2", "p2", "p3"],
        &["p2", "shard 2/3 is given twice"],
    );
    merge_refused(&dir, &["p1", "p3"], &["shard 2/3 missing"]);
    merge_refused(&dir, &["p1", "single", "p3"], &["single", "not a shard"]);
    merge_refused(&dir, &["p1", "nowhere", "p3"], &["nowhere", "cannot read"]);
    // An interrupted shard, and one whose table lost rows.
    let copy = |name: &str| {
        fs::create_dir_all(dir.join(name)).unwrap();
        for file in ["samples.csv", "mc_summary.json"] {
            fs::copy(dir.join("p2").join(file), dir.join(name).join(file)).unwrap();
        }
    };
    copy("cut");
    let mut s = summary(&dir.join("cut"));
    s["interrupted"] = Value::Bool(true);
    s["completed"] = Value::from(40);
    fs::write(dir.join("cut/mc_summary.json"), s.to_string()).unwrap();
    merge_refused(
        &dir,
        &["p1", "cut", "p3"],
        &["cut", "incomplete", "40 of its 83"],
    );
    copy("short");
    let table = fs::read_to_string(dir.join("short/samples.csv")).unwrap();
    let kept: Vec<&str> = table.lines().take(50).collect();
    fs::write(dir.join("short/samples.csv"), kept.join("\n") + "\n").unwrap();
    merge_refused(
        &dir,
        &["p1", "short", "p3"],
        &["short", "ends at sample 132"],
    );
}

#[test]
fn bad_shard_arguments_are_refused_naming_them() {
    let dir = scratch("shard-args");
    let file = example("mc-tsiolkovsky");
    let file = file.to_str().unwrap();
    for (shard, needle) in [
        ("0/3", "between 1 and 3"),
        ("4/3", "between 1 and 3"),
        ("1/0", "at least 1"),
        ("2", "not K/N"),
        ("a/3", "not a whole number"),
        ("11/20", "more shards than the 10 samples"),
    ] {
        let ran = varmass_in(
            &dir,
            &[
                "mc",
                file,
                "--samples",
                "10",
                "--shard",
                shard,
                "--out",
                "o",
            ],
        );
        assert_eq!(ran.code, 2, "{shard}: {}", ran.stderr);
        assert!(ran.stderr.contains(needle), "{shard}: {}", ran.stderr);
        assert!(ran.stderr.contains("--shard"), "{shard}: {}", ran.stderr);
        assert!(!dir.join("o").exists());
    }
}

#[test]
fn until_sem_stops_at_the_first_check_below_the_target_whatever_the_threads() {
    let dir = scratch("until");
    let file = example("mc-tsiolkovsky");
    let file = file.to_str().unwrap();
    let target = 1.5;
    for threads in ["1", "2"] {
        let out = format!("t{threads}");
        ran_ok(
            &dir,
            &[
                "mc",
                file,
                "--samples",
                "5000",
                "--seed",
                "4",
                "--until-sem",
                "burnout.v=1.5",
                "--threads",
                threads,
                "--out",
                &out,
            ],
        );
    }
    assert_eq!(files(&dir.join("t1")), files(&dir.join("t2")));
    let s = summary(&dir.join("t1"));
    let completed = s["completed"].as_u64().unwrap();
    assert_eq!(completed % 100, 0, "{completed}");
    assert!(completed < 5000, "{completed}");
    assert_eq!(s["interrupted"], false);
    assert_eq!(s["stop_rule"]["met"], true);
    let sem = s["outputs"]["burnout.v"]["standard_error"]
        .as_f64()
        .unwrap();
    assert!(sem < target, "{sem}");
    assert!(relative(s["stop_rule"]["standard_error"].as_f64().unwrap(), sem) < 1e-12);
    // At the check before, the standard error was not below the target:
    // sd / sqrt(n - 100) of the first n - 100 burnout speeds.
    let text = fs::read_to_string(dir.join("t1/samples.csv")).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let iv = header.iter().position(|h| *h == "burnout.v [m/s]").unwrap();
    let earlier: Vec<f64> = text
        .lines()
        .skip(1)
        .take(completed as usize - 100)
        .map(|l| l.split(',').nth(iv).unwrap().parse().unwrap())
        .collect();
    let n = earlier.len() as f64;
    let mean = earlier.iter().sum::<f64>() / n;
    let variance = earlier.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    assert!((variance / n).sqrt() >= target, "{}", (variance / n).sqrt());
    // An output the scenario does not have, and a target that is not positive.
    for (rule, needle) in [
        ("burnot.v=1", "did you mean `burnout.v`"),
        ("burnout.v=0", "not a positive number"),
        ("burnout.v", "not OUTPUT=TARGET"),
    ] {
        let ran = varmass_in(&dir, &["mc", file, "--samples", "300", "--until-sem", rule]);
        assert_eq!(ran.code, 2, "{rule}: {}", ran.stderr);
        assert!(ran.stderr.contains(needle), "{rule}: {}", ran.stderr);
        assert!(ran.stderr.contains("--until-sem"), "{rule}: {}", ran.stderr);
    }
}

#[test]
fn a_sample_is_the_plain_run_of_the_file_with_its_draws_written_in() {
    let dir = scratch("plain");
    let file = example("mc-tsiolkovsky");
    ran_ok(
        &dir,
        &[
            "mc",
            file.to_str().unwrap(),
            "--samples",
            "20",
            "--seed",
            "2",
            "--out",
            "out",
        ],
    );
    let text = fs::read_to_string(dir.join("out/samples.csv")).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let at = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let scenario = fs::read_to_string(&file).unwrap();
    for row in text.lines().skip(1).step_by(7) {
        let cells: Vec<&str> = row.split(',').collect();
        let (w, alpha) = (cells[at("parameters.w")], cells[at("parameters.alpha")]);
        let written = scenario
            .replace("w = 2000.0 ", &format!("w = {w} "))
            .replace("alpha = 0.05 ", &format!("alpha = {alpha} "));
        assert_ne!(written, scenario);
        fs::write(dir.join("k.toml"), &written).unwrap();
        let run: Value = serde_json::from_str(&ran_ok(&dir, &["run", "k.toml", "--json"])).unwrap();
        for (column, pointer) in [
            ("final.t [s]", "/final/t"),
            ("final.x [m]", "/final/state/x"),
            ("final.v [m/s]", "/final/state/v"),
            ("final.m [kg]", "/final/state/m"),
            ("stats.rhs_evals", "/stats/rhs_evals"),
        ] {
            let sample: f64 = cells[at(column)].parse().unwrap();
            let plain = run.pointer(pointer).and_then(Value::as_f64).unwrap();
            // Bit for bit: the same text read, the same solve.
            assert_eq!(
                sample.to_bits(),
                plain.to_bits(),
                "{column}: {sample} against {plain}"
            );
        }
    }
}
