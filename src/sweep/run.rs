//! Evaluation in deterministic blocks, in parallel, delivered in order.

use std::ops::Range;

use rayon::prelude::*;

use super::SweepError;

/// Rows per block: the unit of work of a thread and of trim continuation.
pub const BLOCK: u64 = 16;

/// Blocks computed per wave per thread before they are written (bounds the memory held).
const WAVE_PER_JOB: usize = 8;

/// The K-th of N slices of a sweep (1-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This slice, 1 ≤ k ≤ n.
    pub k: u64,
    /// The number of slices.
    pub n: u64,
}

impl Shard {
    /// Read `K/N`.
    pub fn parse(text: &str) -> Result<Shard, SweepError> {
        let malformed = || SweepError::Malformed {
            text: text.to_string(),
            expected: "K/N with 1 ≤ K ≤ N (e.g. 2/4)",
        };
        let (k, n) = text.split_once('/').ok_or_else(malformed)?;
        let k: u64 = k.trim().parse().map_err(|_| malformed())?;
        let n: u64 = n.trim().parse().map_err(|_| malformed())?;
        Shard::new(k, n)
    }

    /// A checked shard.
    pub fn new(k: u64, n: u64) -> Result<Shard, SweepError> {
        if n == 0 {
            return Err(SweepError::Shard {
                k,
                n,
                why: "there must be at least one shard",
            });
        }
        if k == 0 || k > n {
            return Err(SweepError::Shard {
                k,
                n,
                why: "K must be between 1 and N",
            });
        }
        Ok(Shard { k, n })
    }
}

/// The rows of shard `shard` of a sweep of `total` rows: a contiguous run of whole blocks,
/// the shards together covering every row once, in order.
pub fn shard_range(total: u64, shard: Shard) -> Range<u64> {
    let blocks = total.div_ceil(BLOCK);
    let first = (blocks as u128 * (shard.k - 1) as u128 / shard.n as u128) as u64;
    let last = (blocks as u128 * shard.k as u128 / shard.n as u128) as u64;
    (first * BLOCK).min(total)..(last * BLOCK).min(total)
}

/// Compute the blocks of `rows` (which starts on a block boundary) with `compute`, on
/// `jobs` threads, and hand each block's results to `sink` in row order; `sink` returns
/// `false` to stop early (e.g. the reader closed the pipe). At most
/// `jobs × 8` blocks are held at once.
pub fn run_blocks<T, E, C, S>(
    rows: Range<u64>,
    jobs: usize,
    compute: C,
    mut sink: S,
) -> Result<(), E>
where
    T: Send,
    C: Fn(Range<u64>) -> T + Sync,
    S: FnMut(T) -> Result<bool, E>,
{
    let jobs = jobs.max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .ok();
    let wave = (jobs * WAVE_PER_JOB) as u64;
    let mut next = rows.start;
    while next < rows.end {
        let blocks: Vec<Range<u64>> = (0..wave)
            .map(|i| next + i * BLOCK)
            .take_while(|&s| s < rows.end)
            .map(|s| s..(s + BLOCK).min(rows.end))
            .collect();
        next = blocks.last().map_or(rows.end, |b| b.end);
        let results: Vec<T> = match (&pool, jobs) {
            (Some(pool), j) if j > 1 => {
                pool.install(|| blocks.par_iter().map(|b| compute(b.clone())).collect())
            }
            _ => blocks.iter().map(|b| compute(b.clone())).collect(),
        };
        for r in results {
            if !sink(r)? {
                return Ok(());
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_cover_every_row_once_in_order() {
        for total in [0u64, 1, 15, 16, 17, 100, 1000] {
            for n in 1..=7 {
                let mut next = 0;
                for k in 1..=n {
                    let r = shard_range(total, Shard::new(k, n).unwrap());
                    assert_eq!(r.start, next);
                    assert!(r.start.is_multiple_of(BLOCK) || r.start == total);
                    next = r.end;
                }
                assert_eq!(next, total);
            }
        }
    }

    #[test]
    fn bad_shards_are_refused() {
        assert!(Shard::parse("5/4").is_err());
        assert!(Shard::parse("0/4").is_err());
        assert!(Shard::parse("1/0").is_err());
        assert!(Shard::parse("x").is_err());
        assert_eq!(Shard::parse("2/4").unwrap(), Shard { k: 2, n: 4 });
    }

    #[test]
    fn results_arrive_in_order_for_any_job_count() {
        for jobs in [1, 2, 3] {
            let mut seen = Vec::new();
            run_blocks::<_, (), _, _>(
                0..100,
                jobs,
                |r| r.collect::<Vec<u64>>(),
                |v| {
                    seen.extend(v);
                    Ok(true)
                },
            )
            .unwrap();
            assert_eq!(seen, (0..100).collect::<Vec<_>>());
        }
    }
}
