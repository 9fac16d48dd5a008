//! `varmass mc-merge DIR... [--out DIR] [--json]`: the folders of `varmass
//! mc --shard K/N` joined into the output of the single run
//! ([`crate::monte_carlo::merge`]), written through the same staged folder
//! as `varmass mc --out`, so nothing already there is lost on bad input.

use anyhow::{Context as _, Result};

use crate::cli::McMergeArgs;
use crate::console;
use crate::monte_carlo::merge::merge;
use crate::monte_carlo::report::SUMMARY_FILE;
use crate::output::Staging;

/// Merges the shards' folders `dirs`, written (the table, the plots and
/// `mc_summary.json`) through a staged `out` when given; gives the merged
/// summary and its JSON text. `varmass mc-merge` and the Python bindings'
/// `merge`.
pub fn merge_into(
    dirs: &[std::path::PathBuf],
    out: Option<&std::path::Path>,
) -> Result<(crate::monte_carlo::report::McSummary, String)> {
    let staging = out.map(Staging::new).transpose()?;
    let summary = merge(dirs, staging.as_ref().map(Staging::path))?;
    let json = serde_json::to_string_pretty(&summary.json)? + "\n";
    if let Some(staging) = staging {
        let path = staging.path().join(SUMMARY_FILE);
        std::fs::write(&path, &json).with_context(|| format!("cannot write {}", path.display()))?;
        staging.commit()?;
    }
    Ok((summary, json))
}

/// Merges the shards named by `args`.
pub fn mc_merge(args: &McMergeArgs) -> Result<()> {
    let (summary, json) = merge_into(&args.dirs, args.out.as_deref())?;
    let text = if args.json {
        json
    } else {
        let mut text = summary.text;
        text.push_str(&format!("merged {} shards\n", args.dirs.len()));
        if let Some(out) = &args.out {
            text.push_str(&format!("wrote {}\n", out.display()));
        }
        text
    };
    console::print(&text)?;
    Ok(())
}
