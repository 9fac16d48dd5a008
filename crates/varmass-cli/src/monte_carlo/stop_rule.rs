//! `--until-sem OUTPUT=TARGET`: run until the standard error of the mean
//! of one output falls below a target, with `--samples` as the most. The
//! rule is checked after every [`CHECK_EVERY`] samples in index order (the
//! statistics of samples 0 to k − 1 at k = 100, 200, ...), so where the run
//! stops does not depend on the threads: the same seed stops at the same
//! sample and gives the same table.

use serde_json::{json, Value};
use varmass::dispersion::RunningMoments;

use crate::monte_carlo::columns::Cell;
use crate::monte_carlo::sample::SampleRow;

/// Samples between two checks of the rule.
pub const CHECK_EVERY: u64 = 100;

/// The rule as the command line gives it.
#[derive(Debug, Clone, PartialEq)]
pub struct StopRule {
    /// The output's name, as in `mc_summary.json` (`burnout.v`,
    /// `flight.apogee.height_m`).
    pub output: String,
    /// The standard error to reach, in the output's unit.
    pub target: f64,
}

impl StopRule {
    /// Reads `OUTPUT=TARGET` (TARGET > 0).
    pub fn parse(text: &str) -> Result<Self, String> {
        let (output, target) = text
            .rsplit_once('=')
            .ok_or_else(|| format!("`{text}` is not OUTPUT=TARGET (such as burnout.v=0.5)"))?;
        let output = output.trim();
        if output.is_empty() {
            return Err(format!("`{text}` names no output before `=`"));
        }
        match target.trim().parse::<f64>() {
            Ok(v) if v > 0.0 && v.is_finite() => Ok(Self {
                output: output.to_string(),
                target: v,
            }),
            _ => Err(format!(
                "the target `{target}` of `{text}` is not a positive number"
            )),
        }
    }
}

/// The rule at work: the running statistics of its output's column.
#[derive(Debug, Clone)]
pub struct StopCheck {
    rule: StopRule,
    column: usize,
    moments: RunningMoments,
    met: bool,
}

impl StopCheck {
    /// Watches `rule`, whose output is column `column` of the rows.
    pub fn new(rule: StopRule, column: usize) -> Self {
        Self {
            rule,
            column,
            moments: RunningMoments::default(),
            met: false,
        }
    }

    /// Takes the next row (in index order), the `completed`-th; true when
    /// the run should stop there.
    pub fn reached(&mut self, row: &SampleRow, completed: u64) -> bool {
        if row.failure.is_none() {
            if let Some(Cell::Number(v)) = row.outputs.get(self.column) {
                if !v.is_nan() {
                    self.moments.push(*v);
                }
            }
        }
        if completed % CHECK_EVERY == 0
            && self.moments.count() >= 2
            && self.moments.standard_error() < self.rule.target
        {
            self.met = true;
        }
        self.met
    }

    /// `mc_summary.json`'s `stop_rule`.
    pub fn facts(&self) -> Value {
        let error = self.moments.standard_error();
        json!({
            "output": self.rule.output,
            "standard_error_below": self.rule.target,
            "checked_every": CHECK_EVERY,
            "met": self.met,
            "standard_error": serde_json::Number::from_f64(error).map_or(Value::Null, Value::Number),
        })
    }

    /// One line on how the rule ended.
    pub fn note(&self, completed: u64) -> String {
        let error = crate::number::format_rounded(self.moments.standard_error(), 4);
        if self.met {
            format!(
                "stopped after {completed} samples: the standard error of `{}` is {error}, below {}",
                self.rule.output,
                crate::number::format_number(self.rule.target)
            )
        } else {
            format!(
                "the standard error of `{}` is {error} after {completed} samples, not below {}",
                self.rule.output,
                crate::number::format_number(self.rule.target)
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stop_rule_text_is_output_equals_positive_target() {
        let rule = StopRule::parse("flight.apogee.height_m=2.5").unwrap();
        assert_eq!(rule.output, "flight.apogee.height_m");
        assert_eq!(rule.target, 2.5);
        for bad in ["apogee", "=1", "x=0", "x=-1", "x=inf", "x=abc"] {
            assert!(StopRule::parse(bad).is_err(), "{bad}");
        }
    }
}
