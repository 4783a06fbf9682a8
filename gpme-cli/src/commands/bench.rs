//! `gpme bench`: in one process, the median time of the generated and of the numeric terms
//! (M, h, g, A, b) and of a full run of the model's study.

use std::time::Instant;

use gpme::runtime::numeric::Fixed;
use gpme::runtime::{consistent_initial_state, Model, Problem, Simulation, Terms};

use crate::model_file::{ModelFile, Setup};
use crate::rng::Rng;
use crate::select::{self, Job, Source};
use crate::ToolError;

/// Medians measured by [`run`]. A model file has no generated code: its `generated_terms_ns`
/// and `ratio` are `None` and its full run is on the numeric path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BenchResult {
    pub generated_terms_ns: Option<f64>,
    pub numeric_terms_ns: f64,
    pub ratio: Option<f64>,
    pub full_run_ms: f64,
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

fn full_run_ms<const N: usize, const M: usize>(model: &impl Model<N, M>, setup: &Setup<N>) -> Result<f64, ToolError> {
    let initial = consistent_initial_state(model, 0.0, setup.initial.q, setup.initial.qd)
        .map_err(|e| ToolError(e.to_string()))?;
    let problem = Problem { model, drives: setup.drives, friction: setup.lugre, extra: () };
    let mut runs = Vec::new();
    for _ in 0..5 {
        let start = Instant::now();
        Simulation::<N, M>::new(setup.settings)
            .run(&problem, initial, &mut ())
            .map_err(|e| ToolError(format!("the full run failed: {e}")))?;
        runs.push(start.elapsed().as_secs_f64() * 1e3);
    }
    Ok(median(runs))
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
        let full_run_ms = full_run_ms(&model, &setup)?;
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
                }
            }
            Source::File => BenchResult {
                generated_terms_ns: None,
                numeric_terms_ns: terms_ns(&model, 500),
                ratio: None,
                full_run_ms,
            },
        })
    }
}

/// Measures a compiled model, or a model file on the numeric path.
pub fn run(model: &str) -> Result<BenchResult, ToolError> {
    select::run(model, Bench)
}

/// What `gpme bench` prints.
pub fn text(model: &str, b: &BenchResult, json: bool) -> String {
    if json {
        return serde_json::json!({
            "generated_terms_ns": b.generated_terms_ns,
            "numeric_terms_ns": b.numeric_terms_ns,
            "ratio": b.ratio,
            "full_run_ms": b.full_run_ms,
        })
        .to_string()
            + "\n";
    }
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
