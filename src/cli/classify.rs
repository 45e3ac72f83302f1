//! `twopalm classify`: the mechanics of one configuration.

use std::fmt::Write;
use std::path::PathBuf;

use twopalm::algebra::{Angle, ApproxAngle, ExactKernel, F64Kernel, KernelChoice};
use twopalm::mechanics::{
    load_scene, Classification, ContactKind, InitialMotion, LoadedScene, PointMode, Scene,
};
use twopalm::task::{parse_json, read_file, Task, TaskError};

use super::common::{emit, KernelArg};
use super::parse;

/// The flags of `twopalm classify`.
#[derive(Debug, clap::Args)]
pub(crate) struct ClassifyArgs {
    /// A task file or a scene file.
    file: PathBuf,
    /// Part orientation θ, degrees (task files only).
    #[arg(long, allow_hyphen_values = true, value_parser = parse::degrees)]
    theta: Option<f64>,
    /// Palm 1's contact-normal angle φ₁, degrees; 90 is horizontal under the part.
    #[arg(long, allow_hyphen_values = true, value_parser = parse::degrees)]
    phi1: Option<f64>,
    /// Palm 2's contact-normal angle φ₂, degrees.
    #[arg(long, allow_hyphen_values = true, value_parser = parse::degrees)]
    phi2: Option<f64>,
    /// Which kernel decides the statics.
    #[arg(long, value_enum, default_value = "exact")]
    kernel: KernelArg,
    /// Print the classification as JSON.
    #[arg(long)]
    json: bool,
}

/// The error for a task file without the angle `--FLAG`.
fn missing(flag: &str) -> TaskError {
    TaskError::Json {
        field: format!("--{flag}"),
        message: "a task file needs --theta, --phi1 and --phi2 (degrees)".into(),
    }
}

/// The scene to classify: a scene file as it is, or a task file at the flags' angles.
fn load(a: &ClassifyArgs) -> Result<LoadedScene, TaskError> {
    let path = &a.file;
    let text = read_file(path)?;
    let value: serde_json::Value = parse_json(&text)?;
    if value.get("surfaces").is_some() {
        if a.theta.is_some() || a.phi1.is_some() || a.phi2.is_some() {
            return Err(TaskError::Json {
                field: "--theta/--phi1/--phi2".into(),
                message: "a scene file gives its own angles; drop the flags".into(),
            });
        }
        return load_scene(path);
    }
    let task = Task::load(path)?;
    let theta = Angle::from_degrees(a.theta.ok_or_else(|| missing("theta"))?);
    let phi1 = Angle::from_degrees(a.phi1.ok_or_else(|| missing("phi1"))?);
    let phi2 = Angle::from_degrees(a.phi2.ok_or_else(|| missing("phi2"))?);
    let scene = Scene::two_palms(
        &task,
        theta.angle.clone(),
        phi1.angle.clone(),
        phi2.angle.clone(),
    )
    .map_err(|e| TaskError::Json {
        field: "angles".into(),
        message: e.to_string(),
    })?;
    Ok(LoadedScene {
        name: task.name.clone(),
        description: task.description.clone(),
        scene,
        initial: vec![InitialMotion::AtRest; 2],
        angles: vec![
            ("theta".into(), theta),
            ("phi of palm 1".into(), phi1),
            ("phi of palm 2".into(), phi2),
        ],
    })
}

impl ClassifyArgs {
    /// Classifies the configuration and prints the report.
    pub(crate) fn run(&self) -> Result<(), TaskError> {
        let loaded = load(self)?;
        let c = match KernelChoice::from(self.kernel) {
            KernelChoice::Exact => loaded.scene.classify::<ExactKernel>(&loaded.initial),
            KernelChoice::F64 => loaded.scene.classify::<F64Kernel>(&loaded.initial),
        };
        if self.json {
            emit(
                &(serde_json::to_string_pretty(&report_json(&loaded, &c)).unwrap_or_default()
                    + "\n"),
            );
        } else {
            emit(&report_text(&loaded, &c));
        }
        Ok(())
    }
}

/// An angle as requested and as made exact, in the JSON report.
fn angle_json(a: &ApproxAngle) -> serde_json::Value {
    serde_json::json!({
        "requested_deg": a.requested_deg,
        "tan_half": a.tan_half_text(),
        "exact_deg": a.exact_deg(),
        "error_deg": a.error_deg,
    })
}

/// The JSON report: the scene, its angles as made exact, and the classification.
fn report_json(l: &LoadedScene, c: &Classification) -> serde_json::Value {
    let angles: serde_json::Map<String, serde_json::Value> = l
        .angles
        .iter()
        .map(|(k, a)| (k.clone(), angle_json(a)))
        .collect();
    serde_json::json!({
        "name": l.name,
        "angles": angles,
        "surfaces": l.scene.surfaces().iter().map(|s| serde_json::json!({
            "support": s.support,
            "mu": s.mu.to_string(),
        })).collect::<Vec<_>>(),
        "initial_motion": l.initial,
        "classification": c,
    })
}

/// Where vertex `j` of the part lies, in the text report.
fn vertex_text(l: &LoadedScene, j: usize) -> String {
    let p = l.scene.world_offset_f64(j);
    format!(
        "vertex {j} at ({:.3}, {:.3}) mm from the centre of mass",
        p[0], p[1]
    )
}

/// The text report.
fn report_text(l: &LoadedScene, c: &Classification) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{} ({} kernel)", l.name, c.kernel);
    for (name, a) in &l.angles {
        let _ = writeln!(
            s,
            "  {name} = {}° (exact: tan-half {}, {:.12}°, {:+.1e}° from the request)",
            a.requested_deg,
            a.tan_half_text(),
            a.exact_deg(),
            a.error_deg
        );
    }
    let surfaces = l.scene.surfaces();
    let _ = writeln!(s, "contacts:");
    for (i, k) in c.contacts.iter().enumerate() {
        let who = surfaces[i].support.name();
        let what = match k {
            ContactKind::Vertex(j) => vertex_text(l, *j),
            ContactKind::Edge(e) => format!(
                "edge {e} (line contact, vertices {e} and {})",
                (e + 1) % l.scene.part().len()
            ),
        };
        let _ = writeln!(s, "  {who} (μ = {}): {what}", surfaces[i].mu);
    }
    let _ = writeln!(s, "label: {} — {}", c.letter, c.meaning);
    if !c.on_boundaries.is_empty() {
        let _ = writeln!(s, "on the boundary (exactly):");
        for b in &c.on_boundaries {
            let _ = writeln!(s, "  {b:?}");
        }
    }
    let _ = writeln!(
        s,
        "friction-cone edge lines on the centre-of-mass vertical:"
    );
    for x in &c.crossings {
        let at = x
            .y_mm
            .map_or("never (vertical)".to_string(), |y| format!("y = {y:.3} mm"));
        let _ = writeln!(
            s,
            "  {}, vertex {}, {}: {at}",
            surfaces[x.surface].support.name(),
            x.vertex,
            x.edge.symbol()
        );
    }
    if !c.key_points.is_empty() {
        let _ = writeln!(
            s,
            "sliding key points (the slipping contact's opposing edge on the vertical):"
        );
        for k in &c.key_points {
            let other = surfaces[1 - k.surface].support.name();
            let at = k
                .y_mm
                .map_or("none".to_string(), |y| format!("y = {y:.3} mm"));
            let inside = match k.inside_other_cone {
                Some(true) => format!("inside {other}'s two-sided cone"),
                Some(false) => format!("outside {other}'s two-sided cone"),
                None => "—".to_string(),
            };
            let _ = writeln!(
                s,
                "  slip {} on {}: key point {at}, {inside}; slip {}",
                k.dir.symbol(),
                surfaces[k.surface].support.name(),
                if k.possible { "possible" } else { "impossible" }
            );
        }
    }
    if let Some(code) = c.motion {
        let _ = writeln!(
            s,
            "motion: {} — the part {} (exact; accelerations in g, α in g/mm):",
            code.letter(),
            code.meaning()
        );
        for m in &c.motions {
            let modes: Vec<String> = m
                .modes
                .iter()
                .map(|cm| {
                    let (i, j) = (&cm.surface, cm.vertex);
                    let what = match cm.mode {
                        PointMode::Separates => "separates".to_string(),
                        PointMode::Sticks => "sticks".to_string(),
                        PointMode::Slips(d) => format!("slips {}", d.symbol()),
                    };
                    format!("{} vertex {j} {what}", surfaces[*i].support.name())
                })
                .collect();
            let f = |x: &num_rational::BigRational| {
                num_traits::ToPrimitive::to_f64(x).unwrap_or(f64::NAN)
            };
            let _ = writeln!(
                s,
                "  {}: a = ({:.4}, {:.4}), α = {:.3e}",
                modes.join(", "),
                f(&m.accel[0]),
                f(&m.accel[1]),
                f(&m.alpha)
            );
        }
    }
    s
}
