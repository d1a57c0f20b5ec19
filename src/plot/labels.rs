//! Point labels: each text goes beside its point, at the nearest free
//! place of a fixed search order (right, left, then farther up and down,
//! with a thin leader line when it had to move away), so that no label
//! overlaps another, covers a marker or lies along a horizontal line when
//! there is room.

use super::*;

/// A box in pixels: left, top, right, bottom.
type Box = (i32, i32, i32, i32);

fn overlap(a: Box, b: Box) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}

/// Offsets of a label's top-left corner from its point, nearest first,
/// for a label `w` x `h` pixels; the flag says whether a leader line is
/// needed.
fn candidates(w: i32, h: i32) -> Vec<(i32, i32, bool)> {
    let mut out = Vec::new();
    let step = h + 2;
    for k in 0..=12 {
        let shifts: Vec<i32> = if k == 0 {
            vec![0]
        } else {
            vec![-k * step, k * step]
        };
        for t in shifts {
            let far = t.abs() > step;
            out.push((11, t - h / 2, far));
            out.push((-11 - w, t - h / 2, far));
        }
        if k == 1 {
            out.push((-w / 2, -h - 8, false));
            out.push((-w / 2, 8, false));
        }
    }
    out
}

/// Draws each point label beside its point (see the module doc).
pub(super) fn draw_point_labels<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    labels: &[PointLabel],
    series: &[Series],
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let reach = |s: &Series| if s.style == LineStyle::Rings { 10 } else { 6 };
    let markers: Vec<Box> = series
        .iter()
        .filter(|s| !s.style.joined())
        .flat_map(|s| s.paths.iter().flatten().map(move |p| (p, reach(s))))
        .chain(labels.iter().map(|l| (&l.at, 6)))
        .map(|(p, r)| {
            let (x, y) = chart.backend_coord(p);
            (x - r, y - r, x + r, y + r)
        })
        .collect();
    // Horizontal lines (a budget, a staircase's treads) are obstacles too,
    // so that no label is struck through along its length; a vertical line
    // crosses a label beside its point at most once and is allowed.
    let treads: Vec<Box> = series
        .iter()
        .filter(|s| s.style.joined())
        .flat_map(|s| s.paths.iter())
        .flat_map(|path| {
            let px: Vec<(i32, i32)> = path.iter().map(|p| chart.backend_coord(p)).collect();
            px.windows(2)
                .filter(|w| (w[0].1 - w[1].1).abs() <= 1)
                .map(|w| {
                    (
                        w[0].0.min(w[1].0),
                        w[0].1 - 2,
                        w[0].0.max(w[1].0),
                        w[0].1 + 2,
                    )
                })
                .collect::<Vec<_>>()
        })
        .collect();
    let markers: Vec<Box> = markers.into_iter().chain(treads).collect();
    let h = font_px(LEGEND_FONT).ceil() as i32 + 2;
    let mut placed: Vec<Box> = Vec::new();
    for l in labels {
        let (px, py) = chart.backend_coord(&l.at);
        let w = text_width(&l.text, LEGEND_FONT);
        let boxed = |(dx, dy): (i32, i32)| (px + dx, py + dy, px + dx + w, py + dy + h);
        let inside = |b: Box| xr.start <= b.0 && b.2 < xr.end && yr.start <= b.1 && b.3 < yr.end;
        let free_of_labels = |b: Box| !placed.iter().any(|q| overlap(b, *q));
        let free_of_markers = |b: Box| !markers.iter().any(|q| overlap(b, *q));
        let all = candidates(w, h);
        let pick = all
            .iter()
            .find(|c| {
                let b = boxed((c.0, c.1));
                inside(b) && free_of_labels(b) && free_of_markers(b)
            })
            .or_else(|| {
                all.iter().find(|c| {
                    let b = boxed((c.0, c.1));
                    inside(b) && free_of_labels(b)
                })
            })
            .or_else(|| all.iter().find(|c| inside(boxed((c.0, c.1)))))
            .copied()
            .unwrap_or(all[0]);
        let (dx, dy, leader) = pick;
        placed.push(boxed((dx, dy)));
        let plain = chart.plotting_area().strip_coord_spec();
        let origin = (px - xr.start, py - yr.start);
        if leader {
            let end_x = if dx > 0 { dx } else { dx + w };
            plain.draw(&PathElement::new(
                vec![origin, (origin.0 + end_x, origin.1 + dy + h / 2)],
                rgb(l.color).mix(0.6).stroke_width(1),
            ))?;
        }
        plain.draw(&Text::new(
            l.text.clone(),
            (origin.0 + dx, origin.1 + dy),
            ("sans-serif", LEGEND_FONT).into_font().color(&rgb(l.color)),
        ))?;
    }
    Ok(())
}
