//! Helpers shared by the integration tests. Each test binary uses a different subset.
#![allow(dead_code)]

use std::process::Command;

/// Runs the `twopalm` binary from the crate root and returns stdout, asserting success.
pub(crate) fn twopalm(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_twopalm"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "twopalm {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// Runs the `twopalm` binary from the crate root, expecting it to fail with exit `code`
/// (1 for bad input, 2 for bad usage, 3 for "no") and a clear message, never a panic. Returns
/// stderr, which has a line starting `error: ` (after any progress lines).
pub(crate) fn twopalm_fails(args: &[&str], code: i32) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_twopalm"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(code), "twopalm {args:?}: {err}");
    assert!(
        !err.contains("panicked"),
        "twopalm {args:?} panicked: {err}"
    );
    assert!(error_line(&err).is_some(), "twopalm {args:?}: {err}");
    err
}

/// The first line of stderr that starts `error: `.
pub(crate) fn error_line(stderr: &str) -> Option<&str> {
    stderr.lines().find(|l| l.starts_with("error: "))
}

/// A JSON value with every non-integer number replaced by a string with 9 significant digits,
/// so snapshots of f64 values (from libm) stay stable while exact values stay exact.
fn round_floats(v: serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    match v {
        Value::Number(n) if !(n.is_i64() || n.is_u64()) => {
            let x = n.as_f64().unwrap();
            Value::String(format!("{x:.9e}"))
        }
        Value::Array(a) => Value::Array(a.into_iter().map(round_floats).collect()),
        Value::Object(o) => {
            Value::Object(o.into_iter().map(|(k, v)| (k, round_floats(v))).collect())
        }
        other => other,
    }
}

/// Parses JSON output and pretty-prints it with floats rounded, for a snapshot.
pub(crate) fn snapshot_json(text: &str) -> String {
    let v: serde_json::Value = serde_json::from_str(text).unwrap();
    serde_json::to_string_pretty(&round_floats(v)).unwrap()
}

/// A small deterministic generator (xorshift), so that failures reproduce.
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    /// The next 64 random bits.
    pub(crate) fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    /// A rational `p/q` in `[−range, range]` with `1 ≤ q ≤ max_den`.
    pub(crate) fn rational(&mut self, range: i64, max_den: u64) -> num_rational::BigRational {
        let d = (self.next() % max_den + 1) as i64;
        let n = (self.next() % (2 * range as u64 * d as u64 + 1)) as i64 - range * d;
        num_rational::BigRational::new(n.into(), d.into())
    }

    /// A float uniform in `[lo, hi)`, on a grid of 10⁻⁶ of the range.
    pub(crate) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() % 1_000_000) as f64 / 1_000_000.0
    }
}

/// A scratch folder for one test, `twopalm-BINARY-NAME-PID` in the temporary folder.
pub(crate) fn scratch(binary: &str, name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("twopalm-{binary}-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes a plan file (JSON text) into `dir` and returns its path.
pub(crate) fn plan_file(dir: &std::path::Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

/// A hand-made plan file for a 40 × 10 mm block resting on palm 1 on its goal edge (edge 0),
/// palm 2 away. Palm 1 turns about its centre from horizontal by `tilt_deg` (clockwise) over
/// `tilt_deg / 10` seconds, and the plan expects the block to turn with it, stuck. With
/// `tilt_deg = 0` it holds still for a second.
pub(crate) fn block_plan(tilt_deg: f64) -> serde_json::Value {
    let duration = (tilt_deg / 10.0).max(1.0);
    let samples = 20;
    let trajectory: Vec<serde_json::Value> = (0..=samples)
        .map(|k| {
            let s = k as f64 / samples as f64;
            let a = (tilt_deg * s).to_radians();
            serde_json::json!({
                "t_s": duration * s,
                "palm1": { "x_mm": 0.0, "y_mm": 0.0, "phi_deg": 90.0 - tilt_deg * s },
                "palm2": null,
                "part": { "x_mm": 5.0 * a.sin(), "y_mm": 5.0 * a.cos(), "theta_deg": -tilt_deg * s },
            })
        })
        .collect();
    serde_json::json!({
        "format": "twopalm-plan/1",
        "task": {
            "name": "block",
            "vertices_mm": [["0", "0"], ["40", "0"], ["40", "10"], ["0", "10"]],
            "center_of_mass_mm": ["20", "5"],
            "friction": ["1/2", "1/2"],
            "palm_length_mm": ["100", "100"],
            "start_edge": 0,
            "goal_edge": 0
        },
        "catch_gap_mm": 5.0,
        "steps": [{
            "kind": "TILT BACK",
            "palm": 1,
            "description": "palm 1 turns, carrying the block",
            "needs_simulation": false,
            "start": null, "end": null, "ccw": null, "slide_mm": null, "drag": null,
            "pivot": null, "certificate": null,
            "trajectory_end": samples
        }],
        "frames": [],
        "trajectory": trajectory
    })
}

/// `count + 1` exact points along a motion's arc, its start first and its end left out, by
/// repeated subdivision (at least `count` of them strictly inside).
pub(crate) fn points_along(
    m: &twopalm::plan::Motion,
    count: usize,
) -> Vec<twopalm::algebra::Angle> {
    let mut pts = vec![m.from().clone(), m.to.clone()];
    while pts.len() < count + 1 {
        let mut next = vec![pts[0].clone()];
        for w in pts.windows(2) {
            next.push(if m.ccw {
                w[0].rational_between(&w[1])
            } else {
                w[1].rational_between(&w[0])
            });
            next.push(w[1].clone());
        }
        pts = next;
    }
    pts.truncate(pts.len() - 1);
    pts
}
