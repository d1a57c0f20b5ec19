//! docs/cnu.md's measured figures (issue 29: the model docs' numbers come
//! from the binary): the accuracy on four paths, the integer network's
//! error as its widths change, the declared tolerance that scales with it,
//! recomputed through the library with the helpers of tests/digital.rs;
//! the word-parallel reading, the refusal of too few units and of a weight
//! no word holds, from `report` runs of edited chip and model files. Each
//! check compares the page's text, with broken edits that must fail.

use anticipator::hardware::build;
use anticipator::hardware::chip_file::Part;
use anticipator::hardware::digital::array::training_set_error;
use anticipator::hardware::digital::{DigitalUnitSpec, QuantizedNetwork, Rounding};
use anticipator::motion::{NoiseDistribution, NoiseLevel, Scenario};
use anticipator::net::default_model;
use anticipator::predict::ObjectKind;

use crate::common::{check_page, chip_text, commas, quote, run_cli, stderr, temp_dir};
use crate::digital::{chip, circle, deployment, position_error_pct, rho_for, spec_of};
use crate::model_docs::{report, row};

/// `rms / max` as the page writes an error: four decimals, five below 0.001.
fn pair(rms: f64, max: f64) -> String {
    if rms < 1e-3 {
        format!("{rms:.5} / {max:.5}")
    } else {
        format!("{rms:.4} / {max:.4}")
    }
}

/// The integer network's error on the training inputs with `change` made
/// to the shipped unit.
fn training_error(change: impl Fn(&mut DigitalUnitSpec)) -> (f64, f64) {
    let network = default_model().unwrap().1;
    let mut s = spec_of(&chip());
    change(&mut s);
    let q = QuantizedNetwork::new(&s, &network).unwrap();
    training_set_error(&q, &network).unwrap()
}

/// Every width at `bits` (input, weight, output, index), inputs as Q(bits-1).
fn all_widths(s: &mut DigitalUnitSpec, bits: u32) {
    s.input_bits = bits;
    s.weight_bits = bits;
    s.activation.output_bits = bits;
    s.activation.index_bits = bits;
    s.input_frac_bits = bits - 1;
}

/// Position error (rms, max % of range) of the unit `change` gives against
/// the f64 predictor along `path`, and the tolerance it declares.
fn path_error(
    change: impl Fn(&mut DigitalUnitSpec),
    path: &[Vec<f64>],
) -> ((f64, f64), (f64, f64)) {
    let mut c = chip();
    let Part::DigitalNeuralUnit(s) = &mut c.part else {
        unreachable!()
    };
    change(s);
    let mut imp = build(&c, None, &deployment(ObjectKind::Planar, rho_for(path))).unwrap();
    let tol = imp.info().tolerance;
    let e = position_error_pct(imp.as_mut(), path, ObjectKind::Planar);
    assert_eq!(imp.counters().total().overflows(), 0, "{tol:?}");
    (e, (tol.position_rms_pct, tol.position_max_pct))
}

/// The first 400 true positions of a built-in scenario.
fn scenario_path(name: &str) -> Vec<Vec<f64>> {
    let s = Scenario::builtin(name).unwrap();
    let sampled = s.sample(NoiseLevel::default(), NoiseDistribution::Uniform, 0);
    sampled.position.into_iter().take(400).collect()
}

#[test]
fn the_studies_docs_cnu_md_quotes_are_what_the_model_gives() {
    let tau = std::f64::consts::TAU;
    let sinusoid: Vec<Vec<f64>> = (0..400)
        .map(|k| {
            let t = k as f64 * 0.04;
            vec![
                50.0 * t,
                80.0 * (tau * t / 3.0).sin(),
                20.0 * (tau * t / 5.0).sin(),
            ]
        })
        .collect();
    let round = circle(ObjectKind::Planar, 400);
    let shipped = |_: &mut DigitalUnitSpec| {};
    let mut margin = f64::MAX;
    let accuracy: Vec<String> = [
        ("circle", round.clone()),
        ("modulated circle", scenario_path("modulated-circle")),
        ("sinusoid", sinusoid.clone()),
        ("straight line", scenario_path("straight-line")),
    ]
    .into_iter()
    .map(|(name, path)| {
        let ((rms, max), (tr, tm)) = path_error(shipped, &path);
        eprintln!("{name}: {rms:.4} / {max:.4}");
        if name != "straight line" {
            margin = margin.min((tr / rms).min(tm / max));
        }
        format!("{name} {rms:.3} / {max:.3}")
    })
    .collect();
    let (_, (tol_rms, tol_max)) = path_error(shipped, &round);
    let margin = margin.floor();
    // The integer network on the training inputs, all widths at b with a
    // 40-bit accumulator, then two changes to the shipped file.
    let widths: Vec<String> = [6u32, 7, 8, 10, 12, 16]
        .iter()
        .map(|&b| {
            let (rms, max) = training_error(|s| {
                all_widths(s, b);
                s.accumulator_bits = 40;
                s.bias_bits = 40;
            });
            pair(rms, max)
        })
        .collect();
    let (i10, i10_max) = training_error(|s| s.activation.index_bits = 10);
    let (span4, span4_max) = training_error(|s| s.activation.span_log2 -= 1);
    // The declared tolerance with every width at b (the shipped 24-bit
    // accumulator), on the circle.
    let scaled: Vec<String> = [5u32, 6, 7, 8, 10]
        .iter()
        .map(|&b| {
            let ((rms, max), (tr, tm)) = path_error(|s| all_widths(s, b), &round);
            let e = if rms < 0.1 {
                format!("{rms:.3} / {max:.3}")
            } else {
                format!("{rms:.2} / {max:.2}")
            };
            let t = |v: f64| {
                if (v * 10.0).fract().abs() < 1e-9 {
                    format!("{v:.1}")
                } else {
                    format!("{v:.2}")
                }
            };
            format!("{b} bits {e} ({} / {})", t(tr), t(tm))
        })
        .collect();
    let c12 = {
        let mut c = chip();
        let Part::DigitalNeuralUnit(s) = &mut c.part else {
            unreachable!()
        };
        all_widths(s, 12);
        let mut imp = build(&c, None, &deployment(ObjectKind::Planar, rho_for(&round))).unwrap();
        let (rms, max) = position_error_pct(imp.as_mut(), &round, ObjectKind::Planar);
        assert!(imp.counters().total().overflows() > 0, "12 bits saturate");
        format!("{rms:.3} / {max:.3}")
    };
    // Q6 inputs and a truncated index against the shipped unit, per path.
    let paths = [&round, &sinusoid];
    let more = |change: &dyn Fn(&mut DigitalUnitSpec)| -> Vec<f64> {
        paths
            .iter()
            .map(|p| {
                let ((base, _), _) = path_error(shipped, p);
                let ((e, _), _) = path_error(change, p);
                100.0 * (e / base - 1.0)
            })
            .collect()
    };
    let q6 = more(&|s| s.input_frac_bits = 6);
    let trunc = more(&|s| s.rounding = Rounding::Truncate);
    eprintln!("widths {widths:?} i10 {i10} {i10_max} span4 {span4} {span4_max}");
    eprintln!("scaled {scaled:?} 12 bits {c12}; Q6 {q6:?}, truncated {trunc:?}");
    let percent = |v: &[f64], sign: bool| {
        let p = |x: f64| {
            if sign {
                format!("{x:+.0}")
            } else {
                format!("{x:.0}")
            }
        };
        format!("{} % (circle) and {} % (sinusoid)", p(v[0]), p(v[1]))
    };
    let quotes = vec![
        quote(
            "(RMS over every DOF's steps / the largest): ",
            &[format!("{}.", accuracy.join(", "))],
        ),
        quote(
            "The declared tolerance is **",
            &[format!(
                "{tol_rms:.1} % RMS, {tol_max:.1} % max** (margin at least {margin}x on the three curved paths)"
            )],
        ),
        quote("| error | ", &[format!("{} |", widths.join(" | "))]),
        quote(
            "A 10-bit index with 8-bit words gives ",
            &[format!("{}; a table over", pair(i10, i10_max))],
        ),
        quote(
            "+-8 changes little (",
            &[format!("{}).", pair(span4, span4_max))],
        ),
        quote(
            "(RMS / max %, declared): ",
            &[format!("{}.", scaled.join(", "))],
        ),
        quote(
            "saturate (the build warns) and the error rises again to ",
            &[format!("{c12}.")],
        ),
        quote(
            "Input scaling Q6 instead of Q7 costs ",
            &[format!(
                "{} more RMS error; truncating the index instead of rounding {}.",
                percent(&q6, false),
                percent(&trunc, true)
            )],
        ),
    ];
    check_page(
        "cnu.md",
        &quotes,
        &[
            ("| 0.0952 /", "| 0.0953 /"),
            ("gives 0.0121 /", "gives 0.0122 /"),
            ("6 bits 0.29 /", "6 bits 0.30 /"),
        ],
    );
}

/// The first number after `after` in the row's notes (digits and points).
fn after(im: &serde_json::Value, after: &str) -> f64 {
    im["notes"]
        .as_array()
        .unwrap()
        .iter()
        .find_map(|n| {
            let n = n.as_str().unwrap();
            let rest = &n[n.find(after)? + after.len()..];
            let num: String = rest
                .chars()
                .take_while(|c| c.is_ascii_digit() || *c == '.')
                .collect();
            num.parse().ok()
        })
        .unwrap_or_else(|| panic!("no note with {after:?}: {}", im["notes"]))
}

/// `report` of the CNU file edited by `edits`: its error when it fails.
fn cnu_refusal(edits: &[(&str, &str)], extra: &[&str]) -> String {
    let mut text = chip_text("ns-cnu3232s.ron");
    for (from, to) in edits {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    let dir = temp_dir();
    let p = dir.path().join("cnu.ron");
    std::fs::write(&p, text).unwrap();
    let mut args = vec!["report", "--no-cubic", "--chips", p.to_str().unwrap()];
    args.extend(extra);
    let o = run_cli(&args);
    assert!(!o.status.success(), "{args:?} ran");
    stderr(&o)
}

#[test]
fn the_runs_docs_cnu_md_quotes_are_what_the_binary_gives() {
    let mut text = chip_text("ns-cnu3232s.ron");
    text = text
        .replacen("clock_hz: 25e6,", "clock_hz: 3.2e6,", 1)
        .replacen("accumulation: BitSerial,", "accumulation: WordParallel,", 1);
    let r = report(&[&text], &[]);
    let p = row(&r, "Neural");
    let rated = after(p, "one unit rated ");
    let pipeline = after(p, "full pipeline ");
    let clocks = after(p, "the array alone takes ");
    let us = after(p, " cycles = ");
    // The shipped file's weight scale per layer (the report's notes) and
    // the model's largest weight.
    let (_, network) = default_model().unwrap();
    let largest = network
        .layers()
        .iter()
        .flat_map(|l| {
            (0..l.outputs()).flat_map(move |i| (0..l.inputs()).map(move |j| l.weight(i, j)))
        })
        .fold(0.0f64, |m, w| m.max(w.abs()));
    let shipped = report(&["chips/ns-cnu3232s.ron"], &[]);
    let fw: Vec<f64> = (1..=3)
        .map(|k| after(row(&shipped, "Neural"), &format!("layer {k}: weights x 2^")))
        .collect();
    assert!(fw.iter().all(|&f| f == fw[0]), "{fw:?}");
    // Too few units: the refusal names the count and the per-layer split.
    let few = cnu_refusal(&[("parts: AsNeeded(64),", "parts: AsNeeded(20),")], &[]);
    let needs = &few[few.find("the 9 modules need ").expect(&few)..];
    let units: String = needs["the 9 modules need ".len()..]
        .chars()
        .take_while(char::is_ascii_digit)
        .collect();
    let layer1: String = needs[needs.find("(layer 1: ").unwrap() + "(layer 1: ".len()..]
        .chars()
        .take_while(char::is_ascii_digit)
        .collect();
    // A weight no 8-bit word holds at any scale, without the clipping.
    let dir = temp_dir();
    let model = dir.path().join("m.json");
    let json = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/net/default_model.json"),
    )
    .unwrap();
    let big = json.replacen("0.49932257474629876", "128.0", 1);
    assert_ne!(big, json);
    std::fs::write(&model, big).unwrap();
    let refused = cnu_refusal(
        &[("saturate_weights: true,", "saturate_weights: false,")],
        &["--model", model.to_str().unwrap()],
    );
    let message = &refused[refused.find("network: layers[0]").expect(&refused)..];
    let message = &message[..message.find("clips it)").expect(message) + "clips it)".len()];
    let quotes = vec![
        quote(
            "(word-parallel at 3.2 MHz gives exactly ",
            &[format!("{};", commas(rated as u64))],
        ),
        quote(
            "limit the planar pipeline to 3.2e6 / 180 = ",
            &[format!(
                "{} steps/s and the latency is {clocks} clocks = {:.0} us (tested)",
                commas(pipeline as u64),
                us
            )],
        ),
        quote(
            "the default model's layers all get `fw = ",
            &[format!("{}`, weights up to {largest:.2})", fw[0])],
        ),
        quote(
            "(`Error::Unsupported`, \"the 9 modules need ",
            &[format!(
                "{units} units (layer 1: {layer1}, ...), but the chip file allows 20\")"
            )],
        ),
        quote("is **refused**, naming it (`", &[format!("{message}`)")]),
    ];
    assert!(pipeline < rated, "the buses, not the units, limit it");
    check_page(
        "cnu.md",
        &quotes,
        &[
            ("= 17,778 steps/s", "= 17,777 steps/s"),
            ("533 clocks", "534 clocks"),
            ("`fw = 6`", "`fw = 7`"),
            ("need 21 units", "need 22 units"),
            ("most 127); refused", "most 128); refused"),
        ],
    );
}
