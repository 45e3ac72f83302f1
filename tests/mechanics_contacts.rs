//! Contacts and the φ range over which a vertex stays a palm's contact.

use twopalm::algebra::{Angle, ExactKernel};
use twopalm::mechanics::{flush_angle, vertex_phi_range, ContactKind, Scene};
use twopalm::task::Task;

#[test]
fn block_corner_ranges_are_the_quadrants() {
    let task = Task::load("fixtures/figure3.json".as_ref()).unwrap();
    let v = task.part.vertices();
    // At θ = 0 the lower-left corner is touched by normals between 0° and 90°.
    let (lo, hi) = vertex_phi_range(v, &Angle::zero(), 0).unwrap();
    assert_eq!(lo, Angle::zero());
    assert_eq!(hi, Angle::from_degrees(90.0).angle);
    let (lo, hi) = vertex_phi_range(v, &Angle::zero(), 2).unwrap();
    assert_eq!(lo, Angle::from_degrees(-180.0).angle);
    assert_eq!(hi, Angle::from_degrees(-90.0).angle);
}

#[test]
fn the_contact_lies_inside_its_range() {
    for path in ["fixtures/figure3.json", "fixtures/figure4.json"] {
        let task = Task::load(path.as_ref()).unwrap();
        let mut checked = 0;
        for th in [-170.0, -95.0, -20.0, 0.0, 13.0, 20.0, 88.0, 140.0] {
            let theta = Angle::from_degrees(th).angle;
            for phi in (-179..180).step_by(7) {
                let phi = Angle::from_degrees(f64::from(phi)).angle;
                let scene =
                    Scene::two_palms(&task, theta.clone(), phi.clone(), phi.clone()).unwrap();
                let c = scene.static_outcome::<ExactKernel>().contacts[0];
                match c {
                    ContactKind::Vertex(j) => {
                        let (lo, hi) = vertex_phi_range(task.part.vertices(), &theta, j).unwrap();
                        assert!(
                            phi.is_strictly_between_ccw(&lo, &hi),
                            "{path} θ {th}: {phi} not in ({lo}, {hi})"
                        );
                        // And no other vertex claims it.
                        for k in (0..task.part.len()).filter(|&k| k != j) {
                            let (lo, hi) =
                                vertex_phi_range(task.part.vertices(), &theta, k).unwrap();
                            assert!(!phi.is_strictly_between_ccw(&lo, &hi));
                        }
                        checked += 1;
                    }
                    ContactKind::Edge(_) => {}
                }
            }
        }
        assert!(checked > 300);
    }
}

/// The flush palm angle of an edge is θ plus its normal's angle in the part's frame when that
/// is rational, the normal turned by θ otherwise: the two agree, exactly, on both paper parts.
#[test]
fn flush_angles_agree_with_the_vertex_arcs() {
    for path in ["fixtures/figure3.json", "fixtures/figure4.json"] {
        let task = Task::load(path.as_ref()).unwrap();
        let vertices = task.part.vertices();
        let n = vertices.len();
        for deg in [-170.0, -19.015, 0.0, 35.0, 90.0, 137.5] {
            let theta = Angle::from_degrees(deg).angle;
            for k in 0..n {
                let (arc_start, _) = vertex_phi_range(vertices, &theta, (k + 1) % n).unwrap();
                assert_eq!(
                    flush_angle(vertices, &theta, k).unwrap(),
                    arc_start,
                    "{path}: edge {k} at {deg}°"
                );
            }
        }
    }
}
