//! The `[[dispersion]]` entries of a scenario file, read with their places:
//! the key each one draws (which must exist in the file), its distribution
//! and parameters, and an optional correlation with another entry.

use std::ops::Range;

use toml::de::DeValue;
use varmass::dispersion::{Correlation, Dispersion, Distribution, DistributionError};

use super::keys;
use crate::error::{did_you_mean, InputError};
use crate::number::format_number;
use crate::scenario::reader::{backquoted_list, quoted_list, Node, Result, Table};

/// The distributions an entry may name.
pub const DISTRIBUTIONS: &[&str] = &[
    "normal",
    "truncated_normal",
    "uniform",
    "triangular",
    "lognormal",
    "choice",
];

/// Keys of an entry, whatever its distribution.
const COMMON_KEYS: &[&str] = &["key", "distribution", "correlation"];

/// The parameters each distribution takes (beside [`COMMON_KEYS`]).
fn parameters_of(distribution: &str) -> &'static [&'static str] {
    match distribution {
        "normal" | "lognormal" => &["mean", "sd"],
        "truncated_normal" => &["mean", "sd", "low", "high"],
        "uniform" => &["low", "high"],
        "triangular" => &["low", "mode", "high"],
        _ => &["values", "weights"],
    }
}

/// Keys of `correlation = { ... }`.
const CORRELATION_KEYS: &[&str] = &["key", "coefficient"];

/// One entry, read and checked.
#[derive(Debug, Clone)]
pub struct Entry {
    /// The path of the value it draws, as the reader names it
    /// (`rocket.stages[0].dry_mass`).
    pub key: String,
    /// The place of that value in the file: where each sample writes its draw.
    pub target: Range<usize>,
    /// The distribution's name.
    pub distribution: &'static str,
    /// Its parameters in words, for the summary (`mean 2500, sd 25`).
    pub parameters: String,
    /// For a choice, its values (the distribution draws an index into them).
    pub choices: Option<Vec<Choice>>,
    /// Whether the drawn value is a number (false for a choice of strings).
    pub numeric: bool,
}

/// One value of a choice.
#[derive(Debug, Clone, PartialEq)]
pub struct Choice {
    /// Its TOML text as the entry's `values` writes it (so that an integer
    /// stays an integer and a string a string): what a sample writes.
    pub text: String,
    /// Its value in the table: the number, or the string's content.
    pub shown: String,
    /// The number, for a choice of numbers.
    pub number: Option<f64>,
}

/// The file's `[[dispersion]]`: its entries and the library's
/// [`Dispersion`] that draws them.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The entries, in file order.
    pub entries: Vec<Entry>,
    /// Their distributions and correlations.
    pub dispersion: Dispersion,
}

/// Reads `[[dispersion]]` from the top level of the file; `None` when the
/// file has none.
pub fn read(top: &Table<'_>) -> Result<Option<Plan>> {
    let Some(node) = top.get("dispersion") else {
        return Ok(None);
    };
    let items = match node.value {
        DeValue::Array(_) => node.array()?,
        _ => {
            return Err(node
                .error("`dispersion` must be an array of tables")
                .expected("`[[dispersion]]` sections, one per value drawn"))
        }
    };
    if items.is_empty() {
        return Err(node
            .error("`dispersion` has no entries")
            .expected("at least one `[[dispersion]]` with `key` and `distribution`"));
    }
    let mut entries: Vec<Entry> = Vec::new();
    let mut distributions = Vec::new();
    let mut pending: Vec<(usize, Node<'_>, f64, Node<'_>)> = Vec::new();
    for (index, item) in items.iter().enumerate() {
        let mut allowed: Vec<&str> = COMMON_KEYS.to_vec();
        allowed.extend(DISTRIBUTIONS.iter().flat_map(|d| parameters_of(d)));
        allowed.sort_unstable();
        allowed.dedup();
        let table = item.table(&allowed)?;
        let key_node = table.required(
            "key",
            "\"parameters.NAME\" (a dotted path to a value of this file)",
        )?;
        let key = key_node.string()?;
        let target = keys::find(top, key).map_err(|miss| {
            key_node
                .error(miss.message)
                .expected(miss.expected)
                .maybe_help(miss.help)
        })?;
        if let Some(earlier) = entries.iter().position(|e| e.key == target.path) {
            return Err(key_node
                .error(format!(
                    "`{}` is already drawn by dispersion entry {}",
                    target.path,
                    earlier + 1
                ))
                .expected("each value drawn by one entry"));
        }
        let distribution_node = table.required("distribution", &quoted_list(DISTRIBUTIONS))?;
        let name = distribution_node.choice(DISTRIBUTIONS)?;
        let distribution_name = DISTRIBUTIONS
            .iter()
            .copied()
            .find(|d| *d == name)
            .unwrap_or("normal");
        let own = parameters_of(distribution_name);
        for (key_name, key_span, _) in table.entries() {
            if !COMMON_KEYS.contains(&key_name) && !own.contains(&key_name) {
                let mut expected: Vec<&str> = COMMON_KEYS.to_vec();
                expected.extend(own);
                return Err(table
                    .source
                    .error(
                        key_span,
                        format!(
                            "`{key_name}` is not a parameter of a {distribution_name} distribution"
                        ),
                    )
                    .expected(format!("one of {}", backquoted_list(&expected))));
            }
        }
        let read = EntryReader {
            table: &table,
            target: &target,
            distribution: distribution_name,
        };
        let (distribution, parameters, choices) = read.distribution()?;
        let numeric = choices
            .as_ref()
            .is_none_or(|c| c.iter().all(|choice| choice.number.is_some()));
        if let Some(correlation) = table.get("correlation") {
            let ct = correlation.table(CORRELATION_KEYS)?;
            let other = ct.required("key", "the `key` of another dispersion entry")?;
            let coefficient = ct.required("coefficient", "a number in [-1, 1]")?;
            let value = coefficient.number()?;
            if !(-1.0..=1.0).contains(&value) {
                return Err(coefficient
                    .error(format!(
                        "the correlation coefficient must be in [-1, 1], got {}",
                        format_number(value)
                    ))
                    .expected("a number in [-1, 1]"));
            }
            if !distribution.is_continuous() {
                return Err(correlation
                    .error("a choice cannot be correlated")
                    .expected("a correlation between continuous distributions"));
            }
            pending.push((index, other, value, correlation.clone()));
        }
        entries.push(Entry {
            key: target.path.clone(),
            target: target.span.clone(),
            distribution: distribution_name,
            parameters,
            choices,
            numeric,
        });
        distributions.push(distribution);
    }
    let mut correlations = Vec::new();
    let mut paired = vec![false; entries.len()];
    for (index, other, coefficient, node) in pending {
        let name = other.string()?;
        let resolved = keys::find(top, name)
            .map(|n| n.path)
            .unwrap_or_else(|_| name.to_string());
        let Some(partner) = entries.iter().position(|e| e.key == resolved) else {
            let keys: Vec<&str> = entries.iter().map(|e| e.key.as_str()).collect();
            return Err(other
                .error(format!("no dispersion entry draws `{name}`"))
                .expected(format!(
                    "the key of another entry: {}",
                    backquoted_list(&keys)
                ))
                .maybe_help(did_you_mean(name, keys.iter().copied())));
        };
        if partner == index {
            return Err(other
                .error("an entry cannot be correlated with itself")
                .expected("the key of another entry"));
        }
        if !distributions[partner].is_continuous() {
            return Err(other
                .error(format!(
                    "`{resolved}` is a choice, which cannot be correlated"
                ))
                .expected("a correlation between continuous distributions"));
        }
        if paired[index] || paired[partner] {
            return Err(node
                .error("this entry, or its partner, is already in a correlation")
                .expected("each entry in at most one correlated pair"));
        }
        paired[index] = true;
        paired[partner] = true;
        correlations.push(Correlation {
            first: index,
            second: partner,
            coefficient,
        });
    }
    let dispersion = Dispersion::new(distributions, &correlations)
        .map_err(|e| node.error(format!("the dispersion is refused: {e}")))?;
    Ok(Some(Plan {
        entries,
        dispersion,
    }))
}

/// Reads one entry's distribution.
struct EntryReader<'t, 'a> {
    table: &'t Table<'a>,
    target: &'t Node<'a>,
    distribution: &'static str,
}

/// A distribution, its parameters in words, and a choice's values.
type Read = (Distribution, String, Option<Vec<Choice>>);

impl EntryReader<'_, '_> {
    /// The file's own value at the key, the default of `mean` and `mode`.
    fn file_value(&self, parameter: &str) -> Result<f64> {
        match self.target.value {
            DeValue::Integer(_) | DeValue::Float(_) => self.target.number(),
            _ => {
                let message = format!(
                    "`{}` holds {}, not a number: a {} distribution draws numbers",
                    self.target.path,
                    crate::scenario::reader::type_name(self.target.value),
                    self.distribution
                );
                let error = match self.table.get("key") {
                    Some(key) => key.error(message),
                    None => self.table.error(message),
                };
                Err(error.expected(format!(
                    "a key holding a number (a formula's value cannot be drawn: draw a parameter it uses), or `{parameter}` given"
                )))
            }
        }
    }

    fn number(&self, name: &str) -> Result<Option<f64>> {
        self.table.get(name).map(|n| n.number()).transpose()
    }

    fn required(&self, name: &str) -> Result<f64> {
        self.table.required(name, "a number")?.number()
    }

    /// Where a refusal of the library about `parameter` goes: its value, or
    /// the entry's key when it was left to its default.
    fn place(&self, parameter: &str) -> InputError {
        match self.table.get(parameter).or_else(|| self.table.get("key")) {
            Some(node) => node.error(String::new()),
            None => self.table.error(String::new()),
        }
    }

    fn refused(&self, error: DistributionError) -> InputError {
        let parameter = match &error {
            DistributionError::NotFinite { name, .. } => name,
            DistributionError::NegativeDeviation { .. } => "sd",
            DistributionError::EmptyRange { .. } => "high",
            DistributionError::BoundsExcludeMean { low, mean, .. } => {
                if mean < low {
                    "low"
                } else {
                    "high"
                }
            }
            DistributionError::ModeOutside { .. } => "mode",
            DistributionError::NonPositiveMean { .. } => "mean",
            DistributionError::EmptyChoice => "values",
            DistributionError::WeightCount { .. } | DistributionError::BadWeight { .. } => {
                "weights"
            }
        };
        let mut e = self.place(parameter);
        e.message = format!("in the dispersion of `{}`: {error}", self.target.path);
        e.expected = Some(match error {
            DistributionError::NegativeDeviation { .. } => "a standard deviation >= 0".into(),
            DistributionError::BoundsExcludeMean { .. } => "bounds with low <= mean <= high".into(),
            DistributionError::EmptyRange { .. } => "low < high".into(),
            DistributionError::ModeOutside { .. } => "low <= mode <= high".into(),
            _ => "valid parameters for the distribution".into(),
        });
        e
    }

    fn distribution(&self) -> Result<Read> {
        let n = format_number;
        let made = match self.distribution {
            "normal" | "lognormal" => {
                let mean = match self.number("mean")? {
                    Some(m) => m,
                    None => self.file_value("mean")?,
                };
                let sd = self.required("sd")?;
                let d = if self.distribution == "normal" {
                    Distribution::normal(mean, sd)
                } else {
                    Distribution::lognormal(mean, sd)
                };
                (d, format!("mean {}, sd {}", n(mean), n(sd)))
            }
            "truncated_normal" => {
                let mean = match self.number("mean")? {
                    Some(m) => m,
                    None => self.file_value("mean")?,
                };
                let sd = self.required("sd")?;
                let low = self.number("low")?;
                let high = self.number("high")?;
                if low.is_none() && high.is_none() {
                    return Err(self
                        .table
                        .error("a truncated normal needs `low`, `high` or both")
                        .expected("`low = <number>` and/or `high = <number>`"));
                }
                let (low, high) = (
                    low.unwrap_or(f64::NEG_INFINITY),
                    high.unwrap_or(f64::INFINITY),
                );
                (
                    Distribution::truncated_normal(mean, sd, low, high),
                    format!(
                        "mean {}, sd {}, in [{}, {}]",
                        n(mean),
                        n(sd),
                        n(low),
                        n(high)
                    ),
                )
            }
            "uniform" => {
                let (low, high) = (self.required("low")?, self.required("high")?);
                (
                    Distribution::uniform(low, high),
                    format!("[{}, {}]", n(low), n(high)),
                )
            }
            "triangular" => {
                let low = self.required("low")?;
                let mode = match self.number("mode")? {
                    Some(m) => m,
                    None => self.file_value("mode")?,
                };
                let high = self.required("high")?;
                (
                    Distribution::triangular(low, mode, high),
                    format!("[{}, {}], mode {}", n(low), n(high), n(mode)),
                )
            }
            _ => return self.choice(),
        };
        let (distribution, words) = made;
        Ok((distribution.map_err(|e| self.refused(e))?, words, None))
    }

    fn choice(&self) -> Result<Read> {
        let values_node = self.table.required("values", "[<value>, ...]")?;
        let items = values_node.array()?;
        let mut choices = Vec::new();
        let mut all_numbers = true;
        for item in &items {
            let text = item.source.slice(item.span.clone()).to_string();
            match item.value {
                DeValue::Integer(_) | DeValue::Float(_) => {
                    let v = item.number()?;
                    choices.push(Choice {
                        text,
                        shown: format_number(v),
                        number: Some(v),
                    });
                }
                DeValue::String(_) => {
                    all_numbers = false;
                    choices.push(Choice {
                        text,
                        shown: item.string()?.to_string(),
                        number: None,
                    });
                }
                _ => {
                    return Err(item
                        .error(format!(
                            "a choice's value must be a number or a string, found {}",
                            crate::scenario::reader::type_name(item.value)
                        ))
                        .expected("numbers or strings"))
                }
            }
        }
        let file_is_string = matches!(self.target.value, DeValue::String(_));
        if !all_numbers && !file_is_string {
            return Err(values_node
                .error(format!(
                    "`{}` holds a number, but this choice has strings",
                    self.target.path
                ))
                .expected("numbers, to replace a number"));
        }
        let weights = match self.table.get("weights") {
            Some(node) => Some(
                node.array()?
                    .iter()
                    .map(|w| w.number())
                    .collect::<Result<Vec<f64>>>()?,
            ),
            None => None,
        };
        // The distribution draws an index into the values.
        let indices: Vec<f64> = (0..choices.len()).map(|i| i as f64).collect();
        let shown: Vec<&str> = choices.iter().map(|c| c.shown.as_str()).collect();
        let words = match &weights {
            Some(w) => format!(
                "{} with weights {}",
                shown.join(", "),
                w.iter()
                    .map(|x| format_number(*x))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            None => shown.join(", "),
        };
        let distribution = Distribution::choice(indices, weights).map_err(|e| self.refused(e))?;
        Ok((distribution, words, Some(choices)))
    }
}
