//! Link inertias about the joint-frame origins, and their regrouping into base parameters.
//!
//! M, h and g are determined by the Lagrangian alone, and a link's kinetic energy is linear in
//! its ten inertial parameters about a point O: `T = m |v_O|^2 / 2 + v_O . (w x h) + w' J w / 2`.
//! Some of them contribute to T and to the potential exactly as they would if they were fixed to
//! the link before (Khalil and Kleinfinger's base parameters): about a point of a revolute axis
//! z, the mass, the first moment along z and the part `a (E - z z')` of J (the angular velocity
//! off the axis is the parent's); for a prismatic joint, all of J (the angular velocity is the
//! parent's). Moving them inwards, and off the chain at the base, leaves links with zero masses
//! and zero entries the arena folds away, which the recursions then do not compute. The joint
//! wrenches depend on where the mass really is, so they keep the links' own inertias.

use crate::chain::Chain;
use crate::expr::{Arena, Id};
use crate::linalg::{dot, mat_mul, mat_vec, transpose, v_add, v_scale, Frame, M3, V3};
use crate::model::JointKind;

/// The inertia of a body about the origin of a joint frame, in its axes: mass, first moment
/// `h = m c` and `J = I_c - m S(c)^2`. Regrouped parameters need not be a rigid body's (a zero
/// mass with a first moment), so the recursions take this form rather than a centre of mass.
#[derive(Debug, Clone, Copy)]
pub(super) struct Inertia {
    pub m: Id,
    pub h: V3,
    pub j: M3,
}

/// `-(S(u) S(v) + S(v) S(u)) = 2 (u.v) E - (u v' + v u')`.
fn skew_sq_terms(a: &mut Arena, u: V3, v: V3) -> M3 {
    let uv = dot(a, u, v);
    let two = a.int(2);
    let d = a.mul2(two, uv);
    let mut out = [[d; 3]; 3];
    for r in 0..3 {
        for c in 0..3 {
            let p = a.mul2(u[r], v[c]);
            let q = a.mul2(v[r], u[c]);
            let s = a.add2(p, q);
            out[r][c] = if r == c { a.sub(d, s) } else { a.neg(s) };
        }
    }
    out
}

fn m_add(a: &mut Arena, x: &M3, y: &M3) -> M3 {
    let mut out = *x;
    for r in 0..3 {
        for c in 0..3 {
            out[r][c] = a.add2(x[r][c], y[r][c]);
        }
    }
    out
}

impl Inertia {
    /// The sum of two bodies given about the same point in the same axes.
    pub(super) fn plus(&self, a: &mut Arena, other: &Inertia) -> Inertia {
        Inertia { m: a.add2(self.m, other.m), h: v_add(a, self.h, other.h), j: m_add(a, &self.j, &other.j) }
    }

    /// The same body about the origin of the frame `x` is given in, in that frame's axes.
    pub(super) fn seen_from(&self, a: &mut Arena, x: &Frame) -> Inertia {
        let rh = mat_vec(a, &x.r, self.h);
        let rj = mat_mul(a, &x.r, &self.j);
        let rjr = mat_mul(a, &rj, &transpose(&x.r));
        // J_Q = R J R' - (S(Rh) S(p) + S(p) S(Rh)) - m S(p)^2, with p the body's point from Q.
        let cross_terms = skew_sq_terms(a, rh, x.p);
        let pp = skew_sq_terms(a, x.p, x.p);
        let half = a.num(crate::num::Num::Rat(1, 2));
        let halfm = a.mul2(half, self.m);
        let mut j = rjr;
        for r in 0..3 {
            for c in 0..3 {
                let mpp = a.mul2(halfm, pp[r][c]);
                j[r][c] = a.add(&[rjr[r][c], cross_terms[r][c], mpp]);
            }
        }
        let mp = v_scale(a, self.m, x.p);
        Inertia { m: self.m, h: v_add(a, rh, mp), j }
    }
}

/// Every link's own inertia about its joint-frame origin.
pub(super) fn of_links(a: &mut Arena, chain: &Chain) -> Vec<Inertia> {
    let half = a.num(crate::num::Num::Rat(1, 2));
    chain
        .links
        .iter()
        .map(|l| {
            let h = v_scale(a, l.mass, l.com);
            let sq = skew_sq_terms(a, l.com, l.com);
            let mut j = l.inertia;
            for r in 0..3 {
                for c in 0..3 {
                    let shift = a.mul(&[half, l.mass, sq[r][c]]);
                    j[r][c] = a.add2(l.inertia[r][c], shift);
                }
            }
            Inertia { m: l.mass, h, j }
        })
        .collect()
}

/// The links' inertias regrouped: every part that moves as the link before does is moved into
/// that link, from the tip inwards (so a link passes on what it received), and off the chain at
/// the base.
pub(super) fn regrouped(a: &mut Arena, chain: &Chain, own: &[Inertia]) -> Vec<Inertia> {
    let z = a.zero();
    let mut out = own.to_vec();
    for i in (0..out.len()).rev() {
        let b = out[i];
        let (kept, moved) = match chain.links[i].kind {
            JointKind::Revolute => {
                // a = J_yy: the part a (E - z z') leaves a zero where J_yy was.
                let yy = b.j[1][1];
                let j = &b.j;
                let kept_j =
                    [[a.sub(j[0][0], yy), j[0][1], j[0][2]], [j[1][0], z, j[1][2]], [j[2][0], j[2][1], j[2][2]]];
                let kept = Inertia { m: z, h: [b.h[0], b.h[1], z], j: kept_j };
                let moved = Inertia { m: b.m, h: [z, z, b.h[2]], j: [[yy, z, z], [z, yy, z], [z, z, z]] };
                (kept, moved)
            }
            JointKind::Prismatic => {
                let kept = Inertia { m: b.m, h: b.h, j: [[z; 3]; 3] };
                (kept, Inertia { m: z, h: [z; 3], j: b.j })
            }
        };
        out[i] = kept;
        if i > 0 {
            // What moved is unchanged by the joint's motion, so it is where the joint puts it at
            // q = 0: `pre_i` in the parent's frame.
            let there = moved.seen_from(a, &chain.links[i].pre);
            out[i - 1] = out[i - 1].plus(a, &there);
        }
    }
    out
}
