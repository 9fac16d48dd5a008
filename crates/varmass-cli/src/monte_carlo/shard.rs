//! `--shard K/N`: the K-th of N contiguous blocks of the sample indices,
//! so that N machines (a Slurm job array, a Kubernetes indexed Job) each
//! run one and `varmass mc-merge` joins them ([`super::merge`]). Shard K of
//! N runs samples ⌊(K − 1) S / N⌋ to ⌊K S / N⌋ − 1 of S, each drawing from
//! its own stream as in a single run, so the rows of the shards in order
//! are the rows of the single run.
//!
//! A shard's `mc_summary.json` says what a merge checks: the seed, the
//! sample count, the scenario's hash ([`fingerprint`]), the tolerance
//! overrides and the version (in every summary), and under `shard` its
//! place, its range and what the table cannot say (which inputs are
//! numbers, the outputs a sample had without a column).

use std::ops::Range;

use serde_json::{json, Value};

/// One shard: the `index`-th (from 1) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// K, from 1.
    pub index: u64,
    /// N.
    pub count: u64,
}

impl Shard {
    /// Reads `K/N` (1 <= K <= N).
    pub fn parse(text: &str) -> Result<Self, String> {
        let (k, n) = text
            .split_once('/')
            .ok_or_else(|| format!("`{text}` is not K/N (such as 2/8)"))?;
        let whole = |part: &str, what: &str| {
            part.trim()
                .parse::<u64>()
                .map_err(|_| format!("{what} `{part}` of `{text}` is not a whole number"))
        };
        let (index, count) = (whole(k, "K")?, whole(n, "N")?);
        if count == 0 {
            return Err(format!("N of `{text}` must be at least 1"));
        }
        if index == 0 || index > count {
            return Err(format!("K of `{text}` must be between 1 and {count}"));
        }
        Ok(Self { index, count })
    }

    /// Its sample indices among `samples`.
    pub fn range(&self, samples: u64) -> Range<u64> {
        let at = |k: u64| (u128::from(k) * u128::from(samples) / u128::from(self.count)) as u64;
        at(self.index - 1)..at(self.index)
    }

    /// `mc_summary.json`'s `shard`: K, N, the range, which inputs are
    /// numbers, and the samples with outputs without a column (their count
    /// and first names).
    pub fn facts(
        &self,
        range: &Range<u64>,
        numeric_inputs: &[bool],
        unlisted: (u64, &[String]),
    ) -> Value {
        json!({
            "index": self.index,
            "count": self.count,
            "first": range.start,
            "end": range.end,
            "numeric_inputs": numeric_inputs,
            "unlisted_samples": unlisted.0,
            "unlisted_names": unlisted.1,
        })
    }
}

/// The hash of a scenario's text that shards compare (64-bit FNV-1a, as
/// `fnv1a64:` and 16 hexadecimal digits): shards of files that differ in
/// one byte do not merge. The files the scenario names (a motor, a drag
/// curve) are not in it.
pub fn fingerprint(text: &str) -> String {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for byte in text.bytes() {
        hash ^= u64::from(byte);
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("fnv1a64:{hash:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_cover_the_samples_in_disjoint_blocks() {
        for (samples, count) in [(10, 3), (7, 7), (1000, 6), (5, 1)] {
            let mut next = 0;
            for index in 1..=count {
                let range = Shard { index, count }.range(samples);
                assert_eq!(range.start, next);
                assert!(range.end >= range.start);
                next = range.end;
            }
            assert_eq!(next, samples);
        }
        assert_eq!(Shard { index: 2, count: 3 }.range(10), 3..6);
    }

    #[test]
    fn shard_text_is_k_of_n_with_k_in_range() {
        assert_eq!(Shard::parse("2/5"), Ok(Shard { index: 2, count: 5 }));
        for bad in ["0/3", "4/3", "1/0", "3", "a/2", "1/b", "-1/2", ""] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn fingerprint_is_fnv1a_and_changes_with_one_byte() {
        // FNV-1a's published value for the empty text and for "a".
        assert_eq!(fingerprint(""), "fnv1a64:cbf29ce484222325");
        assert_eq!(fingerprint("a"), "fnv1a64:af63dc4c8601ec8c");
        assert_ne!(fingerprint("w = 1.0"), fingerprint("w = 1.5"));
    }
}
