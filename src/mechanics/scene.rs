//! A scene: the part at an orientation θ, touched by flat surfaces (the palms, or a table).

use crate::HashMap;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};
use std::sync::{Arc, Mutex, OnceLock};

use serde::Serialize;

use crate::algebra::{Angle, Rat};
use crate::task::{Part, Task};

use super::boundary_poly::Boundary;

/// Boundary sets by vertex pair.
pub(crate) type BoundaryCache = HashMap<(usize, usize), Arc<Vec<Boundary>>>;

/// Who a contact surface is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Support {
    /// Palm 1, the left palm.
    Palm1,
    /// Palm 2, the right palm.
    Palm2,
    /// A fixed horizontal table under the part (φ = 90°).
    Table,
}

impl Support {
    /// A short name for reports.
    pub fn name(self) -> &'static str {
        match self {
            Support::Palm1 => "palm 1",
            Support::Palm2 => "palm 2",
            Support::Table => "table",
        }
    }
}

/// A flat surface touching the part: its contact normal's angle φ and its friction.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Surface {
    /// Who it is.
    pub support: Support,
    /// The angle of its contact normal, which points from the surface into the part.
    pub phi: Angle,
    /// The Coulomb friction coefficient between it and the part.
    pub mu: BigRational,
}

/// Why a scene cannot be built.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SceneError {
    /// An angle whose tan-half is irrational cannot be an exact scene input.
    #[error(
        "{what}: the angle must have a rational tan-half-angle (make it with Angle::from_degrees)"
    )]
    IrrationalAngle {
        /// Which angle.
        what: String,
    },
    /// Friction must be positive.
    #[error("{what}: friction must be positive, got {mu}")]
    BadFriction {
        /// Which surface.
        what: String,
        /// The value given.
        mu: BigRational,
    },
    /// A scene needs one or two surfaces.
    #[error("a scene needs one or two contact surfaces, got {0}")]
    SurfaceCount(usize),
}

/// The exact inputs of a scene, each with its f64 approximations cached for the filtered kernel.
#[derive(Clone, Debug)]
pub(crate) struct Inputs {
    /// Part vertices relative to the centre of mass (shared by scenes of one part).
    pub(crate) vertices: Arc<Vec<[Rat; 2]>>,
    /// θ as a homogeneous tan-half pair `(c, d)` with `tan(θ/2) = d/c`.
    pub(crate) theta: [Rat; 2],
    /// Each surface's φ as a homogeneous tan-half pair.
    pub(crate) phi: Vec<[Rat; 2]>,
    /// Each surface's μ.
    pub(crate) mu: Vec<Rat>,
}

/// The homogeneous tan-half pair `(c, d)` of an angle: `(1, t)` for `t = tan(φ/2)`, `(0, 1)` for
/// 180°. `(c² − d², 2cd)` is then a positive multiple of `(cos φ, sin φ)`.
pub(crate) fn tan_half_pair(a: &Angle, what: &str) -> Result<[BigRational; 2], SceneError> {
    match a {
        Angle::HalfTurn => Ok([BigRational::zero(), BigRational::one()]),
        Angle::TanHalf(_) => a
            .rational_tan_half()
            .map(|t| [BigRational::one(), t.clone()])
            .ok_or_else(|| SceneError::IrrationalAngle {
                what: what.to_string(),
            }),
    }
}

/// A part at orientation θ touched by one or two surfaces. Each surface touches the part's vertex
/// (or edge) that is extreme against its normal.
///
/// ```
/// use twopalm::algebra::Angle;
/// use twopalm::mechanics::Scene;
/// use twopalm::task::Task;
/// let task = Task::load("fixtures/figure3.json".as_ref()).unwrap();
/// // Lying flat on a horizontal palm 1, with palm 2 facing it from the right.
/// let scene = Scene::two_palms(
///     &task,
///     Angle::zero(),
///     Angle::from_degrees(90.0).angle,
///     Angle::from_degrees(180.0).angle,
/// )
/// .unwrap();
/// assert_eq!(scene.surfaces().len(), 2);
/// ```
#[derive(Clone, Debug)]
pub struct Scene {
    part: Arc<Part>,
    theta: Angle,
    /// `R(θ)·vⱼ` for every vertex, exact; computed on first use and shared by copies.
    offsets: Arc<OnceLock<Vec<[BigRational; 2]>>>,
    /// Boundary sets by vertex pair, computed on first use and shared by copies (they depend
    /// on θ and friction, not on the palm angles).
    pub(crate) boundaries: Arc<Mutex<BoundaryCache>>,
    surfaces: Vec<Surface>,
    pub(crate) inputs: Inputs,
}

impl Scene {
    /// A scene from its parts. Angles must have rational tan-halves (or be 180°).
    pub fn new(part: Part, theta: Angle, surfaces: Vec<Surface>) -> Result<Scene, SceneError> {
        if surfaces.is_empty() || surfaces.len() > 2 {
            return Err(SceneError::SurfaceCount(surfaces.len()));
        }
        let theta_pair = tan_half_pair(&theta, "θ")?;
        let mut phi = Vec::new();
        let mut mu = Vec::new();
        for s in &surfaces {
            let what = format!("φ of {}", s.support.name());
            phi.push(tan_half_pair(&s.phi, &what)?.map(Rat::new));
            if !s.mu.is_positive() {
                return Err(SceneError::BadFriction {
                    what: s.support.name().to_string(),
                    mu: s.mu.clone(),
                });
            }
            mu.push(Rat::new(s.mu.clone()));
        }
        let inputs = Inputs {
            vertices: Arc::new(
                part.vertices()
                    .iter()
                    .map(|v| [Rat::new(v[0].clone()), Rat::new(v[1].clone())])
                    .collect(),
            ),
            theta: theta_pair.map(Rat::new),
            phi,
            mu,
        };
        Ok(Scene {
            part: Arc::new(part),
            theta,
            offsets: Arc::default(),
            boundaries: Arc::default(),
            surfaces,
            inputs,
        })
    }

    /// The same part, orientation and friction with the surfaces at new angles: cheaper than a
    /// new scene, since the part's exact inputs are shared.
    pub fn with_phis(&self, phis: &[Angle]) -> Result<Scene, SceneError> {
        let mut next = self.clone();
        for (i, phi) in phis.iter().enumerate().take(next.surfaces.len()) {
            next.set_phi(i, phi)?;
        }
        Ok(next)
    }

    /// Turns surface `i` (which must exist) to the angle `phi`, in place: labelling many
    /// configurations of one scene this way copies nothing.
    pub fn set_phi(&mut self, i: usize, phi: &Angle) -> Result<(), SceneError> {
        let pair = tan_half_pair(phi, "").map_err(|_| SceneError::IrrationalAngle {
            what: format!("φ of {}", self.surfaces[i].support.name()),
        })?;
        self.inputs.phi[i] = pair.map(Rat::new);
        self.surfaces[i].phi = phi.clone();
        Ok(())
    }

    /// The task's part between palm 1 at `phi1` and palm 2 at `phi2`.
    pub fn two_palms(
        task: &Task,
        theta: Angle,
        phi1: Angle,
        phi2: Angle,
    ) -> Result<Scene, SceneError> {
        Scene::new(
            task.part.clone(),
            theta,
            vec![
                Surface {
                    support: Support::Palm1,
                    phi: phi1,
                    mu: task.friction[0].clone(),
                },
                Surface {
                    support: Support::Palm2,
                    phi: phi2,
                    mu: task.friction[1].clone(),
                },
            ],
        )
    }

    /// The part resting on one palm.
    pub fn one_palm(
        part: Part,
        theta: Angle,
        phi: Angle,
        mu: BigRational,
    ) -> Result<Scene, SceneError> {
        Scene::new(
            part,
            theta,
            vec![Surface {
                support: Support::Palm1,
                phi,
                mu,
            }],
        )
    }

    /// The part between a horizontal table (the first surface) and a palm (the second), as in
    /// the paper's section 5.
    pub fn table_and_palm(
        part: Part,
        theta: Angle,
        table_mu: BigRational,
        palm_phi: Angle,
        palm_mu: BigRational,
    ) -> Result<Scene, SceneError> {
        Scene::new(
            part,
            theta,
            vec![
                Surface {
                    support: Support::Table,
                    phi: Angle::from_tan_half(BigRational::one()),
                    mu: table_mu,
                },
                Surface {
                    support: Support::Palm2,
                    phi: palm_phi,
                    mu: palm_mu,
                },
            ],
        )
    }

    /// The part.
    pub fn part(&self) -> &Part {
        &self.part
    }

    /// The part's orientation.
    pub fn theta(&self) -> &Angle {
        &self.theta
    }

    /// The contact surfaces, in order.
    pub fn surfaces(&self) -> &[Surface] {
        &self.surfaces
    }

    /// The exact rotation `R(θ)` applied to part vertex `j`: its offset from the centre of mass
    /// in the world, mm.
    pub fn world_offset(&self, j: usize) -> [BigRational; 2] {
        let offsets = self.offsets.get_or_init(|| {
            let r = self
                .theta
                .rotation()
                .expect("scene angles are rational by construction");
            self.part
                .vertices()
                .iter()
                .map(|v| {
                    let (x, y) = r.apply(&v[0], &v[1]);
                    [x, y]
                })
                .collect()
        });
        offsets[j % offsets.len()].clone()
    }
}

/// Exact `(cos φ, sin φ)` of a rational-tan-half angle, normalised.
pub(crate) fn unit(a: &Angle) -> [BigRational; 2] {
    let r = a
        .rotation()
        .expect("scene angles are rational by construction");
    [r.cos, r.sin]
}

/// Exact normal, tangent and cone edges `[e⁻, e⁺]` of a surface, normalised so that `|n| = 1`.
pub(crate) struct ExactDirections {
    pub(crate) n: [BigRational; 2],
    pub(crate) t: [BigRational; 2],
    pub(crate) e: [[BigRational; 2]; 2],
}

impl Surface {
    pub(crate) fn directions(&self) -> ExactDirections {
        let n = unit(&self.phi);
        let t = [-n[1].clone(), n[0].clone()];
        let e =
            [-self.mu.clone(), self.mu.clone()].map(|k| [&n[0] + &k * &t[0], &n[1] + &k * &t[1]]);
        ExactDirections { n, t, e }
    }

    /// The exact contact normal `n = (cos φ, sin φ)`, pointing into the part.
    pub fn normal(&self) -> [BigRational; 2] {
        self.directions().n
    }

    /// The exact friction-cone edge directions `[e⁻, e⁺] = [n − μt, n + μt]`: the two lines of
    /// action of a slipping contact's force, drawn as the paper's two-sided cones.
    pub fn cone_edges(&self) -> [[BigRational; 2]; 2] {
        self.directions().e
    }
}
