//! The int8 Cortex-M part kind: its chip files parse and validate (and
//! edited ones are refused naming the field), its step cost equals a count
//! written out here from the chip file's numbers and the CMSIS-NN kernels'
//! instruction sequences (not from the model's helpers), a model that does
//! not fit the part's RAM or flash is refused naming the field, and every
//! harness command runs it.

use anticipator::hardware::chip_file::ChipFile;
use anticipator::hardware::{self, Deployment, StepCost};
use anticipator::motion::{NoiseDistribution, NoiseLevel, Scenario};
use anticipator::net::default_model;
use anticipator::predict::Window;

use crate::common::{chip_text, load_chip_text, run_cli, stderr, stdout};

const M4: &str = "arm-cortex-m4-stm32f407.ron";
const M7: &str = "arm-cortex-m7-stm32h743.ron";

/// The step cost and the notes of `text` (a chip file) on the planar
/// packaging scenario's first full window.
fn step(text: &str) -> anticipator::Result<(StepCost, Vec<String>)> {
    let chip = load_chip_text(text)?;
    let (_, net) = default_model().unwrap();
    let s = Scenario::builtin("packaging").unwrap();
    let d = Deployment {
        network: net,
        kind: s.object,
        period: s.period,
        rho: s.rho_table(),
        seed: 1,
    };
    let mut imp = hardware::build(&chip, None, &d)?;
    let sampled = s.sample(NoiseLevel::default(), NoiseDistribution::Uniform, 0);
    let mut w = Window::new(s.object);
    let mut out = anticipator::predict::Prediction::new(3);
    for m in &sampled.measured {
        w.push(m).unwrap();
        if w.is_full() {
            let cost = imp.predict(&w, &mut out)?;
            return Ok((cost, imp.info().notes.clone()));
        }
    }
    unreachable!("the scenario fills a window")
}

fn stage(cost: &StepCost, name: &str) -> u64 {
    cost.stages
        .iter()
        .find(|s| s.name == name)
        .unwrap_or_else(|| panic!("no stage {name}"))
        .cycles
}

#[test]
fn both_chip_files_parse_and_validate() {
    for f in [M4, M7] {
        let c = load_chip_text(&chip_text(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(matches!(c.part, hardware::chip_file::Part::Mcu(_)), "{f}");
    }
    // The broken case: the same loader refuses a mangled file.
    assert!(load_chip_text(&chip_text(M4).replace("issue_width: 1", "issue_width: one")).is_err());
}

#[test]
fn edited_chip_files_are_refused_naming_the_field() {
    let m4 = chip_text(M4);
    let cases = [
        (
            m4.replacen(
                "\n        clock_hz: 168e6,",
                "\n        clock_hz: 200e6,",
                1,
            ),
            "mcu.clock_hz",
        ),
        (
            m4.replace("conditioning: F32", "conditioning: F64"),
            "mcu.conditioning",
        ),
        (
            m4.replace("issue_width: 1", "issue_width: 2"),
            "mcu.issue_width",
        ),
        (
            m4.replace("calibration_range: 1.0", "calibration_range: 0.0"),
            "mcu.calibration_range",
        ),
        (
            m4.replace("load_pipelined: 1", "load_pipelined: 3"),
            "mcu.cycles.load_pipelined",
        ),
        (m4.replace("max_w: 0.54", "max_w: 0.1"), "mcu.power.max_w"),
        // The power once: in the section, not again beside the part.
        (
            m4.replace(
                "    parts: Exactly(1),",
                "    parts: Exactly(1),\n    power: Some((typical_w: 0.3, max_w: 0.6)),",
            ),
            "power: given twice",
        ),
        (
            m4.replace("        \"mcu.fpu\":", "        \"mcu.fpux\":"),
            "mcu.fpu",
        ),
        (
            m4.replace("dual_mac: 1,", "dual_mac: 1,\n            triple_mac: 1,"),
            "triple_mac",
        ),
    ];
    for (text, field) in cases {
        let e = load_chip_text(&text).expect_err(field).to_string();
        assert!(e.contains(field), "{field}: {e}");
    }
}

/// The M4 file's step on a planar object (9 modules of the 3-20-20-1
/// network), counted by hand from its numbers: alu 1, unpack 1, SMLAD 1,
/// MLA 1, SMLAL 1, first load 2, further loads 1, store 1, taken branch 3;
/// 150 cycles per operator, 200 per module; FPU add 1, mul 1, load/store
/// 2, convert 1; flash lines of 16 bytes at 5 cycles, 128 bytes of ART
/// data lines (the 644 bytes of weights and biases do not fit: every
/// module misses).
#[test]
fn m4_step_cycles_equal_the_count_from_the_chip_file() {
    // arm_nn_vec_mat_mult_t_per_ch_s8, per piece (cycles):
    let inner_two_rows = 1 + 6 + 4 + (2 + 1 + 1) + 3; // SUBS, 6 SXTAB16, 4 SMLAD, 3 LDR, BNE
    let tail_two_rows = 2 + 2 + (2 + 1 + 1) + 3; // offset add + counter, 2 MLA, 3 LDRSB, BNE
    let inner_one_row = 1 + 4 + 2 + (2 + 1) + 3;
    let requantize = 17 + 1; // arm_nn_requantize: 17 ALU, one SMLAL
    let row = 8 + (2 + 1 + 1) + 1 + 3; // bias, multiplier, shift loads; clamp; STRB; loop
    assert_eq!(
        (inner_two_rows, tail_two_rows, inner_one_row, row),
        (18, 11, 13, 16)
    );
    let fc1 = 10 * (3 * tail_two_rows) + 20 * (requantize + row); // 3 -> 20
    let fc2 = 10 * (5 * inner_two_rows) + 20 * (requantize + row); // 20 -> 20
    let fc3 = 5 * inner_one_row + (requantize + row); // 20 -> 1
    assert_eq!((fc1, fc2, fc3), (1010, 1580, 99));
    // One TANH element: 20 SRDHMs of 12 ALU + SMULL, 2 rounding divides of
    // 9, 73 other ALU, a load, a store, the loop's branch.
    let tanh = 20 * 13 + 2 * 9 + 73 + 2 + 1 + 3;
    assert_eq!(tanh, 357);
    let operators = 2 * 150;
    let stalls = [9 * 5, 30 * 5, 2 * 5]; // ceil(140/16), ceil(480/16), ceil(24/16) lines
    let layer = [
        fc1 + 20 * tanh + operators + stalls[0],
        fc2 + 20 * tanh + operators + stalls[1],
        fc3 + tanh + operators + stalls[2],
    ];
    // Conditioning per module on the FPU (adds, muls, loads/stores x 2, the
    // module's 200) plus the quantisation of three inputs (VMUL, VCVT, two
    // ALU each) and the output's dequantisation (VCVT, VSUB, VMUL).
    let pre = (3 + 3 + 7 * 2 + 200 + 12) + (9 + 3 + 8 * 2 + 200 + 12) + (18 + 3 + 9 * 2 + 200 + 12);
    let post = (1 + 1 + 3 * 2 + 3) + (2 + 2 + 4 * 2 + 3) + (4 + 2 + 5 * 2 + 3);
    let (cost, _) = step(&chip_text(M4)).unwrap();
    assert_eq!(stage(&cost, "precondition"), 3 * pre);
    assert_eq!(stage(&cost, "layer 1"), 9 * layer[0]);
    assert_eq!(stage(&cost, "layer 2"), 9 * layer[1]);
    assert_eq!(stage(&cost, "layer 3"), 9 * layer[2]);
    assert_eq!(stage(&cost, "postcondition"), 3 * post);
    assert_eq!(cost.cycles(), 168_183);
    assert!((cost.seconds() - 168_183.0 / 168e6).abs() < 1e-15);

    // The broken case: one SMLAD dearer moves layer 2 by exactly its 200
    // SMLADs a module (10 row pairs x 5 column quads x 4), and the count
    // above no longer matches.
    let (dearer, _) = step(&chip_text(M4).replace("dual_mac: 1,", "dual_mac: 2,")).unwrap();
    assert_eq!(stage(&dearer, "layer 2"), 9 * (layer[1] + 200));
    assert_ne!(stage(&dearer, "layer 2"), 9 * layer[1]);
    // Weights copied to RAM: no stalls.
    let (ram, _) = step(&chip_text(M4).replace("weights: Flash", "weights: Ram")).unwrap();
    assert_eq!(stage(&ram, "layer 2"), 9 * (layer[1] - stalls[1]));
    // docs/mcu.md quotes these counts ("The step, counted").
    let smlads = 10 * 5 * 4;
    let elements = 20 + 20 + 1;
    use crate::common::{check_page, commas, quote};
    check_page(
        "mcu.md",
        &[
            quote(
                "of which TANH is ",
                &[format!(
                    "{} cycles a module ({elements} elements x {tanh}) against {} for the three FULLY_CONNECTED kernels",
                    commas(elements * tanh),
                    commas(fc1 + fc2 + fc3)
                )],
            ),
            quote(
                "moves layer 2 by exactly its ",
                &[format!("{smlads} SMLADs a module")],
            ),
        ],
        &[
            ("14,637 cycles", "14,638 cycles"),
            ("2,689 for", "2,698 for"),
        ],
    );
}

/// The M7 file's layer 2, counted by hand: dual issue halves a block's
/// single-issue sum (rounded up) unless one multiply or one memory access a
/// cycle bounds it; the weights and biases fit the 16 KB D-cache, so only
/// the first module of a step misses (15 lines of 32 bytes at 10 cycles).
#[test]
fn m7_layer_cycles_equal_the_count_from_the_chip_file() {
    let inner_two_rows = (1 + 6 + 4 + (2 + 1 + 1) + 2_u64).div_ceil(2); // 17 -> 9
    let requantize = 18_u64.div_ceil(2);
    let row = (8 + (2 + 1 + 1) + 1 + 2_u64).div_ceil(2); // 15 -> 8
    let fc2 = 10 * 5 * inner_two_rows + 20 * (requantize + row);
    assert_eq!(fc2, 790);
    let tanh = (20 * 13 + 2 * 9 + 73 + 2 + 1 + 2_u64).div_ceil(2);
    assert_eq!(tanh, 178);
    let module = fc2 + 20 * tanh + 300;
    let (cost, _) = step(&chip_text(M7)).unwrap();
    assert_eq!(stage(&cost, "layer 2"), 9 * module + 15 * 10);
    // Broken case: a cache too small for the constants makes every module miss.
    let (cold, _) =
        step(&chip_text(M7).replace("data_cache_bytes: 16384", "data_cache_bytes: 256")).unwrap();
    assert_eq!(stage(&cold, "layer 2"), 9 * (module + 15 * 10));
}

#[test]
fn memory_use_is_counted_and_a_model_that_does_not_fit_is_refused_naming_the_field() {
    // RAM: the widest pair of live activations (20 + 20 bytes), 8 bytes of
    // multiplier and shift per output channel (41), 12 bytes per evaluation
    // tensor (13) and 40 per node (6), and the file's 2048 of interpreter.
    let ram = 40 + 8 * 41 + 12 * 13 + 40 * 6 + 2048;
    assert_eq!(ram, 2812);
    let (_, notes) = step(&chip_text(M4)).unwrap();
    let memory = notes.iter().find(|n| n.starts_with("memory:")).unwrap();
    assert!(
        memory.contains(&format!("{ram} RAM bytes of 131072")),
        "{memory}"
    );
    // Weights and biases: 3x20 + 20x20 + 20x1 bytes and 41 int32 biases.
    assert!(
        memory.contains(&format!("weights and biases {}", 60 + 400 + 20 + 4 * 41)),
        "{memory}"
    );
    let tiny_ram = chip_text(M4).replace("ram_bytes: 131072", "ram_bytes: 2811");
    let e = step(&tiny_ram).unwrap_err().to_string();
    assert!(
        e.contains("mcu.memory.ram_bytes") && e.contains("2812"),
        "{e}"
    );
    let tiny_flash = chip_text(M4).replace("flash_bytes: 1048576", "flash_bytes: 4096");
    let e = step(&tiny_flash).unwrap_err().to_string();
    assert!(e.contains("mcu.memory.flash_bytes"), "{e}");
    // Weights in RAM take their 644 bytes more.
    let in_ram = chip_text(M4)
        .replace("weights: Flash", "weights: Ram")
        .replace("ram_bytes: 131072", &format!("ram_bytes: {}", ram + 643));
    let e = step(&in_ram).unwrap_err().to_string();
    assert!(e.contains("mcu.memory.ram_bytes"), "{e}");
    // The broken case of the comparator: exactly enough fits.
    let exact = chip_text(M4).replace("ram_bytes: 131072", &format!("ram_bytes: {ram}"));
    assert!(step(&exact).is_ok());
}

#[test]
fn every_harness_command_runs_the_mcu_chip_files() {
    let chips = concat!(env!("CARGO_MANIFEST_DIR"), "/chips/");
    let m4 = format!("{chips}{M4}");
    let m7 = format!("{chips}{M7}");
    for args in [
        vec!["report", "--chips", &m4, &m7, "--no-cubic"],
        vec!["compare", "--chips", &m4, &m7],
        vec![
            "budget",
            "--chip",
            &m4,
            "--period",
            "0.04",
            "--vision-latency",
            "0.02",
        ],
        vec![
            "sweep",
            "--chip",
            &m4,
            "--param",
            "clock_hz=84e6..168e6:84e6",
        ],
        vec![
            "sweep",
            "--chip",
            &m7,
            "--param",
            "calibration_range=0.5..1.5:0.5",
        ],
    ] {
        let o = run_cli(&args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        assert!(stdout(&o).contains("STM32"), "{args:?}: {}", stdout(&o));
    }
    let o = run_cli(&["report", "--chips", &m4, "--no-cubic", "--profile"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    for want in [
        "layer 1 accumulators",
        "layer 3 requantised",
        "layer 2 TANH",
    ] {
        assert!(out.contains(want), "{want}: {out}");
    }
    let input = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/hawkeye-ball-1.csv");
    let o = run_cli(&["report", "--chips", &m4, "--input", input, "--rho", "auto"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // The broken case: a clock past the part's maximum is refused by sweep.
    let o = run_cli(&[
        "sweep",
        "--chip",
        &m4,
        "--param",
        "clock_hz=168e6..336e6:168e6",
    ]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("mcu.clock_hz"), "{}", stderr(&o));
}

#[test]
fn chip_file_loads_from_disk() {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("chips")
        .join(M7);
    let loaded = ChipFile::load(&p).unwrap();
    assert_eq!(loaded.chip.part.path_prefix(), "mcu");
}

#[test]
fn vectors_write_the_tflite_model_and_its_tensors_and_verify_catches_a_change() {
    let dir = crate::common::temp_dir();
    let out = dir.path().join("m4");
    let chip = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/chips/arm-cortex-m4-stm32f407.ron"
    );
    let o = run_cli(&[
        "vectors",
        "--chip",
        chip,
        "--samples",
        "12",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run_cli(&["verify", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    let t = &manifest["tflite"];
    let keys: Vec<&str> = t.as_object().unwrap().keys().map(String::as_str).collect();
    let mut want = ["file", "sha256", "input", "output", "inputs", "outputs"];
    want.sort();
    let mut got = keys.clone();
    got.sort();
    assert_eq!(got, want);
    assert_eq!(t["file"], "model.tflite");
    assert_eq!(t["output"]["scale"], 1.0 / 128.0);
    assert_eq!(t["output"]["zero_point"], 0);
    let bytes = std::fs::read(out.join("model.tflite")).unwrap();
    // A TFLite flatbuffer: the file identifier "TFL3" at bytes 4..8.
    assert_eq!(&bytes[4..8], b"TFL3");
    use sha2::Digest;
    let sha: String = sha2::Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    assert_eq!(t["sha256"], sha.as_str());
    // 12 samples, 6 to fill the window: 7 steps of 9 invocations.
    let inputs = std::fs::read_to_string(out.join("tflite_inputs.csv")).unwrap();
    let outputs = std::fs::read_to_string(out.join("tflite_outputs.csv")).unwrap();
    assert_eq!(inputs.lines().next(), Some("x0,x1,x2"));
    assert_eq!(outputs.lines().next(), Some("y0"));
    assert_eq!(inputs.lines().count(), 1 + 7 * 9);
    assert_eq!(outputs.lines().count(), 1 + 7 * 9);

    // The broken cases: one byte of the model changed, then one output.
    let mut changed = bytes.clone();
    let last = changed.len() - 1;
    changed[last] ^= 1;
    std::fs::write(out.join("model.tflite"), &changed).unwrap();
    let o = run_cli(&["verify", out.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("model.tflite"), "{}", stderr(&o));
    std::fs::write(out.join("model.tflite"), &bytes).unwrap();
    let mut lines: Vec<String> = outputs.lines().map(String::from).collect();
    lines[1] = format!("{}", lines[1].parse::<i64>().unwrap() + 1);
    std::fs::write(out.join("tflite_outputs.csv"), lines.join("\n") + "\n").unwrap();
    let o = run_cli(&["verify", out.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("tflite_outputs.csv"), "{}", stderr(&o));
}

#[test]
fn the_sections_power_is_the_parts_power_for_the_decision() {
    // The chip files' numbers: 0.287 W typical, 0.54 W max (F407); 0.45 and
    // 2.23 W (H743).
    for (file, typical, max) in [(M4, 0.287, 0.54), (M7, 0.45, 2.23)] {
        let chip = load_chip_text(&chip_text(file)).unwrap();
        let p = chip.part_power().expect(file);
        assert_eq!((p.typical_w, p.max_w), (typical, max), "{file}");
    }
    // A part without a figure anywhere has none.
    let c25 = load_chip_text(&chip_text("ti-tms320c25.ron")).unwrap();
    assert_eq!(c25.part_power(), None);
}
