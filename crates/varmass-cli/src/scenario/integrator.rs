//! The `[integrator]` table: method, tolerances and step limits, read into
//! the library's [`Options`].
//!
//! ```toml
//! [integrator]
//! method = "dop853"     # "dop853" (default), "dopri5", "rk4" or "rodas" (implicit, for stiff problems)
//! stiff_method = "rodas" # where a model may turn stiff (a rocket under its canopy), the
//!                        # method it switches to when the explicit one finds it stiff:
//!                        # "rodas" (default), or the `method` itself to keep it throughout
//! rtol = 1e-9           # relative tolerance (adaptive methods), > 0
//! atol = 1e-9           # absolute tolerance, in each variable's unit, > 0
//! step = 0.01           # fixed step, s (required for rk4; makes any method fixed-step)
//! max_step = 1.0        # largest step, s
//! initial_step = 1e-3   # first step, s (default: chosen automatically)
//! max_steps = 100000    # most steps in one phase
//! ```

use varmass::integrate::{Method, Options, StepControl};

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

/// Reads `[integrator]` (absent means the defaults).
pub fn read(table: Option<Table<'_>>) -> Result<Options> {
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
        return Err(table.error(format!("unusable integrator settings: {e}")));
    }
    Ok(options)
}
