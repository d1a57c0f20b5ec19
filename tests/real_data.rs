//! The harness on measured files (`report --input`) and the error at the
//! time the answer is used, in `report` and `compare` (issue 13).

#![allow(clippy::needless_range_loop)] // the tests index samples and DOFs as the formulas do

use std::path::{Path, PathBuf};

use anticipator::hardware::chip_file::ChipFile;
use anticipator::harness::measured::{MeasuredConfig, RhoSpec, run as run_measured};
use anticipator::harness::{self, HarnessConfig, Report};
use anticipator::motion::Scenario;
use anticipator::predict::Rho;
use serde_json::Value;

use crate::common::{run_cli, stderr, stdout, temp_dir, write};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The first `rows` samples of the Hawk-Eye file, header included.
fn hawkeye_slice(dir: &tempfile::TempDir, rows: usize) -> PathBuf {
    let text = std::fs::read_to_string(root().join("tests/data/hawkeye-ball-1.csv")).unwrap();
    let slice: Vec<&str> = text.lines().take(rows + 1).collect();
    write(dir, "slice.csv", &(slice.join("\n") + "\n"))
}

fn model_rho() -> Rho {
    let r = anticipator::net::default_model().unwrap().0.rho;
    Rho {
        position: r,
        velocity: r,
        acceleration: r,
    }
}

fn measured(input: &Path, rho: RhoSpec, chips: Vec<PathBuf>, vision: f64) -> MeasuredConfig {
    MeasuredConfig {
        input: input.to_path_buf(),
        jitter_tolerance: 0.01,
        time_unit: None,
        strict: false,
        rho,
        chips,
        loaded_chips: vec![],
        network: anticipator::net::default_model().unwrap().1,
        vision_latency: vision,
        seed: 1,
        chips_sampled: 1,
        fit: anticipator::harness::fit::FitSpec::none(),
    }
}

fn row<'a>(report: &'a Report, method: &str) -> &'a harness::ImplementationReport {
    report
        .implementations
        .iter()
        .find(|r| r.method == method && r.chip_file.is_none())
        .unwrap_or_else(|| panic!("no {method} row"))
}

#[test]
fn report_input_on_the_hawkeye_file_emits_the_keys_for_every_row() {
    let dir = temp_dir();
    let slice = hawkeye_slice(&dir, 300);
    let out = run_cli(&[
        "report",
        "--input",
        slice.to_str().unwrap(),
        "--rho",
        "auto",
        "--chips-sampled",
        "1",
        "--format",
        "json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: Value = serde_json::from_str(&stdout(&out)).unwrap();
    let input = &v["input"];
    assert_eq!(input["file"], slice.display().to_string());
    assert_eq!(input["samples"], 300);
    assert_eq!(input["gaps"], 0);
    assert_eq!(input["restarts"], 0);
    let rows = v["implementations"].as_array().unwrap();
    let methods: Vec<&str> = rows.iter().map(|r| r["method"].as_str().unwrap()).collect();
    for m in [
        "network",
        "cubic",
        "exact-cubic",
        "ls-line",
        "ls-quadratic",
        "ls-cubic",
        "abg",
        "kalman-cv",
        "kalman-ca",
    ] {
        assert!(methods.contains(&m), "{m} in {methods:?}");
    }
    // Every chip runs the network; the fixed-point DSPs also run the three
    // least-squares FIR programs (their rows are counted below).
    let chips = rows
        .iter()
        .filter(|r| !r["chip_file"].is_null() && r["method"] == "network")
        .count();
    let fir = rows
        .iter()
        .filter(|r| !r["chip_file"].is_null() && r["method"] != "network")
        .count();
    assert_eq!(
        fir,
        2 * 3,
        "ls-line, ls-quadratic, ls-cubic on the C25 and the C50"
    );
    let shipped = std::fs::read_dir("chips")
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "ron")
        })
        .count();
    assert_eq!(chips, shipped, "every shipped chip runs on the file");
    assert!(
        v["failures"].as_array().unwrap().is_empty(),
        "{}",
        v["failures"]
    );
    for r in rows {
        let e = &r["error_vs_next"];
        // 300 samples, one segment, fitted on the first 150 and scored on
        // the other 150: predictions from their sixth to their second last
        // sample are scored.
        assert_eq!(e["steps"], 150 - 6, "{}", r["name"]);
        assert_eq!(input["fit"]["scored_samples"], 150);
        let mm = e["position_rms_mm"].as_f64().unwrap();
        assert!(mm > 0.0 && mm.is_finite(), "{}", r["name"]);
        assert!(e["position_rms_pct"].as_f64().unwrap() > 0.0);
        let u = &r["error_at_use"];
        for k in ["delay_seconds", "position_rms_mm", "position_rms_pct"] {
            assert!(u[k].as_f64().unwrap() > 0.0, "{} {k}", r["name"]);
        }
    }
    // The Markdown shows the same.
    let md = run_cli(&[
        "report",
        "--input",
        slice.to_str().unwrap(),
        "--chips",
        "chips/ti-tms320c25.ron",
    ]);
    assert!(md.status.success(), "{}", stderr(&md));
    let text = stdout(&md);
    for s in [
        "## Measured input",
        "300 samples",
        "at use mm",
        "ls-quadratic",
        "TI TMS320C25",
    ] {
        assert!(text.contains(s), "{s:?} in\n{text}");
    }
}

/// A hand-made planar file (`t,x,y,theta`) with a gap of three periods after
/// sample 9: two segments, 10 and 9 samples.
fn gap_file() -> (String, Vec<[f64; 3]>) {
    let mut text = String::from("t,x,y,theta\n");
    let mut values = Vec::new();
    let mut t = 0.0;
    for k in 0..19 {
        if k == 10 {
            t += 0.1; // 3 periods more: a gap of 4 periods
        }
        let s = k as f64;
        let v = [
            3.0 * s + 0.4 * s * s - 0.05 * s * s * s + if k % 3 == 0 { 0.7 } else { -0.2 },
            -2.0 * s + 0.3 * (s * 0.9).sin() * 10.0,
            10.0 + 4.0 * s,
        ];
        text.push_str(&format!("{t:.3},{},{},{}\n", v[0], v[1], v[2]));
        values.push(v);
        t += 0.04;
    }
    (text, values)
}

#[test]
fn error_vs_next_is_the_rms_of_prediction_minus_next_measurement() {
    let dir = temp_dir();
    let (text, v) = gap_file();
    let path = write(&dir, "gap.csv", &text);
    let report = run_measured(&measured(&path, RhoSpec::Fixed(model_rho()), vec![], 0.0)).unwrap();
    let input = report.input.as_ref().unwrap();
    assert_eq!((input.samples, input.gaps, input.restarts), (19, 1, 1));
    // The least-squares line one period ahead, latest sample first:
    // w = 2/3, 7/15, 4/15, 1/15, -2/15, -1/3 (docs/real-data.md), written
    // here independently of the crate's fit.
    let w = [
        2.0 / 3.0,
        7.0 / 15.0,
        4.0 / 15.0,
        1.0 / 15.0,
        -2.0 / 15.0,
        -1.0 / 3.0,
    ];
    // The paper's cubic: p0 + 5/3 D1 - 5/6 D2 + 1/6 D3.
    let paper = |p: &[f64; 6]| {
        let (d1, d2, d3) = (p[0] - p[1], p[1] - p[2], p[2] - p[3]);
        p[0] + 5.0 / 3.0 * d1 - 5.0 / 6.0 * d2 + 1.0 / 6.0 * d3
    };
    let line = |p: &[f64; 6]| (0..6).map(|k| w[k] * p[k]).sum::<f64>();
    let expected = |f: &dyn Fn(&[f64; 6]) -> f64| {
        let (mut sq, mut n, mut steps) = (0.0, 0, 0);
        for seg in [0..10usize, 10..19] {
            for k in seg.start + 5..seg.end - 1 {
                steps += 1;
                for dof in 0..2 {
                    let p: [f64; 6] = std::array::from_fn(|j| v[k - j][dof]);
                    let d = f(&p) - v[k + 1][dof];
                    sq += d * d;
                    n += 1;
                }
            }
        }
        ((sq / n as f64).sqrt(), steps)
    };
    for (method, f) in [
        ("ls-line", &line as &dyn Fn(&[f64; 6]) -> f64),
        ("cubic", &paper),
    ] {
        let r = row(&report, method);
        let e = r.error_vs_next.as_ref().unwrap();
        let (rms, steps) = expected(f);
        assert_eq!(e.steps, steps, "{method}: 4 + 3 steps, none across the gap");
        assert_eq!(steps, 7);
        assert!(
            (e.position_rms_mm - rms).abs() <= 1e-9 * rms.max(1.0),
            "{method}: {} vs {rms}",
            e.position_rms_mm
        );
        // The working range is the largest linear extent.
        let range = v.iter().map(|s| s[0]).fold(f64::MIN, f64::max)
            - v.iter().map(|s| s[0]).fold(f64::MAX, f64::min);
        let range = range.max(
            v.iter().map(|s| s[1]).fold(f64::MIN, f64::max)
                - v.iter().map(|s| s[1]).fold(f64::MAX, f64::min),
        );
        assert!((e.position_rms_pct - 100.0 * rms / range).abs() <= 1e-9);
        // The angle (theta) is reported apart, in degrees.
        assert!(r.orientation_rms_deg.is_some());
    }
    // Deliberately broken: predicting across the gap (one segment of 19)
    // scores 12 steps and another RMS.
    let (broken, _) = {
        let (mut sq, mut n, mut steps) = (0.0, 0, 0);
        for k in 5..18 {
            steps += 1;
            for dof in 0..2 {
                let p: [f64; 6] = std::array::from_fn(|j| v[k - j][dof]);
                let d = line(&p) - v[k + 1][dof];
                sq += d * d;
                n += 1;
            }
        }
        ((sq / n as f64).sqrt(), steps)
    };
    let got = row(&report, "ls-line")
        .error_vs_next
        .as_ref()
        .unwrap()
        .position_rms_mm;
    assert!(
        (got - broken).abs() > 1e-6,
        "across the gap would be {broken}"
    );
}

#[test]
fn a_gap_is_counted_in_input_gaps_from_the_cli() {
    let dir = temp_dir();
    let (text, _) = gap_file();
    let path = write(&dir, "gap.csv", &text);
    let out = run_cli(&[
        "report",
        "--input",
        path.to_str().unwrap(),
        "--chips",
        "chips/ti-tms320c30.ron",
        // The whole file scored: 19 rows are too few to split.
        "--no-fit",
        "--format",
        "json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: Value = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(v["input"]["gaps"], 1);
    assert_eq!(v["input"]["restarts"], 1);
    for r in v["implementations"].as_array().unwrap() {
        assert_eq!(r["error_vs_next"]["steps"], 7, "{}", r["name"]);
    }
}

#[test]
fn a_slow_parts_latency_costs_it_accuracy_at_use() {
    // The same ETANN with the paper's timing (9.1 ms a step) and with the
    // data sheet's (0.15 ms): with 15 ms of vision the slow one's answer
    // waits for the second sampling instant (20 ms period), the fast one's
    // for the first.
    let dir = temp_dir();
    let slice = hawkeye_slice(&dir, 400);
    let chips = vec![
        root().join("chips/intel-80170nx-paper-timing.ron"),
        root().join("chips/intel-80170nx.ron"),
    ];
    let report = run_measured(&measured(&slice, RhoSpec::Auto(model_rho()), chips, 0.015)).unwrap();
    assert!(report.failures.is_empty(), "{:?}", report.failures);
    let by_file = |name: &str| {
        report
            .implementations
            .iter()
            .find(|r| r.chip_file.as_ref().is_some_and(|p| p.ends_with(name)))
            .unwrap()
    };
    let slow = by_file("intel-80170nx-paper-timing.ron");
    let fast = by_file("intel-80170nx.ron");
    let period = report.input.as_ref().unwrap().period;
    assert!(slow.latency.worst_seconds + 0.015 > period);
    assert!(fast.latency.worst_seconds + 0.015 < period);
    assert!((slow.error_at_use.delay_seconds - 2.0 * period).abs() < 1e-12);
    assert!((fast.error_at_use.delay_seconds - period).abs() < 1e-12);
    // Same arithmetic, so the same one-step error; the delay alone costs.
    assert_eq!(
        slow.error_vs_next.as_ref().unwrap().position_rms_mm,
        fast.error_vs_next.as_ref().unwrap().position_rms_mm
    );
    assert_eq!(
        fast.error_at_use.position_rms_mm,
        fast.error_vs_next.as_ref().unwrap().position_rms_mm
    );
    assert!(slow.error_at_use.position_rms_mm > 1.5 * fast.error_at_use.position_rms_mm);
    // The f64 references have no latency of their own: one period.
    assert!((row(&report, "network").error_at_use.delay_seconds - period).abs() < 1e-12);
}

fn scenario_config(vision_latency: f64) -> HarnessConfig {
    HarnessConfig {
        chips: vec![],
        loaded_chips: vec![ChipFile::load(&root().join("chips/ti-tms320c25.ron")).unwrap()],
        scenarios: vec![Scenario::resolve("modulated-circle").unwrap()],
        network: anticipator::net::default_model().unwrap().1,
        period: None,
        vision_latency,
        seed: 1,
        noise: None,
        include_cubic_references: true,
        chips_sampled: 1,
    }
}

#[test]
fn the_error_at_use_grows_with_the_vision_latency_on_a_generated_curve() {
    // The modulated circle at its 40 ms period; vision 0, 50, 100, 200 ms:
    // 1, 2, 3 and 5 (or 6 for the C25 with its own step) periods ahead.
    let mut last: Vec<(String, f64)> = vec![];
    for (i, vision) in [0.0, 0.05, 0.1, 0.2].into_iter().enumerate() {
        let report = harness::run(&scenario_config(vision)).unwrap();
        assert!(report.failures.is_empty(), "{:?}", report.failures);
        let rows: Vec<(String, f64)> = report
            .implementations
            .iter()
            .filter(|r| {
                ["network", "cubic", "ls-quadratic", "kalman-cv"].contains(&r.method.as_str())
            })
            .map(|r| {
                let k = (r.error_at_use.delay_seconds / 0.04).round();
                let want = ((vision
                    + if r.latency.modelled {
                        r.latency.worst_seconds
                    } else {
                        0.0
                    })
                    / 0.04)
                    .ceil()
                    .max(1.0);
                assert_eq!(k, want, "{} at {vision}", r.name);
                // The row also carries the error against the true path in mm.
                assert!(r.position_rms_mm.unwrap() > 0.0);
                assert!(r.orientation_rms_deg.unwrap() >= 0.0);
                (r.name.clone(), r.error_at_use.position_rms_mm)
            })
            .collect();
        assert_eq!(
            rows.len(),
            6,
            "network, C25, cubic, ls-quadratic, kalman-cv, C25 ls-quadratic"
        );
        if i > 0 {
            for ((name, now), (_, before)) in rows.iter().zip(&last) {
                assert!(now > before, "{name}: {now} after {before} at {vision} s");
            }
        }
        last = rows;
    }
}

#[test]
fn compare_out_writes_the_latency_figure_with_every_part_marked() {
    let dir = temp_dir();
    let out = run_cli(&[
        "compare",
        "--scenario",
        "circle",
        "--chips",
        "chips/ti-tms320c25.ron",
        "chips/ns-cnu3232s.ron",
        "--chips-sampled",
        "1",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    for s in ["kalman-cv", "ls-cubic", "abg", "host ops", "at use mm"] {
        assert!(text.contains(s), "{s:?} in\n{text}");
    }
    let svg = std::fs::read_to_string(dir.path().join("latency.svg")).unwrap();
    for s in [
        "TI TMS320C25",
        "CNU3232S",
        "sampling instants",
        "error at use",
    ] {
        assert!(svg.contains(s), "the latency SVG shows {s:?}");
    }
    assert!(dir.path().join("latency.png").is_file());
}

/// The figure of `docs/figures/hawkeye-arcs.png`: the highest ballistic arc
/// of the Hawk-Eye track (samples 694-996, t = 13.9-19.9 s) with the
/// predictions of the f64 network (`--rho auto`), the paper's cubic, the
/// least-squares quadratic and the constant-velocity Kalman filter, one
/// step (20 ms) and five steps (100 ms) ahead, and each one's one-step
/// error along the arc.
fn hawkeye_arcs_figure() -> anticipator::Result<anticipator::plot::Figure> {
    use anticipator::motion::read_measurements;
    use anticipator::plot::{Figure, LineStyle, Panel, Series, colors};
    use anticipator::predict::{ClassicalParams, Method, OnlineConfig, Rho};
    use std::path::Path;
    let file = read_measurements(Path::new("tests/data/hawkeye-ball-1.csv"), 0.01)?;
    let (model, network) = anticipator::net::default_model()?;
    let rho = file.auto_rho(Rho {
        position: model.rho,
        velocity: model.rho,
        acceleration: model.rho,
    });
    let (first, last) = (694usize, 996usize);
    let z = 2; // the height column
    let t = |k: usize| file.times[k];
    let methods = [
        (Method::Network, colors::NETWORK),
        (Method::Cubic, colors::CUBIC),
        (Method::LsQuadratic, colors::EXACT),
        (Method::KalmanCv, (170, 90, 0)),
    ];
    let measured = Series {
        label: "measured (Hawk-Eye, 50 Hz)".into(),
        paths: vec![
            (first..=last)
                .map(|k| (t(k), file.samples[k][z] / 1e3))
                .collect(),
        ],
        style: LineStyle::Points,
        color: colors::MEASURED,
    };
    let mut height = vec![measured.clone()];
    let mut errors = Vec::new();
    for horizon in [1usize, 5] {
        for (method, color) in methods {
            let config = OnlineConfig {
                dofs: file.dofs,
                period: file.period,
                horizon,
                rho: &rho,
                classical: ClassicalParams::default(),
                network: Some(&network),
            };
            let mut p = anticipator::predict::online::build(method, &config)?;
            let rows = file.predict(p.as_mut())?;
            let score = file.error_vs_measured(&rows, horizon);
            let arc: Vec<_> = rows
                .iter()
                .filter(|r| (first..=last).contains(&(r.sample + horizon)))
                .collect();
            if horizon == 5 {
                height.push(Series::line(
                    format!(
                        "{}, 100 ms ahead ({:.1} mm RMS over the file)",
                        method.name(),
                        score.position_rms
                    ),
                    arc.iter()
                        .map(|r| (t(r.sample + horizon), r.prediction.position[z] / 1e3))
                        .collect(),
                    LineStyle::Solid,
                    color,
                ));
            } else {
                errors.push(Series::line(
                    format!(
                        "{}, 20 ms ahead ({:.1} mm RMS over the file)",
                        method.name(),
                        score.position_rms
                    ),
                    arc.iter()
                        .map(|r| {
                            let m = &file.samples[r.sample + 1];
                            let d: f64 = (0..3)
                                .map(|i| (r.prediction.position[i] - m[i]).powi(2))
                                .sum();
                            (t(r.sample + 1), d.sqrt())
                        })
                        .collect(),
                    LineStyle::Solid,
                    color,
                ));
            }
        }
    }
    let figure = Figure::new(
        "Hawk-Eye ball track: the highest arc and the predictions",
        vec![
            Panel::chart(
                "Height, measured and predicted 5 periods (100 ms) ahead",
                "t (s)",
                "z (m)",
                height,
            ),
            Panel::chart(
                "One-step (20 ms) error along the arc: |prediction - next measurement|",
                "t (s)",
                "error (mm)",
                errors,
            ),
        ],
        1,
        (1400, 1300),
    );
    Ok(figure)
}

#[test]
fn the_hawkeye_arc_figure_is_drawn() {
    let dir = temp_dir();
    let out = hawkeye_arcs_figure()
        .unwrap()
        .save(
            &dir.path().join("arcs"),
            anticipator::plot::FigureFormat::Png,
        )
        .unwrap();
    assert!(
        std::fs::metadata(&out).unwrap().len() > 20_000,
        "{}",
        out.display()
    );
}

#[test]
#[ignore = "redraws docs/figures/hawkeye-arcs.png (run with --ignored)"]
fn print_hawkeye_arcs_figure() {
    let out = hawkeye_arcs_figure()
        .unwrap()
        .save(
            std::path::Path::new("docs/figures/hawkeye-arcs"),
            anticipator::plot::FigureFormat::Png,
        )
        .unwrap();
    println!("{}", out.display());
}

/// The measured file's header comes from the file (issue 26): its object
/// described from its DOFs, its measured period, its rows, gaps and
/// restarts, and the SHA-256 of its bytes, in the JSON's `input` and
/// `metadata` and on the Markdown page.
#[test]
fn the_measured_files_header_comes_from_the_file() {
    use sha2::Digest;
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/hawkeye-ball-1.csv");
    let bytes = std::fs::read(&path).unwrap();
    let sha: String = sha2::Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    let rows = String::from_utf8(bytes).unwrap().lines().count() - 1;
    let args = [
        "report",
        "--input",
        "tests/data/hawkeye-ball-1.csv",
        "--chips",
        "chips/ti-tms320c25.ron",
    ];
    let o = run_cli(&[&args[..], &["--format", "json"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let j: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(j["input"]["object"], "point in space", "x, y, z is a ball");
    assert_eq!(
        j["object"], "point in space",
        "not the planar layout it runs on"
    );
    assert_eq!(j["layout"], "planar");
    assert_eq!(j["input"]["dofs"], "x,y,z");
    assert_eq!(j["input"]["sha256"].as_str(), Some(sha.as_str()));
    assert_eq!(
        j["metadata"]["input"]["sha256"].as_str(),
        Some(sha.as_str())
    );
    assert_eq!(j["metadata"]["input"]["rows"].as_u64(), Some(rows as u64));
    assert_eq!(j["metadata"]["object"], "point in space");
    let period = j["input"]["period"].as_f64().unwrap();
    assert!((period - 0.019999).abs() < 5e-7, "{period}");
    assert_eq!(j["metadata"]["period"].as_f64(), Some(period));
    let md = stdout(&run_cli(&args));
    assert!(
        md.contains(&format!("SHA-256 {sha}; DOFs x,y,z; {rows} rows")),
        "{md}"
    );
    assert!(md.contains("19.999 ms, the file's median step"), "{md}");
    assert!(!md.contains("- **object**: -"), "{md}");
}
