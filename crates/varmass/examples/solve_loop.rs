//! Solves one benchmark scenario many times in a loop and prints the RHS
//! evaluation count: a steady target for `valgrind --tool=callgrind`, whose
//! instruction counts (unlike seconds) repeat exactly from run to run.
//!
//! ```text
//! cargo build --profile dist -p varmass --example solve_loop
//! valgrind --tool=callgrind target/dist/examples/solve_loop model-a 1000
//! ```
//! Scenarios: `a` (the plain (x, v, m) ODE), `b` (the plain ODE), `model-a`
//! and `model-b` (through `varmass::model::simulate`), `augmented-a` and
//! `augmented-b` (the same inside `model::Augmented`, as `varmass run`
//! holds a model).

#[path = "../benches/common/scenarios.rs"]
mod scenarios;

#[path = "../benches/common/model.rs"]
mod model;

use std::hint::black_box;

use varmass::integrate::{DynState, Method, Options, Solver};
use varmass::model::{simulate, Augmented};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (which, repeats) = match (args.get(1), args.get(2).map(|n| n.parse::<usize>())) {
        (Some(w), Some(Ok(n))) => (w.as_str(), n),
        (Some(w), None) => (w.as_str(), 1000),
        _ => {
            eprintln!("usage: solve_loop a|b|model-a|model-b|augmented-a|augmented-b [repeats]");
            std::process::exit(2);
        }
    };
    let mut evals = 0;
    match which {
        "a" => {
            let mut solver = scenarios::dop853::<3>(scenarios::A_TOLERANCE);
            for _ in 0..repeats {
                let run = black_box(scenarios::solve_a_xvm(&mut solver).expect("A solves"));
                evals = run.evals_burn + run.evals_coast;
            }
        }
        "b" => {
            let mut solver = scenarios::dop853::<5>(scenarios::B_TOLERANCE);
            for _ in 0..repeats {
                let run = black_box(scenarios::solve_b(&mut solver).expect("B solves"));
                evals = run.evals_burn + run.evals_coast;
            }
        }
        "model-a" | "model-b" => {
            let (mut system, tolerance, t_end) = if which == "model-a" {
                (model::model_a(), scenarios::A_TOLERANCE, 1000.0)
            } else {
                (model::model_b(), scenarios::B_TOLERANCE, 5000.0)
            };
            let options = Options::new(Method::Dop853, tolerance, tolerance);
            let mut solver = Solver::<DynState>::new(options).expect("valid options");
            for _ in 0..repeats {
                let run = simulate(
                    black_box(&mut system),
                    &mut solver,
                    t_end,
                    &mut varmass::integrate::NoObserver,
                )
                .expect("the model solves");
                evals = run.stats.rhs_evals;
            }
        }
        "augmented-a" | "augmented-b" => {
            // The command line's path: the model inside an `Augmented`
            // without additions, as `varmass run` and `bench` hold it.
            let (system, tolerance, t_end) = if which == "augmented-a" {
                (model::model_a(), scenarios::A_TOLERANCE, 1000.0)
            } else {
                (model::model_b(), scenarios::B_TOLERANCE, 5000.0)
            };
            let mut system = Augmented::new(system, Vec::new(), Vec::new()).expect("augments");
            let options = Options::new(Method::Dop853, tolerance, tolerance);
            let mut solver = Solver::<DynState>::new(options).expect("valid options");
            for _ in 0..repeats {
                let run = simulate(black_box(&mut system), &mut solver, t_end, &mut ())
                    .expect("the model solves");
                evals = run.stats.rhs_evals;
            }
        }
        other => {
            eprintln!(
                "unknown scenario {other}: a, b, model-a, model-b, augmented-a or augmented-b"
            );
            std::process::exit(2);
        }
    }
    println!("{which}: {repeats} solves, {evals} RHS evaluations each");
}
