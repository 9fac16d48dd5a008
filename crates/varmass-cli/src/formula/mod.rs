//! Formulas: strings such as `"k * (1 - t / t_burn)"` that a scenario gives
//! wherever the library takes a closure (a right-hand side, an event
//! condition, a diagnostic, and later rate laws and forces).
//!
//! A formula is checked by [`lint`] (every problem placed in its text), then
//! parsed once by `exmex` into a flat expression. Its names are resolved at
//! parse time against a [`Namespace`]: `t`, the state variables by name and
//! whatever else a model offers have slots in one values slice; the
//! scenario's parameters are constants, folded in at parse time (so a model
//! can evaluate a formula from its own state alone). Evaluation gathers the
//! formula's inputs into a buffer on the stack and evaluates the flat
//! expression: nothing is allocated, as long as the formula has at most 32
//! numbers and names (`exmex` keeps up to 32 operands on the stack).
//!
//! Functions: exp, ln (and log, log2, log10), sqrt, cbrt, abs, signum, sin,
//! cos, tan and their inverses and hyperbolic forms, floor, ceil, round,
//! trunc, fract, and min(a, b), max(a, b), atan2(y, x); powers with `^`;
//! constants PI, TAU, E (and e).

pub mod lint;

use exmex::prelude::*;
use exmex::{literal_matcher_from_pattern, FloatOpsFactory, MatchLiteral};

pub use lint::Problem;

literal_matcher_from_pattern!(DecimalLiteral, r"^(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?");

/// `exmex`'s flat expression over `f64` with its float operators, and number
/// literals that include scientific notation (`2e-3`), which `exmex`'s
/// default literal matcher does not read.
type Expression = FlatEx<f64, FloatOpsFactory<f64>, DecimalLiteral>;

/// Most distinct names one formula may use.
pub const MAX_NAMES_PER_FORMULA: usize = 32;

/// What a name in a [`Namespace`] stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// The time `t`, s.
    Time,
    /// A state variable.
    State,
    /// A named constant of the scenario.
    Parameter,
    /// A quantity a model computes from the state.
    Derived,
}

/// The names formulas may use. A name is either bound to a constant (a
/// parameter's value, folded in when a formula is compiled) or has a slot
/// in the values slice that [`Formula::eval`] takes.
#[derive(Debug, Clone)]
pub struct Namespace {
    entries: Vec<Entry>,
    slots: usize,
}

#[derive(Debug, Clone)]
struct Entry {
    name: String,
    role: Role,
    binding: Binding,
}

/// What a name stands for when a formula is compiled.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Binding {
    Slot(usize),
    Constant(f64),
}

impl Default for Namespace {
    fn default() -> Self {
        Self::new()
    }
}

impl Namespace {
    /// A namespace holding only `t`, in slot 0.
    pub fn new() -> Self {
        let mut namespace = Self::without_time();
        namespace.entries.push(Entry {
            name: "t".to_string(),
            role: Role::Time,
            binding: Binding::Slot(0),
        });
        namespace.slots = 1;
        namespace
    }

    /// An empty namespace (no `t`), for formulas of constants.
    pub fn without_time() -> Self {
        Self {
            entries: Vec::new(),
            slots: 0,
        }
    }

    fn check_free(&self, name: &str) -> Result<(), String> {
        check_name(name)?;
        match self.entries.iter().find(|e| e.name == name) {
            Some(existing) => Err(format!(
                "the name `{name}` is already used (as {})",
                role_name(existing.role)
            )),
            None => Ok(()),
        }
    }

    /// Adds `name` with the next slot, returning it; `Err` says why the name
    /// cannot be used (reserved, malformed, or taken).
    pub fn push(&mut self, name: &str, role: Role) -> Result<usize, String> {
        self.check_free(name)?;
        let slot = self.slots;
        self.entries.push(Entry {
            name: name.to_string(),
            role,
            binding: Binding::Slot(slot),
        });
        self.slots += 1;
        Ok(slot)
    }

    /// Takes the next slot without a name (a model quantity whose name a
    /// parameter or variable of the scenario already has: formulas cannot
    /// name it, but the values keep their layout).
    pub fn reserve_slot(&mut self) -> usize {
        let slot = self.slots;
        self.slots += 1;
        slot
    }

    /// Adds `name` bound to `value` (a parameter): formulas fold it in.
    pub fn push_constant(&mut self, name: &str, value: f64) -> Result<(), String> {
        self.check_free(name)?;
        self.entries.push(Entry {
            name: name.to_string(),
            role: Role::Parameter,
            binding: Binding::Constant(value),
        });
        Ok(())
    }

    /// The slot of `name`, if it has one.
    pub fn slot(&self, name: &str) -> Option<usize> {
        match self.entries.iter().find(|e| e.name == name)?.binding {
            Binding::Slot(slot) => Some(slot),
            Binding::Constant(_) => None,
        }
    }

    /// Whether `name` is known.
    pub fn contains(&self, name: &str) -> bool {
        self.entries.iter().any(|e| e.name == name)
    }

    fn binding(&self, name: &str) -> Option<Binding> {
        self.entries
            .iter()
            .find(|e| e.name == name)
            .map(|e| e.binding)
    }

    /// Length of the values slice: the number of slots.
    pub fn len(&self) -> usize {
        self.slots
    }

    /// True when no name has a slot.
    pub fn is_empty(&self) -> bool {
        self.slots == 0
    }

    /// Every name, in the order added.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.entries.iter().map(|e| e.name.as_str())
    }

    /// The names with a role.
    pub fn names_with_role(&self, role: Role) -> Vec<&str> {
        self.entries
            .iter()
            .filter(|e| e.role == role)
            .map(|e| e.name.as_str())
            .collect()
    }

    /// "a number, a function, or one of: `t`; state variables `x`, `v`;
    /// parameters `k`" — for messages.
    pub fn describe(&self) -> String {
        let mut parts = Vec::new();
        if self.contains("t") {
            parts.push("`t`".to_string());
        }
        for (role, label) in [
            (Role::State, "state variables"),
            (Role::Parameter, "parameters"),
            (Role::Derived, "derived quantities"),
        ] {
            let names = self.names_with_role(role);
            if !names.is_empty() {
                let list: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
                parts.push(format!("{label} {}", list.join(", ")));
            }
        }
        if parts.is_empty() {
            return "a number or a function of numbers".to_string();
        }
        format!("a number, a function, or one of: {}", parts.join("; "))
    }
}

fn role_name(role: Role) -> &'static str {
    match role {
        Role::Time => "the time",
        Role::State => "a state variable",
        Role::Parameter => "a parameter",
        Role::Derived => "a derived quantity",
    }
}

/// Checks that `name` can name a variable or parameter: an identifier that
/// is not a function or constant name.
pub fn check_name(name: &str) -> Result<(), String> {
    let mut chars = name.chars();
    let starts_well = chars.next().is_some_and(|c| c.is_alphabetic() || c == '_');
    if !starts_well || !chars.all(|c| c.is_alphanumeric() || c == '_') {
        return Err(format!(
            "`{}` cannot be a name: use letters, digits and `_`, starting with a letter or `_`",
            crate::error::shown(name)
        ));
    }
    if lint::UNARY_FUNCTIONS.contains(&name) || lint::BINARY_FUNCTIONS.contains(&name) {
        return Err(format!("`{name}` is the name of a function"));
    }
    if lint::CONSTANTS.contains(&name) {
        return Err(format!("`{name}` is the name of a constant"));
    }
    Ok(())
}

/// A parsed formula, ready to evaluate.
#[derive(Debug, Clone)]
pub struct Formula {
    text: String,
    expression: Option<Expression>,
    /// The value, when the formula uses no names.
    constant: f64,
    /// For each variable of the expression (in `exmex`'s order), where its
    /// value comes from.
    inputs: Vec<Binding>,
    /// The slots the formula reads, each once.
    slots: Vec<usize>,
}

impl Formula {
    /// Checks and parses `text` against `namespace`.
    pub fn compile(text: &str, namespace: &Namespace) -> Result<Self, Problem> {
        let suggest = |word: &str| {
            crate::error::did_you_mean(
                word,
                namespace
                    .names()
                    .chain(lint::UNARY_FUNCTIONS.iter().copied())
                    .chain(lint::BINARY_FUNCTIONS.iter().copied()),
            )
        };
        let names = lint::check(
            text,
            &|n| namespace.contains(n),
            &suggest,
            &namespace.describe(),
        )?;
        if names.len() > MAX_NAMES_PER_FORMULA {
            // Each name takes a place in the stack buffer of `eval`.
            return Err(Problem {
                span: 0..text.len(),
                message: format!(
                    "the formula uses {} names; at most {MAX_NAMES_PER_FORMULA} are allowed",
                    names.len()
                ),
                expected: Some("a shorter formula, or parameters that combine constants".into()),
                help: None,
            });
        }
        let expression = Expression::parse(text).map_err(|e| Problem {
            span: 0..text.len(),
            message: format!("cannot parse the formula: {}", e.msg()),
            expected: None,
            help: None,
        })?;
        let mut inputs = Vec::with_capacity(expression.var_names().len());
        for name in expression.var_names() {
            let binding = namespace.binding(name).ok_or_else(|| Problem {
                span: 0..text.len(),
                message: format!("unknown name `{name}` in the formula"),
                expected: Some(namespace.describe()),
                help: None,
            })?;
            inputs.push(binding);
        }
        let slots: Vec<usize> = inputs
            .iter()
            .filter_map(|b| match b {
                Binding::Slot(s) => Some(*s),
                Binding::Constant(_) => None,
            })
            .collect();
        let mut formula = Self {
            text: text.to_string(),
            expression: Some(expression),
            constant: f64::NAN,
            inputs,
            slots,
        };
        if formula.slots.is_empty() {
            // Only numbers and constants: evaluate once.
            formula.constant = formula.eval(&[]);
            formula.expression = None;
            formula.inputs.clear();
        }
        Ok(formula)
    }

    /// A formula that is the number `value`.
    pub fn constant(value: f64) -> Self {
        Self {
            text: format!("{value}"),
            expression: None,
            constant: value,
            inputs: Vec::new(),
            slots: Vec::new(),
        }
    }

    /// The text as written.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// True when the formula uses no names.
    pub fn is_constant(&self) -> bool {
        self.expression.is_none()
    }

    /// The slots the formula reads (its names that are not constants).
    pub fn slots(&self) -> &[usize] {
        &self.slots
    }

    /// The value, given every slot's value (`values[slot]`). A slot missing
    /// from `values` reads as NaN, so does an evaluation error; the
    /// integrator then reports a non-finite derivative with its time and
    /// state.
    #[inline]
    pub fn eval(&self, values: &[f64]) -> f64 {
        let Some(expression) = &self.expression else {
            return self.constant;
        };
        let mut gathered = [0.0; MAX_NAMES_PER_FORMULA];
        for (target, input) in gathered.iter_mut().zip(&self.inputs) {
            *target = match *input {
                Binding::Slot(slot) => values.get(slot).copied().unwrap_or(f64::NAN),
                Binding::Constant(value) => value,
            };
        }
        expression
            .eval(&gathered[..self.inputs.len()])
            .unwrap_or(f64::NAN)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn namespace() -> Namespace {
        let mut ns = Namespace::new();
        ns.push("x", Role::State).unwrap();
        ns.push("v", Role::State).unwrap();
        ns.push_constant("k", 4.0).unwrap();
        ns
    }

    #[test]
    fn issue_4_formulas_evaluate_by_slot_whatever_exmex_orders() {
        let ns = namespace();
        let values = [0.5, 2.0, -3.0]; // t, x, v (k = 4 is folded in)
        let f = Formula::compile("-k*x + v*t", &ns).unwrap();
        let want = -4.0 * 2.0 + -3.0 * 0.5;
        assert!((f.eval(&values) - want).abs() <= 1e-15 * want.abs());
        let g = Formula::compile(
            "min(x, v) * 2e-3 + max(k, 1)^2 + exp(0) + sqrt(k) * ln(E)",
            &ns,
        )
        .unwrap();
        let want = -3.0 * 2e-3 + 16.0 + 1.0 + 2.0;
        assert!((g.eval(&values) - want).abs() <= 1e-14 * want.abs());
        let mut slots = f.slots().to_vec();
        slots.sort_unstable();
        assert_eq!(slots, [0, 1, 2]);
        let c = Formula::compile("2*PI*k", &ns).unwrap();
        assert!(c.is_constant());
        assert_eq!(c.eval(&[]), 8.0 * std::f64::consts::PI);
    }

    #[test]
    fn issue_4_formula_problems_are_placed_and_suggested() {
        let ns = namespace();
        let p = Formula::compile("-kk*x", &ns).unwrap_err();
        assert_eq!(p.span, 1..3);
        assert_eq!(p.help.as_deref(), Some("did you mean `k`?"));
        assert!(p.expected.unwrap().contains("`x`, `v`"));
    }

    #[test]
    fn issue_4_names_are_checked() {
        let mut ns = namespace();
        assert!(ns
            .push("x", Role::Parameter)
            .unwrap_err()
            .contains("already used"));
        assert!(ns.push("sin", Role::Parameter).is_err());
        assert!(ns.push("e", Role::Parameter).is_err());
        assert!(ns.push("2a", Role::Parameter).is_err());
        assert!(ns.push("a b", Role::Parameter).is_err());
        assert_eq!(ns.push("m_dry", Role::Derived).unwrap(), 3);
    }
}
