//! `gpme bench`: in one process, the median time of the generated and of the numeric terms
//! (M, h, g, A, b) and of a full run of the model's study.

use std::time::Instant;

use gpme::runtime::numeric::Fixed;
use gpme::runtime::{consistent_initial_state, Model, Problem, Settings, Simulation, State, Terms, VecRecorder};

use crate::model_file::{ModelFile, Setup};
use crate::rng::Rng;
use crate::select::{self, Job, Source};
use crate::sweep::run::Plan;
use crate::sweep::spec::Spec;
use crate::ToolError;

/// Medians measured by [`run`]. A model file has no generated code: its `generated_terms_ns`
/// and `ratio` are `None` and its full run is on the numeric path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BenchResult {
    pub generated_terms_ns: Option<f64>,
    pub numeric_terms_ns: f64,
    pub ratio: Option<f64>,
    pub full_run_ms: f64,
    /// The friction loop's mean iterations per stage in that run (0 without friction data).
    pub friction_iterations_per_stage: f64,
    /// One right-hand side of eq. (12) as integration computes it (`Simulation::stage`) on the
    /// states of the model's run, without and with friction (`None` without friction data).
    pub stage_ns: f64,
    pub stage_friction_ns: Option<f64>,
    /// `None` for a model file (it has no parameter to sweep) or with `--sweep-cases 0`.
    pub sweep: Option<SweepThroughput>,
}

/// Cases per second of a sweep of the model's study, on one thread and on every core.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepThroughput {
    pub cases: usize,
    pub threads: usize,
    pub cases_per_s: f64,
    pub cases_per_s_1_thread: f64,
    /// The swept parameter (the first declared one, else the time law's `T`), from 0.99 to
    /// 1.01 times its value: every case runs the study, with friction when the model has its data.
    pub parameter: &'static str,
}

/// The median of three sweeps of `cases` cases on 1 thread and on every core, in one process.
fn sweep_throughput(model: &str, cases: usize) -> Result<Option<SweepThroughput>, ToolError> {
    use rayon::prelude::*;
    let Some(entry) = gpme_models::registry::entry(model) else { return Ok(None) };
    let (parameter, value) = match (entry.info.params.first(), entry.info.time_law) {
        (Some(p), _) => (p.name, p.default),
        (None, Some(law)) => ("T", law.duration()),
        (None, None) => return Ok(None),
    };
    let (from, to) = if value == 0.0 { (-0.01, 0.01) } else { (0.99 * value, 1.01 * value) };
    let spec = format!("model = \"{model}\"\n[grid]\n{parameter} = {{ from = {from}, to = {to}, steps = {cases} }}\n");
    let spec = Spec::parse(&spec).map_err(|e| ToolError(format!("the bench's sweep: {e}")))?;
    let plan = Plan::new(spec)?;
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let rate = |jobs: usize| -> Result<f64, ToolError> {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs).build().map_err(|e| ToolError(e.to_string()))?;
        let mut runs = Vec::new();
        for _ in 0..3 {
            let start = Instant::now();
            pool.install(|| (0..cases).into_par_iter().map(|id| plan.run_case(id)).collect::<Result<Vec<_>, _>>())?;
            runs.push(cases as f64 / start.elapsed().as_secs_f64());
        }
        Ok(median(runs))
    };
    let one = rate(1)?;
    let all = rate(threads)?;
    Ok(Some(SweepThroughput { cases, threads, cases_per_s: all, cases_per_s_1_thread: one, parameter }))
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Median ns per `terms` call over seeded states, in batches.
fn terms_ns<const N: usize, const M: usize>(model: &impl Model<N, M>, batch: usize) -> f64 {
    let states = Rng::new(0x9e37_79b9_7f4a_7c15).states::<N>(64);
    let mut out = Terms::<N, M>::default();
    let mut times = Vec::new();
    for _ in 0..21 {
        let start = Instant::now();
        for k in 0..batch {
            let (q, qd) = &states[k % states.len()];
            model.terms(std::hint::black_box(q), std::hint::black_box(qd), 0.0, &mut out);
            std::hint::black_box(&out);
        }
        times.push(start.elapsed().as_secs_f64() * 1e9 / batch as f64);
    }
    median(times)
}

/// The full run's median in ms, and its friction loop's mean iterations per stage.
fn full_run_ms<const N: usize, const M: usize>(
    model: &impl Model<N, M>,
    setup: &Setup<N>,
) -> Result<(f64, f64), ToolError> {
    let initial = consistent_initial_state(model, 0.0, setup.initial.q, setup.initial.qd)
        .map_err(|e| ToolError(e.to_string()))?;
    let problem = Problem { model, drives: setup.drives, friction: setup.lugre, extra: () };
    let mut runs = Vec::new();
    let mut iterations = 0.0;
    for _ in 0..5 {
        let start = Instant::now();
        let mut sim = Simulation::<N, M>::new(setup.settings);
        sim.run(&problem, initial, &mut ()).map_err(|e| ToolError(format!("the full run failed: {e}")))?;
        runs.push(start.elapsed().as_secs_f64() * 1e3);
        iterations = sim.friction_iterations as f64 / sim.stages.max(1) as f64;
    }
    Ok((median(runs), iterations))
}

/// Median ns of one right-hand side as integration computes it ([`Simulation::stage`]) over the
/// recorded states of the model's run (its first 2 000 steps, in order, so the friction loop
/// starts warm from the step before as it does at a step's first stage), without and with
/// friction.
fn stage_ns<const N: usize, const M: usize>(
    model: &impl Model<N, M>,
    setup: &Setup<N>,
) -> Result<(f64, Option<f64>), ToolError> {
    let initial = consistent_initial_state(model, 0.0, setup.initial.q, setup.initial.qd)
        .map_err(|e| ToolError(e.to_string()))?;
    let settings = Settings { t_end: setup.settings.t_end.min(2_000.0 * setup.settings.h), ..setup.settings };
    let problem = Problem { model, drives: setup.drives, friction: setup.lugre, extra: () };
    let mut rec = VecRecorder::default();
    Simulation::<N, M>::new(settings)
        .run(&problem, initial, &mut rec)
        .map_err(|e| ToolError(format!("the run for the stage benchmark failed: {e}")))?;
    let states: Vec<State<N>> = rec.samples.iter().map(|x| State { t: x.t, q: x.q, qd: x.qd, z: x.z }).collect();
    let time = |friction: bool| -> Result<f64, ToolError> {
        let p = Problem { friction: if friction { setup.lugre } else { None }, ..problem };
        let mut runs = Vec::new();
        for _ in 0..7 {
            let mut sim = Simulation::<N, M>::new(settings);
            let start = Instant::now();
            for x in &states {
                let e = sim.stage(&p, std::hint::black_box(x)).map_err(|e| ToolError(e.to_string()))?;
                std::hint::black_box(&e);
            }
            runs.push(start.elapsed().as_secs_f64() * 1e9 / states.len() as f64);
        }
        Ok(median(runs))
    };
    Ok((time(false)?, setup.lugre.is_some().then(|| time(true)).transpose()?))
}

struct Bench;

impl Job for Bench {
    type Output = BenchResult;
    fn run<const N: usize, const M: usize, Mo: Model<N, M>>(
        self,
        model: Mo,
        file: &ModelFile,
        source: Source,
    ) -> Result<BenchResult, ToolError> {
        let setup = file.setup::<N>().map_err(|e| ToolError(e.to_string()))?;
        let (full_run_ms, friction_iterations_per_stage) = full_run_ms(&model, &setup)?;
        let (stage_ns, stage_friction_ns) = stage_ns(&model, &setup)?;
        Ok(match source {
            Source::Compiled(entry) => {
                let numeric = file.numeric_model().map_err(|e| ToolError(e.to_string()))?;
                let numeric = Fixed::<N, M>::new(numeric, entry.info).map_err(|e| ToolError(e.0))?;
                let generated = terms_ns(&model, 20_000);
                let numeric_terms_ns = terms_ns(&numeric, 500);
                BenchResult {
                    generated_terms_ns: Some(generated),
                    numeric_terms_ns,
                    ratio: Some(numeric_terms_ns / generated),
                    full_run_ms,
                    friction_iterations_per_stage,
                    stage_ns,
                    stage_friction_ns,
                    sweep: None,
                }
            }
            Source::File => BenchResult {
                generated_terms_ns: None,
                numeric_terms_ns: terms_ns(&model, 500),
                ratio: None,
                full_run_ms,
                friction_iterations_per_stage,
                stage_ns,
                stage_friction_ns,
                sweep: None,
            },
        })
    }
}

/// Measures a compiled model, or a model file on the numeric path; and for a compiled model a
/// sweep of `sweep_cases` cases (none when 0).
pub fn run(model: &str, sweep_cases: usize) -> Result<BenchResult, ToolError> {
    let mut b = select::run(model, Bench)?;
    if sweep_cases > 0 {
        b.sweep = sweep_throughput(model, sweep_cases)?;
    }
    Ok(b)
}

/// What `gpme bench` prints.
pub fn text(model: &str, b: &BenchResult, json: bool) -> String {
    if json {
        return serde_json::json!({
            "generated_terms_ns": b.generated_terms_ns,
            "numeric_terms_ns": b.numeric_terms_ns,
            "ratio": b.ratio,
            "full_run_ms": b.full_run_ms,
            "friction_iterations_per_stage": b.friction_iterations_per_stage,
            "stage_ns": b.stage_ns,
            "stage_friction_ns": b.stage_friction_ns,
            "sweep_cases_per_s": b.sweep.map(|s| s.cases_per_s),
            "sweep_cases_per_s_1_thread": b.sweep.map(|s| s.cases_per_s_1_thread),
            "sweep_threads": b.sweep.map(|s| s.threads),
            "sweep_cases": b.sweep.map(|s| s.cases),
            "sweep_parameter": b.sweep.map(|s| s.parameter),
        })
        .to_string()
            + "\n";
    }
    let sweep = b.sweep.map_or(String::new(), |s| {
        format!(
            "{model}: a sweep of {} cases over {}: {:.1} cases/s on 1 thread, {:.1} on {} ({:.2}x) (medians of 3)\n",
            s.cases,
            s.parameter,
            s.cases_per_s_1_thread,
            s.cases_per_s,
            s.threads,
            s.cases_per_s / s.cases_per_s_1_thread
        )
    });
    let stage = match b.stage_friction_ns {
        Some(f) => {
            let i = b.friction_iterations_per_stage;
            format!(
                "{model}: one right-hand side {:.1} ns without friction, {f:.1} ns with it (medians); \
                 {i:.2} friction iterations per stage in the full run\n",
                b.stage_ns
            )
        }
        None => format!("{model}: one right-hand side {:.1} ns (median)\n", b.stage_ns),
    };
    sweep_free(model, b) + &stage + &sweep
}

fn sweep_free(model: &str, b: &BenchResult) -> String {
    match (b.generated_terms_ns, b.ratio) {
        (Some(g), Some(r)) => format!(
            "{model}: M, h, g, A, b in {g:.1} ns generated, {:.1} ns numeric ({r:.1}x); full run {:.2} ms (medians)\n",
            b.numeric_terms_ns, b.full_run_ms
        ),
        _ => format!(
            "{model}: M, h, g, A, b in {:.1} ns on the numeric path (a model file has no generated code); full run {:.2} ms (medians)\n",
            b.numeric_terms_ns, b.full_run_ms
        ),
    }
}
