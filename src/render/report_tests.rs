//! The decision columns' memory: typed, as the implementations report it.

use super::*;
use crate::harness::{ChipSet, HarnessConfig};

/// The number after `key: ` in a chip file's text.
fn field(text: &str, key: &str) -> u64 {
    let at = text.find(&format!("{key}: ")).expect(key);
    let rest = &text[at + key.len() + 2..];
    let end = rest.find(|c: char| !c.is_ascii_digit()).unwrap();
    rest[..end].parse().unwrap()
}

fn decisions(files: &[&str]) -> Vec<Decision> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("chips");
    let paths: Vec<PathBuf> = files.iter().map(|f| dir.join(f)).collect();
    let set = ChipSet::load(&paths);
    let config = HarnessConfig {
        chips: paths,
        loaded_chips: vec![],
        scenarios: vec![crate::motion::Scenario::resolve("circle").unwrap()],
        network: crate::net::load_model(None).unwrap().1,
        period: None,
        vision_latency: 0.0,
        seed: 0,
        noise: None,
        include_cubic_references: false,
        chips_sampled: 1,
    };
    let report = crate::harness::run_loaded(&config, &set, false).unwrap();
    report
        .implementations
        .iter()
        .map(|r| decision(r, false))
        .collect()
}

#[test]
fn the_memory_columns_are_the_implementations_typed_memory_use() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("chips");
    let c25 = std::fs::read_to_string(dir.join("ti-tms320c25.ron")).unwrap();
    let c30 = std::fs::read_to_string(dir.join("ti-tms320c30.ron")).unwrap();
    let d = decisions(&["ti-tms320c25.ron", "ti-tms320c30.ron", "intel-80170nx.ron"]);
    let by = |name: &str| d.iter().find(|d| d.name.contains(name)).unwrap().memory;
    // Available: the chip files' own numbers; used: what the program
    // laid out, within it.
    let m = by("C25");
    assert_eq!(m.program_available, Some(field(&c25, "program_words")));
    assert_eq!(m.data_available, Some(field(&c25, "data_words")));
    assert!(m.program_used.is_some_and(|u| u > 0 && u <= 4096), "{m:?}");
    assert!(m.data_used.is_some_and(|u| u > 0 && u <= 544), "{m:?}");
    // A float DSP lays out no memory: only what it has.
    let m = by("C30");
    assert_eq!(m.data_available, Some(field(&c30, "data_words")));
    assert_eq!(
        (m.data_used, m.program_used, m.program_available),
        (None, None, None)
    );
    // An analog array reports none; nor does the reference.
    assert_eq!(by("80170NX"), Memory::default());
    assert_eq!(d[0].memory, Memory::default());
    // Broken case: a row whose memory is not typed shows nothing.
    let table = decision_table(&d);
    let broken = Decision {
        memory: Memory::default(),
        ..d[1].clone()
    };
    assert_ne!(decision_table(&[broken]).rows[0], table.rows[1]);
}

#[test]
fn a_memory_in_bytes_says_so_and_words_stay_as_they_were() {
    let uses = [
        MemoryUse {
            role: MemoryRole::Program,
            unit: MemoryUnit::Bytes,
            used: Some(1200),
            available: Some(32768),
        },
        MemoryUse {
            role: MemoryRole::Data,
            unit: MemoryUnit::Words,
            used: Some(3),
            available: None,
        },
    ];
    let m = Memory::of(&uses);
    assert_eq!(
        (m.program_used, m.program_available),
        (Some(1200), Some(32768))
    );
    let json = serde_json::to_value(m).unwrap();
    assert_eq!(json["program_unit"], "bytes");
    assert!(json.get("data_unit").is_none(), "{json}");
    let row = Decision {
        name: "mcu".into(),
        parts: 1,
        host: None,
        parts_including_host: 1,
        error_vs_truth_pct: 0.0,
        position_rms_mm: None,
        orientation_rms_deg: None,
        latency_seconds: None,
        fits: None,
        pareto: false,
        memory: m,
        provenance: Provenance::default(),
    };
    let cells = &decision_table(&[row]).rows[0];
    assert!(
        cells.contains(&"1200 of 32768 bytes".to_string()),
        "{cells:?}"
    );
    assert!(
        cells.contains(&"3, size not given".to_string()),
        "{cells:?}"
    );
    // Broken case: no dash stands in for the missing size.
    assert!(!cells.iter().any(|c| c.contains(" of -")), "{cells:?}");
}
