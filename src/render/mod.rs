//! Drawing: SVG figures made from the exact objects, rounded only for drawing.

mod decomposition;

pub use decomposition::slice_svg;
