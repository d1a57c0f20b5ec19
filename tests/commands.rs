//! End to end: the deployment commands (compare, sweep, budget) and the
//! others (vectors, verify, analog, experiment, figures) run through the
//! binary with their documented flags, and refuse bad input with a clear
//! error and a non-zero exit, never a panic. Off a terminal no progress bar
//! is drawn, so a command that succeeds leaves standard error empty.

use std::process::Output;

use crate::common::{run_cli, stderr, stdout, temp_dir, write};

fn ok(args: &[&str]) -> Output {
    let o = run_cli(args);
    assert!(o.status.success(), "{args:?} failed: {}", stderr(&o));
    assert_eq!(
        stderr(&o),
        "",
        "{args:?}: nothing on stderr (no progress bar off a terminal)"
    );
    o
}

/// Runs `args` that write files: succeeds, and standard error holds only
/// one `wrote FILE` line per file written.
fn ok_writing(args: &[&str]) -> Output {
    let o = run_cli(args);
    assert!(o.status.success(), "{args:?} failed: {}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.lines().all(|l| l.starts_with("wrote ")),
        "{args:?}: only the files written on stderr: {e}"
    );
    o
}

/// Runs `args`, expects a non-zero exit, an `error:` naming every one of
/// `expect`, and no panic.
fn refused(args: &[&str], expect: &[&str]) -> String {
    let o = run_cli(args);
    let e = stderr(&o);
    assert!(
        !o.status.success(),
        "{args:?} must fail; stdout: {}",
        stdout(&o)
    );
    assert!(!e.contains("panicked"), "{args:?} panicked: {e}");
    assert!(e.contains("error"), "{args:?}: {e}");
    for x in expect {
        assert!(e.contains(x), "{args:?}: {x:?} not in {e}");
    }
    e
}

fn json(o: &Output) -> serde_json::Value {
    serde_json::from_str(&stdout(o)).expect("JSON on stdout")
}

const C25: &str = "chips/ti-tms320c25.ron";
const CNU: &str = "chips/ns-cnu3232s.ron";

#[test]
fn compare_writes_table_plots_and_formats() {
    let dir = temp_dir();
    let out = dir.path().join("plots");
    let o = ok_writing(&[
        "compare",
        "--chips",
        C25,
        CNU,
        "--scenario",
        "packaging",
        "--out",
        out.to_str().unwrap(),
        "--vision-latency",
        "0.02",
        "--seed",
        "3",
    ]);
    let md = stdout(&o);
    for x in [
        "| TI TMS320C25 | 1 |",
        "Neural Semiconductor CNU3232S",
        "paper's cubic",
        "Scenarios: packaging",
    ] {
        assert!(md.contains(x), "{x}: {md}");
    }
    for f in ["compare.png", "compare.svg"] {
        assert!(std::fs::metadata(out.join(f)).unwrap().len() > 5000, "{f}");
    }
    let j = json(&ok(&[
        "compare", "--chips", "chips", "--format", "json", "--object", "spatial",
    ]));
    let rows = j["rows"].as_array().unwrap();
    assert_eq!(
        rows.len(),
        3 + crate::common::shipped_chip_files() + 6 + 2 * 3,
        "three references, every chip file, the six classical predictors and the three least-squares FIR programs of each fixed-point DSP, C25 and C50 (issue 13)"
    );
    assert!(rows.iter().any(|r| r["pareto"] == true));
    assert!(!j["scenarios"].as_array().unwrap().is_empty());
    let csv = stdout(&ok(&[
        "compare",
        "--chips",
        C25,
        "--scenario",
        "circle",
        "--format",
        "csv",
    ]));
    assert!(
        csv.starts_with("name,chip_file,parts,accuracy_loss_pct"),
        "{csv}"
    );
    // header, three references, the C25, six classical predictors and the
    // C25's three least-squares FIR programs (issue 13)
    assert_eq!(csv.lines().count(), 1 + 4 + 6 + 3);
    // A vision system that eats the whole period: nothing fits.
    let md = stdout(&ok(&[
        "compare",
        "--chips",
        C25,
        "--scenario",
        "packaging",
        "--vision-latency",
        "0.04",
    ]));
    assert!(md.contains("| NO |"), "{md}");
}

#[test]
fn compare_refuses_bad_input() {
    refused(
        &["compare", "--chips", "chips/nope.ron"],
        &["chips/nope.ron"],
    );
    refused(
        &["compare", "--scenario", "no-such-scenario"],
        &["no-such-scenario"],
    );
    refused(&["compare", "--object", "cubic"], &["cubic"]);
    let dir = temp_dir();
    let bad = write(&dir, "bad.ron", "ChipFile(name: \"x\")");
    refused(&["compare", "--chips", bad.to_str().unwrap()], &["bad.ron"]);
}

#[test]
fn sweep_prints_table_json_and_csv_with_the_budget() {
    let common = [
        "--scenario",
        "packaging",
        "--period",
        "0.04",
        "--vision-latency",
        "0.02",
        "--seed",
        "1",
    ];
    let mut args = vec![
        "sweep",
        "--chip",
        CNU,
        "--param",
        "weight_bits=4..10:2",
        "--budget",
        "0.05",
    ];
    args.extend(common);
    let md = stdout(&ok(&args));
    assert!(
        md.contains("# Sweep of Neural Semiconductor CNU3232S over `digital.weight_bits`"),
        "{md}"
    );
    assert_eq!(
        md.lines()
            .filter(|l| l.starts_with("| ") && !l.starts_with("| digital"))
            .count(),
        4
    );
    assert!(
        md.contains("Cheapest setting (smallest value) from which every more expensive value also meets it: `digital.weight_bits = "),
        "{md}"
    );
    args.extend(["--format", "json"]);
    let j = json(&ok(&args));
    assert_eq!(j["parameter"], "digital.weight_bits");
    assert_eq!(j["points"].as_array().unwrap().len(), 4);
    assert!(j["cheapest_within_budget"].as_f64().unwrap() >= 4.0);
    // A dotted path, an unset per-layer field, CSV.
    let csv = stdout(&ok(&[
        "sweep",
        "--chip",
        C25,
        "--param",
        "dsp.formats.weight_frac_bits=8..12:2",
        "--scenario",
        "circle",
        "--format",
        "csv",
    ]));
    // The first column is named for the parameter, as in the saved CSV.
    assert!(
        csv.starts_with("dsp.formats.weight_frac_bits,position_rms_pct"),
        "{csv}"
    );
    assert!(!csv.starts_with("value,"), "{csv}");
    assert_eq!(csv.lines().count(), 1 + 3);
    // The default scenarios, a clock sweep.
    let md = stdout(&ok(&[
        "sweep",
        "--chip",
        C25,
        "--param",
        "cycle_ns=100..200:50",
        "--object",
        "planar",
    ]));
    assert!(md.contains("| 200 |"), "{md}");
}

#[test]
fn sweep_takes_a_factor_step_for_table_sizes() {
    let csv = stdout(&ok(&[
        "sweep",
        "--chip",
        C25,
        "--param",
        "entries=64..1024:x2",
        "--scenario",
        "packaging",
        "--format",
        "csv",
    ]));
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let values: Vec<f64> = rows.iter().map(|r| r[0].parse().unwrap()).collect();
    assert_eq!(values, vec![64.0, 128.0, 256.0, 512.0, 1024.0]);
    // A finer sigmoid table never loses accuracy.
    let loss: Vec<f64> = rows.iter().map(|r| r[1].parse().unwrap()).collect();
    assert!(loss.windows(2).all(|w| w[1] <= w[0]), "{loss:?}");
    // Without the factor, 64..1024:320 lands on 384, which the file refuses.
    refused(
        &[
            "sweep",
            "--chip",
            C25,
            "--param",
            "entries=64..1024:320",
            "--scenario",
            "packaging",
        ],
        &["dsp.sigmoid.entries", "power of two"],
    );
}

#[test]
fn sweep_refuses_bad_input_clearly() {
    let sweep = |param: &str, expect: &[&str]| {
        refused(
            &[
                "sweep",
                "--chip",
                C25,
                "--param",
                param,
                "--scenario",
                "packaging",
            ],
            expect,
        )
    };
    sweep("word_bits", &["--param", "NAME=FROM..TO"]);
    sweep("word_bits=4-16", &["FROM..TO"]);
    sweep("word_bits=16..4", &["FROM <= TO"]);
    sweep("word_bits=4..16:0", &["STEP > 0"]);
    sweep("word_bits=a..16", &["\"a\" is not a number"]);
    sweep("word_bits=0..1000000", &["at most"]);
    // An unknown field lists the real ones.
    let e = sweep(
        "weight_bits=4..8",
        &[
            "weight_bits",
            "dsp.word_bits",
            "dsp.formats.weight_frac_bits",
        ],
    );
    assert!(e.contains("fields:"), "{e}");
    // Values the file refuses.
    sweep("word_bits=8..16:8", &["dsp.word_bits", "16-bit"]);
    sweep("word_bits=15.5..16.5", &["whole numbers"]);
    sweep("entries=100..101", &["sigmoid.entries"]);
    refused(
        &["sweep", "--chip", CNU, "--param", "clock_hz=1e6..2e6:1e6"],
        &["ambiguous", "host.clock_hz"],
    );
    refused(
        &["sweep", "--chip", CNU, "--param", "weight_bits=0..2"],
        &["weight_bits"],
    );
    refused(
        &[
            "sweep",
            "--chip",
            "chips/missing.ron",
            "--param",
            "word_bits=16..16",
        ],
        &["chips/missing.ron"],
    );
    refused(
        &[
            "sweep",
            "--chip",
            C25,
            "--param",
            "word_bits=16..16",
            "--budget=-1",
        ],
        &["--budget"],
    );
    refused(&["sweep", "--chip", C25], &["--param"]);
}

#[test]
fn budget_reports_stages_and_strict_fails_ci() {
    let md = stdout(&ok(&[
        "budget",
        "--chip",
        C25,
        "--period",
        "0.04",
        "--vision-latency",
        "0.02",
        "--scenario",
        "packaging",
    ]));
    for x in [
        "## Latency budget: TI TMS320C25",
        "| sensor and vision | vision system | 20.0 ms",
        "| layer 1 | dsp |",
        "| slack |",
        "meets the deadline",
    ] {
        assert!(md.contains(x), "{x}: {md}");
    }
    let j = json(&ok(&[
        "budget",
        "--period",
        "0.04",
        "--vision-latency",
        "0.02",
        "--format",
        "json",
        "--object",
        "spatial",
    ]));
    let all = j.as_array().unwrap();
    assert_eq!(
        all.len(),
        crate::common::shipped_chip_files(),
        "every chip file"
    );
    for b in all {
        let sum: f64 = b["lines"]
            .as_array()
            .unwrap()
            .iter()
            .map(|l| l["worst_seconds"].as_f64().unwrap())
            .sum();
        assert!((sum - b["total_worst"].as_f64().unwrap()).abs() < 1e-12);
    }
    // Too short: says so; only --strict makes it fail.
    let short = [
        "budget",
        "--chip",
        C25,
        "--period",
        "0.004",
        "--vision-latency",
        "0.0035",
        "--scenario",
        "packaging",
    ];
    let o = ok(&short);
    assert!(
        stdout(&o).contains("the worst case misses the deadline by"),
        "{}",
        stdout(&o)
    );
    let mut strict = short.to_vec();
    strict.push("--strict");
    let o = run_cli(&strict);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("budget not met: TI TMS320C25"),
        "{}",
        stderr(&o)
    );
    assert!(stdout(&o).contains("misses the deadline"));
    let mut strict_ok = strict.clone();
    strict_ok[4] = "0.04";
    ok(&strict_ok);
}

#[test]
fn budget_refuses_bad_input() {
    refused(
        &[
            "budget",
            "--chip",
            "chips/missing.ron",
            "--period",
            "0.04",
            "--vision-latency",
            "0.02",
        ],
        &["chips/missing.ron"],
    );
    refused(
        &[
            "budget",
            "--chip",
            C25,
            "--period=-1",
            "--vision-latency",
            "0.02",
        ],
        &["--period"],
    );
    refused(
        &[
            "budget",
            "--chip",
            C25,
            "--period",
            "0.04",
            "--vision-latency=-0.02",
        ],
        &["--vision-latency"],
    );
    refused(
        &[
            "budget",
            "--chip",
            C25,
            "--period",
            "0.04",
            "--vision-latency",
            "0.02",
            "--format",
            "csv",
        ],
        &["possible values: md, json"],
    );
    refused(
        &["budget", "--chip", C25, "--vision-latency", "0.02"],
        &["--period"],
    );
}

#[test]
fn vectors_and_verify_round_trip_and_catch_a_change() {
    let dir = temp_dir();
    let out = dir.path().join("c25");
    let o = ok(&[
        "vectors",
        "--chip",
        C25,
        "--scenario",
        "circle",
        "--samples",
        "12",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(json(&o).is_object());
    ok(&["verify", out.to_str().unwrap()]);
    let cnu = dir.path().join("cnu");
    ok(&[
        "vectors",
        "--chip",
        CNU,
        "--samples",
        "8",
        "--out",
        cnu.to_str().unwrap(),
    ]);
    ok(&["verify", cnu.to_str().unwrap()]);
    // One changed bias: verify fails.
    let f = out.join("biases_l1.csv");
    let text = std::fs::read_to_string(&f).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let (unit, bias) = lines[1].split_once(',').unwrap();
    let changed = format!("{unit},{}", bias.parse::<i64>().unwrap() + 1);
    lines[1] = changed;
    std::fs::write(&f, lines.join("\n") + "\n").unwrap();
    refused(&["verify", out.to_str().unwrap()], &[]);
    refused(
        &["verify", dir.path().join("none").to_str().unwrap()],
        &["none"],
    );
    refused(
        &[
            "vectors",
            "--chip",
            "chips/intel-80170nx.ron",
            "--out",
            dir.path().join("a").to_str().unwrap(),
        ],
        &["bit-exact"],
    );
    refused(
        &[
            "vectors",
            "--chip",
            C25,
            "--scenario",
            "nope",
            "--out",
            dir.path().join("b").to_str().unwrap(),
        ],
        &["nope"],
    );
}

#[test]
fn analog_studies_run_with_their_flags_and_refuse_bad_input() {
    let j = json(&ok(&[
        "analog",
        "monte-carlo",
        "--chips-sampled",
        "3",
        "--seed",
        "2",
        "--format",
        "json",
        "--scenario",
        "circle",
    ]));
    assert!(j.is_object());
    let md = stdout(&ok(&[
        "analog",
        "drift",
        "--ages",
        "0,1",
        "--chips-sampled",
        "2",
        "--budget",
        "3",
        "--scenario",
        "circle",
    ]));
    assert!(!md.is_empty());
    ok(&[
        "analog",
        "error-budget",
        "--chip",
        "chips/intel-80170nx.ron",
        "--scenario",
        "circle",
    ]);
    let dir = temp_dir();
    let model = dir.path().join("retrained.json");
    let o = run_cli(&[
        "analog",
        "retrain",
        "--tuning-chips",
        "1",
        "--held-out-chips",
        "1",
        "--epochs",
        "1",
        "--scenario",
        "circle",
        "--out",
        model.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(model.exists());
    refused(
        &[
            "analog",
            "monte-carlo",
            "--chip",
            C25,
            "--chips-sampled",
            "2",
        ],
        &[],
    );
    refused(
        &["analog", "error-budget", "--chip", "chips/missing.ron"],
        &["chips/missing.ron"],
    );
    refused(
        &[
            "analog",
            "monte-carlo",
            "--chips-sampled",
            "2",
            "--format",
            "csv",
        ],
        &["possible values: md, json"],
    );
    refused(&["analog", "drift", "--ages", "x"], &["x"]);
}

#[test]
fn experiment_and_figures_run_and_refuse_bad_input() {
    let csv = stdout(&ok(&[
        "experiment",
        "table1",
        "--runs",
        "3",
        "--seed",
        "4",
        "--format",
        "csv",
        "--noise",
        "gaussian",
    ]));
    assert!(csv.starts_with("trajectory,"), "{csv}");
    let j = serde_json::from_str::<serde_json::Value>(&stdout(&ok(&[
        "experiment",
        "table1",
        "--runs",
        "2",
        "--format",
        "json",
    ])));
    assert!(j.is_ok());
    refused(&["experiment", "table1", "--noise", "pink"], &["pink"]);
    refused(&["experiment", "table1", "--format", "xml"], &["xml"]);
    let dir = temp_dir();
    let o = ok(&[
        "figures",
        "--out",
        dir.path().to_str().unwrap(),
        "--format",
        "png",
    ]);
    // PNG here; `Figure::save` registers the embedded font for SVG as well
    // (plotters measures legend text even then), so one registration serves both.
    let files: Vec<String> = stdout(&o).lines().map(String::from).collect();
    assert!(files.len() >= 6, "{files:?}");
    for f in &files {
        assert!(
            f.ends_with(".png") && std::path::Path::new(f).exists(),
            "{f}"
        );
    }
    refused(
        &[
            "figures",
            "--out",
            dir.path().to_str().unwrap(),
            "--format",
            "gif",
        ],
        &["gif"],
    );
}

/// `analog enob`: the shipped file lands at the published 6 bits (Eppler et
/// al. 1998) within +-0.5, the JSON says how many instances it measured, and
/// a chip file with three times the read noise falls out of the band (the same
/// comparator, a deliberately broken case).
#[test]
fn analog_enob_reports_the_published_six_bits_and_refuses_bad_input() {
    let in_band = |j: &serde_json::Value| {
        let n = j["neuron_enob"].as_f64().unwrap();
        (5.5..=6.5).contains(&n)
    };
    let j = json(&ok(&[
        "analog",
        "enob",
        "--chips-sampled",
        "6",
        "--format",
        "json",
    ]));
    assert_eq!(j["chips_sampled"].as_u64(), Some(6));
    assert!(in_band(&j), "{j}");
    let net = j["network_enob"].as_f64().unwrap();
    assert!(net > 2.0 && net < j["neuron_enob"].as_f64().unwrap(), "{j}");
    let shipped = std::fs::read_to_string("chips/intel-80170nx.ron").unwrap();
    assert!(shipped.contains("read_noise_sigma_swing: 0.00273,"));
    let dir = temp_dir();
    let noisy = write(
        &dir,
        "noisy.ron",
        &shipped.replace(
            "read_noise_sigma_swing: 0.00273,",
            "read_noise_sigma_swing: 0.00819,",
        ),
    );
    let bad = json(&ok(&[
        "analog",
        "enob",
        "--chip",
        noisy.to_str().unwrap(),
        "--chips-sampled",
        "6",
        "--format",
        "json",
    ]));
    assert!(!in_band(&bad), "{bad}");
    let md = stdout(&ok(&["analog", "enob", "--chips-sampled", "2"]));
    assert!(
        md.contains("one neuron") && md.contains("2 chip instances"),
        "{md}"
    );
    refused(&["analog", "enob", "--chips-sampled", "0"], &["chips"]);
    refused(&["analog", "enob", "--chip", C25], &["AnalogArray"]);
}

/// `--chips-sampled` on the commands that run the harness: an analog row
/// carries the spread of N instances (the Markdown row says mean and p95),
/// 1 gives the single draw with no spread, 0 is refused by flag name.
#[test]
fn chips_sampled_gives_analog_rows_their_spread() {
    let etann = "chips/intel-80170nx.ron";
    let j = json(&ok(&[
        "report",
        "--chips",
        etann,
        "--scenario",
        "circle",
        "--chips-sampled",
        "3",
        "--format",
        "json",
    ]));
    let analog = &j["implementations"][3];
    assert_eq!(analog["instances"]["count"].as_u64(), Some(3), "{analog}");
    let p = &analog["instances"]["position_rms_pct"];
    assert!(p["mean"].as_f64().unwrap() <= p["worst"].as_f64().unwrap());
    let single = json(&ok(&[
        "report",
        "--chips",
        etann,
        "--scenario",
        "circle",
        "--chips-sampled",
        "1",
        "--format",
        "json",
    ]));
    assert!(single["implementations"][3].get("instances").is_none());
    let md = stdout(&ok(&[
        "compare",
        "--chips",
        etann,
        "--scenario",
        "circle",
        "--chips-sampled",
        "3",
    ]));
    assert!(md.contains("(3 instances)") && md.contains("p95"), "{md}");
    refused(
        &["budget", "--chip", etann, "--chips-sampled", "0"],
        &["--chips-sampled"],
    );
}

/// A sweep's points run on every core (issue 17); the output must be the
/// same bits whatever the thread count, and a sweep with a failing value
/// keeps its points in range order.
#[test]
fn sweep_output_is_the_same_on_one_and_two_threads() {
    let args = [
        "sweep",
        "--chip",
        C25,
        "--param",
        "formats.weight_frac_bits=3..15",
        "--format",
        "json",
    ];
    let run = |threads: &str| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_anticipator"))
            .args(args)
            .env("RAYON_NUM_THREADS", threads)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("the binary runs");
        assert!(o.status.success(), "{}", stderr(&o));
        stdout(&o)
    };
    let (one, two) = (run("1"), run("2"));
    assert_eq!(one, two, "same bits on 1 and 2 threads");
    let j: serde_json::Value = serde_json::from_str(&two).unwrap();
    let values: Vec<f64> = j["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["value"].as_f64().unwrap())
        .collect();
    let expected: Vec<f64> = (3..=15).map(f64::from).collect();
    assert_eq!(values, expected, "points in range order");
}

#[test]
fn the_network_rows_host_count_follows_the_models_shape() {
    // The f64 network row counts one multiply and one add per weight and a
    // sigmoid per unit of the model it runs, three maps per DOF, beside the
    // modules' own 14 multiplications per DOF: 3-20-20-1 has 480 weights
    // and 41 units, a 3-10-1 model (train --hidden 10) 40 and 11.
    let dir = temp_dir();
    let model = dir.path().join("small.json");
    let model = model.to_str().unwrap();
    run_cli(&[
        "train",
        "--hidden",
        "10",
        "--max-epochs",
        "2",
        "--out",
        model,
    ]);
    let row = |extra: &[&str]| {
        let mut args = vec![
            "report",
            "--scenario",
            "circle",
            "--chips",
            "chips/ti-tms320c25.ron",
            "--no-cubic",
            "--format",
            "json",
        ];
        args.extend_from_slice(extra);
        let o = run_cli(&args);
        let v = json(&o);
        v["implementations"][0]["host_operations"].clone()
    };
    let dofs = 3; // circle: planar
    let paper = row(&[]);
    assert_eq!(paper["multiplies"], dofs * (14 + 3 * 480), "{paper}");
    assert_eq!(paper["activations"], dofs * 3 * 41, "{paper}");
    let small = row(&["--model", model]);
    assert_eq!(small["multiplies"], dofs * (14 + 3 * 40), "{small}");
    assert_eq!(small["activations"], dofs * 3 * 11, "{small}");
    // Broken case: the small model is not counted as the paper's.
    assert_ne!(small, paper);
}
