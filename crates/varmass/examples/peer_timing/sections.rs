//! The sections of `peer_timing` beyond the two scenarios' solves: the bare
//! right-hand sides (`rhs_bare.c`'s two loops), the tolerance sweep of B, the
//! throughput of A on several threads, and A and B through the general model.

use super::*;

/// The two loops of `rhs_bare.c` for one right-hand side, in ns per evaluation.
pub(crate) fn bare_rhs<Sys: OdeSystem<State = [f64; N]>, const N: usize>(
    mut system: Sys,
    ring: &[[f64; N]; 64],
    evaluations: usize,
    batches: usize,
) -> Value {
    let independent = |count: usize, system: &mut Sys| {
        let c0 = cpu_now();
        let (mut acc, mut dy) = (0.0, [0.0; N]);
        for i in 0..count {
            let r = &ring[i & 63];
            let offset = (i >> 6) as f64 * 1e-9;
            let y: [f64; N] = std::array::from_fn(|j| r[j] + offset);
            system.rhs(0.0, &y, &mut dy);
            acc += dy.iter().sum::<f64>();
        }
        black_box(acc);
        (cpu_now() - c0) / count as f64 * 1e9
    };
    let chained = |count: usize, f: fn(&mut Sys, &[f64; N], &mut [f64; N]), system: &mut Sys| {
        let f = black_box(f);
        let mut dy = [0.0; N];
        let c0 = cpu_now();
        for i in 0..count {
            let r = &ring[i & 63];
            let y: [f64; N] = std::array::from_fn(|j| r[j] + 1e-12 * dy[j]);
            f(system, &y, &mut dy);
        }
        black_box(dy);
        (cpu_now() - c0) / count as f64 * 1e9
    };
    #[inline(never)]
    fn call<Sys: OdeSystem<State = [f64; N]>, const N: usize>(
        s: &mut Sys,
        y: &[f64; N],
        dy: &mut [f64; N],
    ) {
        s.rhs(0.0, y, dy)
    }
    independent(evaluations / 10, &mut system);
    chained(evaluations / 10, call::<Sys, N>, &mut system);
    let (mut ind, mut ch) = (Vec::new(), Vec::new());
    for _ in 0..batches {
        ind.push(independent(evaluations, &mut system));
        ch.push(chained(evaluations, call::<Sys, N>, &mut system));
    }
    let (im, imin, imax) = stats(&ind);
    let (cm, cmin, cmax) = stats(&ch);
    json!({
        "independent_ns": {"median": im, "min": imin, "max": imax},
        "chained_ns": {"median": cm, "min": cmin, "max": cmax},
    })
}

/// The rings of `rhs_bare.c`.
pub(crate) fn ring<const N: usize>(which: usize) -> [[f64; N]; 64] {
    std::array::from_fn(|i| {
        let u = i as f64 / 63.0;
        let full: [f64; 5] = match which {
            0 => [1000.0 * u, 100.0 + 2000.0 * u, 0.0, 0.0, 0.0],
            1 => [1000.0 * u, 100.0 + 2000.0 * u, 1000.0 - 700.0 * u, 0.0, 0.0],
            _ => [
                3000.0 * u,
                100.0 + 19000.0 * u,
                10.0 + 60.0 * u,
                420.0 - 700.0 * u,
                1500.0 - 600.0 * u,
            ],
        };
        std::array::from_fn(|j| full[j])
    })
}

pub(crate) fn rhs_section(evaluations: usize, batches: usize) -> Value {
    let results = [
        (
            "A_xv_burn",
            bare_rhs(ABurnXv::default(), &ring(0), evaluations, batches),
        ),
        (
            "A_xv_coast",
            bare_rhs(ACoastXv::default(), &ring(0), evaluations, batches),
        ),
        (
            "A_xvm_burn",
            bare_rhs(ABurnXvm::default(), &ring(1), evaluations, batches),
        ),
        (
            "A_xvm_coast",
            bare_rhs(ACoastXvm::default(), &ring(1), evaluations, batches),
        ),
        (
            "B_burn",
            bare_rhs(BBurn::default(), &ring(2), evaluations, batches),
        ),
        (
            "B_coast",
            bare_rhs(BCoast::default(), &ring(2), evaluations, batches),
        ),
    ];
    let mut out = serde_json::Map::new();
    for (name, v) in results {
        eprintln!(
            "bare rhs {name:<12} independent {:6.2} ns  chained {:6.2} ns",
            v["independent_ns"]["median"].as_f64().unwrap_or(f64::NAN),
            v["chained_ns"]["median"].as_f64().unwrap_or(f64::NAN)
        );
        out.insert(name.to_string(), v);
    }
    Value::Object(out)
}

/// B over a range of tolerances, for DOP853 and DOPRI5.
pub(crate) fn sweep_section(repeats: usize, batches: usize) -> Result<Value, String> {
    let tolerances = [1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13];
    let mut rows = Vec::new();
    for (method, name) in [
        (Method::Dop853, "varmass_dop853"),
        (Method::Dopri5, "varmass_dopri5"),
    ] {
        for &tol in &tolerances {
            let mut solver = make_solver::<5>(method, tol);
            let first = solve_b(&mut solver).map_err(|e| e.to_string())?;
            let timing = time_batches(
                || {
                    let r = solve_b(black_box(&mut solver)).expect("solve succeeded once");
                    r.t_impact
                },
                repeats,
                batches,
            );
            summary(
                &format!("sweep {name} {tol:e}"),
                &timing,
                first.evals_burn + first.evals_coast,
            );
            rows.push(json!({
                "solver": name, "tol": tol, "counts": counts(&first),
                "errors": b_errors(&first), "timing": timing,
            }));
        }
    }
    Ok(Value::Array(rows))
}

/// `solves` solves of A on a pool of `threads` threads: solves per second.
pub(crate) fn throughput_section(solves: usize, threads: usize) -> Result<Value, String> {
    use rayon::prelude::*;
    let mut rows = Vec::new();
    let mut thread_counts = vec![1];
    if threads > 1 {
        thread_counts.push(threads);
    }
    for &n_threads in &thread_counts {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(n_threads)
            .build()
            .map_err(|e| e.to_string())?;
        for form in ["A_xvm", "A_xv"] {
            let (c0, w0) = (cpu_now(), wall_now());
            let sum: f64 = pool.install(|| {
                if form == "A_xvm" {
                    (0..solves)
                        .into_par_iter()
                        .map_init(
                            || make_solver::<3>(Method::Dop853, A_TOLERANCE),
                            |s, _| solve_a_xvm(s).map(|r| r.y_apogee[0]).unwrap_or(f64::NAN),
                        )
                        .sum()
                } else {
                    (0..solves)
                        .into_par_iter()
                        .map_init(
                            || make_solver::<2>(Method::Dop853, A_TOLERANCE),
                            |s, _| solve_a_xv(s).map(|r| r.y_apogee[0]).unwrap_or(f64::NAN),
                        )
                        .sum()
                }
            });
            let (cpu, wall) = (cpu_now() - c0, wall_now() - w0);
            let mean_apogee = sum / solves as f64;
            if (mean_apogee - A_REF_APOGEE_M).abs() > 1e-6 * A_REF_APOGEE_M {
                return Err(format!("throughput run {form}: mean apogee {mean_apogee}"));
            }
            eprintln!(
                "throughput {form:<6} {n_threads} thread(s): {solves} solves in {wall:.3} s wall ({cpu:.3} s cpu): {:.0} solves/s",
                solves as f64 / wall
            );
            rows.push(json!({
                "scenario": form, "threads": n_threads, "solves": solves,
                "wall_s": wall, "cpu_s": cpu, "solves_per_s": solves as f64 / wall,
                "cpu_s_per_solve": cpu / solves as f64, "mean_apogee_m": mean_apogee,
            }));
        }
    }
    Ok(Value::Array(rows))
}

/// A and B through the general model: solves timed like the others, and the
/// bare right-hand side in burn and coast configurations.
pub(crate) fn model_section(ra: usize, rb: usize, batches: usize) -> Result<Value, String> {
    use varmass::integrate::{DynState, State};
    use varmass::model::simulate;
    let mut out = json!({});
    type Case = (
        &'static str,
        fn() -> varmass::model::ParticleSystem,
        f64,
        f64,
        usize,
    );
    let cases: [Case; 2] = [
        ("A", model::model_a, A_TOLERANCE, 1000.0, ra),
        ("B", model::model_b, B_TOLERANCE, 5000.0, rb),
    ];
    for (name, build, tol, t_end, repeats) in cases {
        let mut options = Options::new(Method::Dop853, tol, tol);
        if let Some(e) = EVENT_TOLERANCE.get().copied().flatten() {
            options.event_tolerance = e;
        }
        let mut solver = Solver::<DynState>::new(options).map_err(|e| e.to_string())?;
        let mut system = build();
        let first = simulate(
            &mut system,
            &mut solver,
            t_end,
            &mut varmass::integrate::NoObserver,
        )
        .map_err(|e| e.to_string())?;
        let timing = time_batches(
            || {
                let r = simulate(
                    black_box(&mut system),
                    &mut solver,
                    t_end,
                    &mut varmass::integrate::NoObserver,
                )
                .expect("solve succeeded once");
                r.y[0]
            },
            repeats,
            batches,
        );
        summary(&format!("model {name}"), &timing, first.stats.rhs_evals);
        let (coast_system, _) = model::coast(build());
        let mut bare = json!({});
        for (part, mut sys) in [("burn", build()), ("coast", coast_system)] {
            let ring = model::ring(&sys);
            model::bare_rhs(&mut sys, &ring, 2_000_000, cpu_now);
            let (mut ind, mut ch) = (Vec::new(), Vec::new());
            for _ in 0..batches {
                let (i, c) = model::bare_rhs(&mut sys, &ring, 20_000_000, cpu_now);
                ind.push(i);
                ch.push(c);
            }
            let ((im, imin, imax), (cm, cmin, cmax)) = (stats(&ind), stats(&ch));
            eprintln!(
                "bare model rhs {name} {part:<5} independent {im:6.2} ns  chained {cm:6.2} ns"
            );
            bare[part] = json!({
                "independent_ns": {"median": im, "min": imin, "max": imax},
                "chained_ns": {"median": cm, "min": cmin, "max": cmax},
            });
        }
        out[name] = json!({
            "state_len": model::state_len(&system), "rtol": tol, "atol": tol,
            "rhs_evals": first.stats.rhs_evals, "stats": format!("{:?}", first.stats),
            "events": first.events.iter().map(|e| json!({"name": e.name, "t": e.t, "y": e.y.as_slice()})).collect::<Vec<_>>(),
            "t_end": first.t, "y_end": first.y.as_slice(),
            "timing": timing, "rhs_bare": bare,
        });
    }
    Ok(out)
}
