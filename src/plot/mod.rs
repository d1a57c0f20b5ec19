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

use plotters::chart::SeriesAnno;
use plotters::coord::Shift;
use plotters::coord::ranged1d::ValueFormatter;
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
        }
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
                // The SVG backend writes text as text, but plotters still
                // measures it with the registered font to lay out labels.
                register_font_once()?;
                let root = SVGBackend::new(&path, self.size).into_drawing_area();
                self.draw(&root).map_err(|e| draw_error(&path, e))?;
                root.present().map_err(|e| draw_error(&path, e))?;
            }
        }
        Ok(path)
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

fn draw_2d<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    series: &[Series],
    equal_aspect: bool,
    log_x: bool,
    log_y: bool,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let points = || series.iter().flat_map(|s| s.paths.iter().flatten());
    let (mut x0, mut x1) = padded_range(points().map(|p| p.0));
    let (mut y0, mut y1) = padded_range(points().map(|p| p.1));
    if equal_aspect {
        // Widen the narrower range so that one unit has the same length on
        // both axes (plot area roughly = panel minus margins).
        let (w, h) = area.dim_in_pixel();
        let (pw, ph) = (
            w.saturating_sub(90).max(1) as f64,
            h.saturating_sub(90).max(1) as f64,
        );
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
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(&panel.title, ("sans-serif", 18))
        .margin(8)
        .x_label_area_size(42)
        .y_label_area_size(64);
    match (log_x, log_y) {
        (false, false) => finish_2d(builder.build_cartesian_2d(x0..x1, y0..y1)?, panel, series),
        (false, true) => finish_2d(
            builder.build_cartesian_2d(x0..x1, (y0..y1).log_scale())?,
            panel,
            series,
        ),
        (true, false) => finish_2d(
            builder.build_cartesian_2d((x0..x1).log_scale(), y0..y1)?,
            panel,
            series,
        ),
        (true, true) => finish_2d(
            builder.build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())?,
            panel,
            series,
        ),
    }
}

/// A tick label: at most four significant digits, no trailing zeros.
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

fn finish_2d<'a, DB, X, Y>(
    mut chart: ChartContext<'a, DB, Cartesian2d<X, Y>>,
    panel: &Panel,
    series: &[Series],
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    chart
        .configure_mesh()
        .light_line_style(WHITE.mix(0.0))
        .bold_line_style(BLACK.mix(0.12))
        .x_label_formatter(&|v| tick_label(*v))
        .y_label_formatter(&|v| tick_label(*v))
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 15))
        .draw()?;
    for s in series {
        draw_series_2d(&mut chart, s)?;
    }
    legend(&mut chart)
}

fn legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.5))
        .label_font(("sans-serif", 13))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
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
    let mut first = true;
    for path in &s.paths {
        let anno = match s.style {
            LineStyle::Solid => chart.draw_series(LineSeries::new(path.iter().copied(), stroke))?,
            LineStyle::Dashed | LineStyle::Dotted => {
                let (size, gap) = dash_for(s.style);
                chart.draw_series(DashedLineSeries::new(
                    path.iter().copied(),
                    size,
                    gap,
                    stroke,
                ))?
            }
            LineStyle::Points => {
                chart.draw_series(path.iter().map(|&p| Circle::new(p, 2, color.filled())))?
            }
        };
        if std::mem::take(&mut first) {
            label_series(anno, &s.label, s.style, color);
        }
    }
    Ok(())
}

/// The legend sample of a style, relative to the legend anchor: up to four
/// line segments drawn the way the series is (solid, dashed, dotted) and the
/// radius of a dot (0: none).
fn legend_parts(style: LineStyle) -> ([Vec<(i32, i32)>; 4], u32) {
    let seg = |a: i32, b: i32| vec![(a, 0), (b, 0)];
    match style {
        LineStyle::Solid => ([seg(0, 24), vec![], vec![], vec![]], 0),
        LineStyle::Dashed => ([seg(0, 10), seg(15, 25), vec![], vec![]], 0),
        LineStyle::Dotted => ([seg(0, 2), seg(7, 9), seg(14, 16), seg(21, 23)], 0),
        LineStyle::Points => ([vec![], vec![], vec![], vec![]], 3),
    }
}

/// Attaches `label` with a legend sample of `style` to a drawn series.
fn label_series<'a, DB: DrawingBackend + 'a>(
    anno: &mut SeriesAnno<'a, DB>,
    label: &str,
    style: LineStyle,
    color: RGBColor,
) {
    let ([a, b, c, d], radius) = legend_parts(style);
    let stroke = color.stroke_width(2);
    let dot = if radius > 0 {
        color.filled()
    } else {
        color.mix(0.0).filled()
    };
    anno.label(label).legend(move |(x, y)| {
        EmptyElement::at((x, y))
            + PathElement::new(a.clone(), stroke)
            + PathElement::new(b.clone(), stroke)
            + PathElement::new(c.clone(), stroke)
            + PathElement::new(d.clone(), stroke)
            + Circle::new((12, 0), radius, dot)
    });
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
    let caption = format!(
        "{} (axes: {}, {}, vertical {})",
        panel.title, panel.x_label, panel.y_label, z_label
    );
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 16))
        .margin(10)
        .build_cartesian_3d(x0..x1, z0..z1, y0..y1)?;
    chart.with_projection(|mut p| {
        p.yaw = 0.6;
        p.pitch = 0.35;
        p.scale = 0.85;
        p.into_matrix()
    });
    chart
        .configure_axes()
        .label_style(("sans-serif", 12))
        .light_grid_style(BLACK.mix(0.08))
        .max_light_lines(3)
        .draw()?;
    for s in series {
        let color = rgb(s.color);
        let stroke = color.stroke_width(2);
        let pts: Vec<(f64, f64, f64)> = s.points.iter().map(|&(x, y, z)| (x, z, y)).collect();
        let anno = match s.style {
            LineStyle::Solid => chart.draw_series(LineSeries::new(pts, stroke))?,
            LineStyle::Dashed | LineStyle::Dotted => {
                let (size, gap) = dash_for(s.style);
                chart.draw_series(DashedLineSeries::new(pts, size, gap, stroke))?
            }
            LineStyle::Points => {
                chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 2, color.filled())))?
            }
        };
        label_series(anno, &s.label, s.style, color);
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.5))
        .label_font(("sans-serif", 13))
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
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
