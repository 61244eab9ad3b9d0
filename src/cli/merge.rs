//! `phugoid merge`: the shards of one `phugoid sweep --shard K/N`, checked (one sweep, every
//! shard once, rows that follow on, no unfinished shard) and joined in order into the bytes
//! of the single-process sweep.

use std::io::BufRead;

use clap::Args;

use super::Failure;
use super::output::{self, Stream};

#[derive(Args)]
pub struct MergeArgs {
    /// The shards (`phugoid sweep --shard K/N` outputs), in any order.
    #[arg(required = true)]
    pub shards: Vec<std::path::PathBuf>,
}

/// The metadata of a shard's first line.
#[derive(serde::Deserialize)]
struct ShardMeta {
    sweep: String,
    shard: u64,
    of: u64,
    first: u64,
    end: u64,
    total: u64,
}

#[derive(serde::Deserialize)]
struct JsonShard {
    phugoid_shard: ShardMeta,
}

/// `phugoid merge`: the shards of one sweep, checked and joined in order.
pub fn merge(args: &MergeArgs, output_file: Option<&std::path::Path>) -> Result<(), Failure> {
    let mut shards: Vec<(ShardMeta, bool, std::path::PathBuf)> = Vec::new();
    for path in &args.shards {
        let shown = path.display().to_string();
        output::register_input(path);
        let file = std::fs::File::open(path)
            .map_err(|e| Failure::input(format!("cannot read {shown}: {e}")))?;
        let mut first = String::new();
        std::io::BufReader::new(file)
            .read_line(&mut first)
            .map_err(|e| Failure::input(format!("cannot read {shown}: {e}")))?;
        let not_shard = || {
            Failure::input(format!(
                "{shown}: not a shard of `phugoid sweep --shard K/N`"
            ))
        };
        let (meta, csv) = if let Some(m) = first.strip_prefix("# phugoid-shard ") {
            (
                serde_json::from_str::<ShardMeta>(m.trim()).map_err(|_| not_shard())?,
                true,
            )
        } else {
            let j: JsonShard = serde_json::from_str(first.trim()).map_err(|_| not_shard())?;
            (j.phugoid_shard, false)
        };
        shards.push((meta, csv, path.clone()));
    }
    shards.sort_by_key(|(m, _, _)| m.shard);
    let (m0, csv0, p0) = &shards[0];
    for (m, csv, p) in &shards {
        if m.sweep != m0.sweep || m.of != m0.of || m.total != m0.total || csv != csv0 {
            return Err(Failure::input(format!(
                "{} and {} are shards of different sweeps",
                p0.display(),
                p.display()
            )));
        }
    }
    let n = m0.of;
    let have: Vec<u64> = shards.iter().map(|(m, _, _)| m.shard).collect();
    for w in have.windows(2) {
        if w[0] == w[1] {
            return Err(Failure::input(format!("shard {}/{n} is given twice", w[0])));
        }
    }
    let missing: Vec<String> = (1..=n)
        .filter(|k| !have.contains(k))
        .map(|k| format!("{k}/{n}"))
        .collect();
    if !missing.is_empty() {
        return Err(Failure::input(format!(
            "missing shard(s): {}",
            missing.join(", ")
        )));
    }
    let mut next = 0;
    for (m, _, p) in &shards {
        if m.first != next || m.end < m.first {
            return Err(Failure::input(format!(
                "{}: rows {}..{} do not follow row {next}",
                p.display(),
                m.first,
                m.end
            )));
        }
        next = m.end;
    }
    if next != m0.total {
        return Err(Failure::input(format!(
            "the shards end at row {next} of {}",
            m0.total
        )));
    }
    let mut out = Stream::open(output_file)?;
    let mut header: Option<String> = None;
    for (m, csv, p) in &shards {
        let shown = p.display().to_string();
        let file = std::fs::File::open(p)
            .map_err(|e| Failure::input(format!("cannot read {shown}: {e}")))?;
        let mut count = 0u64;
        for (i, line) in std::io::BufReader::new(file).lines().enumerate() {
            let line = line.map_err(|e| Failure::input(format!("cannot read {shown}: {e}")))?;
            if i == 0 {
                continue;
            }
            if *csv && i == 1 {
                match &header {
                    Some(h) if *h != line => {
                        return Err(Failure::input(format!(
                            "{shown}: its columns differ from the first shard's"
                        )));
                    }
                    Some(_) => continue,
                    None => {
                        header = Some(line.clone());
                    }
                }
            } else {
                count += 1;
            }
            out.write(&line)?;
            out.write("\n")?;
        }
        if count != m.end - m.first {
            return Err(Failure::input(format!(
                "{shown}: {count} rows, expected {} (rows {}..{}): an unfinished shard?",
                m.end - m.first,
                m.first,
                m.end
            )));
        }
    }
    out.finish()
}
