//! The command-line grammar (clap, derive): `run`, `check`, `examples`,
//! `bench`, `motor`, `mc` and `mc-merge`, each with an example in its `--help`.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use crate::monte_carlo::shard::Shard;
use crate::monte_carlo::stop_rule::StopRule;

/// Simulate systems of variable mass (rockets, chains, ropes, raindrops)
/// described in TOML scenario files.
#[derive(Debug, Parser)]
#[command(
    name = "varmass",
    version,
    about,
    after_help = "Examples:\n  varmass examples                      list the bundled scenarios\n  varmass examples ode-oscillator > osc.toml\n  varmass run osc.toml --out osc-out     summary, trajectory.csv, summary.json, plots\n\nExit codes: 0 success, 1 the solve failed (time and state are printed), 2 bad input,\n130 interrupted during `run --out` (its temporary folder is removed)."
)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a scenario: print its events, final state and solver statistics.
    #[command(
        after_help = "Examples:\n  varmass run examples/ode-oscillator.toml\n  varmass run examples/ode-oscillator.toml --out out --rtol 1e-12 --atol 1e-12\n  varmass run examples/ode-oscillator.toml --json > summary.json\n\nWith --out DIR, the folder gets trajectory.csv (one row per sample, units in the\nheader), summary.json (as --json prints) and plot.svg / plot.png. DIR is written\nbeside itself and swapped in at the end, so it is never left half-written.\nAn existing DIR is replaced only if it is empty or a previous varmass output\n(nothing but those files); anything else is refused (exit code 2)."
    )]
    Run(RunArgs),
    /// Check a scenario file without running it.
    #[command(
        after_help = "Example:\n  varmass check my-rocket.toml\n\nEvery problem is reported with its file, line and column (exit code 2)."
    )]
    Check(CheckArgs),
    /// List the bundled example scenarios, or print one.
    #[command(
        after_help = "Examples:\n  varmass examples\n  varmass examples ode-oscillator > oscillator.toml"
    )]
    Examples(ExamplesArgs),
    /// Time repeated solves of a scenario (no output) and print one JSON object.
    #[command(
        after_help = "Example:\n  varmass bench examples/ode-oscillator.toml --repeat 2000\n\nPrints {\"cpu_s\": {\"median\", \"min\", \"max\"}, \"wall_s\": {...}, \"rhs_evals\": ...}:\nseconds per solve over the batches, and right-hand-side evaluations per solve.\nThe solves take the code path of `varmass run` without any output."
    )]
    Bench(BenchArgs),
    /// Read a motor file: designation, impulse class, impulse, thrust, burn time.
    #[command(
        after_help = "Examples:\n  varmass motor data/motors/Cesaroni_M1670.eng\n  varmass motor data/motors/keron_thrust_curve.csv --out keron\n  varmass motor motor.rse --json\n\nReads RASP .eng (a (0, 0) point is put first when the first time is after 0, as\nRocketPy does), RockSim .rse and two-column CSV (time s, thrust N; optional header).\nThrust is linear between the points and zero outside them. With --out DIR, the\nfolder gets motor.json (as --json prints) and thrust.svg / thrust.png, written\nas `varmass run --out` writes its folder. Bad files: exit code 2, at file:line:column."
    )]
    Motor(MotorArgs),
    /// Monte Carlo dispersion: run the scenario for samples of its [[dispersion]].
    #[command(
        after_help = "Examples:\n  varmass mc examples/mc-tsiolkovsky.toml --samples 1000\n  varmass mc examples/mc-tsiolkovsky.toml --samples 1000 --seed 7 --threads 2 --out mc-out\n\nEach [[dispersion]] entry of the file draws one of its values (`key`, a dotted path\nsuch as \"parameters.w\") from a distribution. Sample k draws from its own stream\n(ChaCha20 keyed by the seed, stream k), so a seed gives the same table on any number\nof threads. With --out DIR, the folder gets samples.csv (one row per sample: values\ndrawn, failure, events, final state) and mc_summary.json (mean, sd, standard error,\npercentiles 1/5/50/95/99 of every output) and the plots mc_histograms, mc_landing\n(a flight's landing points and 1, 2, 3 sigma ellipses) and mc_running_mean, as .svg\nand .png. A first Ctrl-C keeps the samples done (exit code 130).\n\n--shard K/N runs the K-th of N contiguous blocks of the sample indices (samples\nfloor((K-1)S/N) to floor(KS/N)-1 of S), for N machines; `varmass mc-merge` joins the\nfolders into the single run's. --until-sem OUTPUT=TARGET stops once the standard error\nof OUTPUT's mean (a name of mc_summary.json's outputs) is below TARGET, checked after\nevery 100 samples in index order; --samples is then the most."
    )]
    Mc(McArgs),
    /// Join the folders of `varmass mc --shard K/N` into the single run's output.
    #[command(
        after_help = "Example:\n  varmass mc s.toml --samples 30000 --shard 1/3 --out part1   (and 2/3, 3/3)\n  varmass mc-merge part1 part2 part3 --out merged\n\nThe merged samples.csv and mc_summary.json are byte for byte those of\n`varmass mc s.toml --samples 30000 --out merged`. The shards must be of one run (same\nversion, scenario file, seed, sample count, tolerances), each given once, all\nthere and complete: anything else is bad input (exit code 2) naming the folder."
    )]
    McMerge(McMergeArgs),
}

/// Arguments of `mc`.
#[derive(Debug, Args)]
pub struct McArgs {
    /// The scenario file (TOML), with a [[dispersion]] section.
    pub file: PathBuf,
    /// Number of samples.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub samples: u64,
    /// Seed of the random streams.
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,
    /// Threads to run the samples on (default: every core).
    #[arg(long, value_name = "T", value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=1024))]
    pub threads: Option<usize>,
    /// Write samples.csv, mc_summary.json and the plots into this folder.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print the summary as JSON on stdout instead of text.
    #[arg(long)]
    pub json: bool,
    /// Run only the K-th of N contiguous blocks of the samples (needs --out).
    #[arg(long, value_name = "K/N", value_parser = Shard::parse, requires = "out")]
    pub shard: Option<Shard>,
    /// Stop once the standard error of OUTPUT's mean is below TARGET (checked every 100 samples).
    #[arg(long, value_name = "OUTPUT=TARGET", value_parser = StopRule::parse, conflicts_with = "shard")]
    pub until_sem: Option<StopRule>,
    /// Tolerance overrides.
    #[command(flatten)]
    pub tolerances: Tolerances,
}

/// Arguments of `mc-merge`.
#[derive(Debug, Args)]
pub struct McMergeArgs {
    /// The shards' folders (`varmass mc --shard K/N --out DIR`), in any order.
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// Write the merged samples.csv and mc_summary.json into this folder.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print the summary as JSON on stdout instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `motor`.
#[derive(Debug, Args)]
pub struct MotorArgs {
    /// The motor file (.eng, .rse or .csv).
    pub file: PathBuf,
    /// Write motor.json and the thrust plots into this folder.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print the figures as JSON on stdout instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The scenario file (TOML).
    pub file: PathBuf,
    /// Write trajectory.csv, summary.json and plots into this folder.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print the summary as JSON on stdout instead of the text summary.
    #[arg(long)]
    pub json: bool,
    /// Tolerance overrides.
    #[command(flatten)]
    pub tolerances: Tolerances,
}

/// Tolerance overrides shared by `run` and `bench`.
#[derive(Debug, Args, Clone, Copy)]
pub struct Tolerances {
    /// Relative tolerance, replacing the file's (>= 2.2e-15, 10 ε).
    #[arg(long, value_name = "X", value_parser = relative_tolerance)]
    pub rtol: Option<f64>,
    /// Absolute tolerance, replacing the file's (> 0).
    #[arg(long, value_name = "Y", value_parser = positive)]
    pub atol: Option<f64>,
}

impl Tolerances {
    /// Checks values given other than on the command line (the Python
    /// bindings' `rtol=`, `atol=`) by the rules of `--rtol` and `--atol`:
    /// the message names the argument (`rtol = 1e-16 is out of range: …`).
    pub fn checked(self) -> Result<Self, String> {
        let check = |name: &str, value: Option<f64>, rule: fn(&str) -> Result<f64, String>| {
            value.map_or(Ok(()), |v| {
                rule(&format!("{v:e}"))
                    .map(|_| ())
                    .map_err(|why| format!("{name}: {why}"))
            })
        };
        check("rtol", self.rtol, relative_tolerance)?;
        check("atol", self.atol, positive)?;
        Ok(self)
    }
}

/// Arguments of `check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The scenario file (TOML).
    pub file: PathBuf,
}

/// Arguments of `examples`.
#[derive(Debug, Args)]
pub struct ExamplesArgs {
    /// The example to print (without `.toml`); none lists them all.
    pub name: Option<String>,
}

/// Arguments of `bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// The scenario file (TOML).
    pub file: PathBuf,
    /// Number of timed solves.
    #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u64).range(1..))]
    pub repeat: u64,
    /// Number of batches the solves are split into (statistics are over batches).
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..))]
    pub batches: u64,
    /// Tolerance overrides.
    #[command(flatten)]
    pub tolerances: Tolerances,
}

/// Parses a positive, finite number.
/// A relative tolerance the library's solver accepts (its
/// [`Options::validate`](varmass::integrate::Options::validate) is the
/// one home of the rule: at least 10 ε).
fn relative_tolerance(text: &str) -> Result<f64, String> {
    let rtol = positive(text)?;
    match varmass::integrate::Options::dop853().rtol(rtol).validate() {
        Ok(()) => Ok(rtol),
        Err(varmass::integrate::OptionsError::OutOfRange { expected, .. }) => Err(format!(
            "{} is out of range: expected {expected}",
            crate::number::format_number(rtol)
        )),
        Err(e) => Err(e.to_string()),
    }
}

fn positive(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v > 0.0 && v.is_finite() => Ok(v),
        Ok(v) => Err(format!(
            "must be positive and finite, got {}",
            crate::number::format_number(v)
        )),
        Err(e) => Err(format!("not a number: {e}")),
    }
}
