//! `gpme simulate` and `gpme check`: set the model up from its data file, run the friction
//! cases, analyse them, and (for `check`) judge them against limits.

use std::io::IsTerminal;
use std::time::Instant;

use gpme::runtime::{
    consistent_initial_state, Drive, JointKind, Model, ModelInfo, Problem, Profile, Simulation, Stabilization,
    VecRecorder,
};
use gpme::runtime::{Settings, TimeLaw};
use rayon::prelude::*;

use super::progress::{Bar, Progress};
use crate::analysis::{feasibility, vibration};
use crate::limits::{Limits, Violation};
use crate::model_file::{FrictionChoice, ModelFile, Setup};
use crate::names::did_you_mean;
use crate::report::{CaseResult, Study};
use crate::select::{self, Job, Source};
use crate::time_law;
use crate::trajectory::Trajectory;
use crate::{fail, ToolError};

/// Everything `gpme simulate` takes.
#[derive(Clone, Debug)]
pub struct Options {
    pub model: String,
    /// `None`: the data file's `integration.cases`, else both cases when the model has friction
    /// data, otherwise without friction.
    pub friction: Option<FrictionChoice>,
    pub t_end: Option<f64>,
    pub h: Option<f64>,
    pub params: Vec<(String, f64)>,
    /// `--time-law KIND`: the law of a timed model's patterns, applied before `params`.
    pub time_law: Option<String>,
    /// `None`: the data file's (`integration.stabilisation`), else none.
    pub stabilization: Option<Stabilization>,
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
    /// Run LuGre with each joint's mu_s and mu_k exchanged (`--lugre-mu swapped`).
    pub swap_mu: bool,
    /// Compute the linearised modes along the path (a sweep, which keeps no figure, skips them).
    pub modes: bool,
}

impl Options {
    pub fn new(model: &str) -> Options {
        Options {
            model: model.to_string(),
            friction: None,
            t_end: None,
            h: None,
            params: vec![],
            time_law: None,
            stabilization: None,
            vibration: vec![],
            vibration_from: None,
            vibration_min_frequency: 10.0,
            limits: None,
            progress: false,
            swap_mu: false,
            modes: true,
        }
    }
}

fn check_positive(name: &str, v: Option<f64>) -> Result<(), ToolError> {
    match v {
        Some(x) if !x.is_finite() || x <= 0.0 => fail(format!("--{name} must be a positive finite number, not {x}")),
        _ => Ok(()),
    }
}

/// The settable parameters, for messages: the declared ones and the time law's numbers.
fn param_list(info: &ModelInfo, law: Option<TimeLaw>) -> String {
    let mut parts = Vec::new();
    if !info.params.is_empty() {
        parts.push(info.params.iter().map(|p| p.name).collect::<Vec<_>>().join(", "));
    }
    if let Some(law) = law {
        parts.push(format!("its time law's {}", law.param_names().join(", ")));
    }
    if parts.is_empty() {
        "it has none: all its constants are folded at compile time".into()
    } else {
        format!("its parameters are {} (every other constant is folded at compile time)", parts.join(" and "))
    }
}

/// `--time-law`, then every `--param` (a time law's numbers go to the law, the rest to the
/// model; a model file has only its law's), then the law is checked as a whole.
pub(crate) fn set_params<const N: usize, const M: usize, Mo: Model<N, M>>(
    model: &mut Mo,
    opts: &Options,
    source: Source,
) -> Result<Option<TimeLaw>, ToolError> {
    let info = model.info();
    if let Some(kind) = &opts.time_law {
        time_law::choose(model, kind)?;
    }
    let compiled = matches!(source, Source::Compiled(_));
    for (name, value) in &opts.params {
        if !value.is_finite() {
            return fail(format!("--param {name}: the value must be finite, not {value}"));
        }
        let set = if time_law::has_param(model, name) {
            time_law::set_param(model, name, *value)
        } else {
            compiled && model.set_param(name, *value).is_ok()
        };
        if set {
            continue;
        }
        let law = model.time_law();
        let laws = law.iter().flat_map(|l| l.param_names().iter().copied());
        return match (compiled, law) {
            (false, None) => fail(format!("--param {name}: a model file has no parameters (edit the file instead)")),
            (false, Some(law)) => fail(format!(
                "--param {name}: a model file's only parameters are its time law's {}{} (edit the file for the rest)",
                law.param_names().join(", "),
                did_you_mean(name, laws)
            )),
            (true, _) => {
                let hint = did_you_mean(name, info.params.iter().map(|p| p.name).chain(laws));
                fail(format!("`{name}` is not a parameter of {}{hint}; {}", info.name, param_list(info, law)))
            }
        };
    }
    time_law::validate(model, &opts.params)
}

/// Runs a study of `model` (already parametrised) with `setup`.
fn run_study<const N: usize, const M: usize, Mo: Model<N, M>>(
    model: &Mo,
    setup: Setup<N>,
    opts: &Options,
) -> Result<Study, ToolError> {
    let info = model.info();
    let mut settings =
        Settings { stabilization: opts.stabilization.unwrap_or(setup.settings.stabilization), ..setup.settings };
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
    let choice = match (opts.friction.or(setup.cases), setup.lugre.is_some()) {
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
    let mut setup = setup;
    if let (true, Some(lugre)) = (opts.swap_mu, setup.lugre.as_mut()) {
        for l in lugre {
            std::mem::swap(&mut l.mu_s, &mut l.mu_k);
        }
        notes.push("LuGre's mu_s and mu_k are swapped (--lugre-mu swapped)".into());
    }
    let initial = consistent_initial_state(model, 0.0, setup.initial.q, setup.initial.qd)
        .map_err(|e| ToolError(format!("initial conditions: {e}")))?;
    let initial = gpme::runtime::State { z: setup.initial.z, ..initial };
    let vib = vibration_coordinates(info, &opts.vibration)?;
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
    let runs: &[(bool, &'static str, &'static str)] = match choice {
        FrictionChoice::On => &[(true, "friction", "with friction")],
        FrictionChoice::Off => &[(false, "nofriction", "without friction")],
        FrictionChoice::Both => &[(true, "friction", "with friction"), (false, "nofriction", "without friction")],
    };
    // The cases are independent: each on its own thread (a study is two of them, the machine
    // this was written on has two cores), one progress bar for both.
    let bar = Bar::new(runs.len(), settings.t_end, opts.progress);
    let run_case = |index: usize, &(friction, key, label): &(bool, &'static str, &'static str)| {
        let problem =
            Problem { model, drives: setup.drives, friction: if friction { setup.lugre } else { None }, extra: () };
        let mut sim = Simulation::<N, M>::new(settings);
        let mut rec = VecRecorder::default();
        let start = Instant::now();
        let outcome = sim.run(&problem, initial, &mut Progress { inner: &mut rec, bar: &bar, case: index });
        bar.finish(index);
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
        let (from, min_f) = (vibration_from, opts.vibration_min_frequency);
        let friction = problem.friction.as_ref();
        let modes = if opts.modes {
            crate::modes::along_path(model, &setup.drives, friction, &trajectory, &vib, from, min_f)
        } else {
            None
        };
        let mut violations = travel_violations(info, &trajectory, opts.limits.as_ref());
        violations.extend(opts.limits.as_ref().map(|l| l.check(&trajectory)).unwrap_or_default());
        Ok(CaseResult {
            key,
            label,
            feasibility: feasibility(&trajectory),
            trajectory,
            vibration,
            modes,
            violations,
            max_friction_iterations: sim.max_friction_iterations,
            energy_balance_error: summary.energy_balance_error,
            wall_ms,
        })
    };
    // Collected in order first, so that of two failing cases the first declared is reported.
    let cases: Vec<_> = runs.par_iter().enumerate().map(|(i, run)| run_case(i, run)).collect();
    drop(bar);
    let cases = cases.into_iter().collect::<Result<Vec<_>, _>>()?;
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
        time_law: model.time_law(),
        tip: info.tip.or(if info.points.is_empty() { None } else { Some(0) }),
        vibration_coordinates: vib,
        vibration_from,
        vibration_min_frequency: opts.vibration_min_frequency,
        notes,
    })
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
    if let Some(kind) = &opts.time_law {
        time_law::check_kind(kind)?;
    }
    select::run(&opts.model, StudyJob(opts))
}

/// A study as a [`Job`] (the tests run it on models of their own).
pub(crate) struct StudyJob<'a>(pub(crate) &'a Options);

impl Job for StudyJob<'_> {
    type Output = Study;
    fn run<const N: usize, const M: usize, Mo: Model<N, M>>(
        self,
        mut model: Mo,
        file: &ModelFile,
        source: Source,
    ) -> Result<Study, ToolError> {
        set_params(&mut model, self.0, source)?;
        let setup = file.setup::<N>().map_err(|e| ToolError(format!("{}: {e}", model.info().name)))?;
        run_study(&model, setup, self.0)
    }
}

/// The coordinates whose vibration is analysed: those named (each once), else psi3, else the
/// last coordinate.
pub fn vibration_coordinates(info: &ModelInfo, names: &[String]) -> Result<Vec<usize>, ToolError> {
    if names.is_empty() {
        return Ok(vec![info.coordinates.iter().position(|c| *c == "psi3").unwrap_or(info.coordinates.len() - 1)]);
    }
    let vib = names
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
        .collect::<Result<Vec<usize>, _>>()?;
    if let Some(k) = (1..vib.len()).find(|&k| vib[..k].contains(&vib[k])) {
        return fail(format!("--vibration {} is given twice: name each coordinate once", names[k]));
    }
    Ok(vib)
}

/// Each joint that leaves the travel its model declares, unless the limits file sets the
/// joint's `position` itself (then [`Limits::check`] reports it).
fn travel_violations(info: &ModelInfo, tr: &Trajectory, limits: Option<&Limits>) -> Vec<Violation> {
    info.ranges
        .iter()
        .enumerate()
        .filter_map(|(j, r)| {
            let own = limits.and_then(|l| l.joints.get(info.coordinates[j])).is_some_and(|l| l.position.is_some());
            if own {
                return None;
            }
            crate::limits::travel(tr, j, (*r)?)
        })
        .collect()
}

/// What `gpme check` prints for a study, and whether a limit was exceeded (or a run stopped).
pub fn check_report(s: &Study) -> (String, bool) {
    let mut text = String::new();
    let mut exceeded = false;
    for c in &s.cases {
        for v in &c.violations {
            exceeded = true;
            text += &format!(
                "{}: {} exceeds {} by {:.6} (peak {:.6}), first at t = {:.4} s\n",
                c.label, v.what, v.limit, v.excess, v.peak, v.first_at
            );
        }
        if let Some(why) = &c.trajectory.stopped {
            exceeded = true;
            text += &format!("{}: the run stopped early: {why}\n", c.label);
        }
    }
    if !exceeded {
        text += &format!("{}: every limit holds ({} case(s))\n", s.model, s.cases.len());
    }
    (text, exceeded)
}

/// Whether a progress bar may be drawn.
pub fn stderr_is_terminal() -> bool {
    std::io::stderr().is_terminal()
}
