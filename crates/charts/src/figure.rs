//! A chart ready to render, and its rendering to SVG and PNG bytes.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::{
    BitMapBackend, DrawingArea, DrawingAreaErrorKind, DrawingBackend, IntoDrawingArea, SVGBackend,
};

use crate::ChartError;
use crate::figures::Kind;
use crate::raster::Raster;
use crate::tips::{Tip, Tips};

/// Output format of a chart.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// Scalable vector graphics; text as `<text>` in [`crate::FONT_FAMILY`].
    Svg,
    /// 8-bit RGB PNG, text rasterised with the embedded font.
    Png,
}

impl Format {
    /// File extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Svg => "svg",
            Format::Png => "png",
        }
    }
}

/// Size of a chart in pixels (SVG user units; PNG pixels).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Size {
    /// Width, px.
    pub width: u32,
    /// Height, px.
    pub height: u32,
}

impl Size {
    /// The report size: 1000 × 640 px, a printed page's text width at
    /// about 150 dpi, every text at least 14 px.
    pub const REPORT: Size = Size { width: 1000, height: 640 };
}

/// One chart: what it shows, and how to draw it.
pub struct Figure<'a> {
    pub(crate) name: String,
    pub(crate) title: String,
    pub(crate) caption: String,
    pub(crate) size: Size,
    pub(crate) kind: Kind<'a>,
}

impl Figure<'_> {
    /// Stable file name without extension, e.g. `fig6-growth`, suffixed by
    /// a branch selection (`fig6-growth-anti-phase`), so that variants
    /// never overwrite each other.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Title drawn above the chart.
    pub fn title(&self) -> &str {
        &self.title
    }

    /// One paragraph saying what the chart shows, for reports.
    pub fn caption(&self) -> &str {
        &self.caption
    }

    /// Size in pixels.
    pub fn size(&self) -> Size {
        self.size
    }

    /// The same chart at another size (text scales with the width).
    pub fn with_size(mut self, size: Size) -> Self {
        self.size = size;
        self
    }

    /// Renders the chart: SVG text (with a `<title>` tooltip on each
    /// meaningful mark) or PNG bytes.
    pub fn render(&self, format: Format) -> Result<Vec<u8>, ChartError> {
        self.render_with_tips(format).map(|(bytes, _)| bytes)
    }

    /// Renders the chart, and returns the tooltips of its marks (px of the
    /// chart), for the report's image maps.
    pub(crate) fn render_with_tips(&self, format: Format) -> Result<(Vec<u8>, Vec<Tip>), ChartError> {
        if !crate::font::register() {
            return Err(self.error("the embedded font cannot be parsed".to_owned()));
        }
        let dims = (self.size.width, self.size.height);
        let mut tips = Tips::default();
        match format {
            Format::Svg => {
                let mut text = String::new();
                {
                    let root = SVGBackend::with_string(&mut text, dims).into_drawing_area();
                    self.draw_on(&root, &mut tips)?;
                }
                let tips = tips.into_vec();
                Ok((crate::tips::into_svg(text, &tips).into_bytes(), tips))
            }
            Format::Png => {
                let mut pixels = vec![0u8; 3 * dims.0 as usize * dims.1 as usize];
                {
                    let root = Raster(BitMapBackend::with_buffer(&mut pixels, dims)).into_drawing_area();
                    self.draw_on(&root, &mut tips)?;
                }
                let png = encode_png(&pixels, dims).map_err(|e| self.error(format!("PNG encoding: {e}")))?;
                Ok((png, tips.into_vec()))
            }
        }
    }

    /// Renders the chart into `dir/<name>.<extension>` (atomically) and
    /// returns the path.
    pub fn write(&self, dir: &Path, format: Format) -> Result<PathBuf, ChartError> {
        let bytes = self.render(format)?;
        let path = dir.join(format!("{}.{}", self.name, format.extension()));
        judder_io::atomic_write(&path, &bytes)?;
        Ok(path)
    }

    fn draw_on<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        tips: &mut Tips,
    ) -> Result<(), ChartError> {
        self.kind
            .draw(root, &self.title, tips)
            .and_then(|()| root.present().map_err(DrawError::from))
            .map_err(|e| self.error(e.0))
    }

    fn error(&self, message: String) -> ChartError {
        ChartError::Draw { chart: self.name.clone(), message }
    }
}

/// A drawing failure, as the plotting library words it.
#[derive(Debug)]
pub(crate) struct DrawError(pub String);

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for DrawError {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        DrawError(e.to_string())
    }
}

/// Result of the drawing functions.
pub(crate) type DrawResult = Result<(), DrawError>;

fn encode_png(rgb: &[u8], (width, height): (u32, u32)) -> Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header()?;
        writer.write_image_data(rgb)?;
    }
    Ok(out)
}
