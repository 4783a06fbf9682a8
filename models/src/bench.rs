//! `gpme bench`: in one process, the median time of the generated and of the numeric terms
//! (M, h, g, A, b) and of a full run of the model's study.

use std::time::Instant;

use gpme::runtime::numeric::{Fixed, NumericModel};
use gpme::runtime::{consistent_initial_state, Model, Problem, Simulation, Terms};
use serde_json::Value;

use crate::study::setup_from_json;
use crate::tool::{unknown_model, ToolError};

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
    let mut x = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
    };
    let states: Vec<([f64; N], [f64; N])> =
        (0..64).map(|_| (std::array::from_fn(|_| next()), std::array::from_fn(|_| next()))).collect();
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

fn full_run_ms<const N: usize, const M: usize>(model: &impl Model<N, M>, data: &Value) -> Result<f64, ToolError> {
    let setup = setup_from_json::<N>(data).map_err(|e| ToolError(e.to_string()))?;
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

fn measure<const N: usize, const M: usize, Mo: Model<N, M> + Default>(
    info: &'static gpme::runtime::ModelInfo,
    json: &str,
) -> Result<BenchResult, ToolError> {
    let model = Mo::default();
    let numeric = Fixed::<N, M>::new(NumericModel::from_json_str(json).map_err(|e| ToolError(e.to_string()))?, info)
        .map_err(|e| ToolError(e.0))?;
    let generated = terms_ns(&model, 20_000);
    let numeric_terms_ns = terms_ns(&numeric, 500);
    let data: Value = serde_json::from_str(json).map_err(|e| ToolError(e.to_string()))?;
    Ok(BenchResult {
        generated_terms_ns: Some(generated),
        numeric_terms_ns,
        ratio: Some(numeric_terms_ns / generated),
        full_run_ms: full_run_ms(&model, &data)?,
    })
}

/// A model file: the numeric path only.
pub fn measure_numeric<const N: usize, const M: usize>(
    model: &Fixed<N, M>,
    data: &Value,
) -> Result<BenchResult, ToolError> {
    Ok(BenchResult {
        generated_terms_ns: None,
        numeric_terms_ns: terms_ns(model, 500),
        ratio: None,
        full_run_ms: full_run_ms(model, data)?,
    })
}

/// Measures a compiled model, or a model file on the numeric path.
pub fn run(name: &str) -> Result<BenchResult, ToolError> {
    if name.ends_with(".json") {
        return crate::tool::with_model_file(name, &BenchFile);
    }
    let json = crate::registry::data_json(name).ok_or_else(|| ToolError(unknown_model(name)))?;
    match name {
        "paper_4link" => measure::<4, 2, crate::paper_4link::Model>(&crate::paper_4link::INFO, json),
        "puma560" => measure::<6, 0, crate::puma560::Model>(&crate::puma560::INFO, json),
        "planar_2r" => measure::<2, 0, crate::planar_2r::Model>(&crate::planar_2r::INFO, json),
        "panda" => measure::<7, 0, crate::panda::Model>(&crate::panda::INFO, json),
        _ => Err(ToolError(unknown_model(name))),
    }
}

struct BenchFile;

impl crate::tool::FileJob for BenchFile {
    type Output = BenchResult;
    fn run<const N: usize, const M: usize>(&self, model: &Fixed<N, M>, data: &Value) -> Result<BenchResult, ToolError> {
        measure_numeric(model, data)
    }
}
