//! The frictionless cradle: palm 2 flush on a third edge and palm 1 at the vertex the resting
//! and goal edges share balance gravity by normal forces alone; ranked in f64
//! ([`cradle_margin`]) and confirmed at every end in exact rationals. The gravity directions
//! the cradle turns the part to are exact ([`ExactDirection`]): the confirmation decides at
//! their vectors, and the trajectory turns to the angles derived from those same vectors.

use nalgebra::{Matrix3, Vector3};
use num_rational::BigRational;
use num_traits::ToPrimitive;

use crate::mechanics::ExactDirection;
use crate::plan::{PartJson, PoseJson};
use crate::task::Task;

use super::geometry::{add, diff, dot, outward_normal, scale, sub, turned, unit, Outline, V2};
use super::trajectory::{count, palm_pose, Builder};
use super::{
    Cradle, FunnelError, APPROACH_FROM_MM, BACK_AWAY_MM, DT_S, FREE_MOVE_MM_S, FREE_TURN_DEG_S,
    GRAVITY_TOLERANCE_DEG, HOLD_S, MIN_CRADLE_MARGIN, REACH_MARGIN_MM, RELEASE_FRICTION_FACTOR,
    SHARED_VERTEX_GAP_MM, TILT_BACK_FRACTION,
};

/// The smallest of the normal forces, in part weights, that balance gravity pointing along
/// `gravity_deg` in the part's frame with three frictionless contacts: points relative to the
/// centre of mass, each with the inward normal's angle. `None` when the three do not
/// determine the forces (parallel normals, or lines through one point).
///
/// ```
/// use twopalm::funnel::cradle_margin;
/// // A square of side 2 about its centre, held in a V: palm A flush under its bottom edge
/// // (two contacts), palm B against its right side at the bottom corner.
/// let v = [(-1.0, -1.0), (1.0, -1.0)];
/// let contacts = [([v[0].0, v[0].1], 90.0), ([v[1].0, v[1].1], 90.0), ([1.0, -1.0], 180.0)];
/// // Gravity straight down: palm B carries nothing, each corner half the weight.
/// let m = cradle_margin(&contacts, -90.0).unwrap();
/// assert!(m.abs() < 1e-12);
/// // Gravity tilted towards palm B: all three push.
/// assert!(cradle_margin(&contacts, -80.0).unwrap() > 0.0);
/// ```
pub fn cradle_margin(contacts: &[(V2, f64); 3], gravity_deg: f64) -> Option<f64> {
    let col = |(p, m): &(V2, f64)| {
        let n = unit(*m);
        Vector3::new(n[0], n[1], p[0] * n[1] - p[1] * n[0])
    };
    let a = Matrix3::from_columns(&[col(&contacts[0]), col(&contacts[1]), col(&contacts[2])]);
    // Parallel normals, or normals through one point, leave the forces undetermined; in f64
    // that shows as a determinant lost in rounding, not as exactly zero.
    let scale: f64 = a.column_iter().map(|c| c.norm()).product();
    if a.determinant().abs() <= 1e-9 * scale {
        return None;
    }
    let g = unit(gravity_deg);
    let lambda = a.lu().solve(&Vector3::new(-g[0], -g[1], 0.0))?;
    Some(lambda.min())
}

/// The smallest normal force of a set of frictionless contacts holding the part with gravity
/// along `gravity_deg`: the best of their three-contact subsets (a subset's balance is one
/// of the set's). `None` when no subset balances it.
pub(super) fn best_margin(contacts: &[(V2, f64)], gravity_deg: f64) -> Option<f64> {
    let n = contacts.len();
    let mut best: Option<f64> = None;
    for i in 0..n {
        for j in i + 1..n {
            for k in j + 1..n {
                let three = [contacts[i], contacts[j], contacts[k]];
                if let Some(m) = cradle_margin(&three, gravity_deg) {
                    best = Some(best.map_or(m, |b| b.max(m)));
                }
            }
        }
    }
    best
}

/// The stretch of edge `x` palm 2 touches: all of it, but [`SHARED_VERTEX_GAP_MM`] short
/// (rounded up to a thousandth) of an end vertex palm 1's edges share.
pub(super) fn palm2_span(
    part: &Outline,
    x: usize,
    short_at_start: bool,
    short_at_end: bool,
) -> [f64; 2] {
    let (a, b) = part.ends(x);
    let len = dot(sub(b, a), sub(b, a)).sqrt();
    let t = (SHARED_VERTEX_GAP_MM / len * 1000.0).ceil() / 1000.0;
    [
        if short_at_start { t } else { 0.0 },
        if short_at_end { 1.0 - t } else { 1.0 },
    ]
}

/// The cradle from the part resting on `edge` (centre of mass at `com`, orientation `theta`)
/// onto the goal edge.
pub(super) fn cradle(
    task: &Task,
    part: &Outline,
    edge: usize,
    com: V2,
    theta: f64,
    b: &mut Builder,
) -> Result<Cradle, FunnelError> {
    let n = part.n();
    let goal = task.goal_edge;
    // The vertex the two edges share, and the pivot's sense.
    let pivot = if goal == (edge + 1) % n {
        goal
    } else if edge == (goal + 1) % n {
        edge
    } else {
        return Err(FunnelError::NotNextToGoal { edge, goal });
    };
    let w = part.v[pivot];
    let (from_deg, to_deg) = (part.normal_deg(edge), part.normal_deg(goal));
    let swing = diff(to_deg, from_deg);
    // Palm 2's edge and gravity's direction: the cradle that holds the part best at both
    // ends of the pivot, on a 1° grid, ranked in f64.
    struct Best {
        x: usize,
        span: [f64; 2],
        g: f64,
        margin: f64,
    }
    let mut best: Option<Best> = None;
    let touches = |k: usize| [edge, goal].iter().any(|&e| e == k || (e + 1) % n == k);
    for x in (0..n).filter(|&x| x != edge && x != goal && x != pivot && (x + 1) % n != pivot) {
        let span = palm2_span(part, x, touches(x), touches((x + 1) % n));
        let [c0, c1] = part.flush_span(x, span);
        for g in -180..180 {
            let g = f64::from(g);
            let at = |m: f64| cradle_margin(&[c0, c1, (w, m + 180.0)], g).unwrap_or(-1.0);
            let margin = at(from_deg).min(at(to_deg));
            // The TURN into the cradle: gravity from the resting edge's normal to g inside
            // the wedge of the two flush palms.
            let into = best_margin(&[part.flush(edge)[0], part.flush(edge)[1], c0, c1], g);
            if margin >= MIN_CRADLE_MARGIN
                && into.is_some_and(|m| m >= 0.0)
                && best.as_ref().is_none_or(|c| margin > c.margin)
            {
                best = Some(Best { x, span, g, margin });
            }
        }
    }
    let Best { x, span, g, margin } = best.ok_or(FunnelError::NoCradle { pivot })?;
    let g_rest = part.normal_deg(goal);
    let mu1 = task.friction[0].to_f64().unwrap_or(0.0);
    // The release: gravity a few degrees short of the goal edge's normal, on the side the
    // last TURN comes from, where the part rests best on palm 1 alone.
    let from_side = diff(g, g_rest).signum();
    let (ga, gb) = part.ends(goal);
    let len = dot(sub(gb, ga), sub(gb, ga)).sqrt();
    let along = scale(sub(gb, ga), 1.0 / len);
    let rests = |tilt: f64| {
        // Where the vertical through the centre of mass meets the goal edge.
        let g = unit(g_rest + from_side * tilt);
        let t = -dot(ga, [g[1], -g[0]]) / dot(along, [g[1], -g[0]]);
        t.min(len - t)
    };
    let max_tilt = (mu1 / RELEASE_FRICTION_FACTOR).atan().to_degrees();
    let [x0, x1] = part.flush_span(x, span);
    let wedge_end = [part.flush(goal)[0], part.flush(goal)[1], x0, x1];
    let release_tilt_deg = (0..=max_tilt.floor() as i32)
        .map(f64::from)
        .filter(|&t| best_margin(&wedge_end, g_rest + from_side * t).is_some_and(|m| m >= 0.0))
        .max_by(|a, b| rests(*a).total_cmp(&rests(*b)))
        .unwrap_or(0.0);
    // The directions the plan uses, exactly: gravity near the grid's degree, and the goal
    // edge's exact outward normal turned by an exact angle near the release tilt. The check
    // below decides at these vectors and the trajectory turns to their angles.
    let c = Cradle {
        palm2_edge: x,
        palm2_span: span,
        pivot,
        gravity: ExactDirection::near_degrees(g, GRAVITY_TOLERANCE_DEG),
        margin,
        release_tilt_deg,
        release_gravity: outward_normal(task, goal)
            .turned_near_degrees(from_side * release_tilt_deg, GRAVITY_TOLERANCE_DEG),
    };
    certify(task, edge, &c)?;
    // Palm 1 in the part's frame, from where the tumble left it; after the pivot it must
    // reach past the goal edge's far vertex.
    let p1 = b.last().palm1.clone().expect("palm 1 holds the part");
    let p1_centre = turned(sub([p1.x_mm, p1.y_mm], com), -theta);
    let p1_after = add(w, turned(sub(p1_centre, w), swing));
    let far = if pivot == goal { (goal + 1) % n } else { goal };
    let half1 = task.palm_length_mm[0].to_f64().unwrap_or(0.0) / 2.0;
    if dot(sub(part.v[far], p1_after), along).abs() > half1 - REACH_MARGIN_MM {
        return Err(FunnelError::TooShort { vertex: far });
    }
    // Palm 2 flush on X, its end at its span's end by a vertex it shares with the resting or
    // goal edge.
    let (xa, xb) = part.ends(x);
    let x_len = dot(sub(xb, xa), sub(xb, xa)).sqrt();
    let x_dir = scale(sub(xb, xa), 1.0 / x_len);
    let half2 = task.palm_length_mm[1].to_f64().unwrap_or(0.0) / 2.0;
    let p2_centre = if touches(x) {
        add(x0.0, scale(x_dir, half2))
    } else if touches((x + 1) % n) {
        sub(x1.0, scale(x_dir, half2))
    } else {
        scale(add(xa, xb), 0.5)
    };
    let x_normal = part.normal_deg(x);
    let p2_at = |away: f64| (add(p2_centre, scale(unit(x_normal), away)), x_normal);
    let part_at = |th: f64| PartJson {
        x_mm: com[0],
        y_mm: com[1],
        theta_deg: th,
    };
    let pose = |th: f64, (centre, normal): (V2, f64)| Some(palm_pose(com, th, centre, normal));
    let p1_flush = (p1_centre, from_deg);
    // 1. Palm 2 round to its approach, high above the part, then in.
    let start = b.last().palm2.clone().expect("palm 2 backed away");
    let target = palm_pose(com, theta, p2_at(APPROACH_FROM_MM).0, x_normal);
    let high = com[1] + 150.0;
    let turn_by = diff(target.phi_deg, start.phi_deg);
    let waypoints = [
        (start.x_mm, high, start.phi_deg),
        (target.x_mm, high, start.phi_deg + turn_by),
        (target.x_mm, target.y_mm, start.phi_deg + turn_by),
    ];
    let mut cur = (start.x_mm, start.y_mm, start.phi_deg);
    for wp in waypoints {
        let k = count(
            (wp.0 - cur.0).abs().max((wp.1 - cur.1).abs()),
            FREE_MOVE_MM_S * DT_S,
        )
        .max(count(wp.2 - cur.2, FREE_TURN_DEG_S * DT_S));
        for i in 1..=k {
            let f = i as f64 / k as f64;
            let p2 = PoseJson {
                x_mm: cur.0 + f * (wp.0 - cur.0),
                y_mm: cur.1 + f * (wp.1 - cur.1),
                phi_deg: cur.2 + f * (wp.2 - cur.2),
            };
            b.push(pose(theta, p1_flush), Some(p2), part_at(theta));
        }
        cur = wp;
    }
    b.end_step("MOVE", "palm 2 moves round the part".into(), false);
    let k = count(APPROACH_FROM_MM, 1.6);
    for i in 1..=k {
        let away = APPROACH_FROM_MM * (1.0 - i as f64 / k as f64);
        b.push(
            pose(theta, p1_flush),
            pose(theta, p2_at(away)),
            part_at(theta),
        );
    }
    b.end_step(
        "APPROACH",
        format!("palm 2 comes in flush on edge {x}"),
        false,
    );
    // 2. TURN into the cradle.
    let turn = |b: &mut Builder, from: f64, to: f64, p1: (V2, f64), what: String| {
        let d = diff(to, from);
        let k = count(d, b.turn_rate_deg_s * DT_S);
        for i in 1..=k {
            let th = from + d * i as f64 / k as f64;
            b.push(pose(th, p1), pose(th, p2_at(0.0)), part_at(th));
        }
        for _ in 0..(HOLD_S / DT_S) as usize {
            let th = from + d;
            b.push(pose(th, p1), pose(th, p2_at(0.0)), part_at(th));
        }
        b.end_step("TURN", what, false);
        from + d
    };
    let th2 = turn(
        b,
        theta,
        Outline::theta_for(c.gravity.degrees()),
        p1_flush,
        format!(
            "TURN the part and both palms until gravity is at {}° in the part",
            describe_deg(c.gravity.degrees())
        ),
    );
    // 3. Palm 1 pivots about w.
    let k = count(swing, b.turn_rate_deg_s * DT_S);
    for i in 1..=k {
        let a = swing * i as f64 / k as f64;
        let centre = add(w, turned(sub(p1_centre, w), a));
        b.push(
            pose(th2, (centre, from_deg + a)),
            pose(th2, p2_at(0.0)),
            part_at(th2),
        );
    }
    let p1_goal = (p1_after, from_deg + swing);
    for _ in 0..(HOLD_S / DT_S) as usize {
        b.push(pose(th2, p1_goal), pose(th2, p2_at(0.0)), part_at(th2));
    }
    b.end_step(
        "REGRIP",
        format!("REGRIP palm 1 about vertex {pivot} from flush on edge {edge} to edge {goal}"),
        false,
    );
    // 4. TURN on to the release.
    let th3 = turn(
        b,
        th2,
        Outline::theta_for(c.release_gravity.degrees()),
        p1_goal,
        format!(
            "TURN until palm 1 is {}° from horizontal",
            c.release_tilt_deg
        ),
    );
    // 5. Palm 2 leaves; palm 1 tilts back.
    let k = count(BACK_AWAY_MM, 1.2);
    for i in 1..=k {
        let away = BACK_AWAY_MM * i as f64 / k as f64;
        b.push(pose(th3, p1_goal), pose(th3, p2_at(away)), part_at(th3));
    }
    for _ in 0..25 {
        b.push(pose(th3, p1_goal), None, part_at(th3));
    }
    b.end_step("RELEASE", "palm 2 leaves".into(), false);
    // The end, where the exact check has gravity along the goal edge's exact outward normal:
    // `g_rest` is that normal's angle (`Outline::normal_deg`).
    let end = Outline::theta_for(g_rest);
    let d = diff(end, th3);
    let k = count(d, TILT_BACK_FRACTION * b.turn_rate_deg_s * DT_S);
    for i in 1..=k {
        let th = th3 + d * i as f64 / k as f64;
        b.push(pose(th, p1_goal), None, part_at(th));
    }
    b.end_step(
        "TILT BACK",
        "palm 1 tilts back to horizontal, carrying the part".into(),
        false,
    );
    Ok(c)
}

/// Confirms a cradle with exact arithmetic (the search above only chose it): the pivot's two
/// ends, the TURN into the cradle from the part resting on `edge`, the TURN out to the
/// release, the part resting on palm 1 alone there, and at the end of the TILT BACK; and that
/// the palms, driven by position, cause it: all along both TURNs staying is the only motion
/// the contact modes allow ([`crate::mechanics::certify_rigid_hold`]). By the
/// arcs of [`crate::mechanics::frictionless_holds`], and since the resting point and the
/// friction needed move monotonically as palm 1 tilts back, the ends decide each step.
/// Gravity is taken along the cradle's exact directions and the edges' exact normals, the
/// vectors whose angles the trajectory turns to.
pub(super) fn certify(task: &Task, edge: usize, c: &Cradle) -> Result<(), FunnelError> {
    use crate::mechanics::{certify_rigid_hold, frictionless_holds, HoldContact, HoldPoint};
    use num_traits::{Signed, Zero};
    let v = task.part.vertices();
    let n = v.len();
    let end = |e: usize| (&v[e], &v[(e + 1) % n]);
    let inward = |e: usize| {
        let (a, b) = end(e);
        [&a[1] - &b[1], &b[0] - &a[0]]
    };
    let outward = |e: usize| {
        let [x, y] = inward(e);
        [-x, -y]
    };
    let contact = |p: &crate::task::Point, e: usize| (p.clone(), inward(e));
    let (x, goal) = (c.palm2_edge, task.goal_edge);
    // Palm 2's contacts: the ends of its span of X, exact rational points of the edge.
    let span = c.palm2_span.map(|t| {
        BigRational::new(
            num_bigint::BigInt::from((t * 1000.0).round() as i64),
            num_bigint::BigInt::from(1000),
        )
    });
    let (xa, xb) = {
        let (a, b) = end(x);
        let at = |t: &BigRational| [&a[0] + t * (&b[0] - &a[0]), &a[1] + t * (&b[1] - &a[1])];
        (at(&span[0]), at(&span[1]))
    };
    let (xa, xb) = (&xa, &xb);
    let w = &v[c.pivot];
    let g = c.gravity.vector();
    let fail = |what: String| Err(FunnelError::NotCertified(what));
    for (e, at) in [(edge, "start"), (goal, "end")] {
        let three = [contact(xa, x), contact(xb, x), contact(w, e)];
        if !frictionless_holds(&three, g, true) {
            return fail(format!("the pivot's {at}"));
        }
    }
    let (ka, kb) = end(edge);
    if !frictionless_holds(
        &[contact(ka, edge), contact(kb, edge), contact(xa, x)],
        &outward(edge),
        false,
    ) {
        return fail(format!("the part resting on edge {edge}"));
    }
    let release = c.release_gravity.vector();
    let (ga, gb) = end(goal);
    let wedge = [
        contact(ga, goal),
        contact(gb, goal),
        contact(xa, x),
        contact(xb, x),
    ];
    let held = (0..4).any(|skip| {
        let mut three = wedge
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != skip)
            .map(|(_, k)| k.clone());
        let three = [
            three.next().unwrap(),
            three.next().unwrap(),
            three.next().unwrap(),
        ];
        frictionless_holds(&three, release, false)
    });
    if !held {
        return fail("the TURN's end at the release".into());
    }
    // Resting on the goal edge alone: the vertical through the centre of mass meets the edge
    // strictly inside it, and friction holds the tilt.
    let e = [&gb[0] - &ga[0], &gb[1] - &ga[1]];
    let rests = |d: &crate::task::Point| {
        let cross = |a: &[BigRational; 2], b: &[BigRational; 2]| &a[0] * &b[1] - &a[1] * &b[0];
        let ga = [ga[0].clone(), ga[1].clone()];
        let denom = cross(&e, d);
        if denom.is_zero() {
            return false;
        }
        let u = -cross(&ga, d) / denom;
        let out = outward(goal);
        let normal = &d[0] * &out[0] + &d[1] * &out[1];
        let tangent = &d[0] * &e[0] + &d[1] * &e[1];
        let mu = &task.friction[0];
        let len2 = &e[0] * &e[0] + &e[1] * &e[1];
        let out2 = &out[0] * &out[0] + &out[1] * &out[1];
        u.is_positive()
            && u < BigRational::from_integer(1.into())
            && normal.is_positive()
            && &tangent * &tangent * &out2 < mu * mu * &normal * &normal * &len2
    };
    if !rests(release) {
        return fail("the part resting on palm 1 alone at the release".into());
    }
    if !rests(&outward(goal)) {
        return fail("the part resting on the goal edge at the end".into());
    }
    // Caused: both palms are driven by position, and all along each TURN, palm 1 flush and
    // palm 2 on its span, no start of motion but staying is consistent at any direction of
    // gravity the TURN passes. (The pivot between them needs no enumeration: its cradle holds
    // strictly at both ends, so it holds along it, and every motion would raise the part.)
    let palm2 = span.map(|at| HoldContact {
        palm: 1,
        at: HoldPoint::OnEdge { edge: x, at },
        normal: inward(x),
    });
    let flush1 = |e: usize| {
        [e, (e + 1) % n].map(|j| HoldContact {
            palm: 0,
            at: HoldPoint::Vertex(j),
            normal: inward(e),
        })
    };
    for (e, arc, what) in [
        (edge, [&outward(edge), g], "the TURN into the cradle"),
        (goal, [g, release], "the TURN out to the release"),
    ] {
        let contacts = [flush1(e), palm2.clone()].concat();
        certify_rigid_hold(task, &contacts, arc)
            .map_err(|f| FunnelError::NotCertified(format!("{what}: {f}")))?;
    }
    Ok(())
}

/// An angle for a step's description: to a millionth of a degree, trailing zeros dropped
/// (the exact direction is the cradle's; the text is for reading).
pub fn describe_deg(deg: f64) -> String {
    let text = format!("{deg:.6}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" {
        "0".into()
    } else {
        text.into()
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;

    fn figure4() -> Task {
        Task::load(Path::new("fixtures/figure4.json")).expect("the fixture loads")
    }

    /// The Figure 4 cradle as the search chooses it (`tests/funnel.rs`), gravity near `g`
    /// during the pivot.
    fn figure4_cradle(task: &Task, g: f64) -> Cradle {
        Cradle {
            palm2_edge: 0,
            palm2_span: [0.0, 0.843],
            pivot: 2,
            gravity: ExactDirection::near_degrees(g, GRAVITY_TOLERANCE_DEG),
            margin: 0.2,
            release_tilt_deg: 12.0,
            release_gravity: outward_normal(task, 2)
                .turned_near_degrees(-12.0, GRAVITY_TOLERANCE_DEG),
        }
    }

    #[test]
    fn the_funnel_cradle_is_confirmed_at_its_exact_directions_and_refused_the_other_way() {
        let task = figure4();
        assert!(certify(&task, 1, &figure4_cradle(&task, -79.0)).is_ok());
        // Gravity the other way round during the pivot pulls the part off palm 2.
        match certify(&task, 1, &figure4_cradle(&task, 101.0)) {
            Err(FunnelError::NotCertified(what)) => assert_eq!(what, "the pivot's start"),
            other => panic!("expected NotCertified, got {other:?}"),
        }
        // Released on the wrong side of the goal edge's normal, the wedge does not hold.
        let mut c = figure4_cradle(&task, -79.0);
        c.release_gravity =
            outward_normal(&task, 2).turned_near_degrees(40.0, GRAVITY_TOLERANCE_DEG);
        assert!(matches!(
            certify(&task, 1, &c),
            Err(FunnelError::NotCertified(_))
        ));
    }

    #[test]
    fn the_funnel_outline_normals_are_the_angles_of_the_exact_normals() {
        let task = figure4();
        let part = Outline::new(&task);
        for e in 0..part.n() {
            let [x, y] = outward_normal(&task, e)
                .vector()
                .clone()
                .map(|c| c.to_f64().unwrap());
            assert_eq!(part.normal_deg(e), y.atan2(x).to_degrees());
            // And the f64 outline's own edge agrees to rounding.
            let (a, b) = part.ends(e);
            let d = sub(b, a);
            assert!(diff(part.normal_deg(e), d[1].atan2(d[0]).to_degrees() - 90.0).abs() < 1e-12);
        }
    }
}
