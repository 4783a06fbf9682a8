//! One case of a sweep: its options from the spec and its id, its run (the run and judgement of
//! `gpme check`, without the modes no figure shows), and its row of results.csv. The run's
//! trajectory is dropped once the row is made, so a sweep's memory does not grow with its cases.

use std::path::PathBuf;
use std::time::Instant;

use gpme::runtime::{JointKind, Model, Stabilization};
use serde::{Deserialize, Serialize};

use crate::commands::simulate::{self, set_params, vibration_coordinates, Options};
use crate::limits::{Limits, Measured};
use crate::model_file::{FrictionChoice, ModelFile, BAUMGARTE};
use crate::report::CaseResult;
use crate::select::{self, Job, Source};
use crate::sweep::spec::{Spec, Values};
use crate::trajectory::Trajectory;
use crate::ToolError;

/// A column of results.csv.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Column {
    pub name: String,
    pub unit: String,
}

/// A limit of the spec, as a figure draws it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LimitLine {
    /// `joint psi1 torque`, as `gpme check` names it.
    pub what: String,
    pub limit: f64,
    /// The column of its peak.
    pub column: String,
    pub unit: String,
}

/// What the outputs are made of besides the rows: the same for every shard of a spec.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Layout {
    pub model: String,
    pub axes: Vec<crate::sweep::spec::Axis>,
    pub columns: Vec<Column>,
    pub limits: Vec<LimitLine>,
}

/// Everything a case needs: the spec, the options every case shares, the layout.
#[derive(Debug)]
pub struct Plan {
    pub spec: Spec,
    base: Options,
    /// Without friction in the spec: on when the model has friction data.
    default_friction: bool,
    /// `t_end - T` of the data file, for a grid over `T` without `settings.t_end`.
    duration_margin: Option<f64>,
    pub layout: Layout,
    /// The coordinates whose vibration each row reports.
    vibration: Vec<String>,
    /// `--save-runs`: each case's CSV is written here as it ends.
    pub save_runs: Option<PathBuf>,
}

/// What a model says of itself once the spec's first case is set on it.
struct Facts {
    coordinates: Vec<String>,
    points: Vec<String>,
    revolute: Vec<bool>,
    vibration: Vec<String>,
    has_friction: bool,
    duration_margin: Option<f64>,
}

struct Probe<'a>(&'a Options);

impl Job for Probe<'_> {
    type Output = Facts;
    fn run<const N: usize, const M: usize, Mo: Model<N, M>>(
        self,
        mut model: Mo,
        file: &ModelFile,
        source: Source,
    ) -> Result<Facts, ToolError> {
        let declared = model.time_law();
        set_params(&mut model, self.0, source)?;
        let info = model.info();
        let setup = file.setup::<N>().map_err(|e| ToolError(format!("{}: {e}", info.name)))?;
        let vibration = vibration_coordinates(info, &self.0.vibration)?;
        Ok(Facts {
            coordinates: info.coordinates.iter().map(|c| c.to_string()).collect(),
            points: info.points.iter().map(|p| p.name.to_string()).collect(),
            revolute: info.joints.iter().map(|j| *j == JointKind::Revolute).collect(),
            vibration: vibration.iter().map(|&j| info.coordinates[j].to_string()).collect(),
            has_friction: setup.lugre.is_some(),
            duration_margin: declared.map(|l| (setup.settings.t_end - l.duration()).max(0.0)),
        })
    }
}

/// A number as results.csv writes it: the shortest text that reads back to the same `f64`,
/// in exponent form when it is very small or very large.
pub fn num(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e15).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// `joint psi1 torque` -> `joint_psi1_torque`.
fn slug(what: &str) -> String {
    what.replace(' ', "_")
}

impl Plan {
    /// Checks the spec against its model (every axis a settable parameter at its first and last
    /// value, the limits' names, the settings) and lays out the columns.
    pub fn new(spec: Spec) -> Result<Plan, ToolError> {
        let s = &spec.settings;
        let mut base = Options::new(&spec.model_path);
        (base.h, base.t_end, base.time_law) = (s.h, s.t_end, s.time_law.clone());
        (base.vibration, base.vibration_from) = (s.vibration.clone(), s.vibration_from);
        base.vibration_min_frequency = s.vibration_min_freq.unwrap_or(10.0);
        base.stabilization = s.stabilize.as_deref().map(|x| match x {
            "baumgarte" => BAUMGARTE,
            "projection" => Stabilization::Projection,
            _ => Stabilization::None,
        });
        base.swap_mu = s.lugre_mu.as_deref() == Some("swapped");
        base.friction = s.friction.as_deref().and_then(|f| match f {
            "on" => Some(FrictionChoice::On),
            "off" => Some(FrictionChoice::Off),
            _ => None,
        });
        base.modes = false;
        let (coordinates, points) = select::names(&spec.model_path)?;
        let limits = spec.limits(&coordinates, &points).map_err(ToolError)?;
        base.limits = Some(limits.clone());
        let mut plan = Plan {
            base,
            default_friction: false,
            duration_margin: None,
            layout: Layout { model: spec.model.clone(), axes: spec.axes.clone(), columns: vec![], limits: vec![] },
            save_runs: None,
            vibration: vec![],
            spec,
        };
        let last = plan.spec.cases() - 1;
        let facts = select::run(&plan.spec.model_path, Probe(&plan.options(0)))?;
        select::run(&plan.spec.model_path, Probe(&plan.options(last)))?;
        let grid_friction = plan.spec.axes.iter().any(|a| a.name == "friction");
        if !facts.has_friction && (grid_friction || plan.base.friction == Some(FrictionChoice::On)) {
            return Err(ToolError(format!(
                "{} has no friction data (`friction_lugre` in its data file): sweep it with friction off",
                plan.spec.model
            )));
        }
        plan.default_friction = facts.has_friction;
        plan.duration_margin = facts.duration_margin;
        plan.layout.columns = columns(&plan.layout.axes, &facts, &limits);
        plan.layout.limits = limit_lines(&facts, &limits);
        plan.vibration = facts.vibration;
        Ok(plan)
    }

    /// The options of case `id`.
    pub fn options(&self, id: usize) -> Options {
        let mut o = self.base.clone();
        let mut friction = None;
        for (axis, k) in self.spec.axes.iter().zip(self.spec.indices(id)) {
            match &axis.values {
                Values::Numbers(v) => o.params.push((axis.name.clone(), v[k])),
                Values::Friction(v) => friction = Some(v[k]),
            }
        }
        let on = friction.unwrap_or(match o.friction {
            Some(f) => f == FrictionChoice::On,
            None => self.default_friction,
        });
        o.friction = Some(if on { FrictionChoice::On } else { FrictionChoice::Off });
        if let (None, Some(margin), Some(&(_, t))) =
            (o.t_end, self.duration_margin, o.params.iter().find(|(n, _)| n == "T"))
        {
            // A grid over the duration runs each case to its own end (plus the data file's
            // margin); a duration that is no duration is left for the law's check to name.
            if t > 0.0 {
                o.t_end = Some(t + margin);
            }
        }
        o
    }

    /// Runs case `id` and makes its row (a case that cannot run is a row saying why).
    pub fn run_case(&self, id: usize) -> Result<Vec<String>, ToolError> {
        let start = Instant::now();
        let study = simulate::simulate(&self.options(id));
        let mut row: Vec<String> = vec![id.to_string()];
        for (axis, k) in self.spec.axes.iter().zip(self.spec.indices(id)) {
            row.push(axis.values.cell(k));
        }
        match study {
            Ok(study) => {
                let case = &study.cases[0];
                if let Some(dir) = &self.save_runs {
                    let path = dir.join(format!("case_{id}.csv"));
                    std::fs::write(&path, crate::output::csv_on_this_thread(&case.trajectory, &study.revolute))
                        .map_err(|e| ToolError(format!("cannot write `{}`: {e}", path.display())))?;
                }
                self.cells(case, &mut row);
            }
            Err(e) => {
                row.extend(["failed".to_string(), "false".into()]);
                let empty = self.layout.columns.len() - row.len() - 2;
                row.extend(std::iter::repeat_n(String::new(), empty));
                row.push(e.0);
            }
        }
        row.push(format!("{:.3}", start.elapsed().as_secs_f64() * 1e3));
        debug_assert_eq!(row.len(), self.layout.columns.len());
        Ok(row)
    }

    fn cells(&self, c: &CaseResult, row: &mut Vec<String>) {
        let opt = |x: Option<f64>| x.map_or(String::new(), num);
        let tr = &c.trajectory;
        let feasible = tr.stopped.is_none() && c.violations.is_empty();
        row.push((if tr.stopped.is_some() { "stopped" } else { "completed" }).into());
        row.push(feasible.to_string());
        let first = c.violations.iter().min_by(|a, b| a.first_at.total_cmp(&b.first_at));
        row.push(first.map_or(String::new(), |v| v.what.clone()));
        row.push(opt(first.map(|v| v.first_at)));
        row.push(opt(first.map(|v| -v.excess)));
        let measured = self.base.limits.as_ref().map(|l| l.measure(tr)).unwrap_or_default();
        let relative = |m: &Measured| m.margin / m.limit.abs().max(f64::MIN_POSITIVE);
        let tightest = measured.iter().min_by(|a, b| relative(a).total_cmp(&relative(b)));
        row.push(tightest.map_or(String::new(), |m| m.what.clone()));
        row.push(opt(tightest.map(relative)));
        for m in &measured {
            row.extend([num(m.peak), num(m.margin)]);
        }
        for j in &c.feasibility.joints {
            row.extend(
                [j.peak_torque, j.peak_power, j.mean_power, j.max_velocity, j.max_acceleration, j.max_jerk].map(num),
            );
        }
        for p in &c.feasibility.points {
            row.extend([p.max_speed, p.max_acceleration, p.max_jerk].map(num));
        }
        for name in &self.vibration {
            let v = c.vibration.iter().find(|v| &v.coordinate == name);
            row.extend([
                opt(v.map(|v| v.amplitude)),
                opt(v.map(|v| v.frequency)),
                opt(v.and_then(|v| v.damping_ratio)),
            ]);
        }
        row.push(num(c.feasibility.max_constraint_residual));
        row.push(num(c.feasibility.max_constraint_rate_residual));
        row.push(c.max_friction_iterations.to_string());
        row.push(opt(tr.t.last().copied()));
        row.push(tr.stopped.clone().unwrap_or_default());
    }
}

/// The columns of every limit of `limits` against a model of these names, in file order: the
/// limits' own measure over a run with no samples names them exactly as a real run does.
fn measured_names(facts: &Facts, limits: &Limits) -> Vec<Measured> {
    let n = facts.coordinates.len();
    let empty = Trajectory {
        coordinates: facts.coordinates.clone(),
        points: facts.points.clone(),
        q: vec![vec![]; n],
        qd: vec![vec![]; n],
        qdd: vec![vec![]; n],
        required: vec![vec![]; n],
        power: vec![vec![]; n],
        point_velocity: vec![Default::default(); facts.points.len()],
        point_acceleration: vec![Default::default(); facts.points.len()],
        ..Default::default()
    };
    limits.measure(&empty)
}

/// The unit of a measured quantity (`joint psi1 torque`, `point E speed`, ...).
fn unit_of(what: &str, facts: &Facts) -> String {
    let words: Vec<&str> = what.split(' ').collect();
    let revolute = match words.as_slice() {
        ["joint", name, _] => facts.coordinates.iter().position(|c| c == name).map(|j| facts.revolute[j]),
        _ => None,
    };
    let quantity = words.last().copied().unwrap_or("");
    joint_unit(quantity, revolute).unwrap_or_else(|| {
        match (words.first().copied(), quantity) {
            (Some("point"), "speed") => "m/s",
            (Some("point"), "acceleration") => "m/s^2",
            (Some("point"), "jerk") => "m/s^3",
            _ => "-",
        }
        .into()
    })
}

fn joint_unit(quantity: &str, revolute: Option<bool>) -> Option<String> {
    let r = revolute?;
    let (rev, pri) = match quantity {
        "position" => ("rad", "m"),
        "velocity" => ("rad/s", "m/s"),
        "acceleration" => ("rad/s^2", "m/s^2"),
        "jerk" => ("rad/s^3", "m/s^3"),
        "torque" => ("N m", "N"),
        "power" => ("W", "W"),
        _ => return None,
    };
    Some((if r { rev } else { pri }).into())
}

fn columns(axes: &[crate::sweep::spec::Axis], facts: &Facts, limits: &Limits) -> Vec<Column> {
    let mut out = Vec::new();
    let mut col = |name: String, unit: &str| out.push(Column { name, unit: unit.into() });
    col("id".into(), "-");
    for a in axes {
        col(a.name.clone(), "-");
    }
    for name in ["outcome", "feasible", "first_exceeded", "first_exceeded_t", "first_exceeded_margin"] {
        col(name.into(), if name == "first_exceeded_t" { "s" } else { "-" });
    }
    col("tightest_limit".into(), "-");
    col("tightest_relative_margin".into(), "-");
    for m in measured_names(facts, limits) {
        let unit = unit_of(&m.what, facts);
        col(format!("peak_{}", slug(&m.what)), &unit);
        col(format!("margin_{}", slug(&m.what)), &unit);
    }
    for (j, name) in facts.coordinates.iter().enumerate() {
        let r = Some(facts.revolute[j]);
        let u = |q: &str| joint_unit(q, r).unwrap_or_default();
        col(format!("joint_{name}_torque_peak"), &u("torque"));
        col(format!("joint_{name}_power_peak"), "W");
        col(format!("joint_{name}_power_mean"), "W");
        col(format!("joint_{name}_velocity_max"), &u("velocity"));
        col(format!("joint_{name}_acceleration_max"), &u("acceleration"));
        col(format!("joint_{name}_jerk_max"), &u("jerk"));
    }
    for p in &facts.points {
        col(format!("point_{p}_speed_max"), "m/s");
        col(format!("point_{p}_acceleration_max"), "m/s^2");
        col(format!("point_{p}_jerk_max"), "m/s^3");
    }
    for (k, name) in facts.vibration.iter().enumerate() {
        let j = facts.coordinates.iter().position(|c| c == name).unwrap_or(k);
        col(format!("vibration_{name}_amplitude"), if facts.revolute[j] { "rad" } else { "m" });
        col(format!("vibration_{name}_frequency"), "Hz");
        col(format!("vibration_{name}_damping_ratio"), "-");
    }
    col("residual_max".into(), "-");
    col("residual_rate_max".into(), "1/s");
    col("friction_iterations_max".into(), "-");
    col("t_reached".into(), "s");
    col("message".into(), "-");
    col("wall_ms".into(), "ms");
    out
}

fn limit_lines(facts: &Facts, limits: &Limits) -> Vec<LimitLine> {
    measured_names(facts, limits)
        .into_iter()
        .map(|m| LimitLine {
            column: format!("peak_{}", slug(&m.what)),
            unit: unit_of(&m.what, facts),
            limit: m.limit,
            what: m.what,
        })
        .collect()
}
