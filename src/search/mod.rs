//! Critical part orientations, the slice stack, the region graph and the plan search
//! (DESIGN section 6).
//!
//! Not built yet: this module is reserved by the design's layout and is filled by the
//! region-graph and planner issues.
