//! Which two-palm grasps hold in the engine, of those the statics allows (`docs/ROBUSTNESS.md`,
//! "Which grasps hold"). Over a grid of part orientations θ and palm angles φ₁, φ₂, each
//! configuration with equilibrium is classed by its label and by whether the part, at rest,
//! can only stay ([`Scene::stays_unambiguously`]). It is then held still in the engine for 2 s:
//! the part is placed exactly, each palm's surface centred on its contact vertex, palm 2
//! pressed `SQUEEZE` mm along its normal into the part. The grasp holds when the part moves
//! less than 0.5 mm and 0.5°.
//!
//! ```text
//! cargo run --release --example grasps -- TASK [--squeeze MM] [--step DEG] [--map THETA]
//! ```
//!
//! `--map THETA` prints the slice at θ instead, as characters: `.` no equilibrium, `o` an
//! ambiguous equilibrium, `#` an unambiguous one (φ₁ across, φ₂ down, `--step` apart).
//!
//! Palms are 100 mm long and centred on the contact, so a grasp near a flush edge may touch a
//! second vertex in the engine; a few unambiguous grasps fail for that reason.

use std::collections::BTreeMap;
use std::path::PathBuf;

use num_traits::ToPrimitive;
use twopalm::algebra::{Angle, ExactKernel};
use twopalm::mechanics::Scene;
use twopalm::sim::{Engine, EngineSettings, PartShape, Pose2};
use twopalm::task::Task;

/// What the grid finds at one configuration.
enum Class {
    NoEquilibrium,
    Equilibrium { label: char, unambiguous: bool },
}

fn classify(task: &Task, th: f64, p1: f64, p2: f64) -> Option<Class> {
    // Off the grid lines by a little, so that no palm lies exactly flush on an edge.
    let a = |d: f64| Angle::from_degrees(d + 0.0123).angle;
    let scene = Scene::two_palms(task, a(th), a(p1), a(p2)).ok()?;
    let out = scene.static_outcome::<ExactKernel>();
    Some(if out.equilibrium {
        Class::Equilibrium {
            label: out.sliding.digit(),
            unambiguous: scene.stays_unambiguously(),
        }
    } else {
        Class::NoEquilibrium
    })
}

/// Holds the configuration still for 2 s; whether the part stays.
fn holds(task: &Task, vertices: &[[f64; 2]], th: f64, p1: f64, p2: f64, squeeze: f64) -> bool {
    let (s, c) = th.to_radians().sin_cos();
    let world: Vec<[f64; 2]> = vertices
        .iter()
        .map(|v| [c * v[0] - s * v[1], s * v[0] + c * v[1]])
        .collect();
    // The contact vertex: extreme against the palm's normal.
    let contact = |phi: f64| {
        let (ns, nc) = phi.to_radians().sin_cos();
        let along = |v: &[f64; 2]| nc * v[0] + ns * v[1];
        let v = world
            .iter()
            .min_by(|a, b| along(a).total_cmp(&along(b)))
            .expect("a part has vertices");
        (*v, [nc, ns])
    };
    let mut engine = Engine::new(&EngineSettings::default());
    let shape = PartShape {
        vertices_mm: vertices.to_vec(),
        center_of_mass_mm: [0.0, 0.0],
    };
    let Some(part) = engine.add_part(&shape, Pose2::new(0.0, 0.0, th)) else {
        return false;
    };
    let mu = |i: usize| task.friction[i].to_f64().unwrap_or(0.0);
    let (c1, _) = contact(p1);
    let (c2, n2) = contact(p2);
    engine.add_palm(100.0, mu(0), Pose2::new(c1[0], c1[1], p1));
    let pressed = Pose2::new(c2[0] + n2[0] * squeeze, c2[1] + n2[1] * squeeze, p2);
    engine.add_palm(100.0, mu(1), pressed);
    for _ in 0..2000 {
        engine.step();
    }
    let p = engine.pose(part);
    p.x_mm.hypot(p.y_mm) < 0.5 && (p.angle_deg - th).abs() < 0.5
}

fn main() -> Result<(), String> {
    let mut it = std::env::args().skip(1);
    let (mut task, mut squeeze, mut step, mut map) = (None, 0.0, 30.0, None);
    while let Some(a) = it.next() {
        let mut value = |name: &str| -> Result<f64, String> {
            let v = it.next().ok_or(format!("{name} needs a value"))?;
            v.parse()
                .map_err(|_| format!("{name}: {v} is not a number"))
        };
        match a.as_str() {
            "--squeeze" => squeeze = value("--squeeze")?,
            "--step" => step = value("--step")?,
            "--map" => map = Some(value("--map")?),
            _ => task = Some(PathBuf::from(a)),
        }
    }
    if !step.is_finite() || step <= 0.0 {
        return Err("--step must be positive".into());
    }
    let path = task.ok_or("usage: grasps TASK [--squeeze MM] [--step DEG] [--map THETA]")?;
    let task = Task::load(&path).map_err(|e| e.to_string())?;
    let grid = |from: f64, to: f64| {
        (0..)
            .map(move |k| from + k as f64 * step)
            .take_while(move |x| *x < to)
    };
    if let Some(th) = map {
        println!(
            "θ = {th}°: φ₁ from 0° across, φ₂ from {}° down, {step}° apart",
            360.0 - step
        );
        for p2 in grid(0.0, 360.0).collect::<Vec<_>>().into_iter().rev() {
            let row: String = grid(0.0, 360.0)
                .map(|p1| match classify(&task, th, p1, p2) {
                    Some(Class::Equilibrium {
                        unambiguous: true, ..
                    }) => '#',
                    Some(Class::Equilibrium { .. }) => 'o',
                    _ => '.',
                })
                .collect();
            println!("{p2:5.0} {row}");
        }
        return Ok(());
    }
    let vertices: Vec<[f64; 2]> = task
        .part
        .vertices()
        .iter()
        .map(|v| [v[0].to_f64().unwrap_or(0.0), v[1].to_f64().unwrap_or(0.0)])
        .collect();
    // (unambiguous, label) → (configurations, held).
    let mut counts = BTreeMap::<(bool, char), (usize, usize)>::new();
    for th in grid(-180.0, 180.0) {
        for p1 in grid(0.0, 360.0) {
            for p2 in grid(0.0, 360.0) {
                if let Some(Class::Equilibrium { label, unambiguous }) = classify(&task, th, p1, p2)
                {
                    let e = counts.entry((unambiguous, label)).or_default();
                    e.0 += 1;
                    e.1 += usize::from(holds(&task, &vertices, th, p1, p2, squeeze));
                }
            }
        }
    }
    println!(
        "{}: grid {step}°, palm 2 pressed {squeeze} mm into the part",
        task.name
    );
    println!("| at rest the part | label | grasps | held 2 s |\n|---|---|---|---|");
    for unambiguous in [true, false] {
        let name = if unambiguous {
            "can only stay"
        } else {
            "could also move"
        };
        let (mut n, mut h) = (0, 0);
        for ((u, label), (k, held)) in &counts {
            if *u == unambiguous {
                println!("| {name} | {label} | {k} | {held} |");
                (n, h) = (n + k, h + held);
            }
        }
        println!(
            "| {name} | all | {n} | {h} ({:.0}%) |",
            100.0 * h as f64 / n.max(1) as f64
        );
    }
    Ok(())
}
