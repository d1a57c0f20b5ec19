//! The figure key: a strip under the panels with one legend box for every
//! panel and lines of text (a numbered key) in columns beside it, laid out
//! so that no two texts overlap (widths are upper estimates).

use super::*;

/// Where each part of a key goes (pixels of the strip).
pub(super) struct KeyLayout {
    /// Strip height.
    pub height: i32,
    /// Top-left corner of the legend box.
    pub legend_at: (i32, i32),
    /// Top-left corner of each line of text.
    pub lines_at: Vec<(i32, i32)>,
}

/// Gap between columns and around the strip (px).
const GAP: i32 = 24;

/// Lays the key out in a strip `width` pixels wide: the legend box at the
/// left, the lines in as few rows as fit the rest of the width.
pub(super) fn layout<DB: DrawingBackend>(
    _area: &DrawingArea<DB, Shift>,
    width: i32,
    key: &FigureKey,
) -> KeyLayout {
    let entries: Vec<(&str, LineStyle, (u8, u8, u8))> = key
        .legend
        .iter()
        .map(|(l, s, c)| (l.as_str(), *s, *c))
        .collect();
    let (lw, lh) = if entries.is_empty() {
        (0, 0)
    } else {
        legend_size(&entries)
    };
    let x0 = if entries.is_empty() { 8 } else { 8 + lw + GAP };
    let available = (width - x0 - 8).max(1);
    let widths: Vec<i32> = key
        .lines
        .iter()
        .map(|l| text_width(l, LEGEND_FONT))
        .collect();
    let n = widths.len();
    let mut rows = n.max(1);
    for r in 1..=n.max(1) {
        let total: i32 = widths
            .chunks(r)
            .map(|c| c.iter().max().unwrap_or(&0) + GAP)
            .sum();
        if total - GAP <= available {
            rows = r;
            break;
        }
    }
    let mut lines_at = Vec::with_capacity(n);
    let mut x = x0;
    for column in widths.chunks(rows) {
        for (j, _) in column.iter().enumerate() {
            lines_at.push((x, 6 + j as i32 * LEGEND_ROW));
        }
        x += column.iter().max().unwrap_or(&0) + GAP;
    }
    let text_h = if n == 0 { 0 } else { rows as i32 * LEGEND_ROW };
    KeyLayout {
        height: lh.max(text_h) + 16,
        legend_at: (8, 6),
        lines_at,
    }
}

/// Draws the key into its strip.
pub(super) fn draw<DB: DrawingBackend>(
    strip: &DrawingArea<DB, Shift>,
    key: &FigureKey,
    layout: &KeyLayout,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let entries: Vec<(&str, LineStyle, (u8, u8, u8))> = key
        .legend
        .iter()
        .map(|(l, s, c)| (l.as_str(), *s, *c))
        .collect();
    draw_legend(strip, layout.legend_at, &entries)?;
    for (line, &(x, y)) in key.lines.iter().zip(&layout.lines_at) {
        strip.draw(&Text::new(
            line.clone(),
            (x, y + 5),
            ("sans-serif", LEGEND_FONT).into_font().color(&BLACK),
        ))?;
    }
    Ok(())
}
