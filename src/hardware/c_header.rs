//! The C header of a vectors directory (`vectors.h`): the model's modes and
//! constants that no table holds (the overflow, rounding and division modes
//! and what they make a table's column mean, which before issue 29 were in
//! `manifest.json` only), as `#define`s, then one `static const` array per
//! table. A firmware test needs the header and nothing else.

use std::fmt::Write as _;

use super::vector_table::Table;
use crate::{Error, Result};

/// One `#define NAME VALUE` of the header, with a comment above it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Define {
    /// The macro's name (upper-case C identifier).
    pub name: String,
    /// Its value as C text (a number, or another macro's name).
    pub value: String,
    /// The comment written above it (none when empty).
    pub comment: String,
}

impl Define {
    /// `#define name value` with `comment` above it.
    pub fn value(name: &str, value: impl std::fmt::Display, comment: &str) -> Define {
        Define {
            name: name.to_string(),
            value: value.to_string(),
            comment: comment.to_string(),
        }
    }

    /// A mode: `MODE_<NAME>_<VARIANT>` numbered 0, 1, .. in the order of
    /// `variants` (the chip file's spellings, `RoundHalfUp` written
    /// `ROUND_HALF_UP`), then `MODE_<NAME>` as the one `chosen` names, so a
    /// firmware test can write `#if MODE_OVERFLOW == MODE_OVERFLOW_SATURATE`.
    /// `chosen` not among `variants` is an internal error.
    pub fn mode(name: &str, variants: &[&str], chosen: &str, comment: &str) -> Result<Vec<Define>> {
        let base = format!("MODE_{}", name.to_uppercase());
        if !variants.contains(&chosen) {
            return Err(Error::Unsupported(format!(
                "internal: mode {name} = {chosen:?} is not one of {variants:?}"
            )));
        }
        let mut out: Vec<Define> = variants
            .iter()
            .enumerate()
            .map(|(k, v)| Define::value(&format!("{base}_{}", upper_snake(v)), k, ""))
            .collect();
        out.push(Define::value(
            &base,
            format!("{base}_{}", upper_snake(chosen)),
            &format!("{name}: {chosen} ({comment})"),
        ));
        Ok(out)
    }

    /// A chip file's enum value as serde writes it (`"Saturate"`).
    pub fn spelling<T: serde::Serialize>(v: &T) -> Result<String> {
        match serde_json::to_value(v) {
            Ok(serde_json::Value::String(s)) => Ok(s),
            other => Err(Error::Unsupported(format!(
                "internal: a mode that is not a plain name: {other:?}"
            ))),
        }
    }
}

/// `RoundHalfUp` as `ROUND_HALF_UP`, `CortexM4` as `CORTEX_M4`, `F32` as `F32`.
fn upper_snake(s: &str) -> String {
    let mut out = String::new();
    let chars: Vec<char> = s.chars().collect();
    for (i, &c) in chars.iter().enumerate() {
        if i > 0 && c.is_ascii_uppercase() && chars[i - 1].is_ascii_lowercase() {
            out.push('_');
        }
        if i > 0 && c.is_ascii_digit() && chars[i - 1].is_ascii_lowercase() {
            out.push('_');
        }
        out.push(c.to_ascii_uppercase());
    }
    out
}

/// The text of `vectors.h` for the model `name`: its `defines`, then every
/// table as an array.
pub fn header_text(name: &str, defines: &[Define], tables: &[Table]) -> String {
    let mut s = String::new();
    s.push_str(&format!(
        "/* Golden vectors of {name}, written by anticipator. Each array is its CSV\n   table row-major (columns as in the CSV header). Do not edit: regenerate. */\n"
    ));
    s.push_str(
        "#ifndef ANTICIPATOR_VECTORS_H\n#define ANTICIPATOR_VECTORS_H\n#include <stdint.h>\n\n",
    );
    if !defines.is_empty() {
        s.push_str(
            "/* The modes and constants no table holds (also in manifest.json, config.chip). */\n",
        );
        for d in defines {
            if !d.comment.is_empty() {
                s.push_str(&format!("/* {} */\n", d.comment));
            }
            s.push_str(&format!("#define {} {}\n", d.name, d.value));
        }
        s.push('\n');
    }
    for t in tables {
        let upper = t.name.to_uppercase();
        s.push_str(&format!("/* {}: {} */\n", t.name, t.columns.join(", ")));
        s.push_str(&format!("#define {upper}_ROWS {}\n", t.rows.len()));
        s.push_str(&format!("#define {upper}_COLS {}\n", t.columns.len()));
        s.push_str(&format!(
            "static const {} {}[{}] = {{\n",
            t.c_type.name(),
            t.name,
            (t.rows.len() * t.columns.len()).max(1)
        ));
        for row in &t.rows {
            s.push_str("    ");
            for (c, v) in row.iter().enumerate() {
                if c > 0 {
                    s.push_str(", ");
                }
                let _ = write!(s, "{v}");
            }
            s.push_str(",\n");
        }
        if t.rows.is_empty() {
            s.push_str("    0\n");
        }
        s.push_str("};\n\n");
    }
    s.push_str("#endif\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn modes_are_numbered_in_order_and_the_chosen_one_named() {
        let d = Define::mode("rounding", &["Truncate", "RoundHalfUp"], "RoundHalfUp", "x").unwrap();
        let text: Vec<String> = d
            .iter()
            .map(|d| format!("{} {}", d.name, d.value))
            .collect();
        assert_eq!(
            text,
            [
                "MODE_ROUNDING_TRUNCATE 0",
                "MODE_ROUNDING_ROUND_HALF_UP 1",
                "MODE_ROUNDING MODE_ROUNDING_ROUND_HALF_UP"
            ]
        );
        assert_eq!(upper_snake("CortexM4"), "CORTEX_M4");
        assert_eq!(upper_snake("F64"), "F64");
        // The broken case: a value the list does not have.
        assert!(Define::mode("overflow", &["Saturate", "Wrap"], "Clamp", "x").is_err());
    }
}
