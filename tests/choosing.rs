//! The decision a report opens with (`studies::decision`): constructed
//! candidates whose pick is worked out here by hand, each beside a broken
//! rule that must pick otherwise; the requirements' checks; and the JSON
//! keys `report` writes.

use std::cmp::Ordering;
use std::path::PathBuf;

use crate::common::{run_cli, stderr, stdout};

use anticipator::render::decision::blocks;
use anticipator::render::write::markdown::blocks as blocks_markdown;
use anticipator::studies::decision::{
    Candidate, Prefer, Requirements, RowKind, RowPower, checks, decide, decide_by, nearest_order,
    preference_order,
};

/// A candidate with a 40 ms period; `slack_ms` is what the budget leaves.
fn candidate(
    name: &str,
    position_mm: f64,
    angle_deg: f64,
    worst_us: f64,
    slack_ms: f64,
    max_w: Option<f64>,
) -> Candidate {
    Candidate {
        name: name.into(),
        chip_file: PathBuf::from(format!("chips/{name}.ron")),
        method: "network".into(),
        row: RowKind::Network,
        position_mm: Some(position_mm),
        angle_deg: Some(angle_deg),
        worst_latency_s: worst_us * 1e-6,
        slack_s: slack_ms * 1e-3,
        period_s: 0.04,
        power: max_w.map(|m| RowPower {
            typical_w: m * 0.75,
            max_w: m,
        }),
    }
}

fn requirements(mm: f64, deg: f64, power_w: Option<f64>, prefer: Prefer) -> Requirements {
    Requirements {
        period_s: Some(0.04),
        vision_latency_s: 0.02,
        ..Requirements::new(Some(mm), Some(deg), power_w, prefer).unwrap()
    }
}

fn pick_name(d: &anticipator::studies::decision::Decision) -> Option<&str> {
    d.pick.as_ref().map(|p| p.name.as_str())
}

#[test]
fn a_part_failing_only_power_is_rejected_on_power_with_its_margin() {
    // "strong" is the most accurate and fast but draws 2 W at most; "frugal"
    // meets everything at 0.8 W; "unsourced" has no power figure.
    let cs = vec![
        candidate("strong", 0.10, 0.05, 10.0, 19.0, Some(2.0)),
        candidate("frugal", 0.40, 0.20, 50.0, 18.0, Some(0.8)),
        candidate("unsourced", 0.05, 0.01, 5.0, 19.5, None),
    ];
    let req = requirements(1.0, 1.0, Some(1.5), Prefer::Error);
    let d = decide(&cs, &req);
    assert_eq!(pick_name(&d), Some("frugal"));
    assert!(d.runner_up.is_none(), "{:?}", d.runner_up);
    let strong = d.rejected.iter().find(|r| r.name == "strong").unwrap();
    assert_eq!(strong.fails, "power");
    assert_eq!(strong.unit, "W");
    // 1.5 W allowed, 2.0 W drawn at most.
    assert!((strong.margin.unwrap() - (1.5 - 2.0)).abs() < 1e-12);
    assert!(strong.also_fails.is_empty(), "fails only power");
    let unsourced = d.rejected.iter().find(|r| r.name == "unsourced").unwrap();
    assert_eq!(unsourced.fails, "power (no sourced figure)");
    assert_eq!(unsourced.margin, None);
    // The broken rule: power left out of the requirements picks the part
    // whose error share is smallest, worked out here: max(0.05/1, 0.01/1)
    // for "unsourced" against 0.10 and 0.40.
    let without_power = requirements(1.0, 1.0, None, Prefer::Error);
    let broken = decide(&cs, &without_power);
    assert_eq!(pick_name(&broken), Some("unsourced"));
    assert_ne!(pick_name(&broken), pick_name(&d));
}

#[test]
fn a_tie_on_the_preferred_figure_goes_to_the_shorter_latency() {
    // Same errors (the same arithmetic on two parts), different speeds.
    let cs = vec![
        candidate("slow twin", 0.25, 0.10, 80.0, 19.9, None),
        candidate("fast twin", 0.25, 0.10, 20.0, 19.98, None),
        candidate("rough", 0.60, 0.30, 5.0, 19.99, None),
    ];
    let req = requirements(1.0, 1.0, None, Prefer::Error);
    let d = decide(&cs, &req);
    // By hand: the twins tie on error (0.25 / 1 mm); the shorter worst
    // latency of the two is the fast twin's 20 us; the slow twin is next.
    let tied: Vec<&Candidate> = cs.iter().filter(|c| c.position_mm == Some(0.25)).collect();
    let expected = tied
        .iter()
        .min_by(|a, b| a.worst_latency_s.partial_cmp(&b.worst_latency_s).unwrap())
        .unwrap();
    assert_eq!(pick_name(&d), Some(expected.name.as_str()));
    assert_eq!(
        d.runner_up.as_ref().map(|r| r.name.as_str()),
        Some("slow twin")
    );
    assert!(d.rejected.is_empty());
    // The broken rule breaks the tie the other way (longest latency first).
    fn reversed_tie(req: &Requirements, a: &Candidate, b: &Candidate) -> Ordering {
        let share = |c: &Candidate| c.position_mm.unwrap() / req.accuracy_mm;
        share(a)
            .total_cmp(&share(b))
            .then(b.worst_latency_s.total_cmp(&a.worst_latency_s))
    }
    let broken = decide_by(&cs, &req, reversed_tie, nearest_order);
    assert_eq!(pick_name(&broken), Some("slow twin"));
    // And preferring latency picks the fastest of all.
    let by_latency = decide(&cs, &requirements(1.0, 1.0, None, Prefer::Latency));
    assert_eq!(pick_name(&by_latency), Some("rough"));
}

#[test]
fn when_every_part_fails_there_is_no_pick_and_the_page_names_the_nearest() {
    // Nothing meets 0.2 mm within the budget: "late" misses only latency
    // (by 1 ms, 1/40 of the period), "coarse" only position (0.5 mm over,
    // 2.5 requirements' worth), "bad" both.
    let cs = vec![
        candidate("coarse", 0.70, 0.05, 10.0, 19.0, None),
        candidate("late", 0.10, 0.05, 21_000.0, -1.0, None),
        candidate("bad", 0.90, 0.05, 30_000.0, -10.0, None),
    ];
    let req = requirements(0.2, 1.0, None, Prefer::Error);
    let d = decide(&cs, &req);
    assert!(d.pick.is_none() && d.runner_up.is_none());
    assert_eq!(d.rejected.len(), 3);
    // By hand: "late" and "coarse" fail one requirement each; shortfalls
    // 1 ms / 40 ms = 0.025 against (0.70 - 0.2) / 0.2 = 2.5.
    let nearest = d.nearest.as_ref().unwrap();
    assert_eq!(nearest.name, "late");
    let late = d.rejected.iter().find(|r| r.name == "late").unwrap();
    assert_eq!((late.fails, late.unit), ("latency budget", "ms"));
    assert!((late.margin.unwrap() - -1.0).abs() < 1e-9);
    let coarse = d.rejected.iter().find(|r| r.name == "coarse").unwrap();
    assert_eq!(
        (coarse.fails, coarse.unit),
        ("position accuracy at use", "mm")
    );
    assert!((coarse.margin.unwrap() - (0.2 - 0.70)).abs() < 1e-12);
    let page = blocks_markdown(&blocks(&d, &cs));
    assert!(page.contains("No pick: none of the 3 candidates"), "{page}");
    assert!(page.contains("the nearest is late"), "{page}");
    assert!(page.contains("Nearest: late"), "{page}");
    // The broken rule adds the shortfalls in their own units (1 ms of
    // latency against 0.5 mm of position), pooling ms with mm, and names
    // another nearest.
    fn pooled_units(req: &Requirements, a: &Candidate, b: &Candidate) -> Ordering {
        let missing = |c: &Candidate| -> f64 {
            checks(c, req)
                .iter()
                .filter(|k| !k.met)
                .map(|k| -k.margin.unwrap())
                .sum()
        };
        missing(a).total_cmp(&missing(b))
    }
    let broken = decide_by(&cs, &req, preference_order, pooled_units);
    assert_eq!(broken.nearest.as_ref().unwrap().name, "coarse");
}

#[test]
fn a_vision_latency_at_the_period_is_named_as_the_reason() {
    let cs = vec![candidate("any", 0.1, 0.1, 10.0, -0.01, None)];
    let req = Requirements {
        period_s: Some(0.019999),
        vision_latency_s: 0.02,
        ..Requirements::default()
    };
    let d = decide(&cs, &req);
    assert!(d.pick.is_none());
    let reason = d.reason.unwrap();
    assert!(
        reason.contains("at or above the sampling period"),
        "{reason}"
    );
}

#[test]
fn requirements_refuse_values_that_are_not_positive_numbers() {
    for (mm, deg, w, option, value) in [
        (Some(-1.0), None, None, "accuracy_mm", "-1"),
        (Some(f64::NAN), None, None, "accuracy_mm", "NaN"),
        (None, Some(0.0), None, "accuracy_deg", "0"),
        (None, None, Some(f64::INFINITY), "power_w", "inf"),
    ] {
        let e = Requirements::new(mm, deg, w, Prefer::Error)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with(&format!("{option}: {value}: ")),
            "{option} {value}: {e}"
        );
    }
    let r = Requirements::new(None, None, None, Prefer::Power).unwrap();
    assert_eq!((r.accuracy_mm, r.accuracy_mm_given), (1.0, false));
    assert_eq!((r.accuracy_deg, r.accuracy_deg_given), (1.0, false));
}

#[test]
fn the_cli_names_the_flag_of_a_bad_requirement_before_running() {
    for (flag, value) in [
        ("--accuracy-mm", "NaN"),
        ("--accuracy-mm", "-0.5"),
        ("--accuracy-deg", "0"),
        ("--power-w", "-2"),
    ] {
        let arg = format!("{flag}={value}");
        let o = run_cli(&["report", "--scenario", "circle", &arg]);
        assert!(!o.status.success(), "{arg}");
        let err = stderr(&o);
        assert!(err.contains(&format!("{flag}: {value}: ")), "{arg}: {err}");
    }
    let o = run_cli(&["report", "--prefer", "cheapest"]);
    assert!(!o.status.success() && stderr(&o).contains("--prefer"));
}

#[test]
fn report_json_has_the_decision_keys() {
    let o = run_cli(&[
        "report",
        "--scenario",
        "circle",
        "--chips",
        "chips/ti-tms320c25.ron",
        "chips/intel-80170nx.ron",
        "--power-w",
        "10",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let j: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let d = &j["decision"];
    for key in ["pick", "runner_up", "rule", "requirements", "rejected"] {
        assert!(d.get(key).is_some(), "decision.{key} missing: {d}");
    }
    assert!(
        d["rule"]
            .as_str()
            .unwrap()
            .starts_with("Among the candidates")
    );
    assert_eq!(d["requirements"]["power_w"], 10.0);
    assert_eq!(d["requirements"]["prefer"], "error");
    let named = |v: &serde_json::Value| {
        ["name", "chip_file", "method"]
            .iter()
            .all(|k| v.get(k).is_some_and(|x| x.is_string()))
    };
    assert!(d["pick"].is_null() || named(&d["pick"]), "{}", d["pick"]);
    assert!(
        d["runner_up"].is_null() || named(&d["runner_up"]),
        "{}",
        d["runner_up"]
    );
    // The C25 has no sourced power figure: with a power limit every one of
    // its rows (the network and its FIR programs) is rejected on that.
    let rejected = d["rejected"].as_array().unwrap();
    let c25: Vec<&serde_json::Value> = rejected
        .iter()
        .filter(|r| r["chip_file"] == "chips/ti-tms320c25.ron")
        .collect();
    assert!(!c25.is_empty(), "{rejected:?}");
    for r in c25 {
        assert!(named(r));
        assert_eq!(r["fails"], "power (no sourced figure)");
        assert!(r.get("margin").is_some() && r["unit"] == "W", "{r}");
    }
    for r in rejected {
        for key in ["name", "chip_file", "method", "fails", "margin", "unit"] {
            assert!(r.get(key).is_some(), "rejected.{key} missing: {r}");
        }
    }
}

#[test]
fn budget_opens_with_the_decision_and_its_saved_page_carries_it() {
    let base = [
        "budget",
        "--scenario",
        "packaging",
        "--period",
        "0.04",
        "--vision-latency",
        "0.02",
        "--chip",
        "chips/ti-tms320c40.ron",
    ];
    let o = run_cli(&base);
    assert!(o.status.success(), "{}", stderr(&o));
    let md = stdout(&o);
    assert!(md.starts_with("## Decision\n\nPick: TI TMS320C40"), "{md}");
    assert!(
        md.find("## Decision") < md.find("## Latency budget"),
        "{md}"
    );
    // A requirement no part meets: no pick, and the page says so.
    let o = run_cli(&[&base[..], &["--accuracy-mm", "0.001"]].concat());
    let md = stdout(&o);
    assert!(!md.contains("Pick: TI"), "{md}");
    assert!(md.contains("fails position accuracy at use"), "{md}");
    // The stdout JSON is still the array of budgets; the saved page's JSON
    // has the decision with its keys.
    let o = run_cli(&[&base[..], &["--format", "json"]].concat());
    let j: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(j.is_array(), "{j}");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("b");
    let o = run_cli(&[&base[..], &["--out", out.to_str().unwrap()]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("budget.json")).unwrap()).unwrap();
    assert_eq!(j["decision"]["pick"]["name"], "TI TMS320C40", "{j}");
    assert!(j["decision"]["rule"].is_string());
    assert!(j["budgets"].is_array());
}
