//! The paper's section 5 figures in the engine: each fixture is simulated (the palm moving as
//! its `sliding` field says: still for Figures 8 and 10, right along the table for 12 and 14,
//! out along itself for 16) and the engine's outcome must equal the exact prediction that
//! `tests/section5.rs` asserts. Where the exact mechanics gives a start of motion, the engine's
//! slip at each contact must also go the way that motion's contact modes say.

use twopalm::algebra::ExactKernel;
use twopalm::mechanics::{load_scene, Classification, PointMode, SlipDir};
use twopalm::sim::section5::{run, Outcome, PalmMotion, Section5Options, Section5Run};

/// A contact the exact motion says slips must have slipped at least this far, mm (the palm
/// moves 10 mm in a run).
const SLIPS_MM: f64 = 1.0;
/// A contact the exact motion says sticks must have slipped less than this, mm.
const STICKS_MM: f64 = 0.5;

/// Simulates a fixture with the default options, prints what it measured, and returns the run
/// with the exact classification.
fn simulate(name: &str) -> (Section5Run, Classification) {
    let loaded = load_scene(format!("fixtures/{name}.json").as_ref()).unwrap();
    let exact = loaded.scene.classify::<ExactKernel>(&loaded.initial);
    let r = run(&loaded, &Section5Options::default()).unwrap();
    let m = &r.measured;
    eprintln!(
        "{name}: palm {:?} moved ({:.3}, {:.3}) mm; block moved ({:.3}, {:.3}) mm, relative \
         to the palm ({:.3}, {:.3}) mm, dropped {:.3} mm, turned {:.3}° (peak {:.3}°); slip on \
         the table {:.3} mm, on the palm {:.3} mm (along each t); touching table {}, palm {}: \
         {:?} (exact: {:?}, motion {:?})",
        r.motion,
        m.palm_displacement_mm[0],
        m.palm_displacement_mm[1],
        m.part_displacement_mm[0],
        m.part_displacement_mm[1],
        m.relative_displacement_mm[0],
        m.relative_displacement_mm[1],
        m.drop_mm,
        m.rotation_deg,
        m.peak_rotation_deg,
        m.table_slip_mm,
        m.palm_slip_mm,
        m.touching_table,
        m.touching_palm,
        r.outcome,
        exact.label,
        exact.motion,
    );
    (r, exact)
}

const TABLE: usize = 0;
const PALM: usize = 1;

/// The engine's slip at `surface` (0 the table, 1 the palm) agrees with a contact mode: at least
/// [`SLIPS_MM`] the mode's way if it slips, under [`STICKS_MM`] if it sticks.
fn assert_slip(r: &Section5Run, surface: usize, mode: PointMode) {
    let slip = [r.measured.table_slip_mm, r.measured.palm_slip_mm][surface];
    let ok = match mode {
        PointMode::Slips(SlipDir::Plus) => slip >= SLIPS_MM,
        PointMode::Slips(SlipDir::Minus) => slip <= -SLIPS_MM,
        PointMode::Sticks => slip.abs() < STICKS_MM,
        PointMode::Separates => true,
    };
    assert!(
        ok,
        "surface {surface}: expected {mode:?}, the engine slipped {slip} mm: {r:?}"
    );
}

/// The engine's slips at both contacts agree with the modes, in surface order.
fn assert_slips_as(r: &Section5Run, modes: &[PointMode]) {
    for (surface, mode) in modes.iter().enumerate() {
        assert_slip(r, surface, *mode);
    }
}

/// The modes, by surface, of the exact classification's single motion.
fn exact_modes(c: &Classification) -> Vec<PointMode> {
    assert_eq!(c.motions.len(), 1, "{c:?}");
    c.motions[0].modes.iter().map(|m| m.mode).collect()
}

fn moves_along(r: &Section5Run, d: [f64; 2]) -> bool {
    match r.motion {
        PalmMotion::Along(e) => (e[0] - d[0]).abs() < 1e-9 && (e[1] - d[1]).abs() < 1e-9,
        PalmMotion::Still => false,
    }
}

#[test]
fn figure8_the_block_falls_rotating_clockwise() {
    let (r, exact) = simulate("figure8");
    assert_eq!(r.motion, PalmMotion::Still);
    assert!(!exact.statics.equilibrium);
    assert_eq!(r.outcome, Outcome::Falls, "{r:?}");
    // Clockwise, as the exact motion's angular acceleration says.
    assert!(r.measured.rotation_deg < -1.0, "{r:?}");
    // Sliding on both: left along the table and down the palm.
    assert_slips_as(&r, &exact_modes(&exact));
}

#[test]
fn figure10_the_block_stays() {
    let (r, exact) = simulate("figure10");
    assert_eq!(r.motion, PalmMotion::Still);
    assert!(exact.statics.equilibrium && exact.motions.is_empty());
    assert_eq!(r.outcome, Outcome::Stays, "{r:?}");
    assert!(
        r.measured.touching_table && r.measured.touching_palm,
        "{r:?}"
    );
    assert_slips_as(&r, &[PointMode::Sticks, PointMode::Sticks]);
}

#[test]
fn figure12_dragging_fails_and_the_block_rotates_down() {
    let (r, exact) = simulate("figure12");
    // The palm moves right along the table.
    assert!(moves_along(&r, [1.0, 0.0]), "{:?}", r.motion);
    assert_eq!(r.outcome, Outcome::Falls, "{r:?}");
    // Clockwise, as the exact motion's angular acceleration says.
    assert!(r.measured.rotation_deg < -1.0, "{r:?}");
    // The block slips +t down the palm, as the exact motion says.
    let modes = exact_modes(&exact);
    assert_slip(&r, PALM, modes[PALM]);
    // At the table the two differ in where they start. The exact motion starts with the block
    // already sliding right with the palm (the fixture's `sliding: -t`) and has it keep
    // slipping −t; the engine's block starts at rest and, since it cannot be dragged, never
    // starts sliding on the table: it pivots on its table corner while it slips down the
    // palm, the quasi-static slip +t on the palm that the static label allows.
    assert_eq!(modes[TABLE], PointMode::Slips(SlipDir::Minus));
    assert_slip(&r, TABLE, PointMode::Sticks);
    assert!(exact.statics.sliding.allows(PALM, SlipDir::Plus));
}

#[test]
fn figure14_the_block_tracks_the_palm() {
    let (r, exact) = simulate("figure14");
    assert!(moves_along(&r, [1.0, 0.0]), "{:?}", r.motion);
    assert_eq!(r.outcome, Outcome::Tracks, "{r:?}");
    assert!(
        r.measured.touching_table && r.measured.touching_palm,
        "{r:?}"
    );
    // Slipping −t (right) on the table, stuck to the palm.
    assert_slips_as(&r, &exact_modes(&exact));
}

#[test]
fn figure16_the_palm_slips_out_and_the_block_stays() {
    let (r, exact) = simulate("figure16");
    // The palm slides out along itself, to the upper right.
    let h = std::f64::consts::FRAC_1_SQRT_2;
    assert!(moves_along(&r, [h, h]), "{:?}", r.motion);
    assert_eq!(r.outcome, Outcome::SlipsOut, "{r:?}");
    assert!(
        r.measured.touching_table && r.measured.touching_palm,
        "{r:?}"
    );
    // Stuck on the table, slipping +t relative to the palm.
    assert_slips_as(&r, &exact_modes(&exact));
}
