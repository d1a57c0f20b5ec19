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
