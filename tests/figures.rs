//! `twopalm figures`: every figure is written, parses as XML and holds what it draws (the
//! palms, the part, the labels); and every mechanical claim its caption makes holds in the
//! exact objects it was drawn from, or, for the simulations, in the engine's measurement.
//!
//! The figures are generated once per test binary: planning the three plans takes most of it.

mod common;

use std::collections::BTreeSet;
use std::path::PathBuf;
use std::str::FromStr;
use std::sync::OnceLock;

use num_rational::BigRational;
use num_traits::{Signed, Zero};
use twopalm::algebra::ExactKernel;
use twopalm::figures::{
    classify_scene, key_mode, paper_data, paper_figures, write_figures, Figure, PaperData,
    PaperRun, FLIP_TIMES_S, NUMBERS, SNAPSHOT_TIMES_S,
};
use twopalm::mechanics::{
    BoundaryKind, Classification, ConeEdge, ContactKind, Label, MotionCode, Scene, SlipDir, Support,
};
use twopalm::plan::{check_plan, ReleaseMode, Step};
use twopalm::sim::section5::{palm_motion, Outcome, PalmMotion};

type Q = BigRational;

struct Generated {
    data: PaperData,
    figures: Vec<Figure>,
    dir: PathBuf,
}

fn generated() -> &'static Generated {
    static G: OnceLock<Generated> = OnceLock::new();
    G.get_or_init(|| {
        let data = paper_data().unwrap();
        let figures = paper_figures(&data).unwrap();
        let dir = std::env::temp_dir().join(format!("twopalm-figures-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        write_figures(&dir, &figures).unwrap();
        Generated { data, figures, dir }
    })
}

fn figure(n: u32) -> &'static Figure {
    generated()
        .figures
        .iter()
        .find(|f| f.number == n)
        .unwrap_or_else(|| panic!("no figure {n}"))
}

fn run_of(cones_figure: u32) -> &'static PaperRun {
    generated()
        .data
        .runs
        .iter()
        .find(|r| r.cones_figure == cones_figure)
        .unwrap()
}

/// The classes of every element, with how often each occurs.
fn classes(doc: &roxmltree::Document) -> Vec<String> {
    doc.descendants()
        .filter_map(|n| n.attribute("class"))
        .flat_map(|c| c.split_whitespace().map(str::to_string).collect::<Vec<_>>())
        .collect()
}

fn count(classes: &[String], class: &str) -> usize {
    classes.iter().filter(|c| *c == class).count()
}

fn by_id<'a>(doc: &'a roxmltree::Document, id: &str) -> Option<roxmltree::Node<'a, 'a>> {
    doc.descendants().find(|n| n.attribute("id") == Some(id))
}

fn text_of(n: roxmltree::Node) -> String {
    n.descendants()
        .filter(|d| d.is_text())
        .filter_map(|d| d.text())
        .map(str::trim)
        .filter(|t| !t.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

fn label_texts(doc: &roxmltree::Document) -> BTreeSet<String> {
    doc.descendants()
        .filter(|n| {
            n.attribute("class")
                .is_some_and(|c| c.split_whitespace().any(|w| w == "label"))
        })
        .map(text_of)
        .collect()
}

#[test]
fn every_figure_is_written_parses_and_holds_its_elements() {
    let g = generated();
    assert_eq!(
        g.figures.iter().map(|f| f.number).collect::<Vec<_>>(),
        NUMBERS
    );
    for n in NUMBERS {
        let path = g.dir.join(format!("figure{n}.svg"));
        let text =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let doc = roxmltree::Document::parse(&text)
            .unwrap_or_else(|e| panic!("{} is not XML: {e}", path.display()));
        assert_eq!(doc.root_element().tag_name().name(), "svg", "figure {n}");
        let title = by_id(&doc, "title").map(text_of).unwrap_or_default();
        assert!(title.starts_with(&format!("Figure {n}:")), "{n}: {title}");
        let caption = by_id(&doc, "caption").map(text_of).unwrap_or_default();
        assert!(
            caption.starts_with(&format!("Figure {n}:")),
            "{n}: {caption}"
        );
        let cs = classes(&doc);
        let labels = label_texts(&doc);
        match n {
            3..=5 => {
                let p = g.data.plans.iter().find(|p| p.figure == n).unwrap();
                let frames = p.plan.steps.len() + 1;
                assert_eq!(count(&cs, "part"), frames, "figure {n}: a part per frame");
                assert!(count(&cs, "palm1") >= frames - 1, "figure {n}");
                assert!(count(&cs, "palm2") >= 1, "figure {n}");
                assert_eq!(count(&cs, "frame"), frames, "figure {n}: frame numbers");
                assert_eq!(
                    count(&cs, "step"),
                    p.plan.steps.len(),
                    "figure {n}: a label per step"
                );
            }
            6 => {
                assert_eq!(
                    count(&cs, "part"),
                    FLIP_TIMES_S.len(),
                    "figure 6: a block per frame"
                );
                assert_eq!(
                    count(&cs, "palm"),
                    FLIP_TIMES_S.len(),
                    "figure 6: a palm per frame"
                );
                assert_eq!(
                    count(&cs, "time"),
                    FLIP_TIMES_S.len(),
                    "figure 6: a time per frame"
                );
            }
            8 | 10 | 12 | 14 | 16 | 18 => {
                assert_eq!(count(&cs, "part"), 1, "figure {n}");
                assert!(by_id(&doc, "palm2").is_some(), "figure {n}");
                let other = if n == 18 { "palm1" } else { "table" };
                assert!(by_id(&doc, other).is_some(), "figure {n}");
                // Two wedges per contact point, two contacts.
                assert_eq!(count(&cs, "cone"), 4, "figure {n}");
                assert!(by_id(&doc, "com-vertical").is_some(), "figure {n}");
                assert!(count(&cs, "crossing") >= 2, "figure {n}");
                assert_eq!(
                    by_id(&doc, "key-point").is_some(),
                    [12, 14, 16].contains(&n),
                    "figure {n}"
                );
                assert_eq!(by_id(&doc, "critical-point").is_some(), n == 18);
                let names: &[&str] = if n == 18 {
                    &["Palm 1", "Palm 2"]
                } else {
                    &["table", "Palm 2"]
                };
                for name in names {
                    assert!(labels.contains(*name), "figure {n}: {labels:?}");
                }
            }
            9 | 11 | 13 | 15 | 17 => {
                assert_eq!(count(&cs, "part"), SNAPSHOT_TIMES_S.len(), "figure {n}");
                assert_eq!(count(&cs, "snapshot"), SNAPSHOT_TIMES_S.len() - 1);
                assert!(by_id(&doc, "table").is_some() && by_id(&doc, "palm2").is_some());
                assert_eq!(count(&cs, "time"), SNAPSHOT_TIMES_S.len(), "figure {n}");
            }
            19 => {
                assert_eq!(count(&cs, "part"), 1);
                for id in ["palm1", "palm2", "com", "theta-arc", "phi1-arc", "phi2-arc"] {
                    assert!(by_id(&doc, id).is_some(), "figure 19: {id}");
                }
                for l in ["θ", "φ₁", "φ₂", "n₁", "n₂", "g", "Palm 1", "Palm 2"] {
                    assert!(labels.contains(l), "figure 19: {l} in {labels:?}");
                }
                assert_eq!(count(&cs, "contact"), 2);
            }
            20 => {
                let s = &g.data.figure20;
                assert!(count(&cs, "cell") >= s.cells.len());
                assert_eq!(count(&cs, "region"), s.regions.len());
            }
            _ => unreachable!(),
        }
    }
}

#[test]
fn captions_state_their_data() {
    // The friction (and the angles) of each figure, as its fixture gives them.
    let want: &[(u32, &[&str])] = &[
        (3, &["0.287", "0.81"]),
        (4, &["0.445", "0.554"]),
        (5, &["0.445", "0.554"]),
        (6, &["20 mm", "10 m/s²", "μ = 10", "10 G"]),
        (8, &["0.25", "θ = 20°", "φ = 135°"]),
        (9, &["0.25", "θ = 20°"]),
        (10, &["0.5", "0.25", "φ = 135°"]),
        (11, &["0.5", "0.25"]),
        (12, &["0.2", "0.8", "φ = 125°"]),
        (13, &["0.2", "0.8"]),
        (14, &["0.2", "0.8", "φ = 113°"]),
        (15, &["0.2", "0.8"]),
        (16, &["0.2", "0.85", "φ = 135°"]),
        (17, &["0.2", "0.85"]),
        (18, &["0.25", "0.7", "θ = 20°", "φ₁ = 70°", "φ₂ = 120°"]),
        (19, &["θ = 20°", "φ₁ = 70°", "φ₂ = 120°"]),
        (20, &["θ = 20°", "0.25", "0.7"]),
    ];
    for (n, parts) in want {
        let caption = figure(*n).caption.join(" ");
        for p in *parts {
            assert!(caption.contains(p), "figure {n}: {p:?} in {caption}");
        }
    }
}

// --- The plan figures ---

#[test]
fn figures_3_4_and_5_are_checked_plans_and_figure_5_slides_three_times() {
    let plans = &generated().data.plans;
    for p in plans {
        check_plan(&p.task, &p.plan).unwrap();
        assert_eq!(p.plan.steps[0].name(), "TILT", "figure {}", p.figure);
    }
    let slides = |p: &twopalm::plan::Plan| p.steps.iter().filter(|s| s.name() == "SLIDE").count();
    let (p4, p5) = (&plans[1].plan, &plans[2].plan);
    assert!(slides(p5) >= 3, "figure 5 has {} SLIDEs", slides(p5));
    // The cheaper SLIDE is what makes the difference: Figure 5 slides more than Figure 4.
    assert!(slides(p5) > slides(p4), "{} vs {}", slides(p5), slides(p4));
    assert_ne!(p4.steps, p5.steps, "figure 5 is a different plan");
    // The caption's count and places of the SLIDEs are the plan's.
    let caption = figure(5).caption.join(" ");
    assert!(
        caption.contains(&format!("{} SLIDE,", slides(p5))),
        "{caption}"
    );
}

#[test]
fn figure_4_and_5_release_by_gravity_as_the_captions_say() {
    for p in &generated().data.plans[1..] {
        let mode = p.plan.steps.iter().find_map(|s| match s {
            Step::Release { mode, .. } => Some(*mode),
            _ => None,
        });
        let caption = figure(p.figure).caption.join(" ");
        match mode {
            Some(ReleaseMode::Gravity { pivot }) => {
                // The pivot is an end of the goal edge.
                assert!([2, 3].contains(&pivot), "figure {}", p.figure);
                assert!(
                    caption.contains(&format!("over vertex {pivot}")),
                    "{caption}"
                );
            }
            other => panic!("figure {}: release {other:?}", p.figure),
        }
    }
}

// --- Figures 8 to 17 ---

/// Whether the two-sided friction cones of a table-and-palm scene meet on the centre-of-mass
/// vertical, decided exactly. On the vertical each cone covers a union of intervals whose ends
/// are the heights where its edge lines cross it, so it is enough to test those heights, the
/// midpoints between them and a point beyond each end.
fn cones_meet_on_the_vertical(scene: &Scene, c: &Classification) -> bool {
    let mut ys: Vec<Q> = c
        .crossings
        .iter()
        .filter_map(|x| x.y_exact.as_deref())
        .map(|y| Q::from_str(y).unwrap())
        .collect();
    ys.sort();
    let mut candidates = ys.clone();
    for w in ys.windows(2) {
        candidates.push((&w[0] + &w[1]) / Q::from_integer(2.into()));
    }
    let one = Q::from_integer(1.into());
    candidates.push(&ys[0] - &one);
    candidates.push(&ys[ys.len() - 1] + &one);
    let n = scene.part().len();
    let inside = |i: usize, y: &Q| {
        let edges = scene.surfaces()[i].cone_edges();
        c.contacts[i].vertices(n).into_iter().any(|j| {
            let p = scene.world_offset(j);
            let off = [-p[0].clone(), y - &p[1]];
            let cross = |e: &[Q; 2]| &e[0] * &off[1] - &e[1] * &off[0];
            let (a, b) = (cross(&edges[0]), cross(&edges[1]));
            a.is_zero() || b.is_zero() || a.is_positive() != b.is_positive()
        })
    };
    candidates.iter().any(|y| inside(0, y) && inside(1, y))
}

#[test]
fn figure_8_the_cones_do_not_meet_and_equilibrium_is_impossible() {
    let r = run_of(8);
    let c = classify_scene(&r.scene);
    assert!(!cones_meet_on_the_vertical(&r.scene.scene, &c));
    assert!(!c.statics.equilibrium);
    assert!(figure(8).caption[1].contains("do not intersect"));
}

#[test]
fn figure_10_the_cones_meet_and_equilibrium_is_possible() {
    let r = run_of(10);
    let c = classify_scene(&r.scene);
    assert!(cones_meet_on_the_vertical(&r.scene.scene, &c));
    assert!(c.statics.equilibrium);
    assert!(figure(10).caption[1].contains("do intersect"));
}

/// The key point of a scene's sliding mode, and the surface that slides.
fn key_point(cones_figure: u32) -> (twopalm::mechanics::KeyPoint, usize, SlipDir) {
    let r = run_of(cones_figure);
    let (surface, dir) = key_mode(&r.scene).expect("a sliding scene");
    let c = classify_scene(&r.scene);
    let k = c
        .key_points
        .iter()
        .find(|k| k.surface == surface && k.dir == dir)
        .unwrap()
        .clone();
    (k, surface, dir)
}

/// Whether the palm moves straight to the right, along the table (its direction is the
/// table's tangent, rounded to f64).
fn moves_right(l: &twopalm::mechanics::LoadedScene) -> bool {
    matches!(palm_motion(l).unwrap(), PalmMotion::Along(d) if (d[0] - 1.0).abs() < 1e-12 && d[1].abs() < 1e-12)
}

#[test]
fn figure_12_the_key_point_lies_outside_the_palms_cone() {
    let (k, surface, dir) = key_point(12);
    // The table's left cone edge (e⁺): the block would slip −t, to the right, on the table.
    let r = run_of(12);
    assert_eq!(r.scene.scene.surfaces()[surface].support, Support::Table);
    assert_eq!((dir, dir.opposing_edge()), (SlipDir::Minus, ConeEdge::Plus));
    assert_eq!(k.inside_other_cone, Some(false));
    assert!(!k.possible);
    // The palm is about to move straight to the right.
    assert!(moves_right(&r.scene));
    assert_eq!(
        classify_scene(&r.scene).motion,
        Some(MotionCode::SlidesBoth)
    );
    let caption = figure(12).caption[1].clone();
    assert!(caption.contains("lies outside") && caption.contains("impossible"));
}

#[test]
fn figure_14_the_key_point_lies_inside_the_palms_cone() {
    let (k, surface, dir) = key_point(14);
    let r = run_of(14);
    assert_eq!(r.scene.scene.surfaces()[surface].support, Support::Table);
    assert_eq!(dir, SlipDir::Minus);
    assert_eq!(k.inside_other_cone, Some(true));
    assert!(k.possible);
    assert!(moves_right(&r.scene));
    // A shallower palm than Figure 12's.
    let phi = |n: u32| run_of(n).scene.scene.surfaces()[1].phi.to_degrees();
    assert!((phi(14) - 90.0).abs() < (phi(12) - 90.0).abs());
    let c = classify_scene(&r.scene);
    assert_eq!(c.motion, Some(MotionCode::Tracks));
    assert!(figure(14).caption[1].contains("lies inside"));
}

#[test]
fn figure_16_the_palms_key_point_lies_inside_the_tables_cone() {
    let (k, surface, dir) = key_point(16);
    let r = run_of(16);
    // The palm's right cone edge (e⁻): the block slips +t relative to the palm as the palm
    // slides out to the upper right along itself.
    assert_eq!(r.scene.scene.surfaces()[surface].support, Support::Palm2);
    assert_eq!((dir, dir.opposing_edge()), (SlipDir::Plus, ConeEdge::Minus));
    assert_eq!(k.inside_other_cone, Some(true));
    assert!(k.possible);
    let PalmMotion::Along(d) = palm_motion(&r.scene).unwrap() else {
        panic!("the palm moves");
    };
    assert!(d[0] > 0.0 && d[1] > 0.0, "upper right: {d:?}");
    assert!(figure(16).caption[1].contains("lies inside"));
}

#[test]
fn figure_6_the_block_ends_upright_as_its_caption_says() {
    let (options, run) = &generated().data.figure6;
    assert_eq!(run.outcome, twopalm::sim::FlipOutcome::Upright);
    assert!(
        (run.final_theta_deg - 90.0).abs() < 3.0,
        "{}",
        run.final_theta_deg
    );
    assert!((run.peak_accel_g - 10.0).abs() < 0.5);
    assert_eq!((options.palm_length_mm, options.mu), (20.0, 10.0));
    assert!(figure(6).caption[0].contains("ends standing upright"));
}

#[test]
fn figures_9_to_17_show_the_outcomes_the_paper_reports() {
    for (cones, sim, want) in [
        (8, 9, Outcome::Falls),
        (10, 11, Outcome::Stays),
        (12, 13, Outcome::Falls),
        (14, 15, Outcome::Tracks),
        (16, 17, Outcome::SlipsOut),
    ] {
        let r = run_of(cones);
        assert_eq!(r.simulation_figure, sim);
        assert_eq!(r.run.outcome, want, "figure {sim}: {:?}", r.run.measured);
        // The caption's outcome is the engine's.
        let caption = figure(sim).caption[1].clone();
        assert!(
            caption.contains(twopalm::figures::outcome_words(want)),
            "{caption}"
        );
    }
    // Falls means a drop of the centre of mass; in Figure 13 it also turns down.
    assert!(run_of(12).run.measured.rotation_deg < 0.0);
}

// --- Figures 18, 19 and 20 ---

#[test]
fn figure_18_lies_exactly_on_the_critical_curve() {
    let f = &generated().data.figure18;
    let scene = f.scene().unwrap();
    let c = scene.classify::<ExactKernel>(&[]);
    assert_eq!(
        c.contacts,
        vec![ContactKind::Vertex(0), ContactKind::Vertex(1)]
    );
    // Palm 1's right cone edge (e⁻) and palm 2's left cone edge (e⁺) meet on the vertical.
    assert!(c.on_boundaries.contains(&BoundaryKind::CriticalCurve {
        edge1: ConeEdge::Minus,
        edge2: ConeEdge::Plus,
    }));
    let y = |surface: usize, edge: ConeEdge| {
        c.crossings
            .iter()
            .find(|x| x.surface == surface && x.edge == edge)
            .and_then(|x| x.y_exact.clone())
    };
    assert!(y(0, ConeEdge::Minus).is_some());
    assert_eq!(y(0, ConeEdge::Minus), y(1, ConeEdge::Plus));
    assert!(figure(18).caption[1].contains("lies exactly on"));
}

#[test]
fn figure_19_palm_1_touches_vertex_0_and_palm_2_vertex_1() {
    let scene = &generated().data.figure19;
    let contacts = scene.static_outcome::<ExactKernel>().contacts;
    assert_eq!(
        contacts,
        vec![ContactKind::Vertex(0), ContactKind::Vertex(1)]
    );
    let caption = figure(19).caption[1].clone();
    assert!(caption.contains("Palm 1 touches vertex 0 and palm 2 touches vertex 1"));
}

#[test]
fn figure_20_letters_are_the_labels_at_the_samples_and_same_vertex_squares_are_white() {
    let s = &generated().data.figure20;
    let task = twopalm::figures::paper_task("figure18").unwrap();
    let theta = s.scene().theta().clone();
    let mut without = 0;
    for (i, r) in s.regions.iter().enumerate() {
        // The letter drawn is the exact label at the region's representative state.
        let c = &s.cells[r.cells[0]];
        let scene =
            Scene::two_palms(&task, theta.clone(), c.sample.0.clone(), c.sample.1.clone()).unwrap();
        let label = scene.label::<ExactKernel>();
        assert_eq!(s.region_letter(i), label, "region {i}");
        assert_eq!(label.statics(), r.label, "region {i}");
        without += usize::from(matches!(label, Label::NoEquilibrium(_)));
    }
    assert!(without >= 1, "some orientations hold no equilibrium");
    // Four vertices: 16 vertex pairs, of which the 4 same-vertex ones are invalid.
    assert_eq!(s.rectangles.len(), 12);
    assert!(s.rectangles.iter().all(|r| r.pair.0 != r.pair.1));
    let caption = figure(20).caption.join(" ");
    assert!(caption.contains("the 4 of 16 vertex-pair squares"));
}

#[test]
fn figures_refuses_an_output_folder_that_is_a_file() {
    let file = std::env::temp_dir().join(format!("twopalm-figures-file-{}", std::process::id()));
    std::fs::write(&file, "not a folder").unwrap();
    let err = common::twopalm_fails(&["figures", "--out", file.to_str().unwrap()], 1);
    assert!(err.contains("cannot write"), "{err}");
    let _ = std::fs::remove_file(&file);
}
