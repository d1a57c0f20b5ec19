//! Issue 29, through the built binary: every failed write ends in exit 1 and
//! a message naming the output, a closed pipe in a quiet exit 0; a run
//! killed part way leaves each target the old file byte for byte, the new
//! one whole, or none; every file a command reads is refused, from
//! `/dev/zero` and from a FIFO that never ends, quickly and in little memory.

use std::io::{Read, Write};
use std::os::unix::fs::FileTypeExt;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use crate::common::{stderr, stdout, temp_dir};

const BIN: &str = env!("CARGO_BIN_EXE_anticipator");
const C25: &str = "chips/ti-tms320c25.ron";
const HAWKEYE: &str = "tests/data/hawkeye-ball-1.csv";

fn command(args: &[&str]) -> Command {
    let mut c = Command::new(BIN);
    c.args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("SOURCE_DATE_EPOCH", "0");
    c
}

/// `/dev/full` as it is on Linux: a character device (a test that replaced
/// it with a file would make every later check here meaningless).
fn dev_full() -> Option<std::fs::File> {
    let meta = std::fs::metadata("/dev/full").ok()?;
    assert!(
        meta.file_type().is_char_device(),
        "/dev/full is not a device"
    );
    Some(
        std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap(),
    )
}

#[test]
fn a_full_disk_fails_every_command_that_writes_naming_the_output() {
    let Some(_) = dev_full() else { return };
    let to_stdout: &[&[&str]] = &[
        &[
            "report",
            "--format",
            "json",
            "--chips",
            C25,
            "--no-cubic",
            "--scenario",
            "straight-line",
        ],
        &["predict", "--input", HAWKEYE],
        &[
            "budget",
            "--chip",
            C25,
            "--period",
            "0.04",
            "--vision-latency",
            "0.01",
        ],
        &["experiment", "table1", "--runs", "1"],
        &["train", "--json", "--max-epochs", "1"],
        // clap's own output too: the help and the version.
        &["--help"],
        &["--version"],
        &["report", "--help"],
    ];
    for args in to_stdout {
        let o = command(args).stdout(dev_full().unwrap()).output().unwrap();
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {e}");
        assert!(
            e.contains("writing standard output") && e.contains("No space left"),
            "{args:?}: {e}"
        );
    }
    let args = ["predict", "--input", HAWKEYE, "--output", "/dev/full"];
    let o = command(&args).output().unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("writing /dev/full") && e.contains("No space left"),
        "{e}"
    );
    // The device is still there: a failed output is never removed.
    dev_full();
}

#[test]
fn a_closed_pipe_is_a_quiet_success() {
    for args in [
        &["predict", "--input", HAWKEYE][..],
        &["report", "--chips", C25, "--no-cubic", "--format", "json"][..],
        &["report", "--help"][..],
    ] {
        let mut child = command(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut first = [0u8; 16];
        child.stdout.take().unwrap().read_exact(&mut first).unwrap();
        // The reader has gone (the pipe closed when `stdout` was dropped).
        let o = child.wait_with_output().unwrap();
        let e = stderr(&o);
        assert!(o.status.success(), "{args:?}: {e}");
        assert!(!e.contains("error"), "{args:?}: {e}");
    }
    // The help on a pipe that stays open: all of it, exit 0, as clap gave it.
    let o = command(&["report", "--help"]).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("Usage: anticipator report"),
        "{}",
        stdout(&o)
    );
    let o = command(&["--version"]).output().unwrap();
    assert_eq!(
        stdout(&o),
        format!("anticipator {}\n", env!("CARGO_PKG_VERSION"))
    );
    // A refused flag stays clap's exit 2 with its message on standard error.
    let o = command(&["report", "--no-such-flag"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

/// Every regular file of `dir` whose name does not start with `.` (a
/// temporary file a killed run left), with its bytes.
fn visible_files(dir: &Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    let mut files = std::collections::BTreeMap::new();
    if let Ok(entries) = std::fs::read_dir(dir) {
        for entry in entries {
            let entry = entry.unwrap();
            let name = entry.file_name().to_string_lossy().into_owned();
            if !name.starts_with('.') {
                files.insert(name, std::fs::read(entry.path()).unwrap());
            }
        }
    }
    files
}

fn kill_after(mut child: Child, ms: u64) {
    std::thread::sleep(Duration::from_millis(ms));
    let _ = child.kill(); // SIGKILL
    let _ = child.wait();
}

const KILL_AFTER_MS: [u64; 7] = [5, 20, 50, 90, 140, 200, 300];

#[test]
fn a_killed_report_out_leaves_each_page_old_or_new_never_half() {
    let dir = temp_dir();
    let report = |latency: &str, out: &Path| {
        let out = out.to_str().unwrap().to_string();
        let args = [
            "report",
            "--chips",
            C25,
            "--no-cubic",
            "--scenario",
            "straight-line",
            "--vision-latency",
            latency,
            "--out",
            &out,
        ];
        let mut c = command(&args);
        c.stdout(Stdio::null()).stderr(Stdio::null());
        c
    };
    // The pages name the command line, so the new pages to expect are
    // those a complete run into the same directory writes.
    let old_dir = dir.path().join("old");
    assert!(report("0.01", &old_dir).status().unwrap().success());
    let old = visible_files(&old_dir);
    assert!(old.contains_key("report.md") && old.contains_key("files.sha256"));
    for ms in KILL_AFTER_MS {
        let target = dir.path().join(format!("killed-{ms}"));
        std::fs::create_dir(&target).unwrap();
        for (name, bytes) in &old {
            std::fs::write(target.join(name), bytes).unwrap();
        }
        kill_after(report("0.02", &target).spawn().unwrap(), ms);
        let killed = visible_files(&target);
        assert!(report("0.02", &target).status().unwrap().success());
        let new = visible_files(&target);
        assert_eq!(
            killed.len(),
            old.len(),
            "killed after {ms} ms: a page is missing"
        );
        for (name, bytes) in killed {
            assert!(
                old.get(&name) == Some(&bytes) || new.get(&name) == Some(&bytes),
                "killed after {ms} ms: {name} is neither the old file nor the new one"
            );
        }
    }
}

#[test]
fn a_killed_predict_output_leaves_the_old_file_or_none() {
    let dir = temp_dir();
    let mut csv = String::from("t,x,y,theta\n");
    for k in 0..60_000 {
        let s = f64::from(k) * 0.02;
        csv.push_str(&format!(
            "{:.2},{:.3},{:.3},{:.3}\n",
            s,
            300.0 * (0.5 * s).sin(),
            200.0 * (0.3 * s).cos(),
            30.0 * (0.2 * s).sin()
        ));
    }
    let input = dir.path().join("in.csv");
    std::fs::write(&input, csv).unwrap();
    let predict = |input: &Path, output: &Path| {
        let mut c = command(&[
            "predict",
            "--input",
            input.to_str().unwrap(),
            "--output",
            output.to_str().unwrap(),
        ]);
        c.stdout(Stdio::null()).stderr(Stdio::null());
        c
    };
    let new_file = dir.path().join("new.csv");
    assert!(predict(&input, &new_file).status().unwrap().success());
    let new = std::fs::read(&new_file).unwrap();
    let old_file = dir.path().join("old.csv");
    assert!(
        predict(Path::new(HAWKEYE), &old_file)
            .status()
            .unwrap()
            .success()
    );
    let old = std::fs::read(&old_file).unwrap();
    for ms in KILL_AFTER_MS {
        for had_old in [true, false] {
            let target = dir.path().join(format!("out-{ms}-{had_old}.csv"));
            if had_old {
                std::fs::write(&target, &old).unwrap();
            }
            kill_after(predict(&input, &target).spawn().unwrap(), ms);
            match std::fs::read(&target) {
                Ok(bytes) => assert!(
                    bytes == new || (had_old && bytes == old),
                    "killed after {ms} ms: {} bytes, neither the old file ({}) nor the new ({})",
                    bytes.len(),
                    old.len(),
                    new.len()
                ),
                Err(_) => assert!(!had_old, "killed after {ms} ms: the old file is gone"),
            }
        }
    }
}

/// A FIFO at `path` that a thread keeps full of zeros until the returned
/// flag is set. The thread holds it open for reading and writing, so the
/// command's opens never block and its reads never see an end.
fn endless_fifo(path: &Path) -> Arc<AtomicBool> {
    let c = std::ffi::CString::new(path.to_str().unwrap()).unwrap();
    // SAFETY: `c` is a valid NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0, "mkfifo");
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    let path = path.to_path_buf();
    std::thread::spawn(move || {
        use std::os::unix::fs::OpenOptionsExt;
        let mut fifo = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .custom_flags(libc::O_NONBLOCK)
            .open(&path)
            .unwrap();
        let zeros = vec![0u8; 1 << 16];
        while !flag.load(Ordering::Relaxed) {
            if fifo.write(&zeros).is_err() {
                std::thread::sleep(Duration::from_micros(200));
            }
        }
    });
    stop
}

/// Runs `args` under a 2 GiB address-space limit (a reader that escapes its
/// cap fails instead of taking the machine) and a 10 s watchdog; returns the
/// exit code, standard error, the wall time and the peak resident set in kB
/// of the binary alone. The peak comes from GNU time (`/usr/bin/time -f
/// %M`): a child's own `ru_maxrss` would include this test process's, which
/// the kernel carries into a child at fork and exec.
fn run_measured(args: &[String]) -> (Option<i32>, String, Duration, i64) {
    let dir = temp_dir();
    let peak = dir.path().join("peak");
    let mut c = Command::new("/usr/bin/time");
    c.arg("-o")
        .arg(&peak)
        .args(["-f", "%M", BIN])
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::null());
    let (code, err, elapsed) = crate::common::run_limited(c, Duration::from_secs(10));
    // GNU time exits with the command's status and writes the peak last.
    let peak_kb = std::fs::read_to_string(&peak)
        .ok()
        .and_then(|t| t.lines().last().and_then(|l| l.trim().parse().ok()))
        .unwrap_or(i64::MAX);
    (code, err, elapsed, peak_kb)
}

#[test]
fn every_file_a_command_reads_is_refused_from_dev_zero_and_an_endless_fifo() {
    if !Path::new("/dev/zero").exists() || !Path::new("/usr/bin/time").exists() {
        // CI installs GNU time (.ci/run): there the check must run.
        assert!(
            std::env::var_os("CI").is_none(),
            "CI=true but /dev/zero or /usr/bin/time is missing: the memory check cannot run"
        );
        return;
    }
    let dir = temp_dir();
    let fifo = dir.path().join("endless");
    let stop = endless_fifo(&fifo);
    // A vectors directory whose manifest never ends.
    let vectors_fifo = dir.path().join("vectors-fifo");
    std::fs::create_dir(&vectors_fifo).unwrap();
    let stop_manifest = endless_fifo(&vectors_fifo.join("manifest.json"));
    let vectors_out = dir.path().join("vectors-out");
    let out = vectors_out.to_str().unwrap();
    // Every flag that names a file to read, with the rest of its command.
    let cases: Vec<Vec<&str>> = vec![
        vec!["predict", "--input", "FILE"],
        vec!["predict", "--input", "FILE", "--input-format", "binary"],
        vec!["predict", "--model", "FILE", "--input", HAWKEYE],
        vec!["report", "--chips", "FILE", "--no-cubic"],
        vec!["report", "--input", "FILE", "--chips", C25],
        vec!["report", "--model", "FILE", "--chips", C25],
        vec!["report", "--scenario", "FILE", "--chips", C25],
        vec!["compare", "--chips", "FILE"],
        vec!["compare", "--model", "FILE", "--chips", C25],
        vec!["compare", "--scenario", "FILE", "--chips", C25],
        vec![
            "budget",
            "--chip",
            "FILE",
            "--period",
            "0.04",
            "--vision-latency",
            "0.01",
        ],
        vec![
            "budget",
            "--model",
            "FILE",
            "--chip",
            C25,
            "--period",
            "0.04",
            "--vision-latency",
            "0.01",
        ],
        vec![
            "sweep",
            "--chip",
            "FILE",
            "--param",
            "weight_frac_bits=12..13",
        ],
        vec![
            "sweep",
            "--model",
            "FILE",
            "--chip",
            C25,
            "--param",
            "weight_frac_bits=12..13",
        ],
        vec![
            "sweep",
            "--scenario",
            "FILE",
            "--chip",
            C25,
            "--param",
            "weight_frac_bits=12..13",
        ],
        vec!["vectors", "--chip", "FILE", "--out", out],
        vec!["vectors", "--model", "FILE", "--chip", C25, "--out", out],
        vec!["vectors", "--scenario", "FILE", "--chip", C25, "--out", out],
        vec!["verify", "FILE"],
        vec!["analog", "error-budget", "--chip", "FILE"],
        vec!["analog", "error-budget", "--model", "FILE"],
        vec!["analog", "error-budget", "--scenario", "FILE"],
    ];
    let mut worst = (Duration::ZERO, 0);
    for file in ["/dev/zero", fifo.to_str().unwrap()] {
        for case in &cases {
            let args: Vec<String> = case
                .iter()
                .map(|a| if *a == "FILE" { file } else { a }.to_string())
                .collect();
            let (code, e, elapsed, rss_kb) = run_measured(&args);
            assert_eq!(code, Some(1), "{args:?}: {e}");
            assert!(
                !e.contains("panicked") && e.contains("error"),
                "{args:?}: {e}"
            );
            assert!(
                elapsed < Duration::from_secs(2),
                "{args:?}: refused after {elapsed:?}: {e}"
            );
            assert!(rss_kb < 64 * 1024, "{args:?}: {rss_kb} kB at the peak: {e}");
            worst = (worst.0.max(elapsed), worst.1.max(rss_kb));
        }
    }
    let vectors_fifo = vectors_fifo.to_str().unwrap().to_string();
    let (code, e, elapsed, rss_kb) = run_measured(&["verify".into(), vectors_fifo]);
    assert_eq!(code, Some(1), "{e}");
    assert!(e.contains("manifest.json") && e.contains("cap"), "{e}");
    assert!(elapsed < Duration::from_secs(2) && rss_kb < 64 * 1024);
    stop.store(true, Ordering::Relaxed);
    stop_manifest.store(true, Ordering::Relaxed);
    println!(
        "slowest refusal {:?}, largest peak resident set {} kB",
        worst.0.max(elapsed),
        worst.1.max(rss_kb)
    );
}

#[test]
fn outputs_that_are_not_regular_files_are_written_in_place() {
    // `--output /dev/stdout` is a symlink to a pipe here: nothing to rename
    // over, so the bytes go straight to it.
    let o = command(&["predict", "--input", HAWKEYE, "--output", "/dev/stdout"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        String::from_utf8_lossy(&o.stdout).starts_with("t,x,y,z,"),
        "{}",
        stderr(&o)
    );
}

/// The commands issue 29's first list did not name: each one's standard
/// output on a full disk, and each file it writes (an output directory's
/// page or file made a symlink to `/dev/full`, which the writer follows and
/// writes in place) ends in exit 1 naming the output, the file the symlink
/// names, and the OS error.
#[test]
fn a_full_disk_fails_vectors_verify_compare_sweep_figures_and_train_too() {
    let Some(_) = dev_full() else { return };
    let dir = temp_dir();
    let v = dir.path().join("v");
    let v = v.to_str().unwrap();
    let o = command(&["vectors", "--chip", C25, "--samples", "8", "--out", v])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let sweep = [
        "sweep",
        "--chip",
        C25,
        "--param",
        "cycle_ns=50..100:50",
        "--scenario",
        "straight-line",
    ];
    let compare = ["compare", "--chips", C25, "--scenario", "straight-line"];
    let vectors = ["vectors", "--chip", C25, "--samples", "8", "--out", v];
    let to_stdout: &[&[&str]] = &[
        &vectors,
        &["verify", v],
        &compare,
        &sweep,
        &["analog", "error-budget", "--format", "json"],
    ];
    for args in to_stdout {
        let o = command(args).stdout(dev_full().unwrap()).output().unwrap();
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {e}");
        assert!(
            e.contains("writing standard output") && e.contains("No space left"),
            "{args:?}: {e}"
        );
    }
    // `--out /dev/full` is not a directory: refused naming it and the OS error.
    let o = command(&[
        "vectors",
        "--chip",
        C25,
        "--samples",
        "8",
        "--out",
        "/dev/full",
    ])
    .output()
    .unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("/dev/full") && e.contains("os error"), "{e}");
    // One file of each output directory on the full disk.
    let link = |dir: &Path, name: &str| {
        std::fs::create_dir_all(dir).unwrap();
        let p = dir.join(name);
        std::os::unix::fs::symlink("/dev/full", &p).unwrap();
        p
    };
    let out = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    // A command's words followed by `extra`.
    let argv = |base: &[&str], extra: &[String]| -> Vec<String> {
        base.iter()
            .map(|s| s.to_string())
            .chain(extra.iter().cloned())
            .collect()
    };
    let cases: Vec<(Vec<String>, &str, &str)> = vec![
        (argv(&vectors[..6], &[out("v2")]), "v2", "vectors.h"),
        (
            argv(&sweep, &["--out".into(), out("s")]),
            "s",
            "sweep-cycle_ns.json",
        ),
        (
            argv(&compare, &["--out".into(), out("c")]),
            "c",
            "compare.csv",
        ),
        (
            argv(&["figures", "--out"], &[out("f")]),
            "f",
            "fig5_packaging_outlines.png",
        ),
        (
            argv(
                &["train", "--max-epochs", "1", "--out"],
                &[out("t/model.json")],
            ),
            "t",
            "model.json",
        ),
    ];
    for (args, sub, file) in &cases {
        let target = link(&dir.path().join(sub), file);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = command(&args).output().unwrap();
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {e}");
        // The error names the path given and the file it stands for: a
        // user who typed `out/x.png` learns it was a link to a full disk.
        let named = format!(
            "writing {} (a symlink to /dev/full): No space left",
            target.display()
        );
        assert!(e.contains(&named), "{args:?}: {e}");
    }
    // The same through `predict --output`, its stream's first error included.
    let target = link(&dir.path().join("p"), "predictions.csv");
    let o = command(&[
        "predict",
        "--input",
        HAWKEYE,
        "--output",
        target.to_str().unwrap(),
    ])
    .output()
    .unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    let named = format!("writing {} (a symlink to /dev/full)", target.display());
    assert!(e.contains(&named) && e.contains("No space left"), "{e}");
    // Broken case: a plain file is named as itself, with no symlink said.
    let plain = dir.path().join("p/plain.csv");
    let o = command(&[
        "predict",
        "--input",
        HAWKEYE,
        "--output",
        plain.to_str().unwrap(),
    ])
    .output()
    .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stderr(&o).contains("symlink"), "{}", stderr(&o));
    // The vectors directory whose header failed has no manifest: a reader
    // never takes it for a complete one.
    assert!(!dir.path().join("v2/manifest.json").exists());
    dev_full();
}
