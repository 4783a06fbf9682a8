//! Stage 2, model: names resolved, joint kinds and conventions as enums, physics checked.
//!
//! This is the only stage that rejects input. Every problem becomes a `syn::Error` at the span of
//! what was written, saying what to write instead, and all of them are reported at once.

use crate::syntax::{Decl, Ex, Field, Value};
use proc_macro2::Span;
use std::collections::BTreeMap;
use syn::Ident;

/// The Denavit-Hartenberg convention of the link rows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Convention {
    /// `T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)`; link frame `i` sits at the distal joint.
    Standard,
    /// Craig's `T_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)`; row `i` holds
    /// `alpha_{i-1}` and `a_{i-1}`, and link frame `i` sits on joint `i`'s axis.
    Modified,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    Revolute,
    Prismatic,
}

/// One link: its joint and its inertia, all constants as (checked) expressions.
#[derive(Clone, Debug)]
pub struct Link {
    pub kind: JointKind,
    /// Index of the coordinate the joint moves.
    pub coord: usize,
    /// `d` of a revolute joint or `theta` of a prismatic one: the joint's constant D-H entry.
    pub fixed: Ex,
    pub a: Ex,
    pub alpha: Ex,
    /// Constant added to the coordinate (`theta = q + offset`, or `d = q + offset`).
    pub offset: Option<Ex>,
    pub mass: Ex,
    pub com: [Ex; 3],
    /// `xx, yy, zz, xy, xz, yz`: the inertia tensor's entries about the centre of mass, in link
    /// frame axes (so `xy` is the tensor entry `-∫ x y dm`).
    pub inertia: [Ex; 6],
}

#[derive(Clone, Debug)]
pub struct Point {
    pub name: Ident,
    /// 0-based link index.
    pub link: usize,
    pub position: [Ex; 3],
}

#[derive(Clone, Debug)]
pub struct Constraint {
    pub name: Ident,
    pub lhs: Ex,
    pub rhs: Ex,
}

#[derive(Clone, Debug)]
pub struct Param {
    pub name: Ident,
    pub default: f64,
}

/// A validated model: every name in every expression is known and allowed where it stands.
#[derive(Clone, Debug)]
pub struct Model {
    pub attrs: Vec<syn::Attribute>,
    pub vis: syn::Visibility,
    pub name: Ident,
    pub convention: Convention,
    pub gravity: [Ex; 3],
    pub params: Vec<Param>,
    pub coords: Vec<Ident>,
    pub links: Vec<Link>,
    pub points: Vec<Point>,
    pub constraints: Vec<Constraint>,
    pub independent: Vec<usize>,
    pub dependent: Vec<usize>,
}

/// Collects errors so that the user sees all of them at once (serde's `Ctxt`).
#[derive(Default)]
struct Ctxt {
    errors: Vec<syn::Error>,
}

impl Ctxt {
    fn error(&mut self, span: Span, msg: impl std::fmt::Display) {
        self.errors.push(syn::Error::new(span, msg));
    }

    fn finish(self) -> Result<(), syn::Error> {
        let mut it = self.errors.into_iter();
        match it.next() {
            None => Ok(()),
            Some(mut first) => {
                for e in it {
                    first.combine(e);
                }
                Err(first)
            }
        }
    }
}

/// The names an expression may use where it stands.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Scope {
    /// Link and point data: parameters only.
    Constant,
    /// Constraints: parameters, coordinates, point coordinates and `t`.
    Constraint,
}

pub const FUNCTIONS: &str = "sin, cos, tan, sqrt, exp, ln";

/// `, did you mean `x`?` for the closest candidate, if any is close.
pub fn suggest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    candidates
        .into_iter()
        .map(|c| (strsim::levenshtein(name, c), c))
        .filter(|(d, c)| *d <= 2.max(c.len() / 3) && *d < name.len().max(1))
        .min()
        .map(|(_, c)| format!("; did you mean `{c}`?"))
        .unwrap_or_default()
}

struct Names<'a> {
    params: &'a BTreeMap<String, ()>,
    coords: &'a [Ident],
    points: &'a [Ident],
}

impl Names<'_> {
    fn check(&self, cx: &mut Ctxt, e: &Ex, scope: Scope) {
        match e {
            Ex::Num(..) => {}
            Ex::Name(id) => {
                let s = id.to_string();
                let ok = s == "pi"
                    || self.params.contains_key(&s)
                    || (scope == Scope::Constraint && (s == "t" || self.coords.iter().any(|c| *c == s)));
                if ok {
                    return;
                }
                if self.coords.iter().any(|c| *c == s) {
                    cx.error(
                        id.span(),
                        format!(
                            "coordinate `{s}` cannot appear here: link and point data are constants (use a parameter)"
                        ),
                    );
                } else if s == "t" {
                    cx.error(id.span(), "time `t` may appear only in constraints");
                } else if self.points.iter().any(|p| *p == s) {
                    cx.error(
                        id.span(),
                        format!("`{s}` is a point: write one of its coordinates, `{s}.x`, `{s}.y` or `{s}.z`"),
                    );
                } else {
                    let mut cands: Vec<&str> = self.params.keys().map(String::as_str).collect();
                    let coord_names: Vec<String> = self.coords.iter().map(|c| c.to_string()).collect();
                    if scope == Scope::Constraint {
                        cands.extend(coord_names.iter().map(String::as_str));
                    }
                    cx.error(
                        id.span(),
                        format!("unknown name `{s}`: declare it in `params {{ {s}: VALUE }}`{}", suggest(&s, cands)),
                    );
                }
            }
            Ex::Field(p, f) => {
                if scope != Scope::Constraint {
                    cx.error(p.span(), "point coordinates may appear only in constraints");
                    return;
                }
                let ps = p.to_string();
                if !self.points.iter().any(|q| *q == ps) {
                    let names: Vec<String> = self.points.iter().map(|q| q.to_string()).collect();
                    cx.error(
                        p.span(),
                        format!(
                            "constraint on undeclared point `{ps}`: declare it with `point {ps}: link K, [x, y, z];`{}",
                            suggest(&ps, names.iter().map(String::as_str))
                        ),
                    );
                }
                if !matches!(f.to_string().as_str(), "x" | "y" | "z") {
                    cx.error(f.span(), format!("a point has coordinates `x`, `y` and `z`, not `{f}`"));
                }
            }
            Ex::Call(f, args) => {
                let name = f.to_string();
                if !crate::expr::Func::ALL.iter().any(|(n, _)| *n == name) {
                    cx.error(
                        f.span(),
                        format!(
                            "unsupported function `{name}`: the functions are {FUNCTIONS}{}",
                            suggest(&name, crate::expr::Func::ALL.iter().map(|(n, _)| *n))
                        ),
                    );
                } else if args.len() != 1 {
                    cx.error(f.span(), format!("`{name}` takes one argument"));
                }
                for a in args {
                    self.check(cx, a, scope);
                }
            }
            Ex::Neg(x, _) | Ex::Pow(x, _, _) | Ex::Angle(x, _, _) => self.check(cx, x, scope),
            Ex::Bin(l, _, r) => {
                self.check(cx, l, scope);
                self.check(cx, r, scope);
            }
        }
    }
}

fn zero(span: Span) -> Ex {
    Ex::Num(crate::num::Num::ZERO, span)
}

/// Fields of a block, each key at most once and every key known.
struct Fields<'a> {
    map: BTreeMap<String, &'a Field>,
}

impl<'a> Fields<'a> {
    fn new(cx: &mut Ctxt, fields: &'a [Field], known: &[&str], what: &str) -> Fields<'a> {
        let mut map = BTreeMap::new();
        for f in fields {
            let k = f.key.to_string();
            if !known.contains(&k.as_str()) {
                cx.error(
                    f.key.span(),
                    format!(
                        "unknown key `{k}` in {what}: expected one of {}{}",
                        known.join(", "),
                        suggest(&k, known.iter().copied())
                    ),
                );
            } else if map.insert(k.clone(), f).is_some() {
                cx.error(f.key.span(), format!("duplicate key `{k}` in {what}"));
            }
        }
        Fields { map }
    }

    fn expr(&self, cx: &mut Ctxt, key: &str) -> Option<Ex> {
        match self.map.get(key).map(|f| &f.value) {
            None => None,
            Some(Value::Expr(e)) => Some(e.clone()),
            Some(v) => {
                cx.error(v.span(), format!("`{key}` takes a single value"));
                None
            }
        }
    }
}

fn angle(cx: &mut Ctxt, e: Option<Ex>, key: &str, span: Span) -> Ex {
    match e {
        None => zero(span),
        Some(e @ Ex::Angle(..)) => e,
        Some(Ex::Neg(x, s)) if matches!(*x, Ex::Angle(..)) => Ex::Neg(x, s),
        Some(e) => {
            let v = e.literal().map(|v| v.to_string()).unwrap_or_else(|| "VALUE".into());
            cx.error(e.span(), format!("`{key}` is an angle: give it a unit, `{key}: {v} deg` or `{key}: {v} rad`"));
            e
        }
    }
}

fn vec3(cx: &mut Ctxt, v: Option<&Value>, what: &str, default: Span) -> [Ex; 3] {
    match v {
        None => [zero(default), zero(default), zero(default)],
        Some(Value::List(items, s)) if items.len() == 3 => [items[0].clone(), items[1].clone(), items[2].clone()],
        Some(v) => {
            cx.error(v.span(), format!("`{what}` is a vector of three numbers, e.g. `{what}: [0, 0, 0.1]`"));
            [zero(default), zero(default), zero(default)]
        }
    }
}

/// Checks a literal rigid-body inertia: mass >= 0, tensor positive semi-definite, and each
/// principal moment at most the sum of the other two. `None` when it is physical.
pub fn inertia_problem(mass: f64, i: [f64; 6]) -> Option<String> {
    if mass < 0.0 {
        return Some(format!("negative mass {mass}"));
    }
    let ev = sym3_eigenvalues(i);
    let scale = ev.iter().fold(0.0f64, |m, e| m.max(e.abs())).max(1e-300);
    let tol = 1e-9 * scale;
    if ev.iter().any(|&e| e < -tol) {
        return Some(format!(
            "inertia tensor is not positive semi-definite (principal moments {:.6}, {:.6}, {:.6})",
            ev[0], ev[1], ev[2]
        ));
    }
    for k in 0..3 {
        let (a, b, c) = (ev[k], ev[(k + 1) % 3], ev[(k + 2) % 3]);
        if a > b + c + tol {
            return Some(format!(
                "principal moments {a:.6}, {b:.6}, {c:.6} break the triangle inequality ({a:.6} > {b:.6} + {c:.6})"
            ));
        }
    }
    None
}

/// Eigenvalues of the symmetric matrix `[[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]`.
fn sym3_eigenvalues([xx, yy, zz, xy, xz, yz]: [f64; 6]) -> [f64; 3] {
    let p1 = xy * xy + xz * xz + yz * yz;
    if p1 == 0.0 {
        return [xx, yy, zz];
    }
    let q = (xx + yy + zz) / 3.0;
    let p2 = (xx - q).powi(2) + (yy - q).powi(2) + (zz - q).powi(2) + 2.0 * p1;
    let p = (p2 / 6.0).sqrt();
    let b = [[(xx - q) / p, xy / p, xz / p], [xy / p, (yy - q) / p, yz / p], [xz / p, yz / p, (zz - q) / p]];
    let det = b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1]) - b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0])
        + b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0]);
    let r = (det / 2.0).clamp(-1.0, 1.0);
    let phi = r.acos() / 3.0;
    let e1 = q + 2.0 * p * phi.cos();
    let e3 = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
    [e1, 3.0 * q - e1 - e3, e3]
}

const LINK_KEYS: [&str; 11] =
    ["theta", "d", "a", "alpha", "offset", "mass", "com", "inertia", "unphysical_inertia", "name", "about"];
const INERTIA_KEYS: [&str; 6] = ["xx", "yy", "zz", "xy", "xz", "yz"];

/// Validates a parsed declaration.
pub fn validate(d: Decl) -> syn::Result<Model> {
    let mut cx = Ctxt::default();
    let mut convention = Convention::Standard;
    let mut gravity = None;
    for s in &d.settings {
        match s.key.to_string().as_str() {
            "convention" => match &s.value {
                Value::Expr(Ex::Name(id)) if id == "standard" => convention = Convention::Standard,
                Value::Expr(Ex::Name(id)) if id == "modified" => convention = Convention::Modified,
                v => cx.error(v.span(), "the convention is `standard` (D-H as in Spong, Corke) or `modified` (Craig)"),
            },
            "gravity" => gravity = Some(s.value.clone()),
            k => cx.error(
                s.key.span(),
                format!(
                    "unknown setting `{k}`: the settings are `convention` and `gravity`{}",
                    suggest(k, ["convention", "gravity"])
                ),
            ),
        }
    }

    // Names, each declared once across parameters, coordinates, points and constraints.
    let mut seen: BTreeMap<String, (&'static str, Span)> = BTreeMap::new();
    let reserved = ["t", "pi", "deg", "rad"];
    let mut declare = |cx: &mut Ctxt, id: &Ident, what: &'static str| {
        let s = id.to_string();
        if reserved.contains(&s.as_str()) {
            cx.error(
                id.span(),
                format!("`{s}` is reserved (time, pi and angle units): choose another name for this {what}"),
            );
        } else if let Some((prev, _)) = seen.get(&s) {
            cx.error(id.span(), format!("duplicate name `{s}`: it already names a {prev}"));
        } else {
            seen.insert(s, (what, id.span()));
        }
    };
    let mut params = Vec::new();
    let mut param_names = BTreeMap::new();
    for (name, default) in &d.params {
        declare(&mut cx, name, "parameter");
        param_names.insert(name.to_string(), ());
        match default.literal() {
            Some(v) => params.push(Param { name: name.clone(), default: v }),
            None => cx.error(default.span(), "a parameter's default is a number, e.g. `a: 0.3`"),
        }
    }
    for c in &d.coordinates {
        declare(&mut cx, c, "coordinate");
    }
    for p in &d.points {
        declare(&mut cx, &p.name, "point");
    }
    for c in &d.constraints {
        declare(&mut cx, &c.name, "constraint");
    }
    let point_names: Vec<Ident> = d.points.iter().map(|p| p.name.clone()).collect();
    let names = Names { params: &param_names, coords: &d.coordinates, points: &point_names };

    let gravity = match &gravity {
        None => {
            let s = d.body_span;
            [zero(s), zero(s), Ex::Neg(Box::new(Ex::Num(crate::num::Num::parse_decimal("9.81").unwrap(), s)), s)]
        }
        Some(v) => vec3(&mut cx, Some(v), "gravity", d.body_span),
    };
    for g in &gravity {
        names.check(&mut cx, g, Scope::Constant);
    }

    if d.links.is_empty() {
        cx.error(
            d.name.span(),
            "a model needs at least one link: add `link revolute { theta: q1, d: 0, a: 0.5, alpha: 0 deg, mass: 1.0 }`",
        );
    }
    if d.links.len() != d.coordinates.len() {
        cx.error(
            d.name.span(),
            format!(
                "{} links but {} coordinates: every joint moves exactly one coordinate",
                d.links.len(),
                d.coordinates.len()
            ),
        );
    }
    let coord_index = |id: &Ident| d.coordinates.iter().position(|c| c == id);
    let mut used = vec![false; d.coordinates.len()];
    let mut links = Vec::new();
    for (li, l) in d.links.iter().enumerate() {
        let kind = match l.kind.to_string().as_str() {
            "revolute" => JointKind::Revolute,
            "prismatic" => JointKind::Prismatic,
            k => {
                cx.error(
                    l.kind.span(),
                    format!(
                        "unknown joint `{k}`: write `link revolute {{ .. }}` or `link prismatic {{ .. }}`{}",
                        suggest(k, ["revolute", "prismatic"])
                    ),
                );
                continue;
            }
        };
        let what = format!("link {}", li + 1);
        let f = Fields::new(&mut cx, &l.fields, &LINK_KEYS, &what);
        let span = l.kw.span();
        let (var_key, fixed_key) = match kind {
            JointKind::Revolute => ("theta", "d"),
            JointKind::Prismatic => ("d", "theta"),
        };
        let coord = match f.expr(&mut cx, var_key) {
            Some(Ex::Name(id)) if coord_index(&id).is_some() => {
                let c = coord_index(&id).unwrap();
                if used[c] {
                    cx.error(
                        id.span(),
                        format!("coordinate `{id}` already moves another joint: each joint has its own coordinate"),
                    );
                }
                used[c] = true;
                c
            }
            Some(e) => {
                cx.error(e.span(), format!("`{var_key}` of a {} joint is its coordinate: write one name from `coordinates {{ .. }}` (a constant offset goes in `offset:`){}", l.kind, match &e { Ex::Name(id) => suggest(&id.to_string(), d.coordinates.iter().map(|c| c.to_string()).collect::<Vec<_>>().iter().map(String::as_str).collect::<Vec<_>>()), _ => String::new() }));
                0
            }
            None => {
                cx.error(span, format!("a {} joint needs `{var_key}: COORDINATE`", l.kind));
                0
            }
        };
        let fixed_raw = f.expr(&mut cx, fixed_key);
        let fixed = match kind {
            JointKind::Revolute => fixed_raw.unwrap_or_else(|| zero(span)),
            JointKind::Prismatic => angle(&mut cx, fixed_raw, "theta", span),
        };
        let alpha_raw = f.expr(&mut cx, "alpha");
        let alpha = angle(&mut cx, alpha_raw, "alpha", span);
        let a = f.expr(&mut cx, "a").unwrap_or_else(|| zero(span));
        let offset = match (kind, f.expr(&mut cx, "offset")) {
            (_, None) => None,
            (JointKind::Revolute, Some(e)) => Some(angle(&mut cx, Some(e), "offset", span)),
            (JointKind::Prismatic, Some(e)) => Some(e),
        };
        let mass = match f.expr(&mut cx, "mass") {
            Some(m) => m,
            None => {
                cx.error(span, format!("{what} needs `mass: KG` (write `mass: 0` for a massless link)"));
                zero(span)
            }
        };
        let com = vec3(&mut cx, f.map.get("com").map(|f| &f.value), "com", span);
        let mut inertia = [zero(span), zero(span), zero(span), zero(span), zero(span), zero(span)];
        match f.map.get("inertia").map(|f| &f.value) {
            None => {}
            Some(Value::Block(fields, _)) => {
                let fi = Fields::new(&mut cx, fields, &INERTIA_KEYS, "an inertia tensor");
                for (k, key) in INERTIA_KEYS.iter().enumerate() {
                    if let Some(e) = fi.expr(&mut cx, key) {
                        inertia[k] = e;
                    }
                }
            }
            Some(v) => cx.error(v.span(), "write the inertia as `inertia: { xx: .., yy: .., zz: .., xy: .., xz: .., yz: .. }` (omitted entries are 0)"),
        }
        let allow = match f.expr(&mut cx, "unphysical_inertia") {
            None => false,
            Some(Ex::Name(id)) if id == "allowed" => true,
            Some(e) => {
                cx.error(e.span(), "write `unphysical_inertia: allowed` to accept an inertia that no rigid body has");
                false
            }
        };
        for e in [&fixed, &a, &alpha, &mass].into_iter().chain(offset.iter()).chain(com.iter()).chain(inertia.iter()) {
            names.check(&mut cx, e, Scope::Constant);
        }
        let lits: Option<Vec<f64>> = std::iter::once(&mass).chain(inertia.iter()).map(Ex::literal).collect();
        if let (Some(v), false) = (lits, allow) {
            if let Some(problem) = inertia_problem(v[0], [v[1], v[2], v[3], v[4], v[5], v[6]]) {
                let at = f
                    .map
                    .get("inertia")
                    .map(|f| f.key.span())
                    .or_else(|| f.map.get("mass").map(|f| f.key.span()))
                    .unwrap_or(span);
                cx.error(at, format!("{what}: {problem}; fix the data, or write `unphysical_inertia: allowed` if this is intended (e.g. a lumped inertia about the joint axis)"));
            }
        }
        links.push(Link { kind, coord, fixed, a, alpha, offset, mass, com, inertia });
    }

    let mut points = Vec::new();
    for p in &d.points {
        let k: usize = p.link.base10_parse().unwrap_or(0);
        if k == 0 || k > d.links.len() {
            cx.error(p.link.span(), format!("links are numbered 1 to {}", d.links.len()));
        }
        if p.position.len() != 3 {
            cx.error(p.span, "a point's position is `[x, y, z]` in its link's frame");
            continue;
        }
        for e in &p.position {
            names.check(&mut cx, e, Scope::Constant);
        }
        points.push(Point {
            name: p.name.clone(),
            link: k.saturating_sub(1),
            position: [p.position[0].clone(), p.position[1].clone(), p.position[2].clone()],
        });
    }
    let mut constraints = Vec::new();
    for c in &d.constraints {
        names.check(&mut cx, &c.lhs, Scope::Constraint);
        names.check(&mut cx, &c.rhs, Scope::Constraint);
        constraints.push(Constraint { name: c.name.clone(), lhs: c.lhs.clone(), rhs: c.rhs.clone() });
    }

    let n = d.coordinates.len();
    let m = constraints.len();
    let independent: Vec<usize> = match &d.independent {
        None if m == 0 => (0..n).collect(),
        None => {
            cx.error(
                d.name.span(),
                format!(
                    "{m} constraints on {n} coordinates: say which {} are independent with `independent {{ .. }}`",
                    n.saturating_sub(m)
                ),
            );
            vec![]
        }
        Some((kw, list)) => {
            if list.len() + m != n {
                cx.error(kw.span(), format!("wrong number of independent coordinates: {n} coordinates and {m} constraints leave {} independent, but {} are listed", n as isize - m as isize, list.len()));
            }
            let mut out = Vec::new();
            for id in list {
                match coord_index(id) {
                    Some(i) if out.contains(&i) => cx.error(id.span(), format!("`{id}` is listed twice")),
                    Some(i) => out.push(i),
                    None => cx.error(
                        id.span(),
                        format!(
                            "`{id}` is not a coordinate{}",
                            suggest(
                                &id.to_string(),
                                d.coordinates
                                    .iter()
                                    .map(|c| c.to_string())
                                    .collect::<Vec<_>>()
                                    .iter()
                                    .map(String::as_str)
                                    .collect::<Vec<_>>()
                            )
                        ),
                    ),
                }
            }
            out
        }
    };
    let dependent = (0..n).filter(|i| !independent.contains(i)).collect();
    cx.finish()?;
    Ok(Model {
        attrs: d.attrs,
        vis: d.vis,
        name: d.name,
        convention,
        gravity,
        params,
        coords: d.coordinates,
        links,
        points,
        constraints,
        independent,
        dependent,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inertia_checks() {
        assert!(inertia_problem(1.0, [1.0, 1.0, 1.0, 0.0, 0.0, 0.0]).is_none());
        assert!(inertia_problem(-1.0, [1.0, 1.0, 1.0, 0.0, 0.0, 0.0]).unwrap().contains("negative mass"));
        assert!(inertia_problem(0.0, [0.0, 0.35, 0.0, 0.0, 0.0, 0.0]).unwrap().contains("triangle"));
        assert!(inertia_problem(1.0, [1.0, 1.0, 1.0, 2.0, 0.0, 0.0]).unwrap().contains("semi-definite"));
        // A rotated rod is fine.
        assert!(inertia_problem(1.0, [0.5, 0.5, 1.0, -0.5, 0.0, 0.0]).is_none());
    }

    #[test]
    fn suggestions() {
        assert_eq!(suggest("psi4", ["psi1", "psi2", "z4"]), "; did you mean `psi1`?");
        assert_eq!(suggest("zzz", ["psi1"]), "");
    }
}
