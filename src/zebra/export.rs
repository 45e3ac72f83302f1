//! Exports: joint trajectories shaped like ROS 2 `trajectory_msgs/msg/JointTrajectory` (JSON
//! and YAML), CSV, and a URDF of the device so the motion replays in standard tools (RViz,
//! `robot_state_publisher`, any URDF loader).
//!
//! Palm 2's controller goes with the joints: per step, in a JSON list of segments beside the
//! ROS trajectory ([`Compiled::palm2_segments`]), and per point in the CSV. A force-controlled
//! palm 2 is a Cartesian compliance at its wrist along the palm's normal n alone, stiffness
//! k·n·nᵀ, rigid in the other directions and in angle, pressing with force f·n on the part.
//!
//! ROS units: radians and metres, so prismatic joints (mm inside twopalm) are exported in
//! metres. The URDF puts the vertical plane of the plan in its x–z plane (z up, as ROS has
//! it); the plan's y becomes z, and every joint turns about −y, so a positive angle is
//! counter-clockwise as seen from the front (from −y).

use serde::{Deserialize, Serialize};

use crate::plan::{ControllerJson, Palm2Control};

use super::compile::Compiled;
use super::model::{Arm, Device, Facing, FourDof, ZebraCell};

/// `builtin_interfaces/msg/Duration` and `Time`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RosTime {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds, below 10⁹.
    pub nanosec: u32,
}

impl RosTime {
    /// The time nearest `s` seconds (non-negative; saturating at `i32::MAX` seconds, some 68
    /// years).
    pub fn from_secs(s: f64) -> RosTime {
        let ns = (s * 1e9).round() as u64;
        RosTime {
            sec: i32::try_from(ns / 1_000_000_000).unwrap_or(i32::MAX),
            nanosec: (ns % 1_000_000_000) as u32,
        }
    }

    /// In seconds.
    pub fn secs(&self) -> f64 {
        f64::from(self.sec) + f64::from(self.nanosec) * 1e-9
    }
}

/// `std_msgs/msg/Header`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Header {
    /// Zero: start the trajectory on receipt.
    pub stamp: RosTime,
    /// The URDF's root link.
    pub frame_id: String,
}

/// `trajectory_msgs/msg/JointTrajectoryPoint`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointTrajectoryPoint {
    /// rad or m, in `joint_names` order.
    pub positions: Vec<f64>,
    /// rad/s or m/s.
    pub velocities: Vec<f64>,
    /// Empty: a controller interpolates positions and velocities with cubic splines, which is
    /// what the limits were checked on.
    pub accelerations: Vec<f64>,
    /// Empty.
    pub effort: Vec<f64>,
    /// When the point is reached.
    pub time_from_start: RosTime,
}

/// `trajectory_msgs/msg/JointTrajectory`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointTrajectory {
    /// The frame.
    pub header: Header,
    /// The joints, as named in the URDF.
    pub joint_names: Vec<String>,
    /// One point per plan sample.
    pub points: Vec<JointTrajectoryPoint>,
}

/// The root link of the URDF and the trajectory's frame.
pub const ROOT_LINK: &str = "world";

impl Compiled {
    /// ROS units: metres for prismatic joints.
    fn si(&self, j: usize, x: f64) -> f64 {
        if self.prismatic[j] {
            x / 1000.0
        } else {
            x
        }
    }

    /// The trajectory in ROS's shape.
    pub fn joint_trajectory(&self) -> JointTrajectory {
        let si =
            |v: &[f64]| -> Vec<f64> { v.iter().enumerate().map(|(j, &x)| self.si(j, x)).collect() };
        JointTrajectory {
            header: Header {
                stamp: RosTime { sec: 0, nanosec: 0 },
                frame_id: ROOT_LINK.into(),
            },
            joint_names: self.joints.iter().map(|j| j.name.clone()).collect(),
            points: (0..self.positions.len())
                .map(|k| JointTrajectoryPoint {
                    positions: si(&self.positions[k]),
                    velocities: si(&self.velocities[k]),
                    accelerations: Vec::new(),
                    effort: Vec::new(),
                    time_from_start: RosTime::from_secs(self.times_s[k]),
                })
                .collect(),
        }
    }

    /// Palm 2's controller, one segment per step, in the trajectory's frame and times.
    pub fn palm2_segments(&self) -> Vec<Palm2Segment> {
        (0..self.kinds.len())
            .filter_map(|step| {
                let points: Vec<usize> = (0..self.step_of.len())
                    .filter(|&k| self.step_of[k] == step)
                    .collect();
                let (first, last) = (*points.first()?, *points.last()?);
                let c = self.controllers.get(step).cloned().flatten();
                let force = c.as_ref().and_then(ControllerJson::palm2_force);
                Some(Palm2Segment {
                    step,
                    kind: self.kinds[step].clone(),
                    from: RosTime::from_secs(self.times_s[first]),
                    to: RosTime::from_secs(self.times_s[last]),
                    frame_id: ROOT_LINK.into(),
                    palm2: c.as_ref().map_or(Palm2Control::Position, |c| c.palm2),
                    stiffness_weights_per_mm: force.map(|f| f.0),
                    force_weights: force.map(|f| f.1),
                    clearance_mm: c.map(|c| c.clearance_mm),
                })
            })
            .collect()
    }

    /// CSV: `time_s`, `step`, `kind`, each joint's position, then each joint's velocity (ROS
    /// units), then palm 2's controller: `palm2_control` (`position` or `force`), its
    /// stiffness along its normal and commanded force (part weights per mm, part weights;
    /// empty under position control), and the normal they act along (world x and y).
    pub fn to_csv(&self) -> String {
        let names: Vec<&str> = self.joints.iter().map(|j| j.name.as_str()).collect();
        let mut out = format!(
            "time_s,step,kind,{},{},{PALM2_COLUMNS}\n",
            names.join(","),
            names
                .iter()
                .map(|n| format!("{n}_velocity"))
                .collect::<Vec<_>>()
                .join(",")
        );
        for k in 0..self.positions.len() {
            let step = self.step_of[k];
            let cols: Vec<String> = self.positions[k]
                .iter()
                .chain(&self.velocities[k])
                .enumerate()
                .map(|(c, &x)| format!("{:.9}", self.si(c % self.joints.len(), x)))
                .collect();
            out.push_str(&format!(
                "{:.9},{step},{},{},{}\n",
                self.times_s[k],
                self.kinds.get(step).map_or("", String::as_str),
                cols.join(","),
                self.palm2_columns(k)
            ));
        }
        out
    }

    /// Palm 2's controller at point `k`, as [`PALM2_COLUMNS`] names the columns.
    fn palm2_columns(&self, k: usize) -> String {
        let c = self.controllers.get(self.step_of[k]).cloned().flatten();
        let normal = self
            .palm2_phi_deg
            .get(k)
            .copied()
            .flatten()
            .map_or(",".to_string(), |phi| {
                let (s, c) = phi.to_radians().sin_cos();
                format!("{c:.9},{s:.9}")
            });
        match c.as_ref().and_then(ControllerJson::palm2_force) {
            Some((stiffness, force)) => format!("force,{stiffness},{force},{normal}"),
            None => format!("position,,,{normal}"),
        }
    }

    /// The segments as pretty JSON with a final newline.
    pub fn palm2_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(&self.palm2_segments())
            .expect("segments always serialise");
        s.push('\n');
        s
    }
}

/// The CSV's columns for palm 2's controller.
const PALM2_COLUMNS: &str =
    "palm2_control,palm2_stiffness_weights_per_mm,palm2_force_weights,palm2_normal_x,palm2_normal_y";

/// One step's controller for palm 2's wrist: from when to when it holds, and, under force
/// control, the Cartesian compliance along the palm's normal (its stiffness) and the force
/// it presses with.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Palm2Segment {
    /// The plan's step.
    pub step: usize,
    /// Its kind.
    pub kind: String,
    /// When the step's first point is reached, as the trajectory's `time_from_start`.
    pub from: RosTime,
    /// When its last point is.
    pub to: RosTime,
    /// The frame palm 2's normal is given in: the URDF's root link.
    pub frame_id: String,
    /// `position` or `force`.
    pub palm2: Palm2Control,
    /// Under force control: the stiffness along palm 2's normal, part weights per mm.
    pub stiffness_weights_per_mm: Option<f64>,
    /// Under force control: the commanded force along palm 2's normal, part weights.
    pub force_weights: Option<f64>,
    /// The step's clearance, mm (`None` in files written before plans recorded one).
    pub clearance_mm: Option<f64>,
}

impl JointTrajectory {
    /// Pretty JSON with a final newline.
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("a trajectory always serialises");
        s.push('\n');
        s
    }

    /// YAML, as `ros2 topic echo` prints a message.
    pub fn to_yaml(&self) -> String {
        serde_norway::to_string(self).expect("a trajectory always serialises")
    }
}

/// A link with a box visual and collision: `size` in m along x, y, z, centred at `at` (m).
fn link(name: &str, size: [f64; 3], at: [f64; 3], rgba: &str) -> String {
    let geometry = format!(
        "<geometry><box size=\"{} {} {}\"/></geometry>",
        size[0], size[1], size[2]
    );
    let origin = format!(
        "<origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/>",
        at[0], at[1], at[2]
    );
    format!(
        "  <link name=\"{name}\">\n    <visual>{origin}{geometry}<material name=\"{name}_colour\"><color rgba=\"{rgba}\"/></material></visual>\n    <collision>{origin}{geometry}</collision>\n  </link>\n"
    )
}

/// A bar of `length_mm` along x, from the link's origin.
fn bar(name: &str, length_mm: f64) -> String {
    let l = length_mm / 1000.0;
    link(name, [l, 0.03, 0.03], [l / 2.0, 0.0, 0.0], "0.6 0.6 0.65 1")
}

/// A palm: a thin plate whose contact surface is the link's y–z plane at its origin, its x
/// axis the contact normal, its usable length along z.
fn palm(name: &str, length_mm: f64) -> String {
    link(
        name,
        [0.004, 0.05, length_mm / 1000.0],
        [-0.002, 0.0, 0.0],
        "0.85 0.55 0.2 1",
    )
}

/// A URDF joint's moving part: its limits, whether it is prismatic, and its axis.
type JointMotion<'a> = Option<(&'a super::model::Joint, bool, &'a str)>;

/// A URDF joint from `parent` to `child` at `origin` (xyz in m, rpy in rad).
fn joint(
    name: &str,
    kind: &str,
    parent: &str,
    child: &str,
    origin: ([f64; 3], [f64; 3]),
    motion: JointMotion<'_>,
) -> String {
    let (xyz, rpy) = origin;
    let mut s = format!(
        "  <joint name=\"{name}\" type=\"{kind}\">\n    <parent link=\"{parent}\"/>\n    <child link=\"{child}\"/>\n    <origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/>\n",
        xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2]
    );
    if let Some((j, prismatic, axis)) = motion {
        let k = if prismatic { 1e-3 } else { 1.0 };
        s.push_str(&format!(
            "    <axis xyz=\"{axis}\"/>\n    <limit lower=\"{}\" upper=\"{}\" velocity=\"{}\" effort=\"100\"/>\n",
            j.lower * k,
            j.upper * k,
            j.velocity * k
        ));
    }
    s.push_str("  </joint>\n");
    s
}

/// Counter-clockwise in the plan's plane, seen from the front.
const PLANE_AXIS: &str = "0 -1 0";

fn arm_urdf(arm: &Arm, palm_length_mm: f64) -> String {
    let n = &arm.name;
    let yaw = match arm.faces {
        Facing::Right => 0.0,
        Facing::Left => std::f64::consts::PI,
    };
    let base = format!("{n}_base");
    let mut s = link(
        &base,
        [0.08, 0.08, 0.04],
        [0.0, 0.0, -0.02],
        "0.3 0.3 0.3 1",
    );
    s += &bar(&format!("{n}_upper_arm"), arm.upper_arm_mm);
    s += &bar(&format!("{n}_forearm"), arm.forearm_mm);
    s += &bar(
        &format!("{n}_hand"),
        arm.palm_offset_mm[0].hypot(arm.palm_offset_mm[1]),
    );
    s += &palm(&format!("{n}_palm"), palm_length_mm);
    s += &joint(
        &format!("{n}_base_mount"),
        "fixed",
        ROOT_LINK,
        &base,
        (
            [arm.base_mm[0] / 1000.0, 0.0, arm.base_mm[1] / 1000.0],
            [0.0, 0.0, yaw],
        ),
        None,
    );
    let chain = [
        (&arm.shoulder, base.clone(), format!("{n}_upper_arm"), 0.0),
        (
            &arm.elbow,
            format!("{n}_upper_arm"),
            format!("{n}_forearm"),
            arm.upper_arm_mm,
        ),
        (
            &arm.wrist,
            format!("{n}_forearm"),
            format!("{n}_hand"),
            arm.forearm_mm,
        ),
    ];
    for (j, parent, child, at_mm) in &chain {
        s += &joint(
            &j.name,
            "revolute",
            parent,
            child,
            ([at_mm / 1000.0, 0.0, 0.0], [0.0; 3]),
            Some((j, false, PLANE_AXIS)),
        );
    }
    // The palm frame: at the surface centre, its x the contact normal. A turn by a about −y
    // is pitch −a.
    s += &joint(
        &format!("{n}_palm_mount"),
        "fixed",
        &format!("{n}_hand"),
        &format!("{n}_palm"),
        (
            [
                arm.palm_offset_mm[0] / 1000.0,
                0.0,
                arm.palm_offset_mm[1] / 1000.0,
            ],
            [0.0, -arm.palm_normal_deg.to_radians(), 0.0],
        ),
        None,
    );
    s
}

fn header(name: &str) -> String {
    format!(
        "<?xml version=\"1.0\"?>\n<!-- {name}: generated by twopalm. The plan's plane is x-z (z up); joints turn about -y. -->\n<robot name=\"twopalm_cell\">\n  <link name=\"{ROOT_LINK}\"/>\n"
    )
}

impl ZebraCell {
    /// The URDF of the two-arm cell, palms `palm_length_mm` long. Palm `i`'s link is
    /// `<arm>_palm`: its origin is the palm's surface centre and its x axis the contact normal.
    pub fn urdf(&self, palm_length_mm: [f64; 2]) -> String {
        let mut s = header(&self.name);
        for (arm, l) in self.arms.iter().zip(palm_length_mm) {
            s += &arm_urdf(arm, l);
        }
        s + "</robot>\n"
    }
}

impl FourDof {
    /// The URDF of the device, palms `palm_length_mm` long: links `palm1` and `palm2`, origin
    /// at the surface centre, x along the contact normal.
    pub fn urdf(&self, palm_length_mm: [f64; 2]) -> String {
        let mut s = header(&self.name);
        s += &palm("palm1", palm_length_mm[0]);
        s += &joint(
            &self.palm1.name,
            "revolute",
            ROOT_LINK,
            "palm1",
            (
                [self.pivot_mm[0] / 1000.0, 0.0, self.pivot_mm[1] / 1000.0],
                [0.0; 3],
            ),
            Some((&self.palm1, false, PLANE_AXIS)),
        );
        s += &link(
            "palm2_carriage",
            [0.02, 0.02, 0.02],
            [0.0; 3],
            "0.3 0.3 0.3 1",
        );
        s += &link("palm2_slide", [0.02, 0.02, 0.02], [0.0; 3], "0.3 0.3 0.3 1");
        s += &palm("palm2", palm_length_mm[1]);
        s += &joint(
            &self.palm2_x.name,
            "prismatic",
            ROOT_LINK,
            "palm2_carriage",
            ([0.0; 3], [0.0; 3]),
            Some((&self.palm2_x, true, "1 0 0")),
        );
        s += &joint(
            &self.palm2_y.name,
            "prismatic",
            "palm2_carriage",
            "palm2_slide",
            ([0.0; 3], [0.0; 3]),
            Some((&self.palm2_y, true, "0 0 1")),
        );
        s += &joint(
            &self.palm2_phi.name,
            "revolute",
            "palm2_slide",
            "palm2",
            ([0.0; 3], [0.0; 3]),
            Some((&self.palm2_phi, false, PLANE_AXIS)),
        );
        s + "</robot>\n"
    }
}

impl Device {
    /// The device's URDF (see [`ZebraCell::urdf`], [`FourDof::urdf`]).
    pub fn urdf(&self, palm_length_mm: [f64; 2]) -> String {
        match self {
            Device::Zebra(c) => c.urdf(palm_length_mm),
            Device::FourDof(d) => d.urdf(palm_length_mm),
        }
    }
}
