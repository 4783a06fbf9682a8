//! 3-vectors and 3x3 matrices of arena expressions, for writing the recursions as one would write
//! them numerically. Every operation goes through the arena, so zeros and ones of the D-H
//! constants vanish as the recursion is built.

use crate::expr::{Arena, Id};

pub type V3 = [Id; 3];
pub type M3 = [[Id; 3]; 3];

pub fn v_zero(a: &mut Arena) -> V3 {
    let z = a.zero();
    [z, z, z]
}

pub fn m_identity(a: &mut Arena) -> M3 {
    let (z, o) = (a.zero(), a.one());
    [[o, z, z], [z, o, z], [z, z, o]]
}

pub fn v_add(a: &mut Arena, x: V3, y: V3) -> V3 {
    [a.add2(x[0], y[0]), a.add2(x[1], y[1]), a.add2(x[2], y[2])]
}

pub fn v_scale(a: &mut Arena, k: Id, x: V3) -> V3 {
    [a.mul2(k, x[0]), a.mul2(k, x[1]), a.mul2(k, x[2])]
}

pub fn dot(a: &mut Arena, x: V3, y: V3) -> Id {
    let t: Vec<Id> = (0..3).map(|i| a.mul2(x[i], y[i])).collect();
    a.add(&t)
}

pub fn cross(a: &mut Arena, x: V3, y: V3) -> V3 {
    let c = |a: &mut Arena, i: usize, j: usize| {
        let p = a.mul2(x[i], y[j]);
        let q = a.mul2(x[j], y[i]);
        a.sub(p, q)
    };
    [c(a, 1, 2), c(a, 2, 0), c(a, 0, 1)]
}

/// `r x`
pub fn mat_vec(a: &mut Arena, r: &M3, x: V3) -> V3 {
    let row = |a: &mut Arena, i: usize| dot(a, r[i], x);
    [row(a, 0), row(a, 1), row(a, 2)]
}

/// `r^T x`
pub fn mat_t_vec(a: &mut Arena, r: &M3, x: V3) -> V3 {
    let col = |a: &mut Arena, j: usize| dot(a, [r[0][j], r[1][j], r[2][j]], x);
    [col(a, 0), col(a, 1), col(a, 2)]
}

pub fn mat_mul(a: &mut Arena, x: &M3, y: &M3) -> M3 {
    let mut out = [[x[0][0]; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = dot(a, x[i], [y[0][j], y[1][j], y[2][j]]);
        }
    }
    out
}

pub fn transpose(r: &M3) -> M3 {
    let mut out = *r;
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = r[j][i];
        }
    }
    out
}

/// A rigid transform `(R, p)`: `x -> R x + p`.
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    pub r: M3,
    pub p: V3,
}

impl Frame {
    pub fn identity(a: &mut Arena) -> Frame {
        Frame { r: m_identity(a), p: v_zero(a) }
    }

    /// `self * other`
    pub fn then(&self, a: &mut Arena, other: &Frame) -> Frame {
        let r = mat_mul(a, &self.r, &other.r);
        let rp = mat_vec(a, &self.r, other.p);
        Frame { r, p: v_add(a, rp, self.p) }
    }

    pub fn apply(&self, a: &mut Arena, x: V3) -> V3 {
        let rx = mat_vec(a, &self.r, x);
        v_add(a, rx, self.p)
    }

    /// Rotation about z given its sine and cosine.
    pub fn rot_z(a: &mut Arena, s: Id, c: Id) -> Frame {
        let (z, o) = (a.zero(), a.one());
        let ms = a.neg(s);
        Frame { r: [[c, ms, z], [s, c, z], [z, z, o]], p: [z, z, z] }
    }

    /// Rotation about x given its sine and cosine.
    pub fn rot_x(a: &mut Arena, s: Id, c: Id) -> Frame {
        let (z, o) = (a.zero(), a.one());
        let ms = a.neg(s);
        Frame { r: [[o, z, z], [z, c, ms], [z, s, c]], p: [z, z, z] }
    }

    pub fn trans(a: &mut Arena, x: Id, y: Id, zz: Id) -> Frame {
        let mut f = Frame::identity(a);
        f.p = [x, y, zz];
        f
    }
}
