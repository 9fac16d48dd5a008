//! The CI's fuzz run: a fixed seed and count of mutated bundled examples,
//! each read, built, described and solved for at most
//! `varmass_fuzz::MAX_STEPS` steps, with no panic, no refusal without a
//! position inside the file, and no exit-0 result that is not finite or
//! whose masses are negative; then a smaller run with the trajectories kept.
//! The longer run is one command (docs/testing.md).

use std::time::Instant;

use varmass_cli::examples::EXAMPLES;
use varmass_fuzz::{fuzz, make_case, reproducer, Settings};

/// The CI run's seed.
const SEED: u64 = 20_261_218;
/// Cases of the CI run: 17.5 s of wall time in release mode on this
/// project's shared 2-core machine.
const COUNT: u64 = 30_000;

/// Known findings of this seed, left to be fixed (docs/testing.md, "Known
/// findings"): none since the library checks its models' invariants at
/// every event and applies burns within round-off in closed form (cases
/// 14459, a drum spun at 9.2e18 rad/s, and 21295, a first stage burning in
/// 1e-300 s, were exit-0 runs with a negative mass; they are now a solver
/// failure and a right answer). A known case that stops being a finding is
/// reported on stderr, to be taken off this list.
const KNOWN: &[(u64, &str)] = &[];

#[test]
fn a_fixed_seed_of_mutated_examples_gives_no_finding() {
    let start = Instant::now();
    let tally = fuzz(SEED, COUNT, &[], Settings::default(), |_, _| {});
    let seconds = start.elapsed().as_secs_f64();
    eprintln!("{}wall time: {seconds:.1} s", tally.to_text());
    let findings: Vec<String> = tally
        .findings
        .iter()
        .filter(|(case, outcome)| !KNOWN.contains(&(case.index, outcome.class.name())))
        .map(|(case, outcome)| reproducer(SEED, case, outcome))
        .collect();
    for (index, class) in KNOWN {
        if !tally.findings.iter().any(|(case, _)| case.index == *index) {
            eprintln!("known finding {index} ({class}) is no longer one: take it off KNOWN");
        }
    }
    assert!(findings.is_empty(), "{}", findings.join("\n\n"));
    assert_eq!(tally.runs, COUNT);
    // The run reaches past the reader: some cases solve, some fail to solve.
    assert!(tally.count("ok") > COUNT / 10, "{}", tally.to_text());
    assert!(
        tally.count("refused (2)") > COUNT / 10,
        "{}",
        tally.to_text()
    );
    assert!(tally.count("solver failure (1)") > 0, "{}", tally.to_text());
}

#[test]
fn a_fixed_seed_with_the_trajectories_kept_gives_no_finding() {
    // The rows of trajectory.csv kept in memory (as the Python bindings and
    // `--out` take them): 5000 cases, 2.9 s.
    let settings = Settings {
        trajectory: true,
        ..Settings::default()
    };
    let tally = fuzz(SEED + 1, 5_000, &[], settings, |_, _| {});
    eprintln!("{}", tally.to_text());
    let findings: Vec<String> = tally
        .findings
        .iter()
        .map(|(case, outcome)| reproducer(SEED + 1, case, outcome))
        .collect();
    assert!(findings.is_empty(), "{}", findings.join("\n\n"));
    assert!(tally.count("ok") > 500, "{}", tally.to_text());
}

#[test]
fn a_case_depends_only_on_its_seed_and_index() {
    let case = make_case(7, 123, &[]);
    let again = make_case(7, 123, EXAMPLES);
    assert_eq!(case.example, again.example);
    assert_eq!(case.text, again.text);
    assert_eq!(case.mutations, again.mutations);
    let texts: std::collections::HashSet<String> =
        (0..20).map(|k| make_case(7, k, &[]).text).collect();
    assert!(texts.len() >= 15, "{} distinct texts of 20", texts.len());
}
