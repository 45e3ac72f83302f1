//! `twopalm zebra`: compile a plan file to joint motions of two Zebra ZERO arms (or of the
//! four-degree-of-freedom device) and write the trajectory and the cell's URDF.

use std::path::PathBuf;

use num_rational::BigRational;
use twopalm::algebra::to_f64;
use twopalm::task::TaskError;
use twopalm::zebra::{compile, CompileError, Device, FourDof, PalmPath, ZebraCell};

use super::common::{beside, emit, write_output, PlanInput, WriteError};

/// Which device the plan is compiled to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum DeviceChoice {
    /// Two planar three-joint Zebra ZERO arms.
    Zebra,
    /// The paper's four-degree-of-freedom device: palm 1 turns about a fixed point, palm 2
    /// translates and turns.
    #[value(name = "4dof")]
    FourDof,
}

/// The flags of `twopalm zebra`.
#[derive(Debug, clap::Args)]
pub(crate) struct ZebraArgs {
    #[command(flatten)]
    input: PlanInput,
    /// Where to write the joint trajectory (JSON) [default: NAME.joints.json beside the plan].
    /// Palm 2's controller per step (position, or force along its normal with its stiffness
    /// and force) goes beside it, with `.palm2.json` for its extension.
    #[arg(short, long)]
    out: Option<PathBuf>,
    /// Also write the trajectory as YAML here.
    #[arg(long)]
    yaml: Option<PathBuf>,
    /// Also write the trajectory as CSV here: time_s, step, kind, the positions, the
    /// velocities, then palm 2's controller (control, stiffness, force, and its normal).
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Also write the device's URDF here.
    #[arg(long)]
    urdf: Option<PathBuf>,
    /// The device.
    #[arg(long, value_enum, default_value = "zebra")]
    device: DeviceChoice,
    /// A model file for the device, replacing the built-in one (same format as
    /// fixtures/zebra.json or fixtures/four_dof.json).
    #[arg(long)]
    model: Option<PathBuf>,
}

/// Why `zebra` failed.
#[derive(Debug, thiserror::Error)]
pub(crate) enum ZebraCommandError {
    /// The plan file or the model file is bad.
    #[error("{0}")]
    Input(#[from] TaskError),
    /// The device cannot execute the plan.
    #[error("{0}")]
    Compile(#[from] CompileError),
    /// An output could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// A plan the device cannot execute is an answer of "no" (exit 3); any other failure exits 1.
impl super::common::CommandError for ZebraCommandError {
    fn exit_code(&self) -> u8 {
        match self {
            ZebraCommandError::Compile(_) => 3,
            _ => 1,
        }
    }
}

impl ZebraArgs {
    /// Compiles the plan to the device and writes the trajectory and the files asked for.
    pub(crate) fn run(&self) -> Result<(), ZebraCommandError> {
        let plan = self.input.load()?;
        let device = match (self.device, &self.model) {
            (DeviceChoice::Zebra, None) => Device::Zebra(Box::new(ZebraCell::default_cell())),
            (DeviceChoice::Zebra, Some(m)) => Device::Zebra(Box::new(ZebraCell::load(m)?)),
            (DeviceChoice::FourDof, None) => Device::FourDof(Box::new(FourDof::default_device())),
            (DeviceChoice::FourDof, Some(m)) => Device::FourDof(Box::new(FourDof::load(m)?)),
        };
        // Loading the plan file has checked that these are exact positive numbers.
        let palm_length_mm = plan.task.palm_length_mm.each_ref().map(|t| {
            t.parse::<BigRational>()
                .map(|x| to_f64(&x))
                .unwrap_or(100.0)
        });
        let path = PalmPath::from_plan_file(&plan);
        let compiled = compile(&path, &device)?;
        let trajectory = compiled.joint_trajectory();
        let out = self
            .out
            .clone()
            .unwrap_or_else(|| beside(&self.input.plan, "joints.json"));
        write_output(&out, &trajectory.to_json())?;
        // Palm 2's controller, which a ROS JointTrajectory has no field for, beside it.
        let controller = out.with_extension("palm2.json");
        write_output(&controller, &compiled.palm2_json())?;
        let mut wrote = vec![out.display().to_string(), controller.display().to_string()];
        if let Some(p) = &self.yaml {
            write_output(p, &trajectory.to_yaml())?;
            wrote.push(p.display().to_string());
        }
        if let Some(p) = &self.csv {
            write_output(p, &compiled.to_csv())?;
            wrote.push(p.display().to_string());
        }
        if let Some(p) = &self.urdf {
            write_output(p, &device.urdf(palm_length_mm))?;
            wrote.push(p.display().to_string());
        }
        let duration = compiled.times_s.last().copied().unwrap_or(0.0);
        let planned = plan.trajectory.last().map_or(0.0, |s| s.t_s);
        let mut text = format!(
            "{}: {} steps compiled to {} ({} joints: {})\n",
            plan.task.name,
            plan.steps.len(),
            device.name(),
            compiled.joints.len(),
            compiled
                .joints
                .iter()
                .map(|j| j.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        );
        text.push_str(&format!(
            "placement: the plan's origin (palm 1's centre at the start) at ({:.0}, {:.0}) mm in the cell\n",
            compiled.placement_mm[0], compiled.placement_mm[1]
        ));
        if let Some(e) = compiled.elbows {
            text.push_str(&format!(
                "elbow branches: arm 1 {}, arm 2 {}, each kept for the whole plan\n",
                e[0], e[1]
            ));
        }
        let (mm, deg) = compiled.tracking_error(&device, &path);
        text.push_str(&format!(
            "forward kinematics gives the plan's palm poses back within {mm:.1e} mm and {deg:.1e}°\n"
        ));
        text.push_str(&format!(
            "closest approach to a joint limit: {:.1}% of that joint's range\n\
             timed: {:.1} s (the plan's own timing is {:.1} s); peak velocity {:.0}% and peak \
             acceleration {:.0}% of their limits\n",
            100.0 * compiled.min_margin,
            duration,
            planned,
            100.0 * compiled.peaks.velocity,
            100.0 * compiled.peaks.acceleration
        ));
        text.push_str(&format!(
            "wrote {} ({} points)\n",
            wrote.join(", "),
            trajectory.points.len()
        ));
        emit(&text);
        Ok(())
    }
}
