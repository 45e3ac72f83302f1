//! The region graph across θ slices: nodes are the equilibrium regions of each slice, edges are
//! certified motions between them.
//!
//! - **REGRIP** edges, inside a slice: from a region's sample point one palm turns (either way)
//!   as far as equilibrium holds; every other region the motion enters gets an edge whose motion
//!   ends at that region's piece of the turn.
//! - **ROTATE** edges, between neighbouring slices: from a region's sample point the part turns
//!   to the neighbouring slice's orientation with the palms fixed; the region it arrives in gets
//!   an edge.
//!
//! Every edge carries its motion and certificate; [`check`](crate::plan::check) replays any of them.

use petgraph::graph::{DiGraph, NodeIndex};

use crate::algebra::KernelChoice;
use crate::arrangement::{DecompositionError, Slice};
use crate::mechanics::StaticLabel;
use crate::task::Task;

use super::events::SliceStack;
use crate::plan::{Certificate, Certifier, Config, Motion, MotionCache, MotionKind, Rejection};

/// A node: region `region` of slice `slice`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RegionNode {
    /// The slice.
    pub slice: usize,
    /// The region within it.
    pub region: usize,
    /// Its static label (an equilibrium one).
    pub label: StaticLabel,
}

/// An edge: a motion from the source region's sample point into the target region, with its
/// certificate.
#[derive(Clone, Debug)]
pub struct RegionEdge {
    /// The motion.
    pub motion: Motion,
    /// Its certificate.
    pub certificate: Certificate,
}

/// The region graph of a task.
pub struct RegionGraph {
    /// The slices.
    pub stack: SliceStack,
    /// Nodes and edges.
    pub graph: DiGraph<RegionNode, RegionEdge>,
    /// The node of `(slice, region)`, when that region is an equilibrium one.
    nodes: Vec<Vec<Option<NodeIndex>>>,
}

/// Why the graph could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GraphError {
    /// A slice failed to decompose.
    #[error("slice {slice}: {source}")]
    Slice {
        /// The slice.
        slice: usize,
        /// Why.
        source: DecompositionError,
    },
    /// A motion could not even be examined.
    #[error("motion: {0}")]
    Motion(#[from] Rejection),
}

/// An edge with its ends, before it joins the graph.
type Edge = (NodeIndex, NodeIndex, RegionEdge);

/// A region's sample point as a configuration of its slice.
fn sample_config(slice: &Slice, region: usize) -> Config {
    let c = &slice.cells[slice.regions[region].cells[0]];
    Config {
        theta: slice.theta().clone(),
        phi: [c.sample.0.clone(), c.sample.1.clone()],
    }
}

impl RegionGraph {
    /// Builds the graph: every slice of the stack, its equilibrium regions, and the REGRIP and
    /// ROTATE edges between them.
    pub fn build(task: &Task) -> Result<RegionGraph, GraphError> {
        RegionGraph::build_with(task, KernelChoice::Exact)
    }

    /// [`RegionGraph::build`], with every label (the slices' cells and the motions' pieces)
    /// decided by `kernel`.
    pub fn build_with(task: &Task, kernel: KernelChoice) -> Result<RegionGraph, GraphError> {
        let stack = SliceStack::with_orientations(task, &[], kernel);
        let mut graph = DiGraph::new();
        let mut nodes = Vec::new();
        for i in 0..stack.len() {
            let slice = stack
                .slice(i)
                .map_err(|source| GraphError::Slice { slice: i, source })?;
            nodes.push(
                slice
                    .regions
                    .iter()
                    .map(|r| {
                        matches!(r.label, StaticLabel::Equilibrium(_)).then(|| {
                            graph.add_node(RegionNode {
                                slice: i,
                                region: r.id,
                                label: r.label,
                            })
                        })
                    })
                    .collect(),
            );
        }
        let mut g = RegionGraph {
            stack,
            graph,
            nodes,
        };
        // One cache for every motion of the graph: the walks of one strip's cells share
        // their lines, and many walks pass the same pieces.
        let cache = MotionCache::with_kernel(task, kernel);
        for i in 0..g.stack.len() {
            let edges = g
                .regrip_edges(&cache, i)?
                .into_iter()
                .chain(g.rotation_edges(&cache, i)?);
            for (a, b, e) in edges.collect::<Vec<_>>() {
                g.graph.add_edge(a, b, e);
            }
        }
        Ok(g)
    }

    /// The node of region `region` of slice `slice`, if it is an equilibrium region.
    pub fn node(&self, slice: usize, region: usize) -> Option<NodeIndex> {
        self.nodes.get(slice)?.get(region).copied().flatten()
    }

    fn slice(&self, i: usize) -> &Slice {
        self.stack
            .slice(i)
            .expect("every slice was decomposed in build")
    }

    /// The node holding a configuration of slice `i`, if it lies inside an equilibrium cell.
    fn node_at(&self, i: usize, c: &Config) -> Option<NodeIndex> {
        self.node(i, self.stack.region_at(i, &c.phi)?)
    }

    /// The REGRIP edges out of slice `i`'s regions.
    fn regrip_edges(&self, cache: &MotionCache, i: usize) -> Result<Vec<Edge>, GraphError> {
        // One scene for the slice: its boundary sets are computed once for all the walks.
        let scene = self.slice(i).scene().clone();
        let mut edges = Vec::new();
        for region in 0..self.slice(i).regions.len() {
            let Some(from) = self.node(i, region) else {
                continue;
            };
            let start = sample_config(self.slice(i), region);
            // The four turns from one sample point share their roots.
            let certifier = Certifier::new(cache, &scene, &start)?;
            for palm in 0..2 {
                for ccw in [true, false] {
                    let walked = certifier.walk(MotionKind::Regrip { palm }, ccw)?;
                    let Some((_, cert)) = walked.farthest else {
                        continue;
                    };
                    let mut seen = vec![from];
                    for (k, piece) in cert.pieces.iter().enumerate() {
                        let motion = Motion {
                            kind: MotionKind::Regrip { palm },
                            start: start.clone(),
                            to: piece.sample.clone(),
                            ccw,
                        };
                        let Some(to) = self.node_at(i, &motion.end()) else {
                            continue;
                        };
                        if seen.contains(&to) {
                            continue;
                        }
                        seen.push(to);
                        // The motion's certificate is the first k + 1 pieces of the maximal one.
                        let certificate = cert.prefix(k);
                        edges.push((
                            from,
                            to,
                            RegionEdge {
                                motion,
                                certificate,
                            },
                        ));
                    }
                }
            }
        }
        Ok(edges)
    }

    /// The ROTATE edges from slice `i`'s regions into its neighbours (rotations the mechanics
    /// refuses give none).
    fn rotation_edges(&self, cache: &MotionCache, i: usize) -> Result<Vec<Edge>, GraphError> {
        let scene = self.slice(i).scene().clone();
        let n = self.stack.len();
        let mut edges = Vec::new();
        for region in 0..self.slice(i).regions.len() {
            let Some(from) = self.node(i, region) else {
                continue;
            };
            let start = sample_config(self.slice(i), region);
            // Both rotations from one sample point share their roots; each is the only motion
            // along its line and direction, so it is certified alone rather than walked.
            let certifier = Certifier::new(cache, &scene, &start)?;
            for (j, ccw) in [((i + 1) % n, true), ((i + n - 1) % n, false)] {
                if j == i {
                    continue;
                }
                let motion = Motion {
                    kind: MotionKind::Rotate,
                    start: start.clone(),
                    to: self.stack.thetas[j].clone(),
                    ccw,
                };
                let certificate = match certifier.certify_alone(&motion) {
                    Ok(c) => c,
                    // The mechanics refuses this rotation: no edge.
                    Err(e) if e.is_refusal() => continue,
                    Err(e) => return Err(e.into()),
                };
                if let Some(to) = self.node_at(j, &motion.end()) {
                    edges.push((
                        from,
                        to,
                        RegionEdge {
                            motion,
                            certificate,
                        },
                    ));
                }
            }
        }
        Ok(edges)
    }
}
