//! Per-joint and per-point limits (`--limits FILE.toml`) and the check of a run against them.
//!
//! ```toml
//! [joints.psi1]            # by coordinate name; every key optional
//! velocity = 10.0          # rad/s or m/s
//! acceleration = 200.0     # rad/s^2 or m/s^2
//! jerk = 1e5               # rad/s^3 or m/s^3
//! torque = 100.0           # N m or N (the required torque or force)
//! power = 500.0            # W
//!
//! [points.E]
//! speed = 2.0              # m/s
//! acceleration = 50.0      # m/s^2
//! jerk = 1e4               # m/s^3
//!
//! [constraints]
//! residual = 1e-6          # max |Phi|
//! ```

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::analysis::derivative;
use crate::trajectory::Trajectory;

#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct JointLimits {
    pub velocity: Option<f64>,
    pub acceleration: Option<f64>,
    pub jerk: Option<f64>,
    pub torque: Option<f64>,
    pub power: Option<f64>,
}

#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PointLimits {
    pub speed: Option<f64>,
    pub acceleration: Option<f64>,
    pub jerk: Option<f64>,
}

#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ConstraintLimits {
    pub residual: Option<f64>,
}

/// A limits file.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    #[serde(default)]
    pub joints: BTreeMap<String, JointLimits>,
    #[serde(default)]
    pub points: BTreeMap<String, PointLimits>,
    #[serde(default)]
    pub constraints: ConstraintLimits,
}

/// One exceeded limit.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Violation {
    /// `joint psi1 velocity`, `point E jerk`, `constraint residual`.
    pub what: String,
    pub limit: f64,
    pub peak: f64,
    /// `peak - limit`.
    pub excess: f64,
    /// First time the limit is exceeded (s).
    pub first_at: f64,
}

impl Limits {
    /// Parses a limits file and checks its names against the model's.
    pub fn parse(text: &str, coordinates: &[String], points: &[String]) -> Result<Limits, String> {
        let l: Limits = toml::from_str(text).map_err(|e| e.message().to_string())?;
        for name in l.joints.keys() {
            if !coordinates.contains(name) {
                return Err(format!(
                    "[joints.{name}]: the model has no coordinate `{name}` (it has {})",
                    coordinates.join(", ")
                ));
            }
        }
        for name in l.points.keys() {
            if !points.contains(name) {
                let have = if points.is_empty() { "none".to_string() } else { points.join(", ") };
                return Err(format!("[points.{name}]: the model has no point `{name}` (it has {have})"));
            }
        }
        let values = l
            .joints
            .values()
            .flat_map(|j| [j.velocity, j.acceleration, j.jerk, j.torque, j.power])
            .chain(l.points.values().flat_map(|p| [p.speed, p.acceleration, p.jerk]))
            .chain([l.constraints.residual])
            .flatten();
        for v in values {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("a limit must be a finite number >= 0, not {v}"));
            }
        }
        Ok(l)
    }

    /// Every exceeded limit of a run, in the order of the file.
    pub fn check(&self, tr: &Trajectory) -> Vec<Violation> {
        let mut out = Vec::new();
        let mut test = |what: String, limit: Option<f64>, series: &[f64]| {
            let Some(limit) = limit else { return };
            if let Some(i) = series.iter().position(|v| v.abs() > limit) {
                let peak = series.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                out.push(Violation { what, limit, peak, excess: peak - limit, first_at: tr.t[i] });
            }
        };
        for (name, l) in &self.joints {
            let Some(j) = tr.coordinates.iter().position(|c| c == name) else { continue };
            test(format!("joint {name} velocity"), l.velocity, &tr.qd[j]);
            test(format!("joint {name} acceleration"), l.acceleration, &tr.qdd[j]);
            test(format!("joint {name} jerk"), l.jerk, &derivative(&tr.t, &tr.qdd[j]));
            test(format!("joint {name} torque"), l.torque, &tr.required[j]);
            test(format!("joint {name} power"), l.power, &tr.power[j]);
        }
        for (name, l) in &self.points {
            let Some(k) = tr.points.iter().position(|p| p == name) else { continue };
            let norm = |v: &[Vec<f64>; 3]| -> Vec<f64> {
                (0..tr.len()).map(|i| (v[0][i].powi(2) + v[1][i].powi(2) + v[2][i].powi(2)).sqrt()).collect()
            };
            let jerk: [Vec<f64>; 3] = std::array::from_fn(|a| derivative(&tr.t, &tr.point_acceleration[k][a]));
            test(format!("point {name} speed"), l.speed, &norm(&tr.point_velocity[k]));
            test(format!("point {name} acceleration"), l.acceleration, &norm(&tr.point_acceleration[k]));
            test(format!("point {name} jerk"), l.jerk, &norm(&jerk));
        }
        let residual: Vec<f64> = (0..tr.len()).map(|i| tr.phi.iter().fold(0.0f64, |m, p| m.max(p[i].abs()))).collect();
        test("constraint residual".into(), self.constraints.residual, &residual);
        out
    }
}
