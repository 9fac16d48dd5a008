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
//! at = 2.5                 # or a fixed time, s
//!
//! [diagnostics]
//! energy = { formula = "0.5 * v^2 + 0.5 * k * x^2", unit = "J/kg" }
//! speed = "abs(v)"         # short form, no unit
//! ```

use varmass::integrate::Crossing;

use crate::formula::{Formula, Namespace};
use crate::scenario::compile_formula;
use crate::scenario::reader::{quoted_list, Node, Result, Table};
use crate::simulation::{Quantity, Trigger, UserEvent};

/// Keys of one `[[events]]` entry.
pub const EVENT_KEYS: &[&str] = &["name", "when", "at", "direction", "terminal"];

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
    for item in items {
        let table = item.table(EVENT_KEYS)?;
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
        let trigger = match (table.get("when"), table.get("at")) {
            (Some(_), Some(at)) => {
                return Err(
                    at.error("an event has either `when` (a formula) or `at` (a time), not both")
                )
            }
            (None, None) => {
                return Err(table
                    .error(format!("the event \"{name}\" says neither `when` nor `at`"))
                    .expected("`when = \"<formula>\"` or `at = <time in s>`"))
            }
            (Some(when), None) => {
                let crossing = match table.get("direction") {
                    None => Crossing::Either,
                    Some(d) => match d.choice(&["falling", "rising", "either"])? {
                        "falling" => Crossing::Falling,
                        "rising" => Crossing::Rising,
                        _ => Crossing::Either,
                    },
                };
                Trigger::Zero {
                    formula: Box::new(compile_formula(&when, namespace)?),
                    crossing,
                }
            }
            (None, Some(at)) => {
                if let Some(d) = table.get("direction") {
                    return Err(d.error("`direction` applies only to an event with `when`"));
                }
                Trigger::At(at.number()?)
            }
        };
        let terminal = match table.get("terminal") {
            Some(n) => n.boolean()?,
            None => false,
        };
        events.push(UserEvent {
            name: name.to_string(),
            trigger,
            terminal,
        });
    }
    Ok(events)
}

/// A user diagnostic: a quantity computed from the state at each sample.
#[derive(Debug, Clone)]
pub struct Diagnostic {
    /// Name and unit.
    pub quantity: Quantity,
    /// How it is computed.
    pub formula: Formula,
}

impl Diagnostic {
    /// A kind's own diagnostic, from a formula the kind writes itself (not
    /// the user): an error names it as internal.
    pub fn internal(
        name: &str,
        unit: &str,
        text: &str,
        namespace: &Namespace,
    ) -> std::result::Result<Self, String> {
        Formula::compile(text, namespace)
            .map(|formula| Diagnostic {
                quantity: Quantity::new(name, unit),
                formula,
            })
            .map_err(|p| format!("internal formula of `{name}` = {text}: {}", p.message))
    }
}

/// Reads `[diagnostics]` (absent means none). `taken` are the names of the
/// state variables and the model's own outputs.
pub fn read_diagnostics(
    table: Option<Table<'_>>,
    namespace: &Namespace,
    taken: &[&str],
) -> Result<Vec<Diagnostic>> {
    let Some(table) = table else {
        return Ok(Vec::new());
    };
    let mut diagnostics: Vec<Diagnostic> = Vec::new();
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
        let (formula_node, unit) = match node.value {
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
        diagnostics.push(Diagnostic {
            quantity: Quantity::new(name, unit),
            formula: compile_formula(&formula_node, namespace)?,
        });
    }
    Ok(diagnostics)
}
