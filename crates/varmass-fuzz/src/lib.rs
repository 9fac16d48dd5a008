//! # varmass-fuzz
//!
//! A mutation fuzzer of the `varmass` command line on stable Rust, in
//! process: a case takes one bundled example (`varmass_cli::examples`),
//! applies one to four random mutations to its text ([`mutate`]), then reads
//! it, builds the model, describes it (what `varmass check` says) and runs a
//! short solve, as `varmass run` does (`varmass_cli::embed::run_scenario`),
//! inside `catch_unwind`; the outcome is judged by [`oracle`].
//!
//! A case is reproducible alone: its random numbers are a ChaCha8 stream
//! keyed by the run's seed, on stream number = the case's index, so case
//! `k` of seed `s` is the same text whatever the count or the examples run
//! before it.
//!
//! The solve is short: `[integrator] max_steps` is lowered to
//! [`MAX_STEPS`] (a run that needs more is a solver failure, exit 1), and
//! each case's wall time is measured; one over [`SLOW_SECONDS`] is tallied as
//! slow beside its class.

pub mod mutate;
pub mod oracle;

use std::panic::AssertUnwindSafe;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use varmass_cli::cli::Tolerances;
use varmass_cli::embed;
use varmass_cli::examples::{Example, EXAMPLES};
use varmass_cli::kinds;
use varmass_cli::source::Source;

pub use oracle::Class;

/// Most integrator steps of a case's solve (each phase's solve), unless
/// the run asks otherwise.
pub const MAX_STEPS: u64 = 5_000;

/// How each case runs.
#[derive(Debug, Clone, Copy)]
pub struct Settings {
    /// Most integrator steps of a solve (the file's own limit if lower).
    pub max_steps: u64,
    /// Whether the trajectory is kept (in memory, as the rows of
    /// `trajectory.csv`), which costs as much as writing it.
    pub trajectory: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            max_steps: MAX_STEPS,
            trajectory: false,
        }
    }
}

/// A case slower than this is tallied as slow, s.
pub const SLOW_SECONDS: f64 = 1.0;

/// The folder of the bundled examples: scenario files name motor files,
/// drag curves and weather tables relative to it.
pub fn examples_folder() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// One mutated scenario.
#[derive(Debug, Clone)]
pub struct Case {
    /// Its index in the run.
    pub index: u64,
    /// The example it was made from.
    pub example: &'static str,
    /// Its text.
    pub text: String,
    /// The mutations, in order.
    pub mutations: Vec<String>,
}

/// Case `index` of `seed`, made from one of `examples` (all bundled
/// examples when empty).
pub fn make_case(seed: u64, index: u64, examples: &[Example]) -> Case {
    let examples = if examples.is_empty() {
        EXAMPLES
    } else {
        examples
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index);
    let example = examples[(rng.next_u64() % examples.len() as u64) as usize];
    let count = 1 + mutate::below(&mut rng, 4);
    let mut text = example.text.to_string();
    let mut mutations = Vec::with_capacity(count);
    for _ in 0..count {
        let (next, what) = mutate::mutate(&text, &mut rng);
        text = next;
        mutations.push(what);
    }
    Case {
        index,
        example: example.name,
        text,
        mutations,
    }
}

/// What a case gave.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// Its class.
    pub class: Class,
    /// Its wall time.
    pub elapsed: Duration,
}

impl Outcome {
    /// Whether it took longer than [`SLOW_SECONDS`].
    pub fn is_slow(&self) -> bool {
        self.elapsed.as_secs_f64() > SLOW_SECONDS
    }
}

/// Runs the text of a scenario at `path` (a path in the examples' folder
/// for a mutated example): read, build, describe, and a solve as
/// `settings` say.
pub fn run_text(path: &Path, text: &str, settings: Settings) -> Outcome {
    let source = Source::new(path, text.to_string());
    let start = Instant::now();
    let result = std::panic::catch_unwind(AssertUnwindSafe(|| {
        let mut scenario = kinds::load_source(&source)?;
        let _ = embed::describe(&scenario);
        scenario.options.max_steps = scenario.options.max_steps.min(settings.max_steps);
        let tolerances = Tolerances {
            rtol: None,
            atol: None,
        };
        embed::run_scenario(&mut scenario, tolerances, settings.trajectory)
    }));
    let elapsed = start.elapsed();
    let class = match result {
        Err(payload) => Class::Panic(panic_message(payload.as_ref())),
        Ok(Err(error)) => oracle::classify_error(&source, &error),
        Ok(Ok(run)) => oracle::classify_summary(&run.summary),
    };
    Outcome { class, elapsed }
}

/// Runs `case` as `settings` say.
pub fn run_case(case: &Case, settings: Settings) -> Outcome {
    let path = examples_folder().join(format!("{}.toml", case.example));
    run_text(&path, &case.text, settings)
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic without a message".to_string()
    }
}

thread_local! {
    /// Whether this thread's panics are silenced (see [`quietly`]).
    static QUIET: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Runs `f` with the panics of this thread silenced (a fuzzed panic is a
/// result, not noise on stderr); other threads (tests running beside it)
/// keep the panic hook they had. The hook is wrapped once, and forwards
/// every panic of a thread outside `quietly` to the previous hook.
pub fn quietly<T>(f: impl FnOnce() -> T) -> T {
    static WRAP: std::sync::Once = std::sync::Once::new();
    WRAP.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !QUIET.with(std::cell::Cell::get) {
                previous(info);
            }
        }));
    });
    let was = QUIET.with(|q| q.replace(true));
    let result = std::panic::catch_unwind(AssertUnwindSafe(f));
    QUIET.with(|q| q.set(was));
    match result {
        Ok(value) => value,
        Err(payload) => std::panic::resume_unwind(payload),
    }
}

/// The counts of a run.
#[derive(Debug, Clone, Default)]
pub struct Tally {
    /// Cases run.
    pub runs: u64,
    /// Cases per class name, in the order first seen.
    pub classes: Vec<(&'static str, u64)>,
    /// Cases over [`SLOW_SECONDS`].
    pub slow: u64,
    /// The slowest case: its index and seconds.
    pub slowest: (u64, f64),
    /// Total wall time of the cases, s.
    pub seconds: f64,
    /// The findings: the case and its outcome.
    pub findings: Vec<(Case, Outcome)>,
    /// The slow cases.
    pub slow_cases: Vec<(Case, Outcome)>,
}

impl Tally {
    /// Counts `outcome` of `case`.
    pub fn add(&mut self, case: &Case, outcome: &Outcome) {
        self.runs += 1;
        let name = outcome.class.name();
        match self.classes.iter_mut().find(|(n, _)| *n == name) {
            Some((_, count)) => *count += 1,
            None => self.classes.push((name, 1)),
        }
        let seconds = outcome.elapsed.as_secs_f64();
        self.seconds += seconds;
        if seconds > self.slowest.1 {
            self.slowest = (case.index, seconds);
        }
        if outcome.is_slow() {
            self.slow += 1;
            self.slow_cases.push((case.clone(), outcome.clone()));
        }
        if outcome.class.is_finding() {
            self.findings.push((case.clone(), outcome.clone()));
        }
    }

    /// The number of cases of class `name`.
    pub fn count(&self, name: &str) -> u64 {
        self.classes
            .iter()
            .find(|(n, _)| *n == name)
            .map_or(0, |(_, c)| *c)
    }

    /// The tally as text, one class a line.
    pub fn to_text(&self) -> String {
        let mut text = format!("runs: {}\n", self.runs);
        for (name, count) in &self.classes {
            text.push_str(&format!("{name}: {count}\n"));
        }
        text.push_str(&format!(
            "slow (> {SLOW_SECONDS} s): {}\nslowest: case {} ({:.3} s)\ntotal case time: {:.1} s\nfindings: {}\n",
            self.slow,
            self.slowest.0,
            self.slowest.1,
            self.seconds,
            self.findings.len()
        ));
        text
    }
}

/// Runs cases `0..count` of `seed` on `examples` (all when empty) as
/// `settings` say, its panics silenced ([`quietly`]); calls `each` after every case.
pub fn fuzz(
    seed: u64,
    count: u64,
    examples: &[Example],
    settings: Settings,
    mut each: impl FnMut(&Case, &Outcome),
) -> Tally {
    quietly(|| {
        let mut tally = Tally::default();
        for index in 0..count {
            let case = make_case(seed, index, examples);
            let outcome = run_case(&case, settings);
            tally.add(&case, &outcome);
            each(&case, &outcome);
        }
        tally
    })
}

/// A reproducer of `case`: its text, preceded by comments saying where it
/// came from, what was done and what it gave.
pub fn reproducer(seed: u64, case: &Case, outcome: &Outcome) -> String {
    let mut text = format!(
        "# varmass-fuzz reproducer: seed {seed}, case {}, from examples/{}.toml\n",
        case.index, case.example
    );
    text.push_str(&format!(
        "# outcome: {} in {:.3} s\n",
        outcome.class.name(),
        outcome.elapsed.as_secs_f64()
    ));
    if let Some(detail) = outcome.class.detail() {
        for line in detail.lines().take(12) {
            text.push_str(&format!("#   {line}\n"));
        }
    }
    for m in &case.mutations {
        text.push_str(&format!("# mutation: {}\n", m.replace('\n', "\\n")));
    }
    text.push_str(&case.text);
    text
}
