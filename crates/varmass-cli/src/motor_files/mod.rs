//! Motor files read as they are: RASP `.eng` ([`eng`]), RockSim `.rse`
//! ([`rse`]) and RocketPy's two-column thrust CSVs ([`csv`]), into the
//! library's [`ThrustCurve`] and what the file says about the motor
//! ([`MotorFile`]). Every problem is an [`InputError`] at its file, line and
//! column, saying what was expected.
//!
//! Where the points come from, and RocketPy's rules (theory §9.1):
//! - `.eng`: RocketPy always puts a (0, 0) point first; varmass does the same
//!   when the file's first time is after 0, and leaves a file that starts
//!   at t = 0 as it is (RocketPy would then hold two points at t = 0).
//! - `.rse`: the `<eng-data t="" f=""/>` points as they are (RocketPy too).
//! - CSV: the rows as they are; thrust is zero before the first row and
//!   after the last (Defiance's curve starts at 0.1 s and ends at 502 N).

pub mod csv;
pub mod eng;
pub mod rse;

use std::path::Path;

use varmass::motor::ThrustCurve;

use crate::error::InputError;
use crate::source::{KeptParses, Source};

/// The formats read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MotorFormat {
    /// RASP `.eng` (text: `;` comments, a header line, `t F` lines).
    Eng,
    /// RockSim `.rse` (XML).
    Rse,
    /// Two columns, time s and thrust N, with an optional header line.
    Csv,
}

impl MotorFormat {
    /// The format's name for people.
    pub fn name(self) -> &'static str {
        match self {
            Self::Eng => "RASP .eng",
            Self::Rse => "RockSim .rse",
            Self::Csv => "CSV",
        }
    }

    /// The format of `path`, from its extension (any case).
    pub fn of(path: &Path) -> Option<Self> {
        let extension = path.extension()?.to_str()?.to_ascii_lowercase();
        match extension.as_str() {
            "eng" => Some(Self::Eng),
            "rse" => Some(Self::Rse),
            "csv" => Some(Self::Csv),
            _ => None,
        }
    }
}

/// A motor file's contents.
#[derive(Debug, Clone, PartialEq)]
pub struct MotorFile {
    /// Which format it was.
    pub format: MotorFormat,
    /// The motor's designation (`M1670-BS`), when the file names it.
    pub designation: Option<String>,
    /// The maker (`CTI`, `Cesaroni`), when given.
    pub maker: Option<String>,
    /// Case diameter, m.
    pub diameter_m: Option<f64>,
    /// Case length, m.
    pub length_m: Option<f64>,
    /// The delays as written (`6-10-14-18`, `0`, `P`).
    pub delays: Option<String>,
    /// Propellant mass from the header, kg.
    pub propellant_mass_kg: Option<f64>,
    /// Loaded mass from the header, kg.
    pub total_mass_kg: Option<f64>,
    /// The thrust curve.
    pub curve: ThrustCurve,
    /// Whether a (0, 0) point was put first (RocketPy's rule for `.eng`).
    pub zero_prepended: bool,
    /// Rows that repeated the row before exactly (time and thrust), dropped.
    pub repeats_dropped: usize,
}

/// Reads the motor file at `path`, its format from its extension.
pub fn read(path: &Path) -> Result<MotorFile, InputError> {
    let Some(format) = MotorFormat::of(path) else {
        return Err(
            InputError::without_position(path, "unknown kind of motor file".into()).expected(
                "a file ending in .eng (RASP), .rse (RockSim) or .csv (time s, thrust N)",
            ),
        );
    };
    let bytes = std::fs::read(path).map_err(|e| {
        InputError::without_position(path, format!("cannot read the motor file: {e}"))
    })?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        let source = Source::new(path, String::from_utf8_lossy(e.as_bytes()).into_owned());
        source.error(offset..offset, "the file is not valid UTF-8 text".into())
    })?;
    let source = Source::new(path, text);
    READ.with(|kept| kept.get_or_parse(&source, |source| parse(source, format)))
}

thread_local! {
    /// The motor files parsed on this thread (at most 8), by path and text
    /// ([`KeptParses`]).
    static READ: KeptParses<MotorFile> = const { KeptParses::new(8) };
}

/// Parses `source` as a motor file of `format`.
pub fn parse(source: &Source, format: MotorFormat) -> Result<MotorFile, InputError> {
    match format {
        MotorFormat::Eng => eng::parse(source),
        MotorFormat::Rse => rse::parse(source),
        MotorFormat::Csv => csv::parse(source),
    }
}

/// A number of a motor file: a decimal literal (`1.5`, `.0377`, `2e3`),
/// finite; "inf" and "nan" are refused.
pub fn parse_number(text: &str) -> Option<f64> {
    let plain = text
        .chars()
        .all(|c| c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e' | 'E'));
    let value: f64 = text.parse().ok()?;
    (plain && value.is_finite()).then_some(value)
}

/// The words of `line` (which starts at byte `offset` of the file) split on
/// whitespace, each with its byte range in the file.
pub fn words(line: &str, offset: usize) -> Vec<(&str, std::ops::Range<usize>)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, c) in line
        .char_indices()
        .chain(std::iter::once((line.len(), ' ')))
    {
        match (c.is_whitespace(), start) {
            (true, Some(s)) => {
                out.push((&line[s..i], offset + s..offset + i));
                start = None;
            }
            (false, None) => start = Some(i),
            _ => {}
        }
    }
    out
}

/// Collects checked points: each time after the one before, each thrust
/// >= 0. `time` and `thrust` carry the value and its byte range.
#[derive(Debug, Default)]
pub struct Points {
    /// Times, s.
    pub times_s: Vec<f64>,
    /// Thrusts, N.
    pub thrust_n: Vec<f64>,
    /// Exact repeats of the point before, dropped.
    pub repeats_dropped: usize,
}

impl Points {
    /// Adds a point, refusing a time not after the last one (an exact
    /// repeat of the last point, time and thrust, is dropped instead) and a
    /// negative thrust.
    pub fn push(
        &mut self,
        source: &Source,
        time: (f64, std::ops::Range<usize>),
        thrust: (f64, std::ops::Range<usize>),
    ) -> Result<(), InputError> {
        if time.0 < 0.0 {
            return Err(source
                .error(time.1, format!("negative time {} s", time.0))
                .expected("a time >= 0 s after ignition"));
        }
        if let (Some(&last), Some(&last_thrust)) = (self.times_s.last(), self.thrust_n.last()) {
            if time.0 == last && thrust.0 == last_thrust {
                // An exact repeat of the point before (Defiance's CSV has
                // one at 1.015 s): harmless, dropped.
                self.repeats_dropped += 1;
                return Ok(());
            }
            if time.0 <= last {
                return Err(source
                    .error(
                        time.1,
                        format!(
                            "time {} s is not after the time before it, {last} s",
                            time.0
                        ),
                    )
                    .expected("strictly increasing times"));
            }
        }
        if thrust.0 < 0.0 {
            return Err(source
                .error(thrust.1, format!("negative thrust {} N", thrust.0))
                .expected("a thrust >= 0 N"));
        }
        self.times_s.push(time.0);
        self.thrust_n.push(thrust.0);
        Ok(())
    }

    /// The curve, with (0, 0) first when `prepend_zero` and the first time
    /// is after 0; `end` is where an error about the whole curve (no points,
    /// no impulse) is placed. Returns the curve, whether (0, 0) was added and
    /// how many repeated points were dropped.
    pub fn into_curve(
        mut self,
        source: &Source,
        prepend_zero: bool,
        end: std::ops::Range<usize>,
    ) -> Result<(ThrustCurve, bool, usize), InputError> {
        if self.times_s.is_empty() {
            return Err(source
                .error(end, "the file has no thrust points".into())
                .expected("lines of time s and thrust N"));
        }
        let repeats = self.repeats_dropped;
        let prepended = prepend_zero && self.times_s[0] > 0.0;
        if prepended {
            self.times_s.insert(0, 0.0);
            self.thrust_n.insert(0, 0.0);
        }
        if self.times_s.len() < 2 {
            return Err(source
                .error(end, "the file has only one thrust point".into())
                .expected("two points or more"));
        }
        ThrustCurve::new(self.times_s, self.thrust_n)
            .map(|curve| (curve, prepended, repeats))
            .map_err(|e| source.error(end, format!("not a thrust curve: {e}")))
    }
}
