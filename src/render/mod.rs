//! Drawing: SVG figures made from the exact objects, rounded only for drawing.

mod decomposition;
mod filmstrip;

pub use decomposition::slice_svg;
pub use filmstrip::filmstrip_svg;
