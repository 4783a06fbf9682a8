//! A study's results: per case the trajectory and its analyses; `report.json` and the summary
//! table printed on the terminal.

use gpme::runtime::{Settings, TimeLaw};
use serde_json::{json, Value};

use crate::analysis::{Feasibility, Vibration};
use crate::limits::Violation;
use crate::modes::Modes;
use crate::trajectory::Trajectory;

/// One case of a study, analysed.
#[derive(Debug, Clone)]
pub struct CaseResult {
    /// `friction` or `nofriction`: also the CSV's file name.
    pub key: &'static str,
    pub label: &'static str,
    pub trajectory: Trajectory,
    pub feasibility: Feasibility,
    pub vibration: Vec<Vibration>,
    /// The linearised modes along the path (`None` without a spring drive).
    pub modes: Option<Modes>,
    pub violations: Vec<Violation>,
    pub max_friction_iterations: usize,
    pub energy_balance_error: f64,
    pub wall_ms: f64,
}

/// A whole study.
#[derive(Debug, Clone)]
pub struct Study {
    pub model: String,
    pub revolute: Vec<bool>,
    pub settings: Settings,
    pub cases: Vec<CaseResult>,
    /// The programmed ellipse `(a, b)` and height of the tip, when the model has them.
    pub ellipse: Option<(f64, f64)>,
    pub height: Option<f64>,
    /// The time law of the timed patterns as run (after `--time-law` and `--param`).
    pub time_law: Option<TimeLaw>,
    pub tip: Option<usize>,
    pub vibration_coordinates: Vec<usize>,
    pub vibration_from: f64,
    pub vibration_min_frequency: f64,
    pub notes: Vec<String>,
}

impl Study {
    /// Why a case has no vibration figures for a coordinate.
    pub fn no_vibration_note(&self) -> String {
        format!(
            "no vibration: the window t >= {} s is too short to resolve an oscillation above {} Hz \
             (a peak needs {} cycles and a neighbour bin on either side)",
            self.vibration_from,
            self.vibration_min_frequency,
            crate::analysis::MIN_CYCLES
        )
    }
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or("-".into(), |x| format!("{x:.4}"))
}

impl Study {
    /// `report.json`: settings, and per case its outcome, feasibility, vibration and violations.
    pub fn report(&self) -> Value {
        let cases: Vec<Value> = self
            .cases
            .iter()
            .map(|c| {
                let tr = &c.trajectory;
                json!({
                    "case": c.key,
                    "completed": tr.stopped.is_none(),
                    "stopped": tr.stopped,
                    "t_end_reached": tr.t.last(),
                    "final_q": tr.q.iter().map(|q| q.last()).collect::<Vec<_>>(),
                    "max_friction_iterations": c.max_friction_iterations,
                    "energy_balance_error_J": c.energy_balance_error,
                    "feasibility": c.feasibility,
                    "vibration": c.vibration,
                    "vibration_note": (c.vibration.len() < self.vibration_coordinates.len())
                        .then(|| self.no_vibration_note()),
                    "modes": c.modes,
                    "violations": c.violations,
                    "wall_ms": c.wall_ms,
                })
            })
            .collect();
        json!({
            "model": self.model,
            "settings": {
                "h_s": self.settings.h,
                "t_end_s": self.settings.t_end,
                "stabilization": format!("{:?}", self.settings.stabilization),
                "integrator": "RK4, fixed step",
            },
            "time_law": self.time_law.map(|l| {
                let params: serde_json::Map<String, Value> =
                    l.param_names().iter().map(|n| (n.to_string(), json!(l.param(n)))).collect();
                json!({ "kind": l.kind(), "params": params })
            }),
            "vibration_from_s": self.vibration_from,
            "vibration_min_frequency_hz": self.vibration_min_frequency,
            "notes": self.notes,
            "cases": cases,
        })
    }

    /// The readable summary printed on the terminal.
    pub fn summary_table(&self) -> String {
        let mut s = String::new();
        let w = |s: &mut String, line: String| {
            s.push_str(&line);
            s.push('\n');
        };
        w(
            &mut s,
            format!(
                "{}: RK4, h = {} s, t_end = {} s, stabilisation {:?}",
                self.model, self.settings.h, self.settings.t_end, self.settings.stabilization
            ),
        );
        if let Some(law) = &self.time_law {
            w(&mut s, format!("time law: {}", crate::time_law::describe(law)));
        }
        for n in &self.notes {
            w(&mut s, format!("note: {n}"));
        }
        for c in &self.cases {
            let tr = &c.trajectory;
            let status = match &tr.stopped {
                None => format!("completed in {:.1} ms", c.wall_ms),
                Some(why) => format!("STOPPED {why}"),
            };
            w(&mut s, String::new());
            w(&mut s, format!("== {} ({status})", c.label));
            w(&mut s, format!(
                "   max |Phi| {:.2e}, max |dPhi/dt| {:.2e}, friction iterations <= {}, energy balance error {:.2e} J",
                c.feasibility.max_constraint_residual, c.feasibility.max_constraint_rate_residual, c.max_friction_iterations, c.energy_balance_error
            ));
            w(
                &mut s,
                format!(
                    "   {:<10} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12}",
                    "joint", "max|qd|", "max|qdd|", "max|jerk|", "peak torque", "peak power", "mean power"
                ),
            );
            for j in &c.feasibility.joints {
                w(
                    &mut s,
                    format!(
                        "   {:<10} {:>12.4} {:>12.4} {:>12.4e} {:>12.4} {:>12.4} {:>12.4}",
                        j.name,
                        j.max_velocity,
                        j.max_acceleration,
                        j.max_jerk,
                        j.peak_torque,
                        j.peak_power,
                        j.mean_power
                    ),
                );
            }
            for p in &c.feasibility.points {
                w(
                    &mut s,
                    format!(
                        "   point {:<4} max speed {:.4} m/s, max acceleration {:.4} m/s^2, max jerk {:.4e} m/s^3",
                        p.name, p.max_speed, p.max_acceleration, p.max_jerk
                    ),
                );
            }
            for v in &c.violations {
                w(
                    &mut s,
                    format!(
                        "   LIMIT {}: peak {:.4} > {:.4} (by {:.4}), first at t = {:.4} s",
                        v.what, v.peak, v.limit, v.excess, v.first_at
                    ),
                );
            }
        }
        if !self.cases.is_empty() {
            w(&mut s, String::new());
            w(
                &mut s,
                format!("vibration after t = {} s, above {} Hz:", self.vibration_from, self.vibration_min_frequency),
            );
            w(
                &mut s,
                format!(
                    "   {:<8} {:<18} {:>10} {:>12} {:>10} {:>10}",
                    "coord", "case", "freq (Hz)", "amplitude", "log dec", "zeta"
                ),
            );
            for c in &self.cases {
                for v in &c.vibration {
                    w(
                        &mut s,
                        format!(
                            "   {:<8} {:<18} {:>10.3} {:>12.4e} {:>10} {:>10}",
                            v.coordinate,
                            c.label,
                            v.frequency,
                            v.amplitude,
                            fmt_opt(v.log_decrement),
                            fmt_opt(v.damping_ratio)
                        ),
                    );
                }
                for m in c.modes.iter().flat_map(|m| &m.modes) {
                    w(
                        &mut s,
                        format!(
                            "   {:<8} {:<18} linearised mode of the {} drive: {:.1} to {:.1} Hz ({:.1} to {:.1} with gravity and constraint forces), zeta {:.4} (mean {:.4})",
                            m.spring,
                            c.label,
                            m.spring,
                            m.window_min_hz,
                            m.window_max_hz,
                            m.full_window_min_hz,
                            m.full_window_max_hz,
                            m.window_effective_damping_ratio,
                            m.window_mean_damping_ratio
                        ),
                    );
                }
                for &j in &self.vibration_coordinates {
                    let name = &c.trajectory.coordinates[j];
                    if !c.vibration.iter().any(|v| &v.coordinate == name) {
                        w(&mut s, format!("   {name:<8} {:<18} {}", c.label, self.no_vibration_note()));
                    }
                }
            }
        }
        s
    }
}
