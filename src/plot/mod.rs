//! Plotting for every command that draws: a figure is a grid of panels,
//! each a 2-D line/scatter chart (or a 3-D line chart) with a title, axis
//! labels with units, and a legend; it is written as PNG or SVG.
//!
//! A figure is drawn once, as SVG (plotters' SVG backend, text as
//! `<text font-family="sans-serif">`); its PNG is that SVG rasterised by
//! `resvg` ([`raster`]), which lays text out with a real shaper (glyph
//! advances and kerning) in the DejaVu Sans face of the `dejavu` crate,
//! the only font it is given: no system font is read, so a PNG has the
//! same bytes on every machine (the face's licence, Bitstream Vera with
//! DejaVu's changes in the public domain, is `licenses/DejaVu-fonts.txt`;
//! the PNGs carry its glyphs). Plotters measures text with the same face
//! (its `ab_glyph` feature, registered once per process as `sans-serif`)
//! to place labels.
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

mod draw;
mod key;
mod labels;
mod legend;
mod raster;
mod ticks;

use draw::*;
use legend::*;
use ticks::*;
pub use ticks::{log_ticks, significant, tick_label, tick_labels};

/// The file format of a figure.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FigureFormat {
    /// Bitmap: the SVG rasterised by resvg, text in the embedded DejaVu Sans.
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
    /// Longer dashes with short gaps.
    LongDashed,
    /// Dashes and dots alternating.
    DashDot,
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
    /// A filled triangle at each point, no line.
    Triangles,
    /// A filled square at each point, no line.
    Squares,
    /// An open diamond at each point, no line.
    Diamonds,
}

impl LineStyle {
    /// Whether the style joins its points by a line.
    pub fn joined(self) -> bool {
        matches!(
            self,
            LineStyle::Solid
                | LineStyle::Dashed
                | LineStyle::LongDashed
                | LineStyle::DashDot
                | LineStyle::Dotted
                | LineStyle::SolidPoints
        )
    }
}

/// Where a panel's legend goes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Legend {
    /// Inside the plotting area, in the corner that covers the fewest data
    /// points; when every corner covers some, a linear y range grows at the
    /// top (by at most a third), an equal-aspect panel puts it outside and
    /// any other goes [`Legend::Below`].
    #[default]
    Auto,
    /// In a strip at the right of the panel, off the data.
    Outside,
    /// In a strip under the panel's x axis, off the data.
    Below,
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
    /// A key under the panels, for the whole figure (empty: none).
    pub key: FigureKey,
}

/// The key of a figure, in a strip under its panels: a legend box of
/// series styles (drawn once for every panel) and lines of text in
/// columns beside it (a numbered key: "3 TI TMS320C25, 1 part" for the
/// point labelled `3`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FigureKey {
    /// Legend entries: label, style and colour of each kind of series.
    pub legend: Vec<(String, LineStyle, (u8, u8, u8))>,
    /// Lines of text, flowed into columns.
    pub lines: Vec<String>,
}

impl FigureKey {
    /// Whether the key draws nothing.
    pub fn is_empty(&self) -> bool {
        self.legend.is_empty() && self.lines.is_empty()
    }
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
            key: FigureKey::default(),
        }
    }

    /// The same figure with `key` in a strip under its panels.
    pub fn with_key(mut self, key: FigureKey) -> Self {
        self.key = key;
        self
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
                let png = self.to_png().map_err(|e| draw_error(&path, e))?;
                crate::io::output::write_file(&path, png)?;
            }
            FigureFormat::Svg => {
                let text = self.to_svg()?;
                crate::io::output::write_file(&path, text)?;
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

    /// The figure as PNG bytes: the SVG of [`Figure::to_svg`] rasterised
    /// by resvg, whose text layout shapes each string with the embedded
    /// DejaVu Sans (advances and kerning), the only font it is given; the
    /// same figure gives the same bytes on every machine.
    pub fn to_png(&self) -> std::result::Result<Vec<u8>, String> {
        let svg = self.to_svg().map_err(|e| e.to_string())?;
        raster::svg_to_png(&svg)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        root.fill(&WHITE)?;
        let titled = root.titled(&self.title, ("sans-serif", TITLE_FONT))?;
        let body = if self.key.is_empty() {
            titled
        } else {
            let (w, h) = titled.dim_in_pixel();
            let layout = key::layout(&titled, w as i32, &self.key);
            let (top, strip) = titled.split_vertically(h as i32 - layout.height);
            key::draw(&strip, &self.key, &layout)?;
            top
        };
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
