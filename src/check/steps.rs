//! Every step of a plan file decided from the file's exact numbers, in order: each step starts
//! where the last ended, and its mechanics hold by the checker's own linear programs
//! ([`super::geometry`], [`super::motion`]).

use num_rational::BigRational as Q;
use num_traits::One;

use super::exact::{pose, Pose};
use super::geometry::{rests_alone, verdict_at, Verdict, V};
use super::labels::contacts_text;
use super::motion::check_motion;
use crate::algebra::Angle;
use crate::plan::{PlanFile, StepJson};
use crate::task::Task;

/// The numbers every step needs: the part's vertices relative to its centre of mass, the
/// friction the certificates are decided at (each palm's μ over the task's friction factor),
/// and the task.
pub(crate) struct Mechanics<'a> {
    part: Vec<V>,
    mu: [Q; 2],
    task: &'a Task,
}

fn horizontal() -> Angle {
    Angle::from_tan_half(Q::one())
}

impl<'a> Mechanics<'a> {
    /// The mechanics of `task`.
    pub(crate) fn new(task: &'a Task) -> Mechanics<'a> {
        let f = &task.margins.friction_factor;
        Mechanics {
            part: task.part.vertices().to_vec(),
            mu: task.friction.each_ref().map(|m| m / f),
            task,
        }
    }

    /// The verdict at a two-palm configuration.
    fn at(&self, c: &Pose) -> Result<Verdict, String> {
        verdict_at(&self.part, &self.mu, c)
    }

    fn held(&self, c: &Pose, what: &str) -> Result<Verdict, String> {
        let v = self.at(c)?;
        if v.bits.is_none() {
            return Err(format!(
                "{what}: no contact forces in the friction cones balance the weight (contacts {})",
                contacts_text(&v, self.part.len())
            ));
        }
        Ok(v)
    }

    fn edge(&self, k: usize) -> Vec<usize> {
        let n = self.part.len();
        let mut e = vec![k, (k + 1) % n];
        e.sort_unstable();
        e
    }

    fn rests(&self, edge: usize, phi: &Angle, mu: &Q) -> Result<bool, String> {
        rests_alone(&self.part, edge, phi, mu).ok_or_else(|| "an angle is irrational".into())
    }
}

fn need(c: &Option<crate::plan::ConfigJson>, what: &str) -> Result<Pose, String> {
    pose(
        c.as_ref()
            .ok_or(format!("the step has no {what} configuration"))?,
    )
}

/// The state between steps: where the part is held, and palm 1's angle after a release.
#[derive(Default)]
pub(crate) struct State {
    at: Option<Pose>,
    released: Option<Angle>,
    done: bool,
}

/// Checks step `k`; returns what was decided.
pub(crate) fn check_step(
    m: &Mechanics<'_>,
    state: &mut State,
    k: usize,
    s: &StepJson,
) -> Result<String, String> {
    if state.done {
        return Err("the plan goes on after palm 1 is back to horizontal".into());
    }
    let starts_here = |start: &Pose| -> Result<(), String> {
        match &state.at {
            Some(at) if at == start => Ok(()),
            _ => Err("the step does not start where the last one ended".into()),
        }
    };
    let n = m.part.len();
    let mu1 = &m.mu[0];
    Ok(match s.kind.as_str() {
        "PUSH" => {
            if k != 0 {
                return Err("a PUSH must come first".into());
            }
            need(&s.start, "start")?;
            "not decided: the push off the table and its step down are dynamic".into()
        }
        "TILT" => {
            if k != usize::from(m.task.table.is_some()) {
                return Err("a TILT must come first, or right after a PUSH".into());
            }
            let catch = need(&s.end, "end")?;
            let start = m.task.start_edge;
            if !m.rests(start, &horizontal(), mu1)? {
                return Err(
                    "the part does not rest on the start edge on a horizontal palm 1".into(),
                );
            }
            let high = &m.task.friction[0] * &m.task.margins.friction_factor;
            if m.rests(start, &catch[1], &high)? {
                return Err(format!(
                    "tilted to φ₁ = {:.3}°, the part rests on palm 1 alone (μ₁ × friction factor): \
                     it does not slide down",
                    catch[1].to_degrees()
                ));
            }
            let v = m.held(&catch, "at the catch")?;
            if v.contacts[0] != m.edge(start) {
                return Err(format!(
                    "at the catch palm 1 touches {}, not the start edge {start}",
                    contacts_text(&v, n)
                ));
            }
            state.at = Some(catch);
            format!(
                "rests at horizontal, slides when tilted, catch held (label {}, contacts {})",
                v.letter(),
                contacts_text(&v, n)
            )
        }
        kind @ ("REGRIP" | "ROTATE") => {
            let (start, end) = (need(&s.start, "start")?, need(&s.end, "end")?);
            starts_here(&start)?;
            let moving = if kind == "ROTATE" {
                None
            } else {
                match s.palm {
                    Some(p @ 1..=2) => Some(p - 1),
                    _ => return Err("a REGRIP names palm 1 or 2".into()),
                }
            };
            let ccw = s.ccw.ok_or("the motion has no direction")?;
            let cert = s
                .certificate
                .as_ref()
                .ok_or("the motion has no certificate")?;
            let d = check_motion(&m.part, &m.mu, moving, &start, &end, ccw, cert)?;
            state.at = Some(end);
            format!(
                "{} pieces match the forces at {} samples between the critical roots \
                 ({} contact intervals), ends {}→{}",
                cert.pieces.len(),
                d.samples,
                d.contact_intervals,
                cert.ends[0],
                cert.ends[1]
            )
        }
        "TURN" => {
            let (start, end) = (need(&s.start, "start")?, need(&s.end, "end")?);
            starts_here(&start)?;
            let ccw = s.ccw.ok_or("the turn has no direction")?;
            let neg = start[0]
                .checked_neg()
                .ok_or("θ has an irrational tangent")?;
            let by = end[0]
                .checked_add(&neg)
                .ok_or("θ has an irrational tangent")?;
            let t = by.tan_half().ok_or("the turn is a half turn")?;
            if t.sign().is_zero() || t.sign().is_positive() != ccw {
                return Err("the turn is not less than a half turn the way `ccw` says".into());
            }
            for i in 1..3 {
                if start[i].checked_add(&by).as_ref() != Some(&end[i]) {
                    return Err(format!("palm {i} does not turn with the part"));
                }
            }
            let (a, b) = (m.held(&start, "at the start")?, m.held(&end, "at the end")?);
            if a.contacts != b.contacts {
                return Err(format!(
                    "the contacts change: {} at the start, {} at the end",
                    contacts_text(&a, n),
                    contacts_text(&b, n)
                ));
            }
            state.at = Some(end);
            format!(
                "held at both ends with the same contacts {} (labels {}, {})",
                contacts_text(&a, n),
                a.letter(),
                b.letter()
            )
        }
        "SLIDE" => {
            let start = need(&s.start, "start")?;
            starts_here(&start)?;
            if s.end.is_some() && need(&s.end, "end")? != start {
                return Err("a SLIDE changes the configuration".into());
            }
            let drag = s.drag.ok_or("the slide has no `drag`")?;
            let acting = match s.palm {
                Some(p @ 1..=2) => p,
                _ => return Err("a SLIDE names palm 1 or 2".into()),
            };
            let palm = if drag { 2 - acting } else { acting - 1 };
            let by = s
                .slide_mm
                .filter(|x| x.is_finite() && *x != 0.0)
                .ok_or("no slip")?;
            let v = m.at(&start)?;
            let bit = 2 * palm + usize::from(by < 0.0);
            let sign = if by > 0.0 { "+" } else { "−" };
            if v.bits.is_none_or(|b| b & (1 << bit) == 0) {
                return Err(format!(
                    "no forces on the cone edge opposing a {sign}t slip on palm {} balance the \
                     weight (label {})",
                    palm + 1,
                    v.letter()
                ));
            }
            format!(
                "the part can slip {sign}t on palm {} (label {})",
                palm + 1,
                v.letter()
            )
        }
        "RELEASE" => {
            let at = need(&s.start, "start")?;
            starts_here(&at)?;
            let goal = m.task.goal_edge;
            let v = m.at(&at)?;
            let said = match s.pivot {
                None => {
                    if v.contacts[0] != m.edge(goal) {
                        return Err(format!(
                            "palm 1 touches {}, not the goal edge {goal}",
                            contacts_text(&v, n)
                        ));
                    }
                    if !m.rests(goal, &at[1], mu1)? {
                        return Err("on palm 1 alone the part does not rest".into());
                    }
                    "palm 1 alone holds the part on the goal edge".to_string()
                }
                Some(pivot) => {
                    if v.contacts[0] != vec![pivot] || !m.edge(goal).contains(&pivot) {
                        return Err(format!(
                            "palm 1 touches {}, not vertex {pivot} at an end of the goal edge",
                            contacts_text(&v, n)
                        ));
                    }
                    format!("palm 1 touches pivot {pivot}; not decided: the fall is dynamic")
                }
            };
            state.released = Some(at[1].clone());
            state.done = at[1] == horizontal();
            state.at = None;
            said
        }
        "TILT BACK" => {
            let from = match (&s.start, &state.at, &state.released) {
                (Some(c), Some(at), _) => {
                    let c = pose(c)?;
                    starts_here(&c)?;
                    let v = m.at(at)?;
                    if v.contacts[0] != m.edge(m.task.goal_edge) {
                        return Err(format!(
                            "palm 1 touches {}, not the goal edge",
                            contacts_text(&v, n)
                        ));
                    }
                    c[1].clone()
                }
                (None, None, Some(phi)) => phi.clone(),
                _ => return Err("palm 1 does not tilt back from where the last step ended".into()),
            };
            for phi in [&from, &horizontal()] {
                if !m.rests(m.task.goal_edge, phi, mu1)? {
                    return Err(format!(
                        "at φ₁ = {:.3}° the part does not rest on the goal edge on palm 1 alone",
                        phi.to_degrees()
                    ));
                }
            }
            state.at = match &s.end {
                Some(c) => Some(pose(c)?),
                None => {
                    state.done = true;
                    None
                }
            };
            "the part rests on the goal edge on palm 1 alone at both ends".into()
        }
        other => return Err(format!("{other:?} is not a step kind")),
    })
}

/// The plan's end: the part on the goal edge on a horizontal palm 1, palm 2 gone.
pub(crate) fn check_end(state: &State) -> Result<(), String> {
    if state.done {
        return Ok(());
    }
    Err("the plan does not end with the part on the goal edge on a horizontal palm 1".into())
}

/// Every step of `file`, in order; the first failure with its step's index.
pub(crate) fn check_steps(file: &PlanFile, task: &Task) -> Result<Vec<String>, (usize, String)> {
    let m = Mechanics::new(task);
    let mut state = State::default();
    let mut out = Vec::new();
    for (k, s) in file.steps.iter().enumerate() {
        out.push(check_step(&m, &mut state, k, s).map_err(|e| (k, e))?);
    }
    check_end(&state).map_err(|e| (file.steps.len(), e))?;
    Ok(out)
}
