//! Loading a [`NumericModel`] from JSON in the schema of `shared/models/*.json`.

use std::fmt;

use nalgebra::{Matrix3, Vector3};
use serde_json::Value;

use super::{Chain, Convention, Expr, Joint, NumericConstraint, NumericModel, NumericPoint};
use crate::JointKind;

/// What is wrong with a model file, with the JSON path of the offending entry.
#[derive(Debug)]
pub struct LoadError {
    pub path: String,
    pub message: String,
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.path.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.path, self.message)
        }
    }
}

impl std::error::Error for LoadError {}

fn err<T>(path: &str, message: impl Into<String>) -> Result<T, LoadError> {
    Err(LoadError { path: path.to_string(), message: message.into() })
}

fn num(v: &Value, path: &str) -> Result<f64, LoadError> {
    match v.as_f64() {
        Some(x) if x.is_finite() => Ok(x),
        _ => err(path, "expected a finite number"),
    }
}

fn vec3(v: &Value, path: &str) -> Result<Vector3<f64>, LoadError> {
    match v.as_array() {
        Some(a) if a.len() == 3 => Ok(Vector3::new(
            num(&a[0], &format!("{path}[0]"))?,
            num(&a[1], &format!("{path}[1]"))?,
            num(&a[2], &format!("{path}[2]"))?,
        )),
        _ => err(path, "expected an array of three numbers"),
    }
}

/// An angle given as `KEY_deg` or `KEY` (radians, or a coordinate name).
fn angle_or_coord(j: &Value, key: &str, path: &str) -> Result<Result<f64, String>, LoadError> {
    if let Some(v) = j.get(format!("{key}_deg")) {
        return Ok(Ok(num(v, &format!("{path}.{key}_deg"))?.to_radians()));
    }
    match j.get(key) {
        Some(Value::String(s)) => Ok(Err(s.clone())),
        Some(v) => Ok(Ok(num(v, &format!("{path}.{key}"))?)),
        None => err(path, format!("missing `{key}` (or `{key}_deg`)")),
    }
}

impl NumericModel {
    /// Parses a model file's text.
    pub fn from_json_str(text: &str) -> Result<NumericModel, LoadError> {
        let v: Value = serde_json::from_str(text)
            .map_err(|e| LoadError { path: String::new(), message: format!("not valid JSON: {e}") })?;
        NumericModel::from_json(&v)
    }

    pub fn from_json(v: &Value) -> Result<NumericModel, LoadError> {
        let name = v.get("name").and_then(Value::as_str).unwrap_or("model").to_string();
        let convention = match v.get("convention").and_then(Value::as_str) {
            None | Some("standard") => Convention::Standard,
            Some("modified") => Convention::Modified,
            Some(c) => return err("convention", format!("`{c}` is neither `standard` nor `modified`")),
        };
        let gravity = match v.get("gravity") {
            Some(g) => vec3(g, "gravity")?,
            None => Vector3::new(0.0, 0.0, -9.81),
        };
        let Some(jv) = v.get("joints").and_then(Value::as_array) else {
            return err("joints", "missing array of joints");
        };
        if jv.is_empty() {
            return err("joints", "a model needs at least one joint");
        }
        let mut coordinates: Vec<String> = match v.get("coordinates").and_then(Value::as_array) {
            Some(c) => c.iter().map(|s| s.as_str().unwrap_or("").to_string()).collect(),
            None => vec![],
        };
        let mut joints = Vec::new();
        for (i, j) in jv.iter().enumerate() {
            let path = format!("joints[{i}]");
            let kind = match j.get("type").and_then(Value::as_str) {
                Some("revolute") => JointKind::Revolute,
                Some("prismatic") => JointKind::Prismatic,
                _ => return err(&path, "`type` must be `revolute` or `prismatic`"),
            };
            let theta = angle_or_coord(j, "theta", &path)?;
            let d = match j.get("d") {
                Some(Value::String(s)) => Err(s.clone()),
                Some(x) => Ok(num(x, &format!("{path}.d"))?),
                None => Ok(0.0),
            };
            let (coord, theta, d) = match (kind, theta, d) {
                (JointKind::Revolute, Err(c), Ok(d)) => (c, 0.0, d),
                (JointKind::Prismatic, Ok(t), Err(c)) => (c, t, 0.0),
                (JointKind::Revolute, ..) => {
                    return err(&path, "a revolute joint has `theta` = its coordinate's name and a numeric `d`")
                }
                (JointKind::Prismatic, ..) => {
                    return err(&path, "a prismatic joint has `d` = its coordinate's name and a numeric `theta`")
                }
            };
            if coordinates.len() <= i {
                coordinates.push(coord.clone());
            } else if coordinates[i] != coord {
                return err(&path, format!("moves `{coord}`, but coordinate {i} is `{}`", coordinates[i]));
            }
            let a = j.get("a").map(|x| num(x, &format!("{path}.a"))).transpose()?.unwrap_or(0.0);
            let alpha = match angle_or_coord(j, "alpha", &path)? {
                Ok(a) => a,
                Err(_) => return err(&path, "`alpha` must be a number"),
            };
            let mass = j.get("mass").map(|x| num(x, &format!("{path}.mass"))).transpose()?.unwrap_or(0.0);
            let com = j.get("com").map(|x| vec3(x, &format!("{path}.com"))).transpose()?.unwrap_or_else(Vector3::zeros);
            let ii = j.get("inertia");
            let get = |k: &str| -> Result<f64, LoadError> {
                match ii.and_then(|i| i.get(k)) {
                    Some(x) => num(x, &format!("{path}.inertia.{k}")),
                    None => Ok(0.0),
                }
            };
            let (xx, yy, zz, xy, xz, yz) = (get("xx")?, get("yy")?, get("zz")?, get("xy")?, get("xz")?, get("yz")?);
            let inertia = Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz);
            joints.push(Joint { kind, theta, d, a, alpha, offset: 0.0, mass, com, inertia });
        }
        let chain = Chain { convention, joints, gravity };
        let n = chain.dof();

        let mut points = Vec::new();
        if let Some(ps) = v.get("points").and_then(Value::as_object) {
            for (pname, p) in ps {
                let path = format!("points.{pname}");
                let link = p.get("link").and_then(Value::as_u64).unwrap_or(0) as usize;
                if link == 0 || link > n {
                    return err(&path, format!("`link` must be 1 to {n}"));
                }
                let position = p
                    .get("position")
                    .map(|x| vec3(x, &format!("{path}.position")))
                    .transpose()?
                    .unwrap_or_else(Vector3::zeros);
                points.push(NumericPoint { name: pname.clone(), link: link - 1, position });
            }
        }

        let mut constraints = Vec::new();
        if let Some(cs) = v.get("constraints").and_then(Value::as_object) {
            let consts: Vec<(String, f64)> =
                cs.iter().filter_map(|(k, v)| v.as_f64().map(|x| (k.clone(), x))).collect();
            let nv = 3 * points.len() + 1;
            let resolve = |name: &str| -> Option<Result<usize, f64>> {
                if name == "t" {
                    return Some(Ok(nv - 1));
                }
                if let Some((_, c)) = consts.iter().find(|(k, _)| k == name) {
                    return Some(Err(*c));
                }
                let (axis, pname) = name.split_once('_')?;
                let r = match axis {
                    "x" => 0,
                    "y" => 1,
                    "z" => 2,
                    _ => return None,
                };
                let k = points.iter().position(|p| p.name == pname)?;
                Some(Ok(3 * k + r))
            };
            // String entries are equations, except the free-text `about`.
            for (cname, c) in cs.iter().filter(|(k, _)| *k != "about") {
                if let Some(text) = c.as_str() {
                    let phi = Expr::parse_equation(text, nv, &resolve)
                        .map_err(|e| LoadError { path: format!("constraints.{cname}"), message: e.to_string() })?;
                    constraints.push(NumericConstraint { name: cname.clone(), phi });
                }
            }
        }
        let independent = match v.get("independent").and_then(Value::as_array) {
            Some(list) => {
                let mut out = Vec::new();
                for s in list {
                    let s = s.as_str().unwrap_or("");
                    match coordinates.iter().position(|c| c == s) {
                        Some(i) => out.push(i),
                        None => return err("independent", format!("`{s}` is not a coordinate")),
                    }
                }
                out
            }
            None => (0..n).collect(),
        };
        if independent.len() + constraints.len() != n {
            return err(
                "independent",
                format!(
                    "{n} coordinates and {} constraints leave {} independent, but {} are listed",
                    constraints.len(),
                    n - constraints.len().min(n),
                    independent.len()
                ),
            );
        }
        // The tip is the first point a constraint uses, as for generated models.
        let tip = constraints.iter().find_map(|c| (0..points.len()).find(|&k| (0..3).any(|r| c.phi.uses(3 * k + r))));
        Ok(NumericModel { name, coordinates, chain, points, constraints, independent, tip })
    }
}
