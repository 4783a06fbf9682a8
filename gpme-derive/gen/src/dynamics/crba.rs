//! The composite-rigid-body algorithm (Featherstone) for the mass matrix, in 3-vectors.

use super::inertia::Inertia;
use crate::chain::Chain;
use crate::expr::{Arena, Id};
use crate::linalg::{cross, mat_vec, v_add, Frame};
use crate::model::JointKind;

/// Composite-rigid-body algorithm (Featherstone), written in 3-vectors, from the links'
/// inertias about their joint-frame origins (their own or regrouped ones).
pub(super) fn crba(a: &mut Arena, chain: &Chain, frames: &[Frame], bodies: &[Inertia]) -> Vec<Vec<Id>> {
    let n = chain.links.len();
    let z = a.zero();
    let mut comp = bodies.to_vec();
    for i in (1..n).rev() {
        let child = comp[i].seen_from(a, &frames[i]);
        comp[i - 1] = comp[i - 1].plus(a, &child);
    }
    let mut m = vec![vec![z; n]; n];
    for i in 0..n {
        let ic = &comp[i];
        let (mut nf, mut ff) = match chain.links[i].kind {
            JointKind::Revolute => {
                let one = a.one();
                ([ic.j[0][2], ic.j[1][2], ic.j[2][2]], cross(a, [z, z, one], ic.h))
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
