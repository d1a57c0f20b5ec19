//! Helpers shared by the integration tests.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A fresh temporary directory.
pub fn temp_dir() -> tempfile::TempDir {
    tempfile::tempdir().expect("temporary directory")
}

/// Runs the `anticipator` binary with `args`.
pub fn run_cli(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_anticipator"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the binary runs")
}

/// Standard output as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Writes `text` to `name` in `dir`.
pub fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> PathBuf {
    let p = dir.path().join(name);
    std::fs::write(&p, text).expect("write test file");
    p
}

/// The text of a shipped chip file, for tests that edit it.
pub fn chip_text(name: &str) -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("chips")
        .join(name);
    std::fs::read_to_string(path).unwrap()
}

/// Parses and validates an edited chip file's text, named `test.ron` in errors.
pub fn load_chip_text(
    text: &str,
) -> anticipator::Result<anticipator::hardware::chip_file::ChipFile> {
    let chip =
        anticipator::hardware::chip_file::ChipFile::parse(text, std::path::Path::new("test.ron"))?;
    chip.validate("test.ron")?;
    Ok(chip)
}

/// How many chip files `chips/` holds: what a run over the directory (the
/// default) must show a row of, counted from the directory, not the code.
pub fn shipped_chip_files() -> usize {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("chips");
    std::fs::read_dir(dir)
        .expect("chips/ is readable")
        .filter(|e| {
            e.as_ref()
                .is_ok_and(|e| e.path().extension().is_some_and(|x| x == "ron"))
        })
        .count()
}

/// Runs `command` (its stderr piped) in a process group of its own under a
/// 2 GiB address space, killing the group at `deadline`: `(exit code,
/// stderr, time)`, the code `None` when killed or ended by a signal.
pub fn run_limited(
    mut command: Command,
    deadline: std::time::Duration,
) -> (Option<i32>, String, std::time::Duration) {
    use std::io::Read;
    use std::os::unix::process::CommandExt;
    use std::sync::Arc;
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::time::{Duration, Instant};
    command.stderr(std::process::Stdio::piped());
    // SAFETY: setrlimit and setpgid are async-signal-safe; nothing else
    // runs in the hook.
    unsafe {
        command.pre_exec(|| {
            let limit = libc::rlimit {
                rlim_cur: 2 << 30,
                rlim_max: 2 << 30,
            };
            if libc::setrlimit(libc::RLIMIT_AS, &limit) != 0 || libc::setpgid(0, 0) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    let start = Instant::now();
    let mut child = command.spawn().unwrap();
    let group = child.id() as libc::pid_t;
    let done = Arc::new(AtomicBool::new(false));
    let watched = done.clone();
    let watchdog = std::thread::spawn(move || {
        let until = Instant::now() + deadline;
        while !watched.load(Ordering::Relaxed) && Instant::now() < until {
            std::thread::sleep(Duration::from_millis(20));
        }
        if !watched.load(Ordering::Relaxed) {
            // SAFETY: signals the process group this helper made for the run.
            unsafe { libc::kill(-group, libc::SIGKILL) };
        }
    });
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    let status = child.wait().unwrap();
    let elapsed = start.elapsed();
    done.store(true, Ordering::Relaxed);
    watchdog.join().unwrap();
    (status.code(), err, elapsed)
}

// The quotes a model doc makes of the binary's output (issue 29: docs that
// quote the binary are checked by it): tests/dsp_docs.rs, tests/model_docs.rs.

/// One quote: every occurrence of `prefix` in the page (white space
/// collapsed) must be followed by the next of `values`, in order, and
/// there must be exactly as many occurrences as values.
pub struct Quote {
    pub prefix: String,
    pub values: Vec<String>,
}

pub fn quote(prefix: &str, values: &[String]) -> Quote {
    Quote {
        prefix: prefix.to_string(),
        values: values.to_vec(),
    }
}

/// `s` with every run of white space (line breaks too) as one space.
pub fn collapse(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        if c.is_whitespace() {
            if !out.ends_with(' ') {
                out.push(' ');
            }
        } else {
            out.push(c);
        }
    }
    out
}

/// Checks `doc` against `quotes`; the first stale or missing quote as an error.
pub fn check_quotes(doc: &str, quotes: &[Quote]) -> Result<(), String> {
    let doc = collapse(doc);
    for q in quotes {
        let prefix = collapse(&q.prefix);
        let found: Vec<usize> = doc.match_indices(&prefix).map(|(i, _)| i).collect();
        if found.len() != q.values.len() {
            return Err(format!(
                "`{prefix}` occurs {} times, the test expects {} ({:?})",
                found.len(),
                q.values.len(),
                q.values
            ));
        }
        for (at, want) in found.iter().zip(&q.values) {
            let rest = &doc[at + prefix.len()..];
            let want = collapse(want);
            if !rest.starts_with(&want) {
                let got: String = rest.chars().take(want.chars().count().max(12)).collect();
                return Err(format!(
                    "after `{prefix}` the page says `{got}`, the binary gives `{want}`"
                ));
            }
        }
    }
    Ok(())
}

/// The text of `docs/NAME`.
pub fn page(name: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("docs")
            .join(name),
    )
    .unwrap()
}

/// `docs/NAME` against `quotes`, then each `broken` edit of it (a changed
/// digit, a renamed label) must fail.
pub fn check_page(name: &str, quotes: &[Quote], broken: &[(&str, &str)]) {
    let text = page(name);
    if let Err(e) = check_quotes(&text, quotes) {
        panic!("docs/{name} is stale: {e}");
    }
    for (from, to) in broken {
        let edited = text.replacen(from, to, 1);
        assert!(
            edited != text,
            "the broken case edits docs/{name}: {from:?}"
        );
        assert!(
            check_quotes(&edited, quotes).is_err(),
            "docs/{name} with {from:?} -> {to:?} passed"
        );
    }
}

/// `12774` as the model docs write it: `12,774`.
pub fn commas(v: u64) -> String {
    let s = v.to_string();
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// A number as the page writes it: groups of three digits apart from 10 000 on
/// (and 1 000 to 9 999 too, as the page does).
pub fn n(v: u64) -> String {
    let s = v.to_string();
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(' ');
        }
        out.push(c);
    }
    out
}

/// Runs `vectors` on the chip file text `chip` with `extra` flags into
/// `v/` of a fresh directory, which it returns; the run must succeed.
pub fn run_vectors(chip: &str, extra: &[&str]) -> tempfile::TempDir {
    let dir = temp_dir();
    let file = dir.path().join("chip.ron");
    std::fs::write(&file, chip).unwrap();
    let out = dir.path().join("v");
    let mut args = vec!["vectors", "--chip", file.to_str().unwrap()];
    args.extend_from_slice(extra);
    args.extend(["--out", out.to_str().unwrap()]);
    let o = run_cli(&args);
    assert!(o.status.success(), "vectors: {}", stderr(&o));
    dir
}

/// A vectors CSV as `(columns, rows)`.
pub fn read_vectors_csv(path: &Path) -> (Vec<String>, Vec<Vec<i64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let cols = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    (cols, rows)
}
