//! The paper's simulation study (its section 3) on `paper_4link`, with every setting taken from
//! `models/data/paper_4link.json`: +20 Nm on psi1, the flexible drive `s (psi3a(t) - psi3)` with
//! `s = 1e4 Nm/rad` and a cosine ramp of psi3a from 0 to 90 deg over 0.5 s, LuGre friction of
//! Table 1 with the assumed joint diameters, RK4 with `h = 1e-4 s` for 1 s, no stabilisation.

use gpme::runtime::numeric::{Fixed, NumericModel};
use gpme::runtime::simulate::Settings;
use gpme::runtime::{Drive, LuGre, Model, Problem, Profile, SimError, Simulation, State, VecRecorder};
use serde_json::Value;

use crate::paper_4link;

/// A study's settings as read from a model's data file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setup<const N: usize> {
    pub drives: [Drive; N],
    /// LuGre parameters, when the data file has them (`friction_lugre`).
    pub lugre: Option<[LuGre; N]>,
    pub initial: State<N>,
    pub settings: Settings,
}

/// The paper's setup: friction data are always present.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperSetup {
    pub drives: [Drive; 4],
    pub lugre: [LuGre; 4],
    pub initial: State<4>,
    pub settings: Settings,
}

/// An entry of a data file that is missing or malformed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SetupError(pub String);

impl std::fmt::Display for SetupError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.0)
    }
}

impl std::error::Error for SetupError {}

fn num(v: &Value, path: &str) -> Result<f64, SetupError> {
    let mut x = v;
    for key in path.split('.') {
        x = match key.parse::<usize>() {
            Ok(i) => x.get(i),
            Err(_) => x.get(key),
        }
        .ok_or_else(|| SetupError(format!("missing `{path}`")))?;
    }
    x.as_f64().filter(|x| x.is_finite()).ok_or_else(|| SetupError(format!("`{path}` is not a finite number")))
}

fn array<const N: usize>(v: &Value, path: &str) -> Result<[f64; N], SetupError> {
    let mut out = [0.0; N];
    for (j, o) in out.iter_mut().enumerate() {
        *o = num(v, &format!("{path}.{j}"))?;
    }
    Ok(out)
}

/// An array that may be absent (then zeros), but not malformed.
fn optional_array<const N: usize>(v: &Value, path: &str) -> Result<[f64; N], SetupError> {
    let mut x = v;
    for key in path.split('.') {
        match x.get(key) {
            Some(y) => x = y,
            None => return Ok([0.0; N]),
        }
    }
    array(v, path)
}

fn profile(t: &Value, path: &str) -> Result<Profile, SetupError> {
    let n = |k: &str| num(t, k).map_err(|e| SetupError(format!("{path}.{}", e.0.trim_start_matches("missing "))));
    Ok(match t["profile"].as_str() {
        Some("cosine_ramp") => {
            Profile::CosineRamp { from: n("from_rad")?, to: n("to_rad")?, t0: n("t_start_s")?, t1: n("t_end_s")? }
        }
        Some("ramp") => {
            Profile::Ramp { from: n("from_rad")?, to: n("to_rad")?, t0: n("t_start_s")?, t1: n("t_end_s")? }
        }
        Some("step") => Profile::Step { from: n("from_rad")?, to: n("to_rad")?, at: n("t_start_s")? },
        Some("constant") => Profile::Constant(n("value")?),
        other => {
            return Err(SetupError(format!(
                "{path}.profile: `{}` is not one of cosine_ramp, ramp, step, constant",
                other.unwrap_or("(missing)")
            )))
        }
    })
}

/// Reads drives, friction, initial state and integration settings from a model's data file
/// (the schema of `models/data/*.json`); absent sections mean no drives, no friction, rest at
/// `q = 0` and the paper's integration settings.
pub fn setup_from_json<const N: usize>(v: &Value) -> Result<Setup<N>, SetupError> {
    let mut drives = [Drive::None; N];
    if let Some(d) = v.get("drives").and_then(Value::as_object) {
        for (key, dv) in d {
            let j: usize = key
                .strip_prefix("joint")
                .and_then(|k| k.parse().ok())
                .filter(|j| (1..=N).contains(j))
                .ok_or_else(|| SetupError(format!("drives.{key}: expected `joint1` to `joint{N}`")))?;
            let path = format!("drives.{key}");
            drives[j - 1] = match dv.get("kind").and_then(Value::as_str) {
                Some("constant") => Drive::Constant(
                    num(dv, "torque_Nm")
                        .or_else(|_| num(dv, "force_N"))
                        .map_err(|_| SetupError(format!("{path}: a constant drive needs `torque_Nm` or `force_N`")))?,
                ),
                Some("spring") => Drive::Spring {
                    stiffness: num(dv, "stiffness_Nm_per_rad")
                        .or_else(|_| num(dv, "stiffness_N_per_m"))
                        .map_err(|_| SetupError(format!("{path}: a spring drive needs `stiffness_Nm_per_rad`")))?,
                    damping: dv.get("damping").and_then(Value::as_f64).unwrap_or(0.0),
                    target: profile(&dv["target"], &format!("{path}.target"))?,
                },
                other => {
                    return Err(SetupError(format!(
                        "{path}.kind: `{}` is neither `constant` nor `spring`",
                        other.unwrap_or("(missing)")
                    )))
                }
            };
        }
    }
    let lugre = match v.get("friction_lugre") {
        None => None,
        Some(f) => {
            let p = |k: &str| {
                array::<N>(f, k)
                    .map_err(|e| SetupError(format!("friction_lugre.{}", e.0.trim_start_matches("missing "))))
            };
            let (mu_s, mu_k, s0, s1, s2, vs) =
                (p("mu_s")?, p("mu_k")?, p("sigma0")?, p("sigma1")?, p("sigma2")?, p("stribeck_velocity")?);
            let mut l = [LuGre {
                mu_s: 0.0,
                mu_k: 0.0,
                sigma0: 0.0,
                sigma1: 0.0,
                sigma2: 0.0,
                stribeck_velocity: 1.0,
                lever: 1.0,
            }; N];
            for j in 0..N {
                if !(vs[j] > 0.0 && mu_k[j] > 0.0 && mu_s[j] > 0.0) {
                    return Err(SetupError(format!(
                        "friction_lugre: joint {}: mu_s, mu_k and the Stribeck velocity must be positive",
                        j + 1
                    )));
                }
                // Revolute joints carry a diameter (torque = mu f_n d / 2); prismatic ones null.
                let lever = match f["joint_diameter_m"].get(j).and_then(Value::as_f64) {
                    Some(d) => d / 2.0,
                    None => 1.0,
                };
                l[j] = LuGre {
                    mu_s: mu_s[j],
                    mu_k: mu_k[j],
                    sigma0: s0[j],
                    sigma1: s1[j],
                    sigma2: s2[j],
                    stribeck_velocity: vs[j],
                    lever,
                };
            }
            Some(l)
        }
    };
    let initial = State {
        t: 0.0,
        q: optional_array(v, "initial.q")?,
        qd: optional_array(v, "initial.qd")?,
        z: optional_array(v, "initial.lugre_z")?,
    };
    let mut settings = Settings::default();
    if let Ok(h) = num(v, "integration.h_s") {
        settings.h = h;
    }
    if let Ok(t) = num(v, "integration.t_end_s") {
        settings.t_end = t;
    }
    Ok(Setup { drives, lugre, initial, settings })
}

/// Reads the study's settings from `models/data/paper_4link.json`.
pub fn paper_setup() -> Result<PaperSetup, SetupError> {
    let v: Value =
        serde_json::from_str(include_str!("../data/paper_4link.json")).map_err(|e| SetupError(e.to_string()))?;
    let s = setup_from_json::<4>(&v).map_err(|e| SetupError(format!("paper_4link.json: {e}")))?;
    let lugre = s.lugre.ok_or_else(|| SetupError("paper_4link.json: missing `friction_lugre`".into()))?;
    Ok(PaperSetup { drives: s.drives, lugre, initial: s.initial, settings: s.settings })
}

/// One case of the study.
#[derive(Debug)]
pub struct Case {
    pub friction: bool,
    pub recorder: VecRecorder<4, 2>,
    /// The final state, or why the run stopped (the recorder keeps what came before).
    pub outcome: Result<State<4>, SimError<4>>,
    pub max_friction_iterations: usize,
}

/// Runs one case of the paper's study with `settings` (start from [`paper_setup`]'s) on any
/// implementation of the model: the generated one, or the numeric path
/// ([`numeric_paper_model`]).
pub fn run_case<Mo: Model<4, 2>>(model: &Mo, setup: &PaperSetup, settings: Settings, friction: bool) -> Case {
    let problem = Problem { model, drives: setup.drives, friction: friction.then_some(setup.lugre), extra: () };
    let mut sim = Simulation::<4, 2>::new(settings);
    let mut recorder = VecRecorder::default();
    let outcome = sim.run(&problem, setup.initial, &mut recorder);
    Case { friction, recorder, outcome, max_friction_iterations: sim.max_friction_iterations }
}

/// The paper's study: both cases, with and without friction, with the data file's settings.
pub fn paper_study() -> Result<[Case; 2], SetupError> {
    let setup = paper_setup()?;
    let model = paper_4link::Model::default();
    Ok([run_case(&model, &setup, setup.settings, false), run_case(&model, &setup, setup.settings, true)])
}

/// The paper's model on the numeric path, from the same data file.
pub fn numeric_paper_model() -> Fixed<4, 2> {
    let m = NumericModel::from_json_str(include_str!("../data/paper_4link.json")).expect("the shipped data file loads");
    Fixed::new(m, &paper_4link::INFO).expect("4 coordinates, 2 constraints")
}
