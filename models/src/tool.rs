//! What `gpme simulate` and `gpme check` do, as a library: pick the model, set it up from its
//! data file, run the cases, analyse them and write every file atomically.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use gpme::runtime::numeric::{Fixed, NumericModel};
use gpme::runtime::simulate::Settings;
use gpme::runtime::{
    consistent_initial_state, Drive, JointKind, Model, ModelInfo, Problem, Profile, Recorder, Sample, Simulation,
    Stabilization, VecRecorder,
};
use serde_json::{json, Value};

use crate::analysis::{feasibility, vibration, Feasibility, Vibration};
use crate::limits::{Limits, Violation};
use crate::registry;
use crate::study::{setup_from_json, Setup};
use crate::trajectory::Trajectory;

/// A failure of the tool: one readable line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ToolError(pub String);

impl std::fmt::Display for ToolError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ToolError {}

fn fail<T>(msg: impl Into<String>) -> Result<T, ToolError> {
    Err(ToolError(msg.into()))
}

/// Which friction cases to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrictionChoice {
    On,
    Off,
    Both,
}

/// Everything `gpme simulate` takes.
#[derive(Clone, Debug)]
pub struct Options {
    pub model: String,
    /// `None`: both cases when the model has friction data, otherwise without friction.
    pub friction: Option<FrictionChoice>,
    pub t_end: Option<f64>,
    pub h: Option<f64>,
    pub params: Vec<(String, f64)>,
    pub stabilization: Stabilization,
    /// Coordinates whose vibration is analysed (default: psi3, else the last coordinate).
    pub vibration: Vec<String>,
    /// Start of the vibration window (default: the end of the drives' target ramps, else half
    /// the run).
    pub vibration_from: Option<f64>,
    /// Oscillations slower than this (Hz) are the task's motion, not vibration (default 10 Hz).
    pub vibration_min_frequency: f64,
    pub limits: Option<Limits>,
    /// Show a progress bar on stderr (only when it is a terminal and a run takes over 1 s).
    pub progress: bool,
}

impl Options {
    pub fn new(model: &str) -> Options {
        Options {
            model: model.to_string(),
            friction: None,
            t_end: None,
            h: None,
            params: vec![],
            stabilization: Stabilization::None,
            vibration: vec![],
            vibration_from: None,
            vibration_min_frequency: 10.0,
            limits: None,
            progress: false,
        }
    }
}

/// One case of a study, analysed.
#[derive(Debug, Clone)]
pub struct CaseResult {
    /// `friction` or `nofriction`: also the CSV's file name.
    pub key: &'static str,
    pub label: &'static str,
    pub trajectory: Trajectory,
    pub feasibility: Feasibility,
    pub vibration: Vec<Vibration>,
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
    pub tip: Option<usize>,
    pub vibration_coordinates: Vec<usize>,
    pub vibration_from: f64,
    pub vibration_min_frequency: f64,
    pub notes: Vec<String>,
}

/// Draws a bar on stderr while a long run goes on.
struct Progress<'a, R> {
    inner: &'a mut R,
    t_end: f64,
    start: Instant,
    enabled: bool,
    shown: bool,
    last: f64,
}

impl<const N: usize, const M: usize, R: Recorder<N, M>> Recorder<N, M> for Progress<'_, R> {
    fn record(&mut self, model: &dyn Model<N, M>, s: &Sample<N, M>) {
        self.inner.record(model, s);
        if !self.enabled {
            return;
        }
        let el = self.start.elapsed().as_secs_f64();
        // Only once the run has taken 0.25 s and is expected to take over a second in all.
        let expected = if s.t > 0.0 { el * self.t_end / s.t } else { 0.0 };
        if el > 0.25 && expected > 1.0 && el - self.last > 0.1 {
            let frac = (s.t / self.t_end).clamp(0.0, 1.0);
            let filled = (frac * 30.0) as usize;
            eprint!("\r  [{}{}] {:5.1}%  t = {:.3} s", "#".repeat(filled), " ".repeat(30 - filled), frac * 100.0, s.t);
            self.shown = true;
            self.last = el;
        }
    }
}

impl<R> Drop for Progress<'_, R> {
    fn drop(&mut self) {
        if self.shown {
            eprint!("\r{}\r", " ".repeat(60));
        }
    }
}

fn check_positive(name: &str, v: Option<f64>) -> Result<(), ToolError> {
    match v {
        Some(x) if !x.is_finite() || x <= 0.0 => fail(format!("--{name} must be a positive finite number, not {x}")),
        _ => Ok(()),
    }
}

/// The settable parameters, for messages.
fn param_list(info: &ModelInfo) -> String {
    if info.params.is_empty() {
        "it has none: all its constants are folded at compile time".into()
    } else {
        let names: Vec<&str> = info.params.iter().map(|p| p.name).collect();
        format!("its parameters are {} (every other constant is folded at compile time)", names.join(", "))
    }
}

fn nearest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    fn lev(a: &str, b: &str) -> usize {
        let b: Vec<char> = b.chars().collect();
        let mut prev: Vec<usize> = (0..=b.len()).collect();
        for (i, ca) in a.chars().enumerate() {
            let mut cur = vec![i + 1];
            for (j, cb) in b.iter().enumerate() {
                cur.push((prev[j] + usize::from(ca != *cb)).min(prev[j + 1] + 1).min(cur[j] + 1));
            }
            prev = cur;
        }
        prev[b.len()]
    }
    candidates
        .into_iter()
        .map(|c| (lev(name, c), c))
        .filter(|(d, c)| *d <= 1.max(name.len().min(c.len()) / 3))
        .min()
        .map(|(_, c)| c)
}

/// `, did you mean X?` for an unknown name.
pub fn did_you_mean<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    nearest(name, candidates).map(|c| format!("; did you mean `{c}`?")).unwrap_or_default()
}

fn set_params<const N: usize, const M: usize, Mo: Model<N, M>>(
    model: &mut Mo,
    params: &[(String, f64)],
) -> Result<(), ToolError> {
    let info = model.info();
    for (name, value) in params {
        if !value.is_finite() {
            return fail(format!("--param {name}: the value must be finite, not {value}"));
        }
        if model.set_param(name, *value).is_err() {
            let hint = did_you_mean(name, info.params.iter().map(|p| p.name));
            return fail(format!("`{name}` is not a parameter of {}{hint}; {}", info.name, param_list(info)));
        }
    }
    Ok(())
}

/// Runs a study of `model` (already parametrised) with `setup`.
fn run_study<const N: usize, const M: usize, Mo: Model<N, M>>(
    model: &Mo,
    setup: Setup<N>,
    opts: &Options,
) -> Result<Study, ToolError> {
    let info = model.info();
    let mut settings = Settings { stabilization: opts.stabilization, ..setup.settings };
    if let Some(h) = opts.h {
        settings.h = h;
    }
    if let Some(t) = opts.t_end {
        settings.t_end = t;
    }
    if settings.h > settings.t_end {
        return fail(format!("--h {} is longer than the run ({} s)", settings.h, settings.t_end));
    }
    if settings.t_end / settings.h > 5e7 {
        return fail(format!(
            "{} steps are too many: use a larger --h or a shorter --t-end",
            (settings.t_end / settings.h).round()
        ));
    }
    let mut notes = Vec::new();
    let choice = match (opts.friction, setup.lugre.is_some()) {
        (Some(FrictionChoice::On | FrictionChoice::Both), false) => {
            return fail(format!(
                "{} has no friction data (`friction_lugre` in its data file): use --friction off",
                info.name
            ));
        }
        (None, false) => {
            notes.push(format!("{} has no friction data: only the case without friction was run", info.name));
            FrictionChoice::Off
        }
        (None, true) => FrictionChoice::Both,
        (Some(c), _) => c,
    };
    let initial = consistent_initial_state(model, 0.0, setup.initial.q, setup.initial.qd)
        .map_err(|e| ToolError(format!("initial conditions: {e}")))?;
    let initial = gpme::runtime::State { z: setup.initial.z, ..initial };
    let vib: Vec<usize> = if opts.vibration.is_empty() {
        let c = info.coordinates.iter().position(|c| *c == "psi3").unwrap_or(N - 1);
        vec![c]
    } else {
        opts.vibration
            .iter()
            .map(|name| {
                info.coordinates.iter().position(|c| c == name).ok_or_else(|| {
                    ToolError(format!(
                        "--vibration: `{name}` is not a coordinate of {}{}",
                        info.name,
                        did_you_mean(name, info.coordinates.iter().copied())
                    ))
                })
            })
            .collect::<Result<_, _>>()?
    };
    let ramp_end = setup
        .drives
        .iter()
        .filter_map(|d| match d {
            Drive::Spring { target: Profile::Ramp { t1, .. } | Profile::CosineRamp { t1, .. }, .. } => Some(*t1),
            Drive::Spring { target: Profile::Step { at, .. }, .. } => Some(*at),
            _ => None,
        })
        .fold(None, |m: Option<f64>, t| Some(m.map_or(t, |m| m.max(t))));
    let vibration_from = opts.vibration_from.unwrap_or(match ramp_end {
        Some(t) if t < 0.9 * settings.t_end => t,
        _ => settings.t_end / 2.0,
    });
    let mut cases = Vec::new();
    let runs: &[(bool, &'static str, &'static str)] = match choice {
        FrictionChoice::On => &[(true, "friction", "with friction")],
        FrictionChoice::Off => &[(false, "nofriction", "without friction")],
        FrictionChoice::Both => &[(true, "friction", "with friction"), (false, "nofriction", "without friction")],
    };
    for &(friction, key, label) in runs {
        let problem =
            Problem { model, drives: setup.drives, friction: if friction { setup.lugre } else { None }, extra: () };
        let mut sim = Simulation::<N, M>::new(settings);
        let mut rec = VecRecorder::default();
        let start = Instant::now();
        let outcome = {
            let mut progress = Progress {
                inner: &mut rec,
                t_end: settings.t_end,
                start,
                enabled: opts.progress,
                shown: false,
                last: 0.0,
            };
            sim.run(&problem, initial, &mut progress)
        };
        let wall_ms = start.elapsed().as_secs_f64() * 1e3;
        let stopped = outcome.err().map(|e| e.to_string());
        if rec.samples.is_empty() {
            return fail(format!("{label}: {}", stopped.unwrap_or_else(|| "no samples".into())));
        }
        let summary = rec.summary();
        let trajectory = Trajectory::from_recorder(info, &rec, stopped);
        let vibration = vib
            .iter()
            .filter_map(|&j| vibration(&trajectory, j, vibration_from, opts.vibration_min_frequency))
            .collect();
        let violations = opts.limits.as_ref().map(|l| l.check(&trajectory)).unwrap_or_default();
        cases.push(CaseResult {
            key,
            label,
            feasibility: feasibility(&trajectory),
            trajectory,
            vibration,
            violations,
            max_friction_iterations: sim.max_friction_iterations,
            energy_balance_error: summary.energy_balance_error,
            wall_ms,
        });
    }
    let param = |n: &str| model.param(n);
    let (ellipse, height) =
        if info.constraints.contains(&"ellipse") { (param("a").zip(param("b")), param("z_a")) } else { (None, None) };
    Ok(Study {
        model: info.name.to_string(),
        revolute: info.joints.iter().map(|j| *j == JointKind::Revolute).collect(),
        settings,
        cases,
        ellipse,
        height,
        tip: info.tip.or(if info.points.is_empty() { None } else { Some(0) }),
        vibration_coordinates: vib,
        vibration_from,
        vibration_min_frequency: opts.vibration_min_frequency,
        notes,
    })
}

fn generated<const N: usize, const M: usize, Mo: Model<N, M> + Default>(
    name: &str,
    opts: &Options,
) -> Result<Study, ToolError> {
    let mut model = Mo::default();
    set_params(&mut model, &opts.params)?;
    let data: Value = serde_json::from_str(registry::data_json(name).expect("every compiled model has a data file"))
        .map_err(|e| ToolError(e.to_string()))?;
    let setup = setup_from_json::<N>(&data).map_err(|e| ToolError(format!("{name}.json: {e}")))?;
    run_study(&model, setup, opts)
}

/// A static description for a model read at run time (leaked once: the tool runs one model).
fn leak_info(m: &NumericModel) -> &'static ModelInfo {
    let s = |x: &str| -> &'static str { Box::leak(x.to_string().into_boxed_str()) };
    let coordinates: &'static [&'static str] =
        Box::leak(m.coordinates.iter().map(|c| s(c)).collect::<Vec<_>>().into_boxed_slice());
    let joints: &'static [JointKind] =
        Box::leak(m.chain.joints.iter().map(|j| j.kind).collect::<Vec<_>>().into_boxed_slice());
    let points = Box::leak(
        m.points
            .iter()
            .map(|p| gpme::runtime::PointInfo { name: s(&p.name), link: p.link })
            .collect::<Vec<_>>()
            .into_boxed_slice(),
    );
    let constraints: &'static [&'static str] =
        Box::leak(m.constraints.iter().map(|c| s(&c.name)).collect::<Vec<_>>().into_boxed_slice());
    let independent: &'static [usize] = Box::leak(m.independent.clone().into_boxed_slice());
    let dependent: &'static [usize] =
        Box::leak((0..m.dof()).filter(|i| !m.independent.contains(i)).collect::<Vec<_>>().into_boxed_slice());
    Box::leak(Box::new(ModelInfo {
        name: s(&m.name),
        convention: "numeric",
        coordinates,
        joints,
        params: &[],
        points,
        constraints,
        independent,
        dependent,
        tip: m.tip,
        mass_algorithm: "numeric path (Jacobians)",
        ops: &[],
        equations: "",
        equations_latex: "",
    }))
}

/// Something to do with a model file once its sizes are known.
pub trait FileJob {
    type Output;
    fn run<const N: usize, const M: usize>(&self, model: &Fixed<N, M>, data: &Value)
        -> Result<Self::Output, ToolError>;
}

struct StudyJob<'a>(&'a Options);

impl FileJob for StudyJob<'_> {
    type Output = Study;
    fn run<const N: usize, const M: usize>(&self, model: &Fixed<N, M>, data: &Value) -> Result<Study, ToolError> {
        if let Some((name, _)) = self.0.params.first() {
            return fail(format!("--param {name}: a model file has no parameters (edit the file instead)"));
        }
        let setup = setup_from_json::<N>(data).map_err(|e| ToolError(format!("{}: {e}", model.info.name)))?;
        run_study(model, setup, self.0)
    }
}

fn with_sizes<const N: usize, const M: usize, J: FileJob>(
    m: NumericModel,
    data: &Value,
    job: &J,
) -> Result<J::Output, ToolError> {
    let info = leak_info(&m);
    let fixed = Fixed::<N, M>::new(m, info).map_err(|e| ToolError(e.0))?;
    job.run(&fixed, data)
}

/// Dispatches a model file's sizes to const-generic code.
macro_rules! sizes {
    ($n:expr, $m:expr, $model:expr, $data:expr, $job:expr; $(($nn:literal, $mm:literal)),*) => {
        match ($n, $m) {
            $(($nn, $mm) => with_sizes::<$nn, $mm, _>($model, $data, $job),)*
            (n, m) => fail(format!("model files with {n} coordinates and {m} constraints are not supported (up to 7 coordinates and 3 constraints)")),
        }
    };
}

/// Loads a model file and runs `job` on it with its sizes as constants.
pub fn with_model_file<J: FileJob>(path: &str, job: &J) -> Result<J::Output, ToolError> {
    let text = std::fs::read_to_string(path).map_err(|e| ToolError(format!("cannot read model file `{path}`: {e}")))?;
    let data: Value =
        serde_json::from_str(&text).map_err(|e| ToolError(format!("model file `{path}` is not valid JSON: {e}")))?;
    let m = NumericModel::from_json(&data).map_err(|e| ToolError(format!("model file `{path}`: {e}")))?;
    let (n, c) = (m.dof(), m.constraints.len());
    sizes!(n, c, m, &data, job;
        (1, 0), (2, 0), (3, 0), (4, 0), (5, 0), (6, 0), (7, 0),
        (2, 1), (3, 1), (4, 1), (5, 1), (6, 1), (7, 1),
        (3, 2), (4, 2), (5, 2), (6, 2), (7, 2),
        (4, 3), (5, 3), (6, 3), (7, 3))
}

/// Runs the study `opts` describes.
pub fn simulate(opts: &Options) -> Result<Study, ToolError> {
    check_positive("h", opts.h)?;
    check_positive("t-end", opts.t_end)?;
    if !(opts.vibration_min_frequency.is_finite() && opts.vibration_min_frequency > 0.0) {
        return fail(format!(
            "--vibration-min-freq must be a positive frequency in Hz, not {}",
            opts.vibration_min_frequency
        ));
    }
    if let Some(t) = opts.vibration_from {
        if !t.is_finite() || t < 0.0 {
            return fail(format!("--vibration-from must be a finite time >= 0, not {t}"));
        }
    }
    let name = opts.model.as_str();
    if name.ends_with(".json") {
        return with_model_file(name, &StudyJob(opts));
    }
    match name {
        "paper_4link" => generated::<4, 2, crate::paper_4link::Model>(name, opts),
        "puma560" => generated::<6, 0, crate::puma560::Model>(name, opts),
        "planar_2r" => generated::<2, 0, crate::planar_2r::Model>(name, opts),
        "panda" => generated::<7, 0, crate::panda::Model>(name, opts),
        _ => fail(unknown_model(name)),
    }
}

/// The message for a model name that is not compiled in.
pub fn unknown_model(name: &str) -> String {
    format!(
        "unknown model `{name}`{} (`gpme list` names the models; a path ending in .json loads a model file)",
        did_you_mean(name, registry::NAMES)
    )
}

/// Whether a progress bar may be drawn.
pub fn stderr_is_terminal() -> bool {
    std::io::stderr().is_terminal()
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
            }
        }
        s
    }

    /// Writes the CSVs, figures and `report.json` into `out`: first into a staging folder inside
    /// it, then renamed into place, so a failure leaves no partial file behind.
    pub fn write(&self, out: &Path) -> Result<Vec<PathBuf>, ToolError> {
        std::fs::create_dir_all(out)
            .map_err(|e| ToolError(format!("cannot create output folder `{}`: {e}", out.display())))?;
        let staging = out.join(format!(".gpme-staging-{}", std::process::id()));
        std::fs::create_dir_all(&staging)
            .map_err(|e| ToolError(format!("cannot write into output folder `{}`: {e}", out.display())))?;
        let result = self.write_files(&staging);
        let files = match result {
            Ok(files) => files,
            Err(e) => {
                let _ = std::fs::remove_dir_all(&staging);
                return Err(e);
            }
        };
        let mut placed = Vec::new();
        for f in &files {
            let dest = out.join(f.file_name().expect("file names"));
            if let Err(e) = std::fs::rename(f, &dest) {
                let _ = std::fs::remove_dir_all(&staging);
                return fail(format!("cannot move `{}` into place: {e}", dest.display()));
            }
            placed.push(dest);
        }
        let _ = std::fs::remove_dir_all(&staging);
        Ok(placed)
    }

    fn write_files(&self, dir: &Path) -> Result<Vec<PathBuf>, ToolError> {
        let io = |p: &Path, e: std::io::Error| ToolError(format!("cannot write `{}`: {e}", p.display()));
        let mut files = Vec::new();
        for c in &self.cases {
            let path = dir.join(format!("{}.csv", c.key));
            std::fs::write(&path, csv(&c.trajectory, &self.revolute)).map_err(|e| io(&path, e))?;
            files.push(path);
        }
        let cases: Vec<(&str, &Trajectory)> = self.cases.iter().map(|c| (c.label, &c.trajectory)).collect();
        let fig = |name: &str| dir.join(name);
        let p = fig("fig3_joint_coordinates.svg");
        crate::plots::joint_coordinates(&p, &cases, &self.revolute).map_err(ToolError)?;
        files.push(p);
        if let Some(k) = self.tip {
            let p = fig("fig4_tip_path.svg");
            crate::plots::tip_path(&p, &cases, k, self.ellipse, self.height).map_err(ToolError)?;
            files.push(p);
        }
        for &j in &self.vibration_coordinates {
            let p = fig(&format!("vibration_{}.svg", self.cases[0].trajectory.coordinates[j]));
            crate::plots::vibration(&p, &cases, j, self.vibration_from, self.vibration_min_frequency, self.revolute[j])
                .map_err(ToolError)?;
            files.push(p);
        }
        let p = fig("torque_power.svg");
        crate::plots::torque_and_power(&p, &cases, &self.revolute).map_err(ToolError)?;
        files.push(p);
        let p = fig("report.json");
        let text = serde_json::to_string_pretty(&self.report()).map_err(|e| ToolError(e.to_string()))?;
        std::fs::write(&p, text + "\n").map_err(|e| io(&p, e))?;
        files.push(p);
        Ok(files)
    }
}

/// Every recorded quantity at every step, one header row of plain names.
pub fn csv(tr: &Trajectory, revolute: &[bool]) -> String {
    let cols = tr.columns(revolute);
    let mut s = String::with_capacity(tr.len() * cols.len() * 14);
    s.push_str(&cols.iter().map(|c| c.0.as_str()).collect::<Vec<_>>().join(","));
    s.push('\n');
    for i in 0..tr.len() {
        for (k, c) in cols.iter().enumerate() {
            if k > 0 {
                s.push(',');
            }
            s.push_str(&format!("{:e}", c.2[i]));
        }
        s.push('\n');
    }
    s
}
