//! Planned motions and their certificates.
//!
//! A motion changes one coordinate of the configuration `(θ, φ₁, φ₂)` along an arc: a REGRIP
//! turns one palm about its contact point (φᵢ changes, the part stays), a ROTATE turns the part
//! with both palm orientations fixed in the world (θ changes; the paper's basic form, the moving
//! palm translating on an arc about the other contact). Restricted to the motion, every boundary
//! polynomial of every vertex pair is a univariate polynomial in the moving tan-half, so the
//! motion is certified exactly: isolate all their roots on the arc (the *cuts*), and decide the
//! static label at a rational point of each piece between cuts (by the [`MotionCache`]'s kernel:
//! exact unless a caller asks for f64, and always exact in [`check`]). Between cuts nothing can
//! change; at a cut the equilibrium condition, being closed, holds when it holds on both sides
//! (a flush edge adds generators, which only helps).
//!
//! [`certify`] builds the certificate; [`check`] replays a motion from its exact data alone and
//! says whether a certificate is valid, or the first failing piece and why.

use crate::HashMap;
use std::cell::RefCell;
use std::fmt;
use std::rc::Rc;

use num_bigint::BigInt;
use serde::Serialize;

use crate::algebra::{Angle, KernelChoice, ZPoly};
use crate::mechanics::{Boundary, BoundaryKind, ContactKind, Scene, StaticLabel};
use crate::task::Task;

/// A configuration of the part and palms, with rational tan-half angles.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Config {
    /// The part's orientation θ.
    pub theta: Angle,
    /// The palms' contact-normal angles φ₁, φ₂.
    pub phi: [Angle; 2],
}

/// Which coordinate a motion changes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MotionKind {
    /// Palm `palm` (0 or 1) rotates about its contact point; the part stays still.
    Regrip {
        /// The palm.
        palm: usize,
    },
    /// The part rotates; both palm orientations stay fixed in the world.
    Rotate,
}

/// One planned motion: from `start`, the moving coordinate goes along the arc to `to`,
/// counter-clockwise when `ccw`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Motion {
    /// What moves.
    pub kind: MotionKind,
    /// Where it starts.
    pub start: Config,
    /// The moving coordinate's final value.
    pub to: Angle,
    /// The direction along the circle.
    pub ccw: bool,
}

/// One piece of a motion between two consecutive cuts.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Piece {
    /// A rational value of the moving coordinate strictly inside the piece.
    pub sample: Angle,
    /// The contacts there.
    pub contacts: Vec<ContactKind>,
    /// The static label there, constant on the piece.
    pub label: StaticLabel,
}

/// The proof that a motion keeps equilibrium: the cuts along it and the label on each piece.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Certificate {
    /// The places strictly inside the motion where a boundary polynomial vanishes, in order.
    pub cuts: Vec<Angle>,
    /// The pieces: one more than the cuts.
    pub pieces: Vec<Piece>,
    /// The static label at the start and at the end.
    pub ends: [StaticLabel; 2],
}

/// Why a motion or a certificate is rejected.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Rejection {
    /// The motion's data cannot be a motion (an irrational angle, or no movement).
    #[error("malformed motion: {0}")]
    Malformed(String),
    /// Equilibrium does not hold somewhere along the motion.
    #[error(
        "piece {piece} (near {at_deg:.9}°) has label {label:?}: the part cannot be held there"
    )]
    LeavesEquilibrium {
        /// The piece (0 = the first after the start; the ends are pieces −1 and `len`).
        piece: isize,
        /// The moving coordinate there, degrees.
        at_deg: f64,
        /// The label found.
        label: StaticLabel,
    },
    /// Both palms touch one vertex somewhere along the motion.
    #[error("piece {piece}: both palms would touch vertex {vertex}")]
    SameVertex {
        /// The piece.
        piece: isize,
        /// The vertex.
        vertex: usize,
    },
    /// A rotation changes a contact vertex before its end, which would move its pivot.
    #[error("piece {piece}: the rotation changes a contact to {contacts:?} before its end")]
    ContactChanges {
        /// The piece.
        piece: isize,
        /// The contacts found there.
        contacts: Vec<ContactKind>,
    },
    /// The palm that stays still lies flush on an edge while the other turns, and some set of
    /// contact forces the label tests spans only a plane all along the turn, where the signs
    /// the certificate follows do not decide the label.
    #[error(
        "palm {} lies flush on edge {edge} while palm {} turns, and the contact forces span \
         only a plane along the turn (not decided)",
        .palm + 1,
        2 - .palm
    )]
    StillPalmFlush {
        /// The palm that stays still (0 or 1).
        palm: usize,
        /// The edge it lies on.
        edge: usize,
    },
    /// The certificate differs from the one the motion's exact data give.
    #[error("the certificate does not match the motion: {0}")]
    Mismatch(String),
}

impl Certificate {
    /// The certificate of the same motion stopped at the sample of piece `k`: the first
    /// `k + 1` pieces and the cuts between them.
    pub fn prefix(&self, k: usize) -> Certificate {
        Certificate {
            cuts: self.cuts[..k].to_vec(),
            pieces: self.pieces[..=k].to_vec(),
            ends: [self.ends[0], self.pieces[k].label],
        }
    }
}

impl Rejection {
    /// Whether the mechanics refuses the motion (it leaves equilibrium, puts one vertex on
    /// both palms, changes a rotation's contact, or turns a palm while the other lies flush),
    /// as opposed to motion data that cannot be examined at all.
    pub fn is_refusal(&self) -> bool {
        matches!(
            self,
            Rejection::LeavesEquilibrium { .. }
                | Rejection::SameVertex { .. }
                | Rejection::ContactChanges { .. }
                | Rejection::StillPalmFlush { .. }
        )
    }
}

impl fmt::Display for Motion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let dir = if self.ccw {
            "counter-clockwise"
        } else {
            "clockwise"
        };
        match self.kind {
            MotionKind::Regrip { palm } => write!(
                f,
                "REGRIP palm {} from φ = {:.6}° {dir} to {:.6}°",
                palm + 1,
                self.start.phi[palm].to_degrees(),
                self.to.to_degrees()
            ),
            MotionKind::Rotate => write!(
                f,
                "ROTATE the part from θ = {:.6}° {dir} to {:.6}°",
                self.start.theta.to_degrees(),
                self.to.to_degrees()
            ),
        }
    }
}

impl Motion {
    /// The value of the moving coordinate at the start.
    pub fn from(&self) -> &Angle {
        match self.kind {
            MotionKind::Regrip { palm } => &self.start.phi[palm],
            MotionKind::Rotate => &self.start.theta,
        }
    }

    /// The configuration with the moving coordinate at `x`.
    pub fn at(&self, x: &Angle) -> Config {
        let mut c = self.start.clone();
        match self.kind {
            MotionKind::Regrip { palm } => c.phi[palm] = x.clone(),
            MotionKind::Rotate => c.theta = x.clone(),
        }
        c
    }

    /// The configuration at the end.
    pub fn end(&self) -> Config {
        self.at(&self.to)
    }

    /// A short rational value strictly between `a` and `b`, on the arc the motion sweeps from
    /// `a` to `b`.
    fn rational_between(&self, a: &Angle, b: &Angle) -> Angle {
        if self.ccw {
            a.rational_between(b)
        } else {
            b.rational_between(a)
        }
    }

    /// Whether the motion, going from `a`, passes `x` strictly before `b`.
    fn passes_between(&self, a: &Angle, x: &Angle, b: &Angle) -> bool {
        if self.ccw {
            x.is_strictly_between_ccw(a, b)
        } else {
            x.is_strictly_between_ccw(b, a)
        }
    }
}

/// Exact answers that every certificate of one task shares, keyed by exact rational values:
/// the static outcome at a configuration, and every root on the circle of a vertex pair's
/// boundary polynomials along a line of motions (a rotation at fixed palm angles, or one
/// palm turning at a fixed orientation and other palm angle). Motions from many starts meet
/// the same lines and the same piece samples: a search reaches a configuration by a REGRIP
/// or a ROTATE and then walks on along the same line, and the cells of one strip of a slice
/// share their φ₁. The answers are the ones a fresh computation gives, so sharing them
/// changes no certificate.
///
/// The static outcomes are decided by the cache's kernel, and so are the labels of every
/// certificate made through it (the roots are exact whatever the kernel): a cache holds one
/// kernel's answers only. [`check`] makes its own exact cache.
pub struct MotionCache<'a> {
    task: &'a Task,
    kernel: KernelChoice,
    outcomes: RefCell<HashMap<ConfigKey, Outcome>>,
    roots: RefCell<HashMap<LineKey, Rc<[Angle]>>>,
    /// The roots on the circle of one restricted polynomial (with its formal degree), for the
    /// boundaries other than critical curves: most of them do not involve the coordinates a
    /// line fixes (a contact change, or a cone edge of the turning palm), so many lines meet
    /// the same ones.
    poly_roots: RefCell<HashMap<PolyKey, Rc<[Angle]>>>,
}

/// A polynomial restricted to a line, with its formal degree.
type PolyKey = (ZPoly, usize);

/// The static label and the contacts at a configuration.
type Outcome = (StaticLabel, Vec<ContactKind>);

/// An angle with a rational tan-half, as a hash key: the tan-half's numerator and denominator,
/// `None` at 180°. `BigRational`'s own hash and equality expand continued fractions (a chain
/// of big divisions); these hash and compare digits. A fraction that is not in lowest terms
/// would only miss the cache: equal keys always mean equal values.
pub(crate) type AngleKey = Option<(BigInt, BigInt)>;

/// A configuration `(θ, φ₁, φ₂)` with rational tan-halves.
pub(crate) type ConfigKey = [AngleKey; 3];

/// A configuration as a hash key, when its three angles have rational tan-halves.
pub(crate) fn config_key(c: &Config) -> Option<ConfigKey> {
    match [&c.theta, &c.phi[0], &c.phi[1]].map(angle_key) {
        [Some(t), Some(p1), Some(p2)] => Some([t, p1, p2]),
        _ => None,
    }
}

/// A kind of motion, a vertex pair, and the coordinates the motion keeps fixed: `(φ₁, φ₂)` for
/// a rotation, `(θ, φ of the other palm)` for a REGRIP.
type LineKey = (MotionKind, (usize, usize), [AngleKey; 2]);

/// The key of an angle with a rational tan-half; `None` for an irrational one.
pub(crate) fn angle_key(a: &Angle) -> Option<AngleKey> {
    a.projective_rational_tan_half()
        .map(|t| t.map(|t| (t.numer().clone(), t.denom().clone())))
}

impl<'a> MotionCache<'a> {
    /// An empty cache for the motions of `task`, deciding exactly.
    pub fn new(task: &'a Task) -> MotionCache<'a> {
        MotionCache::with_kernel(task, KernelChoice::Exact)
    }

    /// An empty cache for the motions of `task`, its static outcomes decided by `kernel`.
    pub fn with_kernel(task: &'a Task, kernel: KernelChoice) -> MotionCache<'a> {
        MotionCache {
            task,
            kernel,
            outcomes: RefCell::default(),
            roots: RefCell::default(),
            poly_roots: RefCell::default(),
        }
    }

    /// The kernel that decides the cache's static outcomes.
    pub fn kernel(&self) -> KernelChoice {
        self.kernel
    }

    /// The static label and the contacts at a configuration, decided by the cache's kernel
    /// once per configuration (configurations with an irrational angle are decided every
    /// time).
    pub fn outcome(&self, c: &Config) -> Result<(StaticLabel, Vec<ContactKind>), Rejection> {
        self.outcome_in(None, c)
    }

    /// [`MotionCache::outcome`]; `base`, a scene of the task, saves building one when it is at
    /// the configuration's orientation.
    fn outcome_in(&self, base: Option<&Scene>, c: &Config) -> Result<Outcome, Rejection> {
        let key = config_key(c);
        if let Some(hit) = key
            .as_ref()
            .and_then(|k| self.outcomes.borrow().get(k).cloned())
        {
            return Ok(hit);
        }
        let scene = match base.filter(|b| b.theta() == &c.theta) {
            Some(b) => b.with_phis(&c.phi),
            None => Scene::two_palms(
                self.task,
                c.theta.clone(),
                c.phi[0].clone(),
                c.phi[1].clone(),
            ),
        }
        .map_err(|e| Rejection::Malformed(e.to_string()))?;
        let out = scene.static_outcome_by(self.kernel);
        let out = (out.label(), out.contacts);
        if let Some(k) = key {
            self.outcomes.borrow_mut().insert(k, out.clone());
        }
        Ok(out)
    }
}

/// What the checks need: the task's cache and a scene of it at the motion's start
/// (orientation and palm angles), whose boundary sets are computed once and shared.
struct Ctx<'a> {
    cache: &'a MotionCache<'a>,
    base: Scene,
}

impl<'a> Ctx<'a> {
    fn new(cache: &'a MotionCache<'a>, start: &Config) -> Result<Ctx<'a>, Rejection> {
        let base = Scene::two_palms(
            cache.task,
            start.theta.clone(),
            start.phi[0].clone(),
            start.phi[1].clone(),
        )
        .map_err(|e| Rejection::Malformed(e.to_string()))?;
        Ok(Ctx { cache, base })
    }

    /// A context sharing the cached boundary sets of `scene` when it is at the start's
    /// orientation. The base takes the start's palm angles either way: a rotation's cuts
    /// depend on them.
    fn sharing(
        cache: &'a MotionCache<'a>,
        scene: &Scene,
        start: &Config,
    ) -> Result<Ctx<'a>, Rejection> {
        if scene.theta() != &start.theta {
            return Ctx::new(cache, start);
        }
        let base = scene
            .with_phis(&start.phi)
            .map_err(|e| Rejection::Malformed(e.to_string()))?;
        Ok(Ctx { cache, base })
    }

    /// [`Angle::roots_of`] of a boundary polynomial of kind `kind` restricted to a line, found
    /// once per polynomial. A critical curve restricted to a line depends on the coordinates
    /// the line fixes, and the cache of lines already holds its roots: it is not kept again.
    fn roots_of(&self, kind: BoundaryKind, p: ZPoly, formal: usize) -> Vec<Angle> {
        if matches!(kind, BoundaryKind::CriticalCurve { .. }) {
            return Angle::roots_of(&p, formal);
        }
        let key = (p, formal);
        if let Some(hit) = self.cache.poly_roots.borrow().get(&key) {
            return hit.to_vec();
        }
        let roots: Rc<[Angle]> = Angle::roots_of(&key.0, formal).into();
        self.cache
            .poly_roots
            .borrow_mut()
            .insert(key, Rc::clone(&roots));
        roots.to_vec()
    }

    /// The static outcome at a configuration.
    fn outcome_at(&self, c: &Config) -> Result<Outcome, Rejection> {
        self.cache.outcome_in(Some(&self.base), c)
    }
}

/// The vertex touched, for a vertex contact.
fn vertex(c: &ContactKind) -> Option<usize> {
    match c {
        ContactKind::Vertex(j) => Some(*j),
        ContactKind::Edge(_) => None,
    }
}

/// Where the boundary polynomials of the vertex pair `(a, b)` vanish along the motion, strictly
/// inside the arc from `from` to `to` in the motion's direction (the whole circle but `from`
/// when they are equal), in order.
fn pair_cuts(
    ctx: &Ctx,
    m: &Motion,
    (a, b): (usize, usize),
    from: &Angle,
    to: &Angle,
) -> Result<Vec<Angle>, Rejection> {
    let all = pair_roots_cached(ctx, m, (a, b))?;
    Ok(in_motion_order(m, &all, from, to))
}

/// The angles of `sorted` (sorted around the circle from 0°, without repeats) strictly inside
/// the motion's arc from `from` to `to`, in the motion's order.
fn in_motion_order(m: &Motion, sorted: &[Angle], from: &Angle, to: &Angle) -> Vec<Angle> {
    if m.ccw {
        ccw_arc(sorted, from, to)
    } else {
        let mut out = ccw_arc(sorted, to, from);
        out.reverse();
        out
    }
}

/// The angles of `sorted` (sorted around the circle from 0°, without repeats) strictly inside
/// the counter-clockwise arc from `from` to `to` (the whole circle but `from` when they are
/// equal), in counter-clockwise order from `from`: two binary searches instead of a test and a
/// sort of every angle.
pub(crate) fn ccw_arc(sorted: &[Angle], from: &Angle, to: &Angle) -> Vec<Angle> {
    use std::cmp::Ordering::Greater;
    let after_from = sorted.partition_point(|r| r.cmp_from_zero(from) != Greater);
    let before_to = sorted.partition_point(|r| r.cmp_from_zero(to).is_lt());
    if from.cmp_from_zero(to).is_lt() {
        sorted[after_from..before_to].to_vec()
    } else {
        // The arc passes 0°.
        [&sorted[after_from..], &sorted[..before_to]].concat()
    }
}

/// [`pair_roots`], looked up in the task's cache by the line the motion runs along.
fn pair_roots_cached(
    ctx: &Ctx,
    m: &Motion,
    (a, b): (usize, usize),
) -> Result<Rc<[Angle]>, Rejection> {
    let s = &m.start;
    let fixed = match m.kind {
        MotionKind::Rotate => [&s.phi[0], &s.phi[1]],
        MotionKind::Regrip { palm } => [&s.theta, &s.phi[1 - palm]],
    }
    .map(angle_key);
    let key = match fixed {
        [Some(x), Some(y)] => (m.kind, (a, b), [x, y]),
        // An irrational fixed coordinate: no line to share.
        _ => return Ok(pair_roots(ctx, m, (a, b))?.into()),
    };
    if let Some(hit) = ctx.cache.roots.borrow().get(&key) {
        return Ok(Rc::clone(hit));
    }
    let all: Rc<[Angle]> = pair_roots(ctx, m, (a, b))?.into();
    ctx.cache.roots.borrow_mut().insert(key, Rc::clone(&all));
    Ok(all)
}

/// Every root on the circle of the vertex pair `(a, b)`'s boundary polynomials restricted to
/// a motion of `m`'s kind from its start, without repeats.
fn pair_roots(ctx: &Ctx, m: &Motion, (a, b): (usize, usize)) -> Result<Vec<Angle>, Rejection> {
    let scene = &ctx.base;
    let mut out: Vec<Angle> = Vec::new();
    match m.kind {
        MotionKind::Rotate => {
            // No boundary set would mean no cuts, so a rotation must not go on without one.
            let set = scene.boundary_set_in_theta(a, b).ok_or_else(|| {
                Rejection::Malformed("a rotation needs two palms at rational angles".into())
            })?;
            for tb in set {
                out.extend(ctx.roots_of(tb.kind, tb.poly, 2));
            }
        }
        MotionKind::Regrip { palm } => {
            let fixed = &m.start.phi[1 - palm];
            let free_degree = |bd: &Boundary| [bd.degrees.0, bd.degrees.1][palm];
            // A polynomial of formal degree 0 in the turning palm's tan-half is a constant on
            // the line: it vanishes nowhere or everywhere, and gives no cut either way.
            for bd in scene
                .boundary_set_shared(a, b)
                .iter()
                .filter(|bd| free_degree(bd) > 0)
            {
                // The other palm at a flush angle of irrational tan-half: the resultant's
                // extra roots (on its conjugate's line) only cut the motion finer.
                let (p, formal) = match fixed.projective_rational_tan_half() {
                    Some(other) => bd.poly.on_line(bd.degrees, palm, other),
                    None => fixed
                        .tan_half()
                        .and_then(|t| bd.poly.on_algebraic_line(bd.degrees, palm, t))
                        .ok_or_else(|| Rejection::Malformed("an angle is irrational".into()))?,
                };
                if !p.is_zero() {
                    out.extend(ctx.roots_of(bd.kind, p, formal));
                }
            }
        }
    }
    out.sort_by(|x, y| x.cmp_from_zero(y));
    out.dedup();
    Ok(out)
}

/// The first contact change of any pair of distinct vertices strictly after `from` along the
/// motion, if there is one before its end.
fn first_cut_of_all_pairs(ctx: &Ctx, m: &Motion, from: &Angle) -> Result<Option<Angle>, Rejection> {
    let n = ctx.base.part().len();
    let mut cuts = Vec::new();
    for a in 0..n {
        for b in (0..n).filter(|&b| b != a) {
            cuts.extend(pair_cuts(ctx, m, (a, b), from, &m.to)?.into_iter().take(1));
        }
    }
    crate::arrangement::sort_along(&mut cuts, from);
    Ok(if m.ccw {
        cuts.first().cloned()
    } else {
        cuts.last().cloned()
    })
}

/// What holds just after a place along a motion.
enum After {
    /// A pair of distinct vertices, with its cuts from there to the motion's end.
    Pair((usize, usize), Vec<Angle>),
    /// One vertex on both palms.
    SameVertex(usize),
}

/// The vertex pair in contact just after `pos` along the motion, found by probing from
/// `probe` (a point after `pos`) towards `pos`. A pair seen at a probe holds on the whole arc
/// from `pos` to the probe when none of its own contact changes lies in between; otherwise
/// the next probe goes before its first contact change. Those changes come from a finite set
/// and move strictly towards `pos`, so this ends. `old` is the pair before `pos`, which must
/// not hold after it.
fn pair_after(
    ctx: &Ctx,
    m: &Motion,
    pos: &Angle,
    mut probe: Angle,
    old: Option<(usize, usize)>,
) -> Result<After, Rejection> {
    let toward_pos = |a: &Angle| m.rational_between(pos, a);
    let mut settled = false;
    for _ in 0..256 {
        match vertex_pair(&ctx.outcome_at(&m.at(&probe))?.1) {
            // The probe sits on a contact change: an edge lies on a palm.
            None => probe = toward_pos(&probe),
            Some(p) if Some(p) == old => break,
            Some(p) if p.0 == p.1 => {
                // Any pair of distinct vertices holding just after `pos` holds up to the first
                // contact change of all pairs, so a probe before that change which sees one
                // vertex on both palms shows it starts at `pos`.
                if !settled {
                    settled = true;
                    if let Some(c) = first_cut_of_all_pairs(ctx, m, pos)? {
                        if !m.passes_between(pos, &probe, &c) {
                            probe = toward_pos(&c);
                            continue;
                        }
                    }
                }
                return Ok(After::SameVertex(p.0));
            }
            Some(p) => {
                let cuts = pair_cuts(ctx, m, p, pos, &m.to)?;
                match cuts.first() {
                    Some(c) if !m.passes_between(pos, &probe, c) => probe = toward_pos(c),
                    _ => return Ok(After::Pair(p, cuts)),
                }
            }
        }
    }
    Err(Rejection::Mismatch(format!(
        "{m}: no vertex pair holds just after {pos}"
    )))
}

/// The vertices the palms touch, when both touch a single vertex.
fn vertex_pair(c: &[ContactKind]) -> Option<(usize, usize)> {
    match c {
        [a, b] => vertex(a).zip(vertex(b)),
        _ => None,
    }
}

/// A motion followed from its start: the cuts passed, the good pieces, and the first failure.
struct Followed {
    cuts: Vec<Angle>,
    pieces: Vec<Piece>,
    start_label: StaticLabel,
    /// The cut (or the start) where it failed, and why.
    failure: Option<(Angle, Rejection)>,
    /// Which other motions along the same line from the same start fail just as this one.
    fails: Fails,
}

impl Followed {
    /// The followed motion, stopped at `pos`: the piece after it fails for `why`, and `fails`
    /// says which other motions along the line fail just as it does.
    fn stopped(mut self, pos: Angle, why: Rejection, fails: Fails) -> Followed {
        self.failure = Some((pos, why));
        self.fails = fails;
        self
    }
}

/// The refusal of piece `piece`, sampled at `sample`, whose label holds no equilibrium.
fn leaves(piece: isize, sample: &Angle, label: StaticLabel) -> Rejection {
    Rejection::LeavesEquilibrium {
        piece,
        at_deg: sample.to_degrees(),
        label,
    }
}

/// Which motions along a followed motion's line, from its start, fail just as it does.
enum Fails {
    /// Every one: it fails at the start.
    Always,
    /// Those that go strictly past every one of these angles: the ends of the arcs that its
    /// failing piece was sampled on. Up to there, following them makes the same probes.
    Past(Vec<Angle>),
    /// None known: it does not fail, or its failure depends on where it ends.
    Unknown,
}

/// Follows a motion piece by piece. The cuts come from the vertex pair in contact: inside one
/// pair's rectangle the label changes only where that pair's boundary polynomials vanish, and
/// the pair itself changes only at one of its contact-change roots. When the contacts after a
/// cut differ (a REGRIP rolling past an edge), the new pair's cuts take over from there.
fn follow(ctx: &Ctx, m: &Motion) -> Result<Followed, Rejection> {
    let from = m.from().clone();
    let (start_label, start_contacts) = ctx.outcome_at(&m.start)?;
    let start_pair = vertex_pair(&start_contacts);
    if let Some((vertex, _)) = start_pair.filter(|(a, b)| a == b) {
        return Err(Rejection::SameVertex { piece: -1, vertex });
    }
    let mut out = Followed {
        cuts: Vec::new(),
        pieces: Vec::new(),
        start_label,
        failure: None,
        fails: Fails::Unknown,
    };
    if !matches!(start_label, StaticLabel::Equilibrium(_)) {
        let why = Rejection::LeavesEquilibrium {
            piece: -1,
            at_deg: from.to_degrees(),
            label: start_label,
        };
        return Ok(out.stopped(from, why, Fails::Always));
    }
    if let MotionKind::Regrip { palm } = m.kind {
        if let Some(&ContactKind::Edge(edge)) = start_contacts.get(1 - palm) {
            return follow_flush(ctx, m, (palm, edge), out);
        }
    }
    let mut pos = from.clone();
    let (mut pair, mut ahead) = match start_pair {
        Some(p) => (p, pair_cuts(ctx, m, p, &pos, &m.to)?),
        // The motion starts in line contact (an edge flush on a palm, as after a TILT's
        // catch): the pair that holds just after the start takes over.
        None => match pair_after(ctx, m, &pos, m.rational_between(&pos, &m.to), None)? {
            After::Pair(p, cuts) => (p, cuts),
            After::SameVertex(vertex) => {
                let why = Rejection::SameVertex { piece: 0, vertex };
                return Ok(out.stopped(pos, why, Fails::Unknown));
            }
        },
    };
    let mut i = 0;
    // The ends of the arcs the piece after `pos` has been sampled on.
    let mut toward: Vec<Angle> = Vec::new();
    loop {
        let next = ahead.get(i).cloned().unwrap_or_else(|| m.to.clone());
        let sample = m.rational_between(&pos, &next);
        toward.push(next.clone());
        let (label, contacts) = ctx.outcome_at(&m.at(&sample))?;
        let piece = out.pieces.len() as isize;
        let here = vertex_pair(&contacts);
        if here != Some(pair) {
            if m.kind == MotionKind::Rotate {
                let why = Rejection::ContactChanges { piece, contacts };
                return Ok(out.stopped(pos, why, Fails::Past(toward)));
            }
            if i == 0 && !out.pieces.is_empty() {
                return Err(Rejection::Mismatch(format!(
                    "{m}: piece {piece} at {sample} has contacts {contacts:?}"
                )));
            }
            // The turning palm rolled past an edge at `pos`.
            match pair_after(ctx, m, &pos, sample, Some(pair))? {
                After::Pair(p, cuts) => (pair, ahead) = (p, cuts),
                After::SameVertex(vertex) => {
                    return Ok(out.stopped(
                        pos,
                        Rejection::SameVertex { piece, vertex },
                        Fails::Past(toward),
                    ));
                }
            }
            i = 0;
            continue;
        }
        if !matches!(label, StaticLabel::Equilibrium(_)) {
            return Ok(out.stopped(pos, leaves(piece, &sample, label), Fails::Past(toward)));
        }
        out.pieces.push(Piece {
            sample,
            contacts,
            label,
        });
        if i == ahead.len() {
            return Ok(out);
        }
        out.cuts.push(next.clone());
        pos = next;
        toward.clear();
        i += 1;
    }
}

/// The angles of `all` strictly inside the motion's arc from `from` to `to`, in the motion's
/// order.
fn on_arc(m: &Motion, mut all: Vec<Angle>, from: &Angle, to: &Angle) -> Vec<Angle> {
    all.sort_by(|x, y| x.cmp_from_zero(y));
    all.dedup();
    in_motion_order(m, &all, from, to)
}

/// Follows a REGRIP of palm `palm` while the other palm lies flush on edge `edge`, from the
/// followed start `out` (in equilibrium). The part and the flush palm stay put, so the turning
/// palm touches one vertex between consecutive places where it could pass flush over an edge
/// of the part ([`Scene::turning_contact_changes`]); on each such arc the label changes only
/// at the roots of the flush boundary set of the vertex it touches
/// ([`Scene::flush_boundary_set`]). Those places and roots are the cuts, and every piece
/// between them is sampled once, as [`follow`] samples a vertex pair's.
fn follow_flush(
    ctx: &Ctx,
    m: &Motion,
    (palm, edge): (usize, usize),
    mut out: Followed,
) -> Result<Followed, Rejection> {
    let n = ctx.base.part().len();
    let ends = [edge, (edge + 1) % n];
    let roots = |polys: Vec<(ZPoly, usize)>| -> Vec<Angle> {
        polys
            .iter()
            .flat_map(|(p, formal)| Angle::roots_of(p, *formal))
            .collect()
    };
    let mut pos = m.from().clone();
    let changes = on_arc(m, roots(ctx.base.turning_contact_changes()), &pos, &m.to);
    let arcs = changes.len() + 1;
    for (k, arc_end) in changes.into_iter().chain([m.to.clone()]).enumerate() {
        // The vertex the turning palm touches all along this arc.
        let probe = m.rational_between(&pos, &arc_end);
        let (_, held) = ctx.outcome_at(&m.at(&probe))?;
        let b = match (held.get(1 - palm), held.get(palm)) {
            (Some(&ContactKind::Edge(e)), Some(&ContactKind::Vertex(b))) if e == edge => b,
            _ => {
                return Err(Rejection::Mismatch(format!(
                    "{m}: contacts {held:?} at {probe}, between the turning palm's contact changes"
                )))
            }
        };
        let piece = out.pieces.len() as isize;
        if ends.contains(&b) {
            return Ok(out.stopped(
                pos,
                Rejection::SameVertex { piece, vertex: b },
                Fails::Past(vec![arc_end]),
            ));
        }
        let set = ctx
            .base
            .flush_boundary_set(palm, edge, b)
            .ok_or(Rejection::StillPalmFlush {
                palm: 1 - palm,
                edge,
            })?;
        let cuts = on_arc(m, roots(set), &pos, &arc_end);
        let last = cuts.len();
        for (i, next) in cuts.into_iter().chain([arc_end.clone()]).enumerate() {
            let sample = m.rational_between(&pos, &next);
            let (label, contacts) = ctx.outcome_at(&m.at(&sample))?;
            let piece = out.pieces.len() as isize;
            if contacts != held {
                return Err(Rejection::Mismatch(format!(
                    "{m}: piece {piece} at {sample} has contacts {contacts:?}, not {held:?}"
                )));
            }
            if !matches!(label, StaticLabel::Equilibrium(_)) {
                return Ok(out.stopped(
                    pos,
                    leaves(piece, &sample, label),
                    Fails::Past(vec![next]),
                ));
            }
            out.pieces.push(Piece {
                sample,
                contacts,
                label,
            });
            if k + 1 == arcs && i == last {
                return Ok(out);
            }
            out.cuts.push(next.clone());
            pos = next;
        }
    }
    unreachable!("the last arc ends at the motion's end")
}

/// Builds the certificate of a motion, or says where it fails.
pub fn certify(task: &Task, m: &Motion) -> Result<Certificate, Rejection> {
    certify_by(task, m, KernelChoice::Exact)
}

/// [`certify`], with the pieces' labels decided by `kernel` (its cuts are exact either way).
pub fn certify_by(task: &Task, m: &Motion, kernel: KernelChoice) -> Result<Certificate, Rejection> {
    let cache = MotionCache::with_kernel(task, kernel);
    certify_in(&Ctx::new(&cache, &m.start)?, m)
}

/// [`certify`], reusing a scene of the task at the start's orientation (and its cached
/// boundary sets): for many motions from one slice.
pub fn certify_with(task: &Task, scene: &Scene, m: &Motion) -> Result<Certificate, Rejection> {
    Certifier::new(&MotionCache::new(task), scene, &m.start)?.certify_alone(m)
}

/// Certifies and walks many motions from one start, sharing the work: the boundary sets of
/// the start's scene, and, through a [`MotionCache`] shared with other starts, every root of
/// every vertex pair's boundary polynomials along each kind of motion and every outcome at
/// a piece's sample, found once.
pub struct Certifier<'a> {
    ctx: Ctx<'a>,
    start: Config,
    /// The walks from the start, each followed once by kind and direction: a motion's
    /// certificate is read off the walk along its line (see [`along`]).
    walks: RefCell<HashMap<(MotionKind, bool), Walked>>,
}

/// A walk followed round the circle, or why it could not be.
type Walked = Result<Rc<Followed>, Rejection>;

impl<'a> Certifier<'a> {
    /// A certifier for motions from `start` of the cache's task, reusing `scene`'s cached
    /// boundary sets when it is at the start's orientation.
    pub fn new(
        cache: &'a MotionCache<'a>,
        scene: &Scene,
        start: &Config,
    ) -> Result<Certifier<'a>, Rejection> {
        Ok(Certifier {
            ctx: Ctx::sharing(cache, scene, start)?,
            start: start.clone(),
            walks: RefCell::default(),
        })
    }

    /// [`certify`] a motion from the start: read off the walk along its line and direction
    /// when that walk holds up to the motion's end, followed on its own otherwise.
    pub fn certify(&self, m: &Motion) -> Result<Certificate, Rejection> {
        if m.start != self.start {
            return self.certify_alone(m);
        }
        if let Ok(walked) = self.around(m.kind, m.ccw) {
            if let Some(cert) = along(&self.ctx, m, &walked)? {
                return Ok(cert);
            }
        }
        certify_in(&self.ctx, m)
    }

    /// [`certify`] a motion from the start on its own, without walking its line: cheaper than
    /// [`Certifier::certify`] for the one motion along its line and direction from the start,
    /// and the same certificate.
    pub fn certify_alone(&self, m: &Motion) -> Result<Certificate, Rejection> {
        if m.start != self.start {
            return Err(Rejection::Malformed(
                "the motion does not start where the certifier does".into(),
            ));
        }
        certify_in(&self.ctx, m)
    }

    /// [`walk`] from the start.
    pub fn walk(&self, kind: MotionKind, ccw: bool) -> Result<Walk, Rejection> {
        let walked = self.around(kind, ccw)?;
        Ok(walk_of(kind, &self.start, ccw, &walked))
    }

    /// The walk of `kind` from the start round the circle, followed once.
    fn around(&self, kind: MotionKind, ccw: bool) -> Walked {
        if let Some(hit) = self.walks.borrow().get(&(kind, ccw)) {
            return hit.clone();
        }
        let walked = around(&self.ctx, kind, &self.start, ccw).map(Rc::new);
        self.walks.borrow_mut().insert((kind, ccw), walked.clone());
        walked
    }
}

/// The certificate of `m` read off `walked`, the walk from its start along its line and
/// direction, when the walk's good pieces reach the motion's end, or the walk's failure when
/// following `m` meets it just as the walk did; `None` when neither is known (or the motion
/// does not move), and the motion must be followed on its own.
///
/// Following `m` meets exactly the walk's cuts before its end and, on each piece before the
/// last, the walk's sample: its cuts are the same cached roots, and every probe before the last
/// piece is the walk's. Only the last piece differs: it ends at the motion's end, so its sample
/// is taken afresh, as following `m` takes it. When the contacts there are the walk's on that
/// piece and the label an equilibrium, following `m` would push that piece and stop; anything
/// else falls back to following it.
fn along(ctx: &Ctx, m: &Motion, walked: &Followed) -> Result<Option<Certificate>, Rejection> {
    let from = m.from();
    if from == &m.to {
        return Ok(None);
    }
    // The walk's cuts are in the motion's order from the start: those before the end first.
    let j = walked
        .cuts
        .partition_point(|c| m.passes_between(from, c, &m.to));
    let Some(held) = walked.pieces.get(j) else {
        // The motion ends past the walk's last good piece: it fails as the walk does when it
        // goes past every arc the walk's failing piece was sampled on.
        let fails = match &walked.fails {
            Fails::Always => true,
            Fails::Past(ends) => ends.iter().all(|e| m.passes_between(from, e, &m.to)),
            Fails::Unknown => false,
        };
        return match (&walked.failure, fails) {
            (Some((_, why)), true) => Err(why.clone()),
            _ => Ok(None),
        };
    };
    let last_cut = if j == 0 { from } else { &walked.cuts[j - 1] };
    let sample = m.rational_between(last_cut, &m.to);
    let (label, contacts) = ctx.outcome_at(&m.at(&sample))?;
    if contacts != held.contacts || !matches!(label, StaticLabel::Equilibrium(_)) {
        return Ok(None);
    }
    let (end_label, _) = ctx.outcome_at(&m.end())?;
    if !matches!(end_label, StaticLabel::Equilibrium(_)) {
        return Err(Rejection::LeavesEquilibrium {
            piece: j as isize + 1,
            at_deg: m.to.to_degrees(),
            label: end_label,
        });
    }
    let mut pieces = walked.pieces[..j].to_vec();
    pieces.push(Piece {
        sample,
        contacts,
        label,
    });
    Ok(Some(Certificate {
        cuts: walked.cuts[..j].to_vec(),
        pieces,
        ends: [walked.start_label, end_label],
    }))
}

fn certify_in(ctx: &Ctx, m: &Motion) -> Result<Certificate, Rejection> {
    if m.from() == &m.to {
        return Err(Rejection::Malformed("the motion does not move".into()));
    }
    let f = follow(ctx, m)?;
    if let Some((_, why)) = f.failure {
        return Err(why);
    }
    let (end_label, _) = ctx.outcome_at(&m.end())?;
    if !matches!(end_label, StaticLabel::Equilibrium(_)) {
        return Err(Rejection::LeavesEquilibrium {
            piece: f.pieces.len() as isize,
            at_deg: m.to.to_degrees(),
            label: end_label,
        });
    }
    Ok(Certificate {
        cuts: f.cuts,
        pieces: f.pieces,
        ends: [f.start_label, end_label],
    })
}

/// Replays a motion from its exact data and checks the certificate against it: valid, or the
/// first failing step and why.
pub fn check(task: &Task, m: &Motion, cert: &Certificate) -> Result<(), Rejection> {
    let fresh = certify(task, m)?;
    if fresh.cuts.len() != cert.cuts.len() || fresh.cuts.iter().zip(&cert.cuts).any(|(a, b)| a != b)
    {
        return Err(Rejection::Mismatch(format!(
            "{} cuts along the motion, the certificate lists {}",
            fresh.cuts.len(),
            cert.cuts.len()
        )));
    }
    for (i, (a, b)) in fresh.pieces.iter().zip(&cert.pieces).enumerate() {
        if a.label != b.label || a.contacts != b.contacts {
            return Err(Rejection::Mismatch(format!(
                "piece {i}: the label is {:?}, the certificate says {:?}",
                a.label, b.label
            )));
        }
    }
    if fresh.ends != cert.ends {
        return Err(Rejection::Mismatch("the labels at the ends differ".into()));
    }
    Ok(())
}

/// A motion of `kind` from `start` followed as far as equilibrium (and, for a rotation, the
/// contacts) holds.
#[derive(Clone, Debug)]
pub struct Walk {
    /// The motion to a rational point of the last good piece (when there is one), with the
    /// certificate of that motion.
    pub farthest: Option<(Motion, Certificate)>,
    /// The cut where the walk stops; `None` when the whole circle keeps equilibrium. Equal to
    /// the start when it cannot move at all.
    pub stop: Option<Angle>,
    /// Why it stops there.
    pub why: Option<Rejection>,
}

/// Follows a motion of `kind` from `start`, `ccw` or not, as far as it stays certified.
pub fn walk(task: &Task, kind: MotionKind, start: &Config, ccw: bool) -> Result<Walk, Rejection> {
    let cache = MotionCache::new(task);
    walk_in(&Ctx::new(&cache, start)?, kind, start, ccw)
}

/// [`walk`], reusing a scene of the task at the start's orientation (and its cached boundary
/// sets): for many walks in one slice.
pub fn walk_with(
    task: &Task,
    scene: &Scene,
    kind: MotionKind,
    start: &Config,
    ccw: bool,
) -> Result<Walk, Rejection> {
    Certifier::new(&MotionCache::new(task), scene, start)?.walk(kind, ccw)
}

fn walk_in(ctx: &Ctx, kind: MotionKind, start: &Config, ccw: bool) -> Result<Walk, Rejection> {
    Ok(walk_of(kind, start, ccw, &around(ctx, kind, start, ccw)?))
}

/// A motion of `kind` from `start` followed round the whole circle but the start, as far as
/// it stays certified.
fn around(ctx: &Ctx, kind: MotionKind, start: &Config, ccw: bool) -> Result<Followed, Rejection> {
    let mut probe = Motion {
        kind,
        start: start.clone(),
        to: Angle::zero(),
        ccw,
    };
    probe.to = probe.from().clone();
    follow(ctx, &probe)
}

/// The walk a motion of `kind` from `start` followed round the circle makes.
fn walk_of(kind: MotionKind, start: &Config, ccw: bool, f: &Followed) -> Walk {
    let (stop, why) = f.failure.clone().unzip();
    let farthest = f.pieces.last().map(|last| {
        let motion = Motion {
            kind,
            start: start.clone(),
            to: last.sample.clone(),
            ccw,
        };
        let certificate = Certificate {
            cuts: f.cuts.clone(),
            pieces: f.pieces.clone(),
            ends: [f.start_label, f.start_label],
        }
        .prefix(f.pieces.len() - 1);
        (motion, certificate)
    });
    Walk {
        farthest,
        stop,
        why,
    }
}

/// How far a motion of `kind` from `start` can go, `ccw` or not, keeping equilibrium (and, for
/// a rotation, its contacts): the first cut beyond which that fails, or `None` when the whole
/// circle keeps it.
pub fn limit(
    task: &Task,
    kind: MotionKind,
    start: &Config,
    ccw: bool,
) -> Result<Option<Angle>, Rejection> {
    Ok(walk(task, kind, start, ccw)?.stop)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The arc found by binary search is the one found by testing and sorting every angle,
    /// for arcs that wrap or not, ends on a listed angle or between them, and the whole circle.
    #[test]
    fn ccw_arc_matches_test_and_sort() {
        let deg = |d: f64| Angle::dyadic_near_degrees(d, 0.01);
        let mut sorted: Vec<Angle> = [-170.0, -90.0, -30.0, 0.0, 45.0, 120.0, 179.0]
            .map(deg)
            .into_iter()
            .chain([Angle::HalfTurn])
            .collect();
        sorted.sort_by(|a, b| a.cmp_from_zero(b));
        let ends = [-170.0, -100.0, -30.0, 0.0, 10.0, 120.0, 150.0]
            .map(deg)
            .into_iter()
            .chain([Angle::HalfTurn]);
        let ends: Vec<Angle> = ends.collect();
        for from in &ends {
            for to in &ends {
                let mut want: Vec<Angle> = sorted
                    .iter()
                    .filter(|r| r.is_strictly_between_ccw(from, to))
                    .cloned()
                    .collect();
                crate::arrangement::sort_along(&mut want, from);
                assert_eq!(ccw_arc(&sorted, from, to), want, "from {from} to {to}");
            }
        }
    }
}
