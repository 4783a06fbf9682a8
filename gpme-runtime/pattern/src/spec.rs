//! What each pattern is called and which fields it takes, with units and defaults: the one
//! table that the macro, model files and `gpme patterns` read.

/// The curves a point can follow.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    Line,
    Circle,
    Ellipse,
    Helix,
}

/// Whether a field is a 3-vector or a number.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FieldKind {
    Vector,
    Scalar,
}

/// One field of a pattern.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FieldInfo {
    pub name: &'static str,
    pub kind: FieldKind,
    /// `m`, `rad`, `m/turn`, or `-` for a direction (any length).
    pub unit: &'static str,
    /// The default, in words; `None`: the field is required.
    pub default: Option<&'static str>,
    pub about: &'static str,
}

/// One pattern: its name as written, what it is, its fields.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ShapeInfo {
    pub shape: Shape,
    pub name: &'static str,
    pub about: &'static str,
    pub fields: &'static [FieldInfo],
}

impl ShapeInfo {
    pub fn field(&self, name: &str) -> Option<&'static FieldInfo> {
        self.fields.iter().find(|f| f.name == name)
    }

    pub fn by_name(name: &str) -> Option<&'static ShapeInfo> {
        SHAPES.iter().find(|s| s.name == name)
    }

    pub fn of(shape: Shape) -> &'static ShapeInfo {
        match shape {
            Shape::Line => &SHAPES[0],
            Shape::Circle => &SHAPES[1],
            Shape::Ellipse => &SHAPES[2],
            Shape::Helix => &SHAPES[3],
        }
    }
}

const fn vector(
    name: &'static str,
    unit: &'static str,
    default: Option<&'static str>,
    about: &'static str,
) -> FieldInfo {
    FieldInfo { name, kind: FieldKind::Vector, unit, default, about }
}

const fn scalar(
    name: &'static str,
    unit: &'static str,
    default: Option<&'static str>,
    about: &'static str,
) -> FieldInfo {
    FieldInfo { name, kind: FieldKind::Scalar, unit, default, about }
}

const CENTER: FieldInfo = vector("center", "m", None, "centre, in the base frame");
const NORMAL: FieldInfo = vector("normal", "-", Some("[0, 0, 1]"), "normal of the curve's plane (the helix's axis)");
const X_AXIS: FieldInfo = vector(
    "x_axis",
    "-",
    Some("the base axis least aligned with normal, made perpendicular to it"),
    "direction of angle 0 in the plane",
);
const START: FieldInfo = scalar("start", "rad", Some("0"), "angle at s = 0, from x_axis about normal");
const END: FieldInfo = scalar("end", "rad", Some("start + 2 pi"), "angle at s = 1 (an arc ends short of a full turn)");

/// Every pattern, in the order `gpme patterns` lists them.
pub const SHAPES: [ShapeInfo; 4] = [
    ShapeInfo {
        shape: Shape::Line,
        name: "line",
        about: "straight segment from `from` (s = 0) to `to` (s = 1)",
        fields: &[vector("from", "m", None, "start point"), vector("to", "m", None, "end point")],
    },
    ShapeInfo {
        shape: Shape::Circle,
        name: "circle",
        about: "circle or arc: center + radius (cos a, sin a) in the plane, a from start to end",
        fields: &[CENTER, scalar("radius", "m", None, "radius"), NORMAL, X_AXIS, START, END],
    },
    ShapeInfo {
        shape: Shape::Ellipse,
        name: "ellipse",
        about: "ellipse or arc of one: center + (a cos t) x_axis + (b sin t) (normal x x_axis), t from start to end",
        fields: &[
            CENTER,
            scalar("a", "m", None, "semi-axis along x_axis"),
            scalar("b", "m", None, "the other semi-axis"),
            NORMAL,
            X_AXIS,
            START,
            END,
        ],
    },
    ShapeInfo {
        shape: Shape::Helix,
        name: "helix",
        about: "helix about normal through center: the circle's point lifted by pitch a / (2 pi) along normal",
        fields: &[
            CENTER,
            scalar("radius", "m", None, "radius"),
            scalar("pitch", "m/turn", None, "rise per turn along normal"),
            NORMAL,
            X_AXIS,
            START,
            END,
        ],
    },
];

/// A field's value.
#[derive(Clone, Debug, PartialEq)]
pub enum Field<S> {
    Vector([S; 3]),
    Scalar(S),
}

/// A pattern's fields do not fit it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpecError {
    /// A required field is missing.
    Missing(&'static FieldInfo),
    /// A vector where a number belongs, or the other way round.
    Kind(&'static FieldInfo),
}

impl core::fmt::Display for SpecError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            SpecError::Missing(x) => write!(f, "missing field `{}` ({})", x.name, x.about),
            SpecError::Kind(x) => match x.kind {
                FieldKind::Vector => write!(f, "`{}` is a 3-vector: write `[x, y, z]`", x.name),
                FieldKind::Scalar => write!(f, "`{}` is a number ({}), not a vector", x.name, x.unit),
            },
        }
    }
}
