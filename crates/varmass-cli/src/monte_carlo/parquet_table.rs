//! `samples.parquet` (cargo feature `parquet`): the table of `samples.csv`
//! ([`super::table`]) as Parquet, for pandas, Polars, DuckDB and pyarrow.
//!
//! The same columns in the same order with the same names (the CSV header's
//! labels, `apogee.t [s]`, so `pandas.read_parquet` and `pandas.read_csv`
//! give the same frame), and the same values: `sample` is UInt64; a numeric
//! column is Float64 (the numbers' own bits); a text column (`failure`,
//! `events`, `final.stop`, a choice among strings) is Utf8; a cell that is
//! empty in the CSV is null. Each field's metadata holds its `unit` (empty
//! for a column without one) and its `name` without the unit.
//!
//! Streamed like the CSV: the rows go into column builders, and every
//! [`group_rows`] rows the builders are written out as one row group
//! (Snappy-compressed) and emptied, so memory holds at most one group's
//! values (about 2^21 numbers, 16 MB) however many samples run.

use std::collections::HashMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;
use std::sync::Arc;

use anyhow::{Context as _, Result};
use arrow_array::builder::{Float64Builder, StringBuilder, UInt64Builder};
use arrow_array::{ArrayRef, RecordBatch};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use parquet::arrow::ArrowWriter;
use parquet::basic::Compression;
use parquet::file::properties::WriterProperties;
use parquet::schema::types::ColumnPath;

use crate::monte_carlo::columns::{Cell, Columns};
use crate::monte_carlo::report::InputColumn;
use crate::monte_carlo::sample::SampleRow;
use crate::number::write_number;
use crate::output::labelled;

/// The Parquet table's file name.
pub const PARQUET_FILE: &str = "samples.parquet";

/// Values held before a row group is written (2^21: 16 MB of numbers).
const GROUP_VALUES: usize = 1 << 21;

/// Rows of a row group for a table of `columns` columns: 2^21 values'
/// worth, between 1024 and 65 536 rows.
pub fn group_rows(columns: usize) -> usize {
    (GROUP_VALUES / columns.max(1)).clamp(1024, 1 << 16)
}

/// One column being filled.
enum Builder {
    Number(Float64Builder),
    Text(StringBuilder),
}

impl Builder {
    fn new(numeric: bool, capacity: usize) -> Self {
        if numeric {
            Builder::Number(Float64Builder::with_capacity(capacity))
        } else {
            Builder::Text(StringBuilder::new())
        }
    }

    /// Appends `cell`: a number in a text column is written as the CSV
    /// writes it, text in a numeric column is read as a number (else null).
    fn push(&mut self, cell: &Cell, scratch: &mut String) {
        match (self, cell) {
            (Builder::Number(b), Cell::Number(v)) => b.append_value(*v),
            (Builder::Number(b), Cell::Text(t)) => b.append_option(t.parse::<f64>().ok()),
            (Builder::Number(b), Cell::Empty) => b.append_null(),
            (Builder::Text(b), Cell::Text(t)) if !t.is_empty() => b.append_value(t),
            (Builder::Text(b), Cell::Number(v)) => {
                scratch.clear();
                write_number(scratch, *v);
                b.append_value(&*scratch);
            }
            (Builder::Text(b), _) => b.append_null(),
        }
    }

    fn finish(&mut self) -> ArrayRef {
        match self {
            Builder::Number(b) => Arc::new(b.finish()),
            Builder::Text(b) => Arc::new(b.finish()),
        }
    }
}

/// `samples.parquet` being written.
pub struct ParquetWriter {
    writer: ArrowWriter<BufWriter<File>>,
    schema: SchemaRef,
    sample: UInt64Builder,
    builders: Vec<Builder>,
    group_rows: usize,
    pending: usize,
    rows: u64,
    scratch: String,
}

impl std::fmt::Debug for ParquetWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ParquetWriter")
            .field("rows", &self.rows)
            .field("pending", &self.pending)
            .finish_non_exhaustive()
    }
}

fn field(name: &str, unit: &str, data_type: DataType, nullable: bool) -> Field {
    let metadata = HashMap::from([
        ("unit".to_string(), unit.to_string()),
        ("name".to_string(), name.to_string()),
    ]);
    Field::new(labelled(name, unit), data_type, nullable).with_metadata(metadata)
}

impl ParquetWriter {
    /// Creates `path` for a table of `inputs` and `columns`, written in row
    /// groups of [`group_rows`] rows.
    pub fn create(path: &Path, inputs: &[InputColumn], columns: &Columns) -> Result<Self> {
        let rows = group_rows(1 + inputs.len() + 1 + columns.len());
        Self::with_group_rows(path, inputs, columns, rows)
    }

    /// [`create`](Self::create) with row groups of `group_rows` rows.
    pub fn with_group_rows(
        path: &Path,
        inputs: &[InputColumn],
        columns: &Columns,
        group_rows: usize,
    ) -> Result<Self> {
        let group_rows = group_rows.max(1);
        let kind = |numeric: bool| {
            if numeric {
                DataType::Float64
            } else {
                DataType::Utf8
            }
        };
        let mut fields = vec![field("sample", "", DataType::UInt64, false)];
        let mut numeric = Vec::with_capacity(inputs.len() + 1 + columns.len());
        for input in inputs {
            fields.push(field(&input.key, "", kind(input.numeric), true));
            numeric.push(input.numeric);
        }
        fields.push(field("failure", "", DataType::Utf8, true));
        numeric.push(false);
        for ((name, unit), &is_number) in columns.list.iter().zip(&columns.numeric) {
            fields.push(field(name, unit, kind(is_number), true));
            numeric.push(is_number);
        }
        // Dictionary encoding for the text columns only: the numbers are
        // nearly all distinct, and a dictionary would only cost memory.
        let mut properties = WriterProperties::builder().set_dictionary_enabled(false);
        for f in fields.iter().filter(|f| *f.data_type() == DataType::Utf8) {
            properties = properties
                .set_column_dictionary_enabled(ColumnPath::new(vec![f.name().clone()]), true);
        }
        let schema = Arc::new(Schema::new(fields));
        let properties = properties
            .set_compression(Compression::SNAPPY)
            .set_max_row_group_row_count(Some(group_rows))
            .set_created_by(format!("varmass {}", env!("CARGO_PKG_VERSION")))
            .build();
        let file =
            File::create(path).with_context(|| format!("cannot write {}", path.display()))?;
        let writer = ArrowWriter::try_new(
            BufWriter::with_capacity(1 << 16, file),
            schema.clone(),
            Some(properties),
        )
        .with_context(|| format!("cannot write {}", path.display()))?;
        let capacity = group_rows.min(4096);
        Ok(Self {
            writer,
            schema,
            sample: UInt64Builder::with_capacity(capacity),
            builders: numeric
                .into_iter()
                .map(|n| Builder::new(n, capacity))
                .collect(),
            group_rows,
            pending: 0,
            rows: 0,
            scratch: String::new(),
        })
    }

    /// Adds one sample's row; writes a row group when one is full.
    pub fn row(&mut self, row: &SampleRow) -> Result<()> {
        self.sample.append_value(row.index);
        let failure = match &row.failure {
            Some(reason) => Cell::Text(reason.clone()),
            None => Cell::Empty,
        };
        let cells = row
            .inputs
            .iter()
            .chain(std::iter::once(&failure))
            .chain(&row.outputs);
        let mut count = 0;
        for (builder, cell) in self.builders.iter_mut().zip(cells) {
            builder.push(cell, &mut self.scratch);
            count += 1;
        }
        // A short row (it cannot be, from the runner or the merge): the
        // rest of its cells are null, so the columns keep one length.
        for builder in &mut self.builders[count..] {
            builder.push(&Cell::Empty, &mut self.scratch);
        }
        self.pending += 1;
        self.rows += 1;
        if self.pending >= self.group_rows {
            self.write_group()?;
        }
        Ok(())
    }

    /// Writes the rows held as one row group.
    fn write_group(&mut self) -> Result<()> {
        if self.pending == 0 {
            return Ok(());
        }
        let mut arrays: Vec<ArrayRef> = Vec::with_capacity(1 + self.builders.len());
        arrays.push(Arc::new(self.sample.finish()));
        arrays.extend(self.builders.iter_mut().map(Builder::finish));
        let batch = RecordBatch::try_new(self.schema.clone(), arrays)
            .context("cannot build a row group of samples.parquet")?;
        self.writer
            .write(&batch)
            .and_then(|()| self.writer.flush())
            .context("cannot write samples.parquet")?;
        self.pending = 0;
        Ok(())
    }

    /// Writes the last row group and the footer, syncs; the rows written.
    pub fn finish(mut self) -> Result<u64> {
        self.write_group()?;
        let inner = self
            .writer
            .into_inner()
            .context("cannot write samples.parquet")?;
        let file = inner
            .into_inner()
            .map_err(|e| e.into_error())
            .context("cannot write samples.parquet")?;
        file.sync_all().context("cannot write samples.parquet")?;
        Ok(self.rows)
    }
}
