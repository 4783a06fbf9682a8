//! Task patterns: the curves a point can be held on, written once over any [`Scalar`] so that
//! the same geometry becomes symbolic expressions in `gpme_model!` (at compile time), equation
//! text in model files (at run time) and plain numbers in tests (the closed form `p(s)`).
//!
//! A [`Pattern`] gives its constraint equations in two modes:
//! - **path only** ([`Pattern::on_path`]): the point stays on the curve, two equations, and the
//!   motion along it is left to the dynamics, as in the paper (eq. 9: its ellipse);
//! - **timed** ([`Pattern::position`]): the point is at `p(s)`, three equations `P - p(s) = 0`,
//!   with `s(t)` from a time law, `s = 0` at the start of the curve and `s = 1` at its end.
//!
//! [`axis_along`] holds a link's axis along a direction (the tool kept vertical).
//!
//! Directions need not be unit vectors: they are normalised inside the equations. Where a
//! pattern needs a direction of its own (the line's normals, a circle's angle-zero axis), it is
//! built from the base axis least aligned with the given direction, chosen from the numeric
//! value of the direction ([`Scalar::value`]; parameters at their defaults), so the equations
//! stay regular as long as the direction is not turned by more than about 35 degrees from there
//! at run time.
#![no_std]

mod shapes;
mod spec;

pub use shapes::{axis_along, Pattern};
pub use spec::{Field, FieldInfo, FieldKind, Shape, ShapeInfo, SpecError, SHAPES};

/// What a pattern needs of a number: the four operations, `sin`, `cos`, `sqrt`, and, when it is
/// known, its value.
pub trait Scalar: Clone {
    fn num(x: f64) -> Self;
    /// `pi`, kept symbolic where the scalar type can (exact sines of multiples of 90 degrees).
    fn pi() -> Self {
        Self::num(core::f64::consts::PI)
    }
    fn add(&self, o: &Self) -> Self;
    fn sub(&self, o: &Self) -> Self;
    fn mul(&self, o: &Self) -> Self;
    fn div(&self, o: &Self) -> Self;
    fn neg(&self) -> Self;
    fn sin(&self) -> Self;
    fn cos(&self) -> Self;
    fn sqrt(&self) -> Self;
    /// The value, where it does not depend on the point or on `s` (parameters at their
    /// defaults); `None` otherwise.
    fn value(&self) -> Option<f64>;
}

impl Scalar for f64 {
    fn num(x: f64) -> f64 {
        x
    }
    fn add(&self, o: &f64) -> f64 {
        self + o
    }
    fn sub(&self, o: &f64) -> f64 {
        self - o
    }
    fn mul(&self, o: &f64) -> f64 {
        self * o
    }
    fn div(&self, o: &f64) -> f64 {
        self / o
    }
    fn neg(&self) -> f64 {
        -self
    }
    fn sin(&self) -> f64 {
        libm::sin(*self)
    }
    fn cos(&self) -> f64 {
        libm::cos(*self)
    }
    fn sqrt(&self) -> f64 {
        libm::sqrt(*self)
    }
    fn value(&self) -> Option<f64> {
        Some(*self)
    }
}

/// A 3-vector of scalars.
pub type Vec3<S> = [S; 3];

pub(crate) fn dot<S: Scalar>(a: &Vec3<S>, b: &Vec3<S>) -> S {
    a[0].mul(&b[0]).add(&a[1].mul(&b[1])).add(&a[2].mul(&b[2]))
}

pub(crate) fn cross<S: Scalar>(a: &Vec3<S>, b: &Vec3<S>) -> Vec3<S> {
    [
        a[1].mul(&b[2]).sub(&a[2].mul(&b[1])),
        a[2].mul(&b[0]).sub(&a[0].mul(&b[2])),
        a[0].mul(&b[1]).sub(&a[1].mul(&b[0])),
    ]
}

pub(crate) fn sub<S: Scalar>(a: &Vec3<S>, b: &Vec3<S>) -> Vec3<S> {
    [a[0].sub(&b[0]), a[1].sub(&b[1]), a[2].sub(&b[2])]
}

pub(crate) fn scale<S: Scalar>(a: &Vec3<S>, k: &S) -> Vec3<S> {
    [a[0].mul(k), a[1].mul(k), a[2].mul(k)]
}

pub(crate) fn add<S: Scalar>(a: &Vec3<S>, b: &Vec3<S>) -> Vec3<S> {
    [a[0].add(&b[0]), a[1].add(&b[1]), a[2].add(&b[2])]
}

/// `a / |a|` (a symbolic scalar folds the norm of a constant vector).
pub(crate) fn unit<S: Scalar>(a: &Vec3<S>) -> Vec3<S> {
    let norm = dot(a, a).sqrt();
    [a[0].div(&norm), a[1].div(&norm), a[2].div(&norm)]
}

pub(crate) fn values<S: Scalar>(a: &Vec3<S>) -> Option<[f64; 3]> {
    Some([a[0].value()?, a[1].value()?, a[2].value()?])
}

/// The base axis least aligned with `d` (by its value; `x` when the value is unknown or zero).
pub(crate) fn least_aligned<S: Scalar>(d: &Vec3<S>) -> Vec3<S> {
    let v = values(d).unwrap_or([0.0; 3]);
    let mut k = 0;
    for i in 1..3 {
        if libm::fabs(v[i]) < libm::fabs(v[k]) {
            k = i;
        }
    }
    let mut e = [S::num(0.0), S::num(0.0), S::num(0.0)];
    e[k] = S::num(1.0);
    e
}

/// Two unit vectors perpendicular to `d` and to each other.
pub(crate) fn normals<S: Scalar>(d: &Vec3<S>) -> [Vec3<S>; 2] {
    let n1 = unit(&cross(d, &least_aligned(d)));
    let n2 = unit(&cross(&unit(d), &n1));
    [n1, n2]
}

#[cfg(test)]
mod tests;
