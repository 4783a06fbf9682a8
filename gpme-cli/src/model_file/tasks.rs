//! Task patterns in model files: an object entry of `constraints` that holds a point on a line,
//! circle, ellipse or helix (timed with `follows`, path only with `on`) or a link's axis along a
//! direction, checked key by key and lowered to equations; and the top-level `time_law`.

use gpme::runtime::pattern::{axis_along, Field, FieldInfo, FieldKind, Pattern, Scalar, ShapeInfo, SpecError, SHAPES};
use gpme::runtime::{TimeLaw, TimeLawError};
use serde_json::{Map, Value};

use super::lower::{point, Text};
use super::{ConstraintEntry, FileError, ModelFile};
use crate::names::did_you_mean;

/// One constraint equation of a model file, from its text or from a pattern.
#[derive(Clone, Debug, PartialEq)]
pub struct Equation {
    pub name: String,
    pub text: String,
    /// Lowered from a pattern: it may use the path parameter `s`.
    pub pattern: bool,
}

/// A point added for an axis entry (link counted from 0), after the declared points.
#[derive(Clone, Debug, PartialEq)]
pub struct SyntheticPoint {
    pub name: String,
    pub link: usize,
    pub position: [f64; 3],
}

/// The `constraints` object as equations, in file order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Lowered {
    pub equations: Vec<Equation>,
    pub points: Vec<SyntheticPoint>,
    /// One line per pattern entry (`"seam: E follows line (timed)"`).
    pub tasks: Vec<String>,
    /// The name of the first entry that `follows` a pattern.
    pub timed: Option<String>,
}

fn fail<T>(path: impl Into<String>, message: impl Into<String>) -> Result<T, FileError> {
    Err(FileError::new(path, message))
}

/// A JSON value as the user wrote it, a string without its quotes.
fn shown(v: &Value) -> String {
    v.as_str().map_or_else(|| v.to_string(), String::from)
}

fn list(names: &[&str]) -> String {
    names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
}

/// What a pattern entry may refer to.
struct Scope<'a> {
    constants: Vec<(&'a str, f64)>,
    points: Vec<&'a str>,
    joints: usize,
}

impl Scope<'_> {
    /// A number, or a numeric constant of `constraints` by name.
    fn number(&self, path: &str, v: &Value) -> Result<Text, FileError> {
        match v {
            Value::Number(x) => match x.as_f64() {
                Some(x) => Ok(Text::num(x)),
                None => fail(path, format!("`{x}` is not a number that fits an f64")),
            },
            Value::String(c) => match self.constants.iter().find(|(k, _)| k == c) {
                Some((_, x)) => Ok(Text::num(*x)),
                None => fail(
                    path,
                    format!(
                        "`{c}` is not a numeric constant of `constraints`{}: write a number, or add `\"{c}\": 0.1` to `constraints`",
                        did_you_mean(c, self.constants.iter().map(|(k, _)| *k))
                    ),
                ),
            },
            _ => fail(path, "write a number, the name of a numeric constant of `constraints`, or [x, y, z] of those"),
        }
    }

    fn field(&self, path: &str, v: &Value) -> Result<Field<Text>, FileError> {
        match v {
            Value::Array(a) if a.len() == 3 => {
                let at = |i: usize| self.number(&format!("{path}[{i}]"), &a[i]);
                Ok(Field::Vector([at(0)?, at(1)?, at(2)?]))
            }
            Value::Array(a) => fail(path, format!("a vector is [x, y, z], not {} entries", a.len())),
            _ => Ok(Field::Scalar(self.number(path, v)?)),
        }
    }

    fn point<'v>(&self, path: &str, v: Option<&'v Value>) -> Result<&'v str, FileError> {
        match v {
            Some(Value::String(p)) if self.points.contains(&p.as_str()) => Ok(p),
            Some(Value::String(p)) => fail(
                format!("{path}.point"),
                format!("`{p}` is not a declared point{}: name one of `points`", did_you_mean(p, self.points.clone())),
            ),
            Some(_) => fail(format!("{path}.point"), "write the name of a declared point, e.g. \"point\": \"E\""),
            None => fail(path, "a pattern entry needs `point`: the name of a declared point, e.g. \"point\": \"E\""),
        }
    }
}

/// `x`, `y`, `z` to 0, 1, 2.
fn axis_index(a: &str) -> Option<usize> {
    ["x", "y", "z"].iter().position(|x| *x == a)
}

fn components(path: &str, v: Option<&Value>) -> Result<Vec<usize>, FileError> {
    let Some(v) = v else { return Ok(vec![0, 1, 2]) };
    let path = format!("{path}.components");
    let Value::Array(a) = v else { return fail(path, "write a list of components, e.g. [\"x\", \"y\"]") };
    let mut out = Vec::new();
    for (k, c) in a.iter().enumerate() {
        let Some(r) = c.as_str().and_then(axis_index) else {
            return fail(
                format!("{path}[{k}]"),
                format!("`{}` is not a component: write \"x\", \"y\" or \"z\"", shown(c)),
            );
        };
        if out.contains(&r) {
            return fail(format!("{path}[{k}]"), "is listed twice");
        }
        out.push(r);
    }
    if out.is_empty() {
        return fail(path, "name at least one of \"x\", \"y\", \"z\" (absent: all three)");
    }
    // The equations come in x, y, z order whatever the order written.
    out.sort_unstable();
    Ok(out)
}

/// A pattern entry: `{"point": "E", "follows": "line", ...}` or `{"point": "E", "on": ...}`.
fn pattern(scope: &Scope, name: &str, path: &str, e: &Map<String, Value>, out: &mut Lowered) -> Result<(), FileError> {
    let (timed, key) = match (e.get("follows"), e.get("on")) {
        (Some(_), Some(_)) => {
            return fail(path, "has both `follows` (timed) and `on` (path only): keep one");
        }
        (Some(v), None) => (true, v),
        (None, Some(v)) => (false, v),
        (None, None) => no_kind(path)?,
    };
    let key_path = format!("{path}.{}", if timed { "follows" } else { "on" });
    let names: Vec<&str> = SHAPES.iter().map(|s| s.name).collect();
    let Some(shape) = key.as_str() else { return fail(key_path, format!("name a pattern: {}", list(&names))) };
    let Some(info) = ShapeInfo::by_name(shape) else {
        return fail(
            key_path,
            format!("unknown pattern `{shape}`{}: write one of {}", did_you_mean(shape, names.clone()), list(&names)),
        );
    };
    let p = scope.point(path, e.get("point"))?;
    let mut fields: Vec<(&'static FieldInfo, String, Field<Text>)> = Vec::new();
    for (key, v) in e {
        match key.as_str() {
            "point" | "follows" | "on" => continue,
            "about" if v.is_string() => continue,
            "about" => return fail(format!("{path}.about"), "is free text: write a string"),
            "components" if timed => continue,
            "components" => {
                return fail(
                    format!("{path}.components"),
                    "selects equations of a timed pattern (`follows`); a path-only pattern has two: remove it",
                )
            }
            _ => {}
        }
        let (base, deg) = key.strip_suffix("_deg").map_or((key.as_str(), false), |b| (b, true));
        let Some(f) = info.field(base).filter(|f| !deg || f.unit == "rad") else {
            let mut known: Vec<String> = info.fields.iter().map(|f| f.name.to_string()).collect();
            known.extend(info.fields.iter().filter(|f| f.unit == "rad").map(|f| format!("{}_deg", f.name)));
            known.extend(["point", if timed { "follows" } else { "on" }, "about"].map(String::from));
            if timed {
                known.push("components".into());
            }
            let known: Vec<&str> = known.iter().map(String::as_str).collect();
            return fail(
                format!("{path}.{key}"),
                format!(
                    "a {shape} has no field `{key}`{}: write one of {}",
                    did_you_mean(key, known.iter().copied()),
                    list(&known)
                ),
            );
        };
        if fields.iter().any(|(g, _, _)| g.name == f.name) {
            return fail(path, format!("has both `{0}` and `{0}_deg`: keep one", f.name));
        }
        let mut value = scope.field(&format!("{path}.{key}"), v)?;
        if deg {
            if let Field::Scalar(x) = &value {
                value = Field::Scalar(x.mul(&Text::num(std::f64::consts::PI / 180.0)));
            }
        }
        for (what, positive) in [("radius", true), ("a", true), ("b", true), ("pitch", false)] {
            if let (true, Field::Scalar(Text { value: Some(x), .. })) = (f.name == what, &value) {
                if (positive && *x <= 0.0) || *x == 0.0 {
                    let need = if positive { "> 0" } else { "non-zero" };
                    return fail(format!("{path}.{key}"), format!("must be {need} ({}), not {x}", f.unit));
                }
            }
        }
        fields.push((f, key.clone(), value));
    }
    let built = Pattern::build(info.shape, |f| fields.iter().find(|(g, _, _)| g.name == f.name).map(|x| x.2.clone()));
    let curve = built.map_err(|e| match e {
        SpecError::Missing(_) => FileError::new(path, e.to_string()),
        SpecError::Kind(f) => {
            let key = fields.iter().find(|(g, _, _)| g.name == f.name).map_or(f.name, |x| x.1.as_str());
            let what = match (f.kind, key.ends_with("_deg")) {
                (FieldKind::Scalar, true) => format!("`{key}` is a number (deg), not a vector"),
                _ => e.to_string(),
            };
            FileError::new(format!("{path}.{key}"), what)
        }
    })?;
    if let gpme::runtime::pattern::Pattern::Line { from, to } = &curve {
        let same = (0..3).all(|r| from[r].value.is_some() && from[r].value == to[r].value);
        if same {
            return fail(path, "a line needs `from` and `to` apart");
        }
    }
    let at = point(p);
    let residuals: Vec<(String, Text)> = if timed {
        let pos = curve.position(&Text::var("s"));
        let xyz = ["x", "y", "z"];
        components(path, e.get("components"))?.into_iter().map(|r| (xyz[r].to_string(), at[r].sub(&pos[r]))).collect()
    } else {
        let [a, b] = curve.on_path(&at);
        vec![("1".into(), a), ("2".into(), b)]
    };
    push(path, name, residuals, out)?;
    out.tasks.push(format!(
        "{name}: {p} {} {shape}{}",
        if timed { "follows" } else { "on" },
        if timed { " (timed)" } else { "" }
    ));
    if timed && out.timed.is_none() {
        out.timed = Some(name.to_string());
    }
    Ok(())
}

fn no_kind<T>(path: &str) -> Result<T, FileError> {
    fail(
        path,
        "write `\"follows\": \"line\"` (timed) or `\"on\": \"circle\"` (path only) with a `point`, or `link`, `axis` and `along` to hold an axis",
    )
}

fn push(path: &str, name: &str, residuals: Vec<(String, Text)>, out: &mut Lowered) -> Result<(), FileError> {
    for (suffix, r) in residuals {
        if !r.finite {
            return fail(path, "is degenerate: a direction is zero, `x_axis` is along `normal`, or `from` equals `to`");
        }
        out.equations.push(Equation {
            name: format!("{name}_{suffix}"),
            text: format!("{} = 0", r.text),
            pattern: true,
        });
    }
    Ok(())
}

/// An axis entry: `{"link": 6, "axis": "z", "along": [0, 0, -1]}`.
fn axis(scope: &Scope, name: &str, path: &str, e: &Map<String, Value>, out: &mut Lowered) -> Result<(), FileError> {
    const KEYS: [&str; 4] = ["link", "axis", "along", "about"];
    for (key, v) in e {
        if !KEYS.contains(&key.as_str()) {
            return fail(
                format!("{path}.{key}"),
                format!(
                    "an axis entry has no field `{key}`{}: write `link`, `axis` and `along`",
                    did_you_mean(key, KEYS)
                ),
            );
        }
        if key == "about" && !v.is_string() {
            return fail(format!("{path}.about"), "is free text: write a string");
        }
    }
    let (Some(link_v), Some(axis_v), Some(along_v)) = (e.get("link"), e.get("axis"), e.get("along")) else {
        let missing: Vec<&str> = KEYS[..3].iter().copied().filter(|k| !e.contains_key(*k)).collect();
        return fail(path, format!("holding an axis needs `link`, `axis` and `along`: add {}", list(&missing)));
    };
    let n = scope.joints;
    let link = match link_v.as_u64() {
        Some(l) if (1..=n as u64).contains(&l) => l as usize,
        _ => return fail(format!("{path}.link"), format!("must be a link, 1 to {n}, not {link_v}")),
    };
    let Some(r) = axis_v.as_str().and_then(axis_index) else {
        return fail(
            format!("{path}.axis"),
            format!("`{}` is not an axis: write \"x\", \"y\" or \"z\"", shown(axis_v)),
        );
    };
    let Field::Vector(along) = scope.field(&format!("{path}.along"), along_v)? else {
        return fail(format!("{path}.along"), "`along` is a 3-vector: write `[x, y, z]`");
    };
    let (origin, tip) = (format!("{name}_origin"), format!("{name}_axis"));
    for p in [&origin, &tip] {
        if scope.points.contains(&p.as_str()) {
            return fail(path, format!("needs a point `{p}` of its own, but `points` declares one: rename either"));
        }
    }
    let mut unit = [0.0; 3];
    unit[r] = 1.0;
    out.points.push(SyntheticPoint { name: origin.clone(), link: link - 1, position: [0.0; 3] });
    out.points.push(SyntheticPoint { name: tip.clone(), link: link - 1, position: unit });
    let (o, a) = (point(&origin), point(&tip));
    let direction = [a[0].sub(&o[0]), a[1].sub(&o[1]), a[2].sub(&o[2])];
    let [e1, e2] = axis_along(&direction, &along);
    push(path, name, vec![("1".into(), e1), ("2".into(), e2)], out)?;
    let written: Vec<String> = match along_v {
        Value::Array(a) => a.iter().map(shown).collect(),
        _ => vec![],
    };
    out.tasks.push(format!("{name}: link {link} {} along [{}]", ["x", "y", "z"][r], written.join(", ")));
    Ok(())
}

impl ModelFile {
    /// The constraints as equations: text entries as written, pattern entries lowered; checks
    /// every key of a pattern entry and the `time_law` that timed patterns need.
    pub fn lower_constraints(&self) -> Result<Lowered, FileError> {
        let scope = Scope {
            constants: self
                .constraints
                .iter()
                .filter_map(|(k, v)| match v {
                    ConstraintEntry::Value(x) => Some((k.as_str(), *x)),
                    _ => None,
                })
                .collect(),
            points: self.points.iter().map(|(k, _)| k.as_str()).collect(),
            joints: self.joints.len(),
        };
        let mut out = Lowered::default();
        for (name, entry) in self.constraints.iter() {
            let path = format!("constraints.{name}");
            match entry {
                ConstraintEntry::Value(_) => {}
                ConstraintEntry::Text(_) if name == "about" => {}
                ConstraintEntry::Text(text) => {
                    out.equations.push(Equation { name: name.clone(), text: text.clone(), pattern: false })
                }
                ConstraintEntry::Task(e) => {
                    if !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                        return fail(
                            path,
                            "name a pattern entry with letters, digits and `_` (it names equations and points)",
                        );
                    }
                    if e.contains_key("follows") || e.contains_key("on") {
                        pattern(&scope, name, &path, e, &mut out)?;
                    } else if ["link", "axis", "along"].iter().any(|k| e.contains_key(*k)) {
                        axis(&scope, name, &path, e, &mut out)?;
                    } else {
                        no_kind(&path)?;
                    }
                }
            }
        }
        Ok(out)
    }

    /// The `time_law` section as a law, checked; `None` when absent.
    pub fn time_law(&self) -> Result<Option<TimeLaw>, FileError> {
        let Some(t) = &self.time_law else { return Ok(None) };
        let Some(mut law) = TimeLaw::of_kind(&t.law, t.duration) else {
            return fail(
                "time_law.law",
                format!(
                    "unknown law `{}`{}: write one of {}",
                    t.law,
                    did_you_mean(&t.law, TimeLaw::KINDS),
                    list(&TimeLaw::KINDS)
                ),
            );
        };
        for (key, v) in [("accel_fraction", t.accel_fraction), ("jerk_fraction", t.jerk_fraction)] {
            if let Some(x) = v {
                if law.set_param(key, x).is_err() {
                    return fail(format!("time_law.{key}"), format!("a {} law has no `{key}`: remove it", t.law));
                }
            }
        }
        law.validate().map_err(|e| {
            let key = match e {
                TimeLawError::Duration => "T",
                TimeLawError::AccelFraction => "accel_fraction",
                TimeLawError::JerkFraction => "jerk_fraction",
            };
            FileError::new(format!("time_law.{key}"), e.to_string())
        })?;
        Ok(Some(law))
    }

    /// The time law checked against the patterns: required by a timed one, else refused.
    pub(super) fn check_time_law(&self, lowered: &Lowered) -> Result<(), FileError> {
        let law = self.time_law()?;
        match (&lowered.timed, law) {
            (Some(name), None) => fail(
                format!("constraints.{name}"),
                "a timed pattern (`follows`) needs a top-level `time_law`, e.g. \"time_law\": {\"law\": \"quintic\", \"T\": 1.0}",
            ),
            (None, Some(_)) => fail(
                "time_law",
                "no constraint follows a pattern: remove `time_law`, or time a pattern with `follows`",
            ),
            _ => Ok(()),
        }
    }
}
