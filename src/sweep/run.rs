//! Evaluation in deterministic blocks, in parallel, delivered in order.

use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};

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
pub fn run_blocks<T, E, C, S>(rows: Range<u64>, jobs: usize, compute: C, sink: S) -> Result<(), E>
where
    T: Send,
    C: Fn(Range<u64>) -> T + Sync,
    S: FnMut(T) -> Result<bool, E>,
{
    run_blocks_until(rows, jobs, &AtomicBool::new(false), compute, sink).map(|_| ())
}

/// [`run_blocks`] that also stops when `stop` becomes true (an interruption, set from a
/// signal handler or another thread): no block is started after that, and the blocks
/// already computed are handed to `sink` up to the first one that was not, so that the
/// rows delivered are always the first rows of `rows`, whole blocks, in order. Returns the
/// end of the rows delivered (`rows.end` when every block was).
pub fn run_blocks_until<T, E, C, S>(
    rows: Range<u64>,
    jobs: usize,
    stop: &AtomicBool,
    compute: C,
    mut sink: S,
) -> Result<u64, E>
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
    let stopped = || stop.load(Ordering::SeqCst);
    let one = |b: &Range<u64>| (!stopped()).then(|| compute(b.clone()));
    let mut next = rows.start;
    while next < rows.end && !stopped() {
        let blocks: Vec<Range<u64>> = (0..wave)
            .map(|i| next + i * BLOCK)
            .take_while(|&s| s < rows.end)
            .map(|s| s..(s + BLOCK).min(rows.end))
            .collect();
        let results: Vec<Option<T>> = match (&pool, jobs) {
            (Some(pool), j) if j > 1 => pool.install(|| blocks.par_iter().map(one).collect()),
            _ => blocks.iter().map(one).collect(),
        };
        for (b, r) in blocks.iter().zip(results) {
            let Some(r) = r else {
                return Ok(next);
            };
            next = b.end;
            if !sink(r)? {
                return Ok(next);
            }
        }
    }
    Ok(next)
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

    #[test]
    fn a_stop_delivers_whole_blocks_from_the_start_in_order() {
        for jobs in [1, 2, 3] {
            let stop = AtomicBool::new(false);
            let mut seen = Vec::new();
            let end = run_blocks_until::<_, (), _, _>(
                0..10_000,
                jobs,
                &stop,
                |r| {
                    if r.start >= 5 * BLOCK {
                        stop.store(true, Ordering::SeqCst);
                    }
                    r.collect::<Vec<u64>>()
                },
                |v| {
                    seen.extend(v);
                    Ok(true)
                },
            )
            .unwrap();
            assert_eq!(seen, (0..end).collect::<Vec<_>>());
            // One thread stops right after the block that asked to; more threads may also
            // have skipped earlier blocks of the same wave, never delivered.
            assert!(end < 10_000 && end.is_multiple_of(BLOCK), "{end}");
            if jobs == 1 {
                assert_eq!(end, 6 * BLOCK);
            }
        }
        // Stopped before the start: nothing.
        let stop = AtomicBool::new(true);
        let end = run_blocks_until::<u64, (), _, _>(16..64, 2, &stop, |r| r.start, |_| Ok(true));
        assert_eq!(end, Ok(16));
    }
}
