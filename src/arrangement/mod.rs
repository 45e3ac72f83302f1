//! The certified slice decomposition of (φ₁, φ₂) space at a fixed part orientation
//! (DESIGN section 5, the paper's Figure 20).
//!
//! Not built yet: this module is reserved by the design's layout and is filled by the
//! decomposition issue.
