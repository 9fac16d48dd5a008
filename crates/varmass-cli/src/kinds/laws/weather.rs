//! Weather-profile CSV files: the vertical profiles (height, pressure,
//! temperature, wind) that RocketPy builds from ERA5 reanalyses, as in
//! `data/weather/`, read into the library's
//! [`varmass::environment::AtmosphereProfile`].
//!
//! The format: lines starting with `#` are comments, blank lines are
//! skipped; the first other line is the header, which must name the
//! columns `height_asl_m`, `pressure_pa`, `temperature_k`,
//! `wind_u_east_mps` and `wind_v_north_mps` (in any order; other columns
//! are ignored); every further line is one node, comma-separated numbers.
//! Heights must increase strictly, pressures and temperatures be positive;
//! every problem is reported at its line and column of the CSV file.

use std::ops::Range;
use std::path::Path;

use varmass::environment::{AtmosphereProfile, ProfileNode};

use crate::error::InputError;
use crate::source::Source;

/// The columns a weather profile must have, in the order of [`ProfileNode`]'s fields.
pub const WEATHER_COLUMNS: [&str; 5] = [
    "height_asl_m",
    "pressure_pa",
    "temperature_k",
    "wind_u_east_mps",
    "wind_v_north_mps",
];

/// Most nodes a profile may have.
pub const MAX_WEATHER_ROWS: usize = 100_000;

/// The comma-separated fields of the line at byte `start` of `text`, as
/// byte ranges of the whole text, trimmed.
fn fields(text: &str, start: usize) -> Vec<Range<usize>> {
    let mut out = Vec::new();
    let mut at = start;
    for field in text[start..].split(',') {
        let lead = field.len() - field.trim_start().len();
        let trimmed = field.trim();
        out.push(at + lead..at + lead + trimmed.len());
        at += field.len() + 1;
    }
    out
}

/// Reads the profile in `path` (already resolved against the scenario's
/// folder; shown as given in messages).
pub fn read_weather_profile(path: &Path) -> Result<AtmosphereProfile, InputError> {
    let bytes = std::fs::read(path).map_err(|e| {
        InputError::without_position(path, format!("cannot read the weather profile: {e}"))
    })?;
    let text = String::from_utf8(bytes).map_err(|_| {
        InputError::without_position(path, "the weather profile is not UTF-8 text".to_string())
    })?;
    parse_weather_profile(&Source::new(path, text))
}

/// The weather-profile CSV named by the string `file`, relative to the
/// scenario's folder ([`super::file_path`]), read by
/// [`read_weather_profile`].
pub fn read_weather_file(
    file: &crate::scenario::reader::Node<'_>,
) -> crate::scenario::reader::Result<AtmosphereProfile> {
    let path = super::file_path(file, "weather profile", "a CSV file")?;
    read_weather_profile(&path)
}

/// Parses a weather profile held in `source`.
pub fn parse_weather_profile(source: &Source) -> Result<AtmosphereProfile, InputError> {
    let text = source.text.as_str();
    let mut columns: Option<[usize; 5]> = None;
    let mut header_width = 0;
    let mut nodes: Vec<ProfileNode> = Vec::new();
    let mut height_spans: Vec<Range<usize>> = Vec::new();
    let mut offset = 0;
    // The last line that is not a comment, where a short file is reported.
    let mut last_line = 0..0;
    for raw in text.split_inclusive('\n') {
        let start = offset;
        offset += raw.len();
        let line = raw.trim_end_matches(['\n', '\r']);
        let content = line.trim();
        if content.is_empty() || content.starts_with('#') {
            continue;
        }
        last_line = start..start + line.len();
        let spans = fields(&text[..start + line.len()], start);
        let Some(columns) = columns else {
            let names: Vec<&str> = spans.iter().map(|s| &text[s.clone()]).collect();
            let mut found = [0; 5];
            for (slot, wanted) in found.iter_mut().zip(WEATHER_COLUMNS) {
                *slot = names.iter().position(|n| *n == wanted).ok_or_else(|| {
                    source
                        .error(
                            start..start + line.len(),
                            format!("the header has no column `{wanted}`"),
                        )
                        .expected(format!("a header naming {}", WEATHER_COLUMNS.join(", ")))
                })?;
            }
            columns = Some(found);
            header_width = spans.len();
            continue;
        };
        if spans.len() != header_width {
            return Err(source.error(
                start..start + line.len(),
                format!(
                    "{} fields on this line; the header has {header_width}",
                    spans.len()
                ),
            ));
        }
        if nodes.len() == MAX_WEATHER_ROWS {
            return Err(source.error(
                start..start + line.len(),
                format!("more than {MAX_WEATHER_ROWS} rows"),
            ));
        }
        let mut values = [0.0; 5];
        for (value, (&column, name)) in values.iter_mut().zip(columns.iter().zip(WEATHER_COLUMNS)) {
            let span = spans[column].clone();
            let field = &text[span.clone()];
            *value = match field.parse::<f64>() {
                Ok(v) if v.is_finite() => v,
                _ => {
                    return Err(source
                        .error(span, format!("`{field}` is not a number ({name})"))
                        .expected("a finite number"))
                }
            };
            let must_be_positive = name == "pressure_pa" || name == "temperature_k";
            if must_be_positive && *value <= 0.0 {
                return Err(source
                    .error(span, format!("{name} must be positive, got {field}"))
                    .expected("a number > 0"));
            }
        }
        let height_span = spans[columns[0]].clone();
        if let Some(previous) = nodes.last() {
            if values[0] <= previous.height_m {
                return Err(source
                    .error(
                        height_span,
                        format!(
                            "the height {} m is not above the previous row's {} m",
                            values[0], previous.height_m
                        ),
                    )
                    .expected("heights that increase strictly from row to row"));
            }
        }
        height_spans.push(height_span);
        nodes.push(ProfileNode {
            height_m: values[0],
            pressure_pa: values[1],
            temperature_k: values[2],
            wind_east_m_s: values[3],
            wind_north_m_s: values[4],
        });
    }
    if columns.is_none() {
        return Err(source
            .error(
                text.len()..text.len(),
                "the file has no header line".to_string(),
            )
            .expected(format!("a header naming {}", WEATHER_COLUMNS.join(", "))));
    }
    if nodes.len() < 2 {
        return Err(source.error(
            last_line,
            format!("{} row(s) of data; a profile needs at least 2", nodes.len()),
        ));
    }
    // The checks above are the library's, so this does not fail; if it
    // did, the message still names the file.
    AtmosphereProfile::new(nodes)
        .map_err(|e| InputError::without_position(&source.path, e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<AtmosphereProfile, InputError> {
        parse_weather_profile(&Source::new("w.csv", text.to_string()))
    }

    const HEADER: &str =
        "# c\nheight_asl_m,pressure_pa,temperature_k,wind_u_east_mps,wind_v_north_mps\n";

    #[test]
    fn reads_rows_in_header_order() {
        let p = parse(&format!(
            "{HEADER}0,101325,288.15,1,2\n1000, 90000 ,280,3,4\n"
        ))
        .unwrap();
        assert_eq!(p.nodes().len(), 2);
        assert_eq!(p.nodes()[1].pressure_pa, 90000.0);
        assert_eq!(p.nodes()[1].wind_north_m_s, 4.0);
    }

    #[test]
    fn bad_field_is_at_its_column() {
        let e = parse(&format!("{HEADER}0,101325,288.15,1,2\n1000,9e4,-3,3,4\n")).unwrap_err();
        let at = e.position.unwrap();
        assert_eq!((at.line, at.column), (4, 10), "{e}");
        let e = parse(&format!("{HEADER}0,101325,288.15,1,2\n0,9e4,3,3,4\n")).unwrap_err();
        let at = e.position.unwrap();
        assert_eq!((at.line, at.column), (4, 1), "{e}");
        assert!(e.message.contains("not above"), "{e}");
    }
}
