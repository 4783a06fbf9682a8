//! Name resolution: syntax expressions to model expressions over typed ids, and the helpers
//! that read a declaration's blocks (each key once, every key known).

use super::constants::{MAX_CONSTANT, MAX_EXPONENT};
use super::{Axis, CoordId, Expr, ParamId, PointId};
use crate::expr::Func;
use crate::num::Num;
use crate::syntax::{Ex, Field, Unit, Value};
use proc_macro2::Span;
use std::collections::BTreeMap;
use syn::Ident;

/// Collects errors so that the user sees all of them at once (serde's `Ctxt`).
#[derive(Default)]
pub(super) struct Ctxt {
    errors: Vec<syn::Error>,
}

impl Ctxt {
    pub(super) fn error(&mut self, span: Span, msg: impl std::fmt::Display) {
        self.errors.push(syn::Error::new(span, msg));
    }

    pub(super) fn has_errors(&self) -> bool {
        !self.errors.is_empty()
    }

    pub(super) fn finish(self) -> Result<(), syn::Error> {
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
pub(super) enum Scope {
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

/// The declared names, in declaration order (their index is their id).
pub(super) struct Names<'a> {
    pub params: &'a [Ident],
    pub coords: &'a [Ident],
    pub points: &'a [Ident],
}

fn position(names: &[Ident], s: &str) -> Option<usize> {
    names.iter().position(|n| *n == s)
}

impl Names<'_> {
    /// Resolves `e`, reporting every name that is unknown or not allowed where it stands. A
    /// subexpression in error becomes `0` so that resolution goes on.
    pub(super) fn resolve(&self, cx: &mut Ctxt, e: &Ex, scope: Scope) -> Expr {
        match e {
            Ex::Num(n, s) => {
                if n.to_f64().abs() > MAX_CONSTANT {
                    cx.error(*s, format!("`{n}` is too large: constants are at most {MAX_CONSTANT:e} in magnitude (change units, or make it a parameter)"));
                    return Expr::Num(Num::ZERO, *s);
                }
                if !n.is_zero() && n.to_f64().abs() < 1.0 / MAX_CONSTANT {
                    cx.error(*s, format!("`{n}` is too small: nonzero constants are at least {:e} in magnitude (write 0, or change units)", 1.0 / MAX_CONSTANT));
                    return Expr::Num(Num::ZERO, *s);
                }
                Expr::Num(*n, *s)
            }
            Ex::BadNum(text, s) => {
                cx.error(*s, non_finite(text));
                Expr::Num(Num::ZERO, *s)
            }
            Ex::Name(id) => self.name(cx, id, scope),
            Ex::Field(p, f) => {
                let span = p.span();
                if scope != Scope::Constraint {
                    cx.error(span, "point coordinates may appear only in constraints");
                    return Expr::Num(Num::ZERO, span);
                }
                let ps = p.to_string();
                let point = position(self.points, &ps);
                if point.is_none() {
                    let names: Vec<String> = self.points.iter().map(|q| q.to_string()).collect();
                    cx.error(
                        span,
                        format!(
                            "constraint on undeclared point `{ps}`: declare it with `point {ps}: link K, [x, y, z];`{}",
                            suggest(&ps, names.iter().map(String::as_str))
                        ),
                    );
                }
                let axis = match f.to_string().as_str() {
                    "x" => Some(Axis::X),
                    "y" => Some(Axis::Y),
                    "z" => Some(Axis::Z),
                    _ => {
                        cx.error(f.span(), format!("a point has coordinates `x`, `y` and `z`, not `{f}`"));
                        None
                    }
                };
                match (point, axis) {
                    (Some(k), Some(axis)) => Expr::PointCoord(PointId::new(k), axis, span),
                    _ => Expr::Num(Num::ZERO, span),
                }
            }
            Ex::Call(f, args) => {
                let name = f.to_string();
                let func = Func::ALL.iter().find(|(n, _)| *n == name).map(|(_, f)| *f);
                if func.is_none() {
                    cx.error(
                        f.span(),
                        format!(
                            "unsupported function `{name}`: the functions are {FUNCTIONS}{}",
                            suggest(&name, Func::ALL.iter().map(|(n, _)| *n))
                        ),
                    );
                } else if args.len() != 1 {
                    cx.error(f.span(), format!("`{name}` takes one argument"));
                }
                let mut resolved: Vec<Expr> = args.iter().map(|a| self.resolve(cx, a, scope)).collect();
                match (func, resolved.pop()) {
                    (Some(func), Some(arg)) if resolved.is_empty() => Expr::Call(func, Box::new(arg), f.span()),
                    _ => Expr::Num(Num::ZERO, f.span()),
                }
            }
            Ex::Neg(x, s) => Expr::Neg(Box::new(self.resolve(cx, x, scope)), *s),
            Ex::Pow(x, k, s) => {
                let x = self.resolve(cx, x, scope);
                match i32::try_from(*k) {
                    Ok(k) if k.abs() <= MAX_EXPONENT => Expr::Pow(Box::new(x), k, *s),
                    _ => {
                        cx.error(*s, format!("exponent {k} is too large: `^` takes an integer between -{MAX_EXPONENT} and {MAX_EXPONENT}"));
                        x
                    }
                }
            }
            Ex::Angle(x, Unit::Rad, _) => self.resolve(cx, x, scope),
            Ex::Angle(x, Unit::Deg, s) => Expr::Deg(Box::new(self.resolve(cx, x, scope)), *s),
            Ex::Bin(l, op, r) => {
                let span = e.span();
                let op = *op;
                let l = self.resolve(cx, l, scope);
                let r = self.resolve(cx, r, scope);
                Expr::Bin(Box::new(l), op, Box::new(r), span)
            }
        }
    }

    fn name(&self, cx: &mut Ctxt, id: &Ident, scope: Scope) -> Expr {
        let s = id.to_string();
        let span = id.span();
        if s == "pi" {
            return Expr::Pi(span);
        }
        if let Some(k) = position(self.params, &s) {
            return Expr::Param(ParamId::new(k), span);
        }
        let coord = position(self.coords, &s);
        if scope == Scope::Constraint {
            if s == "t" {
                return Expr::Time(span);
            }
            if let Some(c) = coord {
                return Expr::Coord(CoordId::new(c), span);
            }
        }
        if coord.is_some() {
            cx.error(
                span,
                format!("coordinate `{s}` cannot appear here: link and point data are constants (use a parameter)"),
            );
        } else if s == "t" {
            cx.error(span, "time `t` may appear only in constraints");
        } else if position(self.points, &s).is_some() {
            cx.error(span, format!("`{s}` is a point: write one of its coordinates, `{s}.x`, `{s}.y` or `{s}.z`"));
        } else {
            let mut cands: Vec<String> = self.params.iter().map(|p| p.to_string()).collect();
            cands.sort();
            if scope == Scope::Constraint {
                cands.extend(self.coords.iter().map(|c| c.to_string()));
            }
            cx.error(
                span,
                format!(
                    "unknown name `{s}`: declare it in `params {{ {s}: VALUE }}`{}",
                    suggest(&s, cands.iter().map(String::as_str))
                ),
            );
        }
        Expr::Num(Num::ZERO, span)
    }
}

/// The message for a literal that is not a finite `f64`.
pub(super) fn non_finite(text: &str) -> String {
    format!("`{text}` is not a finite number: write a number of magnitude at most {MAX_CONSTANT:e}")
}

pub(super) fn zero(span: Span) -> Ex {
    Ex::Num(Num::ZERO, span)
}

/// Fields of a block, each key at most once and every key known.
pub(super) struct Fields<'a> {
    pub map: BTreeMap<String, &'a Field>,
}

impl<'a> Fields<'a> {
    pub(super) fn new(cx: &mut Ctxt, fields: &'a [Field], known: &[&str], what: &str) -> Fields<'a> {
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

    pub(super) fn expr(&self, cx: &mut Ctxt, key: &str) -> Option<Ex> {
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

/// An angle must carry its unit: `90 deg`, `-0.5 rad`.
pub(super) fn angle(cx: &mut Ctxt, e: Option<Ex>, key: &str, span: Span) -> Ex {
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

pub(super) fn vec3(cx: &mut Ctxt, v: Option<&Value>, what: &str, default: Span) -> [Ex; 3] {
    match v {
        None => [zero(default), zero(default), zero(default)],
        Some(Value::List(items, _)) if items.len() == 3 => [items[0].clone(), items[1].clone(), items[2].clone()],
        Some(v) => {
            cx.error(v.span(), format!("`{what}` is a vector of three numbers, e.g. `{what}: [0, 0, 0.1]`"));
            [zero(default), zero(default), zero(default)]
        }
    }
}
