//! The embedded font.
//!
//! PNG text is drawn with plotters' `ab_glyph` path from font bytes compiled into the
//! binary (DejaVu Sans, from the `dejavu` crate), so figures render identically on a
//! machine without any system fonts. No font-kit, FreeType or fontconfig is involved.

use std::sync::OnceLock;

use plotters::style::{register_font, FontStyle};

use crate::error::ReportError;

/// The font family name every figure of this crate uses.
///
/// It is also plotters' default family, so any text drawn without an explicit family
/// finds the embedded font as well.
pub const FONT_FAMILY: &str = "sans-serif";

/// Families registered (all with DejaVu Sans), so that a caller asking plotters for
/// one of the generic families still gets a glyph source.
const FAMILIES: [&str; 3] = [FONT_FAMILY, "serif", "monospace"];

static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();

/// Registers the embedded font with plotters, once per process.
///
/// Every drawing entry point of this crate calls it; call it yourself only if you
/// draw with plotters directly.
///
/// # Errors
///
/// [`ReportError::Font`] if the embedded bytes are not a font plotters can parse
/// (which would be a packaging bug, and is then reported on every call).
pub fn ensure_fonts() -> Result<(), ReportError> {
    REGISTERED
        .get_or_init(register_all)
        .clone()
        .map_err(|reason| ReportError::Font {
            family: FONT_FAMILY.to_string(),
            reason,
        })
}

fn register_all() -> Result<(), String> {
    let regular = dejavu::sans::regular();
    let bold = dejavu::sans::bold();
    // Italic and oblique requests fall back to the regular face (plotters does that
    // for any style not registered), which keeps the binary ~1.3 MB smaller.
    for family in FAMILIES {
        for (style, bytes) in [(FontStyle::Normal, regular), (FontStyle::Bold, bold)] {
            register_font(family, style, bytes).map_err(|_| {
                format!(
                    "embedded DejaVu Sans ({}) is not a valid font",
                    style.as_str()
                )
            })?;
        }
    }
    Ok(())
}
