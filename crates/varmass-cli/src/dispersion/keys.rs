//! The key of a `[[dispersion]]` entry: a dotted path to one value of the
//! scenario file (`parameters.c`, `rocket.stages[0].dry_mass`,
//! `rocket_flight.rail.inclination`, `rocket_flight.parachutes.0.cd_s`),
//! found in the parsed file with its span, so that a sample can write its
//! drawn value there. A path that leads nowhere is refused with the nearest
//! existing path suggested.

use toml::de::DeValue;

use crate::error::did_you_mean;
use crate::scenario::reader::{Node, Table};

/// Top-level tables whose values cannot be dispersed.
const NOT_DISPERSED: &[&str] = &["scenario", "dispersion"];

/// One step of a path.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Step<'k> {
    Key(&'k str),
    Index(usize),
}

/// Splits `key` into steps: `.`-separated names, each optionally followed
/// by `[i]` indices; a name of digits only is an index (into an array).
fn steps(key: &str) -> Option<Vec<Step<'_>>> {
    let mut out = Vec::new();
    for segment in key.split('.') {
        let (name, mut rest) = match segment.find('[') {
            Some(at) => (&segment[..at], &segment[at..]),
            None => (segment, ""),
        };
        if name.is_empty() && out.is_empty() {
            return None;
        }
        if !name.is_empty() {
            match name.parse::<usize>() {
                Ok(i) if name.bytes().all(|b| b.is_ascii_digit()) => out.push(Step::Index(i)),
                _ => out.push(Step::Key(name)),
            }
        }
        while !rest.is_empty() {
            let close = rest.find(']')?;
            let index = rest.get(1..close)?.parse::<usize>().ok()?;
            out.push(Step::Index(index));
            rest = &rest[close + 1..];
            if !rest.is_empty() && !rest.starts_with('[') {
                return None;
            }
        }
    }
    Some(out)
}

/// Why a key was not found: the message, what exists where the path
/// stopped, and a suggestion.
#[derive(Debug, Clone)]
pub struct Miss {
    /// What is wrong.
    pub message: String,
    /// What was expected there.
    pub expected: String,
    /// The nearest existing path, as "did you mean `...`?".
    pub help: Option<String>,
}

/// Every number or string of the file that a dispersion may name, by path
/// (not `[scenario]` nor `[[dispersion]]`).
pub fn leaves<'a>(top: &Table<'a>) -> Vec<Node<'a>> {
    let mut out = Vec::new();
    for (name, _, node) in top.entries() {
        if !NOT_DISPERSED.contains(&name) {
            collect(&node, &mut out);
        }
    }
    out
}

fn collect<'a>(node: &Node<'a>, out: &mut Vec<Node<'a>>) {
    match node.value {
        DeValue::Table(_) => {
            if let Ok(table) = node.open_table() {
                for (_, _, child) in table.entries() {
                    collect(&child, out);
                }
            }
        }
        DeValue::Array(_) => {
            if let Ok(items) = node.array() {
                for item in &items {
                    collect(item, out);
                }
            }
        }
        DeValue::Integer(_) | DeValue::Float(_) | DeValue::String(_) => out.push(node.clone()),
        DeValue::Boolean(_) | DeValue::Datetime(_) => {}
    }
}

/// The value at `key` in the file, or why there is none.
pub fn find<'a>(top: &Table<'a>, key: &str) -> Result<Node<'a>, Miss> {
    let all = leaves(top);
    let suggestion = || nearest(key, &all);
    let Some(path) = steps(key).filter(|s| !s.is_empty()) else {
        return Err(Miss {
            message: format!("`{key}` is not a dotted path"),
            expected: "a path such as `parameters.c`, `rocket.stages[0].dry_mass` or `rocket_flight.parachutes.0.cd_s`".into(),
            help: suggestion(),
        });
    };
    if let Step::Key(first) = path[0] {
        if NOT_DISPERSED.contains(&first) {
            return Err(Miss {
                message: format!("values of [{first}] cannot be dispersed"),
                expected: "a path into the scenario's parameters or its kind's section".into(),
                help: suggestion(),
            });
        }
    }
    let mut current: Option<Node<'a>> = None;
    for step in &path {
        let next = match (&current, step) {
            (None, Step::Key(name)) => top.get(name),
            (Some(node), Step::Key(name)) => match node.value {
                DeValue::Table(_) => node.open_table().ok().and_then(|t| t.get(name)),
                _ => None,
            },
            (Some(node), Step::Index(i)) => match node.value {
                DeValue::Array(_) => node.array().ok().and_then(|items| items.get(*i).cloned()),
                _ => None,
            },
            (None, Step::Index(_)) => None,
        };
        match next {
            Some(node) => current = Some(node),
            None => {
                let (place, known) = match &current {
                    None => ("the file".to_string(), top_keys(top)),
                    Some(node) => (format!("`{}`", node.path), children(node)),
                };
                return Err(Miss {
                    message: format!("no value `{key}` in this file"),
                    expected: if known.is_empty() {
                        format!("a path to a value of the file ({place} holds none here)")
                    } else {
                        format!(
                            "a path to a value of the file; {place} holds {}",
                            known.join(", ")
                        )
                    },
                    help: suggestion(),
                });
            }
        }
    }
    current.ok_or_else(|| Miss {
        message: format!("no value `{key}` in this file"),
        expected: "a path to a value of the file".into(),
        help: suggestion(),
    })
}

/// What a table or array holds, for a message: `a`, `b`, ... (at most 12).
fn children(node: &Node<'_>) -> Vec<String> {
    let names: Vec<String> = match node.value {
        DeValue::Table(_) => node
            .open_table()
            .map(|t| {
                t.entries()
                    .iter()
                    .map(|(k, _, _)| format!("`{k}`"))
                    .collect()
            })
            .unwrap_or_default(),
        DeValue::Array(items) => (0..items.len()).map(|i| format!("[{i}]")).collect(),
        _ => Vec::new(),
    };
    shorten(names)
}

fn top_keys(top: &Table<'_>) -> Vec<String> {
    shorten(
        top.entries()
            .iter()
            .filter(|(k, _, _)| !NOT_DISPERSED.contains(k))
            .map(|(k, _, _)| format!("`{k}`"))
            .collect(),
    )
}

fn shorten(mut names: Vec<String>) -> Vec<String> {
    if names.len() > 12 {
        names.truncate(12);
        names.push("…".into());
    }
    names
}

/// The existing path nearest `key`: a path ending in the same name if there
/// is one (the closest of those), else a likely typo of a whole path.
fn nearest(key: &str, all: &[Node<'_>]) -> Option<String> {
    let last = key.rsplit('.').next().unwrap_or(key);
    let last = last.split('[').next().unwrap_or(last);
    let same_name: Vec<&str> = all
        .iter()
        .map(|n| n.path.as_str())
        .filter(|p| {
            let end = p.rsplit('.').next().unwrap_or(p);
            end.split('[').next() == Some(last)
        })
        .collect();
    if let Some(best) = same_name
        .iter()
        .min_by(|a, b| strsim::jaro_winkler(key, b).total_cmp(&strsim::jaro_winkler(key, a)))
    {
        if *best != key {
            return Some(format!("did you mean `{best}`?"));
        }
    }
    did_you_mean(key, all.iter().map(|n| n.path.as_str()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::reader::parse;
    use crate::source::Source;

    fn with_top<T>(text: &str, f: impl FnOnce(&Table<'_>) -> T) -> T {
        let source = Source::new("s.toml", text.to_string());
        let root = parse(&source).unwrap();
        let top = Table::root(
            &source,
            &root,
            &["scenario", "parameters", "rocket", "dispersion"],
        )
        .unwrap();
        f(&top)
    }

    #[test]
    fn paths_reach_tables_arrays_and_inline_tables() {
        let text = "[parameters]\nc = 2500.0\n[rocket]\nrail = { inclination = 85 }\n\
                    [[rocket.stages]]\ndry_mass = 250.0\n[[rocket.stages]]\ndry_mass = 50.0\n";
        with_top(text, |top| {
            let node = find(top, "parameters.c").unwrap();
            assert_eq!(node.number().unwrap(), 2500.0);
            let node = find(top, "rocket.stages[1].dry_mass").unwrap();
            assert_eq!(node.number().unwrap(), 50.0);
            assert_eq!(node.path, "rocket.stages[1].dry_mass");
            let node = find(top, "rocket.stages.0.dry_mass").unwrap();
            assert_eq!(node.number().unwrap(), 250.0);
            let node = find(top, "rocket.rail.inclination").unwrap();
            assert_eq!(&text[node.span.clone()], "85");
        });
    }

    #[test]
    fn a_missing_key_suggests_the_nearest() {
        let text = "[parameters]\nc = 2500.0\n[[rocket.stages]]\nexhaust_speed = 2000.0\n";
        with_top(text, |top| {
            let miss = find(top, "rocket.exhaust_speed").unwrap_err();
            assert_eq!(
                miss.help.as_deref(),
                Some("did you mean `rocket.stages[0].exhaust_speed`?")
            );
            let miss = find(top, "parameters.cc").unwrap_err();
            assert_eq!(miss.help.as_deref(), Some("did you mean `parameters.c`?"));
            assert!(miss.expected.contains("`c`"), "{}", miss.expected);
            assert!(find(top, "scenario.name").is_err());
            assert!(find(top, "rocket.stages[3].exhaust_speed").is_err());
            assert!(find(top, "rocket.stages[x]").is_err());
        });
    }
}
