//! Reading a parsed TOML document by hand, keeping every value's place in
//! the file, so that every bad value is reported at its line and column.
//!
//! The document is parsed by `toml`'s spanned parser (`toml::de::DeTable`);
//! a [`Table`] refuses unknown keys as soon as it is opened (with a "did you
//! mean" from `strsim`), and a [`Node`] converts one value, saying what was
//! expected when it has the wrong type.

use std::ops::Range;

use toml::de::{DeTable, DeValue};
use toml::Spanned;

use crate::error::{did_you_mean, shown, InputError};
use crate::number::format_number;
use crate::source::Source;

/// Most characters of a name or unit ([`Node::label`]).
pub const MAX_LABEL_CHARS: usize = 100;

/// Errors of this module are bad input.
pub type Result<T> = std::result::Result<T, InputError>;

/// Parses the whole file; a TOML syntax error is reported at its place.
pub fn parse(source: &Source) -> Result<Spanned<DeTable<'_>>> {
    DeTable::parse(&source.text).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        source.error(span, format!("malformed TOML: {}", e.message().trim()))
    })
}

/// One value of the document, with its place and its dotted path.
#[derive(Clone, Debug)]
pub struct Node<'a> {
    /// The file.
    pub source: &'a Source,
    /// Dotted path, e.g. `integrator.rtol` or `events[1].when`.
    pub path: String,
    /// Byte range of the value in the file.
    pub span: Range<usize>,
    /// The value.
    pub value: &'a DeValue<'a>,
}

/// What a TOML value is, in words, for messages.
pub fn type_name(value: &DeValue<'_>) -> &'static str {
    match value {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a float",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a date-time",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}

impl<'a> Node<'a> {
    /// A bad-input error at this value.
    pub fn error(&self, message: impl Into<String>) -> InputError {
        self.source.error(self.span.clone(), message.into())
    }

    fn wrong_type(&self, expected: &str) -> InputError {
        self.error(format!(
            "wrong type for `{}`: found {}",
            self.path,
            type_name(self.value)
        ))
        .expected(expected.to_string())
    }

    /// A number (integer or float), finite. An integer outside the 64-bit
    /// range is refused (TOML's integers are 64-bit), naming the float that
    /// would do.
    pub fn number(&self) -> Result<f64> {
        let value = match self.value {
            DeValue::Float(f) => f.as_str().parse::<f64>().ok(),
            DeValue::Integer(i) => match i64::from_str_radix(i.as_str(), i.radix()) {
                Ok(v) => Some(v as f64),
                Err(_) => return Err(self.integer_out_of_range()),
            },
            _ => return Err(self.wrong_type("a number")),
        };
        match value {
            Some(v) if v.is_finite() => Ok(v),
            _ => Err(self.error(format!("`{}` must be a finite number", self.path))),
        }
    }

    /// The refusal of an integer outside the 64-bit range.
    fn integer_out_of_range(&self) -> InputError {
        self.error(format!(
            "`{}` is an integer outside the 64-bit range (-9223372036854775808 to 9223372036854775807)",
            self.path
        ))
        .expected("a number in range; write a larger one as a float (`1e20`)")
    }

    /// A number > 0.
    pub fn positive(&self) -> Result<f64> {
        let v = self.number()?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(self
                .error(format!(
                    "`{}` must be positive, got {}",
                    self.path,
                    format_number(v)
                ))
                .expected("a number > 0"))
        }
    }

    /// A number >= 0.
    pub fn non_negative(&self) -> Result<f64> {
        let v = self.number()?;
        if v >= 0.0 {
            Ok(v)
        } else {
            Err(self
                .error(format!(
                    "`{}` must not be negative, got {}",
                    self.path,
                    format_number(v)
                ))
                .expected("a number >= 0"))
        }
    }

    /// A whole number >= 1.
    pub fn count(&self) -> Result<u64> {
        match self.value {
            DeValue::Integer(i) => match u64::from_str_radix(i.as_str(), i.radix()) {
                Ok(v) if v >= 1 => Ok(v),
                _ => Err(self
                    .error(format!("`{}` must be a whole number >= 1", self.path))
                    .expected("an integer >= 1")),
            },
            _ => Err(self.wrong_type("an integer >= 1")),
        }
    }

    /// A boolean.
    pub fn boolean(&self) -> Result<bool> {
        match self.value {
            DeValue::Boolean(b) => Ok(*b),
            _ => Err(self.wrong_type("`true` or `false`")),
        }
    }

    /// A string.
    pub fn string(&self) -> Result<&'a str> {
        match self.value {
            DeValue::String(s) => Ok(s.as_ref()),
            _ => Err(self.wrong_type("a string")),
        }
    }

    /// A string that names something the summary, a plot or a file shows
    /// (an event, a separation, a unit, the scenario): no control
    /// characters, at most [`MAX_LABEL_CHARS`] characters.
    pub fn label(&self) -> Result<&'a str> {
        let s = self.string()?;
        if let Some((at, c)) = s.chars().enumerate().find(|(_, c)| c.is_control()) {
            return Err(self
                .error(format!(
                    "`{}` holds the control character {} (at character {})",
                    self.path,
                    c.escape_unicode(),
                    at + 1
                ))
                .expected("printable characters only"));
        }
        let count = s.chars().count();
        if count > MAX_LABEL_CHARS {
            return Err(self
                .error(format!("`{}` is {count} characters long", self.path))
                .expected(format!("at most {MAX_LABEL_CHARS} characters")));
        }
        Ok(s)
    }

    /// A string that must be one of `choices`.
    pub fn choice(&self, choices: &[&str]) -> Result<&'a str> {
        let s = self.string()?;
        if choices.contains(&s) {
            Ok(s)
        } else {
            let list = quoted_list(choices);
            Err(self
                .error(format!("`{}` cannot be \"{}\"", self.path, shown(s)))
                .expected(format!("one of {list}"))
                .maybe_help(did_you_mean(s, choices.iter().copied())))
        }
    }

    /// An array's elements.
    pub fn array(&self) -> Result<Vec<Node<'a>>> {
        match self.value {
            DeValue::Array(items) => Ok(items
                .iter()
                .enumerate()
                .map(|(i, item)| Node {
                    source: self.source,
                    path: format!("{}[{i}]", self.path),
                    span: item.span(),
                    value: item.get_ref(),
                })
                .collect()),
            _ => Err(self.wrong_type("an array")),
        }
    }

    /// A table whose keys must be among `allowed`.
    pub fn table(&self, allowed: &[&str]) -> Result<Table<'a>> {
        match self.value {
            DeValue::Table(entries) => {
                let table = Table {
                    source: self.source,
                    path: self.path.clone(),
                    span: self.span.clone(),
                    entries,
                };
                table.refuse_unknown(allowed)?;
                Ok(table)
            }
            _ => Err(self.wrong_type("a table")),
        }
    }

    /// A table with keys of the user's choosing.
    pub fn open_table(&self) -> Result<Table<'a>> {
        match self.value {
            DeValue::Table(entries) => Ok(Table {
                source: self.source,
                path: self.path.clone(),
                span: self.span.clone(),
                entries,
            }),
            _ => Err(self.wrong_type("a table")),
        }
    }

    /// The place of the text inside a string value: the byte offset where
    /// its content starts, when the content appears verbatim in the file
    /// (a one-line string without escapes), so that an offset into the
    /// string maps to a column.
    pub fn string_content_start(&self) -> Option<usize> {
        let raw = self.source.slice(self.span.clone());
        let content = self.string().ok()?;
        for quote in ["\"", "'"] {
            if raw.len() == content.len() + 2
                && raw.starts_with(quote)
                && raw.ends_with(quote)
                && &raw[1..raw.len() - 1] == content
            {
                return Some(self.span.start + 1);
            }
        }
        None
    }
}

/// A TOML table being read.
#[derive(Clone, Debug)]
pub struct Table<'a> {
    /// The file.
    pub source: &'a Source,
    /// Dotted path ("" for the top level).
    pub path: String,
    /// Place of the table (its header, or its inline braces).
    pub span: Range<usize>,
    entries: &'a DeTable<'a>,
}

impl<'a> Table<'a> {
    /// The top level of a document.
    pub fn root(
        source: &'a Source,
        root: &'a Spanned<DeTable<'a>>,
        allowed: &[&str],
    ) -> Result<Self> {
        let table = Self {
            source,
            path: String::new(),
            span: 0..0,
            entries: root.get_ref(),
        };
        table.refuse_unknown(allowed)?;
        Ok(table)
    }

    /// How the table is named in messages: `[integrator]`, or "the top level".
    pub fn display_name(&self) -> String {
        if self.path.is_empty() {
            "the top level of the file".to_string()
        } else {
            format!("[{}]", self.path)
        }
    }

    /// `path.key` (what `format!` makes of them, without its formatting
    /// machinery: a Monte Carlo sample's read looks up ~200 keys).
    fn child_path(&self, key: &str) -> String {
        if self.path.is_empty() {
            return key.to_string();
        }
        let mut path = String::with_capacity(self.path.len() + 1 + key.len());
        path.push_str(&self.path);
        path.push('.');
        path.push_str(key);
        path
    }

    fn refuse_unknown(&self, allowed: &[&str]) -> Result<()> {
        for (key, _) in self.entries.iter() {
            let name = key.get_ref().as_ref();
            if !allowed.contains(&name) {
                return Err(self
                    .source
                    .error(
                        key.span(),
                        format!("unknown key `{}` in {}", shown(name), self.display_name()),
                    )
                    .expected(if allowed.is_empty() {
                        "no keys here".to_string()
                    } else {
                        format!("one of {}", backquoted_list(allowed))
                    })
                    .maybe_help(did_you_mean(name, allowed.iter().copied())));
            }
        }
        Ok(())
    }

    /// The value at `key`, if present.
    pub fn get(&self, key: &str) -> Option<Node<'a>> {
        self.entries.iter().find_map(|(k, v)| {
            (k.get_ref().as_ref() == key).then(|| Node {
                source: self.source,
                path: self.child_path(key),
                span: v.span(),
                value: v.get_ref(),
            })
        })
    }

    /// The value at `key`, which must be present; `expected` says what it is.
    pub fn required(&self, key: &str, expected: &str) -> Result<Node<'a>> {
        self.get(key).ok_or_else(|| {
            self.source
                .error(
                    self.span.clone(),
                    format!("missing key `{key}` in {}", self.display_name()),
                )
                .expected(format!("`{key} = {expected}`"))
        })
    }

    /// Every key and value, in file order.
    pub fn entries(&self) -> Vec<(&'a str, Range<usize>, Node<'a>)> {
        self.entries
            .iter()
            .map(|(k, v)| {
                let name: &'a str = k.get_ref().as_ref();
                (
                    name,
                    k.span(),
                    Node {
                        source: self.source,
                        path: self.child_path(name),
                        span: v.span(),
                        value: v.get_ref(),
                    },
                )
            })
            .collect()
    }

    /// An error at the table itself.
    pub fn error(&self, message: impl Into<String>) -> InputError {
        self.source.error(self.span.clone(), message.into())
    }
}

/// `"a", "b" or "c"`.
pub fn quoted_list(items: &[&str]) -> String {
    join_with_or(items.iter().map(|s| format!("\"{s}\"")).collect())
}

/// `` `a`, `b` or `c` ``.
pub fn backquoted_list(items: &[&str]) -> String {
    join_with_or(items.iter().map(|s| format!("`{s}`")).collect())
}

fn join_with_or(mut items: Vec<String>) -> String {
    match items.len() {
        0 => String::new(),
        1 => items.remove(0),
        _ => {
            let last = items.pop().unwrap_or_default();
            format!("{} or {last}", items.join(", "))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load(text: &str) -> Source {
        Source::new("t.toml", text.to_string())
    }

    #[test]
    fn unknown_key_is_refused_with_suggestion_at_its_place() {
        let source = load("[integrator]\nmethod = \"dop853\"\nrtoll = 1e-9\n");
        let root = parse(&source).unwrap();
        let top = Table::root(&source, &root, &["integrator"]).unwrap();
        let node = top.required("integrator", "a table").unwrap();
        let err = node.table(&["method", "rtol", "atol"]).err().unwrap();
        let p = err.position.unwrap();
        assert_eq!((p.line, p.column), (3, 1));
        assert_eq!(err.help.as_deref(), Some("did you mean `rtol`?"));
    }

    #[test]
    fn wrong_type_and_bad_values_name_the_path() {
        let source = load("a = \"x\"\nb = -1\nc = 0\nd = 3\nm = \"rk5\"\n");
        let root = parse(&source).unwrap();
        let top = Table::root(&source, &root, &["a", "b", "c", "d", "m"]).unwrap();
        let err = top.get("a").unwrap().number().unwrap_err();
        assert!(err.message.contains("wrong type for `a`: found a string"));
        assert_eq!(err.position.unwrap().column, 5);
        let err = top.get("b").unwrap().non_negative().unwrap_err();
        assert_eq!(err.position.unwrap().line, 2);
        assert!(top.get("c").unwrap().positive().is_err());
        assert_eq!(top.get("d").unwrap().positive().unwrap(), 3.0);
        let err = top
            .get("m")
            .unwrap()
            .choice(&["rk4", "dopri5"])
            .unwrap_err();
        assert_eq!(err.help.as_deref(), Some("did you mean `rk4`?"));
        let err = top.required("zz", "a number").unwrap_err();
        assert!(err.message.contains("missing key `zz`"));
    }

    #[test]
    fn string_content_offsets_only_for_verbatim_strings() {
        let source = load("a = \"k*x\"\nb = 'v'\nc = \"a\\tb\"\n");
        let root = parse(&source).unwrap();
        let top = Table::root(&source, &root, &["a", "b", "c"]).unwrap();
        assert_eq!(top.get("a").unwrap().string_content_start(), Some(5));
        assert_eq!(top.get("b").unwrap().string_content_start(), Some(15));
        assert_eq!(top.get("c").unwrap().string_content_start(), None);
    }
}
