//! `gpme eval`: every term at the states of a JSON file, printed as JSON.

use gpme::runtime::eval::DynModel;
use gpme_models::registry;
use serde::Deserialize;

use crate::names::unknown_model;
use crate::select;
use crate::{fail, ToolError};

/// One entry of a states file; `qdd` is zero when absent.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StateEntry {
    q: Vec<f64>,
    qd: Vec<f64>,
    #[serde(default)]
    qdd: Option<Vec<f64>>,
}

/// The model to evaluate: compiled, its data file on the numeric path, or a model file.
pub fn load(model: &str, numeric: bool) -> Result<Box<dyn DynModel>, ToolError> {
    if numeric || select::is_file(model) {
        return Ok(Box::new(select::numeric_model(model)?));
    }
    registry::by_name(model).map(|(m, _)| m).ok_or_else(|| ToolError(unknown_model(model)))
}

/// Reads `[q, qd, qdd]` per state from the states file at `path`, each of `n` entries.
pub fn read_states(path: &str, n: usize) -> Result<Vec<[Vec<f64>; 3]>, ToolError> {
    let text =
        std::fs::read_to_string(path).map_err(|e| ToolError(format!("cannot read states file `{path}`: {e}")))?;
    let de = &mut serde_json::Deserializer::from_str(&text);
    let states: Vec<StateEntry> = serde_path_to_error::deserialize(de).map_err(|e| {
        let at = e.path().to_string();
        let inner = e.into_inner();
        if inner.is_syntax() || inner.is_eof() {
            ToolError(format!("states file `{path}` is not valid JSON: {inner}"))
        } else {
            let m = inner.to_string();
            let m = m.split(" at line ").next().unwrap_or(&m).to_string();
            ToolError(format!(
                "states file `{path}`: {at}: {m} (write a JSON array of {{\"q\": [...], \"qd\": [...]}})"
            ))
        }
    })?;
    states
        .into_iter()
        .enumerate()
        .map(|(k, s)| {
            let qdd = s.qdd.unwrap_or_else(|| vec![0.0; n]);
            for (key, v) in [("q", &s.q), ("qd", &s.qd), ("qdd", &qdd)] {
                if v.len() != n {
                    return fail(format!(
                        "states file `{path}`: state {k}: `{key}` has {} entries, the model has {n} coordinates",
                        v.len()
                    ));
                }
            }
            Ok([s.q, s.qd, qdd])
        })
        .collect()
}

/// The JSON `gpme eval` prints.
pub fn run(model: &str, states: &str, numeric: bool) -> Result<String, ToolError> {
    let m = load(model, numeric)?;
    let states = read_states(states, m.dof())?;
    let out: Vec<_> = states.iter().map(|[q, qd, qdd]| m.evaluate(q, qd, qdd, 0.0)).collect();
    let text = serde_json::to_string_pretty(&out).map_err(|e| ToolError(e.to_string()))?;
    // serde_json writes a non-finite float as null.
    if text.contains("null") {
        return fail("a term is not finite at one of the states (singular configuration?)");
    }
    Ok(text + "\n")
}
