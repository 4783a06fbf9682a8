//! The paper's simulation study (its section 3) on `paper_4link`, with every setting taken from
//! `models/data/paper_4link.json`: +20 Nm on psi1, the flexible drive `s (psi3a(t) - psi3)` with
//! `s = 1e4 Nm/rad` and a cosine ramp of psi3a from 0 to 90 deg over 0.5 s, LuGre friction of
//! Table 1 with the assumed joint diameters, RK4 with `h = 1e-4 s` for 1 s, no stabilisation.

use gpme::runtime::numeric::Fixed;
use gpme::runtime::Settings;
use gpme::runtime::{Drive, LuGre, Model, Problem, SimError, Simulation, State, VecRecorder};
use gpme_models::{paper_4link, registry};

use crate::select::data_file;
use crate::ToolError;

/// The paper's setup: friction data are always present.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperSetup {
    pub drives: [Drive; 4],
    pub lugre: [LuGre; 4],
    pub initial: State<4>,
    pub settings: Settings,
}

/// Reads the study's settings from `models/data/paper_4link.json`.
pub fn paper_setup() -> Result<PaperSetup, ToolError> {
    let s = paper_file()?.setup::<4>().map_err(|e| ToolError(format!("paper_4link.json: {e}")))?;
    let lugre = s.lugre.ok_or_else(|| ToolError("paper_4link.json: missing `friction_lugre`".into()))?;
    Ok(PaperSetup { drives: s.drives, lugre, initial: s.initial, settings: s.settings })
}

fn paper_file() -> Result<crate::model_file::ModelFile, ToolError> {
    data_file(registry::entry("paper_4link").ok_or_else(|| ToolError("paper_4link is not registered".into()))?)
}

/// One case of the study.
#[derive(Debug)]
pub struct Case {
    pub friction: bool,
    pub recorder: VecRecorder<4, 2>,
    /// The final state, or why the run stopped (the recorder keeps what came before).
    pub outcome: Result<State<4>, SimError<4>>,
    pub max_friction_iterations: usize,
    /// Stages whose friction loop Newton's method handed to the fixed-point loop.
    pub friction_fallbacks: usize,
    /// The friction loop's mean iterations per stage (0 without friction).
    pub mean_friction_iterations: f64,
}

/// Runs one case of the paper's study with `settings` (start from [`paper_setup`]'s) on any
/// implementation of the model: the generated one, or the numeric path
/// ([`numeric_paper_model`]).
pub fn run_case<Mo: Model<4, 2>>(model: &Mo, setup: &PaperSetup, settings: Settings, friction: bool) -> Case {
    let problem = Problem { model, drives: setup.drives, friction: friction.then_some(setup.lugre), extra: () };
    let mut sim = Simulation::<4, 2>::new(settings);
    let mut recorder = VecRecorder::default();
    let outcome = sim.run(&problem, setup.initial, &mut recorder);
    let (max_friction_iterations, friction_fallbacks) = (sim.max_friction_iterations, sim.friction_fallbacks);
    let mean_friction_iterations = sim.friction_iterations as f64 / sim.stages.max(1) as f64;
    Case { friction, recorder, outcome, max_friction_iterations, friction_fallbacks, mean_friction_iterations }
}

/// The paper's study: both cases, with and without friction, with the data file's settings.
pub fn paper_study() -> Result<[Case; 2], ToolError> {
    let setup = paper_setup()?;
    let model = paper_4link::Model::default();
    Ok([run_case(&model, &setup, setup.settings, false), run_case(&model, &setup, setup.settings, true)])
}

/// The paper's model on the numeric path, from the same data file.
pub fn numeric_paper_model() -> Result<Fixed<4, 2>, ToolError> {
    let m = paper_file()?.numeric_model().map_err(|e| ToolError(format!("paper_4link.json: {e}")))?;
    Fixed::new(m, &paper_4link::INFO).map_err(|e| ToolError(e.0))
}
