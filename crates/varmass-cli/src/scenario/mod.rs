//! Scenario files: TOML in SI units, read into a [`Scenario`] ready to run.
//!
//! A file has a `[scenario]` table naming its kind, the kind's own section
//! (named like the kind, e.g. `[ode]`), and shared tables: `[parameters]`,
//! `[integrator]`, `[[events]]`, `[diagnostics]` and `[output]`. Every value
//! is checked when the file is loaded, and the first problem is reported as
//! an [`InputError`](crate::error::InputError) with its file, line and column. The reference is
//! `docs/scenarios.md`.

pub mod events;
pub mod integrator;
pub mod outputs;
pub mod parameters;
pub mod reader;

use std::ops::Range;

use varmass::integrate::Options;

use crate::error::did_you_mean;
use crate::formula::{Formula, Namespace, Role};
use crate::number::format_number;
use crate::simulation::{Scope, Simulation, UserEvents};
use crate::source::Source;

pub use events::{Diagnostic, Diagnostics};
pub use outputs::{OutputSettings, PlotFormat};
pub use parameters::Parameters;
use reader::{backquoted_list, quoted_list, Node, Result, Table};

/// Shared top-level tables (the kinds' sections come on top).
pub const SHARED_SECTIONS: &[&str] = &[
    "scenario",
    "parameters",
    "integrator",
    "events",
    "integrals",
    "diagnostics",
    "output",
    "dispersion",
];

/// Keys of `[scenario]`.
pub const SCENARIO_KEYS: &[&str] = &["name", "kind", "description"];

/// A scenario, checked and ready to run.
pub struct Scenario {
    /// Its name (`[scenario] name`, or the file's stem).
    pub name: String,
    /// Its description, if any.
    pub description: Option<String>,
    /// The model.
    pub simulation: Box<dyn Simulation>,
    /// The named constants.
    pub parameters: Parameters,
    /// The user's events.
    pub events: UserEvents,
    /// The diagnostics (the kind's, then the file's), with their order of
    /// evaluation.
    pub diagnostics: Diagnostics,
    /// Integrator settings from the file.
    pub options: Options,
    /// Output settings.
    pub output: OutputSettings,
}

impl std::fmt::Debug for Scenario {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Scenario")
            .field("name", &self.name)
            .field("kind", &self.simulation.kind())
            .finish_non_exhaustive()
    }
}

impl Scenario {
    /// A scope for the diagnostics: t, the state, the model's quantities
    /// and a slot for each diagnostic.
    pub fn scope(&self) -> Scope {
        Scope::new(
            self.simulation.variables().len(),
            self.simulation.quantities().len() + self.diagnostics.list.len(),
        )
    }
}

/// What a kind's reader may use: the file and the parameters.
pub struct Context<'a> {
    /// The file.
    pub source: &'a Source,
    /// The parameters, already evaluated.
    pub parameters: &'a Parameters,
}

impl Context<'_> {
    /// The namespace of formulas of a model with these state variables
    /// (name and place in the file): `t` and the variables in slots 0..=n,
    /// the parameters as constants.
    pub fn namespace(&self, states: &[(&str, Range<usize>)]) -> Result<Namespace> {
        let mut namespace = Namespace::new();
        let names: Vec<&str> = states.iter().map(|(name, _)| *name).collect();
        for (name, span) in states {
            if let Some(index) = self.parameters.index_of(name) {
                // At the variable where the file declares it (`[ode]
                // variables`), else at the parameter's key.
                let declared = self.source.slice(span.clone()).trim_matches(['"', '\'']) == *name;
                let (at, message) = if declared {
                    (
                        span.clone(),
                        format!("the name `{name}` is already a parameter"),
                    )
                } else {
                    (
                        self.parameters.key_span(index),
                        format!(
                            "the parameter `{name}` has the name of a state variable of this model"
                        ),
                    )
                };
                return Err(self.source.error(at, message).expected(format!(
                    "parameter names other than the state variables (`{}`)",
                    names.join("`, `")
                )));
            }
            namespace
                .push(name, Role::State)
                .map_err(|why| self.source.error(span.clone(), why))?;
        }
        self.parameters
            .extend(&mut namespace)
            .map_err(|(index, why)| self.source.error(self.parameters.key_span(index), why))?;
        Ok(namespace)
    }

    /// A number, or a formula of the parameters evaluated now.
    pub fn constant(&self, node: &Node<'_>) -> Result<f64> {
        let namespace = self.parameters.constants();
        let value = match node.value {
            toml::de::DeValue::String(_) => compile_formula(node, &namespace)?.eval(&[]),
            _ => node.number()?,
        };
        if value.is_finite() {
            Ok(value)
        } else {
            Err(node
                .error(format!("`{}` evaluates to {value}", node.path))
                .expected("a finite value"))
        }
    }
}

/// Compiles a formula given as a string (or a number) at `node`, placing
/// any problem at its column inside the string where the file shows it.
pub fn compile_formula(node: &Node<'_>, namespace: &Namespace) -> Result<Formula> {
    let text = match node.value {
        toml::de::DeValue::String(s) => s.as_ref(),
        toml::de::DeValue::Integer(_) | toml::de::DeValue::Float(_) => {
            return Ok(Formula::constant(node.number()?))
        }
        _ => {
            return Err(node
                .error(format!(
                    "wrong type for `{}`: found {}",
                    node.path,
                    reader::type_name(node.value)
                ))
                .expected("a formula (a string such as \"-k * x\") or a number"))
        }
    };
    Formula::compile(text, namespace).map_err(|problem| {
        let span = match node.string_content_start() {
            Some(start) => start + problem.span.start..start + problem.span.end,
            None => node.span.clone(),
        };
        let mut error = node
            .source
            .error(span, format!("in `{}`: {}", node.path, problem.message));
        error.expected = problem.expected;
        error.help = problem.help;
        error
    })
}

/// A scenario kind: its name (the value of `[scenario] kind`, also the name
/// of its section), the keys of its section, and its reader.
pub struct KindEntry {
    /// Name of the kind and of its section.
    pub name: &'static str,
    /// One line for `varmass --help` and the docs.
    pub summary: &'static str,
    /// Keys its section may hold.
    pub keys: &'static [&'static str],
    /// Reads the section into a simulation.
    pub read: fn(&Table<'_>, &Context<'_>) -> Result<Box<dyn Simulation>>,
}

/// Reads and checks a scenario from its text, its kind one of `kinds`
/// (the command line's table is [`crate::kinds::KINDS`]; this module does
/// not depend on the kinds).
pub fn read(source: &Source, kinds: &[KindEntry]) -> Result<Scenario> {
    read_document(source, &reader::parse(source)?, kinds)
}

/// [`read`] of a document already parsed: `source`'s, or one whose values
/// were changed in place, each keeping the span of the value it replaces
/// (a Monte Carlo sample), so that every message points into `source`.
pub fn read_document(
    source: &Source,
    root: &toml::Spanned<toml::de::DeTable<'_>>,
    kinds: &[KindEntry],
) -> Result<Scenario> {
    let mut allowed: Vec<&str> = SHARED_SECTIONS.to_vec();
    allowed.extend(kinds.iter().map(|k| k.name));
    let top = Table::root(source, root, &allowed)?;

    let scenario_node = top.get("scenario").ok_or_else(|| {
        source
            .error(0..0, "missing table [scenario]".to_string())
            .expected("[scenario] with `kind = \"ode\"` (and a `name`)")
    })?;
    let scenario_table = scenario_node.table(SCENARIO_KEYS)?;
    let kind_names: Vec<&str> = kinds.iter().map(|k| k.name).collect();
    let kind_node = scenario_table.required("kind", &quoted_list(&kind_names))?;
    let chosen = kind_node.choice(&kind_names)?;
    let kind = kinds
        .iter()
        .find(|k| k.name == chosen)
        .ok_or_else(|| kind_node.error("unknown kind"))?;
    let name = match scenario_table.get("name") {
        Some(n) => n.label()?.to_string(),
        None => source.path.file_stem().map_or_else(
            || "scenario".to_string(),
            |s| s.to_string_lossy().into_owned(),
        ),
    };
    let description = match scenario_table.get("description") {
        Some(n) => Some(n.string()?.to_string()),
        None => None,
    };
    for other in kinds.iter().filter(|k| k.name != kind.name) {
        if let Some(node) = top.get(other.name) {
            return Err(node
                .error(format!(
                    "the section [{}] belongs to the kind \"{}\", but this scenario's kind is \"{}\"",
                    other.name, other.name, kind.name
                ))
                .expected(format!("a [{}] section", kind.name)));
        }
    }

    let optional_table = |key: &str, keys: &[&str]| -> Result<Option<Table<'_>>> {
        top.get(key).map(|n| n.table(keys)).transpose()
    };
    let parameters = parameters::read(top.get("parameters").map(|n| n.open_table()).transpose()?)?;
    let context = Context {
        source,
        parameters: &parameters,
    };
    let section = top.get(kind.name).ok_or_else(|| {
        kind_node
            .error(format!(
                "the kind \"{}\" needs a [{}] section",
                kind.name, kind.name
            ))
            .expected(format!(
                "[{}] with {}",
                kind.name,
                backquoted_list(kind.keys)
            ))
    })?;
    let mut simulation = (kind.read)(&section.table(kind.keys)?, &context)?;
    // A kind derives its span from its keys (a chain's 2 v0 / g): one that
    // is not finite is bad input, which the kind should have placed at its
    // key; this places it at the section at least.
    let (t0, t_end) = simulation.span();
    if !(t0.is_finite() && t_end.is_finite()) {
        return Err(section
            .error(format!(
                "the run's time span, from {} s to {} s, is not finite",
                format_number(t0),
                format_number(t_end)
            ))
            .expected("a finite start and end time"));
    }

    // The namespace of every scenario formula: t, the model's state, the
    // integrals, then the model's quantities (as `Augmented` lays them out).
    let integrals_table = top.get("integrals").map(|n| n.open_table()).transpose()?;
    let integral_entries = integrals_table
        .as_ref()
        .map(|t| t.entries())
        .unwrap_or_default();
    let model_variables: Vec<String> = simulation
        .variables()
        .iter()
        .map(|q| q.name.clone())
        .collect();
    let mut states: Vec<(&str, Range<usize>)> = model_variables
        .iter()
        .map(|name| (name.as_str(), section.span.clone()))
        .collect();
    for (name, key_span, _) in &integral_entries {
        states.push((name, key_span.clone()));
    }
    let mut namespace = context.namespace(&states)?;
    let quantities = simulation.quantities();
    for q in quantities {
        // A scenario's own parameter or variable of the same name wins:
        // the quantity keeps its slot but formulas cannot name it.
        if namespace.contains(&q.name) {
            namespace.reserve_slot();
            continue;
        }
        namespace
            .push(&q.name, Role::Derived)
            .map_err(|why| section.error(why))?;
    }
    let mut integrals = Vec::new();
    for (name, key_span, node) in &integral_entries {
        integrals.push(events::read_integral(
            name,
            key_span.clone(),
            node,
            &namespace,
            &context,
        )?);
    }
    let model_events = simulation.event_names();
    let reserved: Vec<&str> = model_events.iter().map(String::as_str).collect();
    let takes_events = simulation.takes_events();
    let check = |action: &varmass::model::ModelAction| simulation.check_action(action);
    let switch = |table: &Table<'_>| simulation.stream_switch(table, &context);
    let action_context = events::ActionContext {
        check: &check,
        model_events: &reserved,
        switch: &switch,
    };
    let read = events::read_events(
        top.get("events"),
        &namespace,
        &reserved,
        takes_events.then_some(&action_context),
    )?;
    let events = if takes_events {
        let additions = crate::simulation::Additions {
            integrals,
            events: read,
        };
        simulation.augment(additions).map_err(|why| {
            let at = top
                .get("events")
                .or_else(|| top.get("integrals"))
                .map_or(section.span.clone(), |n| n.span.clone());
            source.error(at, format!("the scenario's events cannot be added: {why}"))
        })?;
        Vec::new()
    } else {
        if let Some(node) = top.get("integrals") {
            return Err(node
                .error(format!(
                    "[integrals] needs a model kind (particle, rocket, chain, drum, rigid_body), not {}",
                    kind.name
                ))
                .expected("an integral written as a state variable of the [ode] instead"));
        }
        read
    };
    // The quantities again: the scenario's additions leave them as they
    // were (the integrals are state variables).
    let quantities = simulation.quantities();
    let variable_names: Vec<&str> = simulation
        .variables()
        .iter()
        .map(|q| q.name.as_str())
        .collect();
    let diagnostics = events::read_diagnostics(
        top.get("diagnostics").map(|n| n.open_table()).transpose()?,
        &namespace,
        &variable_names,
    )?;
    let options = integrator::read(
        optional_table("integrator", integrator::KEYS)?,
        simulation.span(),
    )?;
    // The trajectory's columns, as the recorder lays them out.
    let columns = 1 + simulation.variables().len() + quantities.len() + diagnostics.list.len();
    let output = outputs::read(
        optional_table("output", outputs::KEYS)?,
        simulation.span(),
        columns,
    )?;
    if let Some(plot) = &output.plot {
        let known: Vec<&str> = variable_names
            .iter()
            .copied()
            .chain(quantities.iter().map(|q| q.name.as_str()))
            .chain(diagnostics.list.iter().map(|d| d.quantity.name.as_str()))
            .collect();
        for (name, span) in plot.iter().zip(&output.plot_nodes) {
            if !known.contains(&name.as_str()) {
                return Err(source
                    .error(
                        span.clone(),
                        format!("cannot plot `{name}`: no such variable or diagnostic"),
                    )
                    .expected(format!("one of {}", backquoted_list(&known)))
                    .maybe_help(did_you_mean(name, known.iter().copied())));
            }
        }
    }
    let scope = Scope::new(simulation.variables().len(), quantities.len());
    Ok(Scenario {
        name,
        description,
        simulation,
        parameters,
        events: UserEvents { events, scope },
        diagnostics,
        options,
        output,
    })
}
