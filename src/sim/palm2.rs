//! How the executor drives palm 2 along its normal: as each step's controller in the plan file
//! says, or, for experiments, rigid or compliant throughout.
//!
//! A force-controlled palm 2 is a flat on a critically damped spring behind the commanded
//! surface ([`super::PhysicsEngine::add_compliant_palm`]); the spring's rest position sits the
//! commanded force's worth of give beyond the surface, so the flat presses with that force
//! where the part holds it at the commanded pose. A position-controlled palm 2 is a rigid
//! kinematic flat. A plan that mixes the two gets both flats, driven along the same
//! trajectory, and each step touches the part with the one its controller names.

use crate::plan::ControllerJson;

use super::error::ExecutionError;

/// A compliant palm 2, like the paper's hard-foam palm for Figure 3 or an arm's force-limited
/// wrist: the palm keeps to its trajectory along itself and in angle, but along its normal it
/// sits on a critically damped spring behind the commanded surface. While both palms grip the
/// part, the spring's rest position moves into the part, ramped in and out as the squeeze
/// is, so that palm 2 presses with a preload and a drift of the palms' positions changes the
/// grip force instead of opening a gap or cutting into the part. The flat weighs a fifth of
/// the part.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Compliance {
    /// How far the spring gives under the part's weight, mm.
    pub mm_per_weight: f64,
    /// The preload while both palms grip, in part weights.
    pub preload_weights: f64,
}

impl Compliance {
    /// `Err` naming the field when a value is out of range: the give must be positive and at
    /// most 10 mm per weight, the preload between 0 and 10 weights.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.mm_per_weight.is_finite()
            && self.mm_per_weight > 0.0
            && self.mm_per_weight <= 10.0)
        {
            return Err(format!(
                "palm2_compliance.mm_per_weight: {} is not above 0 and at most 10 mm per weight",
                self.mm_per_weight
            ));
        }
        if !(self.preload_weights.is_finite() && (0.0..=10.0).contains(&self.preload_weights)) {
            return Err(format!(
                "palm2_compliance.preload_weights: {} is not between 0 and 10 weights",
                self.preload_weights
            ));
        }
        Ok(())
    }
}

/// How a run drives palm 2.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Palm2Drive {
    /// As each step's controller in the plan file says; rigid in a step that records none
    /// (files written before plans recorded their controller).
    #[default]
    Plan,
    /// Rigid throughout, whatever the plan says.
    Rigid,
    /// Compliant throughout, pressing with the preload while both palms grip (REGRIP, ROTATE,
    /// TURN, SLIDE) and with nothing otherwise.
    Compliant(Compliance),
}

/// Whether a step of this kind holds the part between both palms.
pub(super) fn grips(kind: &str) -> bool {
    matches!(kind, "REGRIP" | "ROTATE" | "TURN" | "SLIDE")
}

/// Palm 2 as one run drives it: its spring's give, mm per part weight, when any step drives
/// it by force, and per step the force commanded (`None` where it is position-controlled).
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Palm2Plan {
    pub(super) give_mm_per_weight: Option<f64>,
    pub(super) force_weights: Vec<Option<f64>>,
}

/// How long the squeeze takes to build up or let go, s.
pub(super) const SQUEEZE_RAMP_S: f64 = 0.25;

impl Palm2Plan {
    /// Palm 2's drive for steps of these kinds and recorded controllers. `Err` names the
    /// step's field when a controller is out of range, or when two steps give palm 2
    /// different stiffnesses (a palm has one).
    pub(super) fn new<'a>(
        drive: &Palm2Drive,
        steps: impl Iterator<Item = (&'a str, Option<&'a ControllerJson>)>,
    ) -> Result<Palm2Plan, ExecutionError> {
        let mut give = None;
        let mut force_weights = vec![];
        for (k, (kind, controller)) in steps.enumerate() {
            let force = match drive {
                Palm2Drive::Rigid => None,
                Palm2Drive::Compliant(c) => {
                    give = Some(c.mm_per_weight);
                    Some(if grips(kind) { c.preload_weights } else { 0.0 })
                }
                Palm2Drive::Plan => match controller {
                    None => None,
                    Some(c) => {
                        c.validate().map_err(|(field, reason)| ExecutionError {
                            field: format!("steps[{k}].controller.{field}"),
                            reason,
                        })?;
                        match c.palm2_force() {
                            None => None,
                            Some((stiffness, force)) => {
                                let g = 1.0 / stiffness;
                                if give.is_some_and(|earlier| earlier != g) {
                                    return Err(ExecutionError {
                                        field: format!(
                                            "steps[{k}].controller.palm2_stiffness_weights_per_mm"
                                        ),
                                        reason: format!(
                                            "{stiffness} differs from an earlier step's: palm \
                                             2 has one stiffness"
                                        ),
                                    });
                                }
                                give = Some(g);
                                Some(force)
                            }
                        }
                    }
                },
            };
            force_weights.push(force);
        }
        Ok(Palm2Plan {
            give_mm_per_weight: give,
            force_weights,
        })
    }

    /// Whether step `k` touches the part with the compliant flat.
    pub(super) fn compliant(&self, k: usize) -> bool {
        self.force_weights.get(k).is_some_and(Option::is_some)
    }

    /// The force palm 2 presses with at time `t_s` in step `k`, which runs from `start_s` to
    /// `end_s`, part weights: the step's own, ramped over [`SQUEEZE_RAMP_S`] from a smaller
    /// one before it and down to a smaller one after it, so the palm does not jump.
    pub(super) fn force_at(&self, k: usize, t_s: f64, start_s: f64, end_s: f64) -> f64 {
        let of = |k: Option<usize>| {
            k.and_then(|k| self.force_weights.get(k).copied().flatten())
                .unwrap_or(0.0)
        };
        let here = of(Some(k));
        let (before, after) = (of(k.checked_sub(1)), of(Some(k + 1)));
        let ramp = |from: f64, s: f64| from + (here - from) * (s / SQUEEZE_RAMP_S).clamp(0.0, 1.0);
        let mut f = here;
        if before < here {
            f = f.min(ramp(before, t_s - start_s));
        }
        if after < here {
            f = f.min(ramp(after, end_s - t_s));
        }
        f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(forces: &[Option<f64>]) -> Palm2Plan {
        Palm2Plan {
            give_mm_per_weight: Some(2.5),
            force_weights: forces.to_vec(),
        }
    }

    #[test]
    fn the_squeeze_ramps_in_after_a_smaller_one_and_out_before_it() {
        let p = plan(&[None, Some(1.0), Some(1.0), None]);
        // Step 1 runs from 1 s to 2 s; step 2 from 2 s to 3 s.
        assert_eq!(p.force_at(1, 1.0, 1.0, 2.0), 0.0);
        assert!((p.force_at(1, 1.125, 1.0, 2.0) - 0.5).abs() < 1e-12);
        assert_eq!(p.force_at(1, 1.9, 1.0, 2.0), 1.0);
        assert_eq!(p.force_at(2, 2.0, 2.0, 3.0), 1.0);
        assert!((p.force_at(2, 2.875, 2.0, 3.0) - 0.5).abs() < 1e-12);
        assert_eq!(p.force_at(3, 3.1, 3.0, 4.0), 0.0);
        assert!(!p.compliant(0) && p.compliant(1) && !p.compliant(3));
    }

    #[test]
    fn the_plan_names_the_step_whose_controller_is_bad() {
        let soft = ControllerJson::force(0.5);
        let stiff = ControllerJson {
            palm2_stiffness_weights_per_mm: Some(1.0),
            ..ControllerJson::force(0.5)
        };
        let steps = [
            ("TILT", None),
            ("REGRIP", Some(&soft)),
            ("TURN", Some(&stiff)),
        ];
        let err = Palm2Plan::new(&Palm2Drive::Plan, steps.into_iter()).unwrap_err();
        assert_eq!(
            err.field,
            "steps[2].controller.palm2_stiffness_weights_per_mm"
        );
        let good = [("TILT", None), ("REGRIP", Some(&soft))];
        let p = Palm2Plan::new(&Palm2Drive::Plan, good.into_iter()).unwrap();
        assert_eq!(p.give_mm_per_weight, Some(2.5));
        assert_eq!(p.force_weights, vec![None, Some(0.5)]);
        let rigid = Palm2Plan::new(&Palm2Drive::Rigid, good.into_iter()).unwrap();
        assert_eq!(rigid.give_mm_per_weight, None);
        assert!(!rigid.compliant(1));
    }
}
