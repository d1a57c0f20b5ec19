//! Checked, atomic writing of every output (issue 29): standard output, the
//! files a command is told to write (`predict --output`, `train --out`) and
//! the pages and figures of `--out DIR`. Every write, flush and sync is
//! checked and the first failure is an [`Error::Write`] naming the output
//! (its path, or `standard output`) and the operating system's reason; a
//! closed pipe is the same error with [`std::io::ErrorKind::BrokenPipe`],
//! which the command line ends quietly ([`Error::is_closed_pipe`]).
//!
//! A regular file is written to a temporary name in its own directory
//! (`.NAME.XXXXXX.tmp`), synced, and renamed over the target only when it
//! is complete, then the directory is synced (best effort), so a failed or
//! killed run leaves the previous file byte for byte, or none. A target that
//! exists and is not a regular file (`/dev/full`, `/dev/stdout`, a FIFO) is
//! written in place: there is nothing to rename over it. Through a symlink
//! an error names both the path given and the file it names
//! (`writing out/a.svg (a symlink to /dev/full): ...`). A directory of
//! outputs gets, last, [`LISTING`]: the SHA-256 and name of every file the
//! run wrote (`sha256sum -c` checks it), so a reader can tell a complete set
//! from one a killed run left half replaced.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// How [`Error::Write`] names standard output.
pub const STANDARD_OUTPUT: &str = "standard output";

/// The list of the files a `--out DIR` run wrote, written into the
/// directory after them: `sha256sum` format (`HEX  NAME`, one a line).
pub const LISTING: &str = "files.sha256";

/// An [`Error::Write`] for `output`.
pub fn write_error(output: impl std::fmt::Display, reason: std::io::Error) -> Error {
    Error::Write {
        output: output.to_string(),
        reason,
    }
}

/// Writes `bytes` to standard output and flushes it; a failure names
/// `standard output`.
pub fn write_stdout(bytes: &[u8]) -> Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(bytes)
        .and_then(|()| out.flush())
        .map_err(|e| write_error(STANDARD_OUTPUT, e))
}

/// Writes `bytes` to `path` as a whole: [`OutputFile`], committed.
pub fn write_file(path: &Path, bytes: impl AsRef<[u8]>) -> Result<()> {
    let mut file = OutputFile::create(path)?;
    file.write_all(bytes.as_ref())
        .map_err(|e| write_error(file.name(), e))?;
    file.commit()
}

/// Writes [`LISTING`] into `dir`: the SHA-256 and the name (relative to
/// `dir` where it is inside) of each of `files`, read back from the disk;
/// returns its path. Called after every file of the run is in place.
pub fn write_listing(dir: &Path, files: &[PathBuf]) -> Result<PathBuf> {
    let mut text = String::new();
    for file in files {
        let bytes = std::fs::read(file).map_err(|e| Error::io(file, e))?;
        let name = file.strip_prefix(dir).unwrap_or(file);
        text.push_str(&format!(
            "{}  {}\n",
            crate::io::sha256_hex(&bytes),
            name.display()
        ));
    }
    let path = dir.join(LISTING);
    write_file(&path, text)?;
    Ok(path)
}

/// A file being written. For a regular file (or one that does not exist
/// yet) the bytes go to a temporary file beside it, which [`commit`]
/// syncs and renames over the target; dropped without `commit` (an error,
/// a panic), the temporary file is removed and the target is untouched.
///
/// [`commit`]: OutputFile::commit
#[derive(Debug)]
pub struct OutputFile {
    target: PathBuf,
    /// How errors name the output: the path given, and through a symlink
    /// the file it names too (`out/a.svg (a symlink to /dev/full)`).
    name: String,
    sink: Sink,
}

#[derive(Debug)]
enum Sink {
    /// A temporary file in the target's directory.
    Replacing(BufWriter<tempfile::NamedTempFile>),
    /// The target itself: it exists and is not a regular file.
    InPlace(BufWriter<File>),
}

impl OutputFile {
    /// Starts writing `path` (a symlink is followed to the file it names).
    pub fn create(path: &Path) -> Result<Self> {
        let target = match std::fs::symlink_metadata(path) {
            Ok(m) if m.file_type().is_symlink() => {
                std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
            }
            _ => path.to_path_buf(),
        };
        let name = if target == path {
            path.display().to_string()
        } else {
            format!("{} (a symlink to {})", path.display(), target.display())
        };
        let named = |e| write_error(&name, e);
        let existing = std::fs::metadata(&target).ok();
        if let Some(m) = &existing
            && !m.is_file()
        {
            if m.is_dir() {
                return Err(named(std::io::Error::new(
                    std::io::ErrorKind::IsADirectory,
                    "a directory, not a file",
                )));
            }
            let file = File::create(&target).map_err(named)?;
            return Ok(OutputFile {
                target,
                name,
                sink: Sink::InPlace(BufWriter::with_capacity(1 << 16, file)),
            });
        }
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let file_name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let prefix = format!(".{file_name}.");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".tmp");
        if let Some(permissions) = output_permissions(existing.as_ref()) {
            builder.permissions(permissions);
        }
        let temp = builder.tempfile_in(&dir).map_err(named)?;
        Ok(OutputFile {
            target,
            name,
            sink: Sink::Replacing(BufWriter::with_capacity(1 << 16, temp)),
        })
    }

    /// The file written (after a symlink is followed).
    pub fn path(&self) -> &Path {
        &self.target
    }

    /// How errors name this output: its path, and for a symlink the file
    /// it names as well.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Flushes and syncs the bytes, renames the temporary file over the
    /// target and syncs the directory (best effort: not every file system
    /// syncs a directory). Any failure before the rename leaves the target
    /// as it was.
    pub fn commit(self) -> Result<()> {
        let named = |e| write_error(&self.name, e);
        match self.sink {
            Sink::InPlace(mut out) => out.flush().map_err(named),
            Sink::Replacing(out) => {
                let temp = out.into_inner().map_err(|e| named(e.into_error()))?;
                temp.as_file().sync_all().map_err(named)?;
                temp.persist(&self.target).map_err(|e| named(e.error))?;
                if let Some(dir) = self.target.parent() {
                    let dir = if dir.as_os_str().is_empty() {
                        Path::new(".")
                    } else {
                        dir
                    };
                    if let Ok(d) = File::open(dir) {
                        let _ = d.sync_all();
                    }
                }
                Ok(())
            }
        }
    }
}

/// The permissions of a new output: those of the file it replaces, or
/// what `File::create` gives (0666 less the umask) for a new one; `None`
/// leaves the temporary file's own (where there is no mode to give).
fn output_permissions(existing: Option<&std::fs::Metadata>) -> Option<std::fs::Permissions> {
    if let Some(m) = existing {
        return Some(m.permissions());
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        Some(std::fs::Permissions::from_mode(0o666))
    }
    #[cfg(not(unix))]
    {
        None
    }
}

impl Write for OutputFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match &mut self.sink {
            Sink::Replacing(w) => w.write(buf),
            Sink::InPlace(w) => w.write(buf),
        }
    }

    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        match &mut self.sink {
            Sink::Replacing(w) => w.write_all(buf),
            Sink::InPlace(w) => w.write_all(buf),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match &mut self.sink {
            Sink::Replacing(w) => w.flush(),
            Sink::InPlace(w) => w.flush(),
        }
    }
}

/// A writer that remembers its first failure, so that code which maps
/// write errors into its own (a stream's `writing predictions: ...`) still
/// ends in an [`Error::Write`] naming the output: [`Checked::finish`].
#[derive(Debug)]
pub struct Checked<W> {
    inner: W,
    output: String,
    first_error: Option<std::io::Error>,
}

impl<W: Write> Checked<W> {
    /// Wraps `inner`, named `output` in errors.
    pub fn new(inner: W, output: impl std::fmt::Display) -> Self {
        Checked {
            inner,
            output: output.to_string(),
            first_error: None,
        }
    }

    /// The outcome of the work that wrote through this writer: the first
    /// write error if there was one (whatever `result` says), else
    /// `result`, with the inner writer.
    pub fn finish<T>(self, result: Result<T>) -> Result<(W, T)> {
        match self.first_error {
            Some(reason) => Err(write_error(self.output, reason)),
            None => result.map(|value| (self.inner, value)),
        }
    }

    fn check<T>(&mut self, r: std::io::Result<T>) -> std::io::Result<T> {
        r.map_err(|e| {
            let copy = std::io::Error::new(e.kind(), e.to_string());
            if self.first_error.is_none() {
                self.first_error = Some(e);
            }
            copy
        })
    }
}

impl<W: Write> Write for Checked<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let r = self.inner.write(buf);
        self.check(r)
    }

    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        let r = self.inner.write_all(buf);
        self.check(r)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        let r = self.inner.flush();
        self.check(r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_is_replaced_only_when_committed() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        std::fs::write(&path, "old").unwrap();
        let mut file = OutputFile::create(&path).unwrap();
        file.write_all(b"new, half").unwrap();
        drop(file);
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
        write_file(&path, "new").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new");
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(left.len(), 1, "no temporary file is left: {left:?}");
    }

    #[test]
    fn a_full_device_is_named_in_the_error() {
        if !Path::new("/dev/full").exists() {
            return;
        }
        let e = write_file(Path::new("/dev/full"), vec![0u8; 100]).unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains("/dev/full") && text.contains("No space"),
            "{text}"
        );
    }

    #[test]
    fn the_first_error_of_a_checked_writer_is_kept() {
        #[derive(Debug)]
        struct Failing;
        impl Write for Failing {
            fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
                Err(std::io::Error::from(std::io::ErrorKind::BrokenPipe))
            }
            fn flush(&mut self) -> std::io::Result<()> {
                Ok(())
            }
        }
        let mut w = Checked::new(Failing, STANDARD_OUTPUT);
        assert!(w.write_all(b"x").is_err());
        let e = w.finish(Ok(())).unwrap_err();
        assert!(e.is_closed_pipe(), "{e}");
        assert!(e.to_string().contains("standard output"), "{e}");
    }
}
