//! Tooltips on the meaningful marks of a chart (peaks, map runs, root-locus
//! points): collected while drawing, in pixels of the chart, then written
//! into the SVG as invisible shapes with a `<title>` (a browser shows it on
//! hover, no JavaScript) and into the report's image maps for PNG charts.

use std::fmt::Write as _;

/// Most tooltips one chart carries; marks beyond are drawn without one
/// (drawing functions thin their marks to well below this).
pub(crate) const MAX_TIPS: usize = 2500;

/// The area a tooltip answers to, px of the chart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Shape {
    /// A circle around (x, y) of radius r.
    Circle { x: i32, y: i32, r: i32 },
    /// A rectangle from (x0, y0) to (x1, y1).
    Rect { x0: i32, y0: i32, x1: i32, y1: i32 },
}

/// One tooltip: an area and its text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Tip {
    pub shape: Shape,
    pub text: String,
}

/// The tooltips of one chart, in drawing order.
#[derive(Debug, Default)]
pub(crate) struct Tips {
    items: Vec<Tip>,
}

impl Tips {
    /// A tooltip over the circle around `at` of radius `r` px (at least 4).
    pub fn circle(&mut self, at: (i32, i32), r: i32, text: String) {
        self.push(Shape::Circle { x: at.0, y: at.1, r: r.max(4) }, text);
    }

    /// A tooltip over the rectangle between two corners, px.
    pub fn rect(&mut self, a: (i32, i32), b: (i32, i32), text: String) {
        let (x0, x1) = (a.0.min(b.0), a.0.max(b.0));
        let (y0, y1) = (a.1.min(b.1), a.1.max(b.1));
        self.push(Shape::Rect { x0, y0, x1: x1.max(x0 + 1), y1: y1.max(y0 + 1) }, text);
    }

    fn push(&mut self, shape: Shape, text: String) {
        if self.items.len() < MAX_TIPS {
            self.items.push(Tip { shape, text });
        }
    }

    /// The tooltips collected.
    pub fn into_vec(self) -> Vec<Tip> {
        self.items
    }
}

/// `text` escaped for XML and HTML attribute and element content.
pub(crate) fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

/// `svg` with `tips` as a last group of transparent shapes, each with its
/// `<title>`, just before `</svg>` (on top of everything drawn).
pub(crate) fn into_svg(mut svg: String, tips: &[Tip]) -> String {
    if tips.is_empty() {
        return svg;
    }
    let Some(end) = svg.rfind("</svg>") else { return svg };
    let mut group = String::from("<g class=\"tips\" fill=\"#000\" fill-opacity=\"0\">\n");
    for tip in tips {
        let title = escape(&tip.text);
        let _ = match tip.shape {
            Shape::Circle { x, y, r } => {
                writeln!(group, "<circle cx=\"{x}\" cy=\"{y}\" r=\"{r}\"><title>{title}</title></circle>")
            }
            Shape::Rect { x0, y0, x1, y1 } => writeln!(
                group,
                "<rect x=\"{x0}\" y=\"{y0}\" width=\"{}\" height=\"{}\"><title>{title}</title></rect>",
                x1 - x0,
                y1 - y0
            ),
        };
    }
    group.push_str("</g>\n");
    svg.insert_str(end, &group);
    svg
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tips_go_last_and_are_escaped() {
        let mut tips = Tips::default();
        tips.circle((10, 20), 2, "n = 5 <anti-phase> & more".into());
        tips.rect((30, 40), (10, 50), "run".into());
        let svg = into_svg("<svg><rect/></svg>\n".into(), &tips.into_vec());
        assert!(svg.starts_with("<svg><rect/><g class=\"tips\""), "{svg}");
        assert!(svg.contains(
            "<circle cx=\"10\" cy=\"20\" r=\"4\"><title>n = 5 &lt;anti-phase&gt; &amp; more</title>"
        ));
        assert!(svg.contains("<rect x=\"10\" y=\"40\" width=\"20\" height=\"10\"><title>run</title></rect>"));
        assert!(svg.ends_with("</g>\n</svg>\n"));
    }

    #[test]
    fn tips_are_bounded() {
        let mut tips = Tips::default();
        for k in 0..2 * MAX_TIPS {
            tips.circle((0, 0), 5, k.to_string());
        }
        assert_eq!(tips.into_vec().len(), MAX_TIPS);
    }
}
