//! docs/real-data.md's contest and whole-file tables against the binary
//! (issue 27: the page says honestly which predictor wins; issue 29: the
//! docs' numbers come from the binary). Each row of the two tables of
//! `report --input tests/data/hawkeye-ball-1.csv` (the fitted contest on
//! the held-out half, and the a-priori whole-file run) and the fitted
//! values the page lists are recomputed here and compared with the page,
//! with broken edits that must fail.

use serde_json::Value;

use crate::common::{check_page, quote, run_cli, stderr, stdout, temp_dir, write};

const FILE: &str = "tests/data/hawkeye-ball-1.csv";

fn report(extra: &[&str]) -> Value {
    let mut args = vec!["report", "--input", FILE, "--format", "json"];
    args.extend_from_slice(extra);
    let o = run_cli(&args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    serde_json::from_str(&stdout(&o)).unwrap()
}

fn rows(j: &Value) -> &Vec<Value> {
    j["implementations"].as_array().unwrap()
}

fn rms(r: &Value) -> f64 {
    r["error_vs_next"]["position_rms_mm"].as_f64().unwrap()
}

fn pair(v: &Value) -> (f64, f64) {
    (v[0].as_f64().unwrap(), v[1].as_f64().unwrap())
}

/// `28.2 (20 ms)`: the error at use and its delay.
fn at_use(r: &Value) -> String {
    let u = &r["error_at_use"];
    format!(
        "{:.1} ({:.0} ms)",
        u["position_rms_mm"].as_f64().unwrap(),
        1000.0 * u["delay_seconds"].as_f64().unwrap()
    )
}

/// A row that runs the network's scaling (its a-priori column differs):
/// the network rows and the filters, not the window fits or the FIR programs.
fn has_parameters(r: &Value) -> bool {
    r["fit"]["on"] != "no free parameters" && (r["chip_file"].is_null() || r["method"] == "network")
}

fn latency(r: &Value, fir_digits: bool) -> String {
    let l = &r["latency"];
    if l.is_null() || l["modelled"] != true {
        return "-".into();
    }
    let (mean, worst) = (
        1e6 * l["seconds"].as_f64().unwrap(),
        1e6 * l["worst_seconds"].as_f64().unwrap(),
    );
    if fir_digits && r["chip_file"].is_string() && r["method"] != "network" {
        format!("{worst:.2} ({:.0} cycles)", l["cycles"].as_f64().unwrap())
    } else {
        format!("{mean:.0} / {worst:.0}")
    }
}

#[test]
fn the_contest_and_the_whole_file_tables_are_what_the_binary_gives() {
    let dir = temp_dir();
    let apriori = write(
        &dir,
        "apriori.ron",
        "(abg: (theta_linear: 0.5), \
         kalman_cv: (measurement_sigma_mm: 5.0, process_sigma_mm: 10000.0), \
         kalman_ca: (measurement_sigma_mm: 5.0, process_sigma_mm: 1000.0), \
         network: (rho_mm: 439.5))",
    );
    let fitted = report(&["--vision-latency", "0.015"]);
    let fitted_20 = report(&[]);
    let given = report(&[
        "--vision-latency",
        "0.015",
        "--params",
        apriori.to_str().unwrap(),
    ]);
    let whole = report(&["--no-fit", "--rho", "auto", "--vision-latency", "0.015"]);
    let whole_20 = report(&["--no-fit", "--rho", "auto"]);

    let mut quotes = Vec::new();
    for (i, r) in rows(&fitted).iter().enumerate() {
        let name = r["name"].as_str().unwrap();
        let method = r["method"].as_str().unwrap();
        let e = &r["error_vs_next"];
        let (lo, hi) = pair(&e["position_rms_mm_ci95"]);
        let paired = match e.get("versus_best") {
            None => "**best**".to_string(),
            Some(v) => {
                let (a, b) = pair(&v["position_rms_mm_diff_ci95"]);
                format!("{a:+.2} to {b:+.2}")
            }
        };
        let prior = if has_parameters(r) {
            format!("{:.2}", rms(&rows(&given)[i]))
        } else {
            "(same)".into()
        };
        let contest = format!(
            "{:.2} | {lo:.1} to {hi:.1} | {paired} | {prior} | {} | {} | {} |",
            rms(r),
            latency(r, false),
            at_use(r),
            at_use(&rows(&fitted_20)[i])
        );
        let w = &rows(&whole)[i];
        assert_eq!(w["name"], r["name"]);
        let whole_row = format!(
            "{:.2} | {} | {} | {} |",
            rms(w),
            latency(w, true),
            at_use(w),
            at_use(&rows(&whole_20)[i])
        );
        quotes.push(quote(
            &format!("| {name} | `{method}` | "),
            &[contest, whole_row],
        ));
    }
    let param = |method: &str, name: &str| {
        fitted["input"]["fit"]["params"][method]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["name"] == name)
            .unwrap()["value"]
            .as_f64()
            .unwrap()
    };
    let sigma = |method: &str| {
        format!(
            "R = {:.2} mm, q = {:.1} m/s^2",
            param(method, "measurement_sigma_mm"),
            param(method, "process_sigma_mm") / 1000.0
        )
    };
    quotes.push(quote(
        "**Fitted on rows 2-1486**: `abg` theta ",
        &[format!(
            "{:.3}; `kalman-cv` {}; `kalman-ca` {}; the network's `rho_mm` {:.1}",
            param("abg", "theta_linear"),
            sigma("kalman-cv"),
            sigma("kalman-ca"),
            param("network", "rho_mm")
        )],
    ));
    quotes.push(quote(
        "the FIR programs' difference span ",
        &[format!("{:.1} mm", param("fir", "difference_span_mm"))],
    ));
    check_page(
        "real-data.md",
        &quotes,
        &[
            // A one-step RMS, an interval end, a paired interval, an
            // a-priori value, an at-use figure and a fitted value.
            ("| `kalman-cv` | 19.42 |", "| `kalman-cv` | 19.43 |"),
            ("| 13.9 to 25.4 |", "| 13.9 to 25.5 |"),
            ("| +1.68 to +3.20 |", "| +1.68 to +3.21 |"),
            ("| 28.96 |", "| 28.69 |"),
            (
                "| 80.4 (40 ms) | 80.4 (40 ms) |",
                "| 80.4 (40 ms) | 80.5 (40 ms) |",
            ),
            ("`abg` theta 0.226", "`abg` theta 0.262"),
        ],
    );
}
