//! Labels: the paper's one-letter code for what the palms can do at a configuration, and the
//! full classification behind it.

use std::fmt;

use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use serde::Serialize;

use crate::algebra::{ExactKernel, F64Kernel, Kernel, KernelChoice};

use super::boundary_poly::{Boundary, BoundaryKind};
use super::cone::{ConeEdge, SlipDir};
use super::contact::ContactKind;
use super::dynamics::{InitialMotion, MotionCode, MotionStart};
use super::scene::Scene;
use super::statics::{ContactPredicate, SlidingModes, StaticOutcome, StaticPredicate};

/// The label of a configuration, printed as the paper's one-letter code: a hexadecimal digit
/// (the sliding modes) when equilibrium is possible, a letter from [`MotionCode`] otherwise.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Label {
    /// The part can be held; the digit's bits say which quasi-static slips are possible.
    Equilibrium(SlidingModes),
    /// The part cannot be held; how it starts to move.
    NoEquilibrium(MotionCode),
}

impl Label {
    /// The one-letter code.
    pub fn letter(self) -> char {
        match self {
            Label::Equilibrium(s) => s.digit(),
            Label::NoEquilibrium(m) => m.letter(),
        }
    }

    /// The label with the motion detail dropped: what the boundary set certifies.
    pub fn statics(self) -> StaticLabel {
        match self {
            Label::Equilibrium(s) => StaticLabel::Equilibrium(s),
            Label::NoEquilibrium(_) => StaticLabel::NoEquilibrium,
        }
    }

    /// A sentence for reports, naming the surfaces as given (e.g. `["palm 1", "palm 2"]`).
    pub fn meaning(self, surfaces: &[&str]) -> String {
        match self {
            Label::Equilibrium(s) if s.0 == 0 => {
                "equilibrium possible; no contact can slip quasi-statically".into()
            }
            Label::Equilibrium(s) => {
                let mut parts = Vec::new();
                for (i, name) in surfaces.iter().enumerate() {
                    for d in SlipDir::BOTH {
                        if s.allows(i, d) {
                            parts.push(format!("slip {}{} on {name}", d.symbol(), i + 1));
                        }
                    }
                }
                format!("equilibrium possible; the part can {}", parts.join(", "))
            }
            Label::NoEquilibrium(m) => format!("no equilibrium; the part {}", m.meaning()),
        }
    }
}

impl fmt::Display for Label {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.letter())
    }
}

/// The part of a [`Label`] decided by statics alone. Within one vertex-pair rectangle of a slice
/// it changes only where a polynomial of [`Scene::boundary_set`] changes sign.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StaticLabel {
    /// Equilibrium possible, with these sliding modes.
    Equilibrium(SlidingModes),
    /// Equilibrium impossible.
    NoEquilibrium,
}

/// Where a friction-cone edge line crosses the centre-of-mass vertical.
#[derive(Clone, Debug, Serialize)]
pub struct VerticalCrossing {
    /// Surface index (0 or 1).
    pub surface: usize,
    /// Part vertex the edge line starts from.
    pub vertex: usize,
    /// Which edge.
    pub edge: ConeEdge,
    /// Height above the centre of mass, mm; `None` when the edge line is vertical.
    pub y_mm: Option<f64>,
    /// The exact height: `p/q`, or `p/q/√r` for a rational r at an orientation whose tan-half
    /// is irrational.
    pub y_exact: Option<String>,
}

/// The paper's key point of a sliding mode (Figures 12, 14, 16): where the slipping contact's
/// opposing edge line crosses the centre-of-mass vertical, and whether that point lies inside the
/// other contact's two-sided friction cone.
#[derive(Clone, Debug, Serialize)]
pub struct KeyPoint {
    /// The slipping surface.
    pub surface: usize,
    /// The slip direction.
    pub dir: SlipDir,
    /// Height above the centre of mass, mm (`None` when the edge line is vertical).
    pub y_mm: Option<f64>,
    /// Whether the key point lies inside the other contact's two-sided cone.
    pub inside_other_cone: Option<bool>,
    /// Whether the exact wrench test allows the slip (the authoritative answer; the key point
    /// is the paper's picture of it).
    pub possible: bool,
}

/// Everything the mechanics says about one configuration.
#[derive(Clone, Debug, Serialize)]
pub struct Classification {
    /// Which kernel decided the static part.
    pub kernel: &'static str,
    /// Contacts, in surface order.
    pub contacts: Vec<ContactKind>,
    /// The label.
    pub label: Label,
    /// The label's code.
    pub letter: char,
    /// The label in words.
    pub meaning: String,
    /// The static outcome.
    pub statics: StaticOutcome,
    /// Consistent starts of motion, decided exactly: computed without equilibrium, or when a
    /// contact starts out sliding.
    pub motions: Vec<MotionStart>,
    /// The code of those motions, when they were computed.
    pub motion: Option<MotionCode>,
    /// Where each cone edge line crosses the centre-of-mass vertical.
    pub crossings: Vec<VerticalCrossing>,
    /// The key point of every sliding mode (two vertex contacts only).
    pub key_points: Vec<KeyPoint>,
    /// Boundary polynomials that vanish exactly here: the configuration lies on them.
    pub on_boundaries: Vec<BoundaryKind>,
}

fn q2f(x: &BigRational) -> f64 {
    x.to_f64().unwrap_or(f64::NAN)
}

impl StaticOutcome {
    /// The static label.
    pub fn label(&self) -> StaticLabel {
        if self.equilibrium {
            StaticLabel::Equilibrium(self.sliding)
        } else {
            StaticLabel::NoEquilibrium
        }
    }
}

impl StaticLabel {
    /// The one-letter code: the hexadecimal digit, or `-` without equilibrium.
    pub fn letter(self) -> char {
        match self {
            StaticLabel::Equilibrium(s) => s.digit(),
            StaticLabel::NoEquilibrium => '-',
        }
    }
}

impl Scene {
    /// The static outcome (contacts, equilibrium, sliding modes), decided by kernel `K`.
    pub fn static_outcome<K: Kernel>(&self) -> StaticOutcome {
        let contacts = K::decide(&ContactPredicate {
            inputs: &self.inputs,
        });
        K::decide(&StaticPredicate {
            inputs: &self.inputs,
            contacts: &contacts,
        })
    }

    /// [`Scene::static_outcome`] decided by a kernel chosen at run time.
    pub fn static_outcome_by(&self, kernel: KernelChoice) -> StaticOutcome {
        match kernel {
            KernelChoice::Exact => self.static_outcome::<ExactKernel>(),
            KernelChoice::F64 => self.static_outcome::<F64Kernel>(),
        }
    }

    /// The label, with the static part decided by `K` and the motion classification (when
    /// there is no equilibrium) decided exactly.
    pub fn label<K: Kernel>(&self) -> Label {
        self.label_of(&self.static_outcome::<K>())
    }

    /// The label from an already decided static outcome: the motion classification (from rest,
    /// decided exactly) is added when there is no equilibrium.
    pub fn label_of(&self, s: &StaticOutcome) -> Label {
        if s.equilibrium {
            return Label::Equilibrium(s.sliding);
        }
        let motions = self.consistent_motions(&s.contacts, &[]);
        Label::NoEquilibrium(MotionCode::of_all(&motions, self.surfaces().len()))
    }

    /// The static label (equilibrium and sliding modes, or no equilibrium) decided by `K`.
    pub fn static_label<K: Kernel>(&self) -> StaticLabel {
        self.static_outcome::<K>().label()
    }

    /// Whether the part, at rest with every surface still, can only stay: equilibrium is
    /// possible and, of the contact modes the dynamics allows from rest, staying put is the
    /// only consistent one. Decided exactly.
    ///
    /// Statics alone often leaves a two-palm grasp ambiguous: the part can stay (for some
    /// squeeze between the palms), but it could also start to slide or roll. The physics
    /// engine then often does the other thing. In the planner's search on the Figure 4 task
    /// (`plan --simulate`), a REGRIP or ROTATE between two unambiguous configurations executed
    /// in the engine 61 times in 63, and one with an ambiguous end 14 times in 98.
    pub fn stays_unambiguously(&self) -> bool {
        self.stays_unambiguously_by(KernelChoice::Exact)
    }

    /// [`Scene::stays_unambiguously`] with the statics decided by `kernel` (the contact modes
    /// are decided exactly whatever the kernel).
    pub fn stays_unambiguously_by(&self, kernel: KernelChoice) -> bool {
        let statics = self.static_outcome_by(kernel);
        let at_rest = vec![InitialMotion::AtRest; self.surfaces().len()];
        statics.equilibrium
            && self
                .consistent_motions_up_to(&statics.contacts, &at_rest, 2)
                .len()
                == 1
    }

    /// The full classification, decided by `K` (statics) and exactly (motions, crossings and
    /// boundaries).
    pub fn classify<K: Kernel>(&self, initial: &[InitialMotion]) -> Classification {
        let statics = self.static_outcome::<K>();
        let motions = if statics.equilibrium && initial.iter().all(|m| *m == InitialMotion::AtRest)
        {
            Vec::new()
        } else {
            self.consistent_motions(&statics.contacts, initial)
        };
        let surfaces = self.surfaces().len();
        let motion = (!motions.is_empty() || !statics.equilibrium)
            .then(|| MotionCode::of_all(&motions, surfaces));
        let label = match motion {
            Some(m) if !statics.equilibrium => Label::NoEquilibrium(m),
            _ => Label::Equilibrium(statics.sliding),
        };
        let names: Vec<&str> = self.surfaces().iter().map(|s| s.support.name()).collect();
        let exact = if K::NAME == ExactKernel::NAME {
            statics.clone()
        } else {
            self.static_outcome::<ExactKernel>()
        };
        let on_boundaries = match exact.contacts.as_slice() {
            [ContactKind::Vertex(a), ContactKind::Vertex(b)] => self
                .boundary_set_shared(*a, *b)
                .iter()
                .filter(|b: &&Boundary| b.vanishes_at(self))
                .map(|b| b.kind)
                .collect(),
            _ => Vec::new(),
        };
        Classification {
            kernel: K::NAME,
            contacts: statics.contacts.clone(),
            letter: label.letter(),
            meaning: label.meaning(&names),
            label,
            crossings: self.crossings(&exact.contacts),
            key_points: self.key_points(&exact),
            motions,
            motion,
            statics,
            on_boundaries,
        }
    }

    /// The exact cone edge directions `[e⁻, e⁺]` of surface `i`.
    fn edge_dirs(&self, i: usize) -> [[BigRational; 2]; 2] {
        self.surfaces()[i].directions().e
    }

    /// The height above the centre of mass where the line through `p` along `d` crosses the
    /// vertical, or `None` when the line is vertical.
    fn crossing(p: &[BigRational; 2], d: &[BigRational; 2]) -> Option<BigRational> {
        if d[0].is_zero() {
            return None;
        }
        Some(&p[1] - &p[0] * &d[1] / &d[0])
    }

    /// The scale `s` of [`Scene::world_offset`], in f64 for the heights reported in mm.
    fn offset_scale(&self) -> f64 {
        q2f(&self.offset_scale_sq()).sqrt()
    }

    fn crossings(&self, contacts: &[ContactKind]) -> Vec<VerticalCrossing> {
        let m = self.part().len();
        let (s2, scale) = (self.offset_scale_sq(), self.offset_scale());
        // Heights from the offsets are s times the true ones.
        let exact = |y: &BigRational| {
            if s2.is_one() {
                y.to_string()
            } else {
                format!("{y}/√{s2}")
            }
        };
        let mut out = Vec::new();
        for (i, c) in contacts.iter().enumerate() {
            let dirs = self.edge_dirs(i);
            for j in c.vertices(m) {
                let p = self.world_offset(j);
                for (k, edge) in ConeEdge::BOTH.into_iter().enumerate() {
                    let y = Self::crossing(&p, &dirs[k]);
                    out.push(VerticalCrossing {
                        surface: i,
                        vertex: j,
                        edge,
                        y_mm: y.as_ref().map(|y| q2f(y) / scale),
                        y_exact: y.map(|y| exact(&y)),
                    });
                }
            }
        }
        out
    }

    fn key_points(&self, statics: &StaticOutcome) -> Vec<KeyPoint> {
        let (a, b) = match statics.contacts.as_slice() {
            [ContactKind::Vertex(a), ContactKind::Vertex(b)] => (*a, *b),
            _ => return Vec::new(),
        };
        let pts = [self.world_offset(a), self.world_offset(b)];
        let scale = self.offset_scale();
        let mut out = Vec::new();
        for i in 0..2 {
            let other = 1 - i;
            let od = self.edge_dirs(other);
            for dir in SlipDir::BOTH {
                let d = &self.edge_dirs(i)[usize::from(dir.opposing_edge() == ConeEdge::Plus)];
                let y = Self::crossing(&pts[i], d);
                // Inside the two-sided cone at the other contact: the offset from it lies
                // between the two edge lines, i.e. the two cross products differ in sign.
                let inside = y.as_ref().map(|y| {
                    let off = [-pts[other][0].clone(), y - &pts[other][1]];
                    let c = |e: &[BigRational; 2]| &e[0] * &off[1] - &e[1] * &off[0];
                    let (c0, c1) = (c(&od[0]), c(&od[1]));
                    c0.is_zero() || c1.is_zero() || c0.is_positive() != c1.is_positive()
                });
                out.push(KeyPoint {
                    surface: i,
                    dir,
                    y_mm: y.as_ref().map(|y| q2f(y) / scale),
                    inside_other_cone: inside,
                    possible: statics.sliding.allows(i, dir),
                });
            }
        }
        out
    }
}
