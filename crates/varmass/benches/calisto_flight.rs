//! Criterion bench (issue 10): one whole Calisto flight in 6-DOF, rail →
//! landing with the drogue and the main parachute, at rtol = atol =
//! `BENCH_TOLERANCE` (from which on every tolerance gives the apogee within
//! 1 cm of the 1e-12 run's, 5.6 mm at worst on a grid of ratio 1.1 down to
//! 1e-8; BENCHMARKS.md, "6-DOF flight (Calisto)"), by
//! DOP853 switching to RODAS under the canopies once Hairer's test finds
//! the steps held by stability (`VARMASS_CALISTO_EXPLICIT=1`: DOP853
//! throughout), the attitude in non-rolling axes (theory (V.84);
//! `VARMASS_CALISTO_BODY_AXES=1`: in body axes, the flight before them).
//!
//! - `calisto/flight`: `simulate` on the built flight (the motor's
//!   tabulation and the build outside the timed loop; `start` resets the
//!   model each run);
//! - `calisto/build_and_flight`: the motor (its grains' tabulation), the
//!   aerodynamics (drag curves already parsed), the build and the flight;
//! - `calisto/rhs`: one right-hand side in powered flight off the rail.
//!
//! Before criterion runs, the process CPU time of a batch of flights is
//! printed (CPU time per flight, RHS evaluations per flight, and the ratio
//! to RocketPy 1.13's 1.218 s CPU for one `Flight`, a fixed reference from
//! an earlier sitting, bench/results/rocketpy/: the ratio that counts is
//! the one against RocketPy timed in the same sitting,
//! `bench/run_rocketpy_sitting.sh`). Run with
//! `cargo bench -p varmass --bench calisto_flight -- calisto`.

#[path = "common/calisto.rs"]
mod calisto;

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use varmass::flight::{RocketBody, RocketFlight};
use varmass::integrate::{DynState, Method, OdeSystem, Options, Solver, State};
use varmass::model::simulate;

use calisto::{BENCH_TOLERANCE, T_END_S};

/// RocketPy 1.13's CPU time for one Calisto `Flight`, s (median;
/// bench/results/rocketpy/calisto_rocketpy_1.13.json).
const ROCKETPY_CPU_S: f64 = 1.218;

/// DOP853, switching to RODAS under the canopies (theory (V.81)); with
/// `VARMASS_CALISTO_EXPLICIT` set, DOP853 throughout.
fn solver() -> Solver<DynState> {
    let options = Options::new(Method::Dop853, BENCH_TOLERANCE, BENCH_TOLERANCE);
    let options = match std::env::var_os("VARMASS_CALISTO_EXPLICIT") {
        Some(_) => options.stiff_method(None),
        None => options,
    };
    Solver::new(options).expect("valid options")
}

fn process_cpu_s() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes into the timespec it is given.
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

/// The flight with a fresh motor (its tabulation) and aerodynamics, built.
fn build_from(aero: &varmass::aero::Aerodynamics) -> varmass::flight::Flight {
    let template = calisto::calisto_with_parachutes();
    RocketFlight {
        rocket: RocketBody {
            aerodynamics: aero.clone(),
            ..template.rocket
        },
        motor: calisto::motor(),
        ..template
    }
    .build()
    .expect("Calisto builds")
}

/// Calisto with both parachutes, in non-rolling axes unless
/// `VARMASS_CALISTO_BODY_AXES` is set.
fn calisto_flight() -> RocketFlight {
    calisto::calisto_with_parachutes()
        .non_rolling(std::env::var_os("VARMASS_CALISTO_BODY_AXES").is_none())
}

/// CPU time per flight over a batch, printed with the RHS evaluations.
fn cpu_report() {
    let mut built = calisto_flight().build().expect("Calisto builds");
    let mut solver = solver();
    let run = simulate(&mut built.model, &mut solver, T_END_S, &mut ()).expect("flies");
    let apogee = run
        .events
        .iter()
        .find(|e| e.name == varmass::flight::APOGEE)
        .expect("apogee");
    let top = built.dry_centre_position_m(apogee.y.as_slice()).z;
    // VARMASS_CALISTO_FLIGHTS=1 for callgrind (BENCHMARKS.md).
    let n: u32 = std::env::var("VARMASS_CALISTO_FLIGHTS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(200);
    let start = process_cpu_s();
    // Batches of 20 flights (one batch under 20): this machine's speed
    // wanders within a run, so the quickest batch is printed besides the
    // mean, as timeit and RocketPy's own script do.
    let batch = n.min(20);
    let mut quickest = f64::INFINITY;
    let mut done = 0;
    while done < n {
        let size = batch.min(n - done);
        let batch_start = process_cpu_s();
        for _ in 0..size {
            black_box(simulate(&mut built.model, &mut solver, T_END_S, &mut ()).is_ok());
        }
        quickest = quickest.min((process_cpu_s() - batch_start) / size as f64);
        done += size;
    }
    let per_flight = (process_cpu_s() - start) / n as f64;
    eprintln!(
        "calisto flight at tolerance {BENCH_TOLERANCE:e}: apogee {top:.3} m AGL, landing at {:.3} s, \
         {} RHS evaluations, {} steps ({} rejected), {} events; \
         CPU {:.1} µs per flight over {n} flights (quickest batch of {batch}: {:.1} µs); \
         RocketPy 1.218 s CPU: {:.0} times",
        run.t,
        run.stats.rhs_evals,
        run.stats.steps_accepted,
        run.stats.steps_rejected,
        run.events.len(),
        per_flight * 1e6,
        quickest * 1e6,
        ROCKETPY_CPU_S / per_flight
    );
}

/// A flight cut at `t_end` (its RHS evaluations): [`phase_report`]'s.
#[inline(never)]
fn flight_to(
    model: &mut varmass::model::Augmented<varmass::model::RigidBodySystem>,
    solver: &mut Solver<DynState>,
    t_end: f64,
) -> u64 {
    simulate(model, solver, t_end, &mut ()).map_or(0, |r| r.stats.rhs_evals)
}

/// `n` right-hand sides at one state: [`phase_report`]'s.
#[inline(never)]
fn rhs_loop<M: OdeSystem<State = DynState>>(model: &mut M, t: f64, y: &DynState, n: u32) {
    let mut dydt = *y;
    for _ in 0..n {
        model.rhs(black_box(t), black_box(y), &mut dydt);
        black_box(&dydt);
    }
}

/// The flight cut at the `VARMASS_CALISTO_PHASES`-th event (from 1), then
/// 1000 RHS in the middle of the phase before it: the RHS and instructions
/// per phase from one callgrind run per cut, collecting `*flight_to*` or
/// `*rhs_loop*` (BENCHMARKS.md).
fn phase_report(only: usize) {
    let mut built = calisto_flight().build().expect("Calisto builds");
    let mut solver = solver();
    let run = simulate(&mut built.model, &mut solver, T_END_S, &mut ()).expect("flies");
    let mut cuts: Vec<(String, f64)> = run.events.iter().map(|e| (e.name.clone(), e.t)).collect();
    cuts.dedup_by(|a, b| a.1 == b.1);
    let mut previous = 0.0;
    for (i, (name, t)) in cuts.iter().enumerate() {
        if i + 1 != only {
            previous = *t;
            continue;
        }
        let rhs = flight_to(&mut built.model, &mut solver, *t);
        eprintln!("phase cut at {name} t = {t:.4} s: {rhs} RHS to here");
        let mid = 0.5 * (previous + t);
        let mut model = built.model.clone();
        let state = simulate(&mut model, &mut solver, mid, &mut ()).expect("flies");
        rhs_loop(&mut model, state.t, &state.y, 1000);
        previous = *t;
    }
}

fn flights(c: &mut Criterion) {
    if let Some(only) = std::env::var("VARMASS_CALISTO_PHASES")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        phase_report(only);
        return;
    }
    cpu_report();
    let mut group = c.benchmark_group("calisto");
    group
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3))
        .sample_size(30);

    let mut built = calisto::calisto_with_parachutes()
        .build()
        .expect("Calisto builds");
    let mut solver = solver();
    group.bench_function("flight", |b| {
        b.iter(|| black_box(simulate(&mut built.model, &mut solver, T_END_S, &mut ())).is_ok())
    });

    let aero = calisto::aerodynamics();
    group.bench_function("build_and_flight", |b| {
        b.iter(|| {
            let mut flight = build_from(black_box(&aero));
            black_box(simulate(&mut flight.model, &mut solver, T_END_S, &mut ())).is_ok()
        })
    });

    // One right-hand side off the rail under thrust: the model as the
    // first second of flight left it (off the rail), at its state 1 s in.
    let mut early = calisto::calisto_with_parachutes()
        .build()
        .expect("Calisto builds");
    let run = simulate(&mut early.model, &mut solver, 1.0, &mut ()).expect("flies");
    let mut model = early.model;
    let (t, y) = (run.t, run.y);
    let mut dydt = y;
    group.bench_function("rhs", |b| {
        b.iter(|| {
            model.rhs(black_box(t), black_box(&y), &mut dydt);
            black_box(&dydt);
        })
    });
    group.finish();
}

criterion_group!(benches, flights);
criterion_main!(benches);
