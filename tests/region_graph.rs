//! The region graph across θ slices: events, certified edges, corrupted motions, and a
//! dense-sampling cross-check.

mod common;

use std::sync::OnceLock;

use num_bigint::BigInt;
use num_rational::BigRational;
use twopalm::algebra::{Angle, ExactKernel};
use twopalm::mechanics::{Scene, StaticLabel};
use twopalm::plan::{certify, check, walk, Motion, MotionKind, Rejection};
use twopalm::search::RegionGraph;
use twopalm::task::Task;

type Q = BigRational;

fn graphs() -> &'static [(Task, RegionGraph); 2] {
    static G: OnceLock<[(Task, RegionGraph); 2]> = OnceLock::new();
    G.get_or_init(|| {
        ["fixtures/figure3.json", "fixtures/figure4.json"].map(|p| {
            let task = Task::load(p.as_ref()).unwrap();
            let g = RegionGraph::build(&task).unwrap();
            (task, g)
        })
    })
}

#[test]
fn events_are_listed() {
    for (name, path) in [
        ("events_figure3", "fixtures/figure3.json"),
        ("events_figure4", "fixtures/figure4.json"),
    ] {
        insta::assert_snapshot!(name, common::twopalm(&["events", path]));
    }
}

#[test]
fn a_thousand_random_edges_pass_the_checker() {
    let mut rng = common::Rng(2026);
    // Both kinds of edge must be among those checked.
    let mut rotations_checked = 0;
    for _ in 0..1000 {
        let (task, g) = &graphs()[(rng.next() % 2) as usize];
        let e = g
            .graph
            .edge_weights()
            .nth((rng.next() % g.graph.edge_count() as u64) as usize)
            .unwrap();
        check(task, &e.motion, &e.certificate).unwrap_or_else(|err| panic!("{}: {err}", e.motion));
        rotations_checked += usize::from(e.motion.kind == MotionKind::Rotate);
    }
    for (task, g) in graphs() {
        let rotations = g
            .graph
            .edge_weights()
            .filter(|e| e.motion.kind == MotionKind::Rotate)
            .count();
        println!(
            "{}: {} slices, {} nodes, {} edges ({rotations} ROTATE)",
            task.name,
            g.stack.len(),
            g.graph.node_count(),
            g.graph.edge_count()
        );
        assert!(rotations > 20, "{} has ROTATE edges", task.name);
    }
    assert!(
        (20..980).contains(&rotations_checked),
        "{rotations_checked} of the 1000 edges checked are ROTATE"
    );
}

#[test]
fn a_rotation_edge_pushed_past_its_limit_is_rejected() {
    let (task, g) = &graphs()[0];
    let mut rejected = 0;
    for e in g
        .graph
        .edge_weights()
        .filter(|e| e.motion.kind == MotionKind::Rotate)
        .take(40)
    {
        let m = &e.motion;
        let w = walk(task, MotionKind::Rotate, &m.start, m.ccw).unwrap();
        let Some(stop) = w.stop else { continue };
        let Some(t) = stop.rational_tan_half().cloned().or_else(|| {
            stop.tan_half()
                .map(|t| if m.ccw { t.bounds().1 } else { t.bounds().0 })
        }) else {
            continue;
        };
        // 10⁻⁹ rad past the exact limit.
        let dt = (Q::from_integer(1.into()) + &t * &t) / Q::from_integer(2.into())
            * Q::new(BigInt::from(1), BigInt::from(1_000_000_000));
        let past = Angle::from_tan_half(if m.ccw { &t + &dt } else { &t - &dt });
        let corrupt = Motion {
            to: past,
            ..m.clone()
        };
        match certify(task, &corrupt) {
            Err(
                Rejection::LeavesEquilibrium { .. }
                | Rejection::SameVertex { .. }
                | Rejection::ContactChanges { .. },
            ) => rejected += 1,
            Err(other) => panic!("{corrupt}: wrong reason: {other}"),
            Ok(_) => panic!("{corrupt}: certified past its limit"),
        }
        // The edge's own certificate does not fit the corrupted motion either.
        assert!(check(task, &corrupt, &e.certificate).is_err());
    }
    assert!(rejected >= 10, "{rejected}");
}

#[test]
fn dense_sampling_along_edges() {
    let mut rng = common::Rng(7);
    let mut rotations = 0;
    for n in 0..200 {
        let (task, g) = &graphs()[n % 2];
        let e = g
            .graph
            .edge_weights()
            .nth((rng.next() % g.graph.edge_count() as u64) as usize)
            .unwrap();
        let m = &e.motion;
        rotations += usize::from(m.kind == MotionKind::Rotate);
        for p in common::points_along(m, 1000).iter().take(1000) {
            let c = m.at(p);
            let label = Scene::two_palms(task, c.theta, c.phi[0].clone(), c.phi[1].clone())
                .unwrap()
                .static_label::<ExactKernel>();
            assert!(
                matches!(label, StaticLabel::Equilibrium(_)),
                "{m}: {label:?}"
            );
        }
    }
    assert!(
        (5..195).contains(&rotations),
        "{rotations} of the 200 edges sampled are ROTATE"
    );
}
