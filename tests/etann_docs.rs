//! `docs/etann.md` quotes the study figures of `docs/etann-studies.md`,
//! which `docs/etann-studies.sh` generates from the binary: every row of
//! the tables it copies (the ENOB, the effects alone, the interval curve,
//! the Monte Carlo spread, the sensitivity) must be a row of the generated
//! page with the same label and the same numbers. Broken cases: one number
//! changed, and a table's header renamed so that it is no longer found,
//! must each fail.

use std::path::Path;

/// The headers (first cells) of the tables in `docs/etann.md` that are
/// copies of `docs/etann-studies.md`.
const COPIED_TABLES: [&str; 5] = [
    "output (shipped file, 20 instances, seed 1)",
    "effect",
    "rate scale",
    "position loss vs f64, % of range (100 instances)",
    "number",
];

fn doc(name: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("docs")
            .join(name),
    )
    .unwrap()
}

fn cells(line: &str) -> Vec<String> {
    let t = line.trim();
    t.trim_start_matches('|')
        .trim_end_matches('|')
        .split('|')
        .map(|c| c.trim().to_string())
        .collect()
}

/// A row's label for matching: lower case, no backticks, without its
/// parenthesised details unless they are all there is.
fn label(cell: &str) -> String {
    let plain = cell.replace('`', "").to_lowercase();
    let mut out = String::new();
    let mut depth = 0;
    for ch in plain.chars() {
        match ch {
            '(' => depth += 1,
            ')' => depth -= 1,
            _ if depth == 0 => out.push(ch),
            _ => {}
        }
    }
    let out = out.split_whitespace().collect::<Vec<_>>().join(" ");
    if out.is_empty() {
        plain.trim().to_string()
    } else {
        out
    }
}

/// The numbers of a row's cells after the first, in order.
fn numbers(row: &[String]) -> Vec<String> {
    let mut out = Vec::new();
    for cell in &row[1..] {
        let mut cur = String::new();
        for ch in cell.chars().chain(std::iter::once(' ')) {
            if ch.is_ascii_digit()
                || ch == '.'
                || (ch == '-' && cur.is_empty())
                || ch == 'e' && !cur.is_empty()
            {
                cur.push(ch);
            } else {
                if cur.chars().any(|c| c.is_ascii_digit()) {
                    out.push(cur.clone());
                }
                cur.clear();
            }
        }
    }
    out
}

/// Every table row of `text` (header and separator lines excluded).
fn rows(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .filter(|l| l.trim_start().starts_with('|') && !l.contains("---"))
        .map(cells)
        .collect()
}

/// Checks the copied tables of `page` against `generated`.
fn check(page: &str, generated: &str) -> Result<usize, String> {
    let source = rows(generated);
    let mut checked = 0;
    let lines: Vec<&str> = page.lines().collect();
    for header in COPIED_TABLES {
        let start = lines
            .iter()
            .position(|l| l.trim_start().starts_with('|') && cells(l)[0] == header)
            .ok_or_else(|| format!("table `{header}` not found in docs/etann.md"))?;
        let body = lines[start + 1..]
            .iter()
            .take_while(|l| l.trim_start().starts_with('|'))
            .filter(|l| !l.contains("---"));
        for line in body {
            let row = cells(line);
            let (key, values) = (label(&row[0]), numbers(&row));
            let found = source.iter().any(|s| {
                let theirs = numbers(s);
                label(&s[0]) == key
                    && theirs.len() >= values.len()
                    && theirs[..values.len()] == values[..]
            });
            if !found {
                return Err(format!(
                    "docs/etann.md, table `{header}`: row `{}` {values:?} is no row of docs/etann-studies.md",
                    row[0]
                ));
            }
            checked += 1;
        }
    }
    Ok(checked)
}

#[test]
fn etann_md_quotes_the_generated_study_figures() {
    let page = doc("etann.md");
    let generated = doc("etann-studies.md");
    let checked = check(&page, &generated).unwrap();
    // 2 ENOB rows, 10 effects, 5 rate scales, 3 Monte Carlo rows and 13
    // sensitivity rows: a table that loses rows is caught too.
    assert_eq!(checked, 33, "rows checked");
    // Broken cases: one number of the interval table changed, and the
    // effects table's header renamed.
    let row = page
        .lines()
        .skip_while(|l| !l.starts_with("| rate scale |"))
        .find(|l| l.starts_with("| 1 |"))
        .expect("the interval table's scale-1 row")
        .to_string();
    let cells_of_row = cells(&row);
    let changed = row.replacen(&cells_of_row[3], "9.999", 1);
    let broken = page.replacen(&row, &changed, 1);
    assert!(check(&broken, &generated).is_err());
    let renamed = page.replacen("| effect | neuron ENOB |", "| effects | neuron ENOB |", 1);
    assert!(
        check(&renamed, &generated)
            .unwrap_err()
            .contains("not found")
    );
}

/// The text of `docs/etann-studies.md` section `k` (from `## k.` to the
/// next numbered section).
fn section(k: u32) -> String {
    let text = doc("etann-studies.md");
    let start = text
        .find(&format!("\n## {k}. "))
        .unwrap_or_else(|| panic!("no section {k}"));
    let rest = &text[start + 1..];
    let end = rest
        .find(&format!("\n## {}. ", k + 1))
        .unwrap_or(rest.len());
    rest[..end].to_string()
}

/// The cells after the label of the first row labelled `label` in `text`.
fn row_of(text: &str, label: &str) -> Vec<String> {
    text.lines()
        .filter(|l| l.trim_start().starts_with('|'))
        .map(cells)
        .find(|c| c[0] == label)
        .unwrap_or_else(|| panic!("no row {label:?}"))[1..]
        .to_vec()
}

/// The word after `after` in `text`, trimmed of a closing stop.
fn word_after(text: &str, after: &str) -> String {
    let at = text.find(after).unwrap_or_else(|| panic!("no {after:?}")) + after.len();
    text[at..]
        .split_whitespace()
        .next()
        .unwrap()
        .trim_end_matches(['.', ','])
        .to_string()
}

/// `report --format json` of the shipped ETANN file, one instance: its row.
fn etann_report(seed: u64, extra: &[&str]) -> serde_json::Value {
    let seed = seed.to_string();
    let mut args = vec![
        "report",
        "--no-cubic",
        "--chips",
        "chips/intel-80170nx.ron",
        "--chips-sampled",
        "1",
        "--seed",
        &seed,
        "--format",
        "json",
    ];
    args.extend(extra);
    let o = crate::common::run_cli(&args);
    assert!(o.status.success(), "{}", crate::common::stderr(&o));
    let r: serde_json::Value = serde_json::from_str(&crate::common::stdout(&o)).unwrap();
    crate::model_docs::row(&r, "Intel 80170NX ETANN").clone()
}

/// The prose of docs/etann.md that quotes program output (issue 29): each
/// figure against `docs/etann-studies.md` where it is there, else against a
/// `report` run of the shipped file, or computed from the chip file's
/// numbers by the formula the page gives. Broken cases: a digit changed.
#[test]
fn etann_md_prose_quotes_the_generated_figures_and_the_binary() {
    use crate::common::{check_page, chip_text, commas, quote};
    let enob = section(1);
    let neuron = row_of(&enob, "one neuron");
    let network = row_of(&enob, "network (9 modules)");
    let slash = |cell: &str, k: usize| cell.split(" / ").nth(k).unwrap().to_string();
    let read_doubled = row_of(&enob, "read_noise_sigma_swing")[1].clone();
    let shipped = row_of(&enob, "(shipped file)")[0].clone();
    let read_alone = row_of(&enob, "read noise")[0].clone();
    let drift = section(3);
    let (fresh, ten) = (row_of(&drift, "0"), row_of(&drift, "10"));
    let pct2 = |cell: &str| format!("{:.2}", cell.parse::<f64>().unwrap());
    let budget = section(4);
    let retrain = section(5);
    let (before, after) = (row_of(&retrain, "before"), row_of(&retrain, "after"));
    // The chip file's numbers and the formulas the page states.
    let chip = chip_text("intel-80170nx.ron");
    let number = |field: &str| -> f64 { word_after(&chip, &format!("{field}: ")).parse().unwrap() };
    let r = number("read_noise_sigma_swing");
    let formula = (1.0 / (12f64.sqrt() * r)).log2();
    let headroom = 5.0
        * number("programming_error_sigma_fs").hypot(number("programming_error_column_sigma_fs"))
        * number("weight_max");
    let k_b = 8.617_333_262e-5; // eV/K
    let kelvin = |c: f64| c + 273.15;
    let arrhenius = (number("activation_energy_ev") / k_b
        * (1.0 / kelvin(number("reference_temperature_c")) - 1.0 / kelvin(85.0)))
    .exp();
    // Report runs of the shipped file: the build notes and seeds 1-5.
    let seeds: Vec<String> = (1..=5)
        .map(|s| {
            let im = etann_report(s, &[]);
            format!(
                "{:.3}",
                im["accuracy_loss"]["position"]["rms_pct"].as_f64().unwrap()
            )
        })
        .collect();
    let im = etann_report(1, &[]);
    let notes: Vec<String> = im["notes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap().to_string())
        .collect();
    let note = |has: &str| {
        notes
            .iter()
            .find(|n| n.contains(has))
            .unwrap_or_else(|| panic!("{has}"))
            .clone()
    };
    let scale = note("layer-1 input scale");
    let volts: f64 = word_after(&scale, "reach the chip as +-").parse().unwrap();
    let trained: f64 = word_after(&scale, "spans +-").parse().unwrap();
    let levels = word_after(&scale, "weight uses ");
    let of_levels = word_after(&scale, &format!("uses {levels} of "));
    let placing = note("neuron columns per chip");
    let networks: u64 = word_after(&placing, "chip(s), ").parse().unwrap();
    let columns: u64 = word_after(&placing, "network(s) of ").parse().unwrap();
    let programming = note("signal synapses takes");
    let synapses: u64 = word_after(&programming, "programming ").parse().unwrap();
    let seconds: f64 = word_after(&programming, "synapses takes ").parse().unwrap();
    let (_, net) = anticipator::net::default_model().unwrap();
    let l1 = &net.layers()[0];
    let w1 = (0..l1.outputs())
        .flat_map(|i| (0..l1.inputs()).map(move |j| l1.weight(i, j).abs()))
        .fold(0.0, f64::max);
    let quotes = vec![
        quote(
            "prints the table above: neuron ",
            &[format!(
                "{} ({}-{}), network {} ({}-{});",
                neuron[0], neuron[1], neuron[2], network[0], network[1], network[2]
            )],
        ),
        quote(
            "the same file gives ",
            &[format!("{} instead of 6.0", neuron[0])],
        ),
        quote(
            "fails with the read noise doubled (",
            &[format!("{});", slash(&read_doubled, 0))],
        ),
        quote(
            "for a mean neuron ENOB of 6.0: **",
            &[format!("{r}** of the swing")],
        ),
        quote(
            &format!("(The read-noise line is `log2(1/(sqrt(12) {r}))` = "),
            &[format!(
                "{formula:.2} from the formula; the measured {read_alone} is"
            )],
        ),
        quote(
            "the mean over seeds 1-20 is ",
            &[format!("{} % (section 1", slash(&shipped, 2))],
        ),
        quote(
            "report seeds 1-5 the planar position RMS loss is ",
            &[format!("{} %;", seeds.join(", "))],
        ),
        quote(
            "At the file's rate the 3 % budget gives ",
            &[format!(
                "{} years (the fresh worst of the 4 instances is {} %; at 10 years it is {} %)",
                word_after(&drift, "Reprogram every "),
                pct2(&fresh[2]),
                pct2(&ten[2])
            )],
        ),
        quote(
            "their training RMS goes from ",
            &[format!(
                "{} to {} and the path loss from {} to {} % (mean of 8)",
                before[0], after[0], before[3], after[3]
            )],
        ),
        quote(
            "programming error (alone ",
            &[format!(
                "{} of the {} network RMS error",
                row_of(&budget, "programming error")[0],
                row_of(&budget, "all")[0]
            )],
        ),
        quote(
            "the f64 network's own error is ",
            &[format!(
                "{}.",
                word_after(&retrain, "RMS training error is ")
            )],
        ),
        quote(
            "the default model `|w1|max` is ",
            &[format!(
                "{w1:.2}: `V = {volts:.3}`, the largest layer-1 weight uses {levels} of {of_levels} levels"
            )],
        ),
        quote(
            "was trained on reaches the chip as +-",
            &[format!("{trained:.2}.")],
        ),
        quote(
            "columns and layer 3 takes a column of its own: **",
            &[format!(
                "{columns} columns per network, {networks} networks per chip** ({} of 64 neurons",
                columns * networks
            )],
        ),
        quote(
            "of microseconds\") takes ",
            &[format!(
                "{seconds:.1} s for the {} signal synapses",
                commas(synapses)
            )],
        ),
        quote(
            "(`PROGRAM_HEADROOM_SIGMAS = 5`; ",
            &[format!("{headroom:.4} for the shipped file)")],
        ),
        quote(
            "At 85 C the 0.6 eV shipped gives an Arrhenius factor of ",
            &[format!("{arrhenius:.0} (tested")],
        ),
    ];
    assert_eq!(number("activation_energy_ev"), 0.6);
    check_page(
        "etann.md",
        &quotes,
        &[
            ("neuron\n5.96 (5.31-6.28)", "neuron\n5.96 (5.32-6.28)"),
            ("doubled (5.46)", "doubled (5.47)"),
            ("= 6.72 from", "= 6.73 from"),
            ("0.063, 0.059, 0.058", "0.063, 0.059, 0.057"),
            ("gives 4.256 years", "gives 4.257 years"),
            ("from 0.03328 to", "from 0.03329 to"),
            ("alone 0.02884 of", "alone 0.02885 of"),
            ("uses 126 of 127", "uses 125 of 127"),
            ("**21 columns", "**22 columns"),
            ("1.3 s for the 4,320", "1.3 s for the 4,321"),
            ("0.0106 for", "0.0107 for"),
        ],
    );
}

/// The 20-instance drift figures of docs/etann.md, from `analog drift` at
/// its defaults (about 3 s of two cores); broken cases: a digit changed.
#[test]
fn etann_md_quotes_the_default_drift_run() {
    use crate::common::{check_page, quote, run_cli, stderr, stdout};
    let o = run_cli(&["analog", "drift", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let points = r["points"].as_array().unwrap();
    let worst_at = |age: f64| {
        points
            .iter()
            .find(|p| p["age_years"].as_f64() == Some(age))
            .unwrap_or_else(|| panic!("no age {age}"))["position_rms_pct"]["worst"]
            .as_f64()
            .unwrap()
    };
    assert_eq!(r["budget_pct"].as_f64(), Some(3.0));
    let quotes = vec![quote(
        "the command's default of ",
        &[format!(
            "{} instances (`anticipator analog drift`) gives {:.3} years at 3 % (fresh worst {:.2} %, {:.2} % at 10 years)",
            r["chips_sampled"],
            r["reprogramming_interval_years"].as_f64().unwrap(),
            worst_at(0.0),
            worst_at(10.0)
        )],
    )];
    check_page(
        "etann.md",
        &quotes,
        &[
            ("gives 1.866\nyears", "gives 1.867\nyears"),
            ("6.58 % at 10", "6.59 % at 10"),
        ],
    );
}

/// The refusal docs/etann.md shows, from a run: a layer-2 weight of 2.1
/// past the analog grid, the file without its clipping.
#[test]
fn etann_md_shows_the_refusal_the_binary_gives() {
    use crate::common::{chip_text, run_cli, stderr, temp_dir};
    let dir = temp_dir();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/net/default_model.json");
    let mut model: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    model["layers"][1]["weights"][0][3] = serde_json::json!(2.1);
    let m = dir.path().join("m.json");
    std::fs::write(&m, model.to_string()).unwrap();
    let chip = chip_text("intel-80170nx.ron");
    let strict = chip.replacen("saturate_weights: true", "saturate_weights: false", 1);
    assert_ne!(strict, chip);
    let c = dir.path().join("etann.ron");
    std::fs::write(&c, strict).unwrap();
    let o = run_cli(&[
        "report",
        "--no-cubic",
        "--chips",
        c.to_str().unwrap(),
        "--model",
        m.to_str().unwrap(),
    ]);
    let e = stderr(&o);
    assert!(!o.status.success(), "{e}");
    let message = &e[e.find("network: layers[1]").expect(&e)..];
    let message = message.lines().next().unwrap();
    let page = doc("etann.md");
    let block = |m: &str| format!("```text\n{m}\n```");
    assert!(
        page.contains(&block(message)),
        "docs/etann.md lacks\n{message}"
    );
    // Broken: the message with its bound changed is not on the page.
    assert!(!page.contains(&block(&message.replacen("at most 2", "at most 3", 1))));
}
