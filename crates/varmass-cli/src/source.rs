//! A scenario file held in memory, with byte offsets turned into the
//! 1-based line and column that error messages show.

use std::ops::Range;
use std::path::{Path, PathBuf};

use crate::error::InputError;

/// The text of one input file and where it came from.
#[derive(Debug, Clone)]
pub struct Source {
    /// The path as the user gave it (shown in messages).
    pub path: PathBuf,
    /// The whole text.
    pub text: String,
    /// Byte offset of the start of every line.
    line_starts: Vec<usize>,
}

/// A line and column, both counted from 1; the column counts characters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Position {
    /// Line, from 1.
    pub line: usize,
    /// Column in characters, from 1.
    pub column: usize,
}

impl Source {
    /// Wraps `text`, read from `path`.
    pub fn new(path: impl Into<PathBuf>, text: String) -> Self {
        let line_starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        Self {
            path: path.into(),
            text,
            line_starts,
        }
    }

    /// Reads the file at `path`; an unreadable or non-UTF-8 file is bad input.
    pub fn read(path: &Path) -> Result<Self, InputError> {
        let bytes = std::fs::read(path).map_err(|e| {
            InputError::without_position(path, format!("cannot read the scenario file: {e}"))
        })?;
        let text = String::from_utf8(bytes).map_err(|e| {
            let offset = e.utf8_error().valid_up_to();
            let text = String::from_utf8_lossy(e.as_bytes()).into_owned();
            let source = Source::new(path, text);
            source.error(
                offset..offset,
                "the file is not valid UTF-8 text".to_string(),
            )
        })?;
        Ok(Self::new(path, text))
    }

    /// The line and column of byte `offset` (clamped to the text, and moved
    /// back to a character boundary).
    pub fn position(&self, offset: usize) -> Position {
        let mut offset = offset.min(self.text.len());
        while !self.text.is_char_boundary(offset) {
            offset -= 1;
        }
        let line_index = match self.line_starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i - 1,
        };
        let start = self.line_starts[line_index];
        Position {
            line: line_index + 1,
            column: self.text[start..offset].chars().count() + 1,
        }
    }

    /// The text of line `line` (from 1), without its line break.
    pub fn line_text(&self, line: usize) -> &str {
        let Some(&start) = self.line_starts.get(line.saturating_sub(1)) else {
            return "";
        };
        let end = self
            .line_starts
            .get(line)
            .copied()
            .unwrap_or(self.text.len());
        self.text[start..end].trim_end_matches(['\n', '\r'])
    }

    /// The source text of `span` (empty when out of range).
    pub fn slice(&self, span: Range<usize>) -> &str {
        self.text.get(span).unwrap_or("")
    }

    /// A bad-input error at `span`.
    pub fn error(&self, span: Range<usize>, message: String) -> InputError {
        let start = self.position(span.start);
        let width = if span.end > span.start {
            let end = self.position(span.end);
            if end.line == start.line {
                end.column - start.column
            } else {
                self.line_text(start.line).chars().count() + 1 - start.column
            }
        } else {
            1
        };
        InputError::at(self, start, width.max(1), message)
    }
}

/// What was parsed from input files, kept by their path and text (per
/// thread, in a `thread_local!`): every sample of a Monte Carlo reads the
/// same motor file and drag curves. A file is parsed again when its path
/// or its text is not one kept, so the result is always that of the text
/// read now; a file that does not parse is never kept (its error comes
/// again); at most `limit` files are kept.
pub struct KeptParses<T> {
    files: std::cell::RefCell<Vec<(Source, T)>>,
    limit: usize,
}

impl<T: Clone> KeptParses<T> {
    /// An empty store of at most `limit` files.
    pub const fn new(limit: usize) -> Self {
        Self {
            files: std::cell::RefCell::new(Vec::new()),
            limit,
        }
    }

    /// The parse of `source`: the one kept for its path and text, or
    /// `parse(&source)`, kept when it succeeds (in place of that path's
    /// earlier one).
    pub fn get_or_parse<E>(
        &self,
        source: &Source,
        parse: impl FnOnce(&Source) -> Result<T, E>,
    ) -> Result<T, E> {
        let kept = self
            .files
            .borrow()
            .iter()
            .find(|(kept, _)| kept.path == source.path && kept.text == source.text)
            .map(|(_, value)| value.clone());
        if let Some(value) = kept {
            return Ok(value);
        }
        let value = parse(source)?;
        let mut files = self.files.borrow_mut();
        files.retain(|(kept, _)| kept.path != source.path);
        if files.len() < self.limit {
            files.push((source.clone(), value.clone()));
        }
        Ok(value)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_count_lines_and_characters_from_one() {
        let s = Source::new("f.toml", "ab\nçd = 1\n\nx".to_string());
        assert_eq!(s.position(0), Position { line: 1, column: 1 });
        assert_eq!(s.position(3), Position { line: 2, column: 1 });
        // 'ç' is two bytes: offset 5 is the 'd'.
        assert_eq!(s.position(5), Position { line: 2, column: 2 });
        assert_eq!(s.position(12), Position { line: 4, column: 1 });
        assert_eq!(s.position(1000), Position { line: 4, column: 2 });
        assert_eq!(s.line_text(2), "çd = 1");
        assert_eq!(s.line_text(9), "");
    }
}
