//! Per-joint and per-point limits (`--limits FILE.toml`) and the check of a run against them.
//!
//! ```toml
//! [joints.psi1]            # by coordinate name; every key optional
//! position = [-3.2, 3.2]   # rad or m: the joint's travel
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
    /// `[min, max]`, rad or m.
    pub position: Option<[f64; 2]>,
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

/// One limit of a file against a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    pub what: String,
    pub limit: f64,
    /// The largest |value| (for a travel, the excursion nearest its bound).
    pub peak: f64,
    /// `limit - peak` (for a travel, the distance to the nearer bound): negative when exceeded.
    pub margin: f64,
    /// When the peak is reached (s).
    pub at: f64,
    pub violation: Option<Violation>,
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
        for (name, j) in &l.joints {
            if let Some([lo, hi]) = j.position {
                if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                    return Err(format!("[joints.{name}] position = [{lo}, {hi}]: write [min, max] with min < max"));
                }
            }
        }
        Ok(l)
    }

    /// Every exceeded limit of a run, in the order of the file. A value that is not a number
    /// exceeds every limit (its peak is then NaN).
    pub fn check(&self, tr: &Trajectory) -> Vec<Violation> {
        self.measure(tr).into_iter().filter_map(|m| m.violation).collect()
    }

    /// Every limit of the file against a run, in the order of the file: its peak, its margin,
    /// and its [`Violation`] when exceeded.
    pub fn measure(&self, tr: &Trajectory) -> Vec<Measured> {
        let mut out = Vec::new();
        let test = |what: String, limit: Option<f64>, series: &[f64]| -> Option<Measured> {
            let limit = limit?;
            let peak = series.iter().try_fold(0.0f64, |m, v| (!v.is_nan()).then(|| m.max(v.abs()))).unwrap_or(f64::NAN);
            let at = series.iter().position(|v| v.abs() == peak).map_or(f64::NAN, |i| tr.t[i]);
            let violation = series.iter().position(|v| v.is_nan() || v.abs() > limit).map(|i| Violation {
                what: what.clone(),
                limit,
                peak,
                excess: peak - limit,
                first_at: tr.t[i],
            });
            Some(Measured { what, limit, peak, margin: limit - peak, at, violation })
        };
        for (name, l) in &self.joints {
            let Some(j) = tr.coordinates.iter().position(|c| c == name) else { continue };
            if let Some(range) = l.position {
                let q = &tr.q[j];
                let (lo, hi) = q.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
                let (limit, peak, margin) = if range[1] - hi <= lo - range[0] {
                    (range[1], hi, range[1] - hi)
                } else {
                    (range[0], lo, lo - range[0])
                };
                let at = q.iter().position(|v| *v == peak).map_or(f64::NAN, |i| tr.t[i]);
                let violation = travel(tr, j, range);
                out.push(Measured { what: format!("joint {name} position"), limit, peak, margin, at, violation });
            }
            out.extend(test(format!("joint {name} velocity"), l.velocity, &tr.qd[j]));
            out.extend(test(format!("joint {name} acceleration"), l.acceleration, &tr.qdd[j]));
            out.extend(test(format!("joint {name} jerk"), l.jerk, &derivative(&tr.t, &tr.qdd[j])));
            out.extend(test(format!("joint {name} torque"), l.torque, &tr.required[j]));
            out.extend(test(format!("joint {name} power"), l.power, &tr.power[j]));
        }
        for (name, l) in &self.points {
            let Some(k) = tr.points.iter().position(|p| p == name) else { continue };
            let norm = |v: &[Vec<f64>; 3]| -> Vec<f64> {
                (0..tr.len()).map(|i| (v[0][i].powi(2) + v[1][i].powi(2) + v[2][i].powi(2)).sqrt()).collect()
            };
            let jerk: [Vec<f64>; 3] = std::array::from_fn(|a| derivative(&tr.t, &tr.point_acceleration[k][a]));
            out.extend(test(format!("point {name} speed"), l.speed, &norm(&tr.point_velocity[k])));
            out.extend(test(format!("point {name} acceleration"), l.acceleration, &norm(&tr.point_acceleration[k])));
            out.extend(test(format!("point {name} jerk"), l.jerk, &norm(&jerk)));
        }
        let residual: Vec<f64> = (0..tr.len()).map(|i| tr.phi.iter().fold(0.0f64, |m, p| m.max(p[i].abs()))).collect();
        out.extend(test("constraint residual".into(), self.constraints.residual, &residual));
        out
    }
}

/// Whether coordinate `j` leaves its travel `[min, max]`: the first time, and the farthest
/// excursion past the bound it crosses.
pub fn travel(tr: &Trajectory, j: usize, [lo, hi]: [f64; 2]) -> Option<Violation> {
    let q = &tr.q[j];
    let i = q.iter().position(|v| !(lo..=hi).contains(v))?;
    let what = format!("joint {} position", tr.coordinates[j]);
    if q.iter().any(|v| v.is_nan()) {
        return Some(Violation { what, limit: hi, peak: f64::NAN, excess: f64::NAN, first_at: tr.t[i] });
    }
    let (min, max) = q.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    // Report the side with the larger excursion.
    let (limit, peak, excess) = if max - hi >= lo - min { (hi, max, max - hi) } else { (lo, min, lo - min) };
    Some(Violation { what, limit, peak, excess, first_at: tr.t[i] })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(q: Vec<f64>, qd: Vec<f64>) -> Trajectory {
        let n = q.len();
        Trajectory {
            coordinates: vec!["z4".into()],
            t: (0..n).map(|i| i as f64 * 0.1).collect(),
            q: vec![q],
            qd: vec![qd],
            qdd: vec![vec![0.0; n]],
            required: vec![vec![0.0; n]],
            power: vec![vec![0.0; n]],
            ..Default::default()
        }
    }

    #[test]
    fn a_nan_exceeds_every_limit() {
        let l = Limits::parse("[joints.z4]\nvelocity = 1.0\n", &["z4".into()], &[]).unwrap();
        let v = l.check(&run(vec![0.0; 3], vec![0.5, f64::NAN, 0.2]));
        assert_eq!(v.len(), 1);
        assert!(v[0].peak.is_nan() && v[0].first_at == 0.1, "{v:?}");
    }

    #[test]
    fn leaving_the_travel_is_reported_with_the_farthest_excursion() {
        let l = Limits::parse("[joints.z4]\nposition = [0.0, 0.6]\n", &["z4".into()], &[]).unwrap();
        let v = l.check(&run(vec![0.3, 0.7, -4.49, 0.1], vec![0.0; 4]));
        assert_eq!(v.len(), 1, "{v:?}");
        assert_eq!((v[0].limit, v[0].peak, v[0].first_at), (0.0, -4.49, 0.1));
        assert!((v[0].excess - 4.49).abs() < 1e-12);
        assert!(l.check(&run(vec![0.0, 0.3, 0.6], vec![0.0; 3])).is_empty());
        assert!(Limits::parse("[joints.z4]\nposition = [1.0, 0.5]\n", &["z4".into()], &[]).is_err());
    }

    #[test]
    fn measure_gives_every_limit_its_peak_and_margin() {
        let l = Limits::parse("[joints.z4]\nposition = [0.0, 0.6]\nvelocity = 1.0\n", &["z4".into()], &[]).unwrap();
        let m = l.measure(&run(vec![0.1, 0.5, 0.2], vec![0.3, -0.8, 0.2]));
        assert_eq!(m.len(), 2, "{m:?}");
        assert_eq!((m[0].limit, m[0].peak, m[0].at), (0.6, 0.5, 0.1));
        assert!((m[0].margin - 0.1).abs() < 1e-12 && m[0].violation.is_none());
        assert_eq!((m[1].peak, m[1].at, m[1].violation.clone()), (0.8, 0.1, None));
        assert!((m[1].margin - 0.2).abs() < 1e-12);
        let over = l.measure(&run(vec![0.1; 3], vec![0.3, -1.5, 0.2]));
        assert!(over[1].margin < 0.0 && over[1].violation.as_ref().unwrap().first_at == 0.1);
    }
}
