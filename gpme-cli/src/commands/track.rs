//! `gpme track`: a controller on the nominal model tracks the model's reference run on a plant
//! that differs from it. The reference is the model's own study without friction (what the
//! controller's model knows); the plant is the same robot on the numeric path, unconstrained
//! (the controller supplies every joint's torque), with its own inertia (a payload on the last
//! link, scaled link masses) and, optionally, LuGre friction the controller does not model. The
//! controller runs at a fixed rate with sample-and-hold, on measurements with optional noise.

use gpme::runtime::control::{
    ComputedTorque, Controller, FeedForwardPd, Gains, OpenLoop, ReferencePoint, Sampled, SlotineLi,
};
use gpme::runtime::numeric::{Fixed, NumericModel};
use gpme::runtime::{consistent_initial_state, Model, Problem, Settings, Simulation, State, VecRecorder};
use nalgebra::{Matrix3, Vector3};

use crate::limits::Limits;
use crate::model_file::ModelFile;
use crate::names::did_you_mean;
use crate::rng::Rng;
use crate::select::{self, Job, Source};
use crate::tracking::{Tick, Tracking};
use crate::{fail, ToolError};

/// The control laws, by their command-line names.
pub const LAWS: [&str; 4] = ["open_loop", "ff_pd", "computed_torque", "slotine_li"];

/// The plant's differences from the model, by their `--plant-param` names.
pub const PLANT_PARAMS: [(&str, &str); 4] = [
    ("payload", "kg: a point mass at the tip (the last link's origin when the tip is elsewhere)"),
    ("mass_scale", "-: every link's mass and inertia times this"),
    ("friction", "0 or 1: LuGre friction of the data file in the plant (the controller has none)"),
    ("flexible_drive", "0 or 1: joints with a spring drive in the data file get their torque through it"),
];

/// Everything `gpme track` takes.
#[derive(Clone, Debug)]
pub struct TrackOptions {
    pub model: String,
    pub law: String,
    pub plant: Vec<(String, f64)>,
    /// Controller rate (Hz); 0: evaluated at every stage of the plant's integration.
    pub rate: f64,
    /// Standard deviation of the noise on measured q (rad or m); on qd it is 100 times that per s.
    pub noise: f64,
    /// Closed-loop natural frequency (Hz) and damping ratio of every joint.
    pub hz: f64,
    pub zeta: f64,
    pub limits: Option<Limits>,
    pub seed: u64,
}

impl TrackOptions {
    pub fn new(model: &str, law: &str) -> TrackOptions {
        TrackOptions {
            model: model.into(),
            law: law.into(),
            plant: vec![],
            rate: 1000.0,
            noise: 0.0,
            hz: 5.0,
            zeta: 1.0,
            limits: None,
            seed: 1,
        }
    }
}

fn check(o: &TrackOptions) -> Result<(), ToolError> {
    if !LAWS.contains(&o.law.as_str()) {
        return fail(format!(
            "--controller: `{}` is not a law{}; the laws are {}",
            o.law,
            did_you_mean(&o.law, LAWS),
            LAWS.join(", ")
        ));
    }
    for (name, v) in &o.plant {
        if !PLANT_PARAMS.iter().any(|(n, _)| n == name) {
            let names: Vec<&str> = PLANT_PARAMS.iter().map(|p| p.0).collect();
            return fail(format!(
                "--plant-param {name}: not a plant parameter{}; they are {}",
                did_you_mean(name, names.iter().copied()),
                names.join(", ")
            ));
        }
        let ok = match name.as_str() {
            "payload" => v.is_finite() && *v >= 0.0,
            "mass_scale" => v.is_finite() && *v > 0.0,
            _ => *v == 0.0 || *v == 1.0, // friction, flexible_drive
        };
        if !ok {
            return fail(format!("--plant-param {name}={v}: {}", PLANT_PARAMS.iter().find(|p| p.0 == name).unwrap().1));
        }
    }
    if o.rate == 0.0 && o.noise > 0.0 {
        return fail("--noise needs a controller rate: --rate 0 (continuous) measures the plant exactly");
    }
    for (flag, v, positive) in [("--rate", o.rate, false), ("--noise", o.noise, false), ("--hz", o.hz, true)] {
        if !(v.is_finite() && (v > 0.0 || (!positive && v == 0.0))) {
            return fail(format!(
                "{flag} must be a {} finite number, not {v}",
                if positive { "positive" } else { "non-negative" }
            ));
        }
    }
    if !(o.zeta.is_finite() && o.zeta > 0.0) {
        return fail(format!("--zeta must be a positive finite number, not {}", o.zeta));
    }
    Ok(())
}

/// Runs the reference, then the closed loop.
pub fn track(o: &TrackOptions) -> Result<Tracking, ToolError> {
    check(o)?;
    let numeric = select::numeric_model(&o.model)?;
    select::run(&o.model, TrackJob { o, numeric })
}

struct TrackJob<'a> {
    o: &'a TrackOptions,
    numeric: NumericModel,
}

fn param(o: &TrackOptions, name: &str, default: f64) -> f64 {
    o.plant.iter().rev().find(|(n, _)| n == name).map_or(default, |p| p.1)
}

/// The plant: the model's chain on the numeric path without its constraints, with the plant's
/// own inertia.
fn plant_model(mut m: NumericModel, o: &TrackOptions) -> NumericModel {
    let scale = param(o, "mass_scale", 1.0);
    for j in &mut m.chain.joints {
        j.mass *= scale;
        j.inertia *= scale;
    }
    let payload = param(o, "payload", 0.0);
    let last = m.chain.joints.len() - 1;
    if payload > 0.0 {
        let at = match m.tip.map(|k| &m.points[k]) {
            Some(p) if p.link == last => p.position,
            _ => Vector3::zeros(),
        };
        let j = &mut m.chain.joints[last];
        let mass = j.mass + payload;
        let com = (j.com * j.mass + at * payload) / mass;
        // Parallel axes: both bodies' inertia about the new centre of mass.
        let shift = |d: Vector3<f64>, m: f64| (Matrix3::identity() * d.dot(&d) - d * d.transpose()) * m;
        j.inertia += shift(j.com - com, j.mass) + shift(at - com, payload);
        (j.mass, j.com) = (mass, com);
    }
    m.constraints.clear();
    m.independent = (0..m.dof()).collect();
    m.time_law = None;
    m.name = format!("{} (plant)", m.name);
    m
}

impl Job for TrackJob<'_> {
    type Output = Tracking;
    fn run<const N: usize, const M: usize, Mo: Model<N, M>>(
        self,
        model: Mo,
        file: &ModelFile,
        _: Source,
    ) -> Result<Tracking, ToolError> {
        let o = self.o;
        let info = model.info();
        let setup = file.setup::<N>().map_err(|e| ToolError(format!("{}: {e}", info.name)))?;
        // The reference: the model's study without friction, every step recorded.
        let start = consistent_initial_state(&model, 0.0, setup.initial.q, setup.initial.qd)
            .map_err(|e| ToolError(format!("initial conditions: {e}")))?;
        let problem = Problem { model: &model, drives: setup.drives, friction: None, extra: () };
        let mut rec = VecRecorder::default();
        Simulation::<N, M>::new(setup.settings)
            .run(&problem, start, &mut rec)
            .map_err(|e| ToolError(format!("the reference run of {} failed: {e}", info.name)))?;
        let samples: Vec<ReferencePoint<N>> = rec
            .samples
            .iter()
            .map(|s| ReferencePoint { t: s.t, q: s.q, qd: s.qd, qdd: s.qdd, tau: s.required })
            .collect();
        let reference = Sampled::new(&samples).map_err(|e| ToolError(format!("the reference run: {e}")))?;
        let plant = plant_model(self.numeric, o);
        let plant_info = select::static_info(&plant, &file.ranges());
        let plant = Fixed::<N, 0>::new(plant, plant_info).map_err(|e| ToolError(e.0))?;
        let friction = if param(o, "friction", 0.0) == 1.0 {
            Some(setup.lugre.ok_or_else(|| {
                ToolError(format!("--plant-param friction=1: {} has no friction data (`friction_lugre`)", info.name))
            })?)
        } else {
            None
        };
        // A flexible drive: the controller commands the spring's far end (a motor position held
        // over the tick) so that the spring would give its torque at the measured state; between
        // ticks the spring's torque follows the link.
        let mut springs = [None; N];
        if param(o, "flexible_drive", 0.0) == 1.0 {
            for (j, d) in setup.drives.iter().enumerate() {
                if let gpme::runtime::Drive::Spring { stiffness, damping, .. } = *d {
                    springs[j] = Some((stiffness, damping));
                }
            }
            if springs.iter().all(Option::is_none) {
                return fail(format!(
                    "--plant-param flexible_drive=1: {} has no spring drive in its data file",
                    info.name
                ));
            }
        }
        let gains = Gains::<N>::uniform(o.hz, o.zeta);
        let plant = Plant { model: &plant, friction, springs };
        let run = |c: &dyn Controller<N>| closed_loop(&model, &plant, reference, setup.settings, o, c);
        let ticks = match o.law.as_str() {
            "open_loop" => run(&OpenLoop { reference }),
            "ff_pd" => run(&FeedForwardPd::new(reference, &gains, &model)),
            "computed_torque" => run(&ComputedTorque::new(&model, reference, &gains)),
            _ => {
                let c = SlotineLi::new(&model, reference, &gains).map_err(|e| {
                    ToolError(format!(
                        "--zeta {}: Slotine-Li needs a damping ratio of at least 1 (two real rates)",
                        e.zeta
                    ))
                })?;
                run(&c)
            }
        }?;
        Ok(Tracking::new(o, info, ticks))
    }
}

/// The plant: its model, its friction, and per joint the spring `(stiffness, damping)` its
/// torque goes through, if any.
struct Plant<'a, const N: usize> {
    model: &'a Fixed<N, 0>,
    friction: Option<[gpme::runtime::LuGre; N]>,
    springs: [Option<(f64, f64)>; N],
}

/// `--rate 0`: the controller evaluated at every stage of the plant's integration (an ideal
/// continuous controller, no noise; a flexible drive then delivers the torque exactly), the run
/// recorded every 1 ms.
fn continuous<const N: usize, const M: usize, Mo: Model<N, M>>(
    model: &Mo,
    plant: &Plant<N>,
    reference: Sampled<'_, N>,
    settings: Settings,
    controller: &dyn Controller<N>,
) -> Result<Vec<Tick<N>>, ToolError> {
    let every = ((1e-3 / settings.h).round() as usize).max(1);
    let steps = ((reference.end() - reference.start()) / settings.h).round() as usize;
    let force = |t: f64, q: &[f64; N], qd: &[f64; N], f: &mut [f64; N]| {
        let tau = controller.torque(t, q, qd);
        for j in 0..N {
            f[j] += tau[j];
        }
    };
    let problem = Problem {
        model: plant.model,
        drives: [gpme::runtime::Drive::Constant(0.0); N],
        friction: plant.friction,
        extra: force,
    };
    let mut sim = Simulation::<N, 0>::new(settings);
    let first = gpme::runtime::control::Reference::at(&reference, reference.start());
    let mut s = State { t: first.t, q: first.q, qd: first.qd, z: [0.0; N] };
    let mut out = Vec::with_capacity(steps / every + 1);
    for k in 0..=steps {
        if k % every == 0 || k == steps {
            let r = gpme::runtime::control::Reference::at(&reference, s.t);
            out.push(Tick::new(model, s.t, &r, &s, controller.torque(s.t, &s.q, &s.qd)));
        }
        if k == steps {
            break;
        }
        let (next, _) =
            sim.step(&problem, &s).map_err(|e| ToolError(format!("the plant stopped at t = {} s: {e}", s.t)))?;
        s = State { t: first.t + (k + 1) as f64 * settings.h, ..next };
    }
    Ok(out)
}

/// Gaussian noise by Box-Muller.
fn gaussian(rng: &mut Rng) -> f64 {
    let u = rng.uniform(f64::MIN_POSITIVE, 1.0);
    let v = rng.uniform(0.0, 1.0);
    (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
}

/// The loop: every `1 / rate` s the controller reads the (noisy) plant state and its torque is
/// held until the next tick while the plant is integrated with steps of at most the data file's
/// `h`, a whole number of them per tick.
fn closed_loop<const N: usize, const M: usize, Mo: Model<N, M>>(
    model: &Mo,
    plant: &Plant<N>,
    reference: Sampled<'_, N>,
    settings: Settings,
    o: &TrackOptions,
    controller: &dyn Controller<N>,
) -> Result<Vec<Tick<N>>, ToolError> {
    if o.rate == 0.0 {
        return continuous(model, plant, reference, settings, controller);
    }
    if o.rate * settings.h > 1.0 + 1e-9 {
        return fail(format!(
            "--rate {}: at most {} Hz, one tick per step of the plant (h = {} s); --rate 0 runs the controller continuously",
            o.rate,
            1.0 / settings.h,
            settings.h
        ));
    }
    let period = 1.0 / o.rate;
    // The plant steps at most the data file's h, a whole number of steps a tick.
    let sub = ((period / settings.h).round() as usize).max(1);
    let h = period / sub as f64;
    let t_end = reference.end();
    // Ticks inside the reference only: a tick past its end would track a frozen reference.
    let ticks = (t_end / period + 1e-9).floor() as usize;
    let mut sim = Simulation::<N, 0>::new(Settings { h, ..settings });
    let first = gpme::runtime::control::Reference::at(&reference, reference.start());
    let mut s = State { t: 0.0, q: first.q, qd: first.qd, z: [0.0; N] };
    let mut rng = Rng::new(o.seed);
    let mut out = Vec::with_capacity(ticks + 1);
    for k in 0..=ticks {
        let t = k as f64 * period;
        let (mut q, mut qd) = (s.q, s.qd);
        if o.noise > 0.0 {
            for j in 0..N {
                q[j] += o.noise * gaussian(&mut rng);
                qd[j] += 100.0 * o.noise * gaussian(&mut rng);
            }
        }
        let tau = controller.torque(t, &q, &qd);
        let r = gpme::runtime::control::Reference::at(&reference, t);
        out.push(Tick::new(model, t, &r, &s, tau));
        if k == ticks {
            break;
        }
        // The spring's far end, held: where it gives `tau` at the measured state.
        let mut end = [0.0; N];
        for j in 0..N {
            if let Some((k, c)) = plant.springs[j] {
                end[j] = q[j] + (tau[j] + c * qd[j]) / k;
            }
        }
        let springs = plant.springs;
        let held = move |_: f64, q: &[f64; N], qd: &[f64; N], f: &mut [f64; N]| {
            for j in 0..N {
                f[j] += match springs[j] {
                    Some((k, c)) => k * (end[j] - q[j]) - c * qd[j],
                    None => tau[j],
                };
            }
        };
        let problem = Problem {
            model: plant.model,
            drives: [gpme::runtime::Drive::Constant(0.0); N],
            friction: plant.friction,
            extra: held,
        };
        for _ in 0..sub {
            let (next, _) =
                sim.step(&problem, &s).map_err(|e| ToolError(format!("the plant stopped at t = {} s: {e}", s.t)))?;
            s = next;
        }
        s.t = (k + 1) as f64 * period;
        if !s.q.iter().chain(&s.qd).all(|x| x.is_finite()) {
            return fail(format!("the plant's state is not finite at t = {} s: the loop is unstable", s.t));
        }
    }
    Ok(out)
}
