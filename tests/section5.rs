//! The paper's section 5 book-placing cases (Figures 8–17): a block between a table and a palm.
//! Each fixture's outcome is asserted as the paper states it, statically and in the
//! contact-mode dynamics.

use num_traits::{Signed, Zero};
use twopalm::algebra::ExactKernel;
use twopalm::mechanics::{load_scene, Classification, Label, MotionCode, SlipDir};

fn classify(name: &str) -> Classification {
    let l = load_scene(format!("fixtures/{name}.json").as_ref()).unwrap();
    l.scene.classify::<ExactKernel>(&l.initial)
}

const TABLE: usize = 0;
const PALM: usize = 1;

#[test]
fn figure8_the_block_falls_rotating_down() {
    let c = classify("figure8");
    assert!(!c.statics.equilibrium, "{c:?}");
    // The cone edges' crossings of the centre-of-mass vertical: the table's cone covers
    // y ≥ 79.4 mm, the palm's 19.8 to 53.5 mm. They do not meet.
    let ys: Vec<f64> = c.crossings.iter().map(|x| x.y_mm.unwrap()).collect();
    assert!(
        (ys[0] - 79.425).abs() < 1e-3 && (ys[2] - 53.549).abs() < 1e-3,
        "{ys:?}"
    );
    assert_eq!(c.label, Label::NoEquilibrium(MotionCode::SlidesBoth));
    assert_eq!(c.motions.len(), 1);
    let m = &c.motions[0];
    // Clockwise: the raised end comes down while the block falls.
    assert!(m.alpha.is_negative() && m.accel[1].is_negative(), "{m:?}");
}

#[test]
fn figure10_the_block_stays() {
    let c = classify("figure10");
    assert!(c.statics.equilibrium);
    // Its dynamics from rest: the only consistent start is to stay put.
    let l = load_scene("fixtures/figure10.json".as_ref()).unwrap();
    let motions = l.scene.consistent_motions(&c.contacts, &l.initial);
    assert_eq!(
        MotionCode::of_all(&motions, 2),
        MotionCode::Tracks,
        "{motions:?}"
    );
}

#[test]
fn figure12_dragging_fails() {
    let c = classify("figure12");
    assert!(
        c.statics.equilibrium,
        "the block rests before the palm moves"
    );
    // Dragging right slips the block −t (rightwards) on the table: impossible, and the key point
    // (the table's left cone edge on the vertical) lies outside the palm's cone.
    assert!(!c.statics.sliding.allows(TABLE, SlipDir::Minus));
    let key = c
        .key_points
        .iter()
        .find(|k| k.surface == TABLE && k.dir == SlipDir::Minus)
        .unwrap();
    assert_eq!(key.inside_other_cone, Some(false));
    // As the palm moves, the block slips down the palm and rotates down.
    assert_eq!(c.motion, Some(MotionCode::SlidesBoth));
    let m = &c.motions[0];
    assert!(m.alpha.is_negative(), "{m:?}");
}

#[test]
fn figure14_dragging_succeeds() {
    let c = classify("figure14");
    assert!(c.statics.equilibrium);
    assert!(c.statics.sliding.allows(TABLE, SlipDir::Minus));
    let key = c
        .key_points
        .iter()
        .find(|k| k.surface == TABLE && k.dir == SlipDir::Minus)
        .unwrap();
    assert_eq!(key.inside_other_cone, Some(true));
    // The block tracks the palm without rotating.
    assert_eq!(c.motion, Some(MotionCode::Tracks));
    assert!(c.motions.iter().all(|m| m.alpha.is_zero()));
}

#[test]
fn figure16_the_palm_slips_out_and_the_block_stays() {
    let c = classify("figure16");
    assert!(c.statics.equilibrium);
    // The palm slides up and right along itself: the block slips +t relative to the palm.
    assert!(c.statics.sliding.allows(PALM, SlipDir::Plus));
    let key = c
        .key_points
        .iter()
        .find(|k| k.surface == PALM && k.dir == SlipDir::Plus)
        .unwrap();
    assert_eq!(key.inside_other_cone, Some(true));
    assert_eq!(c.motion, Some(MotionCode::Tracks));
}
