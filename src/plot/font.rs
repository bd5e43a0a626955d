//! The embedded font charts are drawn with.
//!
//! plotters' `ab_glyph` feature draws text from a font registered from bytes, with no system font
//! lookup (its default `ttf` feature needs fontconfig and an installed font, which a fresh CI
//! machine or a user's minimal container may lack). We embed DejaVu Sans (`assets/fonts/`), whose
//! Bitstream Vera licence allows redistribution inside software (`assets/fonts/LICENSE-DejaVu.txt`);
//! embedding rather than installing a Debian font package keeps the binary self-contained
//! wherever it runs, at the cost of about 0.75 MB.

use std::sync::OnceLock;

use plotters::style::{register_font, FontStyle};

use super::PlotError;

/// Family name the charts ask plotters for.
pub const FAMILY: &str = "sans-serif";

/// DejaVu Sans 2.37, Book weight.
static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Registers the embedded font under [`FAMILY`] once per process; later calls return the first
/// outcome.
pub fn ensure_registered() -> Result<(), PlotError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS).is_ok());
    if ok {
        Ok(())
    } else {
        Err(PlotError::Font)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_font_registers() {
        assert!(DEJAVU_SANS.len() > 100_000, "font file looks truncated");
        ensure_registered().unwrap();
        // a second call is a no-op and still succeeds
        ensure_registered().unwrap();
    }
}
