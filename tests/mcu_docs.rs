//! docs/mcu.md's figures that `report`, `sweep` and `vectors` give and
//! tests/model_docs.rs does not cover (issue 29: the model docs' numbers
//! come from the binary): the accuracy rows of the planar pair and the
//! spatial path, the paper's parts beside it, the declared tolerance over
//! the worst of them, the calibration-range sweep, the flash stalls (each
//! file against its `weights: Ram` twin), the memory split and the input
//! quantisation. Each is compared with the page's text, with broken edits.

use serde_json::Value;

use anticipator::hardware::{self, Deployment};
use anticipator::motion::Scenario;
use anticipator::net::default_model;

use crate::common::{check_page, chip_text, commas, quote, run_cli, stderr, stdout, temp_dir};
use crate::model_docs::{cycles, loss, report, row};

const F407: &str = "chips/arm-cortex-m4-stm32f407.ron";
const H743: &str = "chips/arm-cortex-m7-stm32h743.ron";

fn json_of(args: &[&str]) -> Value {
    let o = run_cli(args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    serde_json::from_str(&stdout(&o)).unwrap()
}

fn truth(im: &Value) -> f64 {
    im["error_vs_truth"]["position"]["rms_pct"]
        .as_f64()
        .unwrap()
}

/// A row of the accuracy table: loss RMS, max, velocity RMS, error.
fn accuracy(im: &Value) -> String {
    format!(
        "{:.4} | {:.3} | {:.2e} | {:.4}",
        loss(im, "position", "rms_pct"),
        loss(im, "position", "max_pct"),
        loss(im, "velocity", "rms_pct"),
        truth(im)
    )
}

/// The numbers of the note after `after`, in its parentheses
/// (`(activations 40, arena 2772, weights 0)` -> `[("activations", 40), ...]`).
fn split(im: &Value, after: &str) -> Vec<(String, u64)> {
    let note = im["notes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap())
        .find(|n| n.contains(after))
        .unwrap_or_else(|| panic!("no note with {after:?}"));
    let rest = &note[note.find(after).unwrap()..];
    let inside = &rest[rest.find('(').unwrap() + 1..rest.find(')').unwrap()];
    inside
        .split(", ")
        .map(|p| {
            let (name, v) = p.rsplit_once(' ').unwrap();
            (name.to_string(), v.parse().unwrap())
        })
        .collect()
}

/// Flash lines of `line` bytes the 3-20-20-1 network's int8 weights and
/// int32 biases fill, each layer's tensors on lines of their own.
fn lines(line: u64) -> u64 {
    [(3u64, 20u64), (20, 20), (20, 1)]
        .iter()
        .map(|(i, o)| (i * o + 4 * o).div_ceil(line))
        .sum()
}

#[test]
fn the_runs_docs_mcu_md_quotes_are_what_the_binary_gives() {
    let pair = json_of(&[
        "report",
        "--no-cubic",
        "--scenario",
        "packaging",
        "modulated-circle",
        "--format",
        "json",
    ]);
    let spatial = report(&[F407, H743], &["--scenario", "modulated-circle-3d"]);
    let default = report(&[F407, H743], &[]);
    for r in [&pair, &spatial, &default] {
        // Both files give the same figures to the digits shown.
        assert_eq!(
            accuracy(row(r, "ST STM32F407")),
            accuracy(row(r, "ST STM32H743"))
        );
    }
    let m4 = |r: &Value| accuracy(row(r, "ST STM32F407"));
    let reference = |r: &Value| truth(row(r, "float reference"));
    let rms = |r: &Value, name: &str| loss(row(r, name), "position", "rms_pct");
    let (c25, c50) = (rms(&pair, "TI TMS320C25"), rms(&pair, "TI TMS320C50"));
    assert_eq!(format!("{c25:.1e}"), format!("{c50:.1e}"));
    for float in ["TI TMS320C30", "TI TMS320C40", "Motorola DSP96002"] {
        assert!(rms(&pair, float) < 1e-5, "{float}");
    }
    let etann = row(&pair, "Intel 80170NX ETANN");
    let instances = &etann["instances"];
    // The declared tolerance over the worst row of the table.
    let (_, net) = default_model().unwrap();
    let s = Scenario::builtin("packaging").unwrap();
    let d = Deployment {
        network: net,
        kind: s.object,
        period: s.period,
        rho: s.rho_table(),
        seed: 1,
    };
    let chip = crate::common::load_chip_text(&chip_text("arm-cortex-m4-stm32f407.ron")).unwrap();
    let tol = hardware::build(&chip, None, &d).unwrap().info().tolerance;
    let worst = |what: &str| {
        [&pair, &spatial, &default]
            .iter()
            .map(|r| loss(row(r, "ST STM32F407"), "position", what))
            .fold(0.0, f64::max)
    };
    // The calibration-range sweep.
    let sweep = json_of(&[
        "sweep",
        "--chip",
        F407,
        "--param",
        "calibration_range=0.5..1.5:0.25",
        "--format",
        "json",
    ]);
    let points = sweep["points"].as_array().unwrap();
    assert_eq!(points.len(), 5);
    let at = |k: usize, what: &str| points[k][what].as_f64().unwrap();
    let count = |k: usize, what: &str| points[k][what].as_u64().unwrap();
    for k in 1..5 {
        assert_eq!(count(k, "overflows"), 0, "no clamps from 0.75 on");
    }
    for k in 2..5 {
        assert_eq!(count(k, "clipped"), 0, "nothing clipped from 1 on");
    }
    // Flash stalls: each file against its twin with the weights in RAM.
    let ram = |file: &str| chip_text(file).replacen("weights: Flash", "weights: Ram", 1);
    let twins = report(
        &[
            &ram("arm-cortex-m4-stm32f407.ron"),
            &ram("arm-cortex-m7-stm32h743.ron"),
        ],
        &[],
    );
    let stall = |name: &str| cycles(row(&default, name)) - cycles(row(&twins, name));
    let (m4_lines, m7_lines) = (lines(16), lines(32));
    assert_eq!(
        stall("ST STM32F407"),
        9 * m4_lines * 5,
        "every module misses"
    );
    assert_eq!(
        stall("ST STM32H743"),
        m7_lines * 10,
        "only the first misses"
    );
    let memory = split(row(&default, "ST STM32F407"), "flash bytes of");
    let weights = memory[0].1;
    let ram_split = split(row(&default, "ST STM32F407"), "RAM bytes of");
    let twin_split = split(row(&twins, "ST STM32F407"), "RAM bytes of");
    assert_eq!(ram_split[2], ("weights".to_string(), 0));
    // The input quantisation from the vectors manifest.
    let dir = temp_dir();
    let out = dir.path().join("v");
    let o = run_cli(&[
        "vectors",
        "--chip",
        F407,
        "--samples",
        "6",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let manifest: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    let input = &manifest["tflite"]["input"];
    let scale = input["scale"].as_f64().unwrap();
    assert!(scale > 2.0 / 255.0, "a little above 2/255");
    assert_eq!(scale, f64::from((2.0f64 / 255.0) as f32));
    let quotes = vec![
        quote(
            "| packaging + modulated-circle (planar) | ",
            &[format!("{} ({:.4}) |", m4(&pair), reference(&pair))],
        ),
        quote(
            "| modulated-circle-3d (spatial) | ",
            &[format!("{} |", m4(&spatial))],
        ),
        quote(
            "the fixed-point C25/C50 lose ",
            &[format!(
                "{c25:.1e} %, the float C30/C40/DSP96002 under 1e-5 %, the CNU3232S {:.3} %, the ETANN {:.3} % (mean of {} instances, p95 {:.2} %)",
                rms(&pair, "Neural Semiconductor CNU3232S"),
                instances["position_rms_pct"]["mean"].as_f64().unwrap(),
                instances["count"],
                instances["position_rms_pct"]["p95"].as_f64().unwrap()
            )],
        ),
        quote(
            "The model declares `",
            &[format!(
                "position_rms_pct: {}, position_max_pct: {}` (`src/hardware/mcu/model.rs`), some {:.1} and {:.1} times the worst measured",
                tol.position_rms_pct,
                tol.position_max_pct,
                tol.position_rms_pct / worst("rms_pct"),
                tol.position_max_pct / worst("max_pct")
            )],
        ),
        quote(
            "calibrating over [-0.5, 0.5]^3 gives ",
            &[format!(
                "{:.3} % RMS with {} requantisation clamps and {} clipped inputs; [-0.75, 0.75]^3 {:.4} % ({} clipped inputs, no clamps); [-1, 1]^3 {:.4} % with nothing clipped; [-1.25, 1.25]^3 and [-1.5, 1.5]^3 {:.4} and {:.4} % (coarser steps)",
                at(0, "position_rms_pct"),
                commas(count(0, "overflows")),
                commas(count(0, "clipped")),
                at(1, "position_rms_pct"),
                commas(count(1, "clipped")),
                at(2, "position_rms_pct"),
                at(3, "position_rms_pct"),
                at(4, "position_rms_pct")
            )],
        ),
        quote(
            "less than the ",
            &[format!("{weights} bytes of weights and biases of the")],
        ),
        quote(
            "so every module misses every line: ",
            &[format!(
                "{m4_lines} lines at 5 cycles (5 wait states at 168 MHz, RM0090 Table 10), {} cycles a module",
                m4_lines * 5
            )],
        ),
        quote(
            "so only the first module misses: ",
            &[format!("{m7_lines} lines of 32 bytes at 10 core cycles")],
        ),
        quote(
            "`weights: Ram` copies them to RAM at start-up: no stalls, ",
            &[format!("{} bytes more of RAM", twin_split[2].1)],
        ),
        quote(
            "For the 3-20-20-1 network the report's memory note gives ",
            &[format!(
                "{} RAM bytes: {} {}, {} {} and {} {} (`weights: Flash`)",
                commas(ram_split.iter().map(|p| p.1).sum()),
                ram_split[0].0,
                commas(ram_split[0].1),
                ram_split[1].0,
                commas(ram_split[1].1),
                ram_split[2].0,
                ram_split[2].1
            )],
        ),
        quote(
            "`s_in` is 2/255 rounded to float32 (",
            &[format!(
                "{scale:.10}, a little above 2/255) and `z_in = {}`",
                input["zero_point"]
            )],
        ),
    ];
    assert_eq!(weights, twin_split[2].1);
    check_page(
        "mcu.md",
        &quotes,
        &[
            ("| 0.0344 |", "| 0.0345 |"),
            ("0.0549 (0.0406)", "0.0549 (0.0407)"),
            ("the ETANN 0.090 %", "the ETANN 0.093 %"),
            ("1.4 and 1.8 times", "1.4 and 1.7 times"),
            ("with 845 requantisation", "with 846 requantisation"),
            ("(2,052 clipped", "(2,053 clipped"),
            ("41 lines at 5", "40 lines at 5"),
            ("21 lines of 32", "20 lines of 32"),
            ("arena 2,772", "arena 2,812"),
            ("(0.0078431377,", "(0.0078431373,"),
        ],
    );
}
