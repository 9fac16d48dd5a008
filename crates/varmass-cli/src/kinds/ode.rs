//! The `ode` kind: a user's system y' = f(t, y) given as formulas, solved by
//! the library's integrators on a [`DynState`].
//!
//! ```toml
//! [scenario]
//! kind = "ode"
//!
//! [parameters]
//! k = 4.0
//!
//! [ode]
//! variables = ["x", "v"]      # state variables, in order (at most 32)
//! units = ["m", "m/s"]        # optional, one per variable
//! initial = [1.0, 0.0]        # numbers or formulas of parameters
//! rhs = ["v", "-k * x"]       # dx/dt, dv/dt: formulas in t, the variables, the parameters
//! span = [0.0, 10.0]          # t0 and t_end, s (t_end < t0 integrates backwards)
//! ```

use varmass::integrate::{
    DynState, EventRecord, EventSpec, Observer, OdeSystem, Solver, State, Stats, StopReason,
    DYN_CAPACITY,
};

use crate::error::{shown, SolveFailure};
use crate::formula::Formula;
use crate::kinds::{non_finite, solve_failure, ForwardingObserver};
use crate::scenario::reader::{Node, Result, Table};
use crate::scenario::{compile_formula, Context};
use crate::simulation::{
    Quantity, RunEnd, RunObserver, RunSettings, Scope, Simulation, UserEvents,
};

/// Keys of `[ode]`.
pub const KEYS: &[&str] = &["variables", "units", "initial", "rhs", "span"];

/// A user's ODE, ready to run.
#[derive(Debug, Clone)]
pub struct OdeSimulation {
    variables: Vec<Quantity>,
    initial: DynState,
    rhs: Vec<Formula>,
    t0: f64,
    t_end: f64,
}

/// Reads `[ode]`.
pub fn read(table: &Table<'_>, context: &Context<'_>) -> Result<Box<dyn Simulation>> {
    let variables_node = table.required("variables", "[\"x\", \"v\"]")?;
    let names = variables_node.array()?;
    if names.is_empty() || names.len() > DYN_CAPACITY {
        return Err(variables_node
            .error(format!(
                "an ODE needs 1 to {DYN_CAPACITY} variables, got {}",
                names.len()
            ))
            .expected(format!("between 1 and {DYN_CAPACITY} names")));
    }
    let mut declared: Vec<(&str, std::ops::Range<usize>)> = Vec::new();
    for node in &names {
        declared.push((node.string()?, node.span.clone()));
    }
    let namespace = context.namespace(&declared)?;
    let count = names.len();
    let units = match table.get("units") {
        Some(node) => same_length("units", &node, count)?
            .iter()
            .map(|u| u.label().map(str::to_string))
            .collect::<Result<Vec<_>>>()?,
        None => vec![String::new(); count],
    };
    let variables: Vec<Quantity> = declared
        .iter()
        .zip(units)
        .map(|((name, _), unit)| Quantity::new(*name, unit))
        .collect();

    let initial_node = table.required("initial", "[1.0, 0.0]")?;
    let mut initial = Vec::with_capacity(count);
    for node in same_length("initial", &initial_node, count)? {
        initial.push(context.constant(&node)?);
    }
    let rhs_node = table.required("rhs", "[\"v\", \"-k * x\"]")?;
    let rhs = same_length("rhs", &rhs_node, count)?
        .iter()
        .map(|node| compile_formula(node, &namespace))
        .collect::<Result<Vec<_>>>()?;

    let span_node = table.required("span", "[0.0, 10.0]")?;
    let span = span_node.array()?;
    if span.len() != 2 {
        return Err(span_node
            .error(format!("`span` has {} entries", span.len()))
            .expected("[t0, t_end] in s"));
    }
    let t0 = span[0].number()?;
    let t_end = span[1].number()?;
    if t0 == t_end {
        return Err(span_node
            .error("the time span is empty: t_end equals t0")
            .expected("t_end different from t0"));
    }
    let initial = DynState::from_slice(&initial).map_err(|e| initial_node.error(e.to_string()))?;
    Ok(Box::new(OdeSimulation {
        variables,
        initial,
        rhs,
        t0,
        t_end,
    }))
}

/// The elements of the array at `node`, which must have `count` of them.
fn same_length<'a>(key: &str, node: &Node<'a>, count: usize) -> Result<Vec<Node<'a>>> {
    let items = node.array()?;
    if items.len() == count {
        Ok(items)
    } else {
        Err(node
            .error(format!(
                "`{key}` has {} entries, but there are {count} variables",
                items.len()
            ))
            .expected(format!(
                "{count} entries, one per variable, in the order of `variables`"
            )))
    }
}

/// The system the solver integrates: the formulas, then the user's events.
struct System<'a> {
    rhs: &'a [Formula],
    events: &'a UserEvents,
    scope: Scope,
}

impl OdeSystem for System<'_> {
    type State = DynState;

    #[inline]
    fn rhs(&mut self, t: f64, y: &DynState, dydt: &mut DynState) {
        self.scope.set(t, y.as_slice());
        let values = self.scope.values();
        for (derivative, formula) in dydt.as_mut_slice().iter_mut().zip(self.rhs) {
            *derivative = formula.eval(values);
        }
    }

    fn event_count(&self) -> usize {
        self.events.len()
    }

    fn event_spec(&self, index: usize) -> EventSpec {
        self.events.spec(index)
    }

    #[inline]
    fn event_value(&mut self, index: usize, t: f64, y: &DynState) -> f64 {
        self.scope.set(t, y.as_slice());
        self.events.value(index, &self.scope)
    }
}

impl OdeSimulation {
    /// Names the `rhs` formulas that are not finite where a solve failed
    /// so (a cold path; see [`non_finite::explain`]).
    fn explain(&self, failure: &mut SolveFailure, events: &UserEvents) {
        let values = |t: f64, y: &[f64]| -> Vec<f64> {
            let mut scope = events.scope.clone();
            scope.set(t, y);
            self.rhs.iter().map(|f| f.eval(scope.values())).collect()
        };
        let direction = if self.t_end >= self.t0 { 1.0 } else { -1.0 };
        non_finite::explain(failure, direction, values, |t, y| {
            values(t, y)
                .into_iter()
                .zip(&self.rhs)
                .enumerate()
                .filter_map(|(i, (value, f))| {
                    non_finite::not_finite(value)
                        .map(|v| format!("`ode.rhs[{i}]` (\"{}\") gives {v}", shown(f.text())))
                })
                .collect()
        });
    }
}

impl Simulation for OdeSimulation {
    fn kind(&self) -> &'static str {
        "ode"
    }

    fn variables(&self) -> &[Quantity] {
        &self.variables
    }

    fn span(&self) -> (f64, f64) {
        (self.t0, self.t_end)
    }

    fn run(
        &mut self,
        settings: &RunSettings,
        events: &UserEvents,
        observer: &mut dyn RunObserver,
    ) -> std::result::Result<RunEnd, SolveFailure> {
        let start = (self.t0, &self.initial);
        let mut solver = Solver::<DynState>::new(settings.options)
            .map_err(|e| solve_failure(&e.into(), &self.variables, start))?;
        let mut system = System {
            rhs: &self.rhs,
            events,
            scope: events.scope.clone(),
        };
        let mut forward =
            ForwardingObserver::new(observer, (self.t0, self.t_end), settings.grid_step_s, |i| {
                events.name(i)
            });
        // Events `at` t0: the solver does not see an event due at its start.
        let mut fired = [false; crate::scenario::events::MAX_EVENTS];
        while let Some(index) = events.due_at(self.t0, &fired) {
            fired[index] = true;
            forward.event(&EventRecord {
                index,
                t: self.t0,
                y: self.initial,
                terminal: events.spec(index).terminal,
            });
            if events.spec(index).terminal {
                forward.sample(self.t0, &self.initial);
                return Ok(RunEnd {
                    t: self.t0,
                    state: self.initial.as_slice().to_vec(),
                    stop: events.name(index).to_string(),
                    stats: Stats::default(),
                    quantities: Vec::new(),
                    actions: Vec::new(),
                });
            }
        }
        let outcome = solver
            .solve(&mut system, self.t0, self.initial, self.t_end, &mut forward)
            .map_err(|e| {
                let mut failure = solve_failure(&e, &self.variables, start);
                self.explain(&mut failure, events);
                failure
            })?;
        Ok(RunEnd {
            t: outcome.t,
            state: outcome.y.as_slice().to_vec(),
            stop: match outcome.stop {
                StopReason::EndTime => "end_time".to_string(),
                StopReason::Event { index } => events.name(index).to_string(),
                other => format!("{other:?}"),
            },
            stats: outcome.stats,
            quantities: Vec::new(),
            actions: Vec::new(),
        })
    }
}
