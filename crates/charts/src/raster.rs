//! The PNG backend: plotters' bitmap backend with text drawn by this crate.
//!
//! plotters 0.3.7 places each glyph of its ab_glyph text at the integer pen
//! position without the glyph's left side bearing, so narrow glyphs sit too
//! far left ("41 4.4 Hz"). [`Raster`] delegates every shape to the bitmap
//! backend and lays text out itself: fractional pen positions, bearings and
//! kerning, at the em size and baselines of the SVG backend (font-size =
//! size/1.24; baseline 0.76 em below a top anchor, 0.5 ex below a centre,
//! 0.5 ex above a bottom), so PNG and SVG charts look alike.

use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
use plotters::prelude::BitMapBackend;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};

use crate::font::DEJAVU_SANS;

/// The embedded font, parsed once; None if it cannot be (a test rules that out).
fn font() -> Option<&'static FontRef<'static>> {
    static FONT: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(DEJAVU_SANS).ok()).as_ref()
}

/// Methods of [`DrawingBackend`] passed on to the bitmap backend unchanged.
macro_rules! delegate {
    ($(fn $name:ident $(<$($generic:ident: $bound:path),*>)? (&mut self $(, $arg:ident: $ty:ty)*);)*) => {
        $(fn $name $(<$($generic: $bound),*>)? (&mut self $(, $arg: $ty)*) -> Result<(), Error<'a>> {
            self.0.$name($($arg),*)
        })*
    };
}

/// plotters' bitmap backend, with [`Raster::draw_text`] replaced.
pub(crate) struct Raster<'a>(pub BitMapBackend<'a>);

type Error<'a> = DrawingErrorKind<<BitMapBackend<'a> as DrawingBackend>::ErrorType>;

impl<'a> DrawingBackend for Raster<'a> {
    type ErrorType = <BitMapBackend<'a> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.0.get_size()
    }

    delegate! {
        fn ensure_prepared(&mut self);
        fn present(&mut self);
        fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor);
        fn draw_line<S: BackendStyle>(&mut self, from: BackendCoord, to: BackendCoord, style: &S);
        fn draw_rect<S: BackendStyle>(&mut self, a: BackendCoord, b: BackendCoord, style: &S, fill: bool);
        fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(&mut self, path: I, style: &S);
        fn draw_circle<S: BackendStyle>(&mut self, centre: BackendCoord, r: u32, style: &S, fill: bool);
        fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(&mut self, vert: I, style: &S);
        fn blit_bitmap(&mut self, pos: BackendCoord, size: (u32, u32), src: &[u8]);
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), Error<'a>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let Some(font) = font() else {
            return self.0.draw_text(text, style, pos);
        };
        let em = style.size() as f32 / 1.24;
        let units = font.units_per_em().unwrap_or(2048.0);
        let scaled = font.as_scaled(PxScale::from(em * font.height_unscaled() / units));
        let mut pen = 0.0_f32;
        let mut previous = None;
        let mut glyphs = Vec::with_capacity(text.len());
        for c in text.chars() {
            let id = font.glyph_id(c);
            if let Some(p) = previous {
                pen += scaled.kern(p, id);
            }
            glyphs.push(id.with_scale_and_position(scaled.scale(), point(pen, 0.0)));
            pen += scaled.h_advance(id);
            previous = Some(id);
        }
        let dx = match style.anchor().h_pos {
            HPos::Left => 0.0,
            HPos::Center => -pen / 2.0,
            HPos::Right => -pen,
        };
        let half_ex = 0.5 * 0.547 * em;
        let baseline = match style.anchor().v_pos {
            VPos::Top => 0.76 * em,
            VPos::Center => half_ex,
            VPos::Bottom => -half_ex,
        };
        let transform = style.transform();
        let (width, height) = self.0.get_size();
        for glyph in glyphs {
            let Some(outline) = scaled.outline_glyph(glyph) else { continue };
            let bounds = outline.px_bounds();
            let (x0, y0) = ((bounds.min.x + dx).round() as i32, (bounds.min.y + baseline).round() as i32);
            let mut result = Ok(());
            outline.draw(|x, y, coverage| {
                if result.is_err() || coverage <= 0.0 {
                    return;
                }
                let (x, y) = transform.transform(x0 + x as i32, y0 + y as i32);
                let (x, y) = (pos.0 + x, pos.1 + y);
                if x >= 0 && y >= 0 && (x as u32) < width && (y as u32) < height {
                    let alpha = color.alpha * f64::from(coverage.min(1.0));
                    result = self.0.draw_pixel((x, y), BackendColor { alpha, rgb: color.rgb });
                }
            });
            result?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_embedded_font_parses() {
        assert!(super::font().is_some());
    }
}
