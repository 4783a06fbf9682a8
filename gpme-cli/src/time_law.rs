//! A timed model's law at run time: `--time-law KIND` and the law's numbers as `--param`s
//! (`T`, `accel_fraction`, `jerk_fraction`), checked once all are set; and the law in one line,
//! for `gpme list`, the simulate report and `gpme patterns`.

use gpme::runtime::{Model, TimeLaw, TimeLawError};

use crate::names::did_you_mean;
use crate::{fail, ToolError};

/// Every number a time law may have: its name (as [`TimeLaw::param`] knows it), its unit, and
/// the error a bad value gives (its text is the rule).
pub const PARAMS: [(&str, &str, TimeLawError); 3] = [
    ("T", "s", TimeLawError::Duration),
    ("accel_fraction", "-", TimeLawError::AccelFraction),
    ("jerk_fraction", "-", TimeLawError::JerkFraction),
];

/// The unit of a law's number, for printing (`""` for a fraction).
fn unit(name: &str) -> &'static str {
    match PARAMS.iter().find(|(n, ..)| *n == name) {
        Some((_, u, _)) if *u != "-" => u,
        _ => "",
    }
}

/// `cycloidal, T = 0.8 s` or `s_curve, T = 1 s, accel_fraction = 0.25, jerk_fraction = 0.25`.
pub fn describe(law: &TimeLaw) -> String {
    let mut s = law.kind().to_string();
    for name in law.param_names() {
        let v = law.param(name).unwrap_or(f64::NAN);
        let u = unit(name);
        s += &format!(", {name} = {v}{}{u}", if u.is_empty() { "" } else { " " });
    }
    s
}

/// Refuses a kind [`TimeLaw::KINDS`] does not have, naming the flag and the kinds.
pub fn check_kind(kind: &str) -> Result<(), ToolError> {
    if TimeLaw::KINDS.contains(&kind) {
        return Ok(());
    }
    fail(format!(
        "--time-law: `{kind}` is not a time law{}; the kinds are {}",
        did_you_mean(kind, TimeLaw::KINDS),
        TimeLaw::KINDS.join(", ")
    ))
}

fn untimed(model: &str) -> String {
    format!("--time-law: {model} has no timed pattern (`E follows SHAPE {{..}}`), so it has no time law to choose")
}

/// `--time-law KIND`: the law of that kind with the model's current duration and every number
/// the two kinds share (the declared kind keeps all of its numbers); the others at the kind's
/// defaults, to be set by `--param` afterwards.
pub fn choose<const N: usize, const M: usize, Mo: Model<N, M>>(model: &mut Mo, kind: &str) -> Result<(), ToolError> {
    check_kind(kind)?;
    let name = model.info().name;
    let current = model.time_law().ok_or_else(|| ToolError(untimed(name)))?;
    let mut law =
        TimeLaw::of_kind(kind, current.duration()).ok_or_else(|| ToolError(format!("--time-law: `{kind}`")))?;
    for p in current.param_names() {
        if let Some(v) = current.param(p) {
            // A number the new kind does not have is not carried.
            let _ = law.set_param(p, v);
        }
    }
    model.set_time_law(law).map_err(|_| ToolError(untimed(name)))
}

/// Whether `name` is one of the numbers of the model's time law.
pub fn has_param<const N: usize, const M: usize, Mo: Model<N, M>>(model: &Mo, name: &str) -> bool {
    model.time_law().is_some_and(|l| l.param_names().contains(&name))
}

/// Sets one number of the model's time law (checked later, by [`validate`]); `false` when the
/// model has no law with that number.
pub fn set_param<const N: usize, const M: usize, Mo: Model<N, M>>(model: &mut Mo, name: &str, value: f64) -> bool {
    let Some(mut law) = model.time_law() else { return false };
    law.set_param(name, value).is_ok() && model.set_time_law(law).is_ok()
}

/// Checks the model's law once every flag is applied and returns it. A bad number the user gave
/// names its `--param`; otherwise the law as chosen is named.
pub fn validate<const N: usize, const M: usize, Mo: Model<N, M>>(
    model: &Mo,
    given: &[(String, f64)],
) -> Result<Option<TimeLaw>, ToolError> {
    let Some(law) = model.time_law() else { return Ok(None) };
    let Err(e) = law.validate() else { return Ok(Some(law)) };
    let name = PARAMS.iter().find(|(.., err)| *err == e).map_or("T", |(n, ..)| *n);
    let value = law.param(name).unwrap_or(f64::NAN);
    if given.iter().any(|(n, _)| n == name) {
        fail(format!("--param {name}: {e}, not {value}"))
    } else {
        fail(format!("the time law of {} ({}): {e}", model.info().name, describe(&law)))
    }
}

#[cfg(test)]
mod tests;
