//! Drawing: SVG figures made from the exact objects, rounded only for drawing, and the HTML
//! viewer that plays a plan.

mod decomposition;
mod filmstrip;
mod viewer;

pub use decomposition::slice_svg;
pub use filmstrip::filmstrip_svg;
pub use viewer::viewer_html;
