//! The values of the table's numeric columns, kept for the statistics
//! (exact percentiles need every value): in memory up to [`HELD`] values in
//! all, then each column's values appended to its own file in a temporary
//! folder, so that a run of millions of samples holds one column at a time
//! when the statistics are computed, not the whole table. The folder is
//! removed when the store is dropped.

use std::fs::{self, File};
use std::io::{self, BufReader, BufWriter, Read, Write};
use std::path::PathBuf;

/// Values held in memory, over all columns, before they go to files.
pub const HELD: usize = 1 << 18;

/// Each column's values, in the order pushed.
#[derive(Debug)]
pub struct ColumnStore {
    buffers: Vec<Vec<f64>>,
    held: usize,
    spill: Option<Spill>,
}

/// The temporary folder and one file per column.
#[derive(Debug)]
struct Spill {
    folder: PathBuf,
    files: Vec<BufWriter<File>>,
}

impl Drop for Spill {
    fn drop(&mut self) {
        self.files.clear();
        let _ = fs::remove_dir_all(&self.folder);
    }
}

impl Spill {
    fn create(columns: usize) -> io::Result<Self> {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.subsec_nanos());
        let folder =
            std::env::temp_dir().join(format!("varmass-mc-columns-{}-{nanos}", std::process::id()));
        fs::create_dir_all(&folder)?;
        let mut spill = Self {
            folder,
            files: Vec::with_capacity(columns),
        };
        for column in 0..columns {
            let file = File::create(spill.folder.join(format!("{column}.f64")))?;
            spill.files.push(BufWriter::with_capacity(1 << 14, file));
        }
        Ok(spill)
    }
}

impl ColumnStore {
    /// A store of `columns` columns.
    pub fn new(columns: usize) -> Self {
        Self {
            buffers: vec![Vec::new(); columns],
            held: 0,
            spill: None,
        }
    }

    /// Appends `value` to `column`.
    pub fn push(&mut self, column: usize, value: f64) -> io::Result<()> {
        self.buffers[column].push(value);
        self.held += 1;
        if self.held >= HELD {
            self.write_out()?;
        }
        Ok(())
    }

    /// Moves the values held to the files.
    fn write_out(&mut self) -> io::Result<()> {
        if self.spill.is_none() {
            self.spill = Some(Spill::create(self.buffers.len())?);
        }
        if let Some(spill) = &mut self.spill {
            for (buffer, file) in self.buffers.iter_mut().zip(&mut spill.files) {
                for value in buffer.drain(..) {
                    file.write_all(&value.to_le_bytes())?;
                }
            }
        }
        self.held = 0;
        Ok(())
    }

    /// Every value of `column`, in the order pushed.
    pub fn values(&mut self, column: usize) -> io::Result<Vec<f64>> {
        let mut values = Vec::new();
        if let Some(spill) = &mut self.spill {
            spill.files[column].flush()?;
            let path = spill.folder.join(format!("{column}.f64"));
            let file = File::open(path)?;
            let length = file.metadata()?.len() as usize;
            values.reserve_exact(length / 8 + self.buffers[column].len());
            let mut reader = BufReader::with_capacity(1 << 16, file);
            let mut bytes = [0u8; 8];
            for _ in 0..length / 8 {
                reader.read_exact(&mut bytes)?;
                values.push(f64::from_le_bytes(bytes));
            }
        }
        values.extend_from_slice(&self.buffers[column]);
        Ok(values)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spilled_columns_read_back_in_order_with_their_bits() {
        let mut store = ColumnStore::new(2);
        let count = HELD + 123;
        for k in 0..count {
            let x = k as f64;
            store.push(0, x.sqrt()).unwrap();
            store.push(1, -x / 3.0).unwrap();
        }
        assert!(store.spill.is_some());
        let (a, b) = (store.values(0).unwrap(), store.values(1).unwrap());
        assert_eq!((a.len(), b.len()), (count, count));
        for k in (0..count).step_by(997) {
            let x = k as f64;
            assert_eq!(a[k].to_bits(), x.sqrt().to_bits());
            assert_eq!(b[k].to_bits(), (-x / 3.0).to_bits());
        }
        let folder = store.spill.as_ref().unwrap().folder.clone();
        drop(store);
        assert!(!folder.exists());
    }
}
