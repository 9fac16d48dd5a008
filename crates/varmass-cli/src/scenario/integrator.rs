//! The `[integrator]` table: method, tolerances and step limits, read into
//! the library's [`Options`].
//!
//! ```toml
//! [integrator]
//! method = "dop853"     # "dop853" (default), "dopri5", "rk4" or "rodas" (implicit, for stiff problems)
//! stiff_method = "rodas" # where a model may turn stiff (a rocket under its canopy), the
//!                        # method it switches to when the explicit one finds it stiff:
//!                        # "rodas" (default), or the `method` itself to keep it throughout
//! rtol = 1e-9           # relative tolerance (adaptive methods), >= 2.2e-15 (10 ε)
//! atol = 1e-9           # absolute tolerance, in each variable's unit, > 0
//! step = 0.01           # fixed step, s (required for rk4; makes any method fixed-step), at most the span
//! max_step = 1.0        # largest step, s
//! initial_step = 1e-3   # first step, s (default: chosen automatically)
//! max_steps = 100000    # most steps in one phase
//! ```

use varmass::integrate::{Method, Options, OptionsError, StepControl};

use crate::number::format_number;

use crate::scenario::reader::{Result, Table};

/// Keys of `[integrator]`.
pub const KEYS: &[&str] = &[
    "method",
    "rtol",
    "atol",
    "step",
    "max_step",
    "initial_step",
    "max_steps",
    "stiff_method",
];

/// Method names, as written in the file.
pub const METHODS: &[&str] = &["dop853", "dopri5", "rk4", "rodas"];

/// The method named `name` (one of [`METHODS`]).
fn method_named(name: &str) -> Method {
    match name {
        "dopri5" => Method::Dopri5,
        "rk4" => Method::Rk4,
        "rodas" => Method::Rodas,
        _ => Method::Dop853,
    }
}

/// Default tolerances of a scenario (tighter than the library's 1e-6, since
/// users compare with closed forms).
pub const DEFAULT_TOLERANCE: f64 = 1e-9;

/// The key of `[integrator]` that sets the library's option `name` (as
/// [`OptionsError`] names it), if the file has one.
fn key_of(name: &str) -> Option<&'static str> {
    Some(match name {
        "rtol" => "rtol",
        "atol" => "atol",
        "step_s" => "step",
        "max_step_s" => "max_step",
        "initial_step_s" => "initial_step",
        "max_steps" => "max_steps",
        _ => return None,
    })
}

/// Reads `[integrator]` (absent means the defaults). `span` is the run's
/// (t0, t_end): a fixed step longer than it is refused.
///
/// The library's [`Options::validate`] is the one home of the settings'
/// rules (the tolerance floor rtol >= 10 ε, positive finite steps); its
/// refusal is reported at the key that set the value.
pub fn read(table: Option<Table<'_>>, span: (f64, f64)) -> Result<Options> {
    let mut options = Options::new(Method::Dop853, DEFAULT_TOLERANCE, DEFAULT_TOLERANCE);
    let Some(table) = table else {
        return Ok(options);
    };
    let method_node = table.get("method");
    if let Some(node) = &method_node {
        options.method = method_named(node.choice(METHODS)?);
    }
    if let Some(node) = table.get("stiff_method") {
        let stiff = method_named(node.choice(METHODS)?);
        if stiff == Method::Rk4 {
            let mut err = node.error("");
            err.message =
                "the method \"rk4\" has no error estimate: it cannot be a stiff method".into();
            return Err(err.expected("\"rodas\", or the `method` itself"));
        }
        options.stiff_method = Some(stiff);
    }
    if let Some(node) = table.get("rtol") {
        options.rtol = node.positive()?;
    }
    if let Some(node) = table.get("atol") {
        options.atol = node.positive()?;
    }
    match table.get("step") {
        Some(node) => {
            options.step_control = StepControl::Fixed {
                step_s: node.positive()?,
            }
        }
        None if options.method == Method::Rk4 => {
            let place = method_node.map_or_else(|| table.error(""), |n| n.error(""));
            let mut err = place;
            err.message = "the method \"rk4\" has no error estimate: it needs a fixed step".into();
            return Err(err.expected("`step = <seconds>` in [integrator]"));
        }
        None => {}
    }
    if let Some(node) = table.get("max_step") {
        options.max_step_s = node.positive()?;
    }
    if let Some(node) = table.get("initial_step") {
        options.initial_step_s = Some(node.positive()?);
    }
    if let Some(node) = table.get("max_steps") {
        options.max_steps = node.count()?;
    }
    if let Err(e) = options.validate() {
        let node = match e {
            OptionsError::NotPositive { name, .. } | OptionsError::OutOfRange { name, .. } => {
                key_of(name).and_then(|key| table.get(key))
            }
            _ => None,
        };
        return Err(match (node, e) {
            (
                Some(node),
                OptionsError::OutOfRange {
                    value, expected, ..
                },
            ) => node
                .error(format!(
                    "`{}` = {} is out of range",
                    node.path,
                    format_number(value)
                ))
                .expected(expected),
            (Some(node), OptionsError::NotPositive { value, .. }) => node
                .error(format!(
                    "`{}` must be positive and finite, got {}",
                    node.path,
                    format_number(value)
                ))
                .expected("a finite number > 0"),
            _ => table.error(format!("unusable integrator settings: {e}")),
        });
    }
    if let (StepControl::Fixed { step_s }, Some(node)) = (options.step_control, table.get("step")) {
        let length_s = (span.1 - span.0).abs();
        if step_s > length_s {
            return Err(node
                .error(format!(
                    "the fixed step {} s is longer than the run's span of {} s: one step would cross it without error control",
                    format_number(step_s),
                    format_number(length_s)
                ))
                .expected(format!(
                    "a step of at most {} s (a fixed step has no error estimate: choose it small against the problem's time scales)",
                    format_number(length_s)
                )));
        }
    }
    Ok(options)
}
