//! The patterns' geometry: the timed position `p(s)` and the path-only equations.

use crate::spec::{Field, FieldInfo, FieldKind, Shape, ShapeInfo, SpecError};
use crate::{add, cross, dot, least_aligned, normals, scale, sub, unit, Scalar, Vec3};

/// A plane curve's frame: centre, unit normal `n`, the unit direction `u` of angle 0 and
/// `v = n x u`.
#[derive(Clone, Debug, PartialEq)]
struct Frame<S> {
    center: Vec3<S>,
    n: Vec3<S>,
    u: Vec3<S>,
    v: Vec3<S>,
}

impl<S: Scalar> Frame<S> {
    fn new(center: Vec3<S>, normal: &Vec3<S>, x_axis: Option<&Vec3<S>>) -> Frame<S> {
        let n = unit(normal);
        let e = match x_axis {
            Some(x) => x.clone(),
            None => least_aligned(normal),
        };
        // The part of x_axis in the plane.
        let u = unit(&sub(&e, &scale(&n, &dot(&e, &n))));
        let v = cross(&n, &u);
        Frame { center, n, u, v }
    }

    /// `center + (a cos t) u + (b sin t) v`.
    fn at(&self, a: &S, b: &S, angle: &S) -> Vec3<S> {
        let along_u = scale(&self.u, &a.mul(&angle.cos()));
        let along_v = scale(&self.v, &b.mul(&angle.sin()));
        add(&self.center, &add(&along_u, &along_v))
    }
}

/// A curve with its numbers (literals, parameters or plain `f64`s).
#[derive(Clone, Debug, PartialEq)]
pub enum Pattern<S> {
    Line { from: Vec3<S>, to: Vec3<S> },
    Circle { frame: FrameFields<S>, radius: S },
    Ellipse { frame: FrameFields<S>, a: S, b: S },
    Helix { frame: FrameFields<S>, radius: S, pitch: S },
}

/// The fields every plane curve shares.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameFields<S> {
    pub center: Vec3<S>,
    pub normal: Vec3<S>,
    pub x_axis: Option<Vec3<S>>,
    pub start: S,
    pub end: S,
}

impl<S: Scalar> FrameFields<S> {
    fn frame(&self) -> Frame<S> {
        Frame::new(self.center.clone(), &self.normal, self.x_axis.as_ref())
    }

    /// The angle at `s`: `start + s (end - start)`.
    fn angle(&self, s: &S) -> S {
        self.start.add(&s.mul(&self.end.sub(&self.start)))
    }
}

/// A field by name, checked against the shape's table.
type Lookup<'a, S> = dyn FnMut(&str) -> Result<Option<Field<S>>, SpecError> + 'a;

impl<S: Scalar> Pattern<S> {
    /// A pattern from its fields; `field` returns what was written for a field, or `None`.
    /// The caller rejects names the shape does not have (see [`ShapeInfo::field`]).
    pub fn build(
        shape: Shape,
        mut field: impl FnMut(&'static FieldInfo) -> Option<Field<S>>,
    ) -> Result<Self, SpecError> {
        let info = ShapeInfo::of(shape);
        let mut get = |name: &str| -> Result<Option<Field<S>>, SpecError> {
            // Every name asked for here is in the table.
            let Some(f) = info.field(name) else { return Ok(None) };
            let v = field(f);
            match (&v, f.kind) {
                (Some(Field::Vector(_)), FieldKind::Scalar) | (Some(Field::Scalar(_)), FieldKind::Vector) => {
                    Err(SpecError::Kind(f))
                }
                (None, _) if f.default.is_none() => Err(SpecError::Missing(f)),
                _ => Ok(v),
            }
        };
        fn vector<S>(v: Option<Field<S>>) -> Option<Vec3<S>> {
            match v {
                Some(Field::Vector(x)) => Some(x),
                _ => None,
            }
        }
        fn number<S>(v: Option<Field<S>>) -> Option<S> {
            match v {
                Some(Field::Scalar(x)) => Some(x),
                _ => None,
            }
        }
        let zero = || [S::num(0.0), S::num(0.0), S::num(0.0)];
        let frame = |get: &mut Lookup<'_, S>| -> Result<FrameFields<S>, SpecError> {
            let center = vector(get("center")?).unwrap_or_else(zero);
            let normal = vector(get("normal")?).unwrap_or_else(|| [S::num(0.0), S::num(0.0), S::num(1.0)]);
            let x_axis = vector(get("x_axis")?);
            let start = number(get("start")?).unwrap_or_else(|| S::num(0.0));
            let end = number(get("end")?).unwrap_or_else(|| start.add(&S::pi().mul(&S::num(2.0))));
            Ok(FrameFields { center, normal, x_axis, start, end })
        };
        Ok(match shape {
            Shape::Line => Pattern::Line {
                from: vector(get("from")?).unwrap_or_else(zero),
                to: vector(get("to")?).unwrap_or_else(zero),
            },
            Shape::Circle => {
                let radius = number(get("radius")?).unwrap_or_else(|| S::num(0.0));
                Pattern::Circle { frame: frame(&mut get)?, radius }
            }
            Shape::Ellipse => {
                let a = number(get("a")?).unwrap_or_else(|| S::num(0.0));
                let b = number(get("b")?).unwrap_or_else(|| S::num(0.0));
                Pattern::Ellipse { frame: frame(&mut get)?, a, b }
            }
            Shape::Helix => {
                let radius = number(get("radius")?).unwrap_or_else(|| S::num(0.0));
                let pitch = number(get("pitch")?).unwrap_or_else(|| S::num(0.0));
                Pattern::Helix { frame: frame(&mut get)?, radius, pitch }
            }
        })
    }

    pub fn shape(&self) -> Shape {
        match self {
            Pattern::Line { .. } => Shape::Line,
            Pattern::Circle { .. } => Shape::Circle,
            Pattern::Ellipse { .. } => Shape::Ellipse,
            Pattern::Helix { .. } => Shape::Helix,
        }
    }

    /// The point of the curve at `s` (0 at its start, 1 at its end): the timed mode's
    /// constraints are `P - p(s) = 0`.
    pub fn position(&self, s: &S) -> Vec3<S> {
        match self {
            Pattern::Line { from, to } => add(from, &scale(&sub(to, from), s)),
            Pattern::Circle { frame, radius } => frame.frame().at(radius, radius, &frame.angle(s)),
            Pattern::Ellipse { frame, a, b } => frame.frame().at(a, b, &frame.angle(s)),
            Pattern::Helix { frame, radius, pitch } => {
                let angle = frame.angle(s);
                let f = frame.frame();
                let rise = pitch.mul(&angle).div(&S::pi().mul(&S::num(2.0)));
                add(&f.at(radius, radius, &angle), &scale(&f.n, &rise))
            }
        }
    }

    /// The path-only mode: two equations, zero exactly when `p` is on the curve (on the whole
    /// circle or ellipse of an arc; on the whole line through a segment). Each is a distance in
    /// metres near the curve (the ellipse's first equation is dimensionless, as in eq. 9).
    pub fn on_path(&self, p: &Vec3<S>) -> [S; 2] {
        match self {
            Pattern::Line { from, to } => {
                let w = sub(p, from);
                let [n1, n2] = normals(&sub(to, from));
                [dot(&n1, &w), dot(&n2, &w)]
            }
            Pattern::Circle { frame, radius } => {
                let f = frame.frame();
                let w = sub(p, &f.center);
                [dot(&w, &w).sqrt().sub(radius), dot(&f.n, &w)]
            }
            Pattern::Ellipse { frame, a, b } => {
                // (x/a)^2 + (y/b)^2 - 1 in the ellipse's axes, and the height above its plane:
                // for the paper's ellipse exactly its eq. 9.
                let f = frame.frame();
                let w = sub(p, &f.center);
                let x = dot(&f.u, &w).div(a);
                let y = dot(&f.v, &w).div(b);
                [x.mul(&x).add(&y.mul(&y)).sub(&S::num(1.0)), dot(&f.n, &w)]
            }
            Pattern::Helix { frame, radius, pitch } => {
                // At height h along the axis the helix is at angle 2 pi h / pitch.
                let f = frame.frame();
                let w = sub(p, &f.center);
                let angle = dot(&f.n, &w).mul(&S::pi().mul(&S::num(2.0))).div(pitch);
                [dot(&f.u, &w).sub(&radius.mul(&angle.cos())), dot(&f.v, &w).sub(&radius.mul(&angle.sin()))]
            }
        }
    }
}

/// A link axis `axis` (a direction in the base frame, e.g. the difference of two points on the
/// link) held along `direction`: two equations, its components along two normals of
/// `direction`. They also vanish for the opposite direction, which is a different branch: the
/// start configuration picks it.
pub fn axis_along<S: Scalar>(axis: &Vec3<S>, direction: &Vec3<S>) -> [S; 2] {
    let [n1, n2] = normals(direction);
    [dot(&n1, axis), dot(&n2, axis)]
}
