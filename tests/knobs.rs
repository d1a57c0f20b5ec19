//! Issue 29: no size knob escapes the work budget. Every option of every
//! command, as the binary's own `--help` lists them (not a hand list), is
//! given the values 4294967295 and 100000 under a small `--max-work`; each run must
//! either be refused or finish, within seconds and under a 2 GiB address
//! space. An option whose value is not a number is refused by the parser
//! (exit 2) and passes trivially; a knob without an estimate runs on until
//! the deadline or the memory limit, and fails.

use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::atomic::Ordering;
use std::time::Duration;

const BIN: &str = env!("CARGO_BIN_EXE_anticipator");
/// The values each option is given: the largest `u32`, and 100,000 (the
/// most instances a study accepts).
const VALUES: [&str; 2] = ["4294967295", "100000"];
/// About 0.2 s of work at the 0.66 ns a weight visit the limit is
/// calibrated on (docs/reliability.md): any run it lets through is short.
const SMALL_WORK: &str = "300000000";
const DEADLINE: Duration = Duration::from_secs(20);

fn repo(p: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(p)
        .display()
        .to_string()
}

fn help(command: &[&str]) -> String {
    let out = Command::new(BIN)
        .args(command)
        .arg("--help")
        .output()
        .unwrap();
    assert!(out.status.success(), "{command:?} --help");
    String::from_utf8(out.stdout).unwrap()
}

/// The subcommands a `--help` lists under "Commands:", `help` aside.
fn subcommands(text: &str) -> Vec<String> {
    text.lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .map(String::from)
        .collect()
}

/// The options of a `--help` that take a value (`--name <VALUE>`).
fn valued_options(text: &str) -> Vec<String> {
    text.lines()
        .filter_map(|l| {
            let t = l.trim_start();
            let t = t
                .strip_prefix("-")
                .and_then(|t| t.split_once(", "))
                .map_or(t, |(_, r)| r);
            let (name, rest) = t.split_once(' ')?;
            (name.starts_with("--") && rest.starts_with('<')).then(|| name.to_string())
        })
        .collect()
}

/// What a command needs to parse at all, kept small: the arguments it
/// requires, on the smallest shipped inputs.
fn base_args(command: &[String], dir: &Path) -> Vec<String> {
    let c25 = repo("chips/ti-tms320c25.ron");
    let etann = repo("chips/intel-80170nx.ron");
    let out = dir.join("out").display().to_string();
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    match command
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["train"] => s(&["--out", &out]),
        ["predict"] => s(&["--input", &repo("tests/data/hawkeye-ball-1.csv")]),
        ["report"] | ["compare"] => s(&["--chips", &c25, "--scenario", "packaging"]),
        ["budget"] => s(&[
            "--chip",
            &c25,
            "--period",
            "0.04",
            "--vision-latency",
            "0.02",
            "--scenario",
            "packaging",
        ]),
        ["sweep"] => s(&[
            "--chip",
            &c25,
            "--param",
            "cycle_ns=100..200",
            "--scenario",
            "packaging",
        ]),
        ["vectors"] => s(&["--chip", &c25, "--out", &out]),
        ["verify"] => s(&[&out]),
        ["figures"] => s(&["--out", &out]),
        ["analog", _] => s(&["--chip", &etann]),
        _ => vec![],
    }
}

/// Runs the binary with `args` in `dir` under a 2 GiB address space,
/// killed at the deadline: `(exit code, stderr, time)`; `None` when killed
/// or ended by a signal.
fn run_bounded(args: &[String], dir: &Path, deadline: Duration) -> (Option<i32>, String, Duration) {
    let mut c = Command::new(BIN);
    c.args(args).current_dir(dir).stdout(Stdio::null());
    crate::common::run_limited(c, deadline)
}

/// Every `(command, option)` pair the binary's help lists.
fn every_valued_option() -> Vec<(Vec<String>, String)> {
    let mut commands: Vec<Vec<String>> = Vec::new();
    for c in subcommands(&help(&[])) {
        let nested = subcommands(&help(&[&c]));
        if nested.is_empty() {
            commands.push(vec![c]);
        } else {
            commands.extend(nested.into_iter().map(|n| vec![c.clone(), n]));
        }
    }
    let mut pairs = Vec::new();
    for command in commands {
        let words: Vec<&str> = command.iter().map(String::as_str).collect();
        for option in valued_options(&help(&words)) {
            if option != "--max-work" {
                pairs.push((command.clone(), option));
            }
        }
    }
    pairs
}

#[test]
fn every_option_at_its_largest_value_is_refused_or_runs_within_the_budget() {
    let pairs = every_valued_option();
    // The walk sees the knobs the issue names (from the help, not listed
    // here to be walked: this only checks the parse found them).
    for (command, option) in [
        ("analog", "--tuning-chips"),
        ("analog", "--chips-sampled"),
        ("experiment", "--runs"),
        ("train", "--max-epochs"),
        ("predict", "--horizon"),
        ("vectors", "--samples"),
    ] {
        assert!(
            pairs.iter().any(|(c, o)| c[0] == command && o == option),
            "{command} {option} not found in the help: {pairs:?}"
        );
    }
    let parsed = std::sync::atomic::AtomicUsize::new(0);
    let parsed = &parsed;
    let failures: Vec<String> = std::thread::scope(|scope| {
        let chunks: Vec<_> = pairs.chunks(pairs.len().div_ceil(2)).collect();
        let handles: Vec<_> = chunks
            .into_iter()
            .map(|chunk| {
                scope.spawn(move || {
                    let mut failed = Vec::new();
                    for ((command, option), value) in chunk
                        .iter()
                        .flat_map(|p| VALUES.iter().map(move |v| (p, *v)))
                    {
                        let dir = tempfile::tempdir().unwrap();
                        let mut args: Vec<String> = command.clone();
                        args.extend(base_args(command, dir.path()));
                        args.extend([option.clone(), value.to_string()]);
                        if help(&command.iter().map(String::as_str).collect::<Vec<_>>())
                            .contains("--max-work")
                        {
                            args.extend(["--max-work".to_string(), SMALL_WORK.to_string()]);
                        }
                        let (code, err, took) = run_bounded(&args, dir.path(), DEADLINE);
                        if code != Some(2) {
                            parsed.fetch_add(1, Ordering::Relaxed);
                        }
                        match code {
                            Some(0..=2) => {}
                            _ => failed.push(format!(
                                "{} ({code:?} after {:.1} s): {}",
                                args.join(" "),
                                took.as_secs_f64(),
                                err.lines().last().unwrap_or_default()
                            )),
                        }
                    }
                    failed
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    assert!(
        failures.is_empty(),
        "knobs past the budget:\n{}",
        failures.join("\n")
    );
    // Most options take a number: the walk must have run them, not only
    // seen the parser refuse the value.
    let ran = parsed.load(Ordering::Relaxed);
    eprintln!(
        "{} options walked at {VALUES:?}, {ran} runs took the value",
        pairs.len()
    );
    assert!(ran > pairs.len(), "{ran} of {} x 2", pairs.len());
}

#[test]
fn the_runner_catches_a_run_past_its_deadline() {
    // A broken case: with the budget raised out of the way, a drift study
    // of 400 instances (20 times the work of the default, which itself
    // measured 3.5-4.2 s on two threads after issue 28) runs past a 3 s
    // deadline, and the runner reports no exit code.
    let dir = tempfile::tempdir().unwrap();
    let args: Vec<String> = [
        "analog",
        "drift",
        "--chip",
        &repo("chips/intel-80170nx.ron"),
        "--chips-sampled",
        "400",
        "--max-work",
        "1000000000000000",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let (code, err, took) = run_bounded(&args, dir.path(), Duration::from_secs(3));
    assert_eq!(code, None, "{err}");
    assert!(took < Duration::from_secs(10), "{took:?}");
    // The help parsers on a made-up help.
    assert_eq!(
        valued_options("  -o, --out <DIR>\n      --flag\n      --n <N>...\n"),
        ["--out", "--n"]
    );
    assert_eq!(
        subcommands("Commands:\n  a  x\n  help  y\n\nOptions:\n"),
        ["a"]
    );
}
