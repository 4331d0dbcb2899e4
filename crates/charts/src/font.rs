//! The embedded font: DejaVu Sans 2.37 (Bitstream Vera license,
//! fonts/LICENSE-DejaVu.txt), registered with plotters' ab_glyph support so
//! that text is measured and rasterised without any system font library.

use std::sync::OnceLock;

use plotters::style::FontStyle;

/// The font family every chart uses. Text in the PNG charts is drawn with the
/// embedded DejaVu Sans; the SVG charts name this CSS family list, so a
/// viewer draws DejaVu Sans where it has it and the metrically close Verdana
/// or its default sans-serif font otherwise.
pub const FONT_FAMILY: &str = "DejaVu Sans, Verdana, sans-serif";

/// DejaVu Sans 2.37, as distributed (fonts/DejaVuSans.ttf).
pub(crate) static DEJAVU_SANS: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

/// Registers the embedded font under [`FONT_FAMILY`] (once per process).
/// Returns false if the font cannot be parsed, which a test rules out.
pub(crate) fn register() -> bool {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    *REGISTERED
        .get_or_init(|| plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, DEJAVU_SANS).is_ok())
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_embedded_font_registers() {
        assert!(super::register());
        assert!(super::register());
    }
}
