//! Pictures as PNG, for documents that take no SVG: each rendered from its SVG text by resvg, its
//! text in the system's fonts.

use resvg::usvg::fontdb::Database;
use resvg::{tiny_skia, usvg};
use std::fmt;
use std::sync::{Arc, LazyLock};

/// PNG pixels per displayed pixel of a picture: twice its size, sharp on a printed page.
pub const PNG_SCALE: f32 = 2.0;

/// The families tried, in this order, for the pictures' `sans-serif` text (fontdb's own choice,
/// Arial, is missing from most Linux systems).
const SANS_SERIF: [&str; 5] = ["DejaVu Sans", "Liberation Sans", "Arial", "Helvetica", "Noto Sans"];

/// The system's fonts, loaded once, with the first of [`SANS_SERIF`] found as `sans-serif`, or else
/// any family the system has (usvg would otherwise try Arial and Times New Roman, and draw no text
/// where neither is installed).
static FONTS: LazyLock<Arc<Database>> = LazyLock::new(|| {
    let mut fonts = Database::new();
    fonts.load_system_fonts();
    let families: Vec<String> =
        fonts.faces().flat_map(|face| face.families.iter().map(|(name, _)| name.clone())).collect();
    let chosen = SANS_SERIF.into_iter().find(|wanted| families.iter().any(|f| f == wanted));
    if let Some(family) = chosen.map(str::to_string).or_else(|| families.first().cloned()) {
        fonts.set_sans_serif_family(family);
    }
    Arc::new(fonts)
});

/// Why a picture has no PNG.
#[derive(Debug, Clone, PartialEq)]
pub enum PngError {
    /// The system has no font: no picture's text could be drawn, and a picture without its labels
    /// would mislead.
    NoFonts,
    /// This picture cannot be rendered, for the reason given.
    Failed(String),
}

impl fmt::Display for PngError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PngError::NoFonts => f.write_str(
                "no font on this system to draw the pictures' text (install one, e.g. Debian's fonts-dejavu-core)",
            ),
            PngError::Failed(reason) => f.write_str(reason),
        }
    }
}

/// The picture `svg` as a PNG of `scale` pixels per displayed pixel (its width and height), on white.
///
/// Refused, with the reason, when the scale is not a positive number, when the system has no font
/// for the text, or when the SVG does not parse.
pub fn png_of_svg(svg: &str, scale: f32) -> Result<Vec<u8>, PngError> {
    if !(scale.is_finite() && scale > 0.0) {
        return Err(PngError::Failed(format!("a PNG scale of {scale} pixels per pixel")));
    }
    if FONTS.is_empty() {
        return Err(PngError::NoFonts);
    }
    let failed = |reason: String| PngError::Failed(reason);
    let options = usvg::Options { fontdb: FONTS.clone(), ..usvg::Options::default() };
    let tree =
        usvg::Tree::from_str(svg, &options).map_err(|e| failed(format!("the SVG does not parse: {e}")))?;
    let size = tree.size();
    let (width, height) = ((size.width() * scale).ceil() as u32, (size.height() * scale).ceil() as u32);
    let mut pixmap = tiny_skia::Pixmap::new(width, height)
        .ok_or_else(|| failed(format!("a PNG of {width} × {height} pixels cannot be allocated")))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(&tree, tiny_skia::Transform::from_scale(scale, scale), &mut pixmap.as_mut());
    pixmap.encode_png().map_err(|e| failed(format!("PNG encoding failed: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The PNG's size is the SVG's displayed size times the scale, whatever its viewBox, and its
    /// shapes and text are drawn where the SVG puts them.
    #[test]
    fn a_png_is_the_svg_at_its_displayed_size_times_the_scale() {
        // A 100 × 50 picture over a 400 × 200 viewBox (a supersampled canvas): a black bar in its
        // left half and a word in its right half.
        let svg = r##"<svg width="100" height="50" viewBox="0 0 400 200" xmlns="http://www.w3.org/2000/svg">
            <rect x="0" y="0" width="200" height="200" fill="#000000"/>
            <text x="220" y="120" font-family="sans-serif" font-size="80">Hz</text></svg>"##;
        let png = png_of_svg(svg, 2.0).unwrap();
        let image = tiny_skia::Pixmap::decode_png(&png).unwrap();
        assert_eq!((image.width(), image.height()), (200, 100));
        let dark = |x0: u32, x1: u32| {
            (0..image.height())
                .flat_map(|y| (x0..x1).map(move |x| (x, y)))
                .filter(|&(x, y)| image.pixel(x, y).is_some_and(|p| p.red() < 128))
                .count()
        };
        assert_eq!(dark(0, 100), 100 * 100, "the bar fills the left half");
        let text = dark(100, 200);
        assert!(text > 100 && text < 100 * 100 / 2, "the word's glyphs: {text} dark pixels");
    }

    #[test]
    fn a_bad_svg_or_scale_is_refused_with_the_reason() {
        assert!(png_of_svg("<svg", 2.0).unwrap_err().to_string().contains("does not parse"));
        let svg = r#"<svg width="10" height="10" xmlns="http://www.w3.org/2000/svg"/>"#;
        assert!(png_of_svg(svg, f32::NAN).unwrap_err().to_string().contains("scale"));
    }
}
