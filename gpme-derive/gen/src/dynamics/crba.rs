//! The composite-rigid-body algorithm (Featherstone) for the mass matrix, in 3-vectors.

use crate::chain::Chain;
use crate::expr::{Arena, Id};
use crate::linalg::{cross, dot, mat_mul, mat_vec, transpose, v_add, v_scale, Frame, M3, V3};
use crate::model::JointKind;

/// Body spatial inertia about the joint-frame origin: mass, first moment h = m c, I_o.
struct Inertia {
    m: Id,
    h: V3,
    i: M3,
}

fn skew_sq_terms(a: &mut Arena, u: V3, v: V3) -> M3 {
    // -(S(u) S(v) + S(v) S(u)) = 2 (u.v) E - (u v' + v u')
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

/// Composite-rigid-body algorithm (Featherstone), written in 3-vectors.
pub(super) fn crba(a: &mut Arena, chain: &Chain, frames: &[Frame]) -> Vec<Vec<Id>> {
    let n = chain.links.len();
    let z = a.zero();
    let mut comp: Vec<Inertia> = chain
        .links
        .iter()
        .map(|l| {
            let h = v_scale(a, l.mass, l.com);
            // I_o = I_c - m S(c)^2 = I_c + m (|c|^2 E - c c')
            let half = skew_sq_terms(a, l.com, l.com);
            let halfv = a.num(crate::num::Num::Rat(1, 2));
            let mut shift = half;
            for r in 0..3 {
                for c in 0..3 {
                    shift[r][c] = a.mul(&[halfv, l.mass, half[r][c]]);
                }
            }
            Inertia { m: l.mass, h, i: m_add(a, &l.inertia, &shift) }
        })
        .collect();
    for i in (1..n).rev() {
        let x = &frames[i];
        let rh = mat_vec(a, &x.r, comp[i].h);
        let ri = mat_mul(a, &x.r, &comp[i].i);
        let rir = mat_mul(a, &ri, &transpose(&x.r));
        let cross_terms = skew_sq_terms(a, rh, x.p);
        let pp = skew_sq_terms(a, x.p, x.p);
        let halfm = {
            let half = a.num(crate::num::Num::Rat(1, 2));
            a.mul2(half, comp[i].m)
        };
        let mut ii = rir;
        for r in 0..3 {
            for c in 0..3 {
                let mpp = a.mul2(halfm, pp[r][c]);
                ii[r][c] = a.add(&[rir[r][c], cross_terms[r][c], mpp]);
            }
        }
        let mp = v_scale(a, comp[i].m, x.p);
        let h = v_add(a, rh, mp);
        let parent = &comp[i - 1];
        let merged = Inertia { m: a.add2(parent.m, comp[i].m), h: v_add(a, parent.h, h), i: m_add(a, &parent.i, &ii) };
        comp[i - 1] = merged;
    }
    let mut m = vec![vec![z; n]; n];
    for i in 0..n {
        let ic = &comp[i];
        let (mut nf, mut ff) = match chain.links[i].kind {
            JointKind::Revolute => {
                let one = a.one();
                ([ic.i[0][2], ic.i[1][2], ic.i[2][2]], cross(a, [z, z, one], ic.h))
            }
            JointKind::Prismatic => {
                let one = a.one();
                (cross(a, ic.h, [z, z, one]), [z, z, ic.m])
            }
        };
        let ci = chain.links[i].coord.index();
        for j in (0..=i).rev() {
            let cj = chain.links[j].coord.index();
            let v = match chain.links[j].kind {
                JointKind::Revolute => nf[2],
                JointKind::Prismatic => ff[2],
            };
            m[ci][cj] = v;
            m[cj][ci] = v;
            if j > 0 {
                let x = &frames[j];
                let rf = mat_vec(a, &x.r, ff);
                let rn = mat_vec(a, &x.r, nf);
                let pf = cross(a, x.p, rf);
                nf = v_add(a, rn, pf);
                ff = rf;
            }
        }
    }
    m
}
