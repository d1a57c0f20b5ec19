//! Golden vectors for firmware regression tests, for any integer model (the
//! fixed-point DSP, the digital neural unit): a set of named integer tables
//! (quantised weights, activation tables, inputs, per-layer intermediates,
//! outputs, cycle counts), written as one CSV file per table, one C header
//! with an `int16_t`/`int32_t` array per table, and a `manifest.json` that
//! records the model's kind and its configuration (chip file, network,
//! inputs), so that [`verify_with`] can rebuild the model, recompute every
//! table and compare, failing at the first mismatch with the file, row,
//! column and both values.
//!
//! This module knows no kind of part: a kind's model implements
//! [`VectorModel`], and [`crate::hardware::golden`] writes the manifest's
//! configuration and rebuilds the model through the registry.

use std::borrow::Cow;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

pub use super::c_header::Define;
use super::c_header::header_text;
pub use super::vector_table::{CType, Table};
use crate::net::Network;
use crate::predict::{ObjectKind, RhoTable};
use crate::{Error, Result};

/// What golden vectors are computed over besides the part: the network,
/// the samples (one row per sampling instant, one value per DOF, 3 or 6),
/// the sampling period and the normalisation.
#[derive(Clone, Debug)]
pub struct VectorPath {
    /// The network.
    pub network: Network,
    /// Samples, one row per sampling instant.
    pub samples: Vec<Vec<f64>>,
    /// Sampling period, seconds.
    pub period: f64,
    /// Normalisation factors.
    pub rho: RhoTable,
}

impl VectorPath {
    /// Planar or spatial, from the width of the samples.
    pub fn object_kind(&self) -> Result<ObjectKind> {
        match self.samples.first().map(Vec::len) {
            Some(3) => Ok(ObjectKind::Planar),
            Some(6) => Ok(ObjectKind::Spatial),
            n => Err(Error::invalid(
                "vectors",
                "samples",
                format!("{n:?} values per sample: 3 (planar) or 6 (spatial) are needed"),
            )),
        }
    }
}

/// A model whose computation can be written as golden vectors and recomputed.
pub trait VectorModel {
    /// A display name for summaries.
    fn name(&self) -> String;
    /// Computes every table, inputs first.
    fn tables(&self) -> Result<Vec<Table>>;
    /// Text files written beside the tables for reading, not verified
    /// (`program_0.asm`): `(file name, contents)`.
    fn listings(&self) -> Result<Vec<(String, String)>> {
        Ok(Vec::new())
    }
    /// Files written beside the tables and verified (`program.img`):
    /// `(file name, contents)`.
    fn images(&self) -> Result<Vec<(String, String)>> {
        Ok(Vec::new())
    }
    /// Compares a verified file as read (`file`) with its recomputed text
    /// (`expected`); `path` names it in errors. By default the first line
    /// that differs is named.
    fn compare_image(&self, path: &str, file: &str, expected: &str) -> Result<()> {
        first_line_difference(path, file, expected)
    }
    /// The modes and constants the tables do not hold (the DSP's overflow,
    /// rounding and division), written as `#define`s into `vectors.h`
    /// ([`crate::hardware::c_header`]) and checked with it by `verify`.
    fn defines(&self) -> Result<Vec<Define>> {
        Ok(Vec::new())
    }
    /// The manifest's `io` block, if the model has one.
    fn io(&self) -> Result<Option<serde_json::Value>> {
        Ok(None)
    }
    /// Binary files written beside the tables and verified byte for byte
    /// (the MCU's `model.tflite`): `(file name, bytes)`.
    fn binaries(&self) -> Result<Vec<(String, Vec<u8>)>> {
        Ok(Vec::new())
    }
    /// The manifest's `tflite` block, if the model exports a TFLite model
    /// (the MCU's: docs/mcu.md, "Golden vectors").
    fn tflite(&self) -> Result<Option<serde_json::Value>> {
        Ok(None)
    }
}

/// `Ok` when `file` and `expected` are the same text, else an error on
/// `path` naming the first line that differs and both lines.
pub fn first_line_difference(path: &str, file: &str, expected: &str) -> Result<()> {
    if file == expected {
        return Ok(());
    }
    let line = file
        .lines()
        .zip(expected.lines())
        .position(|(a, b)| a != b)
        .unwrap_or(file.lines().count().min(expected.lines().count()));
    let got = file.lines().nth(line).unwrap_or("<end of file>");
    let want = expected.lines().nth(line).unwrap_or("<end of file>");
    Err(Error::invalid(
        path,
        format!("line {}", line + 1),
        format!("the file has {got:?}, recomputed {want:?}"),
    ))
}

/// The manifest of a vectors directory.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// Always `anticipator-vectors`.
    pub format: String,
    /// Always 1.
    pub version: u32,
    /// The model's kind.
    pub kind: String,
    /// The model's name.
    pub name: String,
    /// The C header's file name.
    pub header: String,
    /// The tables in order: name, file, type, columns, rows.
    pub tables: Vec<TableEntry>,
    /// The model's configuration.
    pub config: serde_json::Value,
    /// How a host runs the model's loadable image, if it writes one (the
    /// DSP's `io` block: docs/dsp.md, "The loader protocol").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub io: Option<serde_json::Value>,
    /// The exported TFLite model, if the model writes one: its file, its
    /// SHA-256, its input and output quantisation, and the tables of its
    /// invocations' int8 tensors.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tflite: Option<serde_json::Value>,
}

/// One table as the manifest lists it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TableEntry {
    /// Table name.
    pub name: String,
    /// CSV file.
    pub file: String,
    /// C type.
    pub c_type: CType,
    /// Column names.
    pub columns: Vec<String>,
    /// Number of rows.
    pub rows: usize,
}

/// What was written.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct VectorsSummary {
    /// The directory.
    pub dir: PathBuf,
    /// Tables written.
    pub tables: usize,
    /// Values over all tables.
    pub values: usize,
    /// Files written (CSV, header, manifest).
    pub files: Vec<PathBuf>,
}

/// What was checked.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct VerifySummary {
    /// The model's name.
    pub name: String,
    /// Tables checked.
    pub tables: usize,
    /// Values checked.
    pub values: usize,
}

const FORMAT: &str = "anticipator-vectors";
const HEADER: &str = "vectors.h";
const MANIFEST: &str = "manifest.json";

/// Writes the tables of `model` into `dir` (created if needed), with a
/// manifest recording `kind` and `config` (everything needed to rebuild the
/// model), then the model's listings: the files of [`render`], in its order.
pub fn write(
    model: &dyn VectorModel,
    kind: &str,
    config: serde_json::Value,
    dir: &Path,
) -> Result<VectorsSummary> {
    let rendered = render(model, kind, config)?;
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    // Each file is replaced whole (crate::io::output), the manifest last:
    // a directory with this run's manifest has all of this run's files.
    let mut files = Vec::new();
    let mut manifest = None;
    for (name, text) in rendered.files {
        let path = dir.join(&name);
        if name == MANIFEST {
            manifest = Some((path.clone(), text));
        } else {
            crate::io::output::write_file(&path, text)?;
        }
        files.push(path);
    }
    for (name, bytes) in rendered.binaries {
        let path = dir.join(name);
        crate::io::output::write_file(&path, bytes)?;
        files.push(path);
    }
    if let Some((path, text)) = manifest {
        crate::io::output::write_file(&path, text)?;
    }
    Ok(VectorsSummary {
        dir: dir.to_path_buf(),
        tables: rendered.tables,
        values: rendered.values,
        files,
    })
}

/// The files of a vectors directory, computed but not written.
#[derive(Clone, Debug)]
pub struct Rendered {
    /// `(file name, contents)` in the order [`write`] writes them: the
    /// tables' CSV files, the C header, `manifest.json`, the listings and
    /// the images.
    pub files: Vec<(String, String)>,
    /// Binary files, written after them (the MCU's `model.tflite`).
    pub binaries: Vec<(String, Vec<u8>)>,
    /// Tables.
    pub tables: usize,
    /// Values over all tables.
    pub values: usize,
}

impl Rendered {
    /// The files held in memory, `label` standing for the directory.
    pub fn in_memory(&self, label: &str) -> InMemory {
        InMemory {
            label: label.to_string(),
            files: self.files.iter().cloned().collect(),
        }
    }
}

/// The files [`write`] writes for `model`, computed in memory: every table
/// checked against its C type first.
pub fn render(model: &dyn VectorModel, kind: &str, config: serde_json::Value) -> Result<Rendered> {
    let tables = model.tables()?;
    let mut files = Vec::new();
    let mut values = 0;
    for t in &tables {
        for (r, row) in t.rows.iter().enumerate() {
            if let Some((c, v)) = row.iter().enumerate().find(|(_, v)| !t.c_type.holds(**v)) {
                return Err(Error::Unsupported(format!(
                    "vectors table {} row {} column {}: {v} does not fit {}",
                    t.name,
                    r + 1,
                    t.columns[c],
                    t.c_type.name()
                )));
            }
        }
        files.push((t.file(), csv_text(t)));
        values += t.rows.len() * t.columns.len();
    }
    files.push((
        HEADER.to_string(),
        header_text(&model.name(), &model.defines()?, &tables),
    ));
    let manifest = Manifest {
        format: FORMAT.into(),
        version: 1,
        kind: kind.into(),
        name: model.name(),
        header: HEADER.into(),
        tables: tables
            .iter()
            .map(|t| TableEntry {
                name: t.name.clone(),
                file: t.file(),
                c_type: t.c_type,
                columns: t.columns.clone(),
                rows: t.rows.len(),
            })
            .collect(),
        config,
        io: model.io()?,
        tflite: model.tflite()?,
    };
    let text = serde_json::to_string_pretty(&manifest)
        .map_err(|e| Error::Unsupported(format!("{MANIFEST}: {e}")))?;
    files.push((MANIFEST.to_string(), text + "\n"));
    files.extend(model.listings()?);
    files.extend(model.images()?);
    Ok(Rendered {
        files,
        binaries: model.binaries()?,
        tables: tables.len(),
        values,
    })
}

fn csv_text(t: &Table) -> String {
    let mut s = t.columns.join(",");
    s.push('\n');
    for row in &t.rows {
        for (c, v) in row.iter().enumerate() {
            if c > 0 {
                s.push(',');
            }
            let _ = write!(s, "{v}");
        }
        s.push('\n');
    }
    s
}

/// Where [`verify_in`] reads the files a manifest names: a vectors
/// directory on disk ([`Directory`]) or the files held in memory
/// ([`InMemory`], what the fuzz target uses so that no input touches the
/// file system).
pub trait VectorFiles {
    /// The manifest's name in errors (`v/manifest.json`).
    fn manifest_name(&self) -> String;
    /// The display name of the file `name` in errors (`v/weights_l1.csv`).
    fn display(&self, name: &str) -> String;
    /// The text of `name`, a path found in the manifest at `field`, of at
    /// most `cap` bytes (`what` names the kind of file); refused, naming the
    /// manifest and the entry, when it is not a plain name inside the
    /// vectors (see [`confined`]).
    fn read(&self, field: &str, name: &str, cap: u64, what: &str) -> Result<Cow<'_, str>>;
    /// The bytes of the binary file `name` (as [`VectorFiles::read`], without
    /// the UTF-8 check where the files allow it).
    fn read_bytes(&self, field: &str, name: &str, cap: u64, what: &str) -> Result<Vec<u8>> {
        self.read(field, name, cap, what)
            .map(|t| t.into_owned().into_bytes())
    }
}

/// A vectors directory on disk: paths confined to it, reads capped.
#[derive(Clone, Copy, Debug)]
pub struct Directory<'a>(pub &'a Path);

impl VectorFiles for Directory<'_> {
    fn manifest_name(&self) -> String {
        self.0.join(MANIFEST).display().to_string()
    }
    fn display(&self, name: &str) -> String {
        self.0.join(name).display().to_string()
    }
    fn read(&self, field: &str, name: &str, cap: u64, what: &str) -> Result<Cow<'_, str>> {
        let path = confined(self.0, field, name)?;
        if !path.exists() {
            // The same error as a directory held in memory gives.
            return Err(not_found(self.display(name)));
        }
        crate::io::read_capped(&path, cap, what).map(Cow::Owned)
    }
    fn read_bytes(&self, field: &str, name: &str, cap: u64, what: &str) -> Result<Vec<u8>> {
        let path = confined(self.0, field, name)?;
        if !path.exists() {
            return Err(not_found(self.display(name)));
        }
        crate::io::read_capped_bytes(&path, cap, what)
    }
}

/// The files of a vectors directory held in memory, by file name, with
/// `label` standing for the directory in errors. The same rules as on disk:
/// a name that is not a plain relative path is refused, a missing file is
/// an error, a text past the cap is refused.
#[derive(Clone, Debug, Default)]
pub struct InMemory {
    /// Stands for the directory in errors.
    pub label: String,
    /// File name -> contents.
    pub files: std::collections::BTreeMap<String, String>,
}

impl InMemory {
    /// Every regular file of `dir` read into memory (capped as on disk).
    pub fn load(dir: &Path) -> Result<Self> {
        let mut files = std::collections::BTreeMap::new();
        for entry in std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))? {
            let entry = entry.map_err(|e| Error::io(dir, e))?;
            let path = entry.path();
            if path.is_file() {
                let name = entry.file_name().to_string_lossy().into_owned();
                let text =
                    crate::io::read_capped(&path, crate::io::MAX_TABLE_FILE, "vectors file")?;
                files.insert(name, text);
            }
        }
        Ok(InMemory {
            label: dir.display().to_string(),
            files,
        })
    }
}

impl VectorFiles for InMemory {
    fn manifest_name(&self) -> String {
        self.display(MANIFEST)
    }
    fn display(&self, name: &str) -> String {
        format!("{}/{name}", self.label)
    }
    fn read(&self, field: &str, name: &str, cap: u64, what: &str) -> Result<Cow<'_, str>> {
        plain_name(&self.manifest_name(), field, name)?;
        let text = self
            .files
            .get(name)
            .ok_or_else(|| not_found(self.display(name)))?;
        if text.len() as u64 > cap {
            return Err(Error::invalid(
                self.display(name),
                "size",
                format!(
                    "{} bytes: larger than the {cap}-byte cap of a {what}",
                    text.len()
                ),
            ));
        }
        Ok(Cow::Borrowed(text))
    }
}

/// A file the manifest names is missing (`path` as displayed).
fn not_found(path: String) -> Error {
    Error::invalid(path, "file", "not found: the manifest names it".to_string())
}

/// Parses a table's CSV text (`src` names it), checked against its
/// manifest entry.
fn parse_table(src: &str, text: &str, e: &TableEntry) -> Result<Table> {
    let mut lines = text.lines();
    let header_line = lines.next().unwrap_or("");
    if !header_line
        .split(',')
        .eq(e.columns.iter().map(String::as_str))
    {
        let header: Vec<&str> = header_line.split(',').collect();
        return Err(Error::invalid(
            src,
            "row 0 (header)",
            format!("columns {header:?}, the manifest says {:?}", e.columns),
        ));
    }
    let width = e.columns.len();
    let mut rows = Vec::with_capacity(e.rows.min(1 << 16));
    for (r, line) in lines.enumerate() {
        let mut row = Vec::with_capacity(width);
        for (c, cell) in line.split(',').enumerate() {
            let v: i64 = cell.trim().parse().map_err(|_| {
                Error::invalid(
                    src,
                    format!(
                        "row {}, column {}",
                        r + 1,
                        e.columns.get(c).map_or("?", |s| s)
                    ),
                    format!("{cell:?} is not an integer"),
                )
            })?;
            row.push(v);
        }
        if row.len() != width {
            return Err(Error::invalid(
                src,
                format!("row {}", r + 1),
                format!("{} values, {} columns", row.len(), width),
            ));
        }
        rows.push(row);
    }
    if rows.len() != e.rows {
        return Err(Error::invalid(
            src,
            "rows",
            format!("{} rows, the manifest says {}", rows.len(), e.rows),
        ));
    }
    Ok(Table {
        name: e.name.clone(),
        c_type: e.c_type,
        columns: e.columns.clone(),
        rows,
    })
}

/// Refuses `name` (found in `manifest` at `field`) unless it is a
/// non-empty relative path of plain components (no absolute path, no `..`).
fn plain_name(manifest: &str, field: &str, name: &str) -> Result<()> {
    let refuse = |why: &str| Err(Error::invalid(manifest, field, format!("{name:?}: {why}")));
    if name.is_empty() {
        return refuse("empty path");
    }
    if !Path::new(name)
        .components()
        .all(|c| matches!(c, std::path::Component::Normal(_)))
    {
        return refuse("a path inside the vectors directory is needed (no absolute path, no ..)");
    }
    Ok(())
}

/// `name`, a path found in the manifest of `dir` at `field`, resolved
/// inside `dir` only: refused if absolute, if it has a `..` (or any
/// component but a plain name), or if it resolves (through a symlink)
/// outside the directory; the error names the manifest and the entry.
pub fn confined(dir: &Path, field: &str, name: &str) -> Result<PathBuf> {
    let manifest = dir.join(MANIFEST).display().to_string();
    plain_name(&manifest, field, name)?;
    let path = dir.join(name);
    if let (Ok(root), Ok(real)) = (dir.canonicalize(), path.canonicalize())
        && !real.starts_with(&root)
    {
        return Err(Error::invalid(
            &manifest,
            field,
            format!("{name:?}: resolves (through a symlink) outside the vectors directory"),
        ));
    }
    Ok(path)
}

/// Parses a manifest's text; `path` names it in errors.
pub fn parse_manifest(text: &str, path: &str) -> Result<Manifest> {
    let m: Manifest = serde_json::from_str(text).map_err(|e| Error::Parse {
        path: PathBuf::from(path),
        location: format!("{}:{}", e.line(), e.column()),
        message: e.to_string(),
    })?;
    if m.format != FORMAT || m.version != 1 {
        return Err(Error::invalid(
            path,
            "format",
            format!(
                "{:?} version {}, expected {FORMAT:?} version 1",
                m.format, m.version
            ),
        ));
    }
    Ok(m)
}

/// Reads a vectors directory's manifest.
pub fn read_manifest(dir: &Path) -> Result<Manifest> {
    let path = dir.join(MANIFEST);
    let text = crate::io::read_capped(&path, crate::io::MAX_TEXT_FILE, "vectors manifest")?;
    parse_manifest(&text, &path.display().to_string())
}

/// Recomputes every table of the vectors in `dir` with the model `rebuild`
/// makes of the manifest, and compares them with the files; fails at the
/// first mismatch, naming file, row, column and both values (rows count
/// from 1 after the CSV header).
pub fn verify_with(
    dir: &Path,
    rebuild: impl Fn(&Manifest) -> Result<Box<dyn VectorModel>>,
) -> Result<VerifySummary> {
    let manifest = read_manifest(dir)?;
    // Every path is confined before anything but the manifest is read.
    confined(dir, "header", &manifest.header)?;
    for (k, e) in manifest.tables.iter().enumerate() {
        confined(dir, &format!("tables[{k}].file"), &e.file)?;
    }
    verify_in(&Directory(dir), manifest, rebuild)
}

/// [`verify_with`] on a manifest given as bytes (at most
/// [`crate::io::MAX_TEXT_FILE`], UTF-8) and the files of `files`.
pub fn verify_bytes(
    files: &dyn VectorFiles,
    manifest: &[u8],
    rebuild: impl Fn(&Manifest) -> Result<Box<dyn VectorModel>>,
) -> Result<VerifySummary> {
    let name = files.manifest_name();
    if manifest.len() as u64 > crate::io::MAX_TEXT_FILE {
        return Err(Error::invalid(
            &name,
            "size",
            format!(
                "{} bytes: larger than the {}-byte cap of a vectors manifest",
                manifest.len(),
                crate::io::MAX_TEXT_FILE
            ),
        ));
    }
    let text = std::str::from_utf8(manifest).map_err(|e| {
        Error::invalid(
            &name,
            "encoding",
            format!("not UTF-8 text (byte {})", e.valid_up_to()),
        )
    })?;
    let manifest = parse_manifest(text, &name)?;
    verify_in(files, manifest, rebuild)
}

/// Checks the parsed `manifest` against the tables the model `rebuild`
/// makes of it recomputes, reading the files it names from `files`.
pub fn verify_in(
    files: &dyn VectorFiles,
    manifest: Manifest,
    rebuild: impl Fn(&Manifest) -> Result<Box<dyn VectorModel>>,
) -> Result<VerifySummary> {
    let manifest_name = files.manifest_name();
    plain_name(&manifest_name, "header", &manifest.header)?;
    for (k, e) in manifest.tables.iter().enumerate() {
        plain_name(&manifest_name, &format!("tables[{k}].file"), &e.file)?;
    }
    // The files first, each against its manifest entry (its columns, its
    // rows, integers only): what the manifest and the files say alone is
    // checked before the model is rebuilt and every table recomputed.
    let mut parsed = Vec::with_capacity(manifest.tables.len().min(1 << 10));
    for e in &manifest.tables {
        let text = files.read(
            &format!("tables[{}].file", e.name),
            &e.file,
            crate::io::MAX_TABLE_FILE,
            "vectors table",
        )?;
        parsed.push(parse_table(&files.display(&e.file), &text, e)?);
    }
    let model = rebuild(&manifest).map_err(|e| match e {
        // Name the manifest the configuration came from.
        Error::Invalid {
            source_name,
            field,
            message,
        } if source_name == "vectors manifest" => Error::invalid(&manifest_name, field, message),
        e => e,
    })?;
    let fresh = model.tables()?;
    if fresh.len() != manifest.tables.len() {
        return Err(Error::invalid(
            &manifest_name,
            "tables",
            format!(
                "{} tables listed, the model computes {}",
                manifest.tables.len(),
                fresh.len()
            ),
        ));
    }
    let values = compare_tables(files, &manifest_name, &manifest.tables, &fresh, &parsed)?;
    compare_header(files, &manifest, &model.defines()?, &fresh)?;
    compare_block(&manifest_name, "io", &manifest.io, &model.io()?)?;
    for (name, expected) in model.images()? {
        let text = files.read("images", &name, crate::io::MAX_TABLE_FILE, "vectors image")?;
        model.compare_image(&files.display(&name), &text, &expected)?;
    }
    compare_block(&manifest_name, "tflite", &manifest.tflite, &model.tflite()?)?;
    compare_binaries(files, model.as_ref())?;
    Ok(VerifySummary {
        name: manifest.name,
        tables: fresh.len(),
        values,
    })
}

/// Each parsed table against its manifest entry and the model's
/// recomputation (type, name, columns, rows, every value); the number of
/// values compared.
fn compare_tables(
    files: &dyn VectorFiles,
    manifest_name: &str,
    listed: &[TableEntry],
    fresh: &[Table],
    parsed: &[Table],
) -> Result<usize> {
    let mut values = 0;
    for ((e, f), t) in listed.iter().zip(fresh).zip(parsed) {
        let src = files.display(&e.file);
        if e.c_type != f.c_type {
            return Err(Error::invalid(
                manifest_name,
                format!("tables[{}].c_type", e.name),
                format!("{:?}, the model writes {:?}", e.c_type, f.c_type),
            ));
        }
        if e.name != f.name || e.columns != f.columns {
            return Err(Error::invalid(
                &src,
                "table",
                format!(
                    "{} {:?} listed, the model computes {} {:?}",
                    e.name, e.columns, f.name, f.columns
                ),
            ));
        }
        if t.rows.len() != f.rows.len() {
            return Err(Error::invalid(
                &src,
                "rows",
                format!(
                    "{} rows in the file, {} recomputed",
                    t.rows.len(),
                    f.rows.len()
                ),
            ));
        }
        for (r, (a, b)) in t.rows.iter().zip(&f.rows).enumerate() {
            if let Some(c) = (0..a.len()).find(|&c| a[c] != b[c]) {
                return Err(Error::invalid(
                    &src,
                    format!("row {}, column {}", r + 1, e.columns[c]),
                    format!("the file has {}, recomputed {}", a[c], b[c]),
                ));
            }
        }
        values += t.rows.len() * t.columns.len();
    }
    Ok(values)
}

/// The C header against the one the recomputed tables give, naming the
/// first line that differs.
fn compare_header(
    files: &dyn VectorFiles,
    manifest: &Manifest,
    defines: &[Define],
    fresh: &[Table],
) -> Result<()> {
    let text = files.read(
        "header",
        &manifest.header,
        crate::io::MAX_TABLE_FILE,
        "vectors header",
    )?;
    let expected = header_text(&manifest.name, defines, fresh);
    if text != expected {
        let line = text
            .lines()
            .zip(expected.lines())
            .position(|(a, b)| a != b)
            .unwrap_or(text.lines().count().min(expected.lines().count()));
        let got = text.lines().nth(line).unwrap_or("<end of file>");
        let want = expected.lines().nth(line).unwrap_or("<end of file>");
        return Err(Error::invalid(
            files.display(&manifest.header),
            format!("line {}", line + 1),
            format!("the file has {got:?}, recomputed {want:?}"),
        ));
    }
    Ok(())
}

/// A manifest block the model also computes (`io`, `tflite`): equal, or an
/// error naming the first field that differs (`io.stages.marks[3].address`)
/// with both values.
fn compare_block(
    manifest_name: &str,
    field: &str,
    listed: &Option<serde_json::Value>,
    computed: &Option<serde_json::Value>,
) -> Result<()> {
    let text = |v: Option<&serde_json::Value>| v.map_or("none".into(), |v| v.to_string());
    match (listed, computed) {
        (Some(a), Some(b)) => match first_json_difference(a, b, field) {
            None => Ok(()),
            Some((path, a, b)) => Err(Error::invalid(
                manifest_name,
                path,
                format!("{}, the model computes {}", text(a), text(b)),
            )),
        },
        (None, None) => Ok(()),
        (a, b) => Err(Error::invalid(
            manifest_name,
            field,
            format!(
                "{}, the model computes {}",
                text(a.as_ref()),
                text(b.as_ref())
            ),
        )),
    }
}

/// The path of the first place where `a` and `b` differ (objects key by
/// key in `b`'s order, then keys only `a` has; arrays element by element),
/// with the two values there (`None` where one side has nothing).
fn first_json_difference<'a>(
    a: &'a serde_json::Value,
    b: &'a serde_json::Value,
    path: &str,
) -> Option<(
    String,
    Option<&'a serde_json::Value>,
    Option<&'a serde_json::Value>,
)> {
    use serde_json::Value;
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            for (k, vb) in y {
                let p = format!("{path}.{k}");
                match x.get(k) {
                    Some(va) => {
                        if let Some(d) = first_json_difference(va, vb, &p) {
                            return Some(d);
                        }
                    }
                    None => return Some((p, None, Some(vb))),
                }
            }
            x.iter()
                .find(|(k, _)| !y.contains_key(*k))
                .map(|(k, va)| (format!("{path}.{k}"), Some(va), None))
        }
        (Value::Array(x), Value::Array(y)) => {
            for k in 0..x.len().max(y.len()) {
                let p = format!("{path}[{k}]");
                match (x.get(k), y.get(k)) {
                    (Some(va), Some(vb)) => {
                        if let Some(d) = first_json_difference(va, vb, &p) {
                            return Some(d);
                        }
                    }
                    (va, vb) => return Some((p, va, vb)),
                }
            }
            None
        }
        _ => (a != b).then(|| (path.to_string(), Some(a), Some(b))),
    }
}

/// The model's binary files (an MCU's `model.tflite`) byte for byte,
/// naming the first byte that differs.
fn compare_binaries(files: &dyn VectorFiles, model: &dyn VectorModel) -> Result<()> {
    for (name, expected) in model.binaries()? {
        let bytes = files.read_bytes(
            "binaries",
            &name,
            crate::io::MAX_TABLE_FILE,
            "vectors binary",
        )?;
        if bytes != expected {
            let at = bytes
                .iter()
                .zip(&expected)
                .position(|(a, b)| a != b)
                .unwrap_or(bytes.len().min(expected.len()));
            return Err(Error::invalid(
                files.display(&name),
                format!("byte {at}"),
                format!(
                    "{} bytes in the file, {} recomputed; they differ from byte {at}",
                    bytes.len(),
                    expected.len()
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
#[path = "vectors_tests.rs"]
mod tests;
