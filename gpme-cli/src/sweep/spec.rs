//! A sweep's spec (`gpme sweep SPEC.toml`): the model, the limits, the settings every case
//! shares, and the grid whose Cartesian product is the cases.
//!
//! ```toml
//! model = "paper_4link"          # a compiled model, or a model file (relative to the spec)
//!
//! [settings]                     # every key optional; as the flags of `gpme simulate`
//! friction = "on"                # on | off | both (both: an axis `friction` of on, off)
//! h = 1e-4
//! t_end = 1.0
//! stabilize = "none"             # none | baumgarte | projection
//! time_law = "quintic"
//! vibration = ["psi3"]
//! lugre_mu = "printed"           # printed | swapped
//!
//! [grid]                         # in order: the first axis varies slowest
//! a = [0.30, 0.35, 0.40]                         # a list
//! b = { from = 0.15, to = 0.35, steps = 5 }      # a range, linear
//! T = { from = 0.3, to = 3, steps = 8, scale = "log" }
//! friction = ["on", "off"]
//!
//! [limits.joints.psi1]           # the keys of a limits file (`gpme check --limits`)
//! torque = 150.0
//! ```

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::limits::Limits;
use crate::ToolError;

/// The values of one axis of the grid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Values {
    /// A run-time parameter of the model or of its time law.
    Numbers(Vec<f64>),
    /// `friction`: `on` and/or `off`.
    Friction(Vec<bool>),
}

impl Values {
    pub fn len(&self) -> usize {
        match self {
            Values::Numbers(v) => v.len(),
            Values::Friction(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Value `k` as results.csv writes it.
    pub fn cell(&self, k: usize) -> String {
        match self {
            Values::Numbers(v) => crate::sweep::run::num(v[k]),
            Values::Friction(v) => (if v[k] { "on" } else { "off" }).into(),
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    pub name: String,
    pub values: Values,
}

/// The settings every case shares (`None`: the model's data file decides, as in `simulate`).
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Shared {
    pub friction: Option<String>,
    pub h: Option<f64>,
    pub t_end: Option<f64>,
    pub stabilize: Option<String>,
    pub time_law: Option<String>,
    #[serde(default)]
    pub vibration: Vec<String>,
    pub vibration_from: Option<f64>,
    pub vibration_min_freq: Option<f64>,
    pub lugre_mu: Option<String>,
}

/// A parsed, checked spec.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Spec {
    /// As written in the spec (a model file's path as written, resolved in `model_path`).
    pub model: String,
    #[serde(skip)]
    pub model_path: String,
    pub settings: Shared,
    pub axes: Vec<Axis>,
    /// The limits as written (checked against the model's names by the caller).
    pub limits: toml::Table,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    model: String,
    #[serde(default)]
    settings: Shared,
    grid: toml::Table,
    #[serde(default)]
    limits: toml::Table,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Range {
    from: f64,
    to: f64,
    steps: usize,
    #[serde(default)]
    scale: Scale,
}

#[derive(Deserialize, Default, PartialEq)]
#[serde(rename_all = "lowercase")]
enum Scale {
    #[default]
    Linear,
    Log,
}

/// The most cases one spec may have (a typo in `steps` should not start a year of runs).
pub const MAX_CASES: usize = 10_000_000;

impl Spec {
    /// Reads and checks a spec; a model file's path is taken relative to the spec's folder.
    pub fn read(path: &str) -> Result<Spec, ToolError> {
        let text =
            std::fs::read_to_string(path).map_err(|e| ToolError(format!("cannot read sweep spec `{path}`: {e}")))?;
        let mut spec = Spec::parse(&text).map_err(|e| ToolError(format!("sweep spec `{path}`: {e}")))?;
        if crate::select::is_file(&spec.model) {
            let dir = Path::new(path).parent().unwrap_or(Path::new(""));
            spec.model_path = dir.join(&spec.model).to_string_lossy().into_owned();
        }
        Ok(spec)
    }

    /// Parses a spec's text. Errors name the key.
    pub fn parse(text: &str) -> Result<Spec, String> {
        let raw: Raw = toml::from_str(text).map_err(|e| e.message().trim().replace('\n', " "))?;
        let s = &raw.settings;
        if let Some(f) = &s.friction {
            if !["on", "off", "both"].contains(&f.as_str()) {
                return Err(format!("settings.friction = \"{f}\": write \"on\", \"off\" or \"both\""));
            }
        }
        if let Some(x) = &s.stabilize {
            if !["none", "baumgarte", "projection"].contains(&x.as_str()) {
                return Err(format!("settings.stabilize = \"{x}\": write \"none\", \"baumgarte\" or \"projection\""));
            }
        }
        if let Some(x) = &s.lugre_mu {
            if !["printed", "swapped"].contains(&x.as_str()) {
                return Err(format!("settings.lugre_mu = \"{x}\": write \"printed\" or \"swapped\""));
            }
        }
        let mut axes = Vec::new();
        for (name, value) in &raw.grid {
            let values = axis_values(name, value)?;
            if name == "friction" && s.friction.is_some() {
                return Err("grid.friction: friction is also set in [settings]; keep one of the two".into());
            }
            axes.push(Axis { name: name.clone(), values });
        }
        if s.friction.as_deref() == Some("both") {
            axes.push(Axis { name: "friction".into(), values: Values::Friction(vec![true, false]) });
        }
        if axes.is_empty() {
            return Err("[grid] is empty: give at least one axis, e.g. T = { from = 0.5, to = 2, steps = 4 }".into());
        }
        let total = axes.iter().try_fold(1usize, |n, a| n.checked_mul(a.values.len()));
        match total {
            Some(n) if n <= MAX_CASES => {}
            _ => return Err(format!("the grid has more than {MAX_CASES} cases: split it into several specs")),
        }
        Ok(Spec { model: raw.model.clone(), model_path: raw.model, settings: raw.settings, axes, limits: raw.limits })
    }

    /// The number of cases: the product of the axes' lengths.
    pub fn cases(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    /// Case `id`'s index on each axis: row-major, the last axis varies fastest, so an id names
    /// the same values in every run and every shard of the spec.
    pub fn indices(&self, id: usize) -> Vec<usize> {
        let mut rest = id;
        let mut out = vec![0; self.axes.len()];
        for (k, a) in self.axes.iter().enumerate().rev() {
            out[k] = rest % a.values.len();
            rest /= a.values.len();
        }
        out
    }

    /// The limits, checked against the model's coordinate and point names.
    pub fn limits(&self, coordinates: &[String], points: &[String]) -> Result<Limits, String> {
        let text = toml::to_string(&self.limits).map_err(|e| e.to_string())?;
        Limits::parse(&text, coordinates, points).map_err(|e| format!("[limits]: {}", e.trim().replace('\n', " ")))
    }

    /// A digest of the spec as parsed (not as written: comments and spacing do not count), of
    /// the model file's text (a compiled model: its name), and of the tool's version, to tell
    /// shard outputs of one spec, model and build from those of another.
    pub fn digest(&self) -> String {
        let model = std::fs::read_to_string(&self.model_path).unwrap_or_default();
        let json = serde_json::to_string(self).unwrap_or_default() + &model + env!("CARGO_PKG_VERSION");
        // FNV-1a, 64 bits: a fingerprint, not a defence against a crafted collision.
        let hash =
            json.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3));
        format!("{hash:016x}")
    }
}

fn axis_values(name: &str, value: &toml::Value) -> Result<Values, String> {
    if name == "friction" {
        let list =
            value.as_array().ok_or("grid.friction: write a list of \"on\" and \"off\", e.g. [\"on\", \"off\"]")?;
        let mut out = Vec::new();
        for v in list {
            match v.as_str() {
                Some("on") => out.push(true),
                Some("off") => out.push(false),
                _ => return Err(format!("grid.friction: `{v}` is not \"on\" or \"off\"")),
            }
        }
        if out.is_empty() || (out.len() == 2 && out[0] == out[1]) || out.len() > 2 {
            return Err("grid.friction: write [\"on\"], [\"off\"] or [\"on\", \"off\"]".into());
        }
        return Ok(Values::Friction(out));
    }
    let numbers = match value {
        toml::Value::Array(list) => list
            .iter()
            .map(|v| match v {
                toml::Value::Float(x) => Ok(*x),
                toml::Value::Integer(i) => Ok(*i as f64),
                _ => Err(format!("grid.{name}: `{v}` is not a number")),
            })
            .collect::<Result<Vec<f64>, String>>()?,
        toml::Value::Table(t) => {
            let r: Range = t.clone().try_into().map_err(|e: toml::de::Error| {
                format!(
                    "grid.{name}: {}; write {{ from = .., to = .., steps = .., scale = \"linear\" | \"log\" }}",
                    e.message().trim()
                )
            })?;
            range(name, &r)?
        }
        _ => return Err(format!("grid.{name}: write a list of numbers or {{ from = .., to = .., steps = .. }}")),
    };
    if numbers.is_empty() {
        return Err(format!("grid.{name}: the list is empty"));
    }
    if let Some(x) = numbers.iter().find(|x| !x.is_finite()) {
        return Err(format!("grid.{name}: {x} is not a finite number"));
    }
    let mut sorted = numbers.clone();
    sorted.sort_by(f64::total_cmp);
    if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
        return Err(format!("grid.{name}: {} is listed twice", w[0]));
    }
    Ok(Values::Numbers(numbers))
}

fn range(name: &str, r: &Range) -> Result<Vec<f64>, String> {
    if !(r.from.is_finite() && r.to.is_finite()) {
        return Err(format!("grid.{name}: from and to must be finite"));
    }
    if r.steps == 0 || (r.steps == 1 && r.from != r.to) || (r.steps > 1 && r.from == r.to) {
        return Err(format!(
            "grid.{name}: steps = {} from {} to {}: give steps >= 2 and from != to (or steps = 1 with from = to)",
            r.steps, r.from, r.to
        ));
    }
    if r.steps > MAX_CASES {
        return Err(format!("grid.{name}: steps = {} is more than the {MAX_CASES} cases a spec may have", r.steps));
    }
    if r.steps == 1 {
        return Ok(vec![r.from]);
    }
    let n = (r.steps - 1) as f64;
    // Inner points to 12 significant digits, so 0.2 to 0.4 in 5 steps gives 0.3, not
    // 0.30000000000000004: values read as written in results.csv and on figure axes.
    // A point within round-off of 0 (from -0.1 to 0.2 in 4 steps) is 0.
    let span = (r.to - r.from).abs();
    let round = |x: f64| if x.abs() <= 1e-12 * span { 0.0 } else { format!("{x:.11e}").parse().unwrap_or(x) };
    if r.scale == Scale::Log {
        if !(r.from > 0.0 && r.to > 0.0) {
            return Err(format!("grid.{name}: a log range needs from > 0 and to > 0"));
        }
        let ratio = (r.to / r.from).ln();
        // Both ends exactly as written.
        return Ok((0..r.steps)
            .map(|k| if k + 1 == r.steps { r.to } else { round(r.from * (ratio * k as f64 / n).exp()) })
            .collect());
    }
    Ok((0..r.steps)
        .map(|k| if k + 1 == r.steps { r.to } else { round(r.from + (r.to - r.from) * k as f64 / n) })
        .collect())
}

/// `--shard K/N`: parsed and checked.
pub fn parse_shard(text: &str) -> Result<(usize, usize), ToolError> {
    let bad = || ToolError(format!("--shard `{text}`: write K/N with 0 <= K < N, e.g. --shard 0/4"));
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
    if n == 0 || k >= n {
        return Err(bad());
    }
    Ok((k, n))
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPEC: &str = "model = \"paper_4link\"\n[grid]\na = [0.3, 0.4]\nT = { from = 0.5, to = 2, steps = 3, scale = \"log\" }\nfriction = [\"on\", \"off\"]\n[limits.joints.psi1]\ntorque = 150\n";

    #[test]
    fn axes_keep_the_spec_order_and_ids_are_row_major() {
        let s = Spec::parse(SPEC).unwrap();
        let names: Vec<&str> = s.axes.iter().map(|a| a.name.as_str()).collect();
        assert_eq!(names, ["a", "T", "friction"]);
        assert_eq!(s.cases(), 12);
        assert_eq!(s.indices(0), [0, 0, 0]);
        assert_eq!(s.indices(1), [0, 0, 1]);
        assert_eq!(s.indices(2), [0, 1, 0]);
        assert_eq!(s.indices(11), [1, 2, 1]);
        let Values::Numbers(t) = &s.axes[1].values else { panic!() };
        assert_eq!(t[0], 0.5);
        assert!((t[1] - 1.0).abs() < 1e-12 && t[2] == 2.0, "{t:?}");
    }

    #[test]
    fn a_linear_range_ends_where_it_says() {
        let s = Spec::parse("model = \"m\"\n[grid]\nb = { from = 0.1, to = 0.3, steps = 3 }\n").unwrap();
        assert_eq!(s.axes[0].values, Values::Numbers(vec![0.1, 0.2, 0.3]));
        let s = Spec::parse("model = \"m\"\n[grid]\nb = { from = -0.1, to = 0.2, steps = 4 }\n").unwrap();
        assert_eq!(s.axes[0].values, Values::Numbers(vec![-0.1, 0.0, 0.1, 0.2]));
    }

    #[test]
    fn bad_specs_name_the_key() {
        let cases = [
            ("model = \"m\"\n[grid]\n", "[grid] is empty"),
            ("model = \"m\"\n[grid]\na = []\n", "grid.a: the list is empty"),
            ("model = \"m\"\n[grid]\na = [1, 1]\n", "grid.a: 1 is listed twice"),
            ("model = \"m\"\n[grid]\na = [\"x\"]\n", "grid.a: `\"x\"` is not a number"),
            ("model = \"m\"\n[grid]\na = { from = 1, to = 2, steps = 0 }\n", "grid.a: steps = 0"),
            ("model = \"m\"\n[grid]\na = { from = 0, to = 2, steps = 3, scale = \"log\" }\n", "log range"),
            ("model = \"m\"\n[grid]\na = { from = 0, to = 2 }\n", "grid.a: missing field `steps`"),
            ("model = \"m\"\n[grid]\nfriction = [\"on\", \"on\"]\n", "grid.friction"),
            ("model = \"m\"\n[settings]\nfriction = \"both\"\n[grid]\nfriction = [\"on\"]\n", "keep one"),
            ("model = \"m\"\n[settings]\nfriction = \"sometimes\"\n[grid]\na = [1]\n", "settings.friction"),
            ("model = \"m\"\n[settings]\nstep = 1\n[grid]\na = [1]\n", "unknown field `step`"),
            ("model = \"m\"\n[grid]\na = { from = 0, to = 1, steps = 100000 }\nb = { from = 0, to = 1, steps = 1000 }\n", "more than"),
            ("model = \"m\"\n[grid]\na = { from = 0, to = 1, steps = 1000000000000 }\n", "steps = 1000000000000"),
        ];
        for (text, want) in cases {
            let e = Spec::parse(text).unwrap_err();
            assert!(e.contains(want), "`{text}`: {e}");
        }
    }

    #[test]
    fn both_frictions_become_the_last_axis_and_the_digest_ignores_comments() {
        let s = Spec::parse("model = \"m\"\n[settings]\nfriction = \"both\"\n[grid]\na = [1, 2]\n").unwrap();
        assert_eq!(s.axes[1].values, Values::Friction(vec![true, false]));
        let t = Spec::parse("# a comment\nmodel = \"m\"\n[settings]\nfriction = \"both\"\n\n[grid]\na = [1.0, 2.0]\n")
            .unwrap();
        assert_eq!(s.digest(), t.digest());
        let u = Spec::parse("model = \"m\"\n[settings]\nfriction = \"both\"\n[grid]\na = [1, 3]\n").unwrap();
        assert_ne!(s.digest(), u.digest());
    }

    #[test]
    fn shards_are_k_of_n() {
        assert_eq!(parse_shard("2/4").unwrap(), (2, 4));
        for bad in ["4/4", "1", "a/2", "0/0"] {
            assert!(parse_shard(bad).is_err(), "{bad}");
        }
    }
}
