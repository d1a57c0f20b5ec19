//! Unit tests of `vectors.rs` (a file of their own: the module is near
//! the 1,000-line limit of `tests/room_sizes.rs`).

use super::*;

/// A model of another kind: squares of its inputs (as the CNU model would plug in).
struct Squares(Vec<i64>);

impl VectorModel for Squares {
    fn name(&self) -> String {
        "squares".into()
    }
    fn tables(&self) -> Result<Vec<Table>> {
        let mut t = Table::new("squares", CType::Int32, &["x", "square"]);
        for &x in &self.0 {
            t.push(vec![x, x * x]);
        }
        Ok(vec![t])
    }
}

fn rebuild_squares(m: &Manifest) -> Result<Box<dyn VectorModel>> {
    let v: Vec<i64> =
        serde_json::from_value(m.config.clone()).map_err(|e| Error::Unsupported(e.to_string()))?;
    Ok(Box::new(Squares(v)))
}

#[test]
fn any_model_kind_writes_and_verifies() {
    let dir = std::env::temp_dir().join(format!("anticipator-vectors-{}", std::process::id()));
    let s = write(
        &Squares(vec![3, -4, 500]),
        "squares",
        serde_json::json!([3, -4, 500]),
        &dir,
    )
    .unwrap();
    assert_eq!((s.tables, s.values), (1, 6));
    let h = std::fs::read_to_string(dir.join(HEADER)).unwrap();
    assert!(h.contains("static const int32_t squares[6]"), "{h}");
    verify_with(&dir, rebuild_squares).unwrap();
    std::fs::write(
        dir.join("squares.csv"),
        "x,square\n3,9\n-4,16\n500,250001\n",
    )
    .unwrap();
    let e = verify_with(&dir, rebuild_squares).unwrap_err().to_string();
    assert!(
        e.contains("squares.csv") && e.contains("row 3, column square"),
        "{e}"
    );
    assert!(e.contains("the file has 250001, recomputed 250000"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn values_too_wide_for_their_c_type_are_refused() {
    struct Wide;
    impl VectorModel for Wide {
        fn name(&self) -> String {
            "wide".into()
        }
        fn tables(&self) -> Result<Vec<Table>> {
            let mut t = Table::new("w", CType::Int16, &["v"]);
            t.push(vec![40000]);
            Ok(vec![t])
        }
    }
    let dir = std::env::temp_dir().join(format!("anticipator-wide-{}", std::process::id()));
    let e = write(&Wide, "wide", serde_json::Value::Null, &dir)
        .unwrap_err()
        .to_string();
    assert!(e.contains("40000") && e.contains("int16_t"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_manifest_block_that_differs_is_named_by_its_first_differing_field() {
    let computed = serde_json::json!({"entry": 782, "stages": {"marks": [{"address": 782, "stage": 0}, {"address": 800, "stage": 1}]}});
    let same = Some(computed.clone());
    compare_block("m.json", "io", &same, &Some(computed.clone())).unwrap();
    let mut edited = computed.clone();
    edited["stages"]["marks"][1]["address"] = serde_json::json!(801);
    let e = compare_block("m.json", "io", &Some(edited), &Some(computed.clone()))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("io.stages.marks[1].address") && e.contains("801, the model computes 800"),
        "{e}"
    );
    let mut shorter = computed.clone();
    shorter["stages"]["marks"].as_array_mut().unwrap().pop();
    let e = compare_block("m.json", "io", &Some(shorter), &Some(computed.clone()))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("io.stages.marks[1]") && e.contains("none, the model computes"),
        "{e}"
    );
    let mut extra = computed.clone();
    extra["note"] = serde_json::json!("x");
    let e = compare_block("m.json", "io", &Some(extra), &Some(computed.clone()))
        .unwrap_err()
        .to_string();
    assert!(e.contains("io.note"), "{e}");
    let e = compare_block("m.json", "io", &None, &Some(computed))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("m.json") && e.contains("none, the model computes"),
        "{e}"
    );
}
