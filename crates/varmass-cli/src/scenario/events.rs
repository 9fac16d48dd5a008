//! The scenario's own events (`[[events]]`) and diagnostics
//! (`[diagnostics]`), both formulas over the model's namespace.
//!
//! ```toml
//! [[events]]
//! name = "turning_point"   # as the summary shows it
//! when = "v"               # the event is a zero of this formula...
//! direction = "falling"    # ...crossed "falling", "rising" or "either" (default)
//! terminal = false         # whether it ends the run (default false)
//!
//! [[events]]
//! name = "check"
//! at = 2.5                 # or a fixed time, s (a number or a formula of parameters)
//!
//! [[events]]
//! name = "max_q"
//! extremum = "max"         # or an extremum ("max", "min", "either")...
//! of = "dynamic_pressure"  # ...of this formula
//!
//! [[events]]
//! name = "deploy"
//! after = "apogee"         # or a delay after another event (default 0 s)
//! delay = 1.5
//! actions = [{ enable_force = "chute" }, { set = { vx = "0" } }]
//!                          # (a rigid body: { drop_element = "booster" })
//! limit = 1                # fires at most once (any event of a model kind)
//!
//! [diagnostics]
//! energy = { formula = "0.5 * v^2 + 0.5 * k * x^2", unit = "J/kg" }
//! speed = "abs(v)"         # short form, no unit
//! ```

use varmass::integrate::Crossing;
use varmass::model::{Extremum, ModelAction};

use crate::formula::{Formula, Namespace, Role};
use crate::scenario::compile_formula;
use crate::scenario::reader::{backquoted_list, quoted_list, Node, Result, Table};
use crate::simulation::{ActionSpec, Quantity, Trigger, UserEvent};

/// Keys of one `[[events]]` entry of a kind without actions (the ode
/// kind, a rigid body's watches).
pub const EVENT_KEYS: &[&str] = &["name", "when", "at", "direction", "terminal"];

/// Keys of one `[[events]]` entry of a model kind.
pub const MODEL_EVENT_KEYS: &[&str] = &[
    "name",
    "when",
    "at",
    "direction",
    "terminal",
    "extremum",
    "of",
    "after",
    "delay",
    "actions",
    "limit",
];

/// The verbs of an action table, each with what it takes.
pub const ACTION_KEYS: &[&str] = &[
    "set",
    "start_stream",
    "stop_stream",
    "enable_force",
    "disable_force",
    "scale_force",
    "factor",
    "drop_mass",
    "drop_element",
    "hold_attitude",
    "switch_stream",
    "rate",
    "velocity",
];

/// Keys of an action table that qualify its verb rather than name one.
const ACTION_QUALIFIERS: &[&str] = &["factor", "rate", "velocity"];

/// What a model kind lets events do: which model actions it can carry out.
pub struct ActionContext<'a> {
    /// Checks a model action (the names it refers to), with the reason
    /// when refused.
    pub check: &'a dyn Fn(&ModelAction) -> std::result::Result<(), String>,
    /// Names of the events the model has (for `after`).
    pub model_events: &'a [&'a str],
    /// Reads a `switch_stream` action table (its new `rate` and
    /// `velocity` are read as the kind reads a stream's).
    pub switch: &'a dyn Fn(&Table<'_>) -> Result<ModelAction>,
}

/// Keys of a diagnostic given as a table.
pub const DIAGNOSTIC_KEYS: &[&str] = &["formula", "unit"];

/// Most events a scenario may define.
pub const MAX_EVENTS: usize = 256;

/// Reads `[[events]]` (absent means none). `reserved` are names the model
/// already gives its own events.
pub fn read_events(
    node: Option<Node<'_>>,
    namespace: &Namespace,
    reserved: &[&str],
    actions: Option<&ActionContext<'_>>,
) -> Result<Vec<UserEvent>> {
    let Some(node) = node else {
        return Ok(Vec::new());
    };
    let items = node.array().map_err(|e| {
        e.expected("an array of tables: `[[events]]` headers, each with `name` and `when` or `at`")
    })?;
    if items.len() > MAX_EVENTS {
        return Err(node.error(format!(
            "{} events; at most {MAX_EVENTS} are allowed",
            items.len()
        )));
    }
    let mut events: Vec<UserEvent> = Vec::new();
    for item in &items {
        let table = item.table(if actions.is_some() {
            MODEL_EVENT_KEYS
        } else {
            EVENT_KEYS
        })?;
        let name_node = table.required("name", "\"a name\"")?;
        let name = name_node.label()?.trim();
        if name.is_empty() {
            return Err(name_node.error("an event name cannot be empty"));
        }
        if reserved.contains(&name) {
            return Err(name_node
                .error(format!("the model already has an event named \"{name}\""))
                .expected(format!(
                    "a name other than the model's own events ({})",
                    quoted_list(reserved)
                )));
        }
        if events.iter().any(|e| e.name == name) {
            return Err(name_node
                .error(format!("there is already an event named \"{name}\""))
                .expected("a name of its own for each event"));
        }
        let trigger = read_trigger(&table, name, namespace)?;
        let terminal = match table.get("terminal") {
            Some(n) => n.boolean()?,
            None => false,
        };
        let event_actions = match (actions, table.get("actions")) {
            (Some(context), Some(node)) => read_actions(&node, namespace, context)?,
            _ => Vec::new(),
        };
        let limit = match table.get("limit") {
            Some(n) => {
                let v = n.number()?;
                if !(v >= 1.0 && v <= f64::from(u32::MAX) && v.fract() == 0.0) {
                    return Err(n
                        .error(format!("`limit` is {v}"))
                        .expected("a whole number of firings, at least 1"));
                }
                Some(v as u32)
            }
            None => None,
        };
        events.push(UserEvent {
            name: name.to_string(),
            trigger,
            terminal,
            actions: event_actions,
            limit,
        });
    }
    // `after` names an event of the model or of the scenario.
    if let Some(context) = actions {
        for (event, item) in events.iter().zip(items) {
            if let Trigger::After {
                event: followed, ..
            } = &event.trigger
            {
                let known = context.model_events.contains(&followed.as_str())
                    || events.iter().any(|e| &e.name == followed);
                if !known {
                    let mut names: Vec<&str> = context.model_events.to_vec();
                    names.extend(events.iter().map(|e| e.name.as_str()));
                    let table = item.table(MODEL_EVENT_KEYS)?;
                    let node = table.required("after", "an event name")?;
                    return Err(node
                        .error(format!("there is no event named \"{followed}\""))
                        .expected(format!("one of {}", quoted_list(&names)))
                        .maybe_help(crate::error::did_you_mean(followed, names.iter().copied())));
                }
            }
        }
    }
    Ok(events)
}

/// The trigger of one `[[events]]` entry: exactly one of `when`, `at`,
/// `extremum` (with `of`) and `after` (with `delay`).
fn read_trigger(table: &Table<'_>, name: &str, namespace: &Namespace) -> Result<Trigger> {
    let given: Vec<(&str, Node<'_>)> = ["when", "at", "extremum", "after"]
        .iter()
        .filter_map(|key| table.get(key).map(|n| (*key, n)))
        .collect();
    if given.len() > 1 {
        return Err(given[1].1.error(format!(
            "an event has one of `when`, `at`, `extremum` and `after`; this one has `{}` and `{}`",
            given[0].0, given[1].0
        )));
    }
    let Some((key, node)) = given.into_iter().next() else {
        return Err(table
            .error(format!("the event \"{name}\" says neither `when` nor `at`"))
            .expected("`when = \"<formula>\"`, `at = <time in s>`, `extremum = \"max\"` with `of`, or `after = \"<event>\"`"));
    };
    for (other, applies) in [
        ("direction", "when"),
        ("of", "extremum"),
        ("delay", "after"),
    ] {
        if let Some(n) = table.get(other) {
            if key != applies {
                return Err(n.error(format!(
                    "`{other}` applies only to an event with `{applies}`"
                )));
            }
        }
    }
    Ok(match key {
        "when" => {
            let crossing = match table.get("direction") {
                None => Crossing::Either,
                Some(d) => match d.choice(&["falling", "rising", "either"])? {
                    "falling" => Crossing::Falling,
                    "rising" => Crossing::Rising,
                    _ => Crossing::Either,
                },
            };
            Trigger::Zero {
                formula: Box::new(compile_formula(&node, namespace)?),
                crossing,
            }
        }
        "at" => Trigger::At(event_time(&node, namespace)?),
        "extremum" => {
            let extremum = match node.choice(&["max", "min", "either"])? {
                "max" => Extremum::Maximum,
                "min" => Extremum::Minimum,
                _ => Extremum::Either,
            };
            let of = table.required("of", "\"<formula>\" (the quantity whose extremum it is)")?;
            Trigger::Extremum {
                formula: Box::new(compile_formula(&of, namespace)?),
                extremum,
            }
        }
        _ => {
            let delay_s = match table.get("delay") {
                Some(d) => {
                    let v = event_time(&d, namespace)?;
                    if !(v.is_finite() && v >= 0.0) {
                        return Err(d
                            .error(format!("`delay` is {v}"))
                            .expected("a delay >= 0 s"));
                    }
                    v
                }
                None => 0.0,
            };
            Trigger::After {
                event: node.label()?.trim().to_string(),
                delay_s,
            }
        }
    })
}

/// Reads an event's `actions`: an array of tables, each with one verb.
fn read_actions(
    node: &Node<'_>,
    namespace: &Namespace,
    context: &ActionContext<'_>,
) -> Result<Vec<ActionSpec>> {
    let items = node.array().map_err(|e| {
        e.expected("an array of action tables, e.g. [{ enable_force = \"chute\" }]")
    })?;
    let mut actions = Vec::new();
    for item in &items {
        let table = item.table(ACTION_KEYS)?;
        let verbs: Vec<&str> = ACTION_KEYS
            .iter()
            .copied()
            .filter(|k| !ACTION_QUALIFIERS.contains(k) && table.get(k).is_some())
            .collect();
        let verb = match verbs.as_slice() {
            [verb] => *verb,
            [] => {
                return Err(item
                    .error("an action with no verb")
                    .expected(format!("one of {}", backquoted_list(&ACTION_KEYS[..5]))))
            }
            [first, second, ..] => {
                return Err(item.error(format!(
                    "one verb per action table; this one has `{first}` and `{second}`"
                )))
            }
        };
        if let Some(f) = table.get("factor") {
            if verb != "scale_force" {
                return Err(f.error("`factor` goes with `scale_force`"));
            }
        }
        for key in ["rate", "velocity"] {
            if let (Some(n), true) = (table.get(key), verb != "switch_stream") {
                return Err(n.error(format!("`{key}` goes with `switch_stream`")));
            }
        }
        let value = table.required(verb, "a value")?;
        let model = |action: ModelAction, at: &Node<'_>| -> Result<ActionSpec> {
            (context.check)(&action).map_err(|why| at.error(why))?;
            Ok(ActionSpec::Model(action))
        };
        match verb {
            "set" => {
                let sets = value.open_table().map_err(|e| {
                    e.expected("a table of variable = formula, e.g. set = { vx = \"0\" }")
                })?;
                for (variable, key_span, formula) in sets.entries() {
                    let settable = namespace.names_with_role(Role::State).contains(&variable);
                    if !settable {
                        return Err(sets
                            .source
                            .error(key_span, format!("`{variable}` is not a state variable"))
                            .expected(format!(
                                "one of {}",
                                backquoted_list(&namespace.names_with_role(Role::State))
                            )));
                    }
                    actions.push(ActionSpec::Set {
                        variable: variable.to_string(),
                        value: Box::new(compile_formula(&formula, namespace)?),
                    });
                }
            }
            "start_stream" => actions.push(model(
                ModelAction::StartStream(value.label()?.to_string()),
                &value,
            )?),
            "stop_stream" => actions.push(model(
                ModelAction::StopStream(value.label()?.to_string()),
                &value,
            )?),
            "enable_force" | "disable_force" => actions.push(model(
                ModelAction::SetForceFactor {
                    name: value.label()?.to_string(),
                    factor: if verb == "enable_force" { 1.0 } else { 0.0 },
                },
                &value,
            )?),
            "scale_force" => {
                let factor = table.required("factor", "a factor >= 0")?;
                actions.push(model(
                    ModelAction::SetForceFactor {
                        name: value.label()?.to_string(),
                        factor: factor.number()?,
                    },
                    &factor,
                )?)
            }
            "switch_stream" => {
                if table.get("rate").is_none() && table.get("velocity").is_none() {
                    return Err(item
                        .error("`switch_stream` needs the stream's new `rate`, `velocity` or both")
                        .expected("e.g. { switch_stream = \"main\", rate = { law = \"constant\", rate = 2 } }"));
                }
                let action = (context.switch)(&table)?;
                actions.push(model(action, &value)?)
            }
            "hold_attitude" => {
                if !value.boolean()? {
                    return Err(value
                        .error("`hold_attitude = false` does nothing")
                        .expected("hold_attitude = true"));
                }
                actions.push(model(ModelAction::HoldAttitude, &value)?)
            }
            "drop_element" => actions.push(model(
                ModelAction::DropElement {
                    name: value.label()?.to_string(),
                },
                &value,
            )?),
            _ => actions.push(model(
                ModelAction::DropMass {
                    mass_kg: value.number()?,
                },
                &value,
            )?),
        }
    }
    Ok(actions)
}

/// Keys of an integral given as a table.
pub const INTEGRAL_KEYS: &[&str] = &["integrand", "unit", "initial"];

/// Reads one `[integrals]` entry: `name = "integrand"` or
/// `name = { integrand = "...", unit = "J", initial = 0 }` (theory (V.5)).
pub fn read_integral(
    name: &str,
    key_span: std::ops::Range<usize>,
    node: &Node<'_>,
    namespace: &Namespace,
    context: &crate::scenario::Context<'_>,
) -> Result<crate::simulation::IntegralSpec> {
    if let Err(why) = crate::formula::check_name(name) {
        return Err(node.source.error(key_span, why));
    }
    let (integrand, unit, initial_value) = match node.value {
        toml::de::DeValue::Table(_) => {
            let t = node.table(INTEGRAL_KEYS)?;
            let unit = match t.get("unit") {
                Some(u) => u.label()?.to_string(),
                None => String::new(),
            };
            let initial = match t.get("initial") {
                Some(i) => context.constant(&i)?,
                None => 0.0,
            };
            (t.required("integrand", "\"<formula>\"")?, unit, initial)
        }
        _ => (node.clone(), String::new(), 0.0),
    };
    Ok(crate::simulation::IntegralSpec {
        quantity: Quantity::new(name, unit),
        integrand: compile_formula(&integrand, namespace)?,
        initial_value,
    })
}

/// An event's `at`: a number, or a formula of the parameters (`"t_burn +
/// 2"`), s. A formula of `t` or of the state is refused: a time event's
/// time is fixed before the run.
fn event_time(node: &Node<'_>, namespace: &Namespace) -> Result<f64> {
    let time = match node.value {
        toml::de::DeValue::String(_) => {
            let formula = compile_formula(node, namespace)?;
            if !formula.is_constant() {
                return Err(node
                    .error(format!(
                        "`{}` is a time fixed before the run: it cannot depend on `t` or the state",
                        node.path
                    ))
                    .expected("a number or a formula of the parameters, in s")
                    .help("for an event where a formula of the state crosses zero, use `when`"));
            }
            formula.eval(&[])
        }
        _ => node.number()?,
    };
    if !time.is_finite() {
        return Err(node
            .error(format!("`{}` evaluates to {time}", node.path))
            .expected("a finite time in s"));
    }
    Ok(time)
}

/// A user diagnostic: a quantity computed from the state at each sample.
#[derive(Debug, Clone)]
pub struct Diagnostic {
    /// Name and unit.
    pub quantity: Quantity,
    /// How it is computed.
    pub formula: Formula,
}

/// A scenario's diagnostics, with the order in which they are evaluated:
/// each after the diagnostics it uses. (A model's own derived values are
/// its published quantities, not diagnostics.)
#[derive(Debug, Clone, Default)]
pub struct Diagnostics {
    /// The diagnostics, in file order.
    pub list: Vec<Diagnostic>,
    /// Indices into `list`, each after those its formula uses.
    pub order: Vec<usize>,
    /// The slot of `list[0]` in the values; diagnostic `i` has slot
    /// `first_slot + i`, after the model's quantities.
    pub first_slot: usize,
}

/// One `[diagnostics]` entry before its formula is compiled.
struct PendingDiagnostic<'a> {
    name: &'a str,
    key_span: std::ops::Range<usize>,
    formula: Node<'a>,
    unit: String,
}

/// Reads `[diagnostics]` (absent means none). `taken` are the names of the
/// state variables. A diagnostic's formula may name other diagnostics
/// (each has a slot after the namespace's, in list order); they are
/// evaluated in dependency order, and a cycle is refused at the key of the
/// diagnostic that closes it.
pub fn read_diagnostics(
    table: Option<Table<'_>>,
    namespace: &Namespace,
    taken: &[&str],
) -> Result<Diagnostics> {
    let first_slot = namespace.len();
    let Some(table) = table else {
        return Ok(Diagnostics {
            list: Vec::new(),
            order: Vec::new(),
            first_slot,
        });
    };
    let mut scope = namespace.clone();
    let name_slot = |scope: &mut Namespace, name: &str| {
        // A parameter of the same name wins (as over a model quantity):
        // the diagnostic keeps its slot but formulas cannot name it.
        if scope.contains(name) || scope.push(name, Role::Diagnostic).is_err() {
            scope.reserve_slot();
        }
    };
    let mut pending: Vec<PendingDiagnostic<'_>> = Vec::new();
    for (name, key_span, node) in table.entries() {
        if let Err(why) = crate::formula::check_name(name) {
            return Err(table.source.error(key_span, why));
        }
        if taken.contains(&name) || namespace.slot(name).is_some() {
            return Err(table
                .source
                .error(key_span, format!("the name `{name}` is already used"))
                .expected("a diagnostic name different from the variables and parameters"));
        }
        let (formula, unit) = match node.value {
            toml::de::DeValue::Table(_) => {
                let t = node.table(DIAGNOSTIC_KEYS)?;
                let unit = match t.get("unit") {
                    Some(u) => u.label()?.to_string(),
                    None => String::new(),
                };
                (t.required("formula", "\"<formula>\"")?, unit)
            }
            _ => (node, String::new()),
        };
        name_slot(&mut scope, name);
        pending.push(PendingDiagnostic {
            name,
            key_span,
            formula,
            unit,
        });
    }
    let mut list = Vec::with_capacity(pending.len());
    for p in &pending {
        list.push(Diagnostic {
            quantity: Quantity::new(p.name, p.unit.clone()),
            formula: compile_formula(&p.formula, &scope)?,
        });
    }
    // Depth first, in file order: each diagnostic after those it uses.
    let uses = |i: usize| -> Vec<usize> {
        list[i]
            .formula
            .slots()
            .iter()
            .filter_map(|&s| s.checked_sub(first_slot))
            .filter(|&j| j < list.len())
            .collect()
    };
    let mut done = vec![false; list.len()];
    let mut order = Vec::with_capacity(list.len());
    for start in 0..list.len() {
        if done[start] {
            continue;
        }
        // (diagnostic, next of its uses to visit)
        let mut stack: Vec<(usize, usize)> = vec![(start, 0)];
        while let Some(&mut (i, ref mut next)) = stack.last_mut() {
            let used = uses(i);
            if let Some(&j) = used.get(*next) {
                *next += 1;
                if done[j] {
                    continue;
                }
                if let Some(at) = stack.iter().position(|&(k, _)| k == j) {
                    let cycle: Vec<&str> = stack[at..]
                        .iter()
                        .map(|&(k, _)| list[k].quantity.name.as_str())
                        .chain(std::iter::once(list[j].quantity.name.as_str()))
                        .collect();
                    let Some(p) = pending.get(j) else {
                        continue;
                    };
                    return Err(p
                        .formula
                        .source
                        .error(
                            p.key_span.clone(),
                            format!("diagnostics depend on each other: {}", cycle.join(" -> ")),
                        )
                        .expected("each diagnostic a formula of the state and of other diagnostics, without a cycle"));
                }
                stack.push((j, 0));
            } else {
                done[i] = true;
                order.push(i);
                stack.pop();
            }
        }
    }
    Ok(Diagnostics {
        list,
        order,
        first_slot,
    })
}
