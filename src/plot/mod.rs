//! Plotting for every command that draws: a figure is a grid of panels,
//! each a 2-D line/scatter chart (or a 3-D line chart) with a title, axis
//! labels with units, and a legend; it is written as PNG or SVG.
//!
//! PNG text is rendered by plotters' pure-Rust `ab_glyph` backend with the
//! DejaVu Sans face from the `dejavu` crate, registered once per process
//! under the family name `sans-serif`; no system font library is used. SVG
//! needs no font (the viewer renders `<text font-family="sans-serif">`).
//!
//! Line styles follow the paper: real path dotted, cubic prediction dashed,
//! network solid; [`LineStyle::Points`] draws markers only (noisy samples).
//!
//! # Example
//! ```
//! use anticipator::plot::{colors, Figure, FigureFormat, LineStyle, Panel, Series};
//! let points: Vec<(f64, f64)> = (0..50).map(|k| (k as f64 * 0.1, (k as f64 * 0.1).sin())).collect();
//! let panel = Panel::chart(
//!     "a sine",
//!     "time (s)",
//!     "position (mm)",
//!     vec![Series::line("sin t", points, LineStyle::Solid, colors::NETWORK)],
//! );
//! let figure = Figure::new("Example", vec![panel], 1, (640, 400));
//! let dir = std::env::temp_dir().join("anticipator-plot-doc");
//! let png = figure.save(&dir.join("sine"), FigureFormat::Png)?; // writes sine.png
//! assert!(png.ends_with("sine.png"));
//! # std::fs::remove_dir_all(dir).ok();
//! # Ok::<(), anticipator::Error>(())
//! ```

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{BoldPoints, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::FontStyle;
use serde::{Deserialize, Serialize};

use crate::{Error, Result};

/// The file format of a figure.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FigureFormat {
    /// Bitmap, text rendered with the embedded DejaVu Sans.
    #[default]
    Png,
    /// Vector.
    Svg,
}

impl FigureFormat {
    /// The file extension (`png`, `svg`).
    pub fn extension(self) -> &'static str {
        match self {
            FigureFormat::Png => "png",
            FigureFormat::Svg => "svg",
        }
    }

    /// Parses `png` or `svg`.
    pub fn parse(name: &str) -> Result<Self> {
        match name.to_ascii_lowercase().as_str() {
            "png" => Ok(FigureFormat::Png),
            "svg" => Ok(FigureFormat::Svg),
            other => Err(Error::invalid(
                "format",
                other,
                "unknown figure format: png or svg",
            )),
        }
    }
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LineStyle {
    /// Continuous line (the network, in the paper's figures).
    Solid,
    /// Long dashes (the cubic polynomial).
    Dashed,
    /// Dots (the real path).
    Dotted,
    /// Small circles at the points, no line (measurements).
    Points,
    /// A continuous line with a marker at each point (sweeps).
    SolidPoints,
    /// A cross at each point, no line (failed or missing values).
    Crosses,
    /// A large filled disc at each point, no line (one result per point).
    Discs,
    /// A large open ring at each point, no line (to ring chosen points).
    Rings,
}

/// Where a panel's legend goes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Legend {
    /// Inside the plotting area, in the corner that covers the fewest data
    /// points; when every corner covers some, the y range grows at the top
    /// (linear or log y) or the legend moves outside (equal-aspect panels).
    #[default]
    Auto,
    /// In a strip at the right of the panel, off the data.
    Outside,
    /// No legend (another panel of the figure carries it).
    Hidden,
}

/// A text label placed next to one data point.
#[derive(Clone, Debug, PartialEq)]
pub struct PointLabel {
    /// Data coordinates of the point.
    pub at: (f64, f64),
    /// The text.
    pub text: String,
    /// RGB colour.
    pub color: (u8, u8, u8),
}

/// One legend entry: one or more polylines drawn alike.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Polylines (a single one for an ordinary curve; several for outlines).
    pub paths: Vec<Vec<(f64, f64)>>,
    /// Line style.
    pub style: LineStyle,
    /// RGB colour.
    pub color: (u8, u8, u8),
}

impl Series {
    /// A single curve.
    pub fn line(
        label: impl Into<String>,
        points: Vec<(f64, f64)>,
        style: LineStyle,
        color: (u8, u8, u8),
    ) -> Self {
        Series {
            label: label.into(),
            paths: vec![points],
            style,
            color,
        }
    }
}

/// One 3-D curve.
#[derive(Clone, Debug, PartialEq)]
pub struct Series3 {
    /// Legend text.
    pub label: String,
    /// The points.
    pub points: Vec<(f64, f64, f64)>,
    /// Line style ([`LineStyle::Points`] is drawn as dots).
    pub style: LineStyle,
    /// RGB colour.
    pub color: (u8, u8, u8),
}

/// What a panel draws.
#[derive(Clone, Debug, PartialEq)]
pub enum PanelKind {
    /// A 2-D chart.
    Chart2d {
        /// The curves.
        series: Vec<Series>,
        /// Use the same scale on both axes (paths in a plane).
        equal_aspect: bool,
        /// Logarithmic y axis (the caller gives positive y only).
        log_y: bool,
        /// Logarithmic x axis (the caller gives positive x only).
        log_x: bool,
    },
    /// A 3-D line chart (axis names go in `x_label`, `y_label`, `z_label`).
    Chart3d {
        /// The curves.
        series: Vec<Series3>,
        /// Label of the vertical axis.
        z_label: String,
    },
}

/// One chart of a figure.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Panel title.
    pub title: String,
    /// X axis label, with its unit.
    pub x_label: String,
    /// Y axis label, with its unit.
    pub y_label: String,
    /// What it draws.
    pub kind: PanelKind,
    /// Where the legend goes.
    pub legend: Legend,
    /// Text labels next to data points (2-D charts only).
    pub point_labels: Vec<PointLabel>,
}

impl Panel {
    /// A 2-D line/scatter chart.
    pub fn chart(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        series: Vec<Series>,
    ) -> Self {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            kind: PanelKind::Chart2d {
                series,
                equal_aspect: false,
                log_y: false,
                log_x: false,
            },
            legend: Legend::Auto,
            point_labels: Vec::new(),
        }
    }

    /// A 3-D line chart; the axis labels carry their units.
    pub fn chart3d(title: impl Into<String>, labels: [&str; 3], series: Vec<Series3>) -> Self {
        Panel {
            title: title.into(),
            x_label: labels[0].into(),
            y_label: labels[1].into(),
            kind: PanelKind::Chart3d {
                series,
                z_label: labels[2].into(),
            },
            legend: Legend::Auto,
            point_labels: Vec::new(),
        }
    }

    /// The same panel with its legend placed as `legend` says.
    pub fn with_legend(mut self, legend: Legend) -> Self {
        self.legend = legend;
        self
    }

    /// The same panel with text labels next to data points.
    pub fn with_point_labels(mut self, labels: Vec<PointLabel>) -> Self {
        self.point_labels = labels;
        self
    }

    /// The same chart with equal scales on both axes.
    pub fn with_equal_aspect(mut self) -> Self {
        if let PanelKind::Chart2d { equal_aspect, .. } = &mut self.kind {
            *equal_aspect = true;
        }
        self
    }

    /// The same chart with a logarithmic x axis.
    pub fn with_log_x(mut self) -> Self {
        if let PanelKind::Chart2d { log_x, .. } = &mut self.kind {
            *log_x = true;
        }
        self
    }

    /// The same chart with a logarithmic y axis.
    pub fn with_log_y(mut self) -> Self {
        if let PanelKind::Chart2d { log_y, .. } = &mut self.kind {
            *log_y = true;
        }
        self
    }
}

/// A figure: a title over a grid of panels, row by row.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Figure title.
    pub title: String,
    /// The panels, row by row.
    pub panels: Vec<Panel>,
    /// Panels per row.
    pub columns: usize,
    /// Size in pixels (SVG user units).
    pub size: (u32, u32),
}

/// Colours used across figures: real path, cubic, network, exact cubic,
/// measurements.
pub mod colors {
    /// The real path.
    pub const REAL: (u8, u8, u8) = (0, 0, 0);
    /// The paper's cubic polynomial.
    pub const CUBIC: (u8, u8, u8) = (0, 90, 200);
    /// The network.
    pub const NETWORK: (u8, u8, u8) = (200, 30, 30);
    /// The exact cubic.
    pub const EXACT: (u8, u8, u8) = (0, 140, 60);
    /// Noisy measurements.
    pub const MEASURED: (u8, u8, u8) = (150, 150, 150);
}

fn register_font_once() -> Result<()> {
    static REGISTERED: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
                .map_err(|_| "the embedded DejaVu Sans font does not parse".to_string())
        })
        .clone()
        .map_err(Error::Unsupported)
}

fn draw_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::io(path, std::io::Error::other(format!("drawing failed: {e}")))
}

impl Figure {
    /// A figure of `panels` in `columns` columns.
    pub fn new(
        title: impl Into<String>,
        panels: Vec<Panel>,
        columns: usize,
        size: (u32, u32),
    ) -> Self {
        Figure {
            title: title.into(),
            panels,
            columns: columns.max(1),
            size,
        }
    }

    /// Writes the figure to `path` (the extension is replaced by the
    /// format's); returns the path written.
    pub fn save(&self, path: &Path, format: FigureFormat) -> Result<PathBuf> {
        let path = path.with_extension(format.extension());
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        }
        match format {
            FigureFormat::Png => {
                register_font_once()?;
                let root = BitMapBackend::new(&path, self.size).into_drawing_area();
                self.draw(&root).map_err(|e| draw_error(&path, e))?;
                root.present().map_err(|e| draw_error(&path, e))?;
            }
            FigureFormat::Svg => {
                let text = self.to_svg()?;
                std::fs::write(&path, text).map_err(|e| Error::io(&path, e))?;
            }
        }
        Ok(path)
    }

    /// The figure as SVG text (a complete `<svg>` document, text as
    /// `<text>` elements), for embedding in HTML.
    pub fn to_svg(&self) -> Result<String> {
        // The SVG backend writes text as text, but plotters still measures
        // it with the registered font to lay out labels.
        register_font_once()?;
        let mut text = String::new();
        {
            let root = SVGBackend::with_string(&mut text, self.size).into_drawing_area();
            self.draw(&root)
                .map_err(|e| draw_error(Path::new("<svg>"), e))?;
            root.present()
                .map_err(|e| draw_error(Path::new("<svg>"), e))?;
        }
        Ok(text)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        root.fill(&WHITE)?;
        let body = root.titled(&self.title, ("sans-serif", 26))?;
        let rows = self.panels.len().div_ceil(self.columns).max(1);
        let cells = body.split_evenly((rows, self.columns));
        for (panel, area) in self.panels.iter().zip(cells.iter()) {
            match &panel.kind {
                PanelKind::Chart2d {
                    series,
                    equal_aspect,
                    log_y,
                    log_x,
                } => draw_2d(area, panel, series, *equal_aspect, *log_x, *log_y)?,
                PanelKind::Chart3d { series, z_label } => draw_3d(area, panel, series, z_label)?,
            }
        }
        Ok(())
    }
}

fn rgb((r, g, b): (u8, u8, u8)) -> RGBColor {
    RGBColor(r, g, b)
}

/// The smallest and largest finite value, widened when degenerate and
/// padded by 4 %.
fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 * (1.0 + lo.abs()) {
        let w = 0.5 * (1.0 + lo.abs());
        return (lo - w, hi + w);
    }
    let pad = 0.04 * (hi - lo);
    (lo - pad, hi + pad)
}

/// The positive range of `values`, widened by half a decade each way.
fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && *v > 0.0) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo.is_finite() {
        (lo / 1.5, hi * 1.5)
    } else {
        (1e-3, 1.0)
    }
}

/// Font size of legend text and point labels (px).
const LEGEND_FONT: u32 = 13;
/// Height of one legend row (px).
const LEGEND_ROW: i32 = 18;

/// The legend entries of a panel: series with a non-empty label.
fn legend_entries<'a>(
    items: impl Iterator<Item = (&'a str, LineStyle, (u8, u8, u8))>,
) -> Vec<(&'a str, LineStyle, (u8, u8, u8))> {
    items.filter(|e| !e.0.is_empty()).collect()
}

/// Approximate pixel size of a legend box (DejaVu Sans at 13 px is about
/// 6.2 px per character on average; a little more for margin).
fn legend_size(entries: &[(&str, LineStyle, (u8, u8, u8))]) -> (i32, i32) {
    let chars = entries
        .iter()
        .map(|e| e.0.chars().count())
        .max()
        .unwrap_or(0);
    (
        (chars as f64 * 6.4) as i32 + 50,
        entries.len() as i32 * LEGEND_ROW + 10,
    )
}

/// Draws a legend box with its top-left corner at `origin` (pixels of
/// `area`): a sample of each style and the label.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    origin: (i32, i32),
    entries: &[(&str, LineStyle, (u8, u8, u8))],
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    if entries.is_empty() {
        return Ok(());
    }
    let (w, h) = legend_size(entries);
    let (x, y) = origin;
    area.draw(&Rectangle::new(
        [(x, y), (x + w, y + h)],
        WHITE.mix(0.9).filled(),
    ))?;
    area.draw(&Rectangle::new([(x, y), (x + w, y + h)], BLACK.mix(0.5)))?;
    for (k, (label, style, color)) in entries.iter().enumerate() {
        let cy = y + 5 + k as i32 * LEGEND_ROW + LEGEND_ROW / 2;
        let color = rgb(*color);
        let stroke = color.stroke_width(2);
        let ([a, b, c, d], radius, cross) = legend_parts(*style);
        for seg in [a, b, c, d] {
            if !seg.is_empty() {
                area.draw(&PathElement::new(
                    seg.iter()
                        .map(|&(u, v)| (x + 8 + u, cy + v))
                        .collect::<Vec<_>>(),
                    stroke,
                ))?;
            }
        }
        if radius > 0 {
            area.draw(&Circle::new((x + 20, cy), radius, color.filled()))?;
        }
        if *style == LineStyle::Rings {
            area.draw(&Circle::new((x + 20, cy), 7, stroke))?;
        }
        if cross {
            area.draw(&Cross::new((x + 20, cy), 4, stroke))?;
        }
        area.draw(&Text::new(
            label.to_string(),
            (x + 40, cy - LEGEND_FONT as i32 / 2 - 1),
            ("sans-serif", LEGEND_FONT).into_font().color(&BLACK),
        ))?;
    }
    Ok(())
}

/// An axis mapped to `[0, 1]`, linear or logarithmic.
#[derive(Clone, Copy)]
struct Unit {
    lo: f64,
    hi: f64,
    log: bool,
}

impl Unit {
    fn new(lo: f64, hi: f64, log: bool) -> Self {
        if log {
            Unit {
                lo: lo.log10(),
                hi: hi.log10(),
                log,
            }
        } else {
            Unit { lo, hi, log }
        }
    }
    fn map(&self, v: f64) -> f64 {
        let v = if self.log { v.log10() } else { v };
        (v - self.lo) / (self.hi - self.lo)
    }
}

/// The data of a panel as points in the unit square (segments densified so
/// that lines crossing a corner count there too).
fn unit_points(series: &[Series], ux: Unit, uy: Unit) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for s in series {
        for path in &s.paths {
            let mapped: Vec<(f64, f64)> = path
                .iter()
                .map(|&(x, y)| (ux.map(x), uy.map(y)))
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect();
            let joined = !matches!(
                s.style,
                LineStyle::Points | LineStyle::Crosses | LineStyle::Discs | LineStyle::Rings
            );
            if joined && mapped.len() > 1 {
                for w in mapped.windows(2) {
                    let steps = (((w[1].0 - w[0].0).abs() + (w[1].1 - w[0].1).abs()) * 60.0)
                        .ceil()
                        .clamp(1.0, 200.0) as usize;
                    for k in 0..steps {
                        let t = k as f64 / steps as f64;
                        out.push((
                            w[0].0 + t * (w[1].0 - w[0].0),
                            w[0].1 + t * (w[1].1 - w[0].1),
                        ));
                    }
                }
                out.extend(mapped.last());
            } else {
                out.extend(mapped);
            }
        }
    }
    out
}

/// The four inside corners, in order of preference: upper right, upper
/// left, lower right, lower left (`true` = right, `true` = top).
const CORNERS: [(bool, bool); 4] = [(true, true), (false, true), (true, false), (false, false)];

/// How many of `points` (unit square) a box of `size` (unit square
/// fractions, with a small margin) in `corner` covers.
fn covered(points: &[(f64, f64)], size: (f64, f64), (right, top): (bool, bool)) -> usize {
    let (w, h) = (size.0 + 0.03, size.1 + 0.03);
    points
        .iter()
        .filter(|&&(x, y)| {
            let in_x = if right { x >= 1.0 - w } else { x <= w };
            let in_y = if top { y >= 1.0 - h } else { y <= h };
            in_x && in_y && (-0.01..=1.01).contains(&x) && (-0.01..=1.01).contains(&y)
        })
        .count()
}

/// The corner of the unit square whose legend box covers the fewest data
/// points, and how many it covers.
fn emptiest_corner(points: &[(f64, f64)], size: (f64, f64)) -> ((bool, bool), usize) {
    CORNERS
        .iter()
        .map(|&c| (c, covered(points, size, c)))
        .min_by_key(|&(_, n)| n)
        .unwrap_or(((true, true), 0))
}

/// Pixel margins of a 2-D chart: caption, x labels, y labels, margin.
const CAPTION: i32 = 26;
const X_LABEL_AREA: i32 = 42;
const Y_LABEL_AREA: i32 = 64;
const MARGIN: i32 = 8;

fn plot_pixels(w: u32, h: u32) -> (f64, f64) {
    (
        (w as i32 - Y_LABEL_AREA - 2 * MARGIN).max(40) as f64,
        (h as i32 - X_LABEL_AREA - CAPTION - 2 * MARGIN).max(40) as f64,
    )
}

fn draw_2d<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    series: &[Series],
    equal_aspect: bool,
    log_x: bool,
    log_y: bool,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let entries = legend_entries(series.iter().map(|s| (s.label.as_str(), s.style, s.color)));
    let (lw, lh) = legend_size(&entries);
    // Decide the legend's place before the ranges: outside takes a strip.
    let mut placement = panel.legend;
    if entries.is_empty() {
        placement = Legend::Hidden;
    }
    let (w, h) = area.dim_in_pixel();
    let strip = |p: Legend| if p == Legend::Outside { lw + 16 } else { 0 };
    let points = || series.iter().flat_map(|s| s.paths.iter().flatten());
    let ranges = |chart_w: u32| {
        let (mut x0, mut x1) = padded_range(points().map(|p| p.0));
        let (mut y0, mut y1) = padded_range(points().map(|p| p.1));
        if equal_aspect {
            // Widen the narrower range so that one unit has the same length
            // on both axes.
            let (pw, ph) = plot_pixels(chart_w, h);
            let scale = ((x1 - x0) / pw).max((y1 - y0) / ph);
            let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
            (x0, x1) = (cx - scale * pw / 2.0, cx + scale * pw / 2.0);
            (y0, y1) = (cy - scale * ph / 2.0, cy + scale * ph / 2.0);
        }
        if log_x {
            (x0, x1) = log_range(points().map(|p| p.0));
        }
        if log_y {
            (y0, y1) = log_range(points().map(|p| p.1));
        }
        (x0, x1, y0, y1)
    };
    let (mut x0, mut x1, mut y0, mut y1) = ranges(w);
    let mut corner = (true, true);
    if placement == Legend::Auto {
        let (pw, ph) = plot_pixels(w, h);
        let size = (lw as f64 / pw, lh as f64 / ph);
        let pts = unit_points(series, Unit::new(x0, x1, log_x), Unit::new(y0, y1, log_y));
        let (best, n) = emptiest_corner(&pts, size);
        corner = best;
        if n > 0 {
            if equal_aspect || size.1 > 0.6 {
                placement = Legend::Outside;
                (x0, x1, y0, y1) = ranges(w.saturating_sub(strip(Legend::Outside) as u32));
            } else {
                // Room at the top: the data keeps the lower part.
                let share = (size.1 + 0.04).min(0.6);
                corner = (true, true);
                if log_y {
                    let (a, b) = (y0.log10(), y1.log10());
                    y1 = 10f64.powf(a + (b - a) / (1.0 - share));
                } else {
                    y1 = y0 + (y1 - y0) / (1.0 - share);
                }
            }
        }
    } else if placement == Legend::Outside {
        (x0, x1, y0, y1) = ranges(w.saturating_sub(strip(Legend::Outside) as u32));
    }
    let (chart_area, legend_area) = if placement == Legend::Outside {
        let (a, b) = area.split_horizontally(w as i32 - strip(Legend::Outside));
        (a, Some(b))
    } else {
        (area.clone(), None)
    };
    if let Some(strip_area) = &legend_area {
        draw_legend(strip_area, (4, CAPTION + MARGIN), &entries)?;
    }
    let inside = (placement == Legend::Auto).then_some((corner, (lw, lh), &entries[..]));
    let mut builder = ChartBuilder::on(&chart_area);
    builder
        .caption(&panel.title, ("sans-serif", 18))
        .margin(MARGIN as u32)
        .x_label_area_size(X_LABEL_AREA as u32)
        .y_label_area_size(Y_LABEL_AREA as u32);
    match (log_x, log_y) {
        (false, false) => finish_2d(
            builder.build_cartesian_2d(x0..x1, y0..y1)?,
            panel,
            series,
            inside,
        ),
        (false, true) => finish_2d(
            builder.build_cartesian_2d(x0..x1, (y0..y1).log_scale())?,
            panel,
            series,
            inside,
        ),
        (true, false) => finish_2d(
            builder.build_cartesian_2d((x0..x1).log_scale(), y0..y1)?,
            panel,
            series,
            inside,
        ),
        (true, true) => finish_2d(
            builder.build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())?,
            panel,
            series,
            inside,
        ),
    }
}

/// A tick label on its own: at most four significant digits, no trailing
/// zeros. Labels of one axis come from [`tick_labels`], which picks one
/// notation and enough digits for the whole axis.
pub fn tick_label(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let magnitude = v.abs().log10().floor() as i32;
    if !(-4..6).contains(&magnitude) {
        return format!("{v:.2e}");
    }
    let decimals = (3 - magnitude).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Ticks within this many machine epsilons of the axis scale from zero
/// are zero (the sum of steps leaves `5.55e-17` where 0 belongs).
const ZERO_ULPS: f64 = 64.0;

/// The labels of the ticks of one axis, in order: one notation for all
/// (fixed with the same number of decimals, or scientific with the same
/// number of mantissa digits), with as few digits as make the labels
/// distinct; a tick within a few ulps of zero (relative to the largest
/// tick) is `0`.
///
/// Fixed notation is used unless the axis reaches 1e6 or has a non-zero
/// tick below 1e-3 in magnitude.
pub fn tick_labels(ticks: &[f64]) -> Vec<String> {
    let scale = ticks
        .iter()
        .filter(|v| v.is_finite())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let snapped: Vec<f64> = ticks
        .iter()
        .map(|&v| {
            if v.abs() <= ZERO_ULPS * f64::EPSILON * scale {
                0.0
            } else {
                v
            }
        })
        .collect();
    let smallest = snapped
        .iter()
        .filter(|v| v.is_finite() && **v != 0.0)
        .fold(f64::INFINITY, |m, v| m.min(v.abs()));
    let scientific = scale >= 1e6 || smallest < 1e-3;
    let render = |digits: usize| -> Vec<String> {
        snapped
            .iter()
            .map(|&v| {
                if !v.is_finite() {
                    format!("{v}")
                } else if v == 0.0 {
                    "0".to_string()
                } else if scientific {
                    format!("{v:.digits$e}")
                } else {
                    let s = format!("{v:.digits$}");
                    // A non-zero tick never prints as zero.
                    if s.trim_start_matches('-')
                        .chars()
                        .all(|c| c == '0' || c == '.')
                    {
                        String::new()
                    } else {
                        s
                    }
                }
            })
            .collect()
    };
    // Ticks a log axis repeats (the same decade boundary twice, a few
    // ulps apart) are one tick: they share the first one's label and do
    // not force more digits on the whole axis.
    let first_of: Vec<usize> = (0..snapped.len())
        .map(|i| {
            (0..i)
                .find(|&j| same_tick(snapped[j], snapped[i]))
                .unwrap_or(i)
        })
        .collect();
    let mut last = render(0);
    for digits in 0..=16 {
        let mut labels = render(digits);
        for (i, &j) in first_of.iter().enumerate() {
            if j != i {
                labels[i] = labels[j].clone();
            }
        }
        let mut seen = std::collections::HashSet::new();
        if labels
            .iter()
            .zip(&first_of)
            .enumerate()
            .all(|(i, (l, &j))| !l.is_empty() && (j != i || seen.insert(l.clone())))
        {
            return labels;
        }
        last = labels;
    }
    last
}

/// Relative distance under which two ticks are the same tick.
const SAME_TICK: f64 = 1e-9;

/// Whether ticks `a` and `b` are within [`SAME_TICK`] of each other,
/// relative to the larger magnitude.
fn same_tick(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= SAME_TICK * a.abs().max(b.abs())
}

/// The tick values plotters draws on an axis (the mesh's bold lines).
fn axis_ticks<R: Ranged<ValueType = f64>>(axis: &R) -> Vec<f64> {
    axis.key_points(BoldPoints(AXIS_LABELS))
}

/// Labels per axis asked of plotters.
const AXIS_LABELS: usize = 11;

/// The label of `v` among `ticks` (the nearest one).
fn label_of(ticks: &[f64], labels: &[String], v: f64) -> String {
    ticks
        .iter()
        .zip(labels)
        .min_by(|a, b| (a.0 - v).abs().total_cmp(&(b.0 - v).abs()))
        .map_or_else(|| tick_label(v), |(_, l)| l.clone())
}

type InsideLegend<'e, 'a> = Option<(
    (bool, bool),
    (i32, i32),
    &'e [(&'a str, LineStyle, (u8, u8, u8))],
)>;

fn finish_2d<'a, DB, X, Y>(
    mut chart: ChartContext<'a, DB, Cartesian2d<X, Y>>,
    panel: &Panel,
    series: &[Series],
    inside: InsideLegend<'_, '_>,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let xt = axis_ticks(chart.as_coord_spec().x_spec());
    let yt = axis_ticks(chart.as_coord_spec().y_spec());
    let (xl, yl) = (tick_labels(&xt), tick_labels(&yt));
    let fx = |v: &f64| label_of(&xt, &xl, *v);
    let fy = |v: &f64| label_of(&yt, &yl, *v);
    chart
        .configure_mesh()
        .x_labels(AXIS_LABELS)
        .y_labels(AXIS_LABELS)
        .light_line_style(WHITE.mix(0.0))
        .bold_line_style(BLACK.mix(0.12))
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 15))
        .draw()?;
    for s in series {
        draw_series_2d(&mut chart, s)?;
    }
    draw_point_labels(&mut chart, &panel.point_labels)?;
    if let Some(((right, top), (lw, lh), entries)) = inside {
        let plain = chart.plotting_area().strip_coord_spec();
        let (pw, ph) = plain.dim_in_pixel();
        let x = if right { pw as i32 - lw - 6 } else { 6 };
        let y = if top { 6 } else { ph as i32 - lh - 6 };
        draw_legend(&plain, (x, y), entries)?;
    }
    Ok(())
}

/// Draws each point label beside its point, trying four offsets and
/// keeping the first that overlaps no label already placed.
fn draw_point_labels<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    labels: &[PointLabel],
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let mut placed: Vec<(i32, i32, i32, i32)> = Vec::new();
    let h = LEGEND_FONT as i32 + 2;
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    for l in labels {
        let (px, py) = chart.backend_coord(&l.at);
        let w = (l.text.chars().count() as f64 * 6.2) as i32;
        let candidates = [
            (8, -h - 2),
            (8, 4),
            (-w - 8, -h - 2),
            (-w - 8, 4),
            (8, -2 * h - 4),
            (8, h + 6),
        ];
        let overlaps = |r: (i32, i32, i32, i32)| {
            placed
                .iter()
                .any(|q| r.0 < q.2 && q.0 < r.2 && r.1 < q.3 && q.1 < r.3)
        };
        let inside = |(dx, dy): (i32, i32)| {
            xr.contains(&(px + dx)) && xr.contains(&(px + dx + w)) && yr.contains(&(py + dy))
        };
        let (dx, dy) = candidates
            .iter()
            .copied()
            .find(|&(dx, dy)| {
                inside((dx, dy)) && !overlaps((px + dx, py + dy, px + dx + w, py + dy + h))
            })
            .or_else(|| candidates.iter().copied().find(|&c| inside(c)))
            .unwrap_or(candidates[0]);
        placed.push((px + dx, py + dy, px + dx + w, py + dy + h));
        chart.draw_series(std::iter::once(
            EmptyElement::at(l.at)
                + Text::new(
                    l.text.clone(),
                    (dx, dy),
                    ("sans-serif", LEGEND_FONT).into_font().color(&rgb(l.color)),
                ),
        ))?;
    }
    Ok(())
}

fn dash_for(style: LineStyle) -> (u32, u32) {
    match style {
        LineStyle::Dashed => (10, 6),
        _ => (2, 4),
    }
}

fn draw_series_2d<'a, DB, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
    s: &Series,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend + 'a,
    CT: CoordTranslate<From = (f64, f64)>,
{
    let color = rgb(s.color);
    let stroke = color.stroke_width(2);
    for path in &s.paths {
        match s.style {
            LineStyle::Solid => {
                chart.draw_series(LineSeries::new(path.iter().copied(), stroke))?;
            }
            LineStyle::SolidPoints => {
                chart.draw_series(LineSeries::new(path.iter().copied(), stroke))?;
                chart.draw_series(path.iter().map(|&p| Circle::new(p, 4, color.filled())))?;
            }
            LineStyle::Dashed | LineStyle::Dotted => {
                let (size, gap) = dash_for(s.style);
                chart.draw_series(DashedLineSeries::new(
                    path.iter().copied(),
                    size,
                    gap,
                    stroke,
                ))?;
            }
            LineStyle::Points => {
                chart.draw_series(path.iter().map(|&p| Circle::new(p, 2, color.filled())))?;
            }
            LineStyle::Crosses => {
                chart.draw_series(path.iter().map(|&p| Cross::new(p, 5, stroke)))?;
            }
            LineStyle::Discs => {
                chart.draw_series(path.iter().map(|&p| Circle::new(p, 5, color.filled())))?;
            }
            LineStyle::Rings => {
                chart.draw_series(path.iter().map(|&p| Circle::new(p, 9, stroke)))?;
            }
        }
    }
    Ok(())
}

/// The legend sample of a style, relative to the sample's left end: up to
/// four line segments drawn the way the series is (solid, dashed, dotted),
/// the radius of a dot (0: none) and whether a cross is drawn.
fn legend_parts(style: LineStyle) -> ([Vec<(i32, i32)>; 4], u32, bool) {
    let seg = |a: i32, b: i32| vec![(a, 0), (b, 0)];
    let none = || [vec![], vec![], vec![], vec![]];
    match style {
        LineStyle::Solid => ([seg(0, 24), vec![], vec![], vec![]], 0, false),
        LineStyle::SolidPoints => ([seg(0, 24), vec![], vec![], vec![]], 4, false),
        LineStyle::Dashed => ([seg(0, 10), seg(15, 25), vec![], vec![]], 0, false),
        LineStyle::Dotted => ([seg(0, 2), seg(7, 9), seg(14, 16), seg(21, 23)], 0, false),
        LineStyle::Points => (none(), 3, false),
        LineStyle::Crosses => (none(), 0, true),
        LineStyle::Discs => (none(), 5, false),
        LineStyle::Rings => (none(), 0, false),
    }
}

fn draw_3d<'a, DB: DrawingBackend + 'a>(
    area: &'a DrawingArea<DB, Shift>,
    panel: &Panel,
    series: &[Series3],
    z_label: &str,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let points = || series.iter().flat_map(|s| s.points.iter());
    let (x0, x1) = padded_range(points().map(|p| p.0));
    let (y0, y1) = padded_range(points().map(|p| p.1));
    let (z0, z1) = padded_range(points().map(|p| p.2));
    // plotters' 3-D y axis is the vertical one: draw (x, z_data, y_data)
    // so that the data's z is up.
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 18))
        .margin(10)
        .build_cartesian_3d(x0..x1, z0..z1, y0..y1)?;
    chart.with_projection(|mut p| {
        p.yaw = 0.6;
        p.pitch = 0.35;
        p.scale = 0.8;
        p.into_matrix()
    });
    let fmt = |lo: f64, hi: f64| {
        let ticks: Vec<f64> = RangedCoordf64::from(lo..hi).key_points(BoldPoints(AXIS_LABELS));
        let labels = tick_labels(&ticks);
        move |v: &f64| label_of(&ticks, &labels, *v)
    };
    let (fx, fz, fy) = (fmt(x0, x1), fmt(z0, z1), fmt(y0, y1));
    chart
        .configure_axes()
        .label_style(("sans-serif", 12))
        .light_grid_style(BLACK.mix(0.08))
        .max_light_lines(3)
        .x_formatter(&fx)
        .y_formatter(&fz)
        .z_formatter(&fy)
        .draw()?;
    for s in series {
        let color = rgb(s.color);
        let stroke = color.stroke_width(2);
        let pts: Vec<(f64, f64, f64)> = s.points.iter().map(|&(x, y, z)| (x, z, y)).collect();
        match s.style {
            LineStyle::Solid | LineStyle::SolidPoints => {
                chart.draw_series(LineSeries::new(pts, stroke))?;
            }
            LineStyle::Dashed | LineStyle::Dotted => {
                let (size, gap) = dash_for(s.style);
                chart.draw_series(DashedLineSeries::new(pts, size, gap, stroke))?;
            }
            LineStyle::Points | LineStyle::Crosses | LineStyle::Discs | LineStyle::Rings => {
                chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 2, color.filled())))?;
            }
        }
    }
    // Axis names beside the middle of each labelled edge, pushed away from
    // the box's centre.
    let centre =
        chart
            .as_coord_spec()
            .translate(&((x0 + x1) / 2.0, (z0 + z1) / 2.0, (y0 + y1) / 2.0));
    let mid = |a: f64, b: f64| (a + b) / 2.0;
    let names = [
        (panel.x_label.as_str(), (mid(x0, x1), z0, y1)),
        (panel.y_label.as_str(), (x1, z0, mid(y0, y1))),
        (z_label, (x0, mid(z0, z1), y1)),
    ];
    let style = ("sans-serif", 15).into_font().color(&BLACK);
    for (name, at) in names {
        let p = chart.as_coord_spec().translate(&at);
        let (dx, dy) = ((p.0 - centre.0) as f64, (p.1 - centre.1) as f64);
        let norm = (dx * dx + dy * dy).sqrt().max(1.0);
        let w = (name.chars().count() as f64 * 8.0) as i32;
        let (ox, oy) = ((dx / norm * 60.0) as i32, (dy / norm * 45.0) as i32);
        area.draw(&Text::new(
            name.to_string(),
            (p.0 + ox - w / 2, p.1 + oy - 8),
            style.clone(),
        ))?;
    }
    let entries = legend_entries(series.iter().map(|s| (s.label.as_str(), s.style, s.color)));
    if panel.legend != Legend::Hidden {
        draw_legend(area, (16, CAPTION + 16), &entries)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick_label(0.6000000001), "0.6");
        assert_eq!(tick_label(250.0), "250");
        assert_eq!(tick_label(-0.05), "-0.05");
        assert_eq!(tick_label(1.5e-7), "1.50e-7");
    }

    /// No two labels of an axis are the same.
    fn distinct(labels: &[String]) -> bool {
        let set: std::collections::HashSet<&String> = labels.iter().collect();
        set.len() == labels.len()
    }

    /// One notation along the axis: all scientific with the same mantissa
    /// digits, or all fixed with the same decimals (a bare `0` fits both).
    fn one_format(labels: &[String]) -> bool {
        let shape = |l: &String| -> Option<(bool, usize)> {
            if l == "0" {
                return None;
            }
            let sci = l.contains('e');
            let body = l.split('e').next().unwrap_or("");
            Some((sci, body.split('.').nth(1).map_or(0, str::len)))
        };
        let shapes: std::collections::HashSet<(bool, usize)> =
            labels.iter().filter_map(shape).collect();
        shapes.len() <= 1
    }

    fn linear_ticks(lo: f64, hi: f64) -> Vec<f64> {
        RangedCoordf64::from(lo..hi).key_points(BoldPoints(AXIS_LABELS))
    }

    fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
        let axis: plotters::coord::combinators::LogCoord<f64> = (lo..hi).log_scale().into();
        axis.key_points(BoldPoints(AXIS_LABELS))
    }

    #[test]
    fn tick_labels_along_an_axis_are_distinct_and_one_format() {
        // Fig. 7's theta velocity (30 deg/s true, 30.03 network), padded as
        // the panel pads it: the old per-value label printed "30.02" three
        // times there.
        let (lo, hi) = padded_range([30.0, 30.03].into_iter());
        let fig7 = linear_ticks(lo, hi);
        assert!(fig7.len() >= 4, "{fig7:?}");
        let old: Vec<String> = fig7.iter().map(|&v| tick_label(v)).collect();
        assert!(!distinct(&old), "the old labels were distinct: {old:?}");
        let new = tick_labels(&fig7);
        assert!(distinct(&new) && one_format(&new), "{new:?}");
        // The compare plot's log loss axis (1e-7 .. 0.15 %): the old labels
        // mixed "1.00e-6" and "0.0001".
        let log = log_ticks(3e-7, 0.15);
        let old: Vec<String> = log.iter().map(|&v| tick_label(v)).collect();
        assert!(!one_format(&old), "the old labels had one format: {old:?}");
        let new = tick_labels(&log);
        assert!(distinct(&new) && one_format(&new), "{new:?}");
        assert!(new.iter().any(|l| l == "1e-6"), "{new:?}");
        // Ordinary ranges keep short labels.
        for (lo, hi) in [
            (0.0, 10.0),
            (-400.0, 400.0),
            (0.0, 1.0),
            (-0.05, 0.3),
            (1e6, 5e6),
        ] {
            let labels = tick_labels(&linear_ticks(lo, hi));
            assert!(
                distinct(&labels) && one_format(&labels),
                "{lo}..{hi}: {labels:?}"
            );
        }
        assert_eq!(tick_labels(&[0.0, 50.0, 100.0]), ["0", "50", "100"]);
        assert_eq!(tick_labels(&[0.0, 0.5, 1.0]), ["0", "0.5", "1.0"]);
        assert_eq!(
            tick_labels(&[100.0, 1000.0, 10000.0]),
            ["100", "1000", "10000"]
        );
    }

    #[test]
    fn ticks_a_log_axis_repeats_share_one_short_label() {
        // sweeps.png's log panels: the decade tick came twice, 1e-12
        // relative apart, and the search for distinct labels printed
        // "0.010000000001".
        let ticks = [0.001, 0.002, 0.005, 0.01, 0.01 * (1.0 + 1e-12), 0.02, 0.05];
        let labels = tick_labels(&ticks);
        assert_eq!(
            labels,
            [
                "0.001", "0.002", "0.005", "0.010", "0.010", "0.020", "0.050"
            ]
        );
        assert!(labels.iter().all(|l| l.len() <= 5), "{labels:?}");
        // The variance-ratio panel's own axis (0.05 .. 1.8, log): plotters
        // gives 1.0 twice, and no number of digits told the two apart.
        let ratio = log_ticks(0.05, 1.8);
        assert!(ratio.windows(2).any(|w| same_tick(w[0], w[1])), "{ratio:?}");
        let labels = tick_labels(&ratio);
        assert!(labels.iter().all(|l| l.len() <= 3), "{labels:?}");
        assert!(one_format(&labels), "{labels:?}");
        // Broken case: ticks 1e-6 relative apart are different ticks and
        // keep distinct labels, with the digits that takes.
        let close = [1.0, 1.000001, 2.0];
        let labels = tick_labels(&close);
        assert_ne!(labels[0], labels[1], "{labels:?}");
        assert!(same_tick(1.0, 1.0 + 1e-10) && !same_tick(1.0, 1.000001));
    }

    #[test]
    fn a_tick_within_a_few_ulps_of_zero_is_zero() {
        // The sweeps figure printed 5.55e-17 where 0 belongs.
        let labels = tick_labels(&[-0.1, -0.05, 5.55e-17, 0.05, 0.1]);
        assert_eq!(labels, ["-0.10", "-0.05", "0", "0.05", "0.10"]);
        // Ticks as a start plus k steps leave the ulp themselves.
        let sums: Vec<f64> = (0..7).map(|k| -0.3 + 0.1 * k as f64).collect();
        assert!(sums[3] != 0.0 && sums[3].abs() < 1e-15, "{}", sums[3]);
        assert_eq!(tick_labels(&sums)[3], "0");
        // A genuinely small value on a small axis is not snapped.
        let small = tick_labels(&[0.0, 1e-12, 2e-12]);
        assert_eq!(small, ["0", "1e-12", "2e-12"]);
        // The old label did print the ulp.
        assert_ne!(tick_label(5.55e-17), "0");
    }

    #[test]
    fn the_legend_goes_to_the_emptiest_corner() {
        // Data along the top edge: the lower corners are empty.
        let pts: Vec<(f64, f64)> = (0..=20).map(|k| (k as f64 / 20.0, 0.95)).collect();
        let (corner, n) = emptiest_corner(&pts, (0.3, 0.2));
        assert_eq!(n, 0);
        assert!(!corner.1, "a lower corner: {corner:?}");
        // Data everywhere but the upper left.
        let mut pts = Vec::new();
        for i in 0..=20 {
            for j in 0..=20 {
                let (x, y) = (i as f64 / 20.0, j as f64 / 20.0);
                if !(x < 0.4 && y > 0.6) {
                    pts.push((x, y));
                }
            }
        }
        assert_eq!(emptiest_corner(&pts, (0.3, 0.3)), ((false, true), 0));
    }

    #[test]
    fn formats_parse_and_name_their_extension() {
        assert_eq!(FigureFormat::parse("SVG").unwrap().extension(), "svg");
        let e = FigureFormat::parse("gif").unwrap_err().to_string();
        assert!(e.contains("gif") && e.contains("png or svg"), "{e}");
    }

    #[test]
    fn a_figure_is_saved_as_png_and_svg() {
        let dir = std::env::temp_dir().join(format!("anticipator-plot-{}", std::process::id()));
        let panel = Panel::chart(
            "a line",
            "t (s)",
            "x (mm)",
            vec![
                Series::line(
                    "solid",
                    vec![(0.0, 1.0), (1.0, 2.0)],
                    LineStyle::Solid,
                    colors::NETWORK,
                ),
                Series::line(
                    "dots",
                    vec![(0.0, 2.0), (1.0, 1.0)],
                    LineStyle::Points,
                    colors::REAL,
                ),
            ],
        );
        let fig = Figure::new("test", vec![panel], 1, (320, 240));
        for f in [FigureFormat::Png, FigureFormat::Svg] {
            let p = fig.save(&dir.join("fig"), f).unwrap();
            assert!(std::fs::metadata(&p).unwrap().len() > 1000);
        }
        std::fs::remove_dir_all(dir).unwrap();
    }
}
