//! A friction cone's two edges and the two directions a contact can slip in: names every stage
//! of the mechanics shares (the boundary polynomials the scene caches, the statics, the
//! dynamics, the labels and the scene files), so they depend on nothing else here.

use serde::Serialize;

/// A friction-cone edge at a contact.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum ConeEdge {
    /// `e⁻ = n − μ·t`, at angle φ − atan μ: the paper's "right" edge of a palm below the part.
    Minus,
    /// `e⁺ = n + μ·t`, at angle φ + atan μ: the "left" edge.
    Plus,
}

impl ConeEdge {
    /// Both edges.
    pub const BOTH: [ConeEdge; 2] = [ConeEdge::Minus, ConeEdge::Plus];

    /// `"e⁻"` or `"e⁺"`.
    pub fn symbol(self) -> &'static str {
        match self {
            ConeEdge::Minus => "e⁻",
            ConeEdge::Plus => "e⁺",
        }
    }
}

/// The direction in which the part slips relative to a surface, along its tangent
/// `t = (−sin φ, cos φ)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum SlipDir {
    /// The part slips along `+t`; friction pushes it along `−t`, so its force lies on `e⁻`.
    Plus,
    /// The part slips along `−t`; its force lies on `e⁺`.
    Minus,
}

impl SlipDir {
    /// Both directions, `+t` first.
    pub const BOTH: [SlipDir; 2] = [SlipDir::Plus, SlipDir::Minus];

    /// The cone edge the contact force lies on while slipping this way.
    pub fn opposing_edge(self) -> ConeEdge {
        match self {
            SlipDir::Plus => ConeEdge::Minus,
            SlipDir::Minus => ConeEdge::Plus,
        }
    }

    /// `"+t"` or `"−t"`.
    pub fn symbol(self) -> &'static str {
        match self {
            SlipDir::Plus => "+t",
            SlipDir::Minus => "-t",
        }
    }
}
