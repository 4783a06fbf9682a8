//! The paper's simulation study (its section 3) on `paper_4link`, with every setting taken from
//! `models/data/paper_4link.json`: +20 Nm on psi1, the flexible drive `s (psi3a(t) - psi3)` with
//! `s = 1e4 Nm/rad` and a cosine ramp of psi3a from 0 to 90 deg over 0.5 s, LuGre friction of
//! Table 1 with the assumed joint diameters, RK4 with `h = 1e-4 s` for 1 s, no stabilisation.

use gpme::runtime::numeric::{Fixed, NumericModel};
use gpme::runtime::simulate::Settings;
use gpme::runtime::{Drive, LuGre, Model, Problem, Profile, SimError, Simulation, State, VecRecorder};
use serde_json::Value;

use crate::paper_4link;

/// The study's settings as read from the model's data file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperSetup {
    pub drives: [Drive; 4],
    pub lugre: [LuGre; 4],
    pub initial: State<4>,
    pub settings: Settings,
}

/// An entry of the data file that is missing or malformed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SetupError(pub String);

impl std::fmt::Display for SetupError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "paper_4link.json: {}", self.0)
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

fn four(v: &Value, path: &str) -> Result<[f64; 4], SetupError> {
    Ok([
        num(v, &format!("{path}.0"))?,
        num(v, &format!("{path}.1"))?,
        num(v, &format!("{path}.2"))?,
        num(v, &format!("{path}.3"))?,
    ])
}

/// Reads the study's settings from `models/data/paper_4link.json`.
pub fn paper_setup() -> Result<PaperSetup, SetupError> {
    let v: Value =
        serde_json::from_str(include_str!("../data/paper_4link.json")).map_err(|e| SetupError(e.to_string()))?;
    let f = "friction_lugre";
    let (mu_s, mu_k) = (four(&v, &format!("{f}.mu_s"))?, four(&v, &format!("{f}.mu_k"))?);
    let (s0, s1, s2) =
        (four(&v, &format!("{f}.sigma0"))?, four(&v, &format!("{f}.sigma1"))?, four(&v, &format!("{f}.sigma2"))?);
    let vs = four(&v, &format!("{f}.stribeck_velocity"))?;
    let mut lugre =
        [LuGre { mu_s: 0.0, mu_k: 0.0, sigma0: 0.0, sigma1: 0.0, sigma2: 0.0, stribeck_velocity: 1.0, lever: 1.0 }; 4];
    for j in 0..4 {
        // Revolute joints carry a diameter (torque = mu f_n d / 2); the prismatic joint's is null.
        let lever = match v[f]["joint_diameter_m"].get(j).and_then(Value::as_f64) {
            Some(d) => d / 2.0,
            None => 1.0,
        };
        lugre[j] = LuGre {
            mu_s: mu_s[j],
            mu_k: mu_k[j],
            sigma0: s0[j],
            sigma1: s1[j],
            sigma2: s2[j],
            stribeck_velocity: vs[j],
            lever,
        };
    }
    let d = &v["drives"];
    let target = &d["joint3"]["target"];
    if target["profile"].as_str() != Some("cosine_ramp") {
        return Err(SetupError("drives.joint3.target.profile: expected `cosine_ramp`".into()));
    }
    let profile = Profile::CosineRamp {
        from: num(target, "from_rad")?,
        to: num(target, "to_rad")?,
        t0: num(target, "t_start_s")?,
        t1: num(target, "t_end_s")?,
    };
    let drives = [
        Drive::Constant(num(d, "joint1.torque_Nm")?),
        Drive::None,
        Drive::Spring { stiffness: num(d, "joint3.stiffness_Nm_per_rad")?, damping: 0.0, target: profile },
        Drive::None,
    ];
    let initial =
        State { t: 0.0, q: four(&v, "initial.q")?, qd: four(&v, "initial.qd")?, z: four(&v, "initial.lugre_z")? };
    let settings =
        Settings { h: num(&v, "integration.h_s")?, t_end: num(&v, "integration.t_end_s")?, ..Settings::default() };
    Ok(PaperSetup { drives, lugre, initial, settings })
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
