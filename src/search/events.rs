//! Critical part orientations, and the stack of slices between them.
//!
//! Covered event classes, exactly, as angles with tan-halves of degree at most 2:
//!
//! - a contact vertex on the centre-of-mass vertical (a vertex straight below or above the
//!   centre of mass): the critical curves of its vertex pairs degenerate there;
//! - an edge horizontal, facing down (the part can rest on it) or up.
//!
//! Not covered yet: coincidences of two events of a slice (a crossing meeting a line or a
//! rectangle side, three curves through one point) and edge-flush orientations at curve or line
//! events. Correctness does not depend on them: every motion between slices is certified on
//! its own ([`certify`](crate::plan::certify)), so a missing event can only cost connectivity, never a wrong
//! edge.

use crate::HashMap;
use std::sync::{Mutex, OnceLock};

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use serde::Serialize;

use crate::algebra::{Angle, KernelChoice, ZPoly};
use crate::arrangement::{angle_text, DecompositionError, Location, Slice};
use crate::task::{Part, Task};

use crate::plan::{angle_key, ccw_arc, resting_orientation, AngleKey};

/// Why an orientation is critical.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EventKind {
    /// Vertex `vertex` lies on the centre-of-mass vertical, below it (`below`) or above.
    VertexOnComVertical {
        /// The vertex.
        vertex: usize,
        /// Below the centre of mass.
        below: bool,
    },
    /// Edge `edge` is horizontal, facing down (the part can rest on it) or up.
    EdgeHorizontal {
        /// The edge.
        edge: usize,
        /// Facing down.
        down: bool,
    },
}

/// A critical part orientation.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ThetaEvent {
    /// The orientation θ, exact.
    pub theta: Angle,
    /// Every reason it is critical.
    pub kinds: Vec<EventKind>,
}

/// The critical orientations of a part, in order from θ = 0°; orientations that are critical
/// for several reasons appear once.
pub fn theta_events(part: &Part) -> Vec<ThetaEvent> {
    let n = part.len();
    let mut raw: Vec<(Angle, EventKind)> = Vec::new();
    for j in 0..n {
        let v = part.vertex(j);
        // (R(θ)·v)ₓ·(1 + s²) = (1 − s²)vₓ − 2s·v_y, over the common denominator.
        let d = v[0].denom().lcm(v[1].denom());
        let [x, y] =
            [&v[0], &v[1]].map(|c| (c * BigRational::from_integer(d.clone())).to_integer());
        let p = ZPoly::new(vec![x.clone(), BigInt::from(-2) * &y, -x.clone()]);
        // Its height (R(θ)·v)_y·(1 + s²) = (1 − s²)v_y + 2s·vₓ says below or above.
        let height = ZPoly::new(vec![y.clone(), BigInt::from(2) * &x, -y]);
        for theta in Angle::roots_of(&p, 2) {
            let below = theta.sign_of(&height, 2).is_negative();
            raw.push((theta, EventKind::VertexOnComVertical { vertex: j, below }));
        }
    }
    for k in 0..n {
        let e = part.edge_vector(k);
        // The outward normal (e_y, −eₓ) turned straight down: θ along (−N_y, −Nₓ); up: (N_y, Nₓ).
        let (nx, ny) = (e[1].clone(), -e[0].clone());
        raw.push((
            Angle::from_direction(&-ny.clone(), &-nx.clone()),
            EventKind::EdgeHorizontal {
                edge: k,
                down: true,
            },
        ));
        raw.push((
            Angle::from_direction(&ny, &nx),
            EventKind::EdgeHorizontal {
                edge: k,
                down: false,
            },
        ));
    }
    raw.sort_by(|a, b| a.0.cmp_from_zero(&b.0).then(a.1.cmp(&b.1)));
    let mut out: Vec<ThetaEvent> = Vec::new();
    for (theta, kind) in raw {
        match out.last_mut() {
            Some(last) if last.theta == theta => last.kinds.push(kind),
            _ => out.push(ThetaEvent {
                theta,
                kinds: vec![kind],
            }),
        }
    }
    out
}

/// The slices the planner works with: one at a rational orientation strictly inside each gap
/// between consecutive events, and the start and goal orientations.
/// Each slice is decomposed on first use and kept, its labels decided by the stack's kernel:
/// one stack never holds slices of two kernels.
pub struct SliceStack {
    task: Task,
    kernel: KernelChoice,
    /// The critical orientations.
    pub events: Vec<ThetaEvent>,
    /// The slice orientations, in order from θ = 0°.
    pub thetas: Vec<Angle>,
    /// The index of each rational orientation of `thetas`: the search looks up the slice of
    /// every configuration it reaches.
    index: HashMap<AngleKey, usize>,
    slices: Vec<OnceLock<Result<Slice, DecompositionError>>>,
    /// [`SliceStack::region_at`]'s answers at rational palm angles: a search locates every
    /// configuration it reaches, most of them twice.
    regions: Mutex<HashMap<PointKey, Option<usize>>>,
}

/// A point of a slice: the slice and the palm angles.
type PointKey = (usize, [AngleKey; 2]);

impl SliceStack {
    /// The stack for a task; nothing is decomposed yet.
    pub fn new(task: &Task) -> SliceStack {
        SliceStack::with_orientations(task, &[], KernelChoice::Exact)
    }

    /// The stack for a task with slices at `extra` orientations too (those with rational
    /// tangents), such as the orientation a TILT leaves the part in, their labels decided by
    /// `kernel`.
    pub fn with_orientations(task: &Task, extra: &[Angle], kernel: KernelChoice) -> SliceStack {
        let events = theta_events(&task.part);
        let mut thetas: Vec<Angle> = Vec::new();
        for (i, e) in events.iter().enumerate() {
            let next = &events[(i + 1) % events.len()].theta;
            thetas.push(e.theta.rational_between(next));
        }
        let resting = [task.start_edge, task.goal_edge].map(|e| resting_orientation(&task.part, e));
        for t in resting.iter().chain(extra) {
            // Exact scenes take every orientation of rational tangent (Angle::direction): a
            // rest on an edge of irrational length, and a TILT from it.
            if t.direction().is_some() && !thetas.contains(t) {
                thetas.push(t.clone());
            }
        }
        thetas.sort_by(|a, b| a.cmp_from_zero(b));
        let slices = thetas.iter().map(|_| OnceLock::new()).collect();
        let mut index = HashMap::default();
        for (i, t) in thetas.iter().enumerate() {
            if let Some(key) = angle_key(t) {
                index.entry(key).or_insert(i);
            }
        }
        SliceStack {
            task: task.clone(),
            kernel,
            events,
            thetas,
            index,
            slices,
            regions: Mutex::default(),
        }
    }

    /// The slice at orientation `theta`, if there is one.
    pub fn index_of(&self, theta: &Angle) -> Option<usize> {
        match angle_key(theta) {
            Some(key) => self.index.get(&key).copied(),
            None => self.thetas.iter().position(|t| t == theta),
        }
    }

    /// The slice orientations a rotation from `from` passes strictly before `to` (round the
    /// whole circle back to `from` when `to` is `None`), counter-clockwise when `ccw`, in the
    /// order it passes them: two binary searches in the sorted orientations.
    pub fn passed(&self, from: &Angle, to: Option<&Angle>, ccw: bool) -> Vec<Angle> {
        let to = to.unwrap_or(from);
        if ccw {
            ccw_arc(&self.thetas, from, to)
        } else {
            let mut out = ccw_arc(&self.thetas, to, from);
            out.reverse();
            out
        }
    }

    /// Number of slices.
    pub fn len(&self) -> usize {
        self.thetas.len()
    }

    /// Whether there are no slices.
    pub fn is_empty(&self) -> bool {
        self.thetas.is_empty()
    }

    /// Slice `i`, decomposed on first use.
    pub fn slice(&self, i: usize) -> Result<&Slice, DecompositionError> {
        self.slices[i]
            .get_or_init(|| Slice::with_kernel(&self.task, self.thetas[i].clone(), self.kernel))
            .as_ref()
            .map_err(Clone::clone)
    }

    /// The region of slice `i` whose cell holds the palm angles `phi`, when one does (not a
    /// curve, an event or a rectangle side) and the slice decomposes.
    pub fn region_at(&self, i: usize, phi: &[Angle; 2]) -> Option<usize> {
        let locate = || {
            let slice = self.slice(i).ok()?;
            match slice.locate(&phi[0], &phi[1]).ok()? {
                Location::Cell(cell) => Some(slice.cells[cell].region),
                _ => None,
            }
        };
        let Some(key) = angle_key(&phi[0]).zip(angle_key(&phi[1])) else {
            return locate();
        };
        let key = (i, [key.0, key.1]);
        if let Some(hit) = self.regions.lock().ok().and_then(|m| m.get(&key).copied()) {
            return hit;
        }
        let region = locate();
        if let Ok(mut m) = self.regions.lock() {
            m.insert(key, region);
        }
        region
    }

    /// The task.
    pub fn task(&self) -> &Task {
        &self.task
    }

    /// The kernel that decides the slices' labels.
    pub fn kernel(&self) -> KernelChoice {
        self.kernel
    }

    /// The events as text, one per line: the canonical form `twopalm events` prints.
    pub fn events_text(&self) -> String {
        let mut s = String::new();
        for e in &self.events {
            let kinds: Vec<String> = e.kinds.iter().map(|k| format!("{k:?}")).collect();
            s.push_str(&format!(
                "θ = {}: {}\n",
                angle_text(&e.theta),
                kinds.join(", ")
            ));
        }
        s
    }
}
