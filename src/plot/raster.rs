//! SVG to PNG: resvg parses the figure's SVG, shapes its text with the
//! embedded DejaVu Sans (every family the SVG names resolves to it; no
//! system font is consulted) and rasterises it onto a white canvas, which
//! tiny-skia encodes as PNG. The output depends on the SVG text only.

use resvg::usvg::{self, FontData, FontKey, FontResolver};

/// A font resolver that knows one face: DejaVu Sans, from memory.
struct DejaVuOnly;

impl FontResolver for DejaVuOnly {
    fn select_font(&self, _: &usvg::Font) -> Option<FontKey> {
        Some(FontKey(0))
    }

    fn select_fallback(&self, _: char, _: &usvg::Font, _: &[FontKey]) -> Option<FontKey> {
        // One face only: a character it lacks is not drawn.
        None
    }

    fn load(&self, key: FontKey) -> Option<FontData> {
        (key == FontKey(0)).then(|| FontData::new(dejavu::sans::regular(), 0))
    }
}

/// The PNG of `svg` (its own pixel size, white background).
pub(super) fn svg_to_png(svg: &str) -> Result<Vec<u8>, String> {
    let options = usvg::Options {
        font_family: "DejaVu Sans".into(),
        ..usvg::Options::default()
    };
    let resolvers = usvg::Resolvers {
        font: &DejaVuOnly,
        ..usvg::Resolvers::default()
    };
    let tree = usvg::Tree::from_str(svg, &options, &resolvers)
        .map_err(|e| format!("the figure's SVG does not parse: {e}"))?;
    let size = tree.size().to_int_size();
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| format!("empty figure size {}x{}", size.width(), size.height()))?;
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::identity(),
        &mut pixmap.as_mut(),
    );
    pixmap
        .encode_png()
        .map_err(|e| format!("PNG encoding failed: {e}"))
}
