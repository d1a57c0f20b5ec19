//! Drawing a panel with plotters: the ranges, the 2-D chart (its mesh,
//! series, point labels and legend placed inside or outside), the 3-D chart.

use super::*;

pub(super) fn rgb((r, g, b): (u8, u8, u8)) -> RGBColor {
    RGBColor(r, g, b)
}

/// The smallest and largest finite value, widened when degenerate and
/// padded by 4 %.
pub(super) fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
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

/// How far a log axis reaches past its data, as a factor each way (a
/// sixteenth of a decade: the markers at the ends stay whole).
pub(super) const LOG_PAD: f64 = 1.155;

/// The positive range of `values`, widened by [`LOG_PAD`] each way.
pub(super) fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && *v > 0.0) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo.is_finite() {
        (lo / LOG_PAD, hi * LOG_PAD)
    } else {
        (1e-3, 1.0)
    }
}

/// Pixel margins of a 2-D chart: caption, x labels, y labels, margin.
pub(super) const CAPTION: i32 = 26;
pub(super) const X_LABEL_AREA: i32 = 42;
pub(super) const Y_LABEL_AREA: i32 = 64;
pub(super) const MARGIN: i32 = 8;

pub(super) fn plot_pixels(w: u32, h: u32) -> (f64, f64) {
    (
        (w as i32 - Y_LABEL_AREA - 2 * MARGIN).max(40) as f64,
        (h as i32 - X_LABEL_AREA - CAPTION - 2 * MARGIN).max(40) as f64,
    )
}

pub(super) fn draw_2d<DB: DrawingBackend>(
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
            // Every corner covers data. An equal-aspect panel puts the
            // legend at its right; a linear y axis grows at the top by at
            // most a third of the data's span (a legend of a quarter of the
            // height); otherwise the legend goes in a strip under the
            // panel, so that a log axis is not stretched by decades to
            // make room.
            let share = size.1 + 0.04;
            if equal_aspect {
                placement = Legend::Outside;
                (x0, x1, y0, y1) = ranges(w.saturating_sub(strip(Legend::Outside) as u32));
            } else if !log_y && share <= 0.25 {
                corner = (true, true);
                y1 = y0 + (y1 - y0) / (1.0 - share);
            } else {
                placement = Legend::Below;
            }
        }
    } else if placement == Legend::Outside {
        (x0, x1, y0, y1) = ranges(w.saturating_sub(strip(Legend::Outside) as u32));
    }
    let (chart_area, legend_area) = match placement {
        Legend::Outside => {
            let (a, b) = area.split_horizontally(w as i32 - strip(Legend::Outside));
            (a, Some((b, (4, CAPTION + MARGIN))))
        }
        Legend::Below => {
            let (a, b) = area.split_vertically(h as i32 - lh - 8);
            let x = (Y_LABEL_AREA + MARGIN).min((w as i32 - lw).max(0));
            (a, Some((b, (x, 2))))
        }
        _ => (area.clone(), None),
    };
    if let Some((strip_area, origin)) = &legend_area {
        draw_legend(strip_area, *origin, &entries)?;
    }
    let inside = (placement == Legend::Auto).then_some((corner, (lw, lh), &entries[..]));
    // The y label area holds the widest tick label and the axis name
    // beside it (six-character labels such as "30.030" ran into the name).
    let y_ticks = if log_y {
        log_ticks(y0, y1)
    } else {
        axis_ticks(&RangedCoordf64::from(y0..y1))
    };
    let widest = tick_labels(&y_ticks)
        .iter()
        .map(|l| text_width(l, TICK_FONT))
        .max()
        .unwrap_or(0);
    let y_label_area = Y_LABEL_AREA.max(widest + font_px(AXIS_FONT).ceil() as i32 + 18);
    let mut builder = ChartBuilder::on(&chart_area);
    builder
        .caption(&panel.title, ("sans-serif", CAPTION_FONT))
        .margin(MARGIN as u32)
        .x_label_area_size(X_LABEL_AREA as u32)
        .y_label_area_size(y_label_area as u32);
    // Log axes carry a tick in every decade they show (log_ticks), not
    // plotters' own choice, which can skip the decades below 1.
    let log_axis = |lo: f64, hi: f64| (lo..hi).log_scale().with_key_points(log_ticks(lo, hi));
    match (log_x, log_y) {
        (false, false) => finish_2d(
            builder.build_cartesian_2d(x0..x1, y0..y1)?,
            panel,
            series,
            inside,
        ),
        (false, true) => finish_2d(
            builder.build_cartesian_2d(x0..x1, log_axis(y0, y1))?,
            panel,
            series,
            inside,
        ),
        (true, false) => finish_2d(
            builder.build_cartesian_2d(log_axis(x0, x1), y0..y1)?,
            panel,
            series,
            inside,
        ),
        (true, true) => finish_2d(
            builder.build_cartesian_2d(log_axis(x0, x1), log_axis(y0, y1))?,
            panel,
            series,
            inside,
        ),
    }
}

pub(super) type InsideLegend<'e, 'a> = Option<(
    (bool, bool),
    (i32, i32),
    &'e [(&'a str, LineStyle, (u8, u8, u8))],
)>;

pub(super) fn finish_2d<'a, DB, X, Y>(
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
        .label_style(("sans-serif", TICK_FONT))
        .axis_desc_style(("sans-serif", AXIS_FONT))
        .draw()?;
    for s in series {
        draw_series_2d(&mut chart, s)?;
    }
    labels::draw_point_labels(&mut chart, &panel.point_labels, series)?;
    if let Some(((right, top), (lw, lh), entries)) = inside {
        let plain = chart.plotting_area().strip_coord_spec();
        let (pw, ph) = plain.dim_in_pixel();
        let x = if right { pw as i32 - lw - 6 } else { 6 };
        let y = if top { 6 } else { ph as i32 - lh - 6 };
        draw_legend(&plain, (x, y), entries)?;
    }
    Ok(())
}

pub(super) fn dash_for(style: LineStyle) -> (u32, u32) {
    match style {
        LineStyle::Dashed => (10, 6),
        LineStyle::LongDashed => (18, 5),
        _ => (2, 4),
    }
}

/// The pieces of a pixel polyline drawn "on" by a dash `pattern` (on,
/// off, on, off .. lengths in pixels, repeated).
pub(super) fn dash_pieces(pixels: &[(i32, i32)], pattern: &[f64]) -> Vec<Vec<(i32, i32)>> {
    let mut out = Vec::new();
    let (mut k, mut left) = (0usize, pattern[0]);
    let mut current: Vec<(i32, i32)> = pixels.first().copied().into_iter().collect();
    for w in pixels.windows(2) {
        let (a, b) = (
            (w[0].0 as f64, w[0].1 as f64),
            (w[1].0 as f64, w[1].1 as f64),
        );
        let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        let mut at = 0.0;
        while len - at > left {
            at += left;
            let t = at / len;
            let p = (
                (a.0 + t * (b.0 - a.0)).round() as i32,
                (a.1 + t * (b.1 - a.1)).round() as i32,
            );
            if k % 2 == 0 {
                current.push(p);
                out.push(std::mem::take(&mut current));
            } else {
                current = vec![p];
            }
            k += 1;
            left = pattern[k % pattern.len()];
        }
        left -= len - at;
        if k % 2 == 0 {
            current.push(w[1]);
        }
    }
    if k % 2 == 0 && current.len() > 1 {
        out.push(current);
    }
    out
}

pub(super) fn draw_series_2d<'a, DB, CT>(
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
            LineStyle::Dashed | LineStyle::LongDashed | LineStyle::Dotted => {
                let (size, gap) = dash_for(s.style);
                chart.draw_series(DashedLineSeries::new(
                    path.iter().copied(),
                    size,
                    gap,
                    stroke,
                ))?;
            }
            LineStyle::DashDot => {
                let (xr, yr) = chart.plotting_area().get_pixel_range();
                let pixels: Vec<(i32, i32)> = path
                    .iter()
                    .map(|p| {
                        let (x, y) = chart.as_coord_spec().translate(p);
                        (x - xr.start, y - yr.start)
                    })
                    .collect();
                let plain = chart.plotting_area().strip_coord_spec();
                for piece in dash_pieces(&pixels, &[10.0, 4.0, 2.0, 4.0]) {
                    plain.draw(&PathElement::new(piece, stroke))?;
                }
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
            LineStyle::Triangles => {
                chart.draw_series(
                    path.iter()
                        .map(|&p| TriangleMarker::new(p, MARKER, color.filled())),
                )?;
            }
            LineStyle::Squares => {
                chart.draw_series(
                    path.iter()
                        .map(|&p| EmptyElement::at(p) + square((0, 0), color)),
                )?;
            }
            LineStyle::Diamonds => {
                chart.draw_series(
                    path.iter()
                        .map(|&p| EmptyElement::at(p) + diamond((0, 0), color)),
                )?;
            }
        }
    }
    Ok(())
}

pub(super) fn draw_3d<'a, DB: DrawingBackend + 'a>(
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
        .caption(&panel.title, ("sans-serif", CAPTION_FONT))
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
            LineStyle::Dashed | LineStyle::LongDashed | LineStyle::DashDot | LineStyle::Dotted => {
                let (size, gap) = dash_for(s.style);
                chart.draw_series(DashedLineSeries::new(pts, size, gap, stroke))?;
            }
            _ => {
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
