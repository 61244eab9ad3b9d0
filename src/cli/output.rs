//! The output contract of every command: data go to stdout or to `-o FILE`; every file
//! written (`-o`, `--plot`, `init`, `man --out-dir`) is written atomically (a temporary file
//! in the same directory, then a rename), is never one of the run's inputs (nor a link to
//! one), and is removed when the write fails. Inputs are read with a size cap, so that
//! `/dev/zero` or a FIFO cannot exhaust memory; `-` reads the aircraft file from stdin.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use super::Failure;

/// Largest input file read (bytes): far above any aircraft or table file, far below memory.
pub const MAX_INPUT_BYTES: u64 = 64 * 1024 * 1024;

/// The files this run has read, to refuse writing over them.
static INPUTS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// An identity of a file that survives links and relative paths: (device, inode) on Unix,
/// the canonical path elsewhere.
fn identity(path: &Path) -> Option<(u64, u64, PathBuf)> {
    let canonical = std::fs::canonicalize(path).ok()?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        let m = std::fs::metadata(&canonical).ok()?;
        Some((m.dev(), m.ino(), canonical))
    }
    #[cfg(not(unix))]
    {
        Some((0, 0, canonical))
    }
}

/// Record that the run reads `path`.
pub fn register_input(path: &Path) {
    if let Ok(mut inputs) = INPUTS.lock() {
        inputs.push(path.to_path_buf());
    }
}

/// Read a text input (a file, or stdin for `-`) with the size cap, registering it.
pub fn read_input(path: &Path) -> Result<(String, String), Failure> {
    let name = path.display().to_string();
    let mut bytes = Vec::new();
    let result = if name == "-" {
        std::io::stdin()
            .lock()
            .take(MAX_INPUT_BYTES + 1)
            .read_to_end(&mut bytes)
    } else {
        register_input(path);
        std::fs::File::open(path).and_then(|f| f.take(MAX_INPUT_BYTES + 1).read_to_end(&mut bytes))
    };
    result.map_err(|e| Failure::input(format!("cannot read {name}: {e}")))?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(Failure::input(format!(
            "cannot read {name}: larger than {} MiB (is it a device or a pipe that never ends?)",
            MAX_INPUT_BYTES / (1024 * 1024)
        )));
    }
    let text = String::from_utf8(bytes).map_err(|_| {
        Failure::input(format!(
            "cannot read {name}: stream did not contain valid UTF-8"
        ))
    })?;
    let shown = if name == "-" {
        "<stdin>".to_string()
    } else {
        name
    };
    Ok((shown, text))
}

/// Refuse to write `target` when it is (or links to) an input of the run.
fn check_not_input(target: &Path) -> Result<(), Failure> {
    let Some(t) = identity(target) else {
        return Ok(()); // does not exist yet: cannot be an input
    };
    let inputs = INPUTS.lock().map(|v| v.clone()).unwrap_or_default();
    for input in inputs {
        if let Some(i) = identity(&input)
            && ((i.0, i.1) == (t.0, t.1) && cfg!(unix) || i.2 == t.2)
        {
            return Err(Failure::input(format!(
                "refusing to write {}: it is the input file {}",
                target.display(),
                input.display()
            )));
        }
    }
    Ok(())
}

/// Write `contents` to `target` atomically: a temporary file beside it, then a rename; the
/// temporary file is removed on failure. Refuses inputs of the run; `overwrite` false also
/// refuses an existing file.
pub fn write_file(target: &Path, contents: &[u8], overwrite: bool) -> Result<(), Failure> {
    let shown = target.display();
    check_not_input(target)?;
    if !overwrite && target.exists() {
        return Err(Failure::input(format!(
            "{shown} exists (give --force to overwrite it)"
        )));
    }
    let dir = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let file_name = target
        .file_name()
        .ok_or_else(|| Failure::input(format!("{shown}: not a file name")))?;
    let tmp = dir.join(format!(
        ".{}.{}.tmp",
        file_name.to_string_lossy(),
        std::process::id()
    ));
    // A file that cannot be created is a bad path (input error); one that cannot be
    // written once created (a full disk) is a failure of the run.
    let mut file = std::fs::File::create(&tmp)
        .map_err(|e| Failure::input(format!("cannot write {shown}: {e}")))?;
    let written = file
        .write_all(contents)
        .and_then(|()| file.sync_all())
        .and_then(|()| std::fs::rename(&tmp, target));
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(Failure::analysis(format!("cannot write {shown}: {e}")));
    }
    Ok(())
}

/// Write the data of a run to stdout. A closed pipe (`| head`) ends the output quietly;
/// any other write error (a full disk, `> /dev/full`) is reported, exit code 1.
pub fn write_stdout(data: &str) -> Result<(), Failure> {
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(data.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(Failure::analysis(format!("cannot write the output: {e}"))),
    }
}

/// A streamed output: stdout (buffered; a closed pipe ends it quietly) or a file written
/// atomically like [`write_file`] (a temporary file beside the target, renamed by
/// [`Stream::finish`], removed when dropped unfinished). Memory stays flat however much is
/// written.
pub struct Stream {
    sink: Sink,
    /// The reader closed the pipe: further writes are dropped.
    closed: bool,
}

enum Sink {
    Stdout(std::io::BufWriter<std::io::Stdout>),
    /// An existing file continued in place (`sweep --resume`).
    Append(std::io::BufWriter<std::fs::File>, PathBuf),
    File {
        writer: std::io::BufWriter<std::fs::File>,
        tmp: PathBuf,
        target: PathBuf,
        done: bool,
    },
}

impl Stream {
    /// A stream to `target` (or stdout when `None`).
    pub fn open(target: Option<&Path>) -> Result<Stream, Failure> {
        let sink = match target {
            None => Sink::Stdout(std::io::BufWriter::with_capacity(
                1 << 16,
                std::io::stdout(),
            )),
            Some(target) => {
                check_not_input(target)?;
                let dir = match target.parent() {
                    Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
                    _ => PathBuf::from("."),
                };
                let name = target.file_name().ok_or_else(|| {
                    Failure::input(format!("{}: not a file name", target.display()))
                })?;
                let tmp = dir.join(format!(
                    ".{}.{}.tmp",
                    name.to_string_lossy(),
                    std::process::id()
                ));
                let file = std::fs::File::create(&tmp).map_err(|e| {
                    Failure::input(format!("cannot write {}: {e}", target.display()))
                })?;
                Sink::File {
                    writer: std::io::BufWriter::with_capacity(1 << 16, file),
                    tmp,
                    target: target.to_path_buf(),
                    done: false,
                }
            }
        };
        Ok(Stream {
            sink,
            closed: false,
        })
    }

    /// Continue the existing file `target` in place: cut it to its first `keep` bytes, then
    /// append (not atomic: every write ends on a whole row, and an interruption leaves the
    /// rows written so far).
    pub fn append(target: &Path, keep: u64) -> Result<Stream, Failure> {
        check_not_input(target)?;
        let shown = target.display();
        let file = std::fs::OpenOptions::new()
            .write(true)
            .open(target)
            .and_then(|mut f| {
                use std::io::Seek;
                f.set_len(keep)?;
                f.seek(std::io::SeekFrom::End(0))?;
                Ok(f)
            })
            .map_err(|e| Failure::input(format!("cannot write {shown}: {e}")))?;
        Ok(Stream {
            sink: Sink::Append(
                std::io::BufWriter::with_capacity(1 << 16, file),
                target.to_path_buf(),
            ),
            closed: false,
        })
    }

    /// Write text; a closed stdout pipe is not an error (the rest is dropped).
    pub fn write(&mut self, text: &str) -> Result<(), Failure> {
        if self.closed {
            return Ok(());
        }
        let r = match &mut self.sink {
            Sink::Stdout(w) => w.write_all(text.as_bytes()),
            Sink::Append(w, _) => w.write_all(text.as_bytes()),
            Sink::File { writer, .. } => writer.write_all(text.as_bytes()),
        };
        match r {
            Ok(()) => Ok(()),
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
                self.closed = true;
                Ok(())
            }
            Err(e) => Err(Failure::analysis(format!("cannot write the output: {e}"))),
        }
    }

    /// Whether the reader closed the pipe (nothing more will be written).
    pub fn is_closed(&self) -> bool {
        self.closed
    }

    /// Flush, and for a file rename it into place.
    pub fn finish(mut self) -> Result<(), Failure> {
        match &mut self.sink {
            Sink::Stdout(w) => match w.flush() {
                Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe && !self.closed => {
                    Err(Failure::analysis(format!("cannot write the output: {e}")))
                }
                _ => Ok(()),
            },
            Sink::Append(w, target) => w
                .flush()
                .and_then(|()| w.get_ref().sync_all())
                .map_err(|e| Failure::analysis(format!("cannot write {}: {e}", target.display()))),
            Sink::File {
                writer,
                tmp,
                target,
                done,
            } => {
                let r = writer
                    .flush()
                    .and_then(|()| writer.get_ref().sync_all())
                    .and_then(|()| std::fs::rename(&*tmp, &*target));
                *done = r.is_ok();
                r.map_err(|e| Failure::analysis(format!("cannot write {}: {e}", target.display())))
            }
        }
    }
}

impl Drop for Stream {
    fn drop(&mut self) {
        if let Sink::File {
            tmp, done: false, ..
        } = &self.sink
        {
            let _ = std::fs::remove_file(tmp);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inputs_and_links_to_them_are_never_overwritten() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("a.toml");
        std::fs::write(&input, "name = 'x'").unwrap();
        register_input(&input);
        assert!(write_file(&input, b"<svg/>", true).is_err());
        #[cfg(unix)]
        {
            let link = dir.path().join("link.svg");
            std::os::unix::fs::symlink(&input, &link).unwrap();
            assert!(write_file(&link, b"<svg/>", true).is_err());
        }
        assert_eq!(std::fs::read_to_string(&input).unwrap(), "name = 'x'");
        let out = dir.path().join("out.svg");
        write_file(&out, b"<svg/>", true).unwrap();
        assert_eq!(std::fs::read(&out).unwrap(), b"<svg/>");
        assert!(write_file(&out, b"again", false).is_err());
        // No temporary file is left behind.
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), if cfg!(unix) { 3 } else { 2 }, "{names:?}");
    }

    #[test]
    fn a_failed_write_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("no-such-dir").join("out.csv");
        assert!(write_file(&target, b"x", true).is_err());
        assert!(!target.exists());
    }
}
