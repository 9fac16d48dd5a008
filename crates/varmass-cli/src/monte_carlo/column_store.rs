//! The values of the table's numeric columns, kept for the statistics
//! (exact percentiles need every value): in memory up to [`HELD`] values in
//! all, then each column's values appended to its own file in a temporary
//! folder (removed when the store is dropped), so that memory stays flat
//! however many samples run.
//!
//! The statistics of a column in files are those of the library's
//! [`Statistics::of`], bit for bit, without holding the column: the moments
//! and extremes in one pass in index order, and each percentile's two order
//! statistics found by a radix selection on the values' order-preserving
//! 64-bit keys, 16 bits a pass (four more passes over the file).

use std::fs::{self, File};
use std::io::{self, BufReader, BufWriter, Read, Write};
use std::path::PathBuf;

use varmass::dispersion::{percentile_ranks, RunningMoments, Statistics, PERCENTILES};

/// Values held in memory, over all columns, before they go to files.
pub const HELD: usize = 1 << 21;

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

    /// Calls `visit` with every value of `column`, in the order pushed.
    fn each(&mut self, column: usize, mut visit: impl FnMut(f64)) -> io::Result<()> {
        if let Some(spill) = &mut self.spill {
            spill.files[column].flush()?;
            let path = spill.folder.join(format!("{column}.f64"));
            let mut reader = BufReader::with_capacity(1 << 16, File::open(path)?);
            let mut bytes = [0u8; 8];
            loop {
                match reader.read_exact(&mut bytes) {
                    Ok(()) => visit(f64::from_le_bytes(bytes)),
                    Err(e) if e.kind() == io::ErrorKind::UnexpectedEof => break,
                    Err(e) => return Err(e),
                }
            }
        }
        self.buffers[column].iter().copied().for_each(visit);
        Ok(())
    }

    /// The statistics of `column` ([`Statistics::of`] of its values);
    /// `None` when it has none.
    pub fn statistics(&mut self, column: usize) -> io::Result<Option<Statistics>> {
        if self.spill.is_none() {
            return Ok(Statistics::of(&self.buffers[column]));
        }
        let mut moments = RunningMoments::default();
        let (mut min, mut max) = (f64::INFINITY, f64::NEG_INFINITY);
        self.each(column, |v| {
            moments.push(v);
            if v.total_cmp(&min).is_lt() {
                min = v;
            }
            if v.total_cmp(&max).is_gt() {
                max = v;
            }
        })?;
        let count = moments.count();
        if count == 0 {
            return Ok(None);
        }
        let ranks: Vec<(usize, usize, f64)> = PERCENTILES
            .iter()
            .map(|&p| percentile_ranks(count as usize, p))
            .map(|(k, fraction)| (k, (k + 1).min(count as usize - 1), fraction))
            .collect();
        let mut wanted: Vec<u64> = ranks
            .iter()
            .flat_map(|&(k, next, _)| [k as u64, next as u64])
            .collect();
        wanted.sort_unstable();
        wanted.dedup();
        let found = self.select(column, &wanted)?;
        let at = |rank: usize| found[wanted.partition_point(|&w| w < rank as u64)];
        // As the library's `percentile` interpolates.
        let percentiles = std::array::from_fn(|i| {
            let (k, next, fraction) = ranks[i];
            if next == k {
                at(k)
            } else {
                at(k) + fraction * (at(next) - at(k))
            }
        });
        Ok(Some(Statistics {
            count,
            mean: moments.mean(),
            sd: moments.sd(),
            standard_error: moments.standard_error(),
            min,
            max,
            percentiles,
        }))
    }

    /// The values of `column` at the 0-based `ranks` (sorted, distinct) of
    /// its order by `f64::total_cmp`: a radix selection, 16 bits of the keys
    /// a pass, every rank at once.
    fn select(&mut self, column: usize, ranks: &[u64]) -> io::Result<Vec<f64>> {
        // (the key's bits found so far, the rank left among the values
        // that have them), for each rank.
        let mut targets: Vec<(u64, u64)> = ranks.iter().map(|&r| (0, r)).collect();
        for pass in 0..4u32 {
            let known = 16 * pass;
            let mut prefixes: Vec<u64> = targets.iter().map(|t| t.0).collect();
            prefixes.dedup();
            let mut counts = vec![vec![0u64; 1 << 16]; prefixes.len()];
            self.each(column, |v| {
                let key = order_key(v);
                let prefix = if known == 0 { 0 } else { key >> (64 - known) };
                if let Some(group) = prefixes.iter().position(|&p| p == prefix) {
                    counts[group][((key >> (48 - known)) & 0xffff) as usize] += 1;
                }
            })?;
            for target in &mut targets {
                let group = prefixes.iter().position(|&p| p == target.0).unwrap_or(0);
                let mut below = 0;
                for (digit, &n) in counts[group].iter().enumerate() {
                    if below + n > target.1 {
                        *target = ((target.0 << 16) | digit as u64, target.1 - below);
                        break;
                    }
                    below += n;
                }
            }
        }
        Ok(targets.iter().map(|t| from_order_key(t.0)).collect())
    }
}

/// A key whose unsigned order is `f64::total_cmp`'s order of the values.
fn order_key(value: f64) -> u64 {
    let bits = value.to_bits();
    if bits >> 63 == 1 {
        !bits
    } else {
        bits | 1 << 63
    }
}

/// The value of an [`order_key`].
fn from_order_key(key: u64) -> f64 {
    f64::from_bits(if key >> 63 == 1 {
        key & !(1 << 63)
    } else {
        !key
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic spread of values around 2772.6 with repeats,
    /// negative values and both zeros.
    fn value(k: usize) -> f64 {
        let x = (k as u64)
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        match k % 97 {
            0 => 0.0,
            1 => -0.0,
            2 => -1.5e-300,
            3 => 2772.5,
            _ => 2772.6 + ((x >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 1e-9 * (k % 7) as f64,
        }
    }

    #[test]
    fn statistics_of_spilled_columns_are_those_of_the_values_bit_for_bit() {
        for count in [HELD / 2, HELD + 1, HELD + 1001] {
            let mut store = ColumnStore::new(2);
            let mut all = Vec::with_capacity(count);
            for k in 0..count {
                store.push(0, value(k)).unwrap();
                store.push(1, -(k as f64)).unwrap();
                all.push(value(k));
            }
            assert_eq!(store.spill.is_some(), 2 * count >= HELD);
            let ours = store.statistics(0).unwrap().unwrap();
            let theirs = Statistics::of(&all).unwrap();
            assert_eq!(ours.count, theirs.count);
            let bits = |s: &Statistics| {
                let mut v = vec![s.mean, s.sd, s.standard_error, s.min, s.max];
                v.extend(s.percentiles);
                v.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
            };
            assert_eq!(
                bits(&ours),
                bits(&theirs),
                "{count}: {ours:?} against {theirs:?}"
            );
            let descending = store.statistics(1).unwrap().unwrap();
            assert_eq!(descending.min, -((count - 1) as f64));
            assert_eq!(descending.max, 0.0);
        }
        assert!(ColumnStore::new(1).statistics(0).unwrap().is_none());
    }

    #[test]
    fn order_keys_sort_as_total_cmp_and_read_back() {
        let values = [
            -f64::INFINITY,
            -2.5,
            -1e-300,
            -0.0,
            0.0,
            1e-300,
            3.0,
            f64::INFINITY,
        ];
        for pair in values.windows(2) {
            assert!(order_key(pair[0]) < order_key(pair[1]), "{pair:?}");
        }
        for v in values {
            assert_eq!(from_order_key(order_key(v)).to_bits(), v.to_bits());
        }
    }

    #[test]
    fn spilled_folder_is_removed_with_the_store() {
        let mut store = ColumnStore::new(1);
        for k in 0..HELD + 5 {
            store.push(0, k as f64).unwrap();
        }
        let folder = store.spill.as_ref().unwrap().folder.clone();
        assert!(folder.exists());
        drop(store);
        assert!(!folder.exists());
    }
}
