//! Times scenarios A and B (`shared/bench/SCENARIOS.md`) the way the native
//! peers time them (`shared/bench/NATIVE.md`, "Method"), so that the figures
//! compare with theirs when both run in the same session:
//!
//! - per scenario: one counted solve, a warm-up of repeats/10 + 1 solves, then
//!   `batches` batches of `repeats` solves in this process; per batch the
//!   process CPU time (`CLOCK_PROCESS_CPUTIME_ID`) and the wall time
//!   (`CLOCK_MONOTONIC`) divided by the repeats; median, min and max over the
//!   batches;
//! - one solve includes both phases, both initial-step choices, the event
//!   location and the counters; the solver object is reused across solves
//!   (as CVODE's memory is in the peers' driver), and a "fresh solver" variant
//!   builds a new one for every solve;
//! - the bare cost of each right-hand side, in the two ways of `rhs_bare.c`
//!   (independent inputs, inlined; chained inputs through a function pointer);
//! - a tolerance sweep of B (work against accuracy), and the throughput of
//!   many solves of A in parallel (rayon);
//! - `model`: A and B through the general particle/rocket model
//!   (`varmass::model::simulate` over `DynState`, as `varmass run` solves
//!   them), and the bare cost of the model's right-hand side.
//!
//! Heap allocations are counted by a wrapping global allocator and reported
//! per solve. Prints one JSON object on stdout and a summary on stderr.
//!
//! ```text
//! cargo run --profile dist -p varmass --example peer_timing -- [--quick]
//!     [--repeats-a 20000] [--repeats-b 5000] [--batches 7]
//!     [--only a,b,rhs,sweep,throughput,model] [--throughput-solves 1000000] [--threads 2]
//!     [--event-tolerance 1e-12] [--warmup-s 0.3]
//! ```

#[path = "../../benches/common/scenarios.rs"]
mod scenarios;

#[path = "../../benches/common/model.rs"]
mod model;

mod sections;
use sections::{model_section, rhs_section, sweep_section, throughput_section};

use std::alloc::{GlobalAlloc, Layout, System};
use std::hint::black_box;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::OnceLock;

use serde_json::{json, Value};
use varmass::integrate::{Method, OdeSystem, Options, Solver};

use scenarios::*;

/// Counts every allocation and reallocation, then defers to the system allocator.
struct CountingAllocator;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

// SAFETY: every call is forwarded unchanged to `System`.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        System.realloc(ptr, layout, new_size)
    }
}

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// `--event-tolerance`, when given (else the library's default).
static EVENT_TOLERANCE: OnceLock<Option<f64>> = OnceLock::new();

fn make_solver<const N: usize>(method: Method, tolerance: f64) -> Solver<[f64; N]> {
    solver_with(method, tolerance, EVENT_TOLERANCE.get().copied().flatten())
}

fn clock_s(clock: libc::clockid_t) -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec.
    unsafe { libc::clock_gettime(clock, &mut ts) };
    ts.tv_sec as f64 + 1e-9 * ts.tv_nsec as f64
}

fn cpu_now() -> f64 {
    clock_s(libc::CLOCK_PROCESS_CPUTIME_ID)
}

fn wall_now() -> f64 {
    clock_s(libc::CLOCK_MONOTONIC)
}

fn load_average() -> Vec<f64> {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .map(|s| {
            s.split_whitespace()
                .take(3)
                .filter_map(|v| v.parse().ok())
                .collect()
        })
        .unwrap_or_default()
}

/// Median, min and max.
fn stats(values: &[f64]) -> (f64, f64, f64) {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    let median = if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    };
    (median, v[0], v[n - 1])
}

/// The peers' `nb_time`: warm-up, then batches; per-solve CPU and wall seconds.
fn time_batches<F: FnMut() -> f64>(mut solve: F, repeats: usize, batches: usize) -> Value {
    let mut sink = 0.0;
    for _ in 0..repeats / 10 + 1 {
        sink += solve();
    }
    let (mut cpu, mut wall) = (Vec::new(), Vec::new());
    cpu.reserve(batches);
    wall.reserve(batches);
    let allocations_before = ALLOCATIONS.load(Ordering::Relaxed);
    for _ in 0..batches {
        let (c0, w0) = (cpu_now(), wall_now());
        for _ in 0..repeats {
            sink += solve();
        }
        let (c1, w1) = (cpu_now(), wall_now());
        cpu.push((c1 - c0) / repeats as f64);
        wall.push((w1 - w0) / repeats as f64);
    }
    let allocations = ALLOCATIONS.load(Ordering::Relaxed) - allocations_before;
    black_box(sink);
    let (cm, cmin, cmax) = stats(&cpu);
    let (wm, wmin, wmax) = stats(&wall);
    json!({
        "repeats_per_batch": repeats, "batches": batches,
        "cpu_s": {"median": cm, "min": cmin, "max": cmax},
        "wall_s": {"median": wm, "min": wmin, "max": wmax},
        "cpu_s_all": cpu, "wall_s_all": wall,
        "allocations_per_solve": allocations as f64 / (repeats * batches) as f64,
    })
}

fn counts<const N: usize>(r: &TwoPhase<N>) -> Value {
    json!({
        "rhs_evals": r.evals_burn + r.evals_coast, "rhs_evals_burn": r.evals_burn,
        "rhs_evals_coast": r.evals_coast, "rhs_evals_counted_in_rhs": r.evals_counted,
        "steps": r.steps, "rejected": r.rejected, "event_evals": r.event_evals,
    })
}

fn a_errors<const N: usize>(r: &TwoPhase<N>) -> Value {
    let mut e = json!({
        "apogee_m": r.y_apogee[0] - A_REF_APOGEE_M,
        "apogee_time_s": r.t_apogee - A_REF_APOGEE_TIME_S,
        "burnout_speed_m_s": r.y_burnout[1] - A_REF_BURNOUT_SPEED_M_S,
        "burnout_height_m": r.y_burnout[0] - A_REF_BURNOUT_HEIGHT_M,
    });
    if N == 3 {
        e["burnout_mass_kg"] = json!(r.y_burnout[N - 1] - A_DRY_MASS_KG);
    }
    e
}

fn b_errors(r: &TwoPhase<5>) -> Value {
    json!({
        "vs_long_double_reference": {
            "impact_time_s": r.t_impact - B_LD_IMPACT_TIME_S,
            "impact_range_m": r.y_impact[0] - B_LD_IMPACT_RANGE_M,
            "apogee_height_m": r.y_apogee[1] - B_LD_APOGEE_HEIGHT_M,
            "apogee_time_s": r.t_apogee - B_LD_APOGEE_TIME_S,
        },
        "vs_baselines_reference": {
            "impact_time_s": r.t_impact - B_REF_IMPACT_TIME_S,
            "impact_range_m": r.y_impact[0] - B_REF_IMPACT_RANGE_M,
            "apogee_height_m": r.y_apogee[1] - B_REF_APOGEE_HEIGHT_M,
            "apogee_time_s": r.t_apogee - B_REF_APOGEE_TIME_S,
            "burnout_height_m": r.y_burnout[1] - B_REF_BURNOUT_HEIGHT_M,
            "burnout_mass_kg": r.y_burnout[4] - B_REF_BURNOUT_MASS_KG,
        },
    })
}

fn summary(name: &str, timing: &Value, evals: u64) {
    let us = |k: &str| timing["cpu_s"][k].as_f64().unwrap_or(f64::NAN) * 1e6;
    eprintln!(
        "{name:<28} cpu median {:8.3} us [{:8.3}..{:8.3}]  wall median {:8.3} us  evals {evals}  allocs/solve {}",
        us("median"),
        us("min"),
        us("max"),
        timing["wall_s"]["median"].as_f64().unwrap_or(f64::NAN) * 1e6,
        timing["allocations_per_solve"]
    );
}

/// Times one scenario form: reused solver, then a fresh solver per solve.
macro_rules! time_scenario {
    ($label:expr, $method:expr, $n:literal, $solve:ident, $tol:expr, $errors:ident, $repeats:expr, $batches:expr) => {{
        let (method, solver_name) = $method;
        let mut solver = make_solver::<$n>(method, $tol);
        let first = $solve(&mut solver).map_err(|e| e.to_string())?;
        let timing = time_batches(
            || {
                let r = $solve(black_box(&mut solver)).expect("solve succeeded once");
                r.y_apogee[0] + r.t_impact.max(0.0)
            },
            $repeats,
            $batches,
        );
        summary(&format!("{} {}", $label, solver_name), &timing, first.evals_burn + first.evals_coast);
        let fresh = time_batches(
            || {
                let mut s = make_solver::<$n>(method, $tol);
                let r = $solve(black_box(&mut s)).expect("solve succeeded once");
                r.y_apogee[0] + r.t_impact.max(0.0)
            },
            $repeats,
            $batches,
        );
        summary(
            &format!("{} {} (fresh solver)", $label, solver_name),
            &fresh,
            first.evals_burn + first.evals_coast,
        );
        json!({
            "scenario": $label, "solver": solver_name, "rtol": $tol, "atol": $tol,
            "counts": counts(&first), "errors": $errors(&first),
            "t_burnout": first.t_burnout, "y_burnout": first.y_burnout.to_vec(),
            "t_apogee": first.t_apogee, "y_apogee": first.y_apogee.to_vec(),
            "t_impact": first.t_impact, "y_impact": first.y_impact.to_vec(),
            "timing": timing, "timing_fresh_solver": fresh,
        })
    }};
}

struct Args {
    repeats_a: usize,
    repeats_b: usize,
    batches: usize,
    only: Vec<String>,
    event_tolerance: Option<f64>,
    warmup_s: f64,
    throughput_solves: usize,
    threads: usize,
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args {
        repeats_a: 20_000,
        repeats_b: 5_000,
        batches: 7,
        only: ["a", "b", "rhs", "sweep", "throughput"]
            .map(String::from)
            .to_vec(),
        event_tolerance: None,
        warmup_s: 0.3,
        throughput_solves: 1_000_000,
        threads: 2,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        if flag == "--quick" {
            a.repeats_a = 2000;
            a.repeats_b = 500;
            a.throughput_solves = 100_000;
            continue;
        }
        let value = it.next().ok_or(format!("{flag} needs a value"))?;
        let number = || value.parse::<usize>().map_err(|e| format!("{flag}: {e}"));
        match flag.as_str() {
            "--repeats-a" => a.repeats_a = number()?,
            "--repeats-b" => a.repeats_b = number()?,
            "--batches" => a.batches = number()?.max(1),
            "--throughput-solves" => a.throughput_solves = number()?.max(1),
            "--threads" => a.threads = number()?.max(1),
            "--event-tolerance" => {
                a.event_tolerance = Some(value.parse().map_err(|e| format!("{flag}: {e}"))?)
            }
            "--warmup-s" => a.warmup_s = value.parse().map_err(|e| format!("{flag}: {e}"))?,
            "--only" => a.only = value.split(',').map(String::from).collect(),
            _ => return Err(format!("unknown option {flag}")),
        }
    }
    a.repeats_a = a.repeats_a.max(1);
    a.repeats_b = a.repeats_b.max(1);
    Ok(a)
}

fn run() -> Result<Value, String> {
    let args = parse_args()?;
    let wants = |s: &str| args.only.iter().any(|o| o == s);
    EVENT_TOLERANCE
        .set(args.event_tolerance)
        .map_err(|_| "event tolerance set twice")?;
    let mut out = json!({
        "program": "varmass peer_timing",
        "varmass_version": env!("CARGO_PKG_VERSION"),
        "threads_available": std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1),
        "loadavg_start": load_average(),
        "event_tolerance": args.event_tolerance.unwrap_or(Options::default().event_tolerance),
        "process_warmup_s": args.warmup_s,
    });
    let (ra, rb, nb) = (args.repeats_a, args.repeats_b, args.batches);
    // Process warm-up (not in the peers' harness): solve for `--warmup-s`
    // before the first timing, so that the first scenario timed does not
    // pay for the clock ramping up or the first page faults.
    let (mut warm_solver, w0) = (make_solver::<3>(Method::Dop853, A_TOLERANCE), wall_now());
    while wall_now() - w0 < args.warmup_s {
        black_box(solve_a_xvm(&mut warm_solver).map_err(|e| e.to_string())?);
    }
    const DOP853: (Method, &str) = (Method::Dop853, "varmass_dop853");
    const DOPRI5: (Method, &str) = (Method::Dopri5, "varmass_dopri5");
    if wants("a") {
        out["A_xvm"] = time_scenario!(
            "A_xvm",
            DOP853,
            3,
            solve_a_xvm,
            A_TOLERANCE,
            a_errors,
            ra,
            nb
        );
        out["A_xv"] = time_scenario!("A_xv", DOP853, 2, solve_a_xv, A_TOLERANCE, a_errors, ra, nb);
        out["A_xvm_dopri5"] = time_scenario!(
            "A_xvm",
            DOPRI5,
            3,
            solve_a_xvm,
            A_TOLERANCE,
            a_errors,
            ra,
            nb
        );
        out["A_xv_dopri5"] =
            time_scenario!("A_xv", DOPRI5, 2, solve_a_xv, A_TOLERANCE, a_errors, ra, nb);
    }
    if wants("b") {
        out["B"] = time_scenario!("B", DOP853, 5, solve_b, B_TOLERANCE, b_errors, rb, nb);
        out["B_dopri5"] = time_scenario!("B", DOPRI5, 5, solve_b, B_TOLERANCE, b_errors, rb, nb);
    }
    if wants("rhs") {
        out["rhs_bare"] = rhs_section(20_000_000, nb);
    }
    if wants("sweep") {
        out["sweep_B"] = sweep_section((rb / 5).max(1), nb)?;
    }
    if wants("throughput") {
        out["throughput"] = throughput_section(args.throughput_solves, args.threads)?;
    }
    if wants("model") {
        out["model"] = model_section(ra, rb, nb)?;
    }
    out["loadavg_end"] = json!(load_average());
    Ok(out)
}

fn main() {
    match run() {
        Ok(v) => println!(
            "{}",
            serde_json::to_string_pretty(&v).unwrap_or_else(|e| e.to_string())
        ),
        Err(e) => {
            eprintln!("peer_timing: {e}");
            std::process::exit(1);
        }
    }
}
