//! Newton-Euler over arena ids, in the joint frames of [`crate::chain`], about their origins: the
//! generalised forces (h, inverse dynamics, mass-matrix columns) and the joint wrenches.

use super::inertia::Inertia;
use crate::chain::Chain;
use crate::expr::{Arena, Id};
use crate::linalg::{cross, mat_t_vec, mat_vec, v_add, v_scale, v_zero, Frame, V3};
use crate::model::JointKind;

/// Joint wrench: force and moment exerted on link `i` by link `i-1`, at the origin of joint
/// frame `J_i`, in `J_i` axes (z is the joint axis).
#[derive(Debug, Clone, Copy)]
pub struct WrenchExpr {
    pub force: V3,
    pub moment: V3,
}

/// The motion of one link in its joint frame `J_i`: angular velocity, angular acceleration and
/// the acceleration of the frame's origin.
#[derive(Debug, Clone, Copy)]
pub(super) struct LinkMotion {
    pub w: V3,
    pub wd: V3,
    pub acc: V3,
}

/// The forward recursion of Newton-Euler: every link's motion in its joint frame, with the base
/// accelerating at `-g` so that gravity comes in as an acceleration.
pub(super) fn link_motions(
    a: &mut Arena,
    chain: &Chain,
    frames: &[Frame],
    qd: &[Id],
    qdd: &[Id],
    g: V3,
) -> Vec<LinkMotion> {
    let z = a.zero();
    let mut w = v_zero(a);
    let mut wd = v_zero(a);
    let mut acc = [a.neg(g[0]), a.neg(g[1]), a.neg(g[2])];
    let mut out = Vec::with_capacity(chain.links.len());
    for (i, l) in chain.links.iter().enumerate() {
        let x = &frames[i];
        let (dq, ddq) = (qd[l.coord.index()], qdd[l.coord.index()]);
        let w_loc = mat_t_vec(a, &x.r, w);
        let t1 = cross(a, wd, x.p);
        let wp = cross(a, w, x.p);
        let t2 = cross(a, w, wp);
        let s = v_add(a, t1, t2);
        let s = v_add(a, s, acc);
        let mut a_i = mat_t_vec(a, &x.r, s);
        let wd_loc = mat_t_vec(a, &x.r, wd);
        match l.kind {
            JointKind::Revolute => {
                w = [w_loc[0], w_loc[1], a.add2(w_loc[2], dq)];
                let c = cross(a, w_loc, [z, z, dq]);
                wd = [a.add2(wd_loc[0], c[0]), a.add2(wd_loc[1], c[1]), a.add(&[wd_loc[2], c[2], ddq])];
            }
            JointKind::Prismatic => {
                w = w_loc;
                wd = wd_loc;
                let two = a.int(2);
                let dq2 = a.mul2(two, dq);
                let cor = cross(a, w, [z, z, dq2]);
                a_i = v_add(a, a_i, cor);
                a_i[2] = a.add2(a_i[2], ddq);
            }
        }
        acc = a_i;
        out.push(LinkMotion { w, wd, acc });
    }
    out
}

/// Newton-Euler in joint frames, from the links' inertias about their joint-frame origins: their
/// own for the wrenches (and the joint-force map taken from them), regrouped ones when only the
/// components along the joint axes are read (h, the torques, M's columns). `qd`/`qdd` may be
/// zero nodes; `g` is the gravity vector.
pub(super) fn newton_euler(
    a: &mut Arena,
    chain: &Chain,
    frames: &[Frame],
    bodies: &[Inertia],
    qd: &[Id],
    qdd: &[Id],
    g: V3,
) -> (Vec<Id>, Vec<WrenchExpr>) {
    let n = chain.links.len();
    let z = a.zero();
    let mut big_f = Vec::new();
    let mut big_n = Vec::new();
    for (b, m) in bodies.iter().zip(link_motions(a, chain, frames, qd, qdd, g)) {
        let LinkMotion { w, wd, acc } = m;
        // About the origin: F = m a + wd x h + w x (w x h), N = J wd + w x J w + h x a.
        let t1 = cross(a, wd, b.h);
        let wh = cross(a, w, b.h);
        let t2 = cross(a, w, wh);
        let ma = v_scale(a, b.m, acc);
        let f = v_add(a, ma, t1);
        big_f.push(v_add(a, f, t2));
        let jw = mat_vec(a, &b.j, w);
        let jwd = mat_vec(a, &b.j, wd);
        let gyro = cross(a, w, jw);
        let ha = cross(a, b.h, acc);
        let nn = v_add(a, jwd, gyro);
        big_n.push(v_add(a, nn, ha));
    }
    let mut f = v_zero(a);
    let mut nm = v_zero(a);
    let mut tau = vec![z; n];
    let mut wrenches = vec![WrenchExpr { force: f, moment: nm }; n];
    for i in (0..n).rev() {
        let l = &chain.links[i];
        let (fc, nc) = if i + 1 < n {
            let x = &frames[i + 1];
            let rf = mat_vec(a, &x.r, f);
            let rn = mat_vec(a, &x.r, nm);
            let pf = cross(a, x.p, rf);
            (rf, v_add(a, rn, pf))
        } else {
            (v_zero(a), v_zero(a))
        };
        f = v_add(a, fc, big_f[i]);
        nm = v_add(a, big_n[i], nc);
        tau[l.coord.index()] = match l.kind {
            JointKind::Revolute => nm[2],
            JointKind::Prismatic => f[2],
        };
        wrenches[i] = WrenchExpr { force: f, moment: nm };
    }
    (tau, wrenches)
}
