//! `phugoid sweep --resume FILE`: read what an interrupted sweep wrote to FILE, check that
//! it is this sweep's output (the same header or shard line, and row i naming condition i
//! of this sweep in its first columns), and say where to continue. A trailing partial line
//! (a run killed mid-write) is dropped. The file is only read here.

use std::collections::VecDeque;
use std::io::{BufRead, Read};
use std::ops::Range;
use std::path::Path;

use super::Failure;
use phugoid::report::sweep::{Layout, SweepFormat};
use phugoid::sweep::{BLOCK, Sweep};

/// What FILE already holds.
pub struct Existing {
    /// Bytes to keep: the header and the whole rows.
    pub keep: u64,
    /// The file stops inside its header: the header is written again.
    pub write_header: bool,
    /// The first row not in the file.
    pub next: u64,
    /// The first row to compute: the start of the block of the file's last row, so that
    /// trims continue as in one run; rows `start..next` are computed again and must equal
    /// the file's.
    pub start: u64,
    /// The file's lines of rows `start..next` (each with its newline).
    pub tail: Vec<String>,
}

/// The leading text of row `index` as this sweep writes it, up to the comma after its
/// condition cells.
struct Prefixes<'a> {
    sweep: &'a Sweep,
    layout: &'a Layout,
    plain: Layout,
    format: SweepFormat,
}

impl Prefixes<'_> {
    fn of(&self, index: u64) -> String {
        let cells = self.layout.condition_cells(&self.sweep.condition(index));
        let mut s = match self.format {
            SweepFormat::Jsonl => {
                let mut s = self.plain.jsonl_row(&cells);
                s.truncate(s.trim_end().len().saturating_sub(1)); // the closing brace
                s
            }
            _ => self.layout.csv_row(&cells).trim_end().to_string(),
        };
        s.push(',');
        s
    }
}

fn refuse(path: &Path, why: impl std::fmt::Display) -> Failure {
    Failure::input(format!(
        "--resume {}: {why}; the file is left as it is",
        path.display()
    ))
}

/// Read FILE, the output of `rows` of `sweep` with `header` (shard line and CSV header).
pub fn read(
    path: &Path,
    header: &str,
    rows: Range<u64>,
    format: SweepFormat,
    sweep: &Sweep,
    layout: &Layout,
) -> Result<Existing, Failure> {
    let shown = path.display().to_string();
    let file = std::fs::File::open(path)
        .map_err(|e| Failure::input(format!("--resume {shown}: cannot read it: {e}")))?;
    let mut reader = std::io::BufReader::with_capacity(1 << 16, file);
    let mut head = Vec::with_capacity(header.len());
    (&mut reader)
        .take(header.len() as u64)
        .read_to_end(&mut head)
        .map_err(|e| Failure::input(format!("--resume {shown}: cannot read it: {e}")))?;
    let fresh = Existing {
        keep: 0,
        write_header: true,
        next: rows.start,
        start: rows.start,
        tail: Vec::new(),
    };
    if head.len() < header.len() && header.as_bytes().starts_with(&head) {
        return Ok(fresh); // stopped inside the header: nothing of value yet
    }
    if head != header.as_bytes() {
        let first = String::from_utf8_lossy(&head);
        let why = match (format, first.starts_with('{')) {
            (SweepFormat::Csv, true) => "it is JSON Lines, not CSV (give --format jsonl)".into(),
            (SweepFormat::Jsonl, false) if !first.starts_with('#') => {
                "it is not JSON Lines (CSV? give --format csv)".into()
            }
            _ if first.starts_with("# phugoid-shard")
                || first.starts_with("{\"phugoid_shard\"") =>
            {
                "its shard line is not this sweep's shard (another sweep, shard or --shard?)".into()
            }
            _ => format!(
                "its first line{} {} not this sweep's (another sweep, --format or --units?)",
                if header.lines().count() > 1 { "s" } else { "" },
                if header.lines().count() > 1 {
                    "are"
                } else {
                    "is"
                },
            ),
        };
        return Err(refuse(path, why));
    }
    let prefixes = Prefixes {
        sweep,
        layout,
        plain: Layout::plain(&layout.columns),
        format,
    };
    let mut keep = header.len() as u64;
    let mut next = rows.start;
    let mut recent: VecDeque<String> = VecDeque::with_capacity(BLOCK as usize);
    let header_lines = header.lines().count();
    let mut buf = Vec::new();
    loop {
        buf.clear();
        let n = reader
            .read_until(b'\n', &mut buf)
            .map_err(|e| Failure::input(format!("--resume {shown}: cannot read it: {e}")))?;
        if n == 0 || buf.last() != Some(&b'\n') {
            break; // the end, or a partial last line (dropped)
        }
        let line_no = header_lines as u64 + (next - rows.start) + 1;
        if next >= rows.end {
            return Err(refuse(
                path,
                format!(
                    "line {line_no}: more rows than the {} of this sweep",
                    rows.end - rows.start
                ),
            ));
        }
        let line = String::from_utf8(std::mem::take(&mut buf))
            .map_err(|_| refuse(path, format!("line {line_no}: not UTF-8 text")))?;
        if format == SweepFormat::Jsonl && !line.starts_with('{') {
            return Err(refuse(
                path,
                format!("line {line_no} is not JSON Lines (CSV? give --format csv)"),
            ));
        }
        if !line.starts_with(&prefixes.of(next)) {
            return Err(refuse(
                path,
                format!("line {line_no} is not row {next} of this sweep (another sweep?)"),
            ));
        }
        keep += line.len() as u64;
        if recent.len() == BLOCK as usize {
            recent.pop_front();
        }
        recent.push_back(line);
        next += 1;
    }
    if next == rows.start {
        return Ok(Existing {
            keep,
            write_header: false,
            ..fresh
        });
    }
    let start = ((next - 1) / BLOCK * BLOCK).max(rows.start);
    let k = (next - start) as usize; // ≤ BLOCK, ≤ the rows read
    let tail: Vec<String> = recent.into_iter().rev().take(k).rev().collect();
    Ok(Existing {
        keep,
        write_header: false,
        next,
        start,
        tail,
    })
}
