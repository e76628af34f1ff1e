//! Colour scales of a heat map, and the colour of cells without a value.

use crate::plot::style::Rgb;

/// Colour of cells whose value is not available.
pub const NOT_AVAILABLE: Rgb = Rgb(211, 211, 211);

/// A colour scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[non_exhaustive]
pub enum ColorMap {
    /// Perceptually uniform, dark purple (low) to yellow (high).
    #[default]
    Viridis,
    /// Red (negative) through white (zero) to blue (positive), with a range symmetric
    /// about zero: for signed margins.
    Diverging,
}

const VIRIDIS: [Rgb; 9] = [
    Rgb(68, 1, 84),
    Rgb(71, 44, 122),
    Rgb(59, 81, 139),
    Rgb(44, 113, 142),
    Rgb(33, 144, 141),
    Rgb(39, 173, 129),
    Rgb(92, 200, 99),
    Rgb(170, 220, 50),
    Rgb(253, 231, 37),
];

const RDBU: [Rgb; 5] = [
    Rgb(103, 0, 31),
    Rgb(214, 96, 77),
    Rgb(247, 247, 247),
    Rgb(67, 147, 195),
    Rgb(5, 48, 97),
];

impl ColorMap {
    /// The colour at `t` in `[0, 1]` (clamped; NaN gives the low end).
    pub fn color(self, t: f64) -> Rgb {
        let anchors: &[Rgb] = match self {
            Self::Viridis => &VIRIDIS,
            Self::Diverging => &RDBU,
        };
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        #[allow(clippy::cast_precision_loss)]
        let pos = t * (anchors.len() - 1) as f64;
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let i = (pos.floor() as usize).min(anchors.len() - 2);
        #[allow(clippy::cast_precision_loss)]
        let f = pos - i as f64;
        let lerp = |a: u8, b: u8| {
            let v = f64::from(a) + f * (f64::from(b) - f64::from(a));
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let v = v.round().clamp(0.0, 255.0) as u8;
            v
        };
        let (a, b) = (anchors[i], anchors[i + 1]);
        Rgb(lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
    }
}
