//! The Zebra ZERO executive: compiling plans to joint motions of two planar three-joint arms
//! (DESIGN section 8).
//!
//! Not built yet: this module is reserved by the design's layout and is filled by the Zebra
//! issue.
