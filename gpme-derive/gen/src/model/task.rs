//! Task constraints: patterns (`E follows line { .. }`, `E on circle { .. }`) and held axes
//! (`link 6 z along [..]`) lowered into plain constraint equations over the point coordinates
//! and the path parameter `s`, by the geometry of `gpme-pattern`; and the `time_law:` section.

use super::resolve::{suggest, Ctxt, Names, Scope};
use super::{Axis, Constraint, Expr, LinkId, Param, Point, PointId};
use crate::expr::Func;
use crate::num::Num;
use crate::syntax::{AxisDecl, BinOp, Ex, Mode, PathDecl, TimeLawDecl, Value};
use gpme_pattern::{Field, FieldKind, Pattern, Scalar, ShapeInfo, SHAPES};
use proc_macro2::Span;
use syn::Ident;

/// A model expression with its value at the parameters' defaults (`None` where it depends on
/// the point or on `s`): the scalar the patterns are written over.
#[derive(Clone, Debug)]
struct Sym {
    e: Expr,
    value: Option<f64>,
}

fn bin(a: &Sym, op: BinOp, b: &Sym, value: Option<f64>) -> Sym {
    let span = a.e.span();
    Sym { e: Expr::Bin(Box::new(a.e.clone()), op, Box::new(b.e.clone()), span), value }
}

fn call(a: &Sym, f: Func, value: Option<f64>) -> Sym {
    Sym { e: Expr::Call(f, Box::new(a.e.clone()), a.e.span()), value }
}

impl Scalar for Sym {
    fn num(x: f64) -> Sym {
        let n = if x.fract() == 0.0 && x.abs() < 1e15 { Num::int(x as i64) } else { Num::float(x) };
        Sym { e: Expr::Num(n, Span::call_site()), value: Some(x) }
    }
    fn pi() -> Sym {
        Sym { e: Expr::Pi(Span::call_site()), value: Some(core::f64::consts::PI) }
    }
    fn add(&self, o: &Sym) -> Sym {
        bin(self, BinOp::Add, o, self.value.zip(o.value).map(|(a, b)| a + b))
    }
    fn sub(&self, o: &Sym) -> Sym {
        bin(self, BinOp::Sub, o, self.value.zip(o.value).map(|(a, b)| a - b))
    }
    fn mul(&self, o: &Sym) -> Sym {
        bin(self, BinOp::Mul, o, self.value.zip(o.value).map(|(a, b)| a * b))
    }
    fn div(&self, o: &Sym) -> Sym {
        bin(self, BinOp::Div, o, self.value.zip(o.value).map(|(a, b)| a / b))
    }
    fn neg(&self) -> Sym {
        Sym { e: Expr::Neg(Box::new(self.e.clone()), self.e.span()), value: self.value.map(|v| -v) }
    }
    fn sin(&self) -> Sym {
        call(self, Func::Sin, self.value.map(f64::sin))
    }
    fn cos(&self) -> Sym {
        call(self, Func::Cos, self.value.map(f64::cos))
    }
    fn sqrt(&self) -> Sym {
        call(self, Func::Sqrt, self.value.map(f64::sqrt))
    }
    fn value(&self) -> Option<f64> {
        self.value
    }
}

/// The value of a constant expression with every parameter at its default.
fn value(e: &Expr, params: &[Param]) -> Option<f64> {
    Some(match e {
        Expr::Num(n, _) => n.to_f64(),
        Expr::Pi(_) => core::f64::consts::PI,
        Expr::Param(p, _) => params.get(p.index())?.default,
        Expr::Call(f, x, _) => {
            let x = value(x, params)?;
            match f {
                Func::Sin => x.sin(),
                Func::Cos => x.cos(),
                Func::Tan => x.tan(),
                Func::Sqrt => x.sqrt(),
                Func::Exp => x.exp(),
                Func::Ln => x.ln(),
            }
        }
        Expr::Neg(x, _) => -value(x, params)?,
        Expr::Bin(a, op, b, _) => {
            let (a, b) = (value(a, params)?, value(b, params)?);
            match op {
                BinOp::Add => a + b,
                BinOp::Sub => a - b,
                BinOp::Mul => a * b,
                BinOp::Div => a / b,
            }
        }
        Expr::Pow(x, k, _) => value(x, params)?.powi(*k),
        Expr::Deg(x, _) => value(x, params)?.to_radians(),
        Expr::Time(_) | Expr::PathParam(_) | Expr::Coord(..) | Expr::PointCoord(..) => return None,
    })
}

/// What the model stage needs to resolve a task's fields.
pub(super) struct TaskCx<'a> {
    pub names: &'a Names<'a>,
    pub params: &'a [Param],
    pub links: usize,
}

impl TaskCx<'_> {
    fn sym(&self, cx: &mut Ctxt, e: &Ex) -> Sym {
        let e = self.names.resolve(cx, e, Scope::Constant);
        let value = value(&e, self.params);
        Sym { e, value }
    }

    /// A 3-vector; a direction (`direction`) must not be zero.
    fn vector(&self, cx: &mut Ctxt, items: &[Ex], span: Span, what: &str, direction: bool) -> Option<[Sym; 3]> {
        match items {
            [x, y, z] => {
                let v = [self.sym(cx, x), self.sym(cx, y), self.sym(cx, z)];
                if direction && v.iter().all(|c| c.value == Some(0.0)) {
                    cx.error(span, format!("{what} is a direction: it must not be zero"));
                }
                Some(v)
            }
            _ => {
                cx.error(span, format!("{what} is a 3-vector `[x, y, z]`"));
                None
            }
        }
    }
}

fn point_coord(p: PointId, span: Span) -> [Sym; 3] {
    [Axis::X, Axis::Y, Axis::Z].map(|a| Sym { e: Expr::PointCoord(p, a, span), value: None })
}

fn equation(name: &Ident, suffix: &str, lhs: Sym) -> Constraint {
    // `format_ident!` drops a raw identifier's `r#`, which `Ident::new` would reject.
    let name = quote::format_ident!("{}_{}", name, suffix, span = name.span());
    Constraint { name, lhs: lhs.e, rhs: Expr::zero() }
}

/// `E follows SHAPE { .. }` (timed: `E - p(s) = 0`, named `NAME_x`, ...) or `E on SHAPE { .. }`
/// (path only, `NAME_1`, `NAME_2`). Returns the equations and the one-line description.
pub(super) fn lower_path(
    cx: &mut Ctxt,
    tcx: &TaskCx,
    name: &Ident,
    d: &PathDecl,
) -> (Vec<Constraint>, Option<PointId>, String) {
    let shape_name = d.shape.to_string();
    let Some(info) = ShapeInfo::by_name(&shape_name) else {
        cx.error(
            d.shape.span(),
            format!(
                "unknown pattern `{shape_name}`: the patterns are {}{}",
                SHAPES.map(|s| format!("`{}`", s.name)).join(", "),
                suggest(&shape_name, SHAPES.iter().map(|s| s.name))
            ),
        );
        return (vec![], None, String::new());
    };
    for (i, f) in d.fields.iter().enumerate() {
        let k = f.key.to_string();
        if d.fields[..i].iter().any(|g| g.key == f.key) {
            cx.error(f.key.span(), format!("`{k}` is given twice"));
        }
        if info.field(&k).is_none() {
            let names: Vec<&str> = info.fields.iter().map(|f| f.name).collect();
            cx.error(
                f.key.span(),
                format!(
                    "`{shape_name}` has no field `{k}`: its fields are {}{}",
                    names.join(", "),
                    suggest(&k, names.iter().copied())
                ),
            );
        }
    }
    let mut values = Vec::new();
    for f in &d.fields {
        let Some(fi) = info.field(&f.key.to_string()) else { continue };
        let v = match (&f.value, fi.kind) {
            (Value::List(items, span), FieldKind::Vector) => {
                // Directions are the fields without a length unit.
                tcx.vector(cx, items, *span, &format!("`{}`", fi.name), fi.unit == "-").map(Field::Vector)
            }
            (Value::Expr(e), FieldKind::Scalar) => Some(Field::Scalar(tcx.sym(cx, e))),
            (v, FieldKind::Vector) => {
                cx.error(v.span(), format!("`{}` is a 3-vector: write `[x, y, z]` ({})", fi.name, fi.unit));
                None
            }
            (v, FieldKind::Scalar) => {
                cx.error(v.span(), format!("`{}` is a number in {}, e.g. `{}: 0.1`", fi.name, fi.unit, fi.name));
                None
            }
        };
        if let (Some(Field::Scalar(s)), true) = (&v, ["radius", "a", "b"].contains(&fi.name)) {
            if s.value.is_some_and(|x| x <= 0.0 || x.is_nan()) {
                cx.error(f.value.span(), format!("`{}` must be > 0 (m)", fi.name));
            }
        }
        if let (Some(Field::Scalar(s)), "pitch") = (&v, fi.name) {
            if s.value == Some(0.0) {
                cx.error(f.value.span(), "a helix's `pitch` must not be 0: a flat helix is a `circle`");
            }
        }
        if let Some(v) = v {
            values.push((fi.name, v));
        }
    }
    let value_of = |name: &str| match values.iter().find(|(n, _)| *n == name) {
        Some((_, Field::Vector(v))) => Some([v[0].value?, v[1].value?, v[2].value?]),
        _ => None,
    };
    if let (Some(x), Some(n)) = (value_of("x_axis"), value_of("normal").or(Some([0.0, 0.0, 1.0]))) {
        let c = [x[1] * n[2] - x[2] * n[1], x[2] * n[0] - x[0] * n[2], x[0] * n[1] - x[1] * n[0]];
        let (cn, xn, nn) = (
            c.iter().map(|v| v * v).sum::<f64>(),
            x.iter().map(|v| v * v).sum::<f64>(),
            n.iter().map(|v| v * v).sum::<f64>(),
        );
        if cn <= 1e-12 * xn * nn {
            let span = d.fields.iter().find(|f| f.key == "x_axis").map_or(d.fields_span, |f| f.value.span());
            cx.error(span, "`x_axis` lies along `normal`: give a direction in the curve's plane");
        }
    }
    let built = Pattern::build(info.shape, |fi| values.iter().find(|(n, _)| *n == fi.name).map(|(_, v)| v.clone()));
    let pattern = match built {
        Ok(p) => p,
        Err(e) => {
            // A field that was written but rejected above is not also missing.
            let written = match e {
                gpme_pattern::SpecError::Missing(f) => d.fields.iter().any(|x| x.key == f.name),
                gpme_pattern::SpecError::Kind(_) => true,
            };
            if !written {
                cx.error(d.fields_span, format!("{e}, in `{shape_name} {{ .. }}`"));
            }
            return (vec![], None, String::new());
        }
    };
    if let Pattern::Line { from, to } = &pattern {
        let same = (0..3).all(|r| from[r].value.is_some() && from[r].value == to[r].value);
        if same {
            cx.error(d.fields_span, "a line needs `from` and `to` apart");
        }
    }
    let Some(k) = tcx.names.points.iter().position(|p| *p == d.point) else {
        cx.error(
            d.point.span(),
            format!("`{}` is not a declared point: declare it with `point {}: link K, [x, y, z];`", d.point, d.point),
        );
        return (vec![], None, String::new());
    };
    let point = PointId::new(k);
    let p = point_coord(point, d.point.span());
    let (constraints, line) = match d.mode {
        Mode::Timed => {
            let s = Sym { e: Expr::PathParam(d.mode_kw.span()), value: None };
            let at = pattern.position(&s);
            let axes = match &d.components {
                None => vec![0, 1, 2],
                Some((list, span)) => {
                    let mut out = Vec::new();
                    for c in list {
                        match ["x", "y", "z"].iter().position(|a| *c == a) {
                            Some(r) if !out.contains(&r) => out.push(r),
                            Some(_) => cx.error(c.span(), format!("`{c}` is listed twice")),
                            None => cx.error(c.span(), "the components of a point are `x`, `y` and `z`"),
                        }
                    }
                    if out.is_empty() {
                        cx.error(*span, "list the components to constrain, e.g. `E[x, y] follows ..`");
                    }
                    out.sort();
                    out
                }
            };
            let eqs = axes.iter().map(|&r| equation(name, ["x", "y", "z"][r], p[r].sub(&at[r]))).collect();
            let comps = match &d.components {
                Some(_) => format!("[{}]", axes.iter().map(|&r| ["x", "y", "z"][r]).collect::<Vec<_>>().join(", ")),
                None => String::new(),
            };
            (eqs, format!("{name}: {}{comps} follows {shape_name} (timed)", d.point))
        }
        Mode::PathOnly => {
            if let Some((_, span)) = &d.components {
                cx.error(
                    *span,
                    "components apply to timed patterns (`follows`); `on` always gives the curve's two equations",
                );
            }
            let [e1, e2] = pattern.on_path(&p);
            (vec![equation(name, "1", e1), equation(name, "2", e2)], format!("{name}: {} on {shape_name}", d.point))
        }
    };
    (constraints, Some(point), line)
}

/// `link K AXIS along [x, y, z]`: two points on link K (its frame's origin and the unit point
/// of AXIS) stand for the axis, so the point machinery gives its rates; the equations are the
/// axis' components along two normals of the direction, `NAME_1`, `NAME_2`.
pub(super) fn lower_axis(
    cx: &mut Ctxt,
    tcx: &TaskCx,
    name: &Ident,
    d: &AxisDecl,
    first_point: usize,
) -> (Vec<Point>, Vec<Constraint>, String) {
    let k: usize = d.link.base10_parse().unwrap_or(0);
    if k == 0 || k > tcx.links {
        cx.error(d.link.span(), format!("links are numbered 1 to {}", tcx.links));
    }
    let Some(r) = ["x", "y", "z"].iter().position(|a| d.axis == a) else {
        cx.error(d.axis.span(), "a link frame's axes are `x`, `y` and `z`");
        return (vec![], vec![], String::new());
    };
    let Some(direction) = tcx.vector(cx, &d.direction, d.direction_span, "the direction after `along`", true) else {
        return (vec![], vec![], String::new());
    };
    let link = LinkId::new(k.saturating_sub(1));
    let zero = || Expr::Num(Num::ZERO, d.axis.span());
    let mut unit = [zero(), zero(), zero()];
    unit[r] = Expr::Num(Num::ONE, d.axis.span());
    let points = vec![
        Point {
            name: quote::format_ident!("{}_origin", name, span = name.span()),
            link,
            position: [zero(), zero(), zero()],
        },
        Point { name: quote::format_ident!("{}_axis", name, span = name.span()), link, position: unit },
    ];
    let origin = point_coord(PointId::new(first_point), d.axis.span());
    let tip = point_coord(PointId::new(first_point + 1), d.axis.span());
    let axis = [tip[0].sub(&origin[0]), tip[1].sub(&origin[1]), tip[2].sub(&origin[2])];
    let [e1, e2] = gpme_pattern::axis_along(&axis, &direction);
    let shown: Vec<String> = direction.iter().map(|c| c.value.map_or("?".into(), |v| format!("{v}"))).collect();
    let line = format!("{name}: link {k} {} along [{}]", d.axis, shown.join(", "));
    (points, vec![equation(name, "1", e1), equation(name, "2", e2)], line)
}

/// A declared time law, checked: the kind and its numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeLawDef {
    pub kind: &'static str,
    pub duration: f64,
    pub accel_fraction: f64,
    pub jerk_fraction: f64,
}

/// The kinds of time law and the numbers each takes: twin of `gpme_runtime::TimeLaw` (the
/// macro cannot depend on the runtime; emitted code names its variants, so a drift between the
/// two fails to compile).
const LAWS: [(&str, &[&str]); 4] = [
    ("trapezoidal", &["T", "accel_fraction"]),
    ("quintic", &["T"]),
    ("cycloidal", &["T"]),
    ("s_curve", &["T", "accel_fraction", "jerk_fraction"]),
];

pub(super) fn time_law(cx: &mut Ctxt, d: &TimeLawDecl) -> Option<TimeLawDef> {
    let kind = d.kind.to_string();
    let Some(&(kind, keys)) = LAWS.iter().find(|(k, _)| *k == kind) else {
        cx.error(
            d.kind.span(),
            format!(
                "unknown time law `{kind}`: the laws are {}{}",
                LAWS.map(|(k, _)| format!("`{k}`")).join(", "),
                suggest(&kind, LAWS.iter().map(|(k, _)| *k))
            ),
        );
        return None;
    };
    let mut def = TimeLawDef { kind, duration: 0.0, accel_fraction: 0.25, jerk_fraction: 0.25 };
    let mut has_t = false;
    for (i, f) in d.fields.iter().enumerate() {
        let k = f.key.to_string();
        if d.fields[..i].iter().any(|g| g.key == f.key) {
            cx.error(f.key.span(), format!("`{k}` is given twice"));
            continue;
        }
        if !keys.contains(&k.as_str()) {
            cx.error(
                f.key.span(),
                format!("`{kind}` has no `{k}`: it takes {}{}", keys.join(", "), suggest(&k, keys.iter().copied())),
            );
            continue;
        }
        let v = match &f.value {
            Value::Expr(e) => e.literal(),
            _ => None,
        };
        let Some(v) = v else {
            cx.error(
                f.value.span(),
                format!("`{k}` is a literal number, e.g. `{k}: {}`", if k == "T" { "1.0" } else { "0.25" }),
            );
            continue;
        };
        match k.as_str() {
            "T" if v.is_finite() && v > 0.0 => {
                def.duration = v;
                has_t = true;
            }
            "T" => cx.error(f.value.span(), "the duration `T` is a number of seconds > 0"),
            _ if v > 0.0 && v <= 0.5 => {
                if k == "accel_fraction" {
                    def.accel_fraction = v
                } else {
                    def.jerk_fraction = v
                }
            }
            _ => cx.error(f.value.span(), format!("`{k}` is a fraction in (0, 0.5]")),
        }
    }
    if !has_t && d.fields.iter().all(|f| f.key != "T") {
        cx.error(d.kind.span(), format!("say the duration: `time_law: {kind} {{ T: 1.0 }};` (s)"));
    }
    let _ = &d.kw;
    Some(def)
}
