//! Drawing: SVG figures made from the exact objects, rounded only for drawing, and the HTML
//! viewer that plays a plan.
//!
//! Every figure marks what it draws with stable ids and classes, so tests and readers can find
//! it: `part`, `palm` (with `palm1`/`palm2`), `table`, `cone`, `com-vertical`, `key-point`,
//! `label` (text in the drawing), and `title` and `caption` around it.

mod decomposition;
mod filmstrip;
mod scene;
mod viewer;

pub use decomposition::{captioned_slice_svg, slice_svg};
pub use filmstrip::{captioned_filmstrip_svg, filmstrip_svg};
pub use scene::{
    cones_svg, flip_svg, notation_svg, snapshots_svg, FigureText, FlipFrame, Snapshot,
};
pub use viewer::viewer_html;

/// Escapes text for SVG.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Wraps text into lines of at most `width` characters.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = vec![String::new()];
    for word in text.split_whitespace() {
        let last = lines.last_mut().expect("there is a line");
        if !last.is_empty() && last.chars().count() + 1 + word.chars().count() > width {
            lines.push(word.to_string());
        } else {
            if !last.is_empty() {
                last.push(' ');
            }
            last.push_str(word);
        }
    }
    lines
}

/// The caption's font size, px; a character is about half of it wide.
const CAPTION_FONT: f64 = 12.0;
/// The caption's line height, px.
const CAPTION_LINE: f64 = 15.0;

/// A caption's paragraphs wrapped to lines that fit `width` px.
fn caption_lines(caption: &[String], width: f64) -> Vec<String> {
    let chars = ((width - 16.0) / (0.58 * CAPTION_FONT)).max(20.0) as usize;
    caption.iter().flat_map(|p| wrap(p, chars)).collect()
}

/// The height a caption of these lines takes, px.
fn caption_height(lines: &[String]) -> f64 {
    if lines.is_empty() {
        0.0
    } else {
        lines.len() as f64 * CAPTION_LINE + 12.0
    }
}

/// Writes a caption's lines as one `caption` text element whose top is at `top` px.
fn write_caption(svg: &mut String, lines: &[String], top: f64) {
    use std::fmt::Write;
    if lines.is_empty() {
        return;
    }
    let _ = writeln!(
        svg,
        r#"<text id="caption" class="caption" x="8" y="{:.1}" font-size="{CAPTION_FONT}">"#,
        top + CAPTION_LINE
    );
    for (k, line) in lines.iter().enumerate() {
        let dy = if k == 0 { 0.0 } else { CAPTION_LINE };
        let _ = writeln!(svg, r#"<tspan x="8" dy="{dy}">{}</tspan>"#, escape(line));
    }
    let _ = writeln!(svg, "</text>");
}
