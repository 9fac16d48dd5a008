//! The cargo feature `parquet`: `varmass mc --out DIR` writes
//! `samples.parquet` beside `samples.csv`. Read back with the parquet
//! crate's reader it is the CSV cell for cell (numbers to their bits, an
//! empty cell null), for `mc-tsiolkovsky` and for a run with failures;
//! every field carries its unit; merged shards give the single run's file,
//! byte for byte;
//! the rows go out in row groups of a bounded size as they arrive; a second
//! run replaces the folder.
//!
//! `cargo test --release -p varmass-cli --features parquet --test suite mc_parquet`.

use std::fs::{self, File};
use std::path::Path;

use arrow_array::cast::AsArray;
use arrow_array::types::{Float64Type, UInt64Type};
use arrow_array::Array;
use arrow_schema::DataType;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use varmass_cli::monte_carlo::columns::{Cell, Columns};
use varmass_cli::monte_carlo::parquet_table::{group_rows, ParquetWriter};
use varmass_cli::monte_carlo::report::InputColumn;
use varmass_cli::monte_carlo::sample::SampleRow;

use crate::common::{example, scratch, varmass_in};

/// One cell as read from either file: null/empty, a number's bits, text.
#[derive(Debug, Clone, PartialEq)]
enum Read {
    Null,
    Bits(u64),
    Text(String),
}

/// A table read back: field names, units (from the field metadata, Parquet
/// only), row-group sizes (Parquet only), rows.
struct Table {
    names: Vec<String>,
    units: Vec<String>,
    groups: Vec<i64>,
    rows: Vec<Vec<Read>>,
}

/// The CSV cells of `text` (quoted cells may hold commas and quotes).
fn csv_records(text: &str) -> Vec<Vec<String>> {
    let mut records = Vec::new();
    let mut record = Vec::new();
    let mut cell = String::new();
    let mut quoted = false;
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                cell.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            ',' if !quoted => record.push(std::mem::take(&mut cell)),
            '\n' if !quoted => {
                record.push(std::mem::take(&mut cell));
                records.push(std::mem::take(&mut record));
            }
            _ => cell.push(c),
        }
    }
    records
}

/// `samples.csv` read with the types of the Parquet file's fields.
fn read_csv(path: &Path, types: &[DataType]) -> Table {
    let mut records = csv_records(&fs::read_to_string(path).unwrap());
    let names = records.remove(0);
    assert_eq!(names.len(), types.len(), "{names:?}");
    let rows = records
        .iter()
        .map(|record| {
            assert_eq!(record.len(), types.len());
            record
                .iter()
                .zip(types)
                .map(|(text, t)| match t {
                    _ if text.is_empty() => Read::Null,
                    DataType::Float64 => Read::Bits(text.parse::<f64>().unwrap().to_bits()),
                    DataType::UInt64 => Read::Bits(text.parse::<u64>().unwrap()),
                    _ => Read::Text(text.clone()),
                })
                .collect()
        })
        .collect();
    Table {
        names,
        units: Vec::new(),
        groups: Vec::new(),
        rows,
    }
}

/// `samples.parquet` read with the parquet crate's arrow reader; its types.
fn read_parquet(path: &Path) -> (Table, Vec<DataType>) {
    let builder = ParquetRecordBatchReaderBuilder::try_new(File::open(path).unwrap()).unwrap();
    let groups = builder
        .metadata()
        .row_groups()
        .iter()
        .map(|g| g.num_rows())
        .collect();
    let schema = builder.schema().clone();
    let names = schema.fields().iter().map(|f| f.name().clone()).collect();
    let units = schema
        .fields()
        .iter()
        .map(|f| f.metadata().get("unit").cloned().expect("a unit"))
        .collect();
    let types: Vec<DataType> = schema
        .fields()
        .iter()
        .map(|f| f.data_type().clone())
        .collect();
    let mut rows = Vec::new();
    for batch in builder.build().unwrap() {
        let batch = batch.unwrap();
        for r in 0..batch.num_rows() {
            let row = batch
                .columns()
                .iter()
                .map(|column| match column.data_type() {
                    _ if column.is_null(r) => Read::Null,
                    DataType::Float64 => {
                        Read::Bits(column.as_primitive::<Float64Type>().value(r).to_bits())
                    }
                    DataType::UInt64 => Read::Bits(column.as_primitive::<UInt64Type>().value(r)),
                    DataType::Utf8 => Read::Text(column.as_string::<i32>().value(r).to_string()),
                    other => panic!("a column of type {other}"),
                })
                .collect();
            rows.push(row);
        }
    }
    let table = Table {
        names,
        units,
        groups,
        rows,
    };
    (table, types)
}

/// Reads both tables of `out` and checks they are equal, cell for cell.
fn same_tables(out: &Path) -> Table {
    let (parquet, types) = read_parquet(&out.join("samples.parquet"));
    let csv = read_csv(&out.join("samples.csv"), &types);
    assert_eq!(parquet.names, csv.names);
    assert_eq!(parquet.rows.len(), csv.rows.len());
    for (k, (p, c)) in parquet.rows.iter().zip(&csv.rows).enumerate() {
        assert_eq!(p, c, "row {k}");
    }
    parquet
}

fn mc(dir: &Path, file: &str, args: &[&str]) {
    let mut all = vec!["mc", file];
    all.extend_from_slice(args);
    let ran = varmass_in(dir, &all);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
}

#[test]
fn mc_parquet_equals_samples_csv_cell_for_cell_with_units_in_the_metadata() {
    let dir = scratch("parquet-tsiolkovsky");
    let file = example("mc-tsiolkovsky");
    let args = ["--samples", "500", "--seed", "5", "--out", "out"];
    mc(&dir, file.to_str().unwrap(), &args);
    // A second run replaces the folder, samples.parquet and all.
    mc(&dir, file.to_str().unwrap(), &args);
    let table = same_tables(&dir.join("out"));
    assert_eq!(table.rows.len(), 500);
    assert_eq!(table.groups, vec![500]);
    assert_eq!(table.names[0], "sample");
    let unit = |name: &str| {
        let i = table.names.iter().position(|n| n == name).unwrap();
        table.units[i].as_str()
    };
    assert_eq!(unit("burnout.v [m/s]"), "m/s");
    assert_eq!(unit("burnout.t [s]"), "s");
    assert_eq!(unit("failure"), "");
    // Every labelled name carries its unit in the metadata.
    for (name, unit) in table.names.iter().zip(&table.units) {
        match name.rsplit_once(" [") {
            Some((_, rest)) => assert_eq!(format!("{unit}]"), rest, "{name}"),
            None => assert_eq!(unit, "", "{name}"),
        }
    }
}

#[test]
fn mc_parquet_with_failures_has_their_reasons_and_null_outputs() {
    let dir = scratch("parquet-failing");
    let text = fs::read_to_string(example("mc-tsiolkovsky")).unwrap()
        + "\n[[dispersion]]\nkey = \"parameters.dry\"\ndistribution = \"normal\"\nsd = 400.0\n";
    fs::write(dir.join("s.toml"), text).unwrap();
    mc(&dir, "s.toml", &["--samples", "200", "--out", "out"]);
    let table = same_tables(&dir.join("out"));
    let at = |name: &str| table.names.iter().position(|n| n == name).unwrap();
    let (failure, speed) = (at("failure"), at("burnout.v [m/s]"));
    let failed: Vec<&Vec<Read>> = table
        .rows
        .iter()
        .filter(|row| row[failure] != Read::Null)
        .collect();
    assert!(failed.len() > 10 && failed.len() < 190, "{}", failed.len());
    for row in failed {
        assert!(matches!(&row[failure], Read::Text(t) if t.starts_with("bad input: ")));
        assert_eq!(row[speed], Read::Null);
    }
}

#[test]
fn mc_merge_writes_the_single_runs_parquet_from_the_shards() {
    let dir = scratch("parquet-merge");
    let file = example("mc-tsiolkovsky");
    let file = file.to_str().unwrap();
    let common = ["--samples", "300", "--seed", "9"];
    mc(&dir, file, &[&common[..], &["--out", "single"]].concat());
    for k in 1..=3 {
        let shard = format!("{k}/3");
        let out = format!("p{k}");
        mc(
            &dir,
            file,
            &[&common[..], &["--shard", &shard, "--out", &out]].concat(),
        );
    }
    let ran = varmass_in(&dir, &["mc-merge", "p1", "p2", "p3", "--out", "merged"]);
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let merged = same_tables(&dir.join("merged"));
    let (single, _) = read_parquet(&dir.join("single/samples.parquet"));
    assert_eq!(merged.names, single.names);
    assert_eq!(merged.units, single.units);
    assert_eq!(merged.rows, single.rows);
    // The same rows through the same writer: the same bytes.
    let bytes = |folder: &str| fs::read(dir.join(folder).join("samples.parquet")).unwrap();
    assert!(bytes("merged") == bytes("single"));
}

#[test]
fn parquet_rows_go_out_in_row_groups_of_a_bounded_size() {
    // About 2^21 values a group: a wide table has short groups.
    assert_eq!(group_rows(10), 65_536);
    assert_eq!(group_rows(370), (1 << 21) / 370);
    assert_eq!(group_rows(100_000), 1024);
    let dir = scratch("parquet-groups");
    let path = dir.join("samples.parquet");
    let inputs = vec![InputColumn {
        key: "w".into(),
        distribution: "normal".into(),
        parameters: String::new(),
        numeric: true,
    }];
    let columns = Columns::from_nominal(&[
        ("events".into(), String::new(), Cell::Text(String::new())),
        ("final.t".into(), "s".into(), Cell::Number(0.0)),
    ]);
    let mut writer = ParquetWriter::with_group_rows(&path, &inputs, &columns, 100).unwrap();
    for index in 0..250u64 {
        let x = index as f64 / 7.0;
        writer
            .row(&SampleRow {
                index,
                inputs: vec![Cell::Number(x)],
                failure: (index % 50 == 3).then(|| "a, \"reason\"".to_string()),
                outputs: vec![Cell::Text("burnout".into()), Cell::Number(x.sqrt())],
                unlisted: Vec::new(),
            })
            .unwrap();
    }
    assert_eq!(writer.finish().unwrap(), 250);
    let (table, _) = read_parquet(&path);
    assert_eq!(table.groups, vec![100, 100, 50]);
    assert_eq!(
        table.names,
        ["sample", "w", "failure", "events", "final.t [s]"]
    );
    for (index, row) in table.rows.iter().enumerate() {
        let x = index as f64 / 7.0;
        let failure = match index % 50 {
            3 => Read::Text("a, \"reason\"".into()),
            _ => Read::Null,
        };
        let expected = vec![
            Read::Bits(index as u64),
            Read::Bits(x.to_bits()),
            failure,
            Read::Text("burnout".into()),
            Read::Bits(x.sqrt().to_bits()),
        ];
        assert_eq!(*row, expected, "row {index}");
    }
}
