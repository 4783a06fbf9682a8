//! Model files: the JSON schema of `models/data/*.json` as typed structs (every key documented in
//! `docs/model-file.md`), parsed with the JSON path of every error and validated after parsing,
//! so that a value which is present but wrong is an error, never replaced by a default.
//!
//! Task patterns (`tasks.rs`) become equations before anything else reads the constraints.
//!
//! One loader for every command: [`ModelFile::read`] (a path) or [`ModelFile::parse`] (text),
//! then [`ModelFile::numeric_model`] for the geometry and [`ModelFile::setup`] for the study.

mod lower;
mod named;
mod numeric;
mod setup;
mod tasks;
mod validate;

use serde::Deserialize;

pub use named::Named;
pub use tasks::{Equation, Lowered, SyntheticPoint};

pub use setup::{FrictionChoice, Setup, BAUMGARTE};

/// What is wrong with a model file: where (a JSON path such as `joints[2].mass`) and what.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FileError {
    pub path: String,
    pub message: String,
}

impl FileError {
    pub(crate) fn new(path: impl Into<String>, message: impl Into<String>) -> FileError {
        FileError { path: path.into(), message: message.into() }
    }
}

impl std::fmt::Display for FileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.path.is_empty() || self.path == "." {
            f.write_str(&self.message)
        } else {
            write!(f, "{}: {}", self.path, self.message)
        }
    }
}

impl std::error::Error for FileError {}

/// A whole model file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    #[serde(default = "default_name")]
    pub name: String,
    /// Free text: provenance and assumptions.
    #[serde(default)]
    pub note: Option<String>,
    #[serde(default)]
    pub convention: Convention,
    /// m/s^2, in the base frame.
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 3],
    /// Names of q, in joint order; when absent, the names the joints' `theta` / `d` give.
    #[serde(default)]
    pub coordinates: Option<Vec<String>>,
    pub joints: Vec<JointEntry>,
    /// Points carried by links, in the order the constraints' variables number them.
    #[serde(default)]
    pub points: Named<PointEntry>,
    /// Equations (`"name": "lhs = rhs"`), task patterns (objects) and the constants both use
    /// (`"a": 0.3`); `about` is text.
    #[serde(default)]
    pub constraints: Named<ConstraintEntry>,
    /// How `s` of the timed patterns moves; required by a pattern that `follows`, else refused.
    #[serde(default)]
    pub time_law: Option<TimeLawEntry>,
    #[serde(default)]
    pub independent: Option<Vec<String>>,
    /// Optional; when given, it must be exactly the coordinates that are not independent.
    #[serde(default)]
    pub dependent: Option<Vec<String>>,
    /// Per joint, `joint1` to `jointN`.
    #[serde(default)]
    pub drives: Named<DriveEntry>,
    #[serde(default)]
    pub friction_lugre: Option<LuGreEntry>,
    #[serde(default)]
    pub integration: Option<IntegrationEntry>,
    #[serde(default)]
    pub initial: Option<InitialEntry>,
}

fn default_name() -> String {
    "model".into()
}

fn default_gravity() -> [f64; 3] {
    [0.0, 0.0, -9.81]
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Convention {
    /// `T_j = Rz(theta) Tz(d) Tx(a) Rx(alpha)`.
    #[default]
    Standard,
    /// Craig's: `T_j = Rx(alpha) Tx(a) Rz(theta) Tz(d)`.
    Modified,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JointType {
    Revolute,
    Prismatic,
}

/// A number, or the name of a coordinate (the joint's variable).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum NumberOrName {
    Number(f64),
    Name(String),
}

/// One D-H row with the inertia of the link it moves. Angles in radians, or in degrees under
/// the key with `_deg`; lengths in m, mass in kg, `com` in the link's D-H frame, inertia about
/// the centre of mass in kg m^2.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointEntry {
    #[serde(rename = "type")]
    pub kind: JointType,
    #[serde(default)]
    pub theta: Option<NumberOrName>,
    #[serde(default)]
    pub theta_deg: Option<f64>,
    #[serde(default)]
    pub d: Option<NumberOrName>,
    #[serde(default)]
    pub a: Option<f64>,
    #[serde(default)]
    pub alpha: Option<f64>,
    #[serde(default)]
    pub alpha_deg: Option<f64>,
    #[serde(default)]
    pub mass: f64,
    #[serde(default)]
    pub com: [f64; 3],
    #[serde(default)]
    pub inertia: Inertia,
    /// The joint's travel `[min, max]`: rad (revolute) or m (prismatic).
    #[serde(default)]
    pub range: Option<[f64; 2]>,
    /// A revolute joint's travel in degrees, instead of `range`.
    #[serde(default)]
    pub range_deg: Option<[f64; 2]>,
    #[serde(default)]
    pub about: Option<String>,
}

/// The inertia tensor's entries; absent ones are 0.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Inertia {
    pub xx: f64,
    pub yy: f64,
    pub zz: f64,
    pub xy: f64,
    pub xz: f64,
    pub yz: f64,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointEntry {
    /// 1 to n.
    pub link: usize,
    /// m, in the link's frame.
    #[serde(default)]
    pub position: [f64; 3],
    #[serde(default)]
    pub about: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum ConstraintEntry {
    Value(f64),
    Text(String),
    /// A task pattern, checked key by key in `tasks.rs` (so that every key's error has its path).
    Task(serde_json::Map<String, serde_json::Value>),
}

/// `"time_law": {"law": "quintic", "T": 1.0}`; the fractions where the law has them.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeLawEntry {
    pub law: String,
    /// s.
    #[serde(rename = "T")]
    pub duration: f64,
    #[serde(default)]
    pub accel_fraction: Option<f64>,
    #[serde(default)]
    pub jerk_fraction: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DriveKind {
    Constant,
    Spring,
}

/// A drive on one joint: a constant torque or force, or a spring towards a target profile.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveEntry {
    pub kind: DriveKind,
    #[serde(default, rename = "torque_Nm")]
    pub torque_nm: Option<f64>,
    #[serde(default, rename = "force_N")]
    pub force_n: Option<f64>,
    #[serde(default, rename = "stiffness_Nm_per_rad")]
    pub stiffness_nm_per_rad: Option<f64>,
    #[serde(default, rename = "stiffness_N_per_m")]
    pub stiffness_n_per_m: Option<f64>,
    /// N m s/rad or N s/m; 0 when absent.
    #[serde(default)]
    pub damping: Option<f64>,
    #[serde(default)]
    pub target: Option<TargetEntry>,
    /// Free text: the drive's formula.
    #[serde(default)]
    pub torque: Option<String>,
    #[serde(default)]
    pub about: Option<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ProfileKind {
    CosineRamp,
    Ramp,
    Step,
    Constant,
}

/// A spring drive's target over time (rad, or m for a prismatic joint; s).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetEntry {
    pub profile: ProfileKind,
    #[serde(default)]
    pub from_rad: Option<f64>,
    #[serde(default)]
    pub to_rad: Option<f64>,
    #[serde(default)]
    pub t_start_s: Option<f64>,
    #[serde(default)]
    pub t_end_s: Option<f64>,
    #[serde(default)]
    pub value: Option<f64>,
    /// Free text.
    #[serde(default)]
    pub formula: Option<String>,
}

/// LuGre parameters of eqs. (6) to (8), one entry per joint.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LuGreEntry {
    pub mu_s: Vec<f64>,
    pub mu_k: Vec<f64>,
    pub sigma0: Vec<f64>,
    pub sigma1: Vec<f64>,
    pub sigma2: Vec<f64>,
    pub stribeck_velocity: Vec<f64>,
    /// m, for every revolute joint; `null` for a prismatic one.
    pub joint_diameter_m: Vec<Option<f64>>,
    #[serde(default)]
    pub about: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntegrationEntry {
    /// Only `RK4, fixed step` exists; the key is there to say so.
    #[serde(default)]
    pub method: Option<String>,
    #[serde(default)]
    pub h_s: Option<f64>,
    #[serde(default)]
    pub t_end_s: Option<f64>,
    /// `none`, `baumgarte` or `projection`: the default of `--stabilize`.
    #[serde(default)]
    pub stabilisation: Option<StabilisationKind>,
    /// `with friction` and/or `without friction`: the default of `--friction`.
    #[serde(default)]
    pub cases: Option<Vec<CaseKind>>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StabilisationKind {
    None,
    Baumgarte,
    Projection,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum CaseKind {
    #[serde(rename = "with friction")]
    WithFriction,
    #[serde(rename = "without friction")]
    WithoutFriction,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialEntry {
    #[serde(default)]
    pub q: Option<Vec<f64>>,
    #[serde(default)]
    pub qd: Option<Vec<f64>>,
    /// LuGre bristle deflections.
    #[serde(default)]
    pub lugre_z: Option<Vec<f64>>,
}

impl ModelFile {
    /// Parses and validates a model file's text.
    pub fn parse(text: &str) -> Result<ModelFile, FileError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let file: ModelFile = serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner();
            let message = if inner.is_syntax() || inner.is_eof() {
                format!("not valid JSON: {inner}")
            } else {
                // serde_json appends the position; the JSON path already says where.
                let m = inner.to_string();
                m.split(" at line ").next().unwrap_or(&m).to_string()
            };
            FileError::new(path, message)
        })?;
        file.validate()?;
        // The constraint equations are text: parsing them is the last check.
        file.numeric_model()?;
        Ok(file)
    }

    /// Reads, parses and validates the model file at `path`; errors name the file.
    pub fn read(path: &str) -> Result<ModelFile, crate::ToolError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| crate::ToolError(format!("cannot read model file `{path}`: {e}")))?;
        ModelFile::parse(&text).map_err(|e| crate::ToolError(format!("model file `{path}`: {e}")))
    }

    /// Each joint's travel in rad or m, where the file gives one.
    pub fn ranges(&self) -> Vec<Option<[f64; 2]>> {
        self.joints.iter().map(|j| j.range.or(j.range_deg.map(|r| r.map(f64::to_radians)))).collect()
    }

    /// Number of joints (and coordinates).
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The constraint equations in file order, a pattern entry's lowered where it stands.
    pub fn equations(&self) -> Result<Vec<Equation>, FileError> {
        Ok(self.lower_constraints()?.equations)
    }
}

#[cfg(test)]
mod task_tests;
#[cfg(test)]
mod tests;
