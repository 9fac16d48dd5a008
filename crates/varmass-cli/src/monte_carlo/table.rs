//! `samples.csv`: one row per sample in index order, streamed to disk as
//! the rows arrive (only a buffered writer is held). Columns: `sample`,
//! the value drawn for each entry (named by its key), `failure` (the
//! reason, empty for a sample that ran), then the outputs of
//! [`columns`](super::columns) with their units (`apogee.t [s]`). Numbers
//! have every digit (shortest round-trip); a cell with a comma, a quote or
//! a line break is quoted.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

use crate::dispersion::Entry;
use crate::monte_carlo::columns::{Cell, Columns};
use crate::monte_carlo::sample::SampleRow;
use crate::number::write_number;
use crate::output::labelled;

/// The table's file name.
pub const SAMPLES_FILE: &str = "samples.csv";

/// `samples.csv` being written.
#[derive(Debug)]
pub struct TableWriter {
    writer: BufWriter<File>,
    line: String,
    rows: u64,
}

/// Appends `text` to `line` as a CSV cell.
fn push_text(line: &mut String, text: &str) {
    if text.contains([',', '"', '\n', '\r']) {
        line.push('"');
        line.push_str(&text.replace('"', "\"\""));
        line.push('"');
    } else {
        line.push_str(text);
    }
}

fn push_cell(line: &mut String, cell: &Cell) {
    match cell {
        Cell::Empty => {}
        Cell::Number(v) => write_number(line, *v),
        Cell::Text(t) => push_text(line, t),
    }
}

impl TableWriter {
    /// Creates `path` with the header.
    pub fn create(path: &Path, entries: &[Entry], columns: &Columns) -> io::Result<Self> {
        let mut writer = BufWriter::with_capacity(1 << 16, File::create(path)?);
        let mut header = String::from("sample");
        for entry in entries {
            header.push(',');
            push_text(&mut header, &entry.key);
        }
        header.push_str(",failure");
        for (name, unit) in &columns.list {
            header.push(',');
            push_text(&mut header, &labelled(name, unit));
        }
        header.push('\n');
        writer.write_all(header.as_bytes())?;
        Ok(Self {
            writer,
            line: String::with_capacity(4096),
            rows: 0,
        })
    }

    /// Writes one sample's row.
    pub fn row(&mut self, row: &SampleRow) -> io::Result<()> {
        self.line.clear();
        self.line.push_str(&row.index.to_string());
        for cell in &row.inputs {
            self.line.push(',');
            push_cell(&mut self.line, cell);
        }
        self.line.push(',');
        if let Some(reason) = &row.failure {
            push_text(&mut self.line, reason);
        }
        for cell in &row.outputs {
            self.line.push(',');
            push_cell(&mut self.line, cell);
        }
        self.line.push('\n');
        self.writer.write_all(self.line.as_bytes())?;
        self.rows += 1;
        Ok(())
    }

    /// Flushes and syncs; the number of rows written.
    pub fn finish(mut self) -> io::Result<u64> {
        self.writer.flush()?;
        self.writer.get_ref().sync_all()?;
        Ok(self.rows)
    }
}
