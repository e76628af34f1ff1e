//! How series look: colours, the palette, line styles, the data series and reference
//! lines of a line plot, and the legend glyph of a style.

use plotters::prelude::*;

/// The pieces of a legend glyph: two path segments and a marker style (transparent
/// when the series has no markers), relative to the glyph's anchor.
type GlyphParts = (Vec<(i32, i32)>, Vec<(i32, i32)>, ShapeStyle);

pub(crate) fn glyph_parts(style: LineStyle, color: RGBColor) -> GlyphParts {
    let stroke = color.stroke_width(2);
    match style {
        LineStyle::Line => (vec![(0, 0), (20, 0)], Vec::new(), color.mix(0.0).filled()),
        LineStyle::Dashed => (
            vec![(0, 0), (7, 0)],
            vec![(12, 0), (19, 0)],
            color.mix(0.0).filled(),
        ),
        LineStyle::Points => (Vec::new(), Vec::new(), stroke.filled()),
    }
}

/// Draws a legend glyph anchored at `(x, y)`.
macro_rules! legend_glyph {
    ($style:expr, $color:expr, $x:expr, $y:expr) => {{
        let (a, b, marker) = $crate::plot::style::glyph_parts($style, $color);
        let stroke = $color.stroke_width(2);
        EmptyElement::at(($x, $y))
            + PathElement::new(a, stroke)
            + PathElement::new(b, stroke)
            + Circle::new((10, 0), 3, marker)
    }};
}

/// A colour, as 8-bit red, green and blue.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    pub(crate) fn to_plotters(self) -> RGBColor {
        RGBColor(self.0, self.1, self.2)
    }
}

/// The colours given, in order, to series without an explicit colour (Tableau 10).
pub const PALETTE: [Rgb; 10] = [
    Rgb(31, 119, 180),
    Rgb(255, 127, 14),
    Rgb(44, 160, 44),
    Rgb(214, 39, 40),
    Rgb(148, 103, 189),
    Rgb(140, 86, 75),
    Rgb(227, 119, 194),
    Rgb(127, 127, 127),
    Rgb(188, 189, 34),
    Rgb(23, 190, 207),
];

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum LineStyle {
    /// A solid line through the points.
    #[default]
    Line,
    /// A dashed line through the points.
    Dashed,
    /// Markers only.
    Points,
}

/// One data series of a [`LinePlot`](super::LinePlot).
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry; an empty name keeps the series out of the legend.
    pub name: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates, as many as `x`.
    pub y: Vec<f64>,
    /// Line, dashed line or markers.
    pub style: LineStyle,
    /// Colour; `None` takes the next one of [`PALETTE`].
    pub color: Option<Rgb>,
}

impl Series {
    /// A solid-line series with an automatic colour.
    pub fn new(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self {
            name: name.into(),
            x,
            y,
            style: LineStyle::Line,
            color: None,
        }
    }

    /// The same series drawn with `style`.
    #[must_use]
    pub fn with_style(mut self, style: LineStyle) -> Self {
        self.style = style;
        self
    }

    /// The same series drawn in `color`.
    #[must_use]
    pub fn with_color(mut self, color: Rgb) -> Self {
        self.color = Some(color);
        self
    }
}

/// A horizontal reference line (a bound, zero, a set point), drawn dashed across the
/// whole plot. Its value is included in the automatic y range.
#[derive(Debug, Clone, PartialEq)]
pub struct RefLine {
    /// Ordinate of the line.
    pub y: f64,
    /// Legend entry; empty keeps it out of the legend.
    pub label: String,
    /// Colour; `None` is dark grey.
    pub color: Option<Rgb>,
}

pub(crate) use legend_glyph;

pub(crate) const DEFAULT_REF_COLOR: Rgb = Rgb(90, 90, 90);
