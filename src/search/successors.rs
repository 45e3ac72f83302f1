//! The motions out of one configuration: every certified REGRIP of either palm, each way,
//! into each region the turn reaches, the ROTATEs to the neighbouring slices, and the TURNs,
//! each kept only where the palms' windows allow it.

use super::events::SliceStack;
use super::margin::TurnCheck;
use super::no_plan::PlanError;
use super::options::Workspace;
use super::release::release_moves;
use crate::algebra::Angle;
use crate::mechanics::{ContactKind, Scene};
use crate::plan::tilted_back;
use crate::plan::turn_end;
use crate::plan::{
    config_key, Certificate, Certifier, Config, ConfigKey, Motion, MotionCache, MotionKind,
    Rejection,
};
use crate::plan::{SearchStats, Step};
use crate::task::Task;
use crate::HashMap;

/// What the successors of a configuration are found with.
pub(super) struct Here<'a> {
    pub(super) stack: &'a SliceStack,
    pub(super) space: &'a Workspace,
    pub(super) memo: &'a MotionCache<'a>,
    /// [`landing_angles`] of the task.
    pub(super) landing: &'a [Angle],
    /// Whether a palm may turn while the other lies flush on an edge.
    pub(super) beside_flush: bool,
}

/// [`successors`] found once per configuration: the search comes back to many configurations
/// with the contacts elsewhere on the palms (after a SLIDE), and the certified motions out of
/// a configuration do not depend on where the contacts lie.
#[derive(Default)]
pub(super) struct MotionsFrom(HashMap<ConfigKey, (Vec<(Motion, Certificate)>, usize)>);

impl MotionsFrom {
    /// [`successors`] of `c`, counting the motions certified into `stats` as if they were
    /// certified again.
    pub(super) fn get(
        &mut self,
        task: &Task,
        here: &Here,
        c: &Config,
        stats: &mut SearchStats,
    ) -> Result<Vec<(Motion, Certificate)>, PlanError> {
        let key = config_key(c);
        if let Some((out, certified)) = key.as_ref().and_then(|k| self.0.get(k)) {
            stats.certified += certified;
            return Ok(out.clone());
        }
        let before = stats.certified;
        let out = successors(task, here, c, stats)?;
        if let Some(key) = key {
            self.0.insert(key, (out.clone(), stats.certified - before));
        }
        Ok(out)
    }
}

/// The certified motions out of a configuration: every REGRIP into each region it reaches,
/// the ROTATEs to the neighbouring slices, and the moves that lay the goal edge on palm 1.
pub(super) fn successors(
    task: &Task,
    here: &Here,
    c: &Config,
    stats: &mut SearchStats,
) -> Result<Vec<(Motion, Certificate)>, PlanError> {
    let (stack, space) = (here.stack, here.space);
    let scene = Scene::two_palms(task, c.theta.clone(), c.phi[0].clone(), c.phi[1].clone())
        .map_err(|e| Rejection::Malformed(e.to_string()))?;
    // The slice's scene shares the boundary sets its decomposition cached; a slice that failed
    // to decompose leaves the REGRIPs without regions, one per change of contacts or label.
    let slice_index = stack.index_of(&c.theta);
    let slice = slice_index.and_then(|i| stack.slice(i).ok());
    let base = slice.map_or(&scene, |s| s.scene());
    // One certifier for every motion from here: they share their roots.
    let certifier = Certifier::new(here.memo, base, c)?;
    let mut out = Vec::new();
    let mut attempt = |m: Motion, out: &mut Vec<(Motion, Certificate)>| -> Result<(), PlanError> {
        if m.from() == &m.to {
            return Ok(());
        }
        if let MotionKind::Regrip { palm } = m.kind {
            if !space.allows_turn(palm, &c.phi[palm], &m.to, m.ccw) {
                tracing::trace!(motion = %m, "candidate refused: palm {} would leave its angle window", palm + 1);
                return Ok(());
            }
        }
        match certifier.certify(&m) {
            Ok(cert) => {
                stats.certified += 1;
                out.push((m, cert));
                Ok(())
            }
            Err(e) if e.is_refusal() => {
                tracing::trace!(motion = %m, "candidate refused: {e}");
                Ok(())
            }
            Err(e) => Err(e.into()),
        }
    };
    let (_, contacts) = here.memo.outcome(c)?;
    for m in release_moves(task, c, contacts.first(), here.landing) {
        attempt(m, &mut out)?;
    }
    if slice_index.is_none() {
        return Ok(out);
    }
    // ROTATE: as far as the part can turn each way, to the nearest and the farthest slice
    // before that, and to the stop itself when a contact changes there at an angle of
    // rational tangent (a palm comes to lie flush on an edge).
    for ccw in [true, false] {
        let walked = certifier.walk(MotionKind::Rotate, ccw)?;
        let inside = stack.passed(&c.theta, walked.stop.as_ref(), ccw);
        let mut targets = nearest_and_farthest(&inside);
        if let (Some(stop), Some(Rejection::ContactChanges { .. })) = (&walked.stop, &walked.why) {
            if stop.direction().is_some() {
                targets.push(stop.clone());
            }
        }
        targets.dedup();
        for to in targets {
            let m = Motion {
                kind: MotionKind::Rotate,
                start: c.clone(),
                to,
                ccw,
            };
            attempt(m, &mut out)?;
        }
    }
    for palm in 0..2 {
        if !here.beside_flush && matches!(contacts.get(1 - palm), Some(ContactKind::Edge(_))) {
            tracing::trace!(
                palm = palm + 1,
                "REGRIP beside a flush palm left to a second search"
            );
            continue;
        }
        for ccw in [true, false] {
            let walked = match certifier.walk(MotionKind::Regrip { palm }, ccw) {
                Err(e @ Rejection::StillPalmFlush { .. }) => {
                    tracing::trace!(palm = palm + 1, ccw, "REGRIP refused: {e}");
                    continue;
                }
                other => other?,
            };
            let Some((_, cert)) = walked.farthest else {
                if let Some(why) = &walked.why {
                    tracing::trace!(palm = palm + 1, ccw, "REGRIP refused at once: {why}");
                }
                continue;
            };
            let mut regions = Vec::new();
            for (k, piece) in cert.pieces.iter().enumerate() {
                if !space.allows_turn(palm, &c.phi[palm], &piece.sample, ccw) {
                    break;
                }
                let mut at = c.phi.clone();
                at[palm] = piece.sample.clone();
                let region = match slice_index.filter(|_| slice.is_some()) {
                    Some(i) => match stack.region_at(i, &at) {
                        Some(region) => format!("{region}"),
                        // A palm flush on an edge lies on a rectangle's side, in no region:
                        // the pieces of a turn along it stand for themselves by contacts and
                        // label. Past the first, a piece's sample lies between two cuts of the
                        // line, the same from any start on it; the first piece is the start's
                        // own, and a turn inside it would only lead to a nearer start.
                        None if piece
                            .contacts
                            .iter()
                            .any(|c| matches!(c, ContactKind::Edge(_))) =>
                        {
                            if k == 0 {
                                continue;
                            }
                            format!("{:?} {:?}", piece.contacts, piece.label)
                        }
                        None => continue,
                    },
                    None => format!("{:?} {:?}", piece.contacts, piece.label),
                };
                if regions.contains(&region) {
                    continue;
                }
                regions.push(region);
                stats.certified += 1;
                out.push((
                    Motion {
                        kind: MotionKind::Regrip { palm },
                        start: c.clone(),
                        to: piece.sample.clone(),
                        ccw,
                    },
                    cert.prefix(k),
                ));
            }
        }
    }
    Ok(out)
}

/// The first and the last of a motion's targets along its line, in order: the nearest and
/// the farthest (the same one twice when there is one).
pub(super) fn nearest_and_farthest<T: Clone>(targets: &[T]) -> Vec<T> {
    targets
        .first()
        .into_iter()
        .chain(targets.last())
        .cloned()
        .collect()
}

/// The TURNs the planner tries from `c` ([`Step::Turn`]), with where each ends: each way,
/// within a half turn, to the nearest slice and to the farthest slice at which the part is
/// still held, and to where palm 1 is horizontal, when the palms' workspace allows.
pub(super) fn turns(
    memo: &MotionCache,
    margin: Option<&TurnCheck>,
    stack: &SliceStack,
    space: &Workspace,
    c: &Config,
) -> Result<Vec<(Config, Step)>, PlanError> {
    let mut out = Vec::new();
    let opposite = c.theta.checked_add(&Angle::HalfTurn);
    let level = tilted_back(c).map(|l| l.theta);
    for ccw in [true, false] {
        // The ends where the part is held are the slices before the first one where it is
        // not: they lie on one arc from the start (see `turn_end`).
        // So do the ends that keep the margin, since the widened arcs grow with the turn.
        let end_at = |to: &Angle| -> Result<Option<Config>, PlanError> {
            let Some(end) = turn_end(memo, c, to, ccw)? else {
                return Ok(None);
            };
            match margin {
                Some(m) if !m.keeps(c, &end, ccw)? => Ok(None),
                _ => Ok(Some(end)),
            }
        };
        let mut held = Vec::new();
        for to in stack.passed(&c.theta, opposite.as_ref(), ccw) {
            match end_at(&to)? {
                Some(end) => held.push(end),
                None => break,
            }
        }
        let mut ends = nearest_and_farthest(&held);
        if let Some(to) = &level {
            ends.extend(end_at(to)?);
        }
        ends.dedup();
        for end in ends {
            if (0..2).all(|p| space.allows_turn(p, &c.phi[p], &end.phi[p], ccw)) {
                let step = Step::Turn {
                    from: c.clone(),
                    to: end.theta.clone(),
                    ccw,
                };
                out.push((end, step));
            }
        }
    }
    Ok(out)
}
