//! The parachutes of a `[rocket_flight]` (theory (V.66)): each one's drag
//! area, lag and trigger — `"apogee"`, a height on descent, `{ after =
//! "<event>", delay = s }` after any of the flight's events, or `{ when =
//! "<formula>", direction = ... }` at a zero of a formula of `t`, the state
//! and the flight's quantities (`height`, `vertical_speed`, `mach`, ...).
//!
//! A formula's names and an `after`'s event are known only once the flight
//! is built: the parachutes are read first with those triggers left at
//! apogee, the flight is built once to learn its names, and then the
//! formulas are compiled and the events checked at their place in the file.

use varmass::flight::{CanopyAddedMass, Parachute, ParachuteTrigger, RocketFlight};
use varmass::integrate::{Crossing, OdeSystem};
use varmass::model::{Function, Model, ScalarFunction};

use crate::formula::{Formula, Role};
use crate::kinds::laws;
use crate::scenario::reader::{Node, Result, Table};
use crate::scenario::{compile_formula, Context};

/// Keys of a parachute.
const PARACHUTE_KEYS: &[&str] = &["name", "cd_s", "trigger", "lag", "added_mass"];

/// `added_mass`: `true` (RocketPy's canopy: R = √(C_d S / (1.4 π)), h = R,
/// porosity 0.0432), `false`, or `{ radius, height, porosity }` with those
/// defaults (V.75).
fn read_added_mass(
    node: &Node<'_>,
    context: &Context<'_>,
    drag_area_m2: f64,
) -> Result<Option<CanopyAddedMass>> {
    let default = CanopyAddedMass::rocketpy_default(drag_area_m2);
    if let toml::de::DeValue::Boolean(on) = node.value {
        return Ok(on.then_some(default));
    }
    let t = node.table(&["radius", "height", "porosity"])?;
    let radius_m = match t.get("radius") {
        Some(n) => laws::positive_constant(&n, context)?,
        None => default.radius_m,
    };
    let porosity = match t.get("porosity") {
        Some(n) => {
            let p = laws::non_negative_constant(&n, context)?;
            if p >= 1.0 {
                return Err(n
                    .error(format!("a porosity of {p}"))
                    .expected("the open fraction of the canopy, from 0 to below 1"));
            }
            p
        }
        None => default.porosity,
    };
    Ok(Some(CanopyAddedMass {
        radius_m,
        height_m: match t.get("height") {
            Some(n) => laws::positive_constant(&n, context)?,
            None => radius_m,
        },
        porosity,
    }))
}

/// Keys of a table trigger.
const TRIGGER_KEYS: &[&str] = &["after", "delay", "when", "direction"];

/// A trigger that needs the built flight's names.
enum Deferred<'a> {
    /// `{ after, delay }`: the event's node and the delay.
    After(Node<'a>, f64),
    /// `{ when, direction }`: the formula's node and the crossing.
    When(Node<'a>, Crossing),
}

/// A formula of `[t, state..., quantities...]` as the flight's events read
/// their values.
struct TriggerFormula(Formula);

impl ScalarFunction for TriggerFormula {
    fn value(&self, values: &[f64]) -> f64 {
        self.0.eval(values)
    }
}

/// One parachute, with its trigger when it must wait for the names.
fn read_parachute<'a>(
    node: &Node<'a>,
    context: &Context<'_>,
) -> Result<(Parachute, Option<Deferred<'a>>)> {
    let t = node.table(PARACHUTE_KEYS)?;
    let trigger_node = t.required(
        "trigger",
        "\"apogee\", a height on descent (m), { after = \"apogee\", delay = 1 } or { when = \"height - 500\" }",
    )?;
    let mut deferred = None;
    let trigger = match trigger_node.value {
        toml::de::DeValue::String(_) => {
            trigger_node.choice(&["apogee"])?;
            ParachuteTrigger::Apogee
        }
        toml::de::DeValue::Table(_) => {
            deferred = Some(read_table_trigger(&trigger_node, context)?);
            ParachuteTrigger::Apogee
        }
        _ => ParachuteTrigger::HeightOnDescent {
            height_m: context.constant(&trigger_node)?,
        },
    };
    let drag_area_m2 = laws::positive_constant(&t.required("cd_s", "1.0  # m^2")?, context)?;
    let chute = Parachute {
        name: t.required("name", "\"drogue\"")?.label()?.to_string(),
        drag_area_m2,
        trigger,
        lag_s: match t.get("lag") {
            Some(n) => laws::non_negative_constant(&n, context)?,
            None => 0.0,
        },
        added_mass: match t.get("added_mass") {
            Some(n) => read_added_mass(&n, context, drag_area_m2)?,
            None => None,
        },
    };
    Ok((chute, deferred))
}

/// `{ after = "<event>", delay = s }` or `{ when = "<formula>", direction }`.
fn read_table_trigger<'a>(node: &Node<'a>, context: &Context<'_>) -> Result<Deferred<'a>> {
    let t = node.table(TRIGGER_KEYS)?;
    match (t.get("after"), t.get("when")) {
        (Some(after), None) => {
            if let Some(d) = t.get("direction") {
                return Err(d
                    .error("`direction` belongs to a `when` trigger")
                    .expected("`delay` with `after`"));
            }
            after.label()?;
            let delay = match t.get("delay") {
                Some(n) => laws::non_negative_constant(&n, context)?,
                None => 0.0,
            };
            Ok(Deferred::After(after, delay))
        }
        (None, Some(when)) => {
            if let Some(d) = t.get("delay") {
                return Err(d
                    .error("`delay` belongs to an `after` trigger")
                    .expected("`direction` with `when`"));
            }
            let crossing = match t.get("direction") {
                None => Crossing::Either,
                Some(d) => match d.choice(&["falling", "rising", "either"])? {
                    "falling" => Crossing::Falling,
                    "rising" => Crossing::Rising,
                    _ => Crossing::Either,
                },
            };
            Ok(Deferred::When(when, crossing))
        }
        (Some(_), Some(when)) => Err(when
            .error("a trigger with both `after` and `when`")
            .expected("one of `after` (an event) or `when` (a formula)")),
        (None, None) => Err(node
            .error("a trigger table without `after` or `when`")
            .expected("{ after = \"apogee\", delay = 1 } or { when = \"height - 500\", direction = \"falling\" }")),
    }
}

/// Reads `parachutes` into `flight`.
pub fn read_parachutes(
    table: &Table<'_>,
    context: &Context<'_>,
    mut flight: RocketFlight,
) -> Result<RocketFlight> {
    let Some(node) = table.get("parachutes") else {
        return Ok(flight);
    };
    let mut deferred: Vec<(usize, Deferred<'_>)> = Vec::new();
    let items = node.array()?;
    for item in &items {
        let (chute, later) = read_parachute(item, context)?;
        if flight.parachutes.iter().any(|c| c.name == chute.name) {
            return Err(item
                .error(format!("a second parachute called `{}`", chute.name))
                .expected("a name of its own for each parachute"));
        }
        if let Some(later) = later {
            deferred.push((flight.parachutes.len(), later));
        }
        flight = flight.parachute(chute);
    }
    if deferred.is_empty() {
        return Ok(flight);
    }
    // The names: the flight built with those triggers at apogee.
    let built = flight
        .build()
        .map_err(|e| table.error(format!("the flight cannot be built: {e}")))?;
    let model = &built.model;
    let events: Vec<String> = (0..model.event_count())
        .map(|i| model.event(i).name.to_string())
        .collect();
    let states = model.state_names();
    let spans: Vec<(&str, std::ops::Range<usize>)> = states
        .iter()
        .map(|n| (n.as_str(), node.span.clone()))
        .collect();
    let mut namespace = context.namespace(&spans)?;
    for quantity in model.quantities() {
        namespace
            .push(&quantity.name, Role::Derived)
            .map_err(|why| {
                node.error(format!("the flight's quantity `{}`: {why}", quantity.name))
            })?;
    }
    for (index, later) in deferred {
        let trigger = match later {
            Deferred::After(event, delay_s) => {
                let name = event.label()?;
                let own = format!("{} trigger", flight.parachutes[index].name);
                if !events.iter().any(|e| e == name) || name == own {
                    let known: Vec<&str> = events
                        .iter()
                        .map(String::as_str)
                        .filter(|e| *e != own)
                        .collect();
                    return Err(event
                        .error(format!("the flight has no event `{name}`"))
                        .expected(format!("one of its events: {}", known.join(", "))));
                }
                ParachuteTrigger::After {
                    event: name.to_string(),
                    delay_s,
                }
            }
            Deferred::When(formula, crossing) => {
                let function: Function =
                    std::sync::Arc::new(TriggerFormula(compile_formula(&formula, &namespace)?));
                ParachuteTrigger::When { function, crossing }
            }
        };
        flight.parachutes[index].trigger = trigger;
    }
    Ok(flight)
}
