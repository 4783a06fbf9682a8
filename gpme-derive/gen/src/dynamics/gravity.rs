//! The gravity terms g(q) from composite first moments.
//!
//! Gravity is a uniform field, so the moment it exerts about joint `i` on the links the joint
//! moves is `(sum_k m_k r_k) x a_i`: the composite first moment of links `i..n` about the joint
//! origin, crossed with the field in `J_i` axes. One backward pass of composite masses and first
//! moments and one forward pass of the field replace Newton-Euler's forces and moments, of which
//! a gravity torque reads one component.

use super::inertia::Inertia;
use crate::chain::Chain;
use crate::expr::{Arena, Id};
use crate::linalg::{mat_t_vec, mat_vec, v_add, v_scale, Frame, V3};
use crate::model::JointKind;

/// g(q) from the links' masses and first moments about their joint-frame origins (their own or
/// regrouped ones), with `g` the gravity vector in base axes, on the same side as M qdd (as
/// Newton-Euler with `qd = qdd = 0` gives it: the base accelerating at `-g`).
pub(super) fn gravity(a: &mut Arena, chain: &Chain, frames: &[Frame], bodies: &[Inertia], g: V3) -> Vec<Id> {
    let n = chain.links.len();
    // The base's acceleration in every joint frame's axes.
    let mut field = Vec::with_capacity(n);
    let mut acc = [a.neg(g[0]), a.neg(g[1]), a.neg(g[2])];
    for x in frames.iter().take(n) {
        acc = mat_t_vec(a, &x.r, acc);
        field.push(acc);
    }
    let mut tau = vec![a.zero(); n];
    let mut outboard: Option<(Id, V3)> = None;
    for i in (0..n).rev() {
        let l = &chain.links[i];
        let mut mass = bodies[i].m;
        let mut moment = bodies[i].h;
        if let Some((m_out, h_out)) = outboard {
            let x = &frames[i + 1];
            let rh = mat_vec(a, &x.r, h_out);
            let mp = v_scale(a, m_out, x.p);
            let shifted = v_add(a, rh, mp);
            moment = v_add(a, moment, shifted);
            mass = a.add2(mass, m_out);
        }
        let f = field[i];
        tau[l.coord.index()] = match l.kind {
            JointKind::Revolute => {
                let xy = a.mul2(moment[0], f[1]);
                let yx = a.mul2(moment[1], f[0]);
                a.sub(xy, yx)
            }
            JointKind::Prismatic => a.mul2(mass, f[2]),
        };
        outboard = Some((mass, moment));
    }
    tau
}
