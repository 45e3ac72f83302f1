//! The scene file: one configuration of a part against one or two surfaces, as in the paper's
//! section 5 (a block between a table and a palm).
//!
//! ```json
//! {
//!   "name": "figure8",
//!   "part": { "vertices_mm": [[-30, -10], [30, -10], [30, 10], [-30, 10]] },
//!   "theta_deg": 20,
//!   "surfaces": [
//!     { "support": "table", "mu": 0.25 },
//!     { "support": "palm2", "phi_deg": 135, "mu": 0.25 }
//!   ]
//! }
//! ```
//!
//! `sliding` on a surface (`"+t"` or `"-t"`) says the part is already sliding that way relative
//! to it when the motion starts, as when a palm drags the part or slides out from under it.

use std::path::Path;

use num_rational::BigRational;
use num_traits::ToPrimitive;
use serde::Deserialize;

use crate::algebra::{Angle, ApproxAngle};
use crate::task::{
    check_friction, parse_json, read_file, Decimal, Part, PartFile, TaskError, MAX_ANGLE_DEG,
};

use super::cone::SlipDir;
use super::dynamics::InitialMotion;
use super::scene::{Scene, Support, Surface};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    #[serde(default)]
    name: Option<String>,
    #[serde(default)]
    description: Option<String>,
    #[serde(deserialize_with = "crate::task::object")]
    part: PartFile,
    theta_deg: Decimal,
    #[serde(deserialize_with = "crate::task::objects")]
    surfaces: Vec<SurfaceFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SurfaceFile {
    support: SupportFile,
    #[serde(default)]
    phi_deg: Option<Decimal>,
    mu: Decimal,
    #[serde(default)]
    sliding: Option<SlidingFile>,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case")]
enum SupportFile {
    Palm1,
    Palm2,
    Table,
}

#[derive(Debug, Clone, Copy, Deserialize)]
enum SlidingFile {
    #[serde(rename = "+t")]
    Plus,
    #[serde(rename = "-t")]
    Minus,
}

/// A scene read from a file, with how its angles were made exact.
#[derive(Clone, Debug)]
pub struct LoadedScene {
    /// A short name.
    pub name: String,
    /// Free text from the file.
    pub description: Option<String>,
    /// The scene.
    pub scene: Scene,
    /// The initial relative motion at each surface.
    pub initial: Vec<InitialMotion>,
    /// θ and each φ as requested and as made exact.
    pub angles: Vec<(String, ApproxAngle)>,
}

/// An input angle in degrees, at most [`MAX_ANGLE_DEG`] either way.
fn degrees(field: &str, d: &BigRational) -> Result<f64, TaskError> {
    let deg = d.to_f64().unwrap_or(f64::NAN);
    if deg.abs() <= MAX_ANGLE_DEG as f64 {
        Ok(deg)
    } else {
        Err(TaskError::invalid(
            field,
            format!("{deg:e}° is beyond ±{MAX_ANGLE_DEG}°"),
        ))
    }
}

/// Reads and validates a scene file.
pub fn load_scene(path: &Path) -> Result<LoadedScene, TaskError> {
    let text = read_file(path)?;
    let default_name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scene".to_string());
    scene_from_json(&text, &default_name)
}

/// Reads and validates a scene from its JSON text; `default_name` names it when the text
/// does not.
pub fn scene_from_json(text: &str, default_name: &str) -> Result<LoadedScene, TaskError> {
    let file: SceneFile = parse_json(text)?;
    let part = Part::from_file(&file.part)?;
    if file.surfaces.is_empty() || file.surfaces.len() > 2 {
        return Err(TaskError::invalid(
            "surfaces",
            format!(
                "a scene has one or two surfaces, got {}",
                file.surfaces.len()
            ),
        ));
    }
    let theta = Angle::from_degrees(degrees("theta_deg", &file.theta_deg.0)?);
    let mut angles = vec![("theta".to_string(), theta.clone())];
    let mut surfaces = Vec::new();
    let mut initial = Vec::new();
    for (i, s) in file.surfaces.iter().enumerate() {
        let field = format!("surfaces[{i}]");
        let (support, phi) = match (s.support, &s.phi_deg) {
            (SupportFile::Table, None) => (Support::Table, Angle::from_degrees(90.0)),
            (SupportFile::Table, Some(_)) => {
                return Err(TaskError::invalid(
                    format!("{field}.phi_deg"),
                    "a table is horizontal (φ = 90°); leave phi_deg out",
                ))
            }
            (_, None) => {
                return Err(TaskError::invalid(
                    format!("{field}.phi_deg"),
                    "a palm needs its contact-normal angle phi_deg",
                ))
            }
            (palm, Some(d)) => (
                if matches!(palm, SupportFile::Palm1) {
                    Support::Palm1
                } else {
                    Support::Palm2
                },
                Angle::from_degrees(degrees(&format!("{field}.phi_deg"), &d.0)?),
            ),
        };
        let mu = check_friction(&format!("{field}.mu"), &s.mu.0)?;
        angles.push((format!("phi of {}", support.name()), phi.clone()));
        surfaces.push(Surface {
            support,
            phi: phi.angle,
            mu,
        });
        initial.push(match s.sliding {
            None => InitialMotion::AtRest,
            Some(SlidingFile::Plus) => InitialMotion::Sliding(SlipDir::Plus),
            Some(SlidingFile::Minus) => InitialMotion::Sliding(SlipDir::Minus),
        });
    }
    let scene = Scene::new(part, theta.angle, surfaces)
        .map_err(|e| TaskError::invalid("surfaces", e.to_string()))?;
    Ok(LoadedScene {
        name: file.name.unwrap_or_else(|| default_name.to_string()),
        description: file.description,
        scene,
        initial,
        angles,
    })
}
