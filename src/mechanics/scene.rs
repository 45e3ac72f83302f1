//! A scene: the part at an orientation θ, touched by flat surfaces (the palms, or a table).

use crate::HashMap;
use num_rational::BigRational;
use num_traits::{One, Signed};
use std::sync::{Arc, Mutex, OnceLock};

use serde::Serialize;

use crate::algebra::{Angle, Rat, Rotation};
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
    /// An angle without a rational tangent cannot be an exact scene input.
    #[error(
        "{what}: the angle must have a rational tangent (make it with Angle::from_degrees, or \
         Angle::from_direction for a palm flush on an edge)"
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
    /// A rational positive multiple of `(cos θ, sin θ)` ([`Angle::direction`]).
    pub(crate) theta: [Rat; 2],
    /// A rational positive multiple of each surface's `(cos φ, sin φ)`.
    pub(crate) phi: Vec<[Rat; 2]>,
    /// Each surface's μ.
    pub(crate) mu: Vec<Rat>,
}

/// A rational positive multiple of `(cos φ, sin φ)`: `(1 − t², 2t)` for a rational
/// `t = tan(φ/2)`, `(−1, 0)` for 180°, and the direction itself for an angle made by
/// [`Angle::from_direction`] (a palm flush on an edge of irrational length). Angles without a
/// rational tangent are refused.
pub(crate) fn direction_of(a: &Angle, what: &str) -> Result<[BigRational; 2], SceneError> {
    a.direction()
        .map(|(x, y)| [x, y])
        .ok_or_else(|| SceneError::IrrationalAngle {
            what: what.to_string(),
        })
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
    /// A scene from its parts. Angles must have rational tangents ([`Angle::direction`]):
    /// a rational tan-half, 180°, or a flush angle made by [`Angle::from_direction`].
    pub fn new(part: Part, theta: Angle, surfaces: Vec<Surface>) -> Result<Scene, SceneError> {
        if surfaces.is_empty() || surfaces.len() > 2 {
            return Err(SceneError::SurfaceCount(surfaces.len()));
        }
        let theta_dir = direction_of(&theta, "θ")?;
        let mut phi = Vec::new();
        let mut mu = Vec::new();
        for s in &surfaces {
            let what = format!("φ of {}", s.support.name());
            phi.push(direction_of(&s.phi, &what)?.map(Rat::new));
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
            theta: theta_dir.map(Rat::new),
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
        let dir = direction_of(phi, "").map_err(|_| SceneError::IrrationalAngle {
            what: format!("φ of {}", self.surfaces[i].support.name()),
        })?;
        self.inputs.phi[i] = dir.map(Rat::new);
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

    /// Part vertex `j`'s offset from the centre of mass in the world, exactly, times the
    /// scene's [offset scale](Scene::offset_scale_sq) `s`: `s·R(θ)·vⱼ`, mm. `s = 1` when θ has
    /// a rational tan-half; otherwise `s = |d|` for θ's rational direction `d`, and the offsets
    /// are rational where `R(θ)·vⱼ` is not. One `s` scales every vertex alike, and no cone or
    /// sign test can see it.
    pub fn world_offset(&self, j: usize) -> [BigRational; 2] {
        let offsets = self.offsets.get_or_init(|| {
            // s·R(θ): the rotation itself, or θ's direction as its unnormalised entries.
            let r = self.theta.rotation().unwrap_or_else(|| {
                let (cos, sin) = self
                    .theta
                    .direction()
                    .expect("scene angles have rational directions by construction");
                Rotation { cos, sin }
            });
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

    /// Part vertex `j`'s true offset from the centre of mass in the world, mm, rounded to f64
    /// (the exact [`Scene::world_offset`] divided by its scale): for drawing and reports.
    pub fn world_offset_f64(&self, j: usize) -> [f64; 2] {
        let s = crate::algebra::to_f64(&self.offset_scale_sq()).sqrt();
        self.world_offset(j).map(|c| crate::algebra::to_f64(&c) / s)
    }

    /// `s²` for the scale `s` of [`Scene::world_offset`]: 1 when θ has a rational tan-half,
    /// `|d|²` (rational) for θ's direction `d` otherwise. Lengths and inertias read from the
    /// offsets are `s` and `s²` times their true values.
    pub fn offset_scale_sq(&self) -> BigRational {
        if self.theta.projective_rational_tan_half().is_some() {
            return BigRational::one();
        }
        let (x, y) = self
            .theta
            .direction()
            .expect("scene angles have rational directions by construction");
        &x * &x + &y * &y
    }
}

/// A rational positive multiple of `(cos φ, sin φ)`: the unit vector when φ's tan-half is
/// rational (or φ = 180°), the angle's [`Angle::direction`] otherwise.
pub(crate) fn unit(a: &Angle) -> [BigRational; 2] {
    match a.rotation() {
        Some(r) => [r.cos, r.sin],
        None => {
            direction_of(a, "φ").expect("scene angles have rational directions by construction")
        }
    }
}

/// Exact normal, tangent and cone edges `[e⁻, e⁺]` of a surface: `|n| = |t| = 1` when φ has a
/// rational tan-half, all three scaled by `|n|` alike otherwise ([`unit`]).
pub(crate) struct ExactDirections {
    pub(crate) n: [BigRational; 2],
    pub(crate) t: [BigRational; 2],
    pub(crate) e: [[BigRational; 2]; 2],
}

impl ExactDirections {
    /// The tangent `t`, `n` turned a quarter left, and the cone edges `[n − μt, n + μt]` of
    /// the contact normal `n` (of any length; `t` and the edges are as long) and friction `mu`.
    pub(crate) fn of_normal(n: [BigRational; 2], mu: &BigRational) -> ExactDirections {
        let t = [-n[1].clone(), n[0].clone()];
        let e = [-mu.clone(), mu.clone()].map(|k| [&n[0] + &k * &t[0], &n[1] + &k * &t[1]]);
        ExactDirections { n, t, e }
    }
}

impl Surface {
    pub(crate) fn directions(&self) -> ExactDirections {
        ExactDirections::of_normal(unit(&self.phi), &self.mu)
    }

    /// The exact contact normal `n = (cos φ, sin φ)`, pointing into the part; a rational
    /// positive multiple of it when φ's tan-half is irrational (a flush angle).
    pub fn normal(&self) -> [BigRational; 2] {
        self.directions().n
    }

    /// The exact friction-cone edge directions `[e⁻, e⁺] = [n − μt, n + μt]`: the two lines of
    /// action of a slipping contact's force, drawn as the paper's two-sided cones (scaled as
    /// [`Surface::normal`] is).
    pub fn cone_edges(&self) -> [[BigRational; 2]; 2] {
        self.directions().e
    }
}
