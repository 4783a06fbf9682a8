//! Validation: a parsed declaration to a resolved [`Model`], or every error at once.

use super::constants;
use super::physics::inertia_problem;
use super::resolve::{angle, non_finite, suggest, vec3, zero, Ctxt, Fields, Names, Scope};
use super::task::{self, TaskCx};
use super::{Constraint, Convention, Coord, CoordId, Expr, JointKind, Link, LinkId, Model, Param, Point};
use crate::num::Num;
use crate::syntax::{ConstraintBody, Decl, Ex, Mode, Unit, Value};
use proc_macro2::Span;
use std::collections::BTreeMap;
use syn::Ident;

const LINK_KEYS: [&str; 12] =
    ["theta", "d", "a", "alpha", "offset", "mass", "com", "inertia", "unphysical_inertia", "range", "name", "about"];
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
    for (name, default) in &d.params {
        declare(&mut cx, name, "parameter");
        let default = match default.literal() {
            Some(v) => v,
            None => {
                match bad_literal(default) {
                    Some((text, span)) => cx.error(span, non_finite(&text)),
                    None => cx.error(default.span(), "a parameter's default is a number, e.g. `a: 0.3`"),
                }
                0.0
            }
        };
        params.push(Param { name: name.clone(), default });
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
    let param_names: Vec<Ident> = d.params.iter().map(|p| p.0.clone()).collect();
    let names = Names { params: &param_names, coords: &d.coordinates, points: &point_names };

    let gravity = match &gravity {
        None => {
            let s = d.body_span;
            [zero(s), zero(s), Ex::Neg(Box::new(Ex::Num(Num::Rat(981, 100), s)), s)]
        }
        Some(v) => vec3(&mut cx, Some(v), "gravity", d.body_span),
    };
    let gravity = gravity.map(|g| names.resolve(&mut cx, &g, Scope::Constant));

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
                let c = coord_index(&id).unwrap_or(0);
                if used[c] {
                    cx.error(
                        id.span(),
                        format!("coordinate `{id}` already moves another joint: each joint has its own coordinate"),
                    );
                }
                used[c] = true;
                CoordId::new(c)
            }
            Some(e) => {
                cx.error(e.span(), format!("`{var_key}` of a {} joint is its coordinate: write one name from `coordinates {{ .. }}` (a constant offset goes in `offset:`){}", l.kind, match &e { Ex::Name(id) => suggest(&id.to_string(), d.coordinates.iter().map(|c| c.to_string()).collect::<Vec<_>>().iter().map(String::as_str).collect::<Vec<_>>()), _ => String::new() }));
                CoordId::new(0)
            }
            None => {
                cx.error(span, format!("a {} joint needs `{var_key}: COORDINATE`", l.kind));
                CoordId::new(0)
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
        let range = f.map.get("range").and_then(|f| travel(&mut cx, &f.value, kind));
        let mut r = |e: &Ex| names.resolve(&mut cx, e, Scope::Constant);
        let (fixed, a, alpha) = (r(&fixed), r(&a), r(&alpha));
        let (mass, com, inertia) = (r(&mass), com.each_ref().map(&mut r), inertia.each_ref().map(&mut r));
        let offset = offset.as_ref().map(r);
        links.push(Link { kind, coord, fixed, a, alpha, offset, mass, com, inertia, range });
    }

    let mut points = Vec::new();
    for p in &d.points {
        let k: usize = p.link.base10_parse().unwrap_or(0);
        if k == 0 || k > d.links.len() {
            cx.error(p.link.span(), format!("links are numbered 1 to {}", d.links.len()));
        }
        let position = match &p.position[..] {
            [x, y, z] => [x, y, z].map(|e| names.resolve(&mut cx, e, Scope::Constant)),
            _ => {
                cx.error(p.span, "a point's position is `[x, y, z]` in its link's frame");
                [0, 1, 2].map(|_| Expr::Num(Num::ZERO, p.span))
            }
        };
        points.push(Point { name: p.name.clone(), link: LinkId::new(k.saturating_sub(1)), position });
    }
    let mut constraints = Vec::new();
    let (mut tasks, mut tip, mut timed) = (Vec::new(), None, None);
    let tcx = TaskCx { names: &names, params: &params, links: d.links.len() };
    for c in &d.constraints {
        match &c.body {
            ConstraintBody::Equation { lhs, rhs } => {
                let lhs = names.resolve(&mut cx, lhs, Scope::Constraint);
                let rhs = names.resolve(&mut cx, rhs, Scope::Constraint);
                tip = tip.or_else(|| lhs.first_point().or_else(|| rhs.first_point()));
                constraints.push(Constraint { name: c.name.clone(), lhs, rhs });
            }
            ConstraintBody::Path(p) => {
                let (eqs, point, line) = task::lower_path(&mut cx, &tcx, &c.name, p);
                if p.mode == Mode::Timed {
                    timed = timed.or(Some(p.mode_kw.span()));
                }
                tip = tip.or(point);
                constraints.extend(eqs);
                tasks.push(line);
            }
            ConstraintBody::Axis(a) => {
                let (pts, eqs, line) = task::lower_axis(&mut cx, &tcx, &c.name, a, points.len());
                for p in &pts {
                    declare(&mut cx, &p.name, "point (of a held axis)");
                }
                points.extend(pts);
                constraints.extend(eqs);
                tasks.push(line);
            }
        }
    }
    let time_law = d.time_law.as_ref().and_then(|t| task::time_law(&mut cx, t));
    // The law's numbers are parameters of the model too (`set_param("T", ..)`).
    if time_law.is_some() {
        for p in &params {
            if ["T", "accel_fraction", "jerk_fraction"].contains(&p.name.to_string().as_str()) {
                cx.error(
                    p.name.span(),
                    format!("`{}` names a number of the time law: choose another name for this parameter", p.name),
                );
            }
        }
    }
    match (&d.time_law, timed) {
        (None, Some(span)) => cx.error(
            span,
            "a timed pattern moves along its curve by a time law: declare one, e.g. `time_law: quintic { T: 1.0 };`",
        ),
        (Some(t), None) => cx.error(
            t.kw.span(),
            "a time law moves timed patterns (`P follows SHAPE { .. }`), and this model has none: remove it",
        ),
        _ => {}
    }

    let n = d.coordinates.len();
    let m = constraints.len();
    let independent: Vec<CoordId> = match &d.independent {
        None if m == 0 => (0..n).map(CoordId::new).collect(),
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
                    Some(i) if out.contains(&CoordId::new(i)) => cx.error(id.span(), format!("`{id}` is listed twice")),
                    Some(i) => out.push(CoordId::new(i)),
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
    let dependent = (0..n).map(CoordId::new).filter(|i| !independent.contains(i)).collect();
    let model = Model {
        attrs: d.attrs,
        vis: d.vis,
        name: d.name,
        convention,
        gravity,
        params,
        coords: d.coordinates.into_iter().map(|name| Coord { name }).collect(),
        links,
        points,
        constraints,
        independent,
        dependent,
        tip,
        tasks,
        time_law,
    };
    // Numbers only once every name resolved: lower everything once, as the later stages will.
    if !cx.has_errors() {
        for (span, msg) in constants::check(&model) {
            cx.error(span, msg);
        }
    }
    cx.finish()?;
    Ok(model)
}

/// The text and span of a literal that is not a finite number, possibly negated.
fn bad_literal(e: &Ex) -> Option<(String, Span)> {
    match e {
        Ex::BadNum(t, s) => Some((t.clone(), *s)),
        Ex::Neg(x, _) => bad_literal(x),
        _ => None,
    }
}

/// A joint's travel `range: [min, max]`: literal angles with a unit for a revolute joint
/// (radians out), literal lengths in m for a prismatic one.
fn travel(cx: &mut Ctxt, v: &Value, kind: JointKind) -> Option<[f64; 2]> {
    let example = match kind {
        JointKind::Revolute => "`range: [-170 deg, 170 deg]`",
        JointKind::Prismatic => "`range: [0, 0.6]` (m)",
    };
    let Value::List(items, span) = v else {
        cx.error(v.span(), format!("a joint's travel is `[min, max]`, e.g. {example}"));
        return None;
    };
    let value = |cx: &mut Ctxt, e: &Ex| -> Option<f64> {
        let v = match (kind, e) {
            (JointKind::Revolute, Ex::Angle(x, unit, _)) => {
                x.literal().map(|v| if *unit == Unit::Deg { v.to_radians() } else { v })
            }
            (JointKind::Revolute, Ex::Neg(x, _)) => match &**x {
                Ex::Angle(y, unit, _) => y.literal().map(|v| -(if *unit == Unit::Deg { v.to_radians() } else { v })),
                _ => None,
            },
            (JointKind::Prismatic, e) => e.literal(),
            _ => None,
        };
        if v.is_none() {
            let what = match kind {
                JointKind::Revolute => "a revolute joint's travel is two literal angles with a unit",
                JointKind::Prismatic => "a prismatic joint's travel is two literal lengths in m",
            };
            cx.error(e.span(), format!("{what}, e.g. {example}"));
        }
        v
    };
    match &items[..] {
        [lo, hi] => {
            let (lo, hi) = (value(cx, lo)?, value(cx, hi)?);
            if lo.is_finite() && hi.is_finite() && lo < hi {
                Some([lo, hi])
            } else {
                cx.error(*span, format!("a joint's travel is `[min, max]` with min < max, e.g. {example}"));
                None
            }
        }
        _ => {
            cx.error(*span, format!("a joint's travel is `[min, max]`, e.g. {example}"));
            None
        }
    }
}
