//! `report --out` and the saved pages of `compare`, `sweep` and `budget`:
//! the HTML is well-formed and self-contained, the metadata's hashes are
//! the files', every numeric column has one number format, the counters
//! carry their denominators, and the README's synopses match the flags.

use std::collections::BTreeSet;
use std::path::Path;

use sha2::{Digest, Sha256};

use crate::common::{run_cli, stderr, stdout, temp_dir};
use anticipator::render::table::column;

const C25: &str = "chips/ti-tms320c25.ron";
const CNU: &str = "chips/ns-cnu3232s.ron";
const ETANN: &str = "chips/intel-80170nx.ron";

fn ok(args: &[&str]) -> std::process::Output {
    let o = run_cli(args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    o
}

/// SHA-256 in hex, computed here from the bytes.
fn sha256(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// Parses `html` as XML (the page is written well-formed): the document,
/// or the parser's error.
fn parse(html: &str) -> Result<roxmltree::Document<'_>, roxmltree::Error> {
    let body = html.strip_prefix("<!DOCTYPE html>").unwrap_or(html);
    roxmltree::Document::parse(body)
}

/// Every URL-like reference of a page: `http(s)://` anywhere, or an
/// `href`/`src` attribute that is not a fragment.
fn external_references(doc: &roxmltree::Document, text: &str) -> Vec<String> {
    let mut out: Vec<String> = ["http://", "https://", "url("]
        .iter()
        .filter(|u| text.contains(*u))
        .map(|u| u.to_string())
        .collect();
    for n in doc.descendants().filter(|n| n.is_element()) {
        for a in n.attributes() {
            if matches!(a.name(), "href" | "src") && !a.value().starts_with('#') {
                out.push(format!("{}={}", a.name(), a.value()));
            }
        }
    }
    out
}

#[test]
fn report_out_writes_a_self_contained_page_with_every_table_and_plot() {
    let dir = temp_dir();
    let out = dir.path().join("report");
    let o = ok(&[
        "report",
        "--scenario",
        "circle",
        "--chips",
        C25,
        CNU,
        "--no-cubic",
        "--out",
        out.to_str().unwrap(),
    ]);
    for f in ["report.md", "report.html", "report.json", "report.csv"] {
        assert!(out.join(f).is_file(), "{f}");
        assert!(stderr(&o).contains(f), "{}", stderr(&o));
    }
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let doc = parse(&html).expect("report.html is well formed");
    let tables = doc
        .descendants()
        .filter(|n| n.has_tag_name("table"))
        .count();
    // The decision's candidates, summary, parts and memory, error at use,
    // one stage table per modelled part and one fixed-point profile table
    // per fixed-point part (both here).
    assert_eq!(tables, 4 + 2 + 2, "{html}");
    let svgs = doc.descendants().filter(|n| n.has_tag_name("svg")).count();
    assert_eq!(svgs, 2, "the compare plot and the latency plot, inline");
    for h in [
        "Verdict",
        "Summary",
        "Decision",
        "Error in mm and at use",
        "Arithmetic",
        "Provenance",
        "Fixed-point profile",
    ] {
        assert!(
            doc.descendants()
                .any(|n| n.has_tag_name("h2") && n.text() == Some(h)),
            "heading {h}"
        );
    }
    assert!(html.contains("<style>"), "inline CSS");
    assert_eq!(external_references(&doc, &html), Vec::<String>::new());
    // The Markdown shows the same page, the plot linked beside it.
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        md.contains("](compare.svg)") && md.contains("## Verdict"),
        "{md}"
    );
    // Broken cases: an unclosed table does not parse, a CDN stylesheet is seen.
    assert!(parse(&html.replacen("</table>", "", 1)).is_err());
    let linked = html.replacen(
        "<style>",
        "<link rel=\"stylesheet\" href=\"https://cdn.example/x.css\"/><style>",
        1,
    );
    let d = parse(&linked).unwrap();
    assert!(!external_references(&d, &linked).is_empty());
}

#[test]
fn the_metadata_names_every_input_with_its_hash() {
    let dir = temp_dir();
    let out = dir.path().join("r");
    ok(&[
        "report",
        "--scenario",
        "packaging",
        "--chips",
        C25,
        "--noise",
        "gaussian",
        "--seed",
        "7",
        "--out",
        out.to_str().unwrap(),
    ]);
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let m = &j["metadata"];
    let keys: BTreeSet<&str> = m.as_object().unwrap().keys().map(String::as_str).collect();
    let want: BTreeSet<&str> = [
        "version",
        "revision",
        "command",
        "date",
        "seed",
        "object",
        "scenarios",
        "noise",
        "period",
        "vision_latency",
        "model",
        "chips",
    ]
    .into();
    assert_eq!(keys, want);
    assert_eq!(m["version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(m["seed"], 7);
    assert_eq!(m["noise"]["type"], "gaussian");
    assert_eq!(m["period"], 0.04);
    assert_eq!(m["vision_latency"], 0.02);
    assert_eq!(m["scenarios"][0]["name"], "packaging");
    assert!(m["command"].as_str().unwrap().contains("--noise gaussian"));
    // The reference SHA-256 of "abc" (FIPS 180-2): the test's hash is right.
    assert_eq!(
        sha256(b"abc"),
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
    );
    let chips = m["chips"].as_array().unwrap();
    assert_eq!(chips.len(), 1);
    assert_eq!(chips[0]["file"], C25);
    let bytes = std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join(C25)).unwrap();
    assert_eq!(chips[0]["sha256"], sha256(&bytes).as_str());
    // Broken case: a file one byte longer has another hash.
    let mut edited = bytes.clone();
    edited.push(b'\n');
    assert_ne!(chips[0]["sha256"], sha256(&edited).as_str());
    let model =
        std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("src/net/default_model.json"))
            .unwrap();
    assert_eq!(m["model"]["sha256"], sha256(&model).as_str());
    // The same block on standard output, and the harness's fields beside it.
    let j = serde_json::from_str::<serde_json::Value>(&stdout(&ok(&[
        "report",
        "--scenario",
        "circle",
        "--chips",
        C25,
        "--format",
        "json",
    ])))
    .unwrap();
    assert_eq!(j["metadata"]["chips"][0]["file"], C25);
    assert!(j["implementations"].as_array().unwrap().len() >= 2);
    // A reference has no latency model: none, and no verdict.
    assert!(j["implementations"][0]["latency"]["seconds"].is_null());
    assert!(j["implementations"][0]["budget"]["fits"].is_null());
}

/// The notation of one cell: `sci`, `fixed:DECIMALS`, or `None` for a cell
/// that is not a number (empty, `none`, `0`, `failed`, text).
fn notation(cell: &str) -> Option<String> {
    let c = cell.trim();
    if c == "0" || c.parse::<f64>().is_err() {
        return None;
    }
    if c.contains('e') {
        return Some("sci".into());
    }
    Some(format!("fixed:{}", c.split('.').nth(1).map_or(0, str::len)))
}

/// Whether the notations of one column's cells are one format: one
/// number of decimals, or scientific where the plain cells are the values
/// from 1 up (whose exponent, 0 to 4, a scientific column leaves out).
fn one_format(cells: &[&str]) -> bool {
    let kinds: BTreeSet<String> = cells.iter().filter_map(|c| notation(c)).collect();
    if !kinds.contains("sci") {
        return kinds.len() <= 1;
    }
    cells
        .iter()
        .filter(|c| notation(c).is_some_and(|k| k != "sci"))
        .all(|c| c.trim().parse::<f64>().is_ok_and(|v| v.abs() >= 1.0))
}

/// The columns of the first Markdown table after `heading` whose numbers
/// mix notations: `(column, notations)`.
fn mixed_columns(md: &str, heading: &str) -> Vec<(String, BTreeSet<String>)> {
    let start = md.find(heading).expect("heading");
    let lines: Vec<&str> = md[start..]
        .lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .collect();
    let cells = |l: &str| -> Vec<String> {
        l.trim_matches('|')
            .split(" | ")
            .map(|c| c.trim().to_string())
            .collect()
    };
    let header = cells(lines[0]);
    let mut out = vec![];
    for (i, h) in header.iter().enumerate() {
        let column: Vec<String> = lines[2..]
            .iter()
            .filter_map(|l| cells(l).get(i).cloned())
            .collect();
        let column: Vec<&str> = column.iter().map(String::as_str).collect();
        if !one_format(&column) {
            out.push((
                h.clone(),
                column.iter().filter_map(|c| notation(c)).collect(),
            ));
        }
    }
    out
}

#[test]
fn every_numeric_column_has_one_number_format() {
    // Values that once printed as 0.0308 and 9.51e-3 in one column.
    // Plain now: they lie within four decades of each other.
    let cells = column(&[Some(0.0308), Some(9.51e-3), Some(0.0), None]);
    assert_eq!(cells, ["0.03080", "0.00951", "0", ""]);
    assert_eq!(column(&[Some(1.5), Some(12.25)]), ["1.50", "12.25"]);
    assert_eq!(column(&[Some(f64::NAN)]), ["failed"]);
    // The candidates' position errors at use, once 1.30e0 beside 6.14e-3.
    assert_eq!(
        column(&[Some(1.29987), Some(6.14e-3), Some(0.2094)]),
        ["1.29987", "0.00614", "0.20940"]
    );
    // Over many decades: scientific, but a value from 1 up is plain, and
    // rounding up to 1 gives no e0.
    assert_eq!(
        column(&[Some(1.3), Some(1.77e-4), Some(3.24e-2), Some(20.5)]),
        ["1.30", "1.77e-4", "3.24e-2", "20.5"]
    );
    assert_eq!(column(&[Some(0.99996), Some(3.1e-6)]), ["1.00", "3.10e-6"]);
    assert_eq!(column(&[Some(2.5e5), Some(3.0)]), ["2.50e5", "3.00"]);
    for cells in [
        column(&[Some(0.0308), Some(9.51e-3)]),
        column(&[Some(1.3), Some(1.77e-4), Some(20.5)]),
    ] {
        let cells: Vec<&str> = cells.iter().map(String::as_str).collect();
        assert!(one_format(&cells), "{cells:?}");
    }
    // Broken cases: plain beside scientific below 1, two decimals counts.
    assert!(!one_format(&["0.0308", "9.51e-3"]));
    assert!(!one_format(&["0.031", "0.00951"]));
    let md = stdout(&ok(&[
        "report",
        "--scenario",
        "circle",
        "--chips",
        C25,
        CNU,
        ETANN,
        "--chips-sampled",
        "2",
    ]));
    for heading in ["## Summary", "## Decision", "## TI TMS320C25"] {
        assert_eq!(mixed_columns(&md, heading), vec![], "{heading}: {md}");
    }
    let cmp = stdout(&ok(&[
        "compare",
        "--scenario",
        "circle",
        "--chips",
        C25,
        CNU,
    ]));
    assert_eq!(mixed_columns(&cmp, "# Comparison"), vec![], "{cmp}");
    // Broken case: the checker sees a mixed column.
    let bad = "## T\n\n| a | b |\n|---|---:|\n| x | 0.0308 |\n| y | 9.51e-3 |\n";
    assert_eq!(mixed_columns(bad, "## T").len(), 1);
    // The reference rows have no latency: none, not 0.
    let reference = md
        .lines()
        .find(|l| l.starts_with("| float reference"))
        .unwrap();
    assert!(reference.contains("| none |"), "{reference}");
    // The stage table totals seconds only: no cycles summed over clocks.
    let cnu = &md[md.find("## Neural Semiconductor CNU3232S").unwrap()..];
    let total = cnu.lines().find(|l| l.starts_with("| total |")).unwrap();
    let cells: Vec<&str> = total.trim_matches('|').split('|').map(str::trim).collect();
    assert_eq!(cells[1..4], ["", "", ""], "{total}");
    assert!(cells[4].parse::<f64>().is_ok(), "{total}");
}

#[test]
fn counters_carry_their_denominators() {
    let j: serde_json::Value = serde_json::from_str(&stdout(&ok(&[
        "report",
        "--scenario",
        "circle",
        "--chips",
        ETANN,
        "--chips-sampled",
        "3",
        "--format",
        "json",
    ])))
    .unwrap();
    // Steps: every sample from the sixth (the first full window) to the
    // one before the last, whose successor is compared.
    let samples = j["metadata"]["scenarios"][0]["samples"].as_u64().unwrap();
    assert_eq!(j["steps"].as_u64(), Some(samples - 6));
    let md = stdout(&ok(&[
        "report",
        "--scenario",
        "circle",
        "--chips",
        ETANN,
        "--chips-sampled",
        "3",
    ]));
    let want = format!("in {} prediction steps of 3 instances", 3 * (samples - 6));
    let lines: Vec<&str> = md.lines().filter(|l| l.contains("saturated")).collect();
    assert!(!lines.is_empty(), "{md}");
    for l in lines {
        assert!(l.contains(&want), "{l}");
    }
}

#[test]
fn compare_sweep_and_budget_save_their_pages_too() {
    let dir = temp_dir();
    let d = |n: &str| dir.path().join(n);
    let c = d("c");
    ok(&[
        "compare",
        "--scenario",
        "circle",
        "--chips",
        C25,
        "--period",
        "0.02",
        "--out",
        c.to_str().unwrap(),
    ]);
    let s = d("s");
    ok(&[
        "sweep",
        "--chip",
        C25,
        "--param",
        "dsp.formats.weight_frac_bits=8..12:2",
        "--scenario",
        "circle",
        "--out",
        s.to_str().unwrap(),
    ]);
    let b = d("b");
    ok(&[
        "budget",
        "--chip",
        C25,
        "--scenario",
        "circle",
        "--period",
        "0.04",
        "--vision-latency",
        "0.02",
        "--out",
        b.to_str().unwrap(),
    ]);
    for (dir, stem) in [
        (&c, "compare"),
        (&s, "sweep-weight_frac_bits"),
        (&b, "budget"),
    ] {
        for ext in ["md", "html", "json", "csv"] {
            assert!(dir.join(format!("{stem}.{ext}")).is_file(), "{stem}.{ext}");
        }
        let html = std::fs::read_to_string(dir.join(format!("{stem}.html"))).unwrap();
        let doc = parse(&html).unwrap_or_else(|e| panic!("{stem}.html: {e}"));
        assert_eq!(external_references(&doc, &html), Vec::<String>::new());
        let j: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join(format!("{stem}.json"))).unwrap(),
        )
        .unwrap();
        assert_eq!(j["metadata"]["chips"][0]["file"], C25, "{stem}");
    }
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(c.join("compare.json")).unwrap()).unwrap();
    assert_eq!(j["metadata"]["period"], 0.02, "compare --period");
    let csv = std::fs::read_to_string(s.join("sweep-weight_frac_bits.csv")).unwrap();
    assert!(csv.starts_with("dsp.formats.weight_frac_bits,"), "{csv}");
    assert!(s.join("sweep-weight_frac_bits.svg").is_file());
}

#[test]
fn a_period_in_milliseconds_gets_a_hint_and_noise_level_is_a_flag() {
    let o = run_cli(&["report", "--period", "40", "--no-cubic"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("did you mean 0.04?"), "{}", stderr(&o));
    let j: serde_json::Value = serde_json::from_str(&stdout(&ok(&[
        "report",
        "--scenario",
        "circle",
        "--chips",
        C25,
        "--noise-level",
        "1.5",
        "--format",
        "json",
    ])))
    .unwrap();
    assert_eq!(j["metadata"]["noise"]["type"], "uniform");
    assert_eq!(j["metadata"]["noise"]["position_pct"][0], 1.5);
    let o = run_cli(&["report", "--noise-level", "150"]);
    assert!(
        !o.status.success() && stderr(&o).contains("--noise-level"),
        "{}",
        stderr(&o)
    );
}

/// The flags of `help` (a command's `--help`), less `--help`, `--version`
/// and the global `--max-work`.
fn help_flags(help: &str) -> BTreeSet<String> {
    help.lines()
        .filter_map(|l| {
            let t = l.trim_start();
            let t = t.strip_prefix("-h, ").unwrap_or(t);
            let t = if t.len() > 4 && t.as_bytes()[0] == b'-' && t.as_bytes()[2] == b',' {
                &t[4..]
            } else {
                t
            };
            t.strip_prefix("--").map(|r| {
                r.split([' ', '=', '<', '.'])
                    .next()
                    .unwrap_or("")
                    .to_string()
            })
        })
        .filter(|f| !f.is_empty() && !matches!(f.as_str(), "help" | "version" | "max-work"))
        .map(|f| format!("--{f}"))
        .collect()
}

/// What is wrong with `synopsis` against `help`: flags it names that the
/// command does not have, and, unless it ends in `...`, flags it leaves out.
fn synopsis_problems(synopsis: &str, help: &str) -> Vec<String> {
    let have = help_flags(help);
    let named: BTreeSet<String> = synopsis
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '-'))
        .filter(|w| w.starts_with("--"))
        .map(str::to_string)
        .collect();
    let mut out: Vec<String> = named
        .difference(&have)
        .map(|f| format!("{f} is not a flag"))
        .collect();
    if !synopsis.trim_end().ends_with("...") {
        out.extend(have.difference(&named).map(|f| format!("{f} is missing")));
    }
    out
}

/// The README's command table: `(command words, synopsis)`.
fn readme_synopses() -> Vec<(Vec<String>, String)> {
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    readme
        .lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .filter_map(|l| l.split_once("` |"))
        .map(|(syn, _)| syn.replace("\\|", "|"))
        .filter(|syn| !syn.ends_with(".ron"))
        .map(|syn| {
            let words: Vec<String> = syn
                .split_whitespace()
                .take_while(|w| {
                    w.chars()
                        .all(|c| c.is_ascii_lowercase() || c == '-' || c == '1')
                })
                .take_while(|w| !w.starts_with('-'))
                .map(str::to_string)
                .collect();
            (words, syn)
        })
        .collect()
}

#[test]
fn readme_synopses_match_the_flags() {
    let rows = readme_synopses();
    let top = stdout(&ok(&["--help"]));
    // Every command of the binary has a row.
    for cmd in [
        "train", "predict", "report", "budget", "sweep", "compare", "figures", "vectors", "verify",
    ] {
        assert!(top.contains(cmd));
        assert!(
            rows.iter().any(|(w, _)| w[0] == cmd),
            "no README row for {cmd}"
        );
    }
    for sub in ["table1", "docs"] {
        assert!(
            rows.iter()
                .any(|(w, _)| w.len() > 1 && w[0] == "experiment" && w[1] == sub),
            "no README row for experiment {sub}"
        );
    }
    let mut problems = vec![];
    for (words, synopsis) in &rows {
        if words.first().is_some_and(|w| w == "analog") {
            // One row for five studies; each must have a --help.
            continue;
        }
        let mut args: Vec<&str> = words.iter().map(String::as_str).collect();
        args.push("--help");
        let help = stdout(&ok(&args));
        for p in synopsis_problems(synopsis, &help) {
            problems.push(format!("{}: {p}", words.join(" ")));
        }
    }
    assert!(problems.is_empty(), "{problems:#?}");
    // Broken case: a synopsis without --noise and with a flag that is gone.
    let help = stdout(&ok(&["budget", "--help"]));
    let stale = synopsis_problems(
        "budget [--chip FILE] --period S --vision-latency S [--gone]",
        &help,
    );
    assert!(stale.iter().any(|p| p == "--noise is missing"), "{stale:?}");
    assert!(
        stale.iter().any(|p| p == "--gone is not a flag"),
        "{stale:?}"
    );
}

#[test]
fn help_has_an_example_the_scenarios_and_every_choice() {
    for cmd in ["report", "compare", "sweep", "budget"] {
        let h = stdout(&ok(&[cmd, "--help"]));
        assert!(h.contains(&format!("anticipator {cmd} ")), "{cmd}: {h}");
        for s in anticipator::motion::scenario::BUILTIN {
            assert!(h.contains(s), "{cmd} --help lists {s}");
        }
    }
    let h = stdout(&ok(&["experiment", "table1", "--help"]));
    assert!(h.contains("[possible values: md, json, csv]"), "{h}");
    assert!(h.contains("[possible values: uniform, gaussian]"), "{h}");
}

#[test]
fn experiment_docs_fills_a_fresh_folder_and_prints_a_summary() {
    // The blocks a fresh document starts with are the ones regenerate fills.
    let skeleton = anticipator::experiments::docs::skeleton();
    for b in anticipator::experiments::docs::BLOCKS {
        let filled = anticipator::experiments::docs::splice(&skeleton, b, "x\n", "fresh").unwrap();
        assert!(filled.contains(&format!("<!-- generated:{b} -->\n\nx\n\n<!-- end:{b} -->")));
    }
}

#[test]
fn the_verdict_weighs_accuracy_over_the_parts_running_the_network() {
    // On the clean circle the C25's FIR ls-line differs from the f64 network
    // by more than the network's own error (a different predictor, not a
    // loss of arithmetic); the C25 running the network does not.
    let out = ok(&[
        "report",
        "--scenario",
        "circle",
        "--chips",
        "chips/ti-tms320c25.ron",
    ]);
    let md = String::from_utf8(out.stdout).unwrap();
    let line = md
        .lines()
        .find(|l| l.contains("separate the parts"))
        .unwrap_or_else(|| panic!("no accuracy verdict: {md}"));
    assert!(line.contains("does not separate"), "{line}");
    assert!(!line.contains("ls-"), "{line}");
    // The FIR rows are in the report, and one of them is worse than the
    // network's own error: the broken definition (every row) would say
    // accuracy separates the parts.
    let fir = md
        .lines()
        .find(|l| l.starts_with("| TI TMS320C25 ls-line |"))
        .expect("the FIR row is in the summary");
    let loss: f64 = fir.split('|').nth(3).unwrap().trim().parse().unwrap();
    let own: f64 = md
        .lines()
        .find(|l| l.starts_with("| float reference (network, f64) |"))
        .unwrap()
        .split('|')
        .nth(7)
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    assert!(loss >= own, "ls-line {loss} vs own error {own}");
}

/// The cells of the Markdown table whose header line starts with `head`:
/// one map of column name to cell per row.
fn markdown_table(md: &str, head: &str) -> Vec<std::collections::BTreeMap<String, String>> {
    let cells = |l: &str| -> Vec<String> {
        l.trim()
            .trim_matches('|')
            .split('|')
            .map(|c| c.trim().to_string())
            .collect()
    };
    let mut lines = md.lines().skip_while(|l| !l.starts_with(head));
    let header = cells(lines.next().expect("the table is on the page"));
    lines
        .skip(1)
        .take_while(|l| l.starts_with('|'))
        .map(|l| header.iter().cloned().zip(cells(l)).collect())
        .collect()
}

/// Whether `csv_value` (full precision) rounds to the page's `cell` (three
/// significant figures, fixed or scientific).
fn shows_as(csv_value: &str, cell: &str) -> bool {
    let (Ok(v), Ok(c)) = (csv_value.parse::<f64>(), cell.parse::<f64>()) else {
        return false;
    };
    let magnitude = c.abs().max(f64::MIN_POSITIVE).log10().floor();
    (v - c).abs() <= 0.5 * 10f64.powf(magnitude - 2.0) * 1.000_001
}

#[test]
fn the_csv_holds_the_candidate_table_and_the_metadata_a_sidecar() {
    let dir = temp_dir();
    let out = dir.path().join("r");
    ok(&[
        "report",
        "--scenario",
        "circle",
        "--chips",
        C25,
        CNU,
        "--out",
        out.to_str().unwrap(),
    ]);
    let read = |f: &str| std::fs::read_to_string(out.join(f)).unwrap();
    // The sidecar is the JSON's metadata, and the listing names it.
    let json: serde_json::Value = serde_json::from_str(&read("report.json")).unwrap();
    let meta: serde_json::Value = serde_json::from_str(&read("report.meta.json")).unwrap();
    assert_eq!(meta, json["metadata"]);
    assert!(meta["chips"].as_array().unwrap().len() == 2);
    assert!(read("files.sha256").contains("  report.meta.json\n"));
    // One CSV line per row; the candidates' lines carry what the page's
    // candidate table shows, which is computed from the decision's
    // candidates, not from the rows the CSV is written from.
    let csv_text = read("report.csv");
    let mut reader = csv::Reader::from_reader(csv_text.as_bytes());
    let header = reader.headers().unwrap().clone();
    let lines: Vec<std::collections::BTreeMap<String, String>> = reader
        .records()
        .map(|r| {
            header
                .iter()
                .map(String::from)
                .zip(r.unwrap().iter().map(String::from))
                .collect()
        })
        .collect();
    assert_eq!(
        lines.len(),
        json["implementations"].as_array().unwrap().len()
    );
    let page = markdown_table(&read("report.md"), "| candidate |");
    assert_eq!(page.len(), 1 + 3 + 1, "C25 network and 3 FIR programs, CNU");
    let agree = |lines: &[std::collections::BTreeMap<String, String>]| -> Result<(), String> {
        for p in &page {
            let l = lines
                .iter()
                .find(|l| l["name"] == p["candidate"])
                .ok_or(format!("no CSV line for {}", p["candidate"]))?;
            for (csv_col, page_col) in [
                ("error_at_use_position_mm", "pos error at use mm"),
                ("error_at_use_orientation_deg", "angle error at use deg"),
            ] {
                if !shows_as(&l[csv_col], &p[page_col]) {
                    return Err(format!(
                        "{}: {csv_col} {} is shown as {}",
                        p["candidate"], l[csv_col], p[page_col]
                    ));
                }
            }
            if l["decision"] != p["decision"] || l["row"] != p["row"] {
                return Err(format!("{}: {l:?} against {p:?}", p["candidate"]));
            }
        }
        Ok(())
    };
    agree(&lines).unwrap();
    let picks: Vec<&str> = lines
        .iter()
        .filter(|l| l["decision"] == "pick")
        .map(|l| l["name"].as_str())
        .collect();
    assert_eq!(picks, [json["decision"]["pick"]["name"].as_str().unwrap()]);
    // Not candidates: the references, with no decision and no memory unit.
    let reference = lines.iter().find(|l| l["row"] == "reference").unwrap();
    assert_eq!(
        (
            reference["decision"].as_str(),
            reference["memory_unit"].as_str()
        ),
        ("", "")
    );
    // Broken cases: an error at use 2 % off, or the pick moved to another
    // line, is seen.
    let mut off = lines.clone();
    let c25 = off
        .iter_mut()
        .find(|l| l["name"] == "TI TMS320C25")
        .unwrap();
    let v: f64 = c25["error_at_use_position_mm"].parse().unwrap();
    c25.insert("error_at_use_position_mm".into(), (v * 1.02).to_string());
    assert!(agree(&off).is_err());
    let mut moved = lines.clone();
    for l in &mut moved {
        let d = match l["decision"].as_str() {
            "pick" => "meets all",
            "meets all" => "pick",
            d => d,
        };
        l.insert("decision".into(), d.into());
    }
    assert!(agree(&moved).is_err());
}

/// What the first printed sheet of a saved page holds: the elements of the
/// body before the print page break (`div.rest`), or an error saying what
/// does not belong there.
fn front_of(html: &str) -> Result<Vec<String>, String> {
    let doc = parse(html).map_err(|e| e.to_string())?;
    let body = doc
        .descendants()
        .find(|n| n.has_tag_name("body"))
        .ok_or("no body")?;
    let mut front = vec![];
    let mut rest = false;
    for n in body.children().filter(|n| n.is_element()) {
        if n.has_tag_name("div") && n.attribute("class") == Some("rest") {
            rest = true;
            // After the break: only folded sections.
            for c in n.children().filter(|c| c.is_element()) {
                if !(c.has_tag_name("details") && c.attribute("class") == Some("section")) {
                    return Err(format!(
                        "{} outside a section after the break",
                        c.tag_name().name()
                    ));
                }
            }
            continue;
        }
        if rest && !n.has_tag_name("script") {
            return Err(format!("{} after the break", n.tag_name().name()));
        }
        if !rest {
            front.push(n.tag_name().name().to_string());
        }
    }
    if !rest {
        return Err("no page break".into());
    }
    let text: String = body
        .children()
        .filter(|n| n.is_element() && !["div", "figure", "script"].contains(&n.tag_name().name()))
        .flat_map(|n| n.descendants().filter_map(|d| d.text()).collect::<Vec<_>>())
        .collect();
    // The front prints on one sheet: the decision, one table and one plot;
    // the hashes and the long lists come after the break.
    if front.iter().filter(|t| *t == "table").count() > 1 {
        return Err(format!("more than the candidate table in front: {front:?}"));
    }
    if front.iter().filter(|t| *t == "figure").count() > 1 {
        return Err(format!("more than one plot in front: {front:?}"));
    }
    if text
        .split(|c: char| !c.is_ascii_hexdigit())
        .any(|w| w.len() == 64)
    {
        return Err("a SHA-256 in front".into());
    }
    // The default report's front is about 7,200 characters and prints on
    // one A4 sheet at the print style's 8 pt (looked at in a browser).
    if text.len() > 9000 {
        return Err(format!("{} characters of text in front", text.len()));
    }
    Ok(front)
}

#[test]
fn the_first_page_holds_the_decision_its_table_and_the_plot_and_the_rest_follows_a_break() {
    let dir = temp_dir();
    let out = dir.path().join("r");
    ok(&["report", "--out", out.to_str().unwrap()]);
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let front = front_of(&html).unwrap();
    assert_eq!(
        front
            .iter()
            .filter(|t| ["h1", "dl", "h2", "table", "figure"].contains(&t.as_str()))
            .cloned()
            .collect::<Vec<_>>(),
        ["h1", "dl", "h2", "table", "figure"],
        "{front:?}"
    );
    // The print style breaks before the rest and the sections are opened
    // for print.
    assert!(html.contains("div.rest{break-before:page}"));
    assert!(html.contains("beforeprint"));
    // Every section is headed, the files with their hashes among them.
    let doc = parse(&html).unwrap();
    let sections: Vec<&str> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("section"))
        .filter_map(|n| {
            n.descendants()
                .find(|d| d.has_tag_name("h2"))
                .and_then(|h| h.text())
        })
        .collect();
    for s in [
        "Verdict",
        "Summary",
        "Parts, memory and provenance",
        "Arithmetic",
        "Files read",
    ] {
        assert!(sections.contains(&s), "{s}: {sections:?}");
    }
    // Numbers do not break: every word with a digit and a sign in the
    // front's paragraphs and list items is one unbreakable span.
    let loose = |html: &str| -> Vec<String> {
        let doc = parse(html).unwrap();
        doc.descendants()
            .filter(|n| n.has_tag_name("p") || n.has_tag_name("li"))
            .flat_map(|n| {
                n.children()
                    .filter(|c| c.is_text())
                    .filter_map(|c| c.text())
            })
            .flat_map(|t| t.split(' '))
            .filter(|w| w.contains('-') && w.chars().any(|c| c.is_ascii_digit()))
            .map(String::from)
            .collect()
    };
    assert_eq!(loose(&html), Vec::<String>::new());
    // Broken cases: the summary table moved in front, the hashes in front,
    // no break at all, a number left breakable: each is seen.
    let moved = html.replacen(
        "<div class=\"rest\">\n",
        "<table><tbody><tr><td>x</td></tr></tbody></table>\n<div class=\"rest\">\n",
        1,
    );
    assert!(front_of(&moved).is_err());
    let hashed = html.replacen(
        "<h2>Decision</h2>",
        &format!("<h2>Decision</h2><p>model SHA-256 {}</p>", "ab".repeat(32)),
        1,
    );
    assert!(front_of(&hashed).is_err());
    let flat = html.replacen("<div class=\"rest\">", "<div>", 1);
    assert!(front_of(&flat).is_err());
    let breakable = html
        .replacen("<span class=\"nb\">", "", 1)
        .replacen("</span>", "", 1);
    assert!(!loose(&breakable).is_empty());
}

/// The headings of a saved page's folded sections, in order.
fn section_titles(html: &str) -> Vec<String> {
    let doc = parse(html).unwrap();
    doc.descendants()
        .filter(|n| n.attribute("class") == Some("section"))
        .filter_map(|n| {
            n.descendants()
                .find(|d| d.has_tag_name("h2"))
                .and_then(|h| h.text())
                .map(String::from)
        })
        .collect()
}

/// `compare` of the C25 and the CNU, and the CNU's `budget` at 40 ms with
/// 20 ms of vision: the pages the tests below save and print.
const COMPARE_TWO: [&str; 4] = ["compare", "--chips", C25, CNU];
const BUDGET_CNU: [&str; 7] = [
    "budget",
    "--chip",
    CNU,
    "--period",
    "0.04",
    "--vision-latency",
    "0.02",
];

#[test]
fn compare_and_budget_open_with_their_decision_and_fold_the_rest_after_a_break() {
    let dir = temp_dir();
    let (cmp, bud) = (dir.path().join("c"), dir.path().join("b"));
    ok(&[&COMPARE_TWO[..], &["--out", cmp.to_str().unwrap()]].concat());
    ok(&[&BUDGET_CNU[..], &["--out", bud.to_str().unwrap()]].concat());
    let key = |front: &[String]| -> Vec<String> {
        front
            .iter()
            .filter(|t| ["h1", "dl", "h2", "table", "figure"].contains(&t.as_str()))
            .cloned()
            .collect()
    };
    // compare: the decision, its candidate table and the plot in front.
    let html = std::fs::read_to_string(cmp.join("compare.html")).unwrap();
    assert_eq!(
        key(&front_of(&html).unwrap()),
        ["h1", "dl", "h2", "table", "figure"]
    );
    assert_eq!(
        section_titles(&html),
        ["Comparison", "Error at use", "Files read"]
    );
    assert!(html.contains("div.rest{break-before:page}") && html.contains("beforeprint"));
    // budget: the decision and its candidate table in front (it has no
    // plot), each part's budget a section, the files read last.
    let html_b = std::fs::read_to_string(bud.join("budget.html")).unwrap();
    assert_eq!(
        key(&front_of(&html_b).unwrap()),
        ["h1", "dl", "h2", "table"]
    );
    let titles = section_titles(&html_b);
    assert_eq!(
        titles,
        [
            "Latency budget: Neural Semiconductor CNU3232S",
            "Files read"
        ],
        "{titles:?}"
    );
    // Broken cases: the comparison's table back in front, or no break.
    let moved = html.replacen(
        "<div class=\"rest\">\n",
        "<table><tbody><tr><td>x</td></tr></tbody></table>\n<div class=\"rest\">\n",
        1,
    );
    assert!(front_of(&moved).is_err());
    assert!(front_of(&html_b.replacen("<div class=\"rest\">", "<div>", 1)).is_err());
}

/// Whether `printed` (what a command writes to standard output) has the
/// saved page's sections in its order and its tables to the line: the
/// saved `.md`'s `## ` headings but "Files read" (the metadata stays with
/// the saved page), and every table line.
fn printed_as_saved(printed: &str, saved: &str) -> Result<(), String> {
    let headings = |md: &str| -> Vec<String> {
        md.lines()
            .filter_map(|l| l.strip_prefix("## "))
            .filter(|t| *t != "Files read")
            .map(String::from)
            .collect()
    };
    let tables = |md: &str| -> Vec<String> {
        md.lines()
            .filter(|l| l.starts_with('|'))
            .map(String::from)
            .collect()
    };
    if headings(printed) != headings(saved) {
        return Err(format!(
            "sections {:?} printed, {:?} saved",
            headings(printed),
            headings(saved)
        ));
    }
    if tables(printed) != tables(saved) {
        return Err("the tables differ".into());
    }
    Ok(())
}

#[test]
fn compare_and_budget_print_what_their_saved_pages_show_in_its_order() {
    let dir = temp_dir();
    let (cmp, bud) = (dir.path().join("c"), dir.path().join("b"));
    let (compare, budget) = (COMPARE_TWO, BUDGET_CNU);
    let printed_c = stdout(&ok(&compare));
    let printed_b = stdout(&ok(&budget));
    ok(&[&compare[..], &["--out", cmp.to_str().unwrap()]].concat());
    ok(&[&budget[..], &["--out", bud.to_str().unwrap()]].concat());
    let saved_c = std::fs::read_to_string(cmp.join("compare.md")).unwrap();
    let saved_b = std::fs::read_to_string(bud.join("budget.md")).unwrap();
    assert_eq!(printed_as_saved(&printed_c, &saved_c), Ok(()));
    assert_eq!(printed_as_saved(&printed_b, &saved_b), Ok(()));
    assert!(printed_b.contains("| total |"), "{printed_b}");
    // Broken cases: the comparison's table without its heading (the old
    // order), and a budget line in the old format (times to 3 decimals of
    // a millisecond).
    assert!(printed_as_saved(&printed_c.replacen("## Comparison\n", "", 1), &saved_c).is_err());
    let old_line = printed_b.replacen("| 20.0 ms |", "| 20.000 ms |", 1);
    assert_ne!(old_line, printed_b);
    assert!(printed_as_saved(&old_line, &saved_b).is_err());
}

/// The words of a rendered page that show float noise: a decimal number
/// with more than seven significant digits (`19.998999999999878`), an
/// exponent below -9 (`6.37e-14`), an exponent of 0 to 4 on a number that
/// fits fixed point (`1.30e0`, `1.50e1`), or a value that is not a number.
fn noisy_numbers(text: &str) -> Vec<String> {
    let mut out = vec![];
    for raw in text.split(|c: char| c.is_whitespace() || "|(),;:[]/=*`'\"".contains(c)) {
        let w = raw
            .trim_end_matches(['.', '%'])
            .trim_start_matches(['+', '~']);
        if ["NaN", "inf", "-inf"].contains(&w) {
            out.push(w.to_string());
            continue;
        }
        if w.parse::<f64>().is_err() || !w.contains(['.', 'e']) {
            continue;
        }
        let (mantissa, exponent) = match w.split_once('e') {
            Some((m, e)) => (m, e.parse::<i32>().ok()),
            None => (w, None),
        };
        let digits = mantissa
            .chars()
            .filter(char::is_ascii_digit)
            .collect::<String>()
            .trim_start_matches('0')
            .len();
        if digits > 7 || exponent.is_some_and(|e| e < -9 || (0..5).contains(&e)) {
            out.push(w.to_string());
        }
    }
    out
}

#[test]
fn no_page_shows_float_noise() {
    // The checker sees each kind of noise the pages once showed.
    for bad in [
        "Period 19.998999999999878 ms",
        "spans +-0.8888888888888888",
        "| 6.37e-14 |",
        "15.0000 beside 1.50e1 ms",
        "| 1.30e0 | 6.14e-3 |",
        "error NaN mm",
    ] {
        assert!(!noisy_numbers(bad).is_empty(), "{bad}");
    }
    assert_eq!(
        noisy_numbers("19.999 ms, 3.94e-4 deg, 1.30 mm, < 1e-9 deg, 2-1486, 1e5, 0.0314"),
        Vec::<String>::new()
    );
    let input = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/hawkeye-ball-1.csv");
    let input = input.to_str().unwrap();
    for args in [
        vec!["report"],
        vec!["report", "--input", input, "--chips-sampled", "2"],
        vec!["compare"],
        vec!["budget", "--period", "0.04", "--vision-latency", "0.02"],
    ] {
        let page = stdout(&ok(&args));
        assert_eq!(noisy_numbers(&page), Vec::<String>::new(), "{args:?}");
    }
}

#[test]
fn every_percentage_is_of_the_same_range_as_its_millimetres() {
    let j: serde_json::Value = serde_json::from_str(&stdout(&ok(&[
        "report",
        "--scenario",
        "circle",
        "--chips",
        C25,
        ETANN,
        "--chips-sampled",
        "2",
        "--format",
        "json",
    ])))
    .unwrap();
    // mm / % is the working range's hundredth: one value for every figure
    // of a row that is over the linear DOFs.
    let range_of = |mm: f64, pct: f64| mm / pct;
    let check = |rows: &[serde_json::Value], one_step_pct: &str| -> Result<(), String> {
        for r in rows {
            let one = range_of(
                r["position_rms_mm"].as_f64().unwrap(),
                r.pointer(one_step_pct).and_then(|v| v.as_f64()).unwrap(),
            );
            let u = &r["error_at_use"];
            let at_use = range_of(
                u["position_rms_mm"].as_f64().unwrap(),
                u["position_rms_pct"].as_f64().unwrap(),
            );
            if (one / at_use - 1.0).abs() > 1e-9 {
                return Err(format!(
                    "{}: range {one} one step, {at_use} at use",
                    r["name"]
                ));
            }
            // At a delay of one period the two are one figure, analog rows
            // included.
            if u["delay_seconds"] == 0.04 && r["position_rms_mm"] != u["position_rms_mm"] {
                return Err(format!("{}: one step and at use differ", r["name"]));
            }
        }
        Ok(())
    };
    let rows = j["implementations"].as_array().unwrap();
    assert!(
        rows.iter()
            .any(|r| r["name"].as_str().unwrap().contains("ETANN"))
    );
    check(rows, "/position_rms_pct").unwrap();
    // Broken case: the pooled x, y, theta percentage is of another range.
    assert!(check(rows, "/error_vs_truth/position/rms_pct").is_err());
    // The page's summary shows the same % as the error table's at use.
    let md = stdout(&ok(&["report", "--scenario", "circle", "--chips", C25]));
    let summary = markdown_table(&md, "| implementation | parts |");
    let errors = markdown_table(&md, "| implementation | method | error pos RMS mm |");
    for s in &summary {
        let e = errors
            .iter()
            .find(|e| e["implementation"] == s["implementation"])
            .unwrap();
        assert_eq!(
            s["error pos RMS %"], e["at use %"],
            "{}",
            s["implementation"]
        );
    }
}

#[test]
fn a_stage_without_a_clock_says_timed_not_zero() {
    let md = stdout(&ok(&[
        "report",
        "--scenario",
        "circle",
        "--chips",
        ETANN,
        "--chips-sampled",
        "1",
    ]));
    let zero_clock = |md: &str| {
        md.lines()
            .filter(|l| l.contains("| etann |") || l.contains("| board |"))
            .any(|l| l.contains("| 0 | 0 |"))
    };
    assert!(!zero_clock(&md), "{md}");
    let layer = md
        .lines()
        .find(|l| l.starts_with("| layer 1 | etann |"))
        .unwrap();
    assert!(layer.contains("| timed | timed |"), "{layer}");
    // Broken case: the old row is seen.
    assert!(zero_clock("| dac | board | 0 | 0 | 1.000 |"));
}

/// The absent values of a Markdown page that are not explained: a cell
/// that is `-` (a placeholder reading as data), or an empty cell of a
/// numeric (right-aligned) column whose table has no note under it saying
/// `Empty under "COLUMN"`. Each fault names its table and column.
fn unexplained_absences(md: &str) -> Vec<String> {
    let cells = |l: &str| -> Vec<String> {
        l.trim()
            .strip_prefix('|')
            .and_then(|l| l.strip_suffix('|'))
            .unwrap_or(l)
            .split(" | ")
            .map(|c| c.trim().to_string())
            .collect()
    };
    let lines: Vec<&str> = md.lines().collect();
    let mut out = vec![];
    let mut i = 0;
    while i < lines.len() {
        if !(lines[i].starts_with('|') && lines.get(i + 1).is_some_and(|l| l.starts_with("|---"))) {
            i += 1;
            continue;
        }
        let header = cells(lines[i]);
        let numeric: Vec<bool> = lines[i + 1]
            .trim_matches('|')
            .split('|')
            .map(|a| a.ends_with(':'))
            .collect();
        let mut j = i + 2;
        let mut rows = vec![];
        while j < lines.len() && lines[j].starts_with('|') {
            rows.push(cells(lines[j]));
            j += 1;
        }
        // The notes: the paragraph after the blank line under the table.
        let notes: Vec<&str> = lines[j..]
            .iter()
            .skip(1)
            .take_while(|l| l.starts_with("Empty under "))
            .copied()
            .collect();
        for (c, h) in header.iter().enumerate() {
            let column: Vec<&str> = rows
                .iter()
                .filter_map(|r| r.get(c).map(String::as_str))
                .collect();
            if column.contains(&"-") {
                out.push(format!("{}: \"-\" under {h}", header[0]));
            }
            let explained = notes.iter().any(|n| n.contains(&format!("\"{h}\"")));
            if numeric[c] && column.contains(&"") && !explained {
                out.push(format!("{}: empty under {h} without a note", header[0]));
            }
        }
        i = j;
    }
    out
}

#[test]
fn an_absent_value_is_an_empty_cell_with_a_note_saying_why() {
    let dir = temp_dir();
    let input = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/hawkeye-ball-1.csv");
    let runs: [(&str, Vec<&str>); 4] = [
        ("report", vec!["report"]),
        (
            "report",
            vec![
                "report",
                "--input",
                input.to_str().unwrap(),
                "--chips-sampled",
                "2",
            ],
        ),
        ("compare", vec!["compare"]),
        (
            "budget",
            vec!["budget", "--period", "0.04", "--vision-latency", "0.02"],
        ),
    ];
    for (k, (name, args)) in runs.iter().enumerate() {
        let out = dir.path().join(format!("p{k}"));
        let mut args = args.clone();
        args.extend(["--out", out.to_str().unwrap()]);
        ok(&args);
        let md = std::fs::read_to_string(out.join(format!("{name}.md"))).unwrap();
        assert_eq!(unexplained_absences(&md), Vec::<String>::new(), "{args:?}");
        assert_eq!(noisy_numbers(&md), Vec::<String>::new(), "{args:?}");
        // The HTML carries the same notes, each right under its table.
        let html = std::fs::read_to_string(out.join(format!("{name}.html"))).unwrap();
        let doc = parse(&html).unwrap();
        let html_notes: Vec<String> = doc
            .descendants()
            .filter(|n| n.has_tag_name("p") && n.attribute("class") == Some("note"))
            .map(|n| {
                // Under its table, or under the table's note before it.
                let mut prev = n.prev_sibling_element();
                while prev.is_some_and(|p| p.attribute("class") == Some("note")) {
                    prev = prev.and_then(|p| p.prev_sibling_element());
                }
                let prev = prev.map(|p| p.tag_name().name());
                assert_eq!(prev, Some("table"), "{args:?}: a note not under a table");
                n.descendants()
                    .filter(|d| d.is_text())
                    .filter_map(|d| d.text())
                    .collect()
            })
            .collect();
        let md_notes: Vec<String> = md
            .lines()
            .filter(|l| l.starts_with("Empty under "))
            .map(String::from)
            .collect();
        assert_eq!(html_notes, md_notes, "{args:?}");
        if k == 0 {
            // The references' budget verdict is absent, and said why.
            assert!(
                md_notes
                    .iter()
                    .any(|n| n.starts_with("Empty under \"fits\": a reference"))
            );
        }
    }
    // Broken cases: a dash, and an empty numeric cell with no note, are seen;
    // the note makes the second one pass.
    let dash = "| a | b |\n|---|---:|\n| x | - |\n";
    assert_eq!(unexplained_absences(dash).len(), 1);
    let bare = "| a | b |\n|---|---:|\n| x |  |\n| y | 1.0 |\n\nnext\n";
    assert_eq!(unexplained_absences(bare).len(), 1);
    let noted = "| a | b |\n|---|---:|\n| x |  |\n\nEmpty under \"b\": not measured.\n";
    assert_eq!(unexplained_absences(noted), Vec::<String>::new());
}

/// What a saved comparison says of a latency budget that is not there:
/// `Ok` when its page and its plot's key both say no budget is left with
/// the vision latency and the period, an error naming what is wrong (a
/// negative budget shown as a figure, or no reason).
fn says_no_budget_left(md: &str, svg: &str, vision: &str, period: &str) -> Result<(), String> {
    let svg = svg.replace("&gt;", ">");
    if svg.contains("(period - vision) -") {
        return Err("the key shows a negative budget".into());
    }
    let key = format!("no latency budget left (vision latency {vision} >= period {period})");
    if !svg.contains(&key) {
        return Err(format!("the key lacks '{key}'"));
    }
    let text =
        format!("the vision latency ({vision}) is at or above the sampling period ({period})");
    if !md.contains(&text) {
        return Err(format!("the page lacks '{text}'"));
    }
    Ok(())
}

#[test]
fn a_vision_latency_at_the_period_leaves_no_budget_and_the_key_says_so() {
    let dir = temp_dir();
    let out = dir.path().join("c");
    ok(&[
        "compare",
        "--chips",
        C25,
        "--period",
        "0.02",
        "--vision-latency",
        "0.020001",
        "--out",
        out.to_str().unwrap(),
    ]);
    let md = std::fs::read_to_string(out.join("compare.md")).unwrap();
    let svg = std::fs::read_to_string(out.join("compare.svg")).unwrap();
    says_no_budget_left(&md, &svg, "20.001 ms", "20.000 ms").unwrap();
    // Broken cases: the old key's negative budget, and another period.
    let old = svg.replace(
        "no latency budget left (vision latency 20.001 ms &gt;= period 20.000 ms)",
        "latency budget (period - vision) -0.001 ms: off the latency axis",
    );
    assert!(says_no_budget_left(&md, &old, "20.001 ms", "20.000 ms").is_err());
    assert!(says_no_budget_left(&md, &svg, "20.001 ms", "40.000 ms").is_err());
}

/// The absolute paths under `roots` (the checkout, the directory the run
/// was made in) that a page's text names.
fn machine_paths(text: &str, roots: &[&Path]) -> Vec<String> {
    roots
        .iter()
        .map(|r| r.to_string_lossy().into_owned())
        .filter(|r| text.contains(r.as_str()))
        .collect()
}

#[test]
fn pages_made_outside_the_checkout_name_no_absolute_path() {
    let dir = temp_dir();
    // Run from a directory with no chips/: the binary finds the shipped
    // chip files in its checkout.
    let run = |args: &[&str]| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_anticipator"))
            .args(args)
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    };
    run(&[
        "report",
        "--scenario",
        "circle",
        "--chips-sampled",
        "1",
        "--out",
        "r",
    ]);
    run(&[
        "compare",
        "--scenario",
        "circle",
        "--chips-sampled",
        "1",
        "--out",
        "c",
    ]);
    run(&[
        "budget",
        "--period",
        "0.04",
        "--vision-latency",
        "0.02",
        "--out",
        "b",
    ]);
    let checkout = Path::new(env!("CARGO_MANIFEST_DIR"));
    let here = dir.path().canonicalize().unwrap();
    let roots = [checkout, dir.path(), here.as_path()];
    let mut seen = 0;
    for sub in ["r", "c", "b"] {
        for f in std::fs::read_dir(dir.path().join(sub)).unwrap() {
            let f = f.unwrap().path();
            if f.extension().is_some_and(|e| e == "png") {
                continue;
            }
            let text = std::fs::read_to_string(&f).unwrap();
            assert_eq!(machine_paths(&text, &roots), Vec::<String>::new(), "{f:?}");
            seen += 1;
        }
    }
    assert!(seen >= 12, "{seen} files");
    // The chip files are named from the chips directory, in the metadata's
    // files too.
    let md = std::fs::read_to_string(dir.path().join("r/report.md")).unwrap();
    assert!(
        md.contains("- chip file: chips/ti-tms320c25.ron (SHA-256 "),
        "{md}"
    );
    assert!(md.contains("- **command**: anticipator report "), "{md}");
    // Broken case: a page naming the checkout's chip file is seen.
    let bad = format!("chip file {}", checkout.join("chips/x.ron").display());
    assert_eq!(machine_paths(&bad, &roots).len(), 1);
}
