//! Stage 2, model: names resolved into typed ids, joint kinds and conventions as enums, physics
//! checked.
//!
//! This is the only stage that rejects input. Every problem becomes a `syn::Error` at the span of
//! what was written, saying what to write instead, and all of them are reported at once. What it
//! produces holds no syntax tree: expressions are [`Expr`]s over [`ParamId`], [`CoordId`] and
//! [`PointId`], with `Span`s kept only for diagnostics, so no later stage looks a name up.

use crate::expr::Func;
use crate::num::Num;
use proc_macro2::Span;
use syn::Ident;

mod constants;
mod physics;
mod resolve;
mod task;
mod validate;

pub use constants::{MAX_CONSTANT, MAX_EXPONENT};
pub use physics::inertia_problem;
pub use resolve::{suggest, FUNCTIONS};
pub use task::TimeLawDef;
pub use validate::validate;

macro_rules! ids {
    ($($(#[$doc:meta])* $name:ident),* $(,)?) => {$(
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub struct $name(u32);

        impl $name {
            /// Position in declaration order.
            pub fn index(self) -> usize {
                self.0 as usize
            }

            pub(crate) fn new(i: usize) -> $name {
                $name(u32::try_from(i).unwrap_or(u32::MAX))
            }
        }
    )*};
}

ids! {
    /// A declared parameter (a field of the generated `Params`).
    ParamId,
    /// A generalised coordinate, in `coordinates { .. }` order.
    CoordId,
    /// A link, counted from 0 (the declaration counts from 1).
    LinkId,
    /// A declared point.
    PointId,
}

/// The Denavit-Hartenberg convention of the link rows.
///
/// Compile-time twin of `gpme_runtime::numeric::Convention` (the macro cannot depend on the runtime).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Convention {
    /// `T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)`; link frame `i` sits at the distal joint.
    Standard,
    /// Craig's `T_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)`; row `i` holds
    /// `alpha_{i-1}` and `a_{i-1}`, and link frame `i` sits on joint `i`'s axis.
    Modified,
}

/// Compile-time twin of `gpme_runtime::JointKind` (the macro cannot depend on the runtime).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    Revolute,
    Prismatic,
}

/// A coordinate axis of a point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    pub fn index(self) -> usize {
        self as usize
    }
}

/// The four operators, as parsed: a plain enum with no syntax tree in it.
pub use crate::syntax::BinOp;

/// A resolved expression. Angles are in radians except under [`Expr::Deg`], kept apart so that
/// multiples of 90 degrees lower to exact sines and cosines.
#[derive(Clone, Debug)]
pub enum Expr {
    Num(Num, Span),
    Pi(Span),
    /// Time `t` (constraints only).
    Time(Span),
    /// The path parameter `s(t)` of timed patterns, moved by the model's time law.
    PathParam(Span),
    Param(ParamId, Span),
    /// A coordinate (constraints only).
    Coord(CoordId, Span),
    /// `P.x` (constraints only).
    PointCoord(PointId, Axis, Span),
    Call(Func, Box<Expr>, Span),
    Neg(Box<Expr>, Span),
    Bin(Box<Expr>, BinOp, Box<Expr>, Span),
    Pow(Box<Expr>, i32, Span),
    /// A value in degrees.
    Deg(Box<Expr>, Span),
}

impl Expr {
    pub fn span(&self) -> Span {
        match self {
            Expr::Num(_, s)
            | Expr::Pi(s)
            | Expr::Time(s)
            | Expr::PathParam(s)
            | Expr::Param(_, s)
            | Expr::Coord(_, s)
            | Expr::PointCoord(_, _, s)
            | Expr::Call(_, _, s)
            | Expr::Neg(_, s)
            | Expr::Bin(_, _, _, s)
            | Expr::Pow(_, _, s)
            | Expr::Deg(_, s) => *s,
        }
    }

    /// The first point the expression refers to, left to right.
    pub fn first_point(&self) -> Option<PointId> {
        match self {
            Expr::PointCoord(p, _, _) => Some(*p),
            Expr::Call(_, x, _) | Expr::Neg(x, _) | Expr::Pow(x, _, _) | Expr::Deg(x, _) => x.first_point(),
            Expr::Bin(l, _, r, _) => l.first_point().or_else(|| r.first_point()),
            _ => None,
        }
    }

    pub(crate) fn zero() -> Expr {
        Expr::Num(Num::ZERO, Span::call_site())
    }
}

/// One link: its joint and its inertia, all constants as resolved expressions.
#[derive(Clone, Debug)]
pub struct Link {
    pub kind: JointKind,
    /// The coordinate the joint moves.
    pub coord: CoordId,
    /// `d` of a revolute joint or `theta` of a prismatic one: the joint's constant D-H entry.
    pub fixed: Expr,
    pub a: Expr,
    pub alpha: Expr,
    /// Constant added to the coordinate (`theta = q + offset`, or `d = q + offset`).
    pub offset: Option<Expr>,
    pub mass: Expr,
    pub com: [Expr; 3],
    /// `xx, yy, zz, xy, xz, yz`: the inertia tensor's entries about the centre of mass, in link
    /// frame axes (so `xy` is the tensor entry `-∫ x y dm`).
    pub inertia: [Expr; 6],
    /// The joint's travel `[min, max]` (rad or m), where declared.
    pub range: Option<[f64; 2]>,
}

#[derive(Clone, Debug)]
pub struct Point {
    pub name: Ident,
    pub link: LinkId,
    pub position: [Expr; 3],
}

#[derive(Clone, Debug)]
pub struct Constraint {
    pub name: Ident,
    pub lhs: Expr,
    pub rhs: Expr,
}

#[derive(Clone, Debug)]
pub struct Param {
    pub name: Ident,
    pub default: f64,
}

#[derive(Clone, Debug)]
pub struct Coord {
    pub name: Ident,
}

/// A validated model: every name is resolved to an id and allowed where it stands.
#[derive(Clone, Debug)]
pub struct Model {
    pub attrs: Vec<syn::Attribute>,
    pub vis: syn::Visibility,
    pub name: Ident,
    pub convention: Convention,
    pub gravity: [Expr; 3],
    pub params: Vec<Param>,
    pub coords: Vec<Coord>,
    pub links: Vec<Link>,
    pub points: Vec<Point>,
    pub constraints: Vec<Constraint>,
    pub independent: Vec<CoordId>,
    pub dependent: Vec<CoordId>,
    /// The point the constraints refer to first: the tip of a programmed motion.
    pub tip: Option<PointId>,
    /// One line per task constraint (`"path: E follows line (timed)"`).
    pub tasks: Vec<String>,
    /// The law that moves `s` of the timed patterns.
    pub time_law: Option<TimeLawDef>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions() {
        assert_eq!(suggest("psi4", ["psi1", "psi2", "z4"]), "; did you mean `psi1`?");
        assert_eq!(suggest("zzz", ["psi1"]), "");
    }
}
