//! The legend: its entries and size, where it goes (the emptiest corner of
//! the plot, in units of the plot area), and how each style is sampled in it.

use super::*;

/// Font sizes as given to plotters, which draws text at 1/1.24 of them
/// (so 15 is 12.1 px in the SVG): the figure title, panel titles, tick
/// labels, axis names, legend text and point labels.
pub(super) const TITLE_FONT: u32 = 26;
pub(super) const CAPTION_FONT: u32 = 19;
pub(super) const TICK_FONT: u32 = 15;
pub(super) const AXIS_FONT: u32 = 16;
pub(super) const LEGEND_FONT: u32 = 15;
/// Height of one legend row (px).
pub(super) const LEGEND_ROW: i32 = 20;

/// The pixel size of text as plotters draws it at `font`.
pub(super) fn font_px(font: u32) -> f64 {
    font as f64 / 1.24
}

/// An upper estimate of the width of `text` at `font` (px): DejaVu Sans
/// averages about 0.55 em per character and its digits and capitals reach
/// 0.64 to 0.77 em, so 0.66 em per character bounds ordinary labels.
pub(super) fn text_width(text: &str, font: u32) -> i32 {
    (text.chars().count() as f64 * font_px(font) * 0.66).ceil() as i32
}

/// The legend entries of a panel: series with a non-empty label.
pub(super) fn legend_entries<'a>(
    items: impl Iterator<Item = (&'a str, LineStyle, (u8, u8, u8))>,
) -> Vec<(&'a str, LineStyle, (u8, u8, u8))> {
    items.filter(|e| !e.0.is_empty()).collect()
}

/// Pixel size of a legend box: the widest label (upper estimate), the
/// sample and a margin.
pub(super) fn legend_size(entries: &[(&str, LineStyle, (u8, u8, u8))]) -> (i32, i32) {
    let widest = entries
        .iter()
        .map(|e| text_width(e.0, LEGEND_FONT))
        .max()
        .unwrap_or(0);
    (widest + 50, entries.len() as i32 * LEGEND_ROW + 10)
}

/// Draws a legend box with its top-left corner at `origin` (pixels of
/// `area`): a sample of each style and the label.
pub(super) fn draw_legend<DB: DrawingBackend>(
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
        match style {
            LineStyle::Rings => area.draw(&Circle::new((x + 20, cy), 7, stroke))?,
            LineStyle::Triangles => {
                area.draw(&TriangleMarker::new((x + 20, cy), MARKER, color.filled()))?
            }
            LineStyle::Squares => area.draw(&square((x + 20, cy), color))?,
            LineStyle::Diamonds => area.draw(&diamond((x + 20, cy), color))?,
            _ => {}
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
pub(super) struct Unit {
    lo: f64,
    hi: f64,
    log: bool,
}

impl Unit {
    pub(super) fn new(lo: f64, hi: f64, log: bool) -> Self {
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
pub(super) fn unit_points(series: &[Series], ux: Unit, uy: Unit) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for s in series {
        for path in &s.paths {
            let mapped: Vec<(f64, f64)> = path
                .iter()
                .map(|&(x, y)| (ux.map(x), uy.map(y)))
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect();
            let joined = s.style.joined();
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
pub(super) const CORNERS: [(bool, bool); 4] =
    [(true, true), (false, true), (true, false), (false, false)];

/// How many of `points` (unit square) a box of `size` (unit square
/// fractions, with a small margin) in `corner` covers.
pub(super) fn covered(
    points: &[(f64, f64)],
    size: (f64, f64),
    (right, top): (bool, bool),
) -> usize {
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
pub(super) fn emptiest_corner(points: &[(f64, f64)], size: (f64, f64)) -> ((bool, bool), usize) {
    CORNERS
        .iter()
        .map(|&c| (c, covered(points, size, c)))
        .min_by_key(|&(_, n)| n)
        .unwrap_or(((true, true), 0))
}

/// The legend sample of a style, relative to the sample's left end: up to
/// four line segments drawn the way the series is (solid, dashed, dotted),
/// the radius of a dot (0: none) and whether a cross is drawn.
pub(super) fn legend_parts(style: LineStyle) -> ([Vec<(i32, i32)>; 4], u32, bool) {
    let seg = |a: i32, b: i32| vec![(a, 0), (b, 0)];
    let none = || [vec![], vec![], vec![], vec![]];
    match style {
        LineStyle::Solid => ([seg(0, 24), vec![], vec![], vec![]], 0, false),
        LineStyle::SolidPoints => ([seg(0, 24), vec![], vec![], vec![]], 4, false),
        LineStyle::Dashed => ([seg(0, 10), seg(15, 25), vec![], vec![]], 0, false),
        LineStyle::LongDashed => ([seg(0, 15), seg(19, 25), vec![], vec![]], 0, false),
        LineStyle::DashDot => ([seg(0, 9), seg(12, 14), seg(17, 25), vec![]], 0, false),
        LineStyle::Dotted => ([seg(0, 2), seg(7, 9), seg(14, 16), seg(21, 23)], 0, false),
        LineStyle::Points => (none(), 3, false),
        LineStyle::Crosses => (none(), 0, true),
        LineStyle::Discs => (none(), 5, false),
        LineStyle::Rings | LineStyle::Triangles | LineStyle::Squares | LineStyle::Diamonds => {
            (none(), 0, false)
        }
    }
}

/// Half-size of the triangle, square and diamond markers (px).
pub(super) const MARKER: i32 = 6;

/// A filled square marker centred at `(x, y)` (pixels).
pub(super) fn square((x, y): (i32, i32), color: RGBColor) -> Rectangle<(i32, i32)> {
    let r = MARKER - 1;
    Rectangle::new([(x - r, y - r), (x + r, y + r)], color.filled())
}

/// An open diamond marker centred at `(x, y)` (pixels).
pub(super) fn diamond((x, y): (i32, i32), color: RGBColor) -> PathElement<(i32, i32)> {
    let r = MARKER + 1;
    PathElement::new(
        vec![(x, y - r), (x + r, y), (x, y + r), (x - r, y), (x, y - r)],
        color.stroke_width(2),
    )
}
