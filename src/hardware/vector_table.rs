//! One named integer table of golden vectors and the C type of its values:
//! what [`crate::hardware::vectors`] writes as a CSV file and
//! [`crate::hardware::c_header`] as a C array (both take it from here, so
//! neither imports the other for it).

use serde::{Deserialize, Serialize};

/// The C type of a table's values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CType {
    /// `int16_t`.
    Int16,
    /// `int32_t`.
    Int32,
}

impl CType {
    /// The C type's name (`int16_t`).
    pub fn name(self) -> &'static str {
        match self {
            CType::Int16 => "int16_t",
            CType::Int32 => "int32_t",
        }
    }

    pub(crate) fn holds(self, v: i64) -> bool {
        match self {
            CType::Int16 => i16::try_from(v).is_ok(),
            CType::Int32 => i32::try_from(v).is_ok(),
        }
    }
}

/// One named integer table.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Table {
    /// Name: a C identifier, also the CSV file's stem.
    pub name: String,
    /// The C type of every value.
    pub c_type: CType,
    /// Column names.
    pub columns: Vec<String>,
    /// Rows, each as wide as `columns`.
    pub rows: Vec<Vec<i64>>,
}

impl Table {
    /// An empty table.
    pub fn new(name: &str, c_type: CType, columns: &[&str]) -> Self {
        Table {
            name: name.to_string(),
            c_type,
            columns: columns.iter().map(|c| c.to_string()).collect(),
            rows: Vec::new(),
        }
    }

    /// Appends a row (must be as wide as the columns).
    pub fn push(&mut self, row: Vec<i64>) {
        debug_assert_eq!(row.len(), self.columns.len());
        self.rows.push(row);
    }

    pub(crate) fn file(&self) -> String {
        format!("{}.csv", self.name)
    }
}
