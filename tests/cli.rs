//! The command line: every command's output and its refusal of bad input.

use crate::common::{run_cli, stderr, stdout, temp_dir, write};

use anticipator::app::predict::predict_measurements;
use anticipator::motion::read_csv;
use anticipator::net::default_model;
use anticipator::predict::Rho;

fn modulated_circle_csv(rows: usize) -> String {
    let mut s = String::from("t,x,y,theta\n");
    for k in 0..rows {
        let t = k as f64 * 0.04;
        let th = (36.0 * t).to_radians();
        let r = 200.0 * (2.0 * th).cos();
        s.push_str(&format!(
            "{t},{},{},{}\n",
            r * th.cos(),
            r * th.sin(),
            30.0 * t
        ));
    }
    s
}

#[test]
fn predict_matches_the_library() {
    let dir = temp_dir();
    let input = write(&dir, "path.csv", &modulated_circle_csv(40));
    let output = dir.path().join("out.csv");
    let o = run_cli(&[
        "predict",
        "--input",
        input.to_str().unwrap(),
        "--output",
        output.to_str().unwrap(),
        "--rho-position",
        "40",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&output).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,x,y,theta,v_x,v_y,v_theta,a_x,a_y,a_theta"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(
        rows.len(),
        40 - 5,
        "one row per input row from the sixth on"
    );
    let m = read_csv(&input).unwrap();
    let (_, net) = default_model().unwrap();
    let want = predict_measurements(
        &m,
        &net,
        Rho {
            position: 40.0,
            velocity: 22.5,
            acceleration: 22.5,
        },
        1,
    )
    .unwrap();
    for (row, (t, p)) in rows.iter().zip(&want) {
        assert_eq!(row[0], *t);
        assert_eq!(row[1..4], p.position[..3]);
        assert_eq!(row[4..7], p.velocity[..3]);
        assert_eq!(row[7..10], p.acceleration[..3]);
    }
    assert!(
        (rows[0][0] - 0.24).abs() < 1e-12,
        "the first prediction is for t0 + T"
    );
}

#[test]
fn predict_with_the_cubic_and_a_horizon() {
    let dir = temp_dir();
    let input = write(&dir, "path.csv", &modulated_circle_csv(12));
    let o = run_cli(&[
        "predict",
        "--input",
        input.to_str().unwrap(),
        "--method",
        "exact-cubic",
        "--horizon",
        "3",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let first: Vec<f64> = out
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert!((first[0] - (0.2 + 3.0 * 0.04)).abs() < 1e-12);
}

fn refused(csv: &str, expect: &[&str]) {
    let dir = temp_dir();
    let input = write(&dir, "bad.csv", csv);
    let o = run_cli(&[
        "predict",
        "--input",
        input.to_str().unwrap(),
        "--method",
        "cubic",
    ]);
    assert!(!o.status.success(), "should fail: {csv}");
    let e = stderr(&o);
    assert!(e.contains("bad.csv"), "names the file: {e}");
    for w in expect {
        assert!(e.contains(w), "{e:?} should mention {w:?}");
    }
    assert!(!e.contains("panicked"), "{e}");
}

#[test]
fn predict_refuses_bad_measurements_naming_row_column_and_value() {
    let good = modulated_circle_csv(8);
    let mut lines: Vec<String> = good.lines().map(String::from).collect();
    let with_line = |k: usize, text: &str| {
        let mut l = lines.clone();
        l[k] = text.to_string();
        l.join("\n") + "\n"
    };
    refused(
        &with_line(3, "0.08,1.0,NaN,2.4"),
        &["row 4", "column y", "NaN"],
    );
    refused(
        &with_line(3, "0.08,1.0,inf,2.4"),
        &["row 4", "column y", "inf"],
    );
    refused(
        &with_line(3, "0.08,1.0,abc,2.4"),
        &["row 4", "column y", "abc"],
    );
    refused(
        &with_line(4, "0.08,1.0,2.0,2.4"),
        &["row 5", "does not increase"],
    );
    refused(&with_line(4, "0.17,1.0,2.0,2.4"), &["row 5", "uniform"]);
    refused(&with_line(0, "t,x,y,phi"), &["header", "phi"]);
    refused(&with_line(0, "t,x,y"), &["header"]);
    refused(&with_line(0, "x,y,theta,t"), &["header", "first column"]);
    lines.truncate(5);
    refused(&(lines.join("\n") + "\n"), &["4 samples", "6"]);
}

#[test]
fn predict_refuses_a_model_of_the_wrong_shape() {
    let dir = temp_dir();
    let input = write(&dir, "path.csv", &modulated_circle_csv(8));
    let (mut file, _) = default_model().unwrap();
    file.layers[0].weights[0].push(0.0);
    let model = dir.path().join("wide.json");
    file.save(&model).unwrap();
    let o = run_cli(&[
        "predict",
        "--model",
        model.to_str().unwrap(),
        "--input",
        input.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("wide.json") && e.contains("layers[0].weights[0]") && e.contains("4 weights"),
        "{e}"
    );
}

#[test]
fn train_prints_the_json_summary_and_writes_model_and_curve() {
    let dir = temp_dir();
    let out = dir.path().join("m.ron");
    let curve = dir.path().join("curve.csv");
    let o = run_cli(&[
        "train",
        "--seed",
        "3",
        "--max-epochs",
        "30",
        "--out",
        out.to_str().unwrap(),
        "--curve",
        curve.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(stdout(&o).trim()).unwrap();
    for key in [
        "patterns",
        "epochs",
        "max_error",
        "rms_error",
        "seconds",
        "model",
    ] {
        assert!(v.get(key).is_some(), "{key} in {v}");
    }
    assert_eq!(v["patterns"], 333);
    assert_eq!(v["epochs"], 30);
    assert_eq!(v["model"]["format"], "anticipator-model");
    let curve = std::fs::read_to_string(curve).unwrap();
    assert_eq!(curve.lines().next().unwrap(), "epoch,rms,max");
    assert_eq!(curve.lines().count(), 1 + 31);
    assert!(anticipator::net::ModelFile::load(&out).is_ok());
}

#[test]
fn train_refuses_bad_flags_before_training() {
    let o = run_cli(&["train", "--learning-rate=-0.1"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("learning_rate"));
    let o = run_cli(&["train", "--out", "model.txt"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains(".ron or .json"));
}

#[test]
fn predict_refuses_horizon_zero_and_overflowing_measurements() {
    let dir = temp_dir();
    let input = write(&dir, "path.csv", &modulated_circle_csv(10));
    let o = run_cli(&[
        "predict",
        "--input",
        input.to_str().unwrap(),
        "--horizon",
        "0",
    ]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--horizon"), "{}", stderr(&o));
    let mut big = String::from("t,x,y,theta\n");
    for k in 0..10 {
        let v = if k == 7 { 1e308 } else { 0.0 };
        big.push_str(&format!("{},{v},0,0\n", k as f64 * 0.04));
    }
    let input = write(&dir, "big.csv", &big);
    let o = run_cli(&[
        "predict",
        "--input",
        input.to_str().unwrap(),
        "--method",
        "cubic",
    ]);
    assert!(!o.status.success(), "{}", stdout(&o));
    let e = stderr(&o);
    assert!(
        e.contains("big.csv") && e.contains("row 9") && e.contains("inf"),
        "{e}"
    );
}

#[test]
fn report_refuses_a_period_that_would_sample_without_end() {
    let o = run_cli(&["report", "--period", "1e-9", "--no-cubic"]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("period") && e.contains("at most"), "{e}");
    let o = run_cli(&["report", "--period", "100"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("fewer than"), "{}", stderr(&o));
}

#[test]
fn report_refuses_an_object_kind_its_scenarios_do_not_have_and_an_empty_chip_directory() {
    let o = run_cli(&["report", "--object", "spatial", "--scenario", "circle"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("spatial"), "{}", stderr(&o));
    let dir = temp_dir();
    let o = run_cli(&["report", "--chips", dir.path().to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("no .ron chip file"), "{}", stderr(&o));
}

#[test]
fn scenario_files_with_endless_samples_or_absurd_ranges_are_refused() {
    let dir = temp_dir();
    let base = r#"Scenario(name: "mine", description: "test", object: planar,
    trajectory: Circle(radius: 200.0, phase0: 0.0, angular_rate: 36.0, rotation_rate: 30.0),
    period: 0.04, samples: SAMPLES, working_range: [RANGE, 400.0, 360.0],
    noise: (position_pct: NOISE, orientation_pct: 2.8),)"#;
    for (samples, range, noise, field) in [
        ("18446744073709551615", "400.0", "3.1", "samples"),
        ("250", "1e-300", "3.1", "working_range[0]"),
        ("250", "400.0", "1e300", "noise.position_pct"),
    ] {
        let text = base
            .replace("SAMPLES", samples)
            .replace("RANGE", range)
            .replace("NOISE", noise);
        let path = write(&dir, "s.ron", &text);
        let o = run_cli(&["report", "--scenario", path.to_str().unwrap(), "--no-cubic"]);
        assert!(!o.status.success());
        let e = stderr(&o);
        assert!(
            e.contains("s.ron") && e.contains(field) && !e.contains("panicked"),
            "{e}"
        );
    }
}

#[test]
fn the_library_names_options_by_field_and_the_binary_by_flag() {
    use anticipator::Error;
    use anticipator::app::scenarios_for;
    use anticipator::predict::ObjectKind;
    let names = vec!["packaging".to_string()];
    // The library speaks of the option `object`, not of a flag.
    match scenarios_for(&names, Some(ObjectKind::Spatial)) {
        Err(Error::Invalid {
            source_name,
            field,
            message,
        }) => {
            assert_eq!(
                (source_name.as_str(), field.as_str()),
                ("options", "object")
            );
            assert_eq!(message, "spatial but scenario packaging is planar");
        }
        other => panic!("packaging is planar: {other:?}"),
    }
    // The kind the scenario has is accepted.
    let s = scenarios_for(&names, Some(ObjectKind::Planar)).unwrap();
    assert_eq!(s.len(), 1);
    let config = anticipator::app::RunSpec::default()
        .config(vec![], Some(0.0), 0.02, false)
        .unwrap();
    match config.validate() {
        Err(Error::Invalid { field, .. }) => assert_eq!(field, "period"),
        other => panic!("a zero period: {other:?}"),
    }
    // The binary shows the flags, as it always has.
    for (args, line) in [
        (
            &["report", "--object", "spatial", "--scenario", "packaging"][..],
            "error: --object spatial but scenario packaging is planar\n",
        ),
        (
            &["report", "--period", "0"][..],
            "error: options: --period: 0: must be positive\n",
        ),
        (
            &["report", "--scenario", "nope"][..],
            "error: --scenario: nope: neither a built-in scenario",
        ),
    ] {
        let o = run_cli(args);
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        let e = stderr(&o);
        assert!(e.starts_with(line), "{args:?}: {e}");
    }
}

#[test]
fn the_compare_csv_has_one_line_per_row_and_empty_fields_for_absent_values() {
    use anticipator::studies::compare::{CompareRow, Comparison};
    let row = |name: &str, latency: Option<f64>, fits: Option<bool>| CompareRow {
        name: name.into(),
        chip_file: latency.map(|_| "chips/x.ron".into()),
        parts: 2,
        accuracy_loss_pct: 0.00001,
        error_vs_truth_pct: 1.5,
        latency_seconds: latency,
        pareto: latency.is_some(),
        fits,
        instances: None,
    };
    let c = Comparison {
        rows: vec![
            row("f64 network", None, None),
            row("chip, rev B", Some(2.5e-5), Some(false)),
        ],
        scenarios: vec!["circle".into()],
        latency_budget_seconds: Some(0.02),
        figures: vec![],
    };
    let text = anticipator::render::compare::csv(&c).unwrap();
    assert_eq!(
        text,
        "name,chip_file,parts,accuracy_loss_pct,error_vs_truth_pct,latency_seconds,pareto,fits\n\
         f64 network,,2,0.00001,1.5,,false,\n\
         \"chip, rev B\",chips/x.ron,2,0.00001,1.5,0.000025,true,false\n"
    );
}
