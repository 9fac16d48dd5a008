//! The mutations of a scenario's text: each takes the text and the case's
//! random numbers and returns a changed text (or the same text when it
//! found nothing to change), with a short description of what it did.
//!
//! They work on the text, not on a parsed tree, so they also make files that
//! do not parse: a number made 0, −1, ±1e308, NaN, infinity, a subnormal or
//! an integer beyond i64; a value replaced by one of another type; a line
//! deleted, duplicated or cut; a random character (control characters, quotes,
//! brackets, non-ASCII) put in; a string (a formula, most often) replaced by
//! garbage, deep nesting, a division by zero or a long expression; a key
//! renamed.

use rand_chacha::rand_core::RngCore;
use rand_chacha::ChaCha8Rng;

/// Longest expression a mutation writes below the reader's cap,
/// characters (parsing costs more than linear time in the length, up to
/// the cap; kept short enough for the CI run's budget). One in 16 long
/// expressions is made longer than the cap instead, to be refused.
pub const MAX_EXPRESSION_CHARS: usize = 2000;

/// A number below `bound` (which must be positive).
pub fn below(rng: &mut ChaCha8Rng, bound: usize) -> usize {
    (rng.next_u64() % bound as u64) as usize
}

/// One of `items`.
pub fn pick<'a, T>(rng: &mut ChaCha8Rng, items: &'a [T]) -> &'a T {
    &items[below(rng, items.len())]
}

/// Numbers a number is replaced by.
const NUMBERS: &[&str] = &[
    "0",
    "0.0",
    "-0.0",
    "-1",
    "1",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "nan",
    "-nan",
    "inf",
    "-inf",
    "+inf",
    "5e-324",
    "-5e-324",
    "2.2250738585072014e-308",
    "1e-300",
    "99999999999999999999999",
    "9223372036854775807",
    "-9223372036854775808",
    "-9223372036854775809",
    "1e400",
    "0x7fffffffffffffff",
    "1_000",
    "0.1e-5",
    "3",
];

/// Values of other types that replace a value.
const VALUES: &[&str] = &[
    "\"text\"",
    "\"\"",
    "{}",
    "[]",
    "true",
    "false",
    "1",
    "1.5",
    "[1, 2]",
    "[\"a\", \"b\"]",
    "{ a = 1 }",
    "[[1], [2]]",
    "1979-05-27T07:32:00Z",
    "\"x +\"",
    "'''\nmulti\nline'''",
];

/// Characters put in at random places.
const CHARACTERS: &[&str] = &[
    "\0", "\u{1}", "\u{7}", "\u{1b}", "\r", "\t", "\n", "\u{7f}", "\u{85}", "\u{feff}", "\u{2028}",
    "\"", "'", "[", "]", "{", "}", "=", ",", ".", "#", "\\", "é", "∞", "💥", "=\"", "[[", "]]",
];

/// Garbage expressions a string is replaced by.
const FORMULAS: &[&str] = &[
    "1/0",
    "0/0",
    "-1/0",
    "x / 0",
    "v/(x-x)",
    "log(0)",
    "sqrt(-1)",
    "1e308 * 1e308",
    "sin(",
    ")",
    "(()",
    "if(x, 1)",
    "if(1 > 0, 1/0, 0)",
    "if(if(t > 1, 1, 0) > 0, t, -t)",
    "^^",
    "x ^ 1e308",
    "2 ^ 2 ^ 2 ^ 2 ^ 2 ^ 2",
    "nosuchname + 1",
    "t t",
    "1 +",
    "--x",
    "-(-(-(-t)))",
    "atan2(1)",
    "max()",
    "é + 1",
    "",
    " ",
    "\\n",
    "t > 1",
    "x == x",
    "0 * nan",
    "abs(-inf)",
];

/// Mutates `text` with one random mutation; returns the new text and what
/// was done.
pub fn mutate(text: &str, rng: &mut ChaCha8Rng) -> (String, String) {
    match below(rng, 100) {
        0..=14 => number(text, rng),
        15..=29 => scale(text, rng),
        30..=41 => value(text, rng),
        42..=51 => delete_line(text, rng),
        52..=59 => duplicate_line(text, rng),
        60..=65 => truncate(text, rng),
        66..=75 => character(text, rng),
        76..=91 => formula(text, rng),
        _ => rename_key(text, rng),
    }
}

/// The byte ranges of the numbers in `text` (a digit run with an optional
/// sign, fraction and exponent, not part of a name).
pub fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        let starts = c.is_ascii_digit()
            && (i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_'));
        if !starts {
            i += 1;
            continue;
        }
        let mut start = i;
        if start > 0 && (bytes[start - 1] == b'-' || bytes[start - 1] == b'+') {
            start -= 1;
        }
        let mut end = i;
        while end < bytes.len()
            && (bytes[end].is_ascii_digit() || bytes[end] == b'.' || bytes[end] == b'_')
        {
            end += 1;
        }
        if end < bytes.len() && (bytes[end] == b'e' || bytes[end] == b'E') {
            let mut k = end + 1;
            if k < bytes.len() && (bytes[k] == b'-' || bytes[k] == b'+') {
                k += 1;
            }
            if k < bytes.len() && bytes[k].is_ascii_digit() {
                while k < bytes.len() && bytes[k].is_ascii_digit() {
                    k += 1;
                }
                end = k;
            }
        }
        spans.push((start, end));
        i = end.max(i + 1);
    }
    spans
}

/// Factors a number is multiplied by: values a reader accepts more often
/// than the extremes of [`NUMBERS`], so that more cases reach the solve.
const FACTORS: &[f64] = &[0.5, 2.0, 10.0, 0.1, -1.0, 1e3, 1e-3, 1e6, 1e-6, 1.000001];

fn scale(text: &str, rng: &mut ChaCha8Rng) -> (String, String) {
    let spans = number_spans(text);
    if spans.is_empty() {
        return (text.to_string(), "no number".into());
    }
    let span = *pick(rng, &spans);
    let old = &text[span.0..span.1];
    let Ok(x) = old.replace('_', "").parse::<f64>() else {
        return (text.to_string(), format!("number `{old}` not scaled"));
    };
    let factor = *pick(rng, FACTORS);
    let with = format!("{:?}", x * factor);
    (
        replace(text, span, &with),
        format!("number `{old}` -> `{with}`"),
    )
}

fn replace(text: &str, (start, end): (usize, usize), with: &str) -> String {
    let mut out = String::with_capacity(text.len() + with.len());
    out.push_str(&text[..start]);
    out.push_str(with);
    out.push_str(&text[end..]);
    out
}

fn number(text: &str, rng: &mut ChaCha8Rng) -> (String, String) {
    let spans = number_spans(text);
    if spans.is_empty() {
        return (text.to_string(), "no number".into());
    }
    let span = *pick(rng, &spans);
    let with = *pick(rng, NUMBERS);
    (
        replace(text, span, with),
        format!("number `{}` -> `{with}`", &text[span.0..span.1]),
    )
}

/// The byte ranges of the values of `key = value` lines (to the line's end).
fn value_spans(text: &str) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut at = 0;
    for line in text.split_inclusive('\n') {
        let body = line.trim_end_matches(['\n', '\r']);
        let trimmed = body.trim_start();
        if !trimmed.starts_with('#') && !trimmed.starts_with('[') {
            if let Some(eq) = body.find('=') {
                let mut start = eq + 1;
                while start < body.len() && body.as_bytes()[start] == b' ' {
                    start += 1;
                }
                if start < body.len() {
                    spans.push((at + start, at + body.len()));
                }
            }
        }
        at += line.len();
    }
    spans
}

fn value(text: &str, rng: &mut ChaCha8Rng) -> (String, String) {
    let spans = value_spans(text);
    if spans.is_empty() {
        return (text.to_string(), "no value".into());
    }
    let span = *pick(rng, &spans);
    let with = *pick(rng, VALUES);
    (
        replace(text, span, with),
        format!("value at byte {} -> `{}`", span.0, with.escape_debug()),
    )
}

/// The byte ranges of the lines of `text`, each with its newline.
fn line_spans(text: &str) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut at = 0;
    for line in text.split_inclusive('\n') {
        spans.push((at, at + line.len()));
        at += line.len();
    }
    spans
}

fn delete_line(text: &str, rng: &mut ChaCha8Rng) -> (String, String) {
    let lines = line_spans(text);
    if lines.is_empty() {
        return (text.to_string(), "no line".into());
    }
    let k = below(rng, lines.len());
    (
        replace(text, lines[k], ""),
        format!("line {} deleted", k + 1),
    )
}

fn duplicate_line(text: &str, rng: &mut ChaCha8Rng) -> (String, String) {
    let lines = line_spans(text);
    if lines.is_empty() {
        return (text.to_string(), "no line".into());
    }
    let k = below(rng, lines.len());
    let (start, end) = lines[k];
    let line = &text[start..end];
    let copy = if line.ends_with('\n') {
        line.to_string()
    } else {
        format!("\n{line}")
    };
    (
        replace(text, (end, end), &copy),
        format!("line {} duplicated", k + 1),
    )
}

/// A character boundary of `text` at or before `offset`.
fn boundary(text: &str, mut offset: usize) -> usize {
    offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    offset
}

fn truncate(text: &str, rng: &mut ChaCha8Rng) -> (String, String) {
    if below(rng, 2) == 0 {
        // A line cut in the middle.
        let lines = line_spans(text);
        if lines.is_empty() {
            return (text.to_string(), "no line".into());
        }
        let k = below(rng, lines.len());
        let (start, end) = lines[k];
        let cut = boundary(text, start + below(rng, end - start + 1));
        let keep_newline = if text[..end].ends_with('\n') && cut < end {
            "\n"
        } else {
            ""
        };
        let mut out = text[..cut].to_string();
        out.push_str(keep_newline);
        out.push_str(&text[end..]);
        (out, format!("line {} cut", k + 1))
    } else {
        // The whole file cut.
        let cut = boundary(text, below(rng, text.len() + 1));
        (text[..cut].to_string(), format!("file cut at byte {cut}"))
    }
}

fn character(text: &str, rng: &mut ChaCha8Rng) -> (String, String) {
    let at = boundary(text, below(rng, text.len() + 1));
    let with = if below(rng, 3) == 0 {
        // Any scalar value (surrogates and beyond map to the replacement).
        char::from_u32((rng.next_u64() % 0x11_0000) as u32)
            .unwrap_or('\u{fffd}')
            .to_string()
    } else {
        pick(rng, CHARACTERS).to_string()
    };
    let description = format!("`{}` put at byte {at}", with.escape_debug());
    (replace(text, (at, at), &with), description)
}

/// The byte ranges of the contents of the basic strings (`"..."`) of
/// `text`, on one line.
fn string_spans(text: &str) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut at = 0;
    for line in text.split_inclusive('\n') {
        if !line.trim_start().starts_with('#') {
            let bytes = line.as_bytes();
            let mut i = 0;
            let mut open: Option<usize> = None;
            while i < bytes.len() {
                match (bytes[i], open) {
                    (b'#', None) => break,
                    (b'\\', Some(_)) => i += 1,
                    (b'"', None) => open = Some(i + 1),
                    (b'"', Some(start)) => {
                        spans.push((at + start, at + i));
                        open = None;
                    }
                    _ => {}
                }
                i += 1;
            }
        }
        at += line.len();
    }
    spans
}

/// A random expression of names and numbers, at most `chars` long.
fn long_expression(rng: &mut ChaCha8Rng, chars: usize) -> String {
    const PIECES: &[&str] = &["t", "x", "v", "m", "1", "2.5", "1e-3", "pi", "sin(t)"];
    const OPERATORS: &[&str] = &[" + ", " - ", " * ", " / ", " ^ "];
    let mut out = pick(rng, PIECES).to_string();
    loop {
        let operator = *pick(rng, OPERATORS);
        let next = format!("{operator}{}", pick(rng, PIECES));
        if out.len() + next.len() > chars {
            return out;
        }
        out.push_str(&next);
    }
}

fn garbage(rng: &mut ChaCha8Rng) -> String {
    match below(rng, 5) {
        0 => {
            let depth = 1 + below(rng, 400);
            format!("{}t{}", "(".repeat(depth), ")".repeat(depth))
        }
        1 => {
            let depth = 1 + below(rng, 300);
            format!("{}t", "-".repeat(depth))
        }
        2 => {
            let chars = 10 + below(rng, MAX_EXPRESSION_CHARS);
            // One in 16 past the reader's cap on a formula's length (refused
            // before any parse, so cheap), the rest below it.
            let chars = if chars % 16 == 0 {
                chars + varmass_cli::formula::MAX_FORMULA_BYTES
            } else {
                chars
            };
            long_expression(rng, chars)
        }
        3 => {
            // Random printable ASCII.
            let n = 1 + below(rng, 40);
            (0..n)
                .map(|_| char::from(32 + below(rng, 95) as u8))
                .filter(|c| *c != '"' && *c != '\\')
                .collect()
        }
        _ => pick(rng, FORMULAS).to_string(),
    }
}

fn formula(text: &str, rng: &mut ChaCha8Rng) -> (String, String) {
    let spans = string_spans(text);
    if spans.is_empty() {
        return (text.to_string(), "no string".into());
    }
    let span = *pick(rng, &spans);
    let with = garbage(rng);
    let shown: String = with.chars().take(40).collect();
    (
        replace(text, span, &with),
        format!(
            "string `{}` -> `{}` ({} chars)",
            &text[span.0..span.1].chars().take(40).collect::<String>(),
            shown.escape_debug(),
            with.len()
        ),
    )
}

fn rename_key(text: &str, rng: &mut ChaCha8Rng) -> (String, String) {
    let mut keys = Vec::new();
    let mut at = 0;
    for line in text.split_inclusive('\n') {
        let lead = line.len() - line.trim_start().len();
        if let Some(eq) = line.find('=') {
            let key = line[lead..eq].trim_end();
            if !key.is_empty() && !key.starts_with('#') && !key.starts_with('[') {
                keys.push((at + lead, at + lead + key.len()));
            }
        }
        at += line.len();
    }
    if keys.is_empty() {
        return (text.to_string(), "no key".into());
    }
    let span = *pick(rng, &keys);
    let old = &text[span.0..span.1];
    let with = match below(rng, 4) {
        0 => format!("{old}x"),
        1 => old.chars().rev().collect(),
        2 => format!("\"{old}\""),
        _ => "kind".to_string(),
    };
    (
        replace(text, span, &with),
        format!("key `{old}` -> `{}`", with.escape_debug()),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_found_outside_names() {
        let text = "x1 = 12.5e-3\ny = -4\nm_2 = [1_000, 2]\n";
        let found: Vec<&str> = number_spans(text)
            .iter()
            .map(|&(a, b)| &text[a..b])
            .collect();
        assert_eq!(found, ["12.5e-3", "-4", "1_000", "2"]);
    }

    #[test]
    fn strings_are_found_on_their_lines() {
        let text = "a = \"x + 1\" # \"not\"\nb = [\"p\", \"q\\\"r\"]\n";
        let found: Vec<&str> = string_spans(text)
            .iter()
            .map(|&(a, b)| &text[a..b])
            .collect();
        assert_eq!(found, ["x + 1", "p", "q\\\"r"]);
    }
}
