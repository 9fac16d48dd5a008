//! A check of a formula's text before `exmex` parses it: every name must be
//! known, parentheses must match, operators and operands must alternate, and
//! functions must be called with parentheses and the right number of
//! arguments. Each problem is reported with its byte range in the formula,
//! which `exmex`'s own messages do not give.
//!
//! Two forms that `exmex` reads differently from the usual convention are
//! refused rather than silently computed: a unary minus before a power
//! (`-x^2`, which `exmex` reads as `(-x)^2`) and a chain of powers
//! (`a^b^c`, which `exmex` reads as `(a^b)^c`). The message says how to
//! write each with parentheses.

use std::ops::Range;

/// Functions of one argument (as `exmex`'s float operators name them).
pub const UNARY_FUNCTIONS: &[&str] = &[
    "abs", "signum", "sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh", "asinh",
    "acosh", "atanh", "floor", "round", "ceil", "trunc", "fract", "exp", "sqrt", "cbrt", "ln",
    "log2", "log10", "log",
];

/// Functions of two arguments, written `min(a, b)`.
pub const BINARY_FUNCTIONS: &[&str] = &["min", "max", "atan2"];

/// Words of conditions and the conditional itself: `if(condition, a, b)`,
/// comparisons joined by `and`, `or`, `not`. None can name a value.
pub const KEYWORDS: &[&str] = &["if", "and", "or", "not"];

/// Named constants.
pub const CONSTANTS: &[&str] = &["PI", "E", "e", "TAU", "π", "τ"];

/// A problem in a formula, at a byte range of its text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Problem {
    /// Byte range in the formula.
    pub span: Range<usize>,
    /// What is wrong.
    pub message: String,
    /// What was expected there.
    pub expected: Option<String>,
    /// A suggestion.
    pub help: Option<String>,
}

impl Problem {
    pub(crate) fn new(span: Range<usize>, message: impl Into<String>) -> Self {
        Self {
            span,
            message: message.into(),
            expected: None,
            help: None,
        }
    }

    pub(crate) fn expected(mut self, expected: impl Into<String>) -> Self {
        self.expected = Some(expected.into());
        self
    }

    pub(crate) fn help(mut self, help: Option<String>) -> Self {
        self.help = help;
        self
    }
}

/// A comparison of two values, in the condition of an `if`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Comparison {
    /// `<`
    Less,
    /// `<=`
    LessEqual,
    /// `>`
    Greater,
    /// `>=`
    GreaterEqual,
    /// `==`
    Equal,
    /// `!=`
    NotEqual,
}

impl Comparison {
    /// As written.
    pub fn symbol(self) -> &'static str {
        match self {
            Self::Less => "<",
            Self::LessEqual => "<=",
            Self::Greater => ">",
            Self::GreaterEqual => ">=",
            Self::Equal => "==",
            Self::NotEqual => "!=",
        }
    }
}

/// What a token is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    Number,
    Name,
    Operator(char),
    Compare(Comparison),
    Open,
    Close,
    Comma,
}

/// A token of a formula, with its byte range.
#[derive(Debug, Clone)]
pub(crate) struct Token {
    pub(crate) kind: Kind,
    pub(crate) span: Range<usize>,
}

/// Splits `text` into tokens, refusing a character no formula has.
pub(crate) fn tokenize(text: &str) -> Result<Vec<Token>, Problem> {
    let mut tokens = Vec::new();
    let bytes: Vec<(usize, char)> = text.char_indices().collect();
    let mut i = 0;
    let end_of = |i: usize| bytes.get(i).map_or(text.len(), |&(o, _)| o);
    while i < bytes.len() {
        let (start, c) = bytes[i];
        let digit_at = |j: usize| bytes.get(j).is_some_and(|&(_, c)| c.is_ascii_digit());
        if c.is_whitespace() {
            i += 1;
            continue;
        }
        let kind = if c.is_ascii_digit() || (c == '.' && digit_at(i + 1)) {
            while digit_at(i) {
                i += 1;
            }
            if bytes.get(i).is_some_and(|&(_, c)| c == '.') {
                i += 1;
                while digit_at(i) {
                    i += 1;
                }
            }
            if bytes.get(i).is_some_and(|&(_, c)| c == 'e' || c == 'E') {
                let sign =
                    usize::from(bytes.get(i + 1).is_some_and(|&(_, c)| c == '+' || c == '-'));
                if digit_at(i + 1 + sign) {
                    i += 1 + sign;
                    while digit_at(i) {
                        i += 1;
                    }
                }
            }
            Kind::Number
        } else if c.is_alphabetic() || c == '_' {
            while bytes
                .get(i)
                .is_some_and(|&(_, c)| c.is_alphanumeric() || c == '_')
            {
                i += 1;
            }
            Kind::Name
        } else {
            i += 1;
            let followed_by_equals = bytes.get(i).is_some_and(|&(_, c)| c == '=');
            let comparison = match (c, followed_by_equals) {
                ('<', false) => Some(Comparison::Less),
                ('<', true) => Some(Comparison::LessEqual),
                ('>', false) => Some(Comparison::Greater),
                ('>', true) => Some(Comparison::GreaterEqual),
                ('=', true) => Some(Comparison::Equal),
                ('!', true) => Some(Comparison::NotEqual),
                ('=' | '!', false) => {
                    return Err(Problem::new(
                        start..end_of(i),
                        format!("unexpected character `{c}` in the formula"),
                    )
                    .expected(if c == '=' {
                        "`==` to compare two values, in the condition of `if(condition, a, b)`"
                    } else {
                        "`!=` (or `not`) in the condition of `if(condition, a, b)`"
                    }))
                }
                _ => None,
            };
            if let Some(comparison) = comparison {
                if followed_by_equals {
                    i += 1;
                }
                tokens.push(Token {
                    kind: Kind::Compare(comparison),
                    span: start..end_of(i),
                });
                continue;
            }
            match c {
                    '+' | '-' | '*' | '/' | '^' => Kind::Operator(c),
                    '(' => Kind::Open,
                    ')' => Kind::Close,
                    ',' => Kind::Comma,
                    _ => return Err(Problem::new(
                        start..end_of(i),
                        format!("unexpected character `{c}` in the formula"),
                    )
                    .expected(
                        "numbers, names, + - * / ^, parentheses, a comma between two arguments, or a comparison (< <= > >= == !=) in the condition of `if`",
                    )),
                }
        };
        tokens.push(Token {
            kind,
            span: start..end_of(i),
        });
    }
    Ok(tokens)
}

/// An open parenthesis: of a call (with the function's arity) or a group.
struct Frame {
    open: Range<usize>,
    function: Option<(String, usize)>,
    commas: usize,
    /// A unary minus waiting for its operand, at this depth.
    minus: Option<Range<usize>>,
    /// The last binary operator at this depth was `^`.
    after_power: bool,
}

impl Frame {
    fn new(open: Range<usize>, function: Option<(String, usize)>) -> Self {
        Self {
            open,
            function,
            commas: 0,
            minus: None,
            after_power: false,
        }
    }
}

/// Checks `text`; `is_variable` tells which names are variables. Returns the
/// names the formula uses, each once, in order of first use.
pub fn check(
    text: &str,
    is_variable: &dyn Fn(&str) -> bool,
    suggest: &dyn Fn(&str) -> Option<String>,
    known: &dyn Fn() -> String,
) -> Result<Vec<String>, Problem> {
    let tokens = tokenize(text)?;
    if tokens.is_empty() {
        return Err(Problem::new(0..text.len(), "the formula is empty")
            .expected("an expression such as `-k * x`"));
    }
    let mut names = Vec::new();
    let mut frames = vec![Frame::new(0..0, None)];
    let mut expect_operand = true;
    // The operand just completed carried a unary minus (its place).
    let mut minus_before_operand: Option<Range<usize>> = None;
    for (index, token) in tokens.iter().enumerate() {
        let word = &text[token.span.clone()];
        let next_is_open = tokens.get(index + 1).is_some_and(|t| t.kind == Kind::Open);
        let frame = frames
            .last_mut()
            .expect("the outermost frame is never closed");
        if expect_operand {
            match token.kind {
                Kind::Number => {
                    expect_operand = false;
                    minus_before_operand = frame.minus.take();
                }
                Kind::Name => {
                    let arity = if UNARY_FUNCTIONS.contains(&word) {
                        Some(1)
                    } else if BINARY_FUNCTIONS.contains(&word) {
                        Some(2)
                    } else {
                        None
                    };
                    if KEYWORDS.contains(&word) {
                        return Err(keyword_outside_condition(word, token.span.clone()));
                    }
                    if let Some(arity) = arity {
                        if !next_is_open {
                            let example = if arity == 1 {
                                format!("{word}(x)")
                            } else {
                                format!("{word}(a, b)")
                            };
                            return Err(Problem::new(
                                token.span.clone(),
                                format!("the function `{word}` needs its argument in parentheses"),
                            )
                            .expected(format!("`{example}`")));
                        }
                        continue;
                    }
                    if !(CONSTANTS.contains(&word) || is_variable(word)) {
                        return Err(Problem::new(
                            token.span.clone(),
                            format!("unknown name `{word}` in the formula"),
                        )
                        .expected(known())
                        .help(suggest(word)));
                    }
                    if next_is_open {
                        return Err(Problem::new(
                            token.span.clone(),
                            format!("`{word}` is not a function"),
                        )
                        .expected(format!("an operator after `{word}`, e.g. `{word} * (...)`")));
                    }
                    if !CONSTANTS.contains(&word) && !names.iter().any(|n| n == word) {
                        names.push(word.to_string());
                    }
                    expect_operand = false;
                    minus_before_operand = frame.minus.take();
                }
                Kind::Open => {
                    let function = index
                        .checked_sub(1)
                        .map(|p| &text[tokens[p].span.clone()])
                        .and_then(|w| {
                            if UNARY_FUNCTIONS.contains(&w) {
                                Some((w.to_string(), 1))
                            } else if BINARY_FUNCTIONS.contains(&w) {
                                Some((w.to_string(), 2))
                            } else {
                                None
                            }
                        });
                    frames.push(Frame::new(token.span.clone(), function));
                }
                Kind::Operator('-') => {
                    frame.minus.get_or_insert(token.span.clone());
                }
                Kind::Operator('+') => {}
                Kind::Operator(op) => {
                    return Err(Problem::new(
                        token.span.clone(),
                        format!("expected a value before `{op}`"),
                    )
                    .expected("a number, a name or `(`"))
                }
                Kind::Close => {
                    return Err(
                        Problem::new(token.span.clone(), "expected a value before `)`")
                            .expected("a number, a name or `(`"),
                    )
                }
                Kind::Comma => {
                    return Err(
                        Problem::new(token.span.clone(), "expected a value before `,`")
                            .expected("a number, a name or `(`"),
                    )
                }
                Kind::Compare(comparison) => {
                    return Err(comparison_outside_condition(comparison, token.span.clone()))
                }
            }
        } else {
            match token.kind {
                Kind::Operator(op) => {
                    if op == '^' {
                        if let Some(minus) = minus_before_operand.take() {
                            return Err(Problem::new(minus.start..token.span.end, "a unary minus before a power is ambiguous")
                                .expected("parentheses: `-(x^2)` for minus the square, `(-x)^2` for the square of minus x"));
                        }
                        if frame.after_power {
                            return Err(Problem::new(
                                token.span.clone(),
                                "a chain of powers is ambiguous",
                            )
                            .expected("parentheses: `(a^b)^c` or `a^(b^c)`"));
                        }
                    }
                    frame.after_power = op == '^';
                    minus_before_operand = None;
                    expect_operand = true;
                }
                Kind::Close => {
                    if frames.len() == 1 {
                        return Err(Problem::new(token.span.clone(), "this `)` closes nothing"));
                    }
                    let closed = frames.pop().expect("more than one frame");
                    if let Some((name, 2)) = &closed.function {
                        if closed.commas != 1 {
                            return Err(Problem::new(
                                closed.open.start..token.span.end,
                                format!("`{name}` takes two arguments"),
                            )
                            .expected(format!("`{name}(a, b)`")));
                        }
                    }
                    let frame = frames
                        .last_mut()
                        .expect("the outermost frame is never closed");
                    minus_before_operand = frame.minus.take();
                }
                Kind::Comma => {
                    let allowed = matches!(&frame.function, Some((_, 2))) && frame.commas == 0;
                    if !allowed {
                        return Err(Problem::new(token.span.clone(), "unexpected `,`").expected(
                            "a comma only between the two arguments of min, max or atan2",
                        ));
                    }
                    frame.commas += 1;
                    frame.after_power = false;
                    minus_before_operand = None;
                    expect_operand = true;
                }
                Kind::Compare(comparison) => {
                    return Err(comparison_outside_condition(comparison, token.span.clone()))
                }
                Kind::Name if KEYWORDS.contains(&word) => {
                    return Err(keyword_outside_condition(word, token.span.clone()));
                }
                Kind::Number | Kind::Name | Kind::Open => {
                    let previous = &text[tokens[index - 1].span.clone()];
                    return Err(Problem::new(
                        token.span.clone(),
                        format!("missing operator between `{previous}` and `{word}`"),
                    )
                    .expected("an operator such as `*`"));
                }
            }
        }
    }
    if frames.len() > 1 {
        let open = frames.pop().expect("more than one frame").open;
        return Err(Problem::new(open, "this `(` is never closed").expected("a matching `)`"));
    }
    if expect_operand {
        let last = tokens.last().map_or(0..text.len(), |t| t.span.clone());
        return Err(Problem::new(last, "the formula ends without a value")
            .expected("a number or a name after the operator"));
    }
    Ok(names)
}

/// A comparison met where a value is computed.
fn comparison_outside_condition(comparison: Comparison, span: Range<usize>) -> Problem {
    Problem::new(
        span,
        format!(
            "a comparison (`{}`) is not a value: it can only be the condition of `if(condition, a, b)`",
            comparison.symbol()
        ),
    )
    .expected("a value here, or the comparison inside `if`, e.g. `if(x > 0, 1, 0)`")
}

/// `and`, `or`, `not` (or a stray `if`) met where a value is computed.
fn keyword_outside_condition(word: &str, span: Range<usize>) -> Problem {
    let message = if word == "if" {
        "`if` needs its arguments in parentheses".to_string()
    } else {
        format!("`{word}` combines comparisons: it can only be in the condition of `if(condition, a, b)`")
    };
    Problem::new(span, message).expected("`if(condition, a, b)`, e.g. `if(x > 0 and v < 0, 1, 0)`")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(text: &str) -> Result<Vec<String>, Problem> {
        check(
            text,
            &|n| ["x", "v", "k", "t", "t_burn"].contains(&n),
            &|_| None,
            &|| "t, x, v, k".to_string(),
        )
    }

    fn problem_at(text: &str) -> (Range<usize>, String) {
        let p = run(text).unwrap_err();
        (p.span, p.message)
    }

    #[test]
    fn lint_accepts_usual_formulas_and_lists_their_names() {
        assert_eq!(run("-k*x").unwrap(), ["k", "x"]);
        assert_eq!(run("k * (1 - t / t_burn)").unwrap(), ["k", "t", "t_burn"]);
        assert_eq!(
            run("min(x, v) + max(-x, 2e-3) - abs(v)^2").unwrap(),
            ["x", "v"]
        );
        assert_eq!(run("2*PI*sin(t)").unwrap(), ["t"]);
        assert_eq!(run("-(x^2) + (-x)^2 + x^-2 + 1.5E+3").unwrap(), ["x"]);
        assert_eq!(run("x^2*v^2").unwrap(), ["x", "v"]);
    }

    #[test]
    fn lint_places_each_problem() {
        assert_eq!(problem_at("k*xx").0, 2..4);
        assert_eq!(problem_at("(k*x").0, 0..1);
        assert_eq!(problem_at("k*x)").0, 3..4);
        assert_eq!(problem_at("k*").0, 1..2);
        assert_eq!(problem_at("2x").0, 1..2);
        assert_eq!(problem_at("sin x").0, 0..3);
        assert_eq!(problem_at("k(x)").0, 0..1);
        assert_eq!(problem_at("x # 2").0, 2..3);
        assert_eq!(problem_at("*x").0, 0..1);
        assert_eq!(problem_at("min(x)").0, 3..6);
        assert_eq!(problem_at("sin(x, v)").0, 5..6);
        assert_eq!(problem_at("   ").1, "the formula is empty");
    }

    #[test]
    fn lint_refuses_comparisons_and_keywords_outside_if() {
        let (span, message) = problem_at("x + (v <= 2)");
        assert_eq!(span, 7..9);
        assert!(message.contains("`<=`"), "{message}");
        assert_eq!(problem_at("x > 1").0, 2..3);
        assert_eq!(problem_at("x and v").0, 2..5);
        assert_eq!(problem_at("not x").0, 0..3);
        assert_eq!(problem_at("x = 1").0, 2..3);
        assert_eq!(problem_at("x ! 1").0, 2..3);
        assert_eq!(problem_at("x != 1").0, 2..4);
    }

    #[test]
    fn lint_refuses_forms_exmex_reads_unconventionally() {
        assert_eq!(problem_at("-x^2").0, 0..3);
        assert_eq!(problem_at("k - -sin(x)^2").0, 4..12);
        assert_eq!(problem_at("x^v^2").0, 3..4);
        assert_eq!(problem_at("x^-v^2").0, 2..5);
    }
}
