//! The embedded font for PNG text (DejaVu Sans, see assets/fonts/DejaVu-LICENSE.txt), so that
//! images need no system font libraries.

use std::sync::Once;

static FONT: &[u8] = include_bytes!("../../../../assets/fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

/// Register the font with plotters as "sans-serif" (once per process).
pub fn ensure_font() {
    REGISTER.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", plotters::style::FontStyle::Normal, FONT);
    });
}
