//! Formulas: strings such as `"k * (1 - t / t_burn)"` that a scenario gives
//! wherever the library takes a closure (a right-hand side, an event
//! condition, a diagnostic, and later rate laws and forces).
//!
//! A formula is checked by [`lint`] (every problem placed in its text), then
//! parsed once by `exmex` into a flat expression (each thread keeps the
//! expressions it parsed, by text, for a scenario read again). Its names are resolved at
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
//! constants PI, TAU, E (and e); the conditional `if(condition, a, b)`
//! ([`conditional`]), which evaluates only its taken branch.

pub mod conditional;
pub mod lint;

use std::cell::RefCell;
use std::collections::HashMap;
use std::sync::Arc;

use conditional::Conditional;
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

/// Longest formula, in bytes. `exmex`'s parse moves its node lists once per
/// operator it folds, so its time grows with the square of the formula's
/// length (a sum of 16 000 terms took 1.3 s to check, 100 000 terms ten
/// minutes); our own tokenizer and lint are linear. Capped here, the parse
/// of the worst formula measured (`x+0+0…`, 8 kB) takes about 0.1 s, so
/// reading a file is linear in its length. A longer expression is better
/// split (its constant parts into `[parameters]`), which the message says.
pub const MAX_FORMULA_BYTES: usize = 8192;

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
    /// A diagnostic (`[diagnostics]`, or a kind's own), which other
    /// diagnostics may use.
    Diagnostic,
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
            (Role::Diagnostic, "diagnostics"),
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
        Role::Diagnostic => "a diagnostic",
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
    if lint::KEYWORDS.contains(&name) {
        return Err(format!("`{name}` is a word of formulas' conditions"));
    }
    Ok(())
}

/// A parsed formula, ready to evaluate.
#[derive(Debug, Clone)]
pub struct Formula {
    text: String,
    /// The flat expression (shared: `exmex` keeps its nodes inline, some
    /// 20 kB, and [`parse`] hands out the same one for the same text);
    /// `None` when the formula is a constant or a single name (then
    /// `inputs` holds that name, if any).
    expression: Option<Arc<Expression>>,
    /// The value, when the formula reads no slot.
    constant: f64,
    /// For each variable of the expression (in `exmex`'s order), where its
    /// value comes from.
    inputs: Vec<Input>,
    /// The formula's `if(...)` calls (not those nested in them), whose
    /// values `inputs` read.
    conditionals: Vec<Conditional>,
    /// The slots the formula reads (its conditionals' included), each once.
    slots: Vec<usize>,
}

/// Where one variable of a formula's flat expression gets its value.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Input {
    /// A slot of the values slice.
    Slot(usize),
    /// A parameter, folded in.
    Constant(f64),
    /// One of the formula's conditionals, evaluated first.
    Conditional(usize),
}

impl From<Binding> for Input {
    fn from(binding: Binding) -> Self {
        match binding {
            Binding::Slot(slot) => Self::Slot(slot),
            Binding::Constant(value) => Self::Constant(value),
        }
    }
}

/// The name standing for `if(...)` call `index` in the enclosing formula's
/// text, `length` bytes long (the call's length, so that the other
/// problems of the text keep their columns); `None` when it would clash
/// with a name of `namespace` or a word of `text`.
fn placeholder(index: usize, length: usize, text: &str, namespace: &Namespace) -> Option<String> {
    ["_if", "_If", "_iF", "_IF"].iter().find_map(|prefix| {
        let mut name = format!("{prefix}{index}");
        if name.len() > length {
            return None;
        }
        name.push_str(&"_".repeat(length - name.len()));
        (!namespace.contains(&name) && !text.contains(&name)).then_some(name)
    })
}

/// Most parsed expressions [`parse`] keeps per thread.
const PARSED_KEPT: usize = 256;

thread_local! {
    /// The expressions this thread has parsed, by text: a scenario read
    /// again (a Monte Carlo sample) parses the same formulas, whose
    /// parameters are bound after the parse, so it reuses them.
    static PARSED: RefCell<HashMap<String, Arc<Expression>>> = RefCell::new(HashMap::new());
}

/// Parses `text` with `exmex` (or takes this thread's earlier parse of the
/// same text), straight onto the heap: out of line, so that the large
/// expression never sits in the frame of the (recursive)
/// [`Formula::compile_nested`].
#[inline(never)]
fn parse(text: &str) -> Result<Arc<Expression>, exmex::ExError> {
    if let Some(found) = PARSED.with(|parsed| parsed.borrow().get(text).cloned()) {
        return Ok(found);
    }
    let expression = Arc::new(Expression::parse(text)?);
    PARSED.with(|parsed| {
        let mut parsed = parsed.borrow_mut();
        if parsed.len() < PARSED_KEPT {
            parsed.insert(text.to_string(), Arc::clone(&expression));
        }
    });
    Ok(expression)
}

impl Formula {
    /// Checks and parses `text` against `namespace`.
    pub fn compile(text: &str, namespace: &Namespace) -> Result<Self, Problem> {
        Self::compile_nested(text, namespace, 0)
    }

    /// [`compile`](Self::compile) for a part of a formula nested `depth`
    /// levels deep in conditionals.
    pub(crate) fn compile_nested(
        text: &str,
        namespace: &Namespace,
        depth: usize,
    ) -> Result<Self, Problem> {
        if text.len() > MAX_FORMULA_BYTES {
            return Err(Problem {
                span: 0..text.len(),
                message: format!(
                    "the formula is {} bytes long; at most {MAX_FORMULA_BYTES} are allowed",
                    text.len()
                ),
                expected: Some(format!("a formula of at most {MAX_FORMULA_BYTES} bytes")),
                help: Some(
                    "split it: its constant parts can be `[parameters]` (a parameter may be a formula of others)"
                        .into(),
                ),
            });
        }
        if depth > conditional::MAX_DEPTH {
            return Err(Problem {
                span: 0..text.len(),
                message: format!("`if` nested more than {} deep", conditional::MAX_DEPTH),
                expected: Some("a flatter formula".into()),
                help: None,
            });
        }
        let tokens = lint::tokenize(text)?;
        let calls = conditional::find_calls(&tokens, text)?;
        if calls.len() > MAX_NAMES_PER_FORMULA {
            return Err(Problem {
                span: 0..text.len(),
                message: format!(
                    "the formula has {} conditionals side by side; at most {MAX_NAMES_PER_FORMULA} are allowed",
                    calls.len()
                ),
                expected: Some("a shorter formula".into()),
                help: None,
            });
        }
        // Each call becomes a placeholder name of its own length.
        let mut rewritten = text.to_string();
        let mut placeholders = Vec::with_capacity(calls.len());
        let mut conditionals = Vec::with_capacity(calls.len());
        for (index, call) in calls.iter().enumerate() {
            conditionals.push(Conditional::compile(text, &tokens, call, namespace, depth)?);
            let name =
                placeholder(index, call.span.len(), text, namespace).ok_or_else(|| Problem {
                    span: call.span.clone(),
                    message: "this `if` cannot be told apart from the scenario's names `_if…`"
                        .into(),
                    expected: Some("names that do not start with `_if`".into()),
                    help: None,
                })?;
            rewritten.replace_range(call.span.clone(), &name);
            placeholders.push(name);
        }
        let placeholder_of = |name: &str| placeholders.iter().position(|p| p == name);
        let suggest = |word: &str| {
            crate::error::did_you_mean(
                word,
                namespace
                    .names()
                    .chain(lint::UNARY_FUNCTIONS.iter().copied())
                    .chain(lint::BINARY_FUNCTIONS.iter().copied())
                    .chain(std::iter::once("if")),
            )
        };
        let names = lint::check(
            &rewritten,
            &|n| namespace.contains(n) || placeholder_of(n).is_some(),
            &suggest,
            &|| namespace.describe(),
        )
        .map_err(|mut problem| {
            // A message may quote a placeholder: show the call instead.
            for (name, call) in placeholders.iter().zip(&calls) {
                problem.message = problem.message.replace(name, &text[call.span.clone()]);
            }
            problem
        })?;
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
        let input_of = |name: &str| -> Result<Input, Problem> {
            if let Some(index) = placeholder_of(name) {
                return Ok(Input::Conditional(index));
            }
            namespace
                .binding(name)
                .map(Input::from)
                .ok_or_else(|| Problem {
                    span: 0..text.len(),
                    message: format!("unknown name `{name}` in the formula"),
                    expected: Some(namespace.describe()),
                    help: None,
                })
        };
        // A formula that is one name needs no flat expression.
        let single = match tokens.as_slice() {
            [only] if only.kind == lint::Kind::Name && names.len() == 1 => Some(&names[0]),
            _ if calls.len() == 1
                && calls[0].span == (tokens[0].span.start..tokens[tokens.len() - 1].span.end) =>
            {
                Some(&placeholders[0])
            }
            _ => None,
        };
        let (expression, inputs) = match single {
            Some(name) => (None, vec![input_of(name)?]),
            None => {
                let expression = parse(&rewritten).map_err(|e| Problem {
                    span: 0..text.len(),
                    message: format!("cannot parse the formula: {}", e.msg()),
                    expected: None,
                    help: None,
                })?;
                let inputs = expression
                    .var_names()
                    .iter()
                    .map(|name| input_of(name))
                    .collect::<Result<Vec<_>, _>>()?;
                (Some(expression), inputs)
            }
        };
        let mut slots: Vec<usize> = inputs
            .iter()
            .filter_map(|input| match input {
                Input::Slot(s) => Some(*s),
                _ => None,
            })
            .collect();
        for conditional in &conditionals {
            conditional.collect_slots(&mut slots);
        }
        let mut seen = Vec::with_capacity(slots.len());
        slots.retain(|s| {
            let first = !seen.contains(s);
            seen.push(*s);
            first
        });
        let mut formula = Self {
            text: text.to_string(),
            expression,
            constant: f64::NAN,
            inputs,
            conditionals,
            slots,
        };
        if formula.slots.is_empty() {
            // Only numbers and constants: evaluate once (a conditional
            // evaluates its taken branch only).
            formula.constant = formula.eval(&[]);
            formula.expression = None;
            formula.inputs.clear();
            formula.conditionals.clear();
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
            conditionals: Vec::new(),
            slots: Vec::new(),
        }
    }

    /// The text as written.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// True when the formula uses no names.
    pub fn is_constant(&self) -> bool {
        self.expression.is_none() && self.inputs.is_empty()
    }

    /// The slots the formula reads (its names that are not constants,
    /// those of both branches of its conditionals included).
    pub fn slots(&self) -> &[usize] {
        &self.slots
    }

    /// The value, given every slot's value (`values[slot]`). A slot missing
    /// from `values` reads as NaN, so does an evaluation error; the
    /// integrator then reports a non-finite derivative with its time and
    /// state. Of a conditional only the taken branch is evaluated.
    #[inline]
    pub fn eval(&self, values: &[f64]) -> f64 {
        let Some(expression) = &self.expression else {
            return match self.inputs.first() {
                None => self.constant,
                Some(&input) => self.input(input, values),
            };
        };
        let mut gathered = [0.0; MAX_NAMES_PER_FORMULA];
        for (target, &input) in gathered.iter_mut().zip(&self.inputs) {
            *target = self.input(input, values);
        }
        expression
            .eval(&gathered[..self.inputs.len()])
            .unwrap_or(f64::NAN)
    }

    /// The value of one input.
    #[inline(always)]
    fn input(&self, input: Input, values: &[f64]) -> f64 {
        match input {
            Input::Slot(slot) => values.get(slot).copied().unwrap_or(f64::NAN),
            Input::Constant(value) => value,
            Input::Conditional(index) => self.conditionals[index].eval(values),
        }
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
    fn formulas_evaluate_by_slot_whatever_exmex_orders() {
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
    fn formula_problems_are_placed_and_suggested() {
        let ns = namespace();
        let p = Formula::compile("-kk*x", &ns).unwrap_err();
        assert_eq!(p.span, 1..3);
        assert_eq!(p.help.as_deref(), Some("did you mean `k`?"));
        assert!(p.expected.unwrap().contains("`x`, `v`"));
    }

    #[test]
    fn names_are_checked() {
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

    fn eval(text: &str, values: &[f64]) -> f64 {
        Formula::compile(text, &namespace())
            .unwrap_or_else(|p| panic!("{text}: {p:?}"))
            .eval(values)
    }

    fn problem(text: &str) -> Problem {
        Formula::compile(text, &namespace()).unwrap_err()
    }

    #[test]
    fn if_takes_the_branch_its_condition_chooses() {
        // t, x, v
        assert_eq!(eval("if(x > 0, 1/x, 0)", &[0.0, 4.0, 0.0]), 0.25);
        assert_eq!(eval("if(x > 0, 1/x, 0)", &[0.0, 0.0, 0.0]), 0.0);
        assert_eq!(eval("if(x > 0, 0, ln(x))", &[0.0, 1.0, 0.0]), 0.0);
        assert_eq!(eval("if(x > 0, sqrt(x), sqrt(-x))", &[0.0, -9.0, 0.0]), 3.0);
        for (op, want) in [
            ("<", [1.0, 0.0, 0.0]),
            ("<=", [1.0, 1.0, 0.0]),
            (">", [0.0, 0.0, 1.0]),
            (">=", [0.0, 1.0, 1.0]),
            ("==", [0.0, 1.0, 0.0]),
            ("!=", [1.0, 0.0, 1.0]),
        ] {
            for (x, want) in [1.0, 2.0, 3.0].into_iter().zip(want) {
                let f = format!("if(x {op} 2, 1, 0)");
                assert_eq!(eval(&f, &[0.0, x, 0.0]), want, "{f} at x = {x}");
            }
        }
        // In an expression, with the other slots: 2*v + (x < 1 ? t : k*t).
        let f = "2*v + if(x < 1, t, k*t) - 1";
        assert_eq!(eval(f, &[3.0, 0.5, 1.0]), 2.0 + 3.0 - 1.0);
        assert_eq!(eval(f, &[3.0, 1.5, 1.0]), 2.0 + 12.0 - 1.0);
        // Side by side, and inside functions.
        let f = "if(x < 0, -1, 1) * if(v < 0, 10, 20) + sin(if(t > 0, 0, PI/2))";
        assert_eq!(eval(f, &[1.0, -1.0, 1.0]), -20.0);
        assert_eq!(eval(f, &[0.0, 1.0, -1.0]), 11.0);
    }

    #[test]
    fn if_nests_and_combines_conditions() {
        let f = "if(v > 0, if(t < 3, 1, 2), 0)";
        assert_eq!(eval(f, &[1.0, 0.0, 1.0]), 1.0);
        assert_eq!(eval(f, &[4.0, 0.0, 1.0]), 2.0);
        assert_eq!(eval(f, &[1.0, 0.0, -1.0]), 0.0);
        // Nested in the condition itself.
        assert_eq!(
            eval("if(if(x > 0, x, -x) > 1, 5, 6)", &[0.0, -2.0, 0.0]),
            5.0
        );
        let band = "if(x > 0 and x < 1 or v == 7, 1, 0)";
        assert_eq!(eval(band, &[0.0, 0.5, 0.0]), 1.0);
        assert_eq!(eval(band, &[0.0, 1.5, 0.0]), 0.0);
        assert_eq!(eval(band, &[0.0, 1.5, 7.0]), 1.0);
        let grouped = "if(not (x > 0 or v > 0) and (t + 1) * 2 > 1, 1, 0)";
        assert_eq!(eval(grouped, &[0.0, -1.0, -1.0]), 1.0);
        assert_eq!(eval(grouped, &[0.0, 1.0, -1.0]), 0.0);
        assert_eq!(eval(grouped, &[-1.0, -1.0, -1.0]), 0.0);
        assert_eq!(eval("if(((x < 1)), 1, 0)", &[0.0, 0.0, 0.0]), 1.0);
        // `and` short-circuits: the right side is not evaluated.
        assert_eq!(eval("if(x > 0 and 1/x > 2, 1, 0)", &[0.0, 0.0, 0.0]), 0.0);
    }

    #[test]
    fn if_of_constants_folds_and_nan_conditions_propagate() {
        let f = Formula::compile("if(k > 3, 2*k, 1/0)", &namespace()).unwrap();
        assert!(f.is_constant());
        assert_eq!(f.eval(&[]), 8.0);
        // A NaN compared is not a silent `else`.
        assert!(eval("if(x > 0, 1, 2)", &[0.0, f64::NAN, 0.0]).is_nan());
        assert!(eval("if(sqrt(x) > 0, 1, 2)", &[0.0, -1.0, 0.0]).is_nan());
        // Slots of both branches and the condition are listed.
        let f = Formula::compile("if(t > 1, x, 2) + 1", &namespace()).unwrap();
        let mut slots = f.slots().to_vec();
        slots.sort_unstable();
        assert_eq!(slots, [0, 1]);
        let single = Formula::compile("v", &namespace()).unwrap();
        assert_eq!(single.eval(&[0.0, 1.0, 5.0]), 5.0);
        assert!(!single.is_constant());
    }

    #[test]
    fn if_problems_are_placed() {
        // A condition without a comparison.
        let p = problem("1 + if(x, 1, 2)");
        assert_eq!(p.span, 7..8);
        assert!(p.message.contains("needs a comparison"), "{}", p.message);
        // Two arguments, four arguments.
        let p = problem("x + if(x > 0, 1)");
        assert_eq!(p.span, 4..16);
        assert!(p.message.contains("has two"), "{}", p.message);
        assert!(problem("if(x > 0, 1, 2, 3)").message.contains("has 4"));
        // An empty argument.
        assert_eq!(problem("if(x > 0, , 2)").span, 10..11);
        // A comparison outside `if`, in a branch, or chained.
        assert_eq!(problem("x < 2").span, 2..3);
        assert_eq!(problem("if(x > 0, v < 1, 2)").span, 12..13);
        assert_eq!(problem("if(0 < x < 1, 1, 2)").span, 9..10);
        // A comparison lacking a side.
        assert_eq!(problem("if(x > , 1, 2)").span, 5..6);
        // Without parentheses; never closed.
        assert_eq!(problem("2 * if").span, 4..6);
        assert_eq!(problem("2 * if(x > 1, 2, 3").span, 6..7);
        // An unknown name deep inside, at its column.
        let p = problem("if(v > 0, if(t < 3, kk, 2), 0)");
        assert_eq!(p.span, 20..22);
        assert_eq!(p.help.as_deref(), Some("did you mean `k`?"));
        // A problem of the enclosing text keeps its column.
        assert_eq!(problem("if(x > 0, 1, 2) xx").span, 16..18);
        let p = problem("if(x > 0, 1, 2) x");
        assert!(p.message.contains("`if(x > 0, 1, 2)`"), "{}", p.message);
        assert_eq!(problem("if(x and v, 1, 2)").span, 3..4);
        assert_eq!(problem("if(x > 1 and, 1, 2)").span, 9..12);
        assert_eq!(problem("if(not, 1, 2)").span, 3..6);
        // Names of conditions are not names of values.
        let mut ns = namespace();
        assert!(ns.push("if", Role::Parameter).is_err());
        assert!(ns.push("and", Role::Parameter).is_err());
    }

    #[test]
    fn deep_nesting_is_refused_not_overflowed() {
        let mut text = String::from("x");
        for _ in 0..conditional::MAX_DEPTH {
            text = format!("if(x > 0, {text}, 0)");
        }
        assert_eq!(eval(&text, &[0.0, 2.0, 0.0]), 2.0);
        assert_eq!(eval(&text, &[0.0, -2.0, 0.0]), 0.0);
        let mut text = String::from("x");
        for _ in 0..40 {
            text = format!("if(x > 0, {text}, 0)");
        }
        let p = problem(&text);
        assert!(p.message.contains("nested more than"), "{}", p.message);
        let mut text = String::from("x > 0");
        for _ in 0..40 {
            text = format!("({text})");
        }
        let p = problem(&format!("if({text}, 1, 0)"));
        assert!(p.message.contains("nested more than"), "{}", p.message);
    }
}
