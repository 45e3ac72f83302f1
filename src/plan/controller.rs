//! The palm controller a plan file states for each step: how the palms are driven while the
//! step runs, so that an executor (a physics engine, a robot's wrist) drives them the same
//! way and does not guess.
//!
//! Palm 1 is always position-controlled: it carries the part, and the plan's poses are where
//! it is. Palm 2 is either position-controlled too, or, along its normal, follows a commanded
//! force through a stated stiffness, keeping its pose along its surface and its angle (a
//! force-limited wrist, a foam pad). Two rigid, position-driven palms on a rigid part leave
//! the squeeze between them to the position errors; a palm that follows a force does not.
//!
//! The clearance is the promise about interference: a position-controlled palm that is not
//! holding the part never closes in on it nearer than the clearance, and the two palms keep
//! it between them. Only a force-controlled palm comes in to touch
//! ([`crate::check::check_clearance`]).

use serde::{Deserialize, Serialize};

/// How far a position-controlled palm stops short of the part, and the palms of each other,
/// mm, in every plan this crate builds.
pub const PLAN_CLEARANCE_MM: f64 = 0.5;

/// Palm 2's normal stiffness in plans this crate builds, part weights per mm: it gives
/// 2.5 mm under the part's weight, as the paper's hard-foam palm does for Figure 3.
pub const PALM2_STIFFNESS_WEIGHTS_PER_MM: f64 = 0.4;

/// How palm 2 is driven along its normal.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Palm2Control {
    /// Palm 2 follows the trajectory's poses exactly.
    Position,
    /// Palm 2 follows its poses along its surface and in angle; along its normal it sits on a
    /// spring of the stated stiffness whose rest position is the commanded force's worth of
    /// give beyond the commanded surface, so that it presses with that force where its
    /// surface is at the commanded pose, and with more or less as the part pushes back.
    Force,
}

/// A step's palm controller, as the plan file records it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerJson {
    /// Palm 2 along its normal.
    pub palm2: Palm2Control,
    /// With `force`: palm 2's stiffness along its normal, part weights per mm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub palm2_stiffness_weights_per_mm: Option<f64>,
    /// With `force`: the commanded normal force, part weights (0 comes in until it touches
    /// and presses only with what the part's weight puts on it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub palm2_force_weights: Option<f64>,
    /// How near a position-controlled palm that is not holding the part may come to it, and
    /// the palms to each other, mm.
    pub clearance_mm: f64,
}

impl ControllerJson {
    /// Both palms position-controlled.
    pub fn position() -> ControllerJson {
        ControllerJson {
            palm2: Palm2Control::Position,
            palm2_stiffness_weights_per_mm: None,
            palm2_force_weights: None,
            clearance_mm: PLAN_CLEARANCE_MM,
        }
    }

    /// Palm 2 following `force_weights` along its normal with this crate's stiffness.
    pub fn force(force_weights: f64) -> ControllerJson {
        ControllerJson {
            palm2: Palm2Control::Force,
            palm2_stiffness_weights_per_mm: Some(PALM2_STIFFNESS_WEIGHTS_PER_MM),
            palm2_force_weights: Some(force_weights),
            clearance_mm: PLAN_CLEARANCE_MM,
        }
    }

    /// Palm 2's stiffness and commanded force, when it is force-controlled (a file that
    /// lacks either is refused by [`ControllerJson::validate`]).
    pub fn palm2_force(&self) -> Option<(f64, f64)> {
        match self.palm2 {
            Palm2Control::Position => None,
            Palm2Control::Force => Some((
                self.palm2_stiffness_weights_per_mm.unwrap_or(f64::NAN),
                self.palm2_force_weights.unwrap_or(f64::NAN),
            )),
        }
    }

    /// `Err((field, reason))` when a number is missing or out of range: with `force`, a
    /// positive stiffness of at most 100 part weights per mm and a force of 0 to 10 part
    /// weights, and neither with `position`; a clearance of 0 to 50 mm.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        if !(self.clearance_mm.is_finite() && (0.0..=50.0).contains(&self.clearance_mm)) {
            return Err((
                "clearance_mm",
                format!("{} is not between 0 and 50 mm", self.clearance_mm),
            ));
        }
        let (k, f) = (
            self.palm2_stiffness_weights_per_mm,
            self.palm2_force_weights,
        );
        match self.palm2 {
            Palm2Control::Position => {
                if k.is_some() || f.is_some() {
                    return Err((
                        "palm2",
                        "is \"position\", which takes no stiffness or force".into(),
                    ));
                }
            }
            Palm2Control::Force => {
                if !k.is_some_and(|k| k.is_finite() && k > 0.0 && k <= 100.0) {
                    return Err((
                        "palm2_stiffness_weights_per_mm",
                        format!(
                            "{} is not above 0 and at most 100 part weights per mm",
                            k.map_or("missing".into(), |k| k.to_string())
                        ),
                    ));
                }
                if !f.is_some_and(|f| f.is_finite() && (0.0..=10.0).contains(&f)) {
                    return Err((
                        "palm2_force_weights",
                        format!(
                            "{} is not between 0 and 10 part weights",
                            f.map_or("missing".into(), |f| f.to_string())
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_file_spells_the_modes_and_refuses_bad_numbers() {
        let c = ControllerJson::force(0.5);
        let text = serde_json::to_string(&c).unwrap();
        assert_eq!(
            text,
            r#"{"palm2":"force","palm2_stiffness_weights_per_mm":0.4,"palm2_force_weights":0.5,"clearance_mm":0.5}"#
        );
        assert_eq!(serde_json::from_str::<ControllerJson>(&text).unwrap(), c);
        assert_eq!(
            serde_json::to_string(&ControllerJson::position()).unwrap(),
            r#"{"palm2":"position","clearance_mm":0.5}"#
        );
        assert_eq!(ControllerJson::force(1.0).palm2_force(), Some((0.4, 1.0)));
        assert_eq!(ControllerJson::position().palm2_force(), None);
        let bad = |c: ControllerJson| c.validate().unwrap_err().0;
        assert_eq!(bad(ControllerJson::force(-1.0)), "palm2_force_weights");
        let stiff = ControllerJson {
            palm2_stiffness_weights_per_mm: Some(0.0),
            ..ControllerJson::force(1.0)
        };
        assert_eq!(bad(stiff), "palm2_stiffness_weights_per_mm");
        let missing = ControllerJson {
            palm2_force_weights: None,
            ..ControllerJson::force(1.0)
        };
        assert_eq!(bad(missing), "palm2_force_weights");
        let stray = ControllerJson {
            palm2: Palm2Control::Position,
            ..ControllerJson::force(1.0)
        };
        assert_eq!(bad(stray), "palm2");
        let near = ControllerJson {
            clearance_mm: f64::NAN,
            ..ControllerJson::position()
        };
        assert_eq!(bad(near), "clearance_mm");
    }
}
