//! The device models: two planar three-joint Zebra ZERO arms (`fixtures/zebra.json`), and the
//! paper's four-degree-of-freedom device (`fixtures/four_dof.json`). Both are JSON files a user
//! can replace; unknown fields are errors, and every invalid figure gets an error naming its
//! field, as task files do.

use serde::{Deserialize, Serialize};

use crate::task::{parse_json, read_file, TaskError};

/// The default two-arm cell: approximate Zebra ZERO figures.
const ZEBRA: &str = include_str!("../../fixtures/zebra.json");
/// The default four-degree-of-freedom device.
const FOUR_DOF: &str = include_str!("../../fixtures/four_dof.json");

/// The largest magnitude a model figure may have (mm, rad, and their rates).
const MAX_FIGURE: f64 = 1e6;
/// The smallest velocity and acceleration limit a joint may have (per s, per s²).
const MIN_RATE: f64 = 1e-3;

/// One joint: its name, as in the exported trajectory and the URDF, and its limits. A revolute
/// joint's figures are in rad, rad/s and rad/s²; a prismatic joint's in mm, mm/s and mm/s².
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Joint {
    /// The joint's name.
    pub name: String,
    /// The lowest position.
    pub lower: f64,
    /// The highest position.
    pub upper: f64,
    /// The largest speed either way.
    pub velocity: f64,
    /// The largest acceleration either way.
    pub acceleration: f64,
}

impl Joint {
    /// How far `q` lies inside the limits, as a fraction of the range: 0.5 in the middle, 0 on
    /// a limit, negative outside.
    pub fn margin(&self, q: f64) -> f64 {
        (q - self.lower).min(self.upper - q) / (self.upper - self.lower)
    }

    fn validate(&self, field: &str) -> Result<(), TaskError> {
        let bad = |f: &str, reason: String| {
            Err(TaskError::Invalid {
                field: format!("{field}.{f}"),
                reason,
            })
        };
        check_name(&format!("{field}.name"), &self.name)?;
        for (f, x) in [
            ("lower", self.lower),
            ("upper", self.upper),
            ("velocity", self.velocity),
            ("acceleration", self.acceleration),
        ] {
            if !x.is_finite() || x.abs() > MAX_FIGURE {
                return bad(f, format!("{x} is not a finite figure below 10⁶"));
            }
        }
        if self.lower >= self.upper {
            return bad(
                "upper",
                format!("{} is not above lower = {}", self.upper, self.lower),
            );
        }
        // Slower than this, a plan would take longer than a trajectory message can say.
        for (f, x) in [
            ("velocity", self.velocity),
            ("acceleration", self.acceleration),
        ] {
            if x < MIN_RATE {
                return bad(f, format!("{x} is below {MIN_RATE}"));
            }
        }
        Ok(())
    }
}

/// Which way an arm's frame faces: its x axis points from the shoulder towards the other arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Facing {
    /// Along the cell's +x (the left arm).
    Right,
    /// Along the cell's −x (the right arm): the arm's frame is the cell's mirrored.
    Left,
}

impl Facing {
    /// +1 for [`Facing::Right`], −1 for [`Facing::Left`].
    pub fn sign(self) -> f64 {
        match self {
            Facing::Right => 1.0,
            Facing::Left => -1.0,
        }
    }
}

/// One planar three-joint arm (shoulder, elbow, wrist pitch) carrying a palm.
///
/// In the arm's own frame (origin at the shoulder, x towards the other arm, y up), the shoulder
/// angle is the upper arm's angle from x, the elbow angle the forearm's from the upper arm, and
/// the wrist angle the hand's from the forearm, all counter-clockwise. The palm's surface centre
/// sits at `palm_offset_mm` in the hand's frame and its contact normal at `palm_normal_deg` from
/// the hand's x axis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Arm {
    /// The palm this arm carries: 1 or 2.
    pub palm: usize,
    /// A name for reports and the URDF's links.
    pub name: String,
    /// The shoulder's position in the cell, mm.
    pub base_mm: [f64; 2],
    /// Which way the arm's frame faces.
    pub faces: Facing,
    /// Shoulder to elbow, mm.
    pub upper_arm_mm: f64,
    /// Elbow to wrist, mm.
    pub forearm_mm: f64,
    /// The palm's surface centre in the hand's frame, mm.
    pub palm_offset_mm: [f64; 2],
    /// The palm's contact normal in the hand's frame, degrees from the hand's x axis.
    pub palm_normal_deg: f64,
    /// The shoulder joint.
    pub shoulder: Joint,
    /// The elbow joint.
    pub elbow: Joint,
    /// The wrist-pitch joint.
    pub wrist: Joint,
}

impl Arm {
    /// The three joints, shoulder first.
    pub fn joints(&self) -> [&Joint; 3] {
        [&self.shoulder, &self.elbow, &self.wrist]
    }

    fn validate(&self, field: &str) -> Result<(), TaskError> {
        let bad = |f: &str, reason: String| {
            Err(TaskError::Invalid {
                field: format!("{field}.{f}"),
                reason,
            })
        };
        for (f, x) in [
            ("base_mm[0]", self.base_mm[0]),
            ("base_mm[1]", self.base_mm[1]),
            ("palm_offset_mm[0]", self.palm_offset_mm[0]),
            ("palm_offset_mm[1]", self.palm_offset_mm[1]),
            ("palm_normal_deg", self.palm_normal_deg),
        ] {
            if !x.is_finite() || x.abs() > MAX_FIGURE {
                return bad(f, format!("{x} is not a finite figure below 10⁶"));
            }
        }
        for (f, x) in [
            ("upper_arm_mm", self.upper_arm_mm),
            ("forearm_mm", self.forearm_mm),
        ] {
            if !x.is_finite() || x <= 0.0 || x > MAX_FIGURE {
                return bad(f, format!("{x} is not a positive length below 10⁶ mm"));
            }
        }
        check_name(&format!("{field}.name"), &self.name)?;
        for (f, j) in [
            ("shoulder", &self.shoulder),
            ("elbow", &self.elbow),
            ("wrist", &self.wrist),
        ] {
            j.validate(&format!("{field}.{f}"))?;
        }
        Ok(())
    }
}

/// The two-arm cell: one arm per palm.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ZebraCell {
    /// Its name.
    pub name: String,
    /// What the figures are and where they come from.
    pub description: Vec<String>,
    /// The arm carrying palm 1, then the arm carrying palm 2.
    pub arms: [Arm; 2],
}

impl ZebraCell {
    /// The default cell: approximate Zebra ZERO figures (`fixtures/zebra.json`).
    pub fn default_cell() -> ZebraCell {
        ZebraCell::from_json(ZEBRA).expect("the built-in Zebra model is valid")
    }

    /// Reads and validates a cell model.
    pub fn from_json(text: &str) -> Result<ZebraCell, TaskError> {
        let cell: ZebraCell = parse_json(text)?;
        for (i, arm) in cell.arms.iter().enumerate() {
            arm.validate(&format!("arms[{i}]"))?;
            if arm.palm != i + 1 {
                return Err(TaskError::Invalid {
                    field: format!("arms[{i}].palm"),
                    reason: format!("is {}; arm {i} must carry palm {}", arm.palm, i + 1),
                });
            }
        }
        if cell.arms[0].name == cell.arms[1].name {
            return Err(TaskError::Invalid {
                field: "arms[1].name".into(),
                reason: "repeats arms[0].name; the URDF needs distinct links".into(),
            });
        }
        unique_names(
            cell.arms
                .iter()
                .enumerate()
                .flat_map(|(i, a)| {
                    [
                        ("shoulder", &a.shoulder),
                        ("elbow", &a.elbow),
                        ("wrist", &a.wrist),
                    ]
                    .map(|(f, j)| (format!("arms[{i}].{f}.name"), j))
                })
                .collect(),
        )?;
        Ok(cell)
    }

    /// [`ZebraCell::from_json`] from a file.
    pub fn load(path: &std::path::Path) -> Result<ZebraCell, TaskError> {
        ZebraCell::from_json(&read_file(path)?)
    }
}

/// The paper's four-degree-of-freedom device (section 1.2): palm 1 rotates about a fixed point,
/// palm 2 translates and rotates.
///
/// Palm 1 turns about its surface centre, the point a plan's TILT turns it about, which sits at
/// `pivot_mm` in the cell; its joint's angle is palm 1's normal angle φ₁. Palm 2's stage joints
/// are the cell coordinates of its surface centre, and its rotary joint's angle is φ₂.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FourDof {
    /// Its name.
    pub name: String,
    /// What the figures are.
    pub description: Vec<String>,
    /// Where palm 1's surface centre is fixed in the cell, mm.
    pub pivot_mm: [f64; 2],
    /// Palm 1's rotary joint (rad).
    pub palm1: Joint,
    /// Palm 2's stage along x (mm).
    pub palm2_x: Joint,
    /// Palm 2's stage along y (mm).
    pub palm2_y: Joint,
    /// Palm 2's rotary joint (rad).
    pub palm2_phi: Joint,
}

impl FourDof {
    /// The default device (`fixtures/four_dof.json`).
    pub fn default_device() -> FourDof {
        FourDof::from_json(FOUR_DOF).expect("the built-in four-DOF model is valid")
    }

    /// The four joints: palm 1's, then palm 2's x, y and angle.
    pub fn joints(&self) -> [&Joint; 4] {
        [&self.palm1, &self.palm2_x, &self.palm2_y, &self.palm2_phi]
    }

    /// Reads and validates a device model.
    pub fn from_json(text: &str) -> Result<FourDof, TaskError> {
        let d: FourDof = parse_json(text)?;
        for (k, x) in d.pivot_mm.iter().enumerate() {
            if !x.is_finite() || x.abs() > MAX_FIGURE {
                return Err(TaskError::Invalid {
                    field: format!("pivot_mm[{k}]"),
                    reason: format!("{x} is not a finite figure below 10⁶"),
                });
            }
        }
        let fields = ["palm1", "palm2_x", "palm2_y", "palm2_phi"];
        for (f, j) in fields.iter().zip(d.joints()) {
            j.validate(f)?;
        }
        unique_names(
            fields
                .iter()
                .zip(d.joints())
                .map(|(f, j)| (format!("{f}.name"), j))
                .collect(),
        )?;
        Ok(d)
    }

    /// [`FourDof::from_json`] from a file.
    pub fn load(path: &std::path::Path) -> Result<FourDof, TaskError> {
        FourDof::from_json(&read_file(path)?)
    }
}

/// Names go into the URDF and the CSV header unescaped, so they are plain identifiers.
fn check_name(field: &str, name: &str) -> Result<(), TaskError> {
    if !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Ok(());
    }
    Err(TaskError::Invalid {
        field: field.to_string(),
        reason: format!("{name:?} must be non-empty ASCII letters, digits and underscores"),
    })
}

fn unique_names(joints: Vec<(String, &Joint)>) -> Result<(), TaskError> {
    for (k, (field, j)) in joints.iter().enumerate() {
        if joints[..k].iter().any(|(_, other)| other.name == j.name) {
            return Err(TaskError::Invalid {
                field: field.clone(),
                reason: format!("{:?} names another joint too", j.name),
            });
        }
    }
    Ok(())
}

/// A device a plan can be compiled to.
#[derive(Clone, Debug, PartialEq)]
pub enum Device {
    /// Two planar three-joint arms.
    Zebra(Box<ZebraCell>),
    /// The four-degree-of-freedom device.
    FourDof(Box<FourDof>),
}

impl Device {
    /// Every joint, in the order of the exported trajectory.
    pub fn joints(&self) -> Vec<&Joint> {
        match self {
            Device::Zebra(cell) => cell.arms.iter().flat_map(Arm::joints).collect(),
            Device::FourDof(d) => d.joints().to_vec(),
        }
    }

    /// Whether joint `k` (in [`Device::joints`] order) is prismatic.
    pub fn is_prismatic(&self, k: usize) -> bool {
        matches!(self, Device::FourDof(_)) && (k == 1 || k == 2)
    }

    /// The device's name.
    pub fn name(&self) -> &str {
        match self {
            Device::Zebra(cell) => &cell.name,
            Device::FourDof(d) => &d.name,
        }
    }
}
