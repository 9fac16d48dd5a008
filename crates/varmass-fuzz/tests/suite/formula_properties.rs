//! Property tests of the formula parser and evaluator
//! (`varmass_cli::formula`): random expression trees of numbers, `t`, `x`,
//! the operators `+ - * / ^`, unary minus and functions, written out fully
//! parenthesized, compiled and evaluated, agree with the tree evaluated
//! directly in Rust (relative 1e-12, or both NaN, or the same infinity);
//! any string, and any string of the characters formulas are made of,
//! compiles or is refused without a panic, a refusal's place being inside
//! the text.

use proptest::prelude::*;
use varmass_cli::formula::{Formula, Namespace, Role};

#[derive(Debug, Clone)]
enum Tree {
    Number(f64),
    Time,
    X,
    Negate(Box<Tree>),
    Binary(char, Box<Tree>, Box<Tree>),
    Call(&'static str, Box<Tree>),
}

const FUNCTIONS: &[&str] = &["sin", "cos", "exp", "sqrt", "abs", "tanh", "atan", "ln"];

impl Tree {
    fn text(&self) -> String {
        match self {
            Self::Number(x) => format!("{x:?}"),
            Self::Time => "t".into(),
            Self::X => "x".into(),
            Self::Negate(a) => format!("-({})", a.text()),
            Self::Binary(op, a, b) => format!("({}) {op} ({})", a.text(), b.text()),
            Self::Call(name, a) => format!("{name}({})", a.text()),
        }
    }

    fn value(&self, t: f64, x: f64) -> f64 {
        match self {
            Self::Number(v) => *v,
            Self::Time => t,
            Self::X => x,
            Self::Negate(a) => -a.value(t, x),
            Self::Binary(op, a, b) => {
                let (a, b) = (a.value(t, x), b.value(t, x));
                match op {
                    '+' => a + b,
                    '-' => a - b,
                    '*' => a * b,
                    '/' => a / b,
                    _ => a.powf(b),
                }
            }
            Self::Call(name, a) => {
                let a = a.value(t, x);
                match *name {
                    "sin" => a.sin(),
                    "cos" => a.cos(),
                    "exp" => a.exp(),
                    "sqrt" => a.sqrt(),
                    "abs" => a.abs(),
                    "tanh" => a.tanh(),
                    "atan" => a.atan(),
                    _ => a.ln(),
                }
            }
        }
    }
}

fn tree() -> impl Strategy<Value = Tree> {
    let leaf = prop_oneof![
        (0.0..1e6f64).prop_map(Tree::Number),
        prop::sample::select(vec![0.0, 1.0, 0.5, 2.0, 1e-300, 1e300]).prop_map(Tree::Number),
        Just(Tree::Time),
        Just(Tree::X),
    ];
    leaf.prop_recursive(6, 40, 2, |inner| {
        prop_oneof![
            inner.clone().prop_map(|a| Tree::Negate(Box::new(a))),
            (
                prop::sample::select(vec!['+', '-', '*', '/', '^']),
                inner.clone(),
                inner.clone()
            )
                .prop_map(|(op, a, b)| Tree::Binary(op, Box::new(a), Box::new(b))),
            (prop::sample::select(FUNCTIONS.to_vec()), inner)
                .prop_map(|(name, a)| Tree::Call(name, Box::new(a))),
        ]
    })
}

fn namespace() -> Namespace {
    let mut namespace = Namespace::new();
    namespace.push("x", Role::State).unwrap();
    namespace
}

fn agree(a: f64, b: f64) -> bool {
    (a.is_nan() && b.is_nan())
        || a == b
        || (a.is_finite() && b.is_finite() && (a - b).abs() <= 1e-12 * a.abs().max(b.abs()))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn an_expression_evaluates_as_its_tree(tree in tree(), t in -10.0..10.0f64, x in -1e3..1e3f64) {
        let text = tree.text();
        let formula = Formula::compile(&text, &namespace())
            .map_err(|p| TestCaseError::fail(format!("`{text}` refused: {}", p.message)))?;
        let got = formula.eval(&[t, x]);
        let expected = tree.value(t, x);
        prop_assert!(agree(got, expected), "`{}` at t = {}, x = {}: {} against {}", text, t, x, got, expected);
    }

    #[test]
    fn any_string_compiles_or_is_refused_inside_it(text in any::<String>()) {
        if let Err(problem) = Formula::compile(&text, &namespace()) {
            prop_assert!(problem.span.end <= text.len() && problem.span.start <= problem.span.end,
                "{:?} outside `{}`", problem.span, text);
        }
    }

    #[test]
    fn any_string_of_formula_characters_compiles_or_is_refused_inside_it(
        text in "[tx0-9.eE+*/^(), -]{0,80}|(sin|if|max|atan2|ln|\\(|\\)|,|<|>|=|!|&|\\|| ){0,30}"
    ) {
        if let Err(problem) = Formula::compile(&text, &namespace()) {
            prop_assert!(problem.span.end <= text.len() && problem.span.start <= problem.span.end,
                "{:?} outside `{}`", problem.span, text);
        } else {
            let _ = Formula::compile(&text, &namespace()).map(|f| f.eval(&[0.5, -2.0]));
        }
    }
}
