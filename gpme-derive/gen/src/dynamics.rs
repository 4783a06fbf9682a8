//! Stage 4, expressions: the terms of the paper's eq. (12) as arena expressions.
//!
//! The paper *defines* M, h and g by trace formulas (`m_ij = sum_l tr{T_i H T_j'}`); expanded
//! symbolically and CSE'd, the Puma 560's come to about 4000 operations (SymEngine, as measured
//! when the generator issue was written), against 864 here for M, h and g in one pass.
//! So, as SYMORO does, the recursions themselves are evaluated on symbols: Newton-Euler (in the
//! joint frames of [`crate::chain`]) gives h with `qdd = 0, g = 0`, the gravity terms with
//! `qd = qdd = 0`, and the joint wrenches; M comes from the composite-rigid-body algorithm or from
//! Newton-Euler with unit accelerations, whichever needs fewer operations. Every multiplication
//! by a structural zero or one disappears as the arena builds it.

use crate::chain::{self, Chain, Env, Symbols};
use crate::diff::Differ;
use crate::emit::Program;
use crate::expr::{Arena, Id, SymKind};
use crate::linalg::{cross, dot, mat_mul, mat_t_vec, mat_vec, transpose, v_add, v_scale, v_zero, Frame, M3, V3};
use crate::model::{JointKind, Model};
use std::collections::HashMap;

/// Joint wrench: force and moment exerted on link `i` by link `i-1`, at the origin of joint
/// frame `J_i`, in `J_i` axes (z is the joint axis).
#[derive(Debug, Clone, Copy)]
pub struct WrenchExpr {
    pub force: V3,
    pub moment: V3,
}

#[derive(Debug, Clone)]
pub struct PointExpr {
    pub position: V3,
    /// `C`, 3 rows of n (eq. 10).
    pub jacobian: Vec<[Id; 3]>,
    /// `d = (dC/dt) qd` (eq. 10).
    pub drift: V3,
}

/// Which algorithm produced the mass matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MassAlgorithm {
    CompositeRigidBody,
    NewtonEulerColumns,
}

/// Every symbolic term of a model.
#[derive(Debug)]
pub struct Equations {
    pub arena: Arena,
    pub syms: Symbols,
    pub n: usize,
    /// T^(l), the pose of every D-H link frame in the base (eq. 4), as `(R, p)`.
    pub transforms: Vec<Frame>,
    pub mass: Vec<Vec<Id>>,
    pub mass_algorithm: MassAlgorithm,
    /// h = C(q, qd) qd, on the same side as M qdd.
    pub coriolis: Vec<Id>,
    pub gravity: Vec<Id>,
    pub torques: Vec<Id>,
    pub wrenches: Vec<WrenchExpr>,
    /// Joint forces as an affine map of qdd: `f_i = force0[i] + force1[i] qdd` (joint frames).
    /// Newton-Euler is linear in qdd, so the friction loop can reuse one evaluation per state.
    pub force0: Vec<V3>,
    /// `force1[i][r][c] = d f_i[r] / d qdd_c`.
    pub force1: Vec<[Vec<Id>; 3]>,
    pub kinetic: Id,
    pub potential: Id,
    pub points: Vec<PointExpr>,
    /// Kinematics of the origin of the last link frame (the tip when no point is constrained).
    pub tip_origin: PointExpr,
    /// Phi, the constraint residuals (eq. 9).
    pub phi: Vec<Id>,
    /// A = dPhi/dq (rows u and C3 in the paper's eq. 10).
    pub a: Vec<Vec<Id>>,
    /// dPhi/dt at fixed q (zero for scleronomic constraints).
    pub phi_t: Vec<Id>,
    /// b in A qdd + b = 0 (v and d3 in the paper's eq. 10).
    pub b: Vec<Id>,
}

/// Angular and linear velocity of every joint frame, in its own axes.
struct Kin {
    omega: Vec<V3>,
    vel: Vec<V3>,
}

/// Newton-Euler in joint frames. `qd`/`qdd` may be zero nodes; `g` is the gravity vector.
fn newton_euler(
    a: &mut Arena,
    chain: &Chain,
    frames: &[Frame],
    qd: &[Id],
    qdd: &[Id],
    g: V3,
) -> (Vec<Id>, Vec<WrenchExpr>) {
    let n = chain.links.len();
    let z = a.zero();
    let mut w = v_zero(a);
    let mut wd = v_zero(a);
    let mut acc = [a.neg(g[0]), a.neg(g[1]), a.neg(g[2])];
    let mut big_f = Vec::new();
    let mut big_n = Vec::new();
    for (i, l) in chain.links.iter().enumerate() {
        let x = &frames[i];
        let (dq, ddq) = (qd[l.coord], qdd[l.coord]);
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
        let t1 = cross(a, wd, l.com);
        let wc = cross(a, w, l.com);
        let t2 = cross(a, w, wc);
        let ac = v_add(a, acc, t1);
        let ac = v_add(a, ac, t2);
        big_f.push(v_scale(a, l.mass, ac));
        let iw = mat_vec(a, &l.inertia, w);
        let iwd = mat_vec(a, &l.inertia, wd);
        let gyro = cross(a, w, iw);
        big_n.push(v_add(a, iwd, gyro));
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
        let cf = cross(a, l.com, big_f[i]);
        let s = v_add(a, big_n[i], nc);
        nm = v_add(a, s, cf);
        tau[l.coord] = match l.kind {
            JointKind::Revolute => nm[2],
            JointKind::Prismatic => f[2],
        };
        wrenches[i] = WrenchExpr { force: f, moment: nm };
    }
    (tau, wrenches)
}

/// Joint-frame transforms for the symbolic coordinates.
fn joint_frames(a: &mut Arena, chain: &Chain, syms: &Symbols) -> Vec<Frame> {
    chain.links.iter().map(|l| l.joint_transform(a, syms.q[l.coord])).collect()
}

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
fn crba(a: &mut Arena, chain: &Chain, frames: &[Frame]) -> Vec<Vec<Id>> {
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
        let ci = chain.links[i].coord;
        for j in (0..=i).rev() {
            let cj = chain.links[j].coord;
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

fn kinematics(a: &mut Arena, chain: &Chain, frames: &[Frame], qd: &[Id]) -> Kin {
    let mut w = v_zero(a);
    let mut v = v_zero(a);
    let mut omega = Vec::new();
    let mut vel = Vec::new();
    for (i, l) in chain.links.iter().enumerate() {
        let x = &frames[i];
        let wp = cross(a, w, x.p);
        let vv = v_add(a, v, wp);
        v = mat_t_vec(a, &x.r, vv);
        w = mat_t_vec(a, &x.r, w);
        let dq = qd[l.coord];
        match l.kind {
            JointKind::Revolute => w[2] = a.add2(w[2], dq),
            JointKind::Prismatic => v[2] = a.add2(v[2], dq),
        }
        omega.push(w);
        vel.push(v);
    }
    Kin { omega, vel }
}

/// Builds every term of a validated model.
pub fn derive(model: &Model) -> Equations {
    let mut a = Arena::new();
    let syms = Symbols::new(&mut a, model);
    let chain = chain::build(&mut a, model, &syms);
    let n = model.coords.len();
    let frames = joint_frames(&mut a, &chain, &syms);
    let world = chain::world_frames(&mut a, &chain, &syms);
    let zeros = vec![a.zero(); n];
    let g0 = v_zero(&mut a);

    let (coriolis, _) = newton_euler(&mut a, &chain, &frames, &syms.qd, &zeros, g0);
    let (gravity, _) = newton_euler(&mut a, &chain, &frames, &zeros, &zeros, chain.gravity);
    let (torques, wrenches) = newton_euler(&mut a, &chain, &frames, &syms.qd, &syms.qdd, chain.gravity);

    // Two ways to the mass matrix; keep the one with fewer operations after sharing.
    let m_crba = crba(&mut a, &chain, &frames);
    let mut m_ne = vec![vec![a.zero(); n]; n];
    for j in 0..n {
        let mut unit = zeros.clone();
        unit[j] = a.one();
        let (col, _) = newton_euler(&mut a, &chain, &frames, &zeros, &unit, g0);
        for i in 0..n {
            m_ne[i][j] = col[i];
        }
    }
    let flat = |m: &Vec<Vec<Id>>| -> Vec<Id> { m.iter().flatten().copied().collect() };
    let ops_crba = Program::new(&a, &flat(&m_crba)).ops().total();
    let ops_ne = Program::new(&a, &flat(&m_ne)).ops().total();
    let (mass, mass_algorithm) = if ops_crba <= ops_ne {
        (m_crba, MassAlgorithm::CompositeRigidBody)
    } else {
        (m_ne, MassAlgorithm::NewtonEulerColumns)
    };

    // Energies from link velocities (not from M), so that 0.5 qd' M qd = E_k is a real check.
    let kin = kinematics(&mut a, &chain, &frames, &syms.qd);
    let mut ke_terms = Vec::new();
    let mut pe_terms = Vec::new();
    let half = a.num(crate::num::Num::Rat(1, 2));
    for (i, l) in chain.links.iter().enumerate() {
        let (w, v) = (kin.omega[i], kin.vel[i]);
        let wc = cross(&mut a, w, l.com);
        let vc = v_add(&mut a, v, wc);
        let vc2 = dot(&mut a, vc, vc);
        ke_terms.push(a.mul(&[half, l.mass, vc2]));
        let iw = mat_vec(&mut a, &l.inertia, w);
        let wiw = dot(&mut a, w, iw);
        ke_terms.push(a.mul2(half, wiw));
        let rw = mat_vec(&mut a, &world[i].r, l.com);
        let cw = v_add(&mut a, rw, world[i].p);
        let gc = dot(&mut a, chain.gravity, cw);
        let mg = a.mul2(l.mass, gc);
        pe_terms.push(a.neg(mg));
    }
    let kinetic = a.add(&ke_terms);
    let potential = a.add(&pe_terms);

    let mut differ = Differ::new();
    let mut to_zero = HashMap::new();
    for &s in &syms.qdd {
        to_zero.insert(s, a.zero());
    }
    let mut memo = HashMap::new();
    let force0: Vec<V3> = wrenches
        .iter()
        .map(|w| {
            [
                a.substitute(w.force[0], &to_zero, &mut memo),
                a.substitute(w.force[1], &to_zero, &mut memo),
                a.substitute(w.force[2], &to_zero, &mut memo),
            ]
        })
        .collect();
    let force1: Vec<[Vec<Id>; 3]> = wrenches
        .iter()
        .map(|w| std::array::from_fn(|r| syms.qdd.iter().map(|&s| differ.diff(&mut a, w.force[r], s)).collect()))
        .collect();

    let transforms: Vec<Frame> = world.iter().zip(&chain.links).map(|(w, l)| w.then(&mut a, &l.post)).collect();

    let mut points = Vec::new();
    for p in &model.points {
        let coords: Vec<String> = model.coords.iter().map(|c| c.to_string()).collect();
        let env = Env { syms: &syms, coords: &coords, points: &HashMap::new() };
        let r: V3 = [
            chain::lower(&mut a, &env, &p.position[0]),
            chain::lower(&mut a, &env, &p.position[1]),
            chain::lower(&mut a, &env, &p.position[2]),
        ];
        let position = chain::point_world(&mut a, &chain, &world, p.link, r);
        let (jacobian, drift) = jacobian_and_drift(&mut a, &mut differ, &syms, &position);
        points.push(PointExpr { position, jacobian, drift });
    }

    let origin = transforms.last().expect("at least one link").p;
    let (jacobian, drift) = jacobian_and_drift(&mut a, &mut differ, &syms, &origin);
    let tip_origin = PointExpr { position: origin, jacobian, drift };

    let (phi, arows, phi_t, b) = constraint_terms(&mut a, &mut differ, model, &syms, &points);
    Equations {
        arena: a,
        syms,
        n,
        transforms,
        mass,
        mass_algorithm,
        coriolis,
        gravity,
        torques,
        wrenches,
        force0,
        force1,
        kinetic,
        potential,
        points,
        tip_origin,
        phi,
        a: arows,
        phi_t,
        b,
    }
}

/// C = dp/dq and d = sum_i d(C qd)/dq_i qd_i (eq. 10).
fn jacobian_and_drift(a: &mut Arena, differ: &mut Differ, syms: &Symbols, p: &V3) -> (Vec<[Id; 3]>, V3) {
    let jac: Vec<[Id; 3]> =
        syms.q.iter().map(|&q| [differ.diff(a, p[0], q), differ.diff(a, p[1], q), differ.diff(a, p[2], q)]).collect();
    let mut drift = v_zero(a);
    for k in 0..3 {
        let terms: Vec<Id> = jac.iter().zip(&syms.qd).map(|(c, &qd)| a.mul2(c[k], qd)).collect();
        let cqd = a.add(&terms);
        let dterms: Vec<Id> = syms
            .q
            .iter()
            .zip(&syms.qd)
            .map(|(&q, &qd)| {
                let d = differ.diff(a, cqd, q);
                a.mul2(d, qd)
            })
            .collect();
        drift[k] = a.add(&dterms);
    }
    (jac, drift)
}

type ConstraintParts = (Vec<Id>, Vec<Vec<Id>>, Vec<Id>, Vec<Id>);

/// Phi, A, Phi_t and b of every constraint, by the chain rule through the point coordinates.
///
/// Each constraint is first built over stand-ins X for the point coordinates, so its derivatives
/// are small: with z = (X, q, t) and rates zdot = (C qd, qd, 1),
/// `A_i = sum_k dPhi/dX_k C_ki + dPhi/dq_i` and
/// `b = sum_k dPhi/dX_k d_k + sum_uv d2Phi/dz_u dz_v zdot_u zdot_v`,
/// which for the paper's ellipse is exactly its `u` and `v` (eq. 10) built on the point's `C`
/// and `d`. Differentiating the substituted Phi instead repeats the chain's derivatives inside
/// every term: for the paper's model that took `b` from 301 to 193 operations.
fn constraint_terms(
    a: &mut Arena,
    differ: &mut Differ,
    model: &Model,
    syms: &Symbols,
    points: &[PointExpr],
) -> ConstraintParts {
    let n = syms.q.len();
    let coords: Vec<String> = model.coords.iter().map(|c| c.to_string()).collect();
    let mut stand_in = HashMap::new();
    let mut subst = HashMap::new();
    // Variables z with their rates zdot and, for point coordinates, the drift d (the part of
    // zddot that does not multiply qdd).
    let mut vars: Vec<(Id, Id, Option<Id>)> = Vec::new();
    for (k, p) in model.points.iter().enumerate() {
        let mut xs = [a.zero(); 3];
        for r in 0..3 {
            let name = format!("{}.{}", p.name, ["x", "y", "z"][r]);
            let x = a.sym(&name, SymKind::Placeholder(3 * k + r));
            xs[r] = x;
            subst.insert(x, points[k].position[r]);
            let terms: Vec<Id> = (0..n).map(|i| a.mul2(points[k].jacobian[i][r], syms.qd[i])).collect();
            let v = a.add(&terms);
            vars.push((x, v, Some(points[k].drift[r])));
        }
        stand_in.insert(p.name.to_string(), xs);
    }
    for i in 0..n {
        vars.push((syms.q[i], syms.qd[i], None));
    }
    let env = Env { syms, coords: &coords, points: &stand_in };
    let (mut phi, mut rows, mut phi_t, mut bias) = (vec![], vec![], vec![], vec![]);
    for c in &model.constraints {
        let l = chain::lower(a, &env, &c.lhs);
        let r = chain::lower(a, &env, &c.rhs);
        let f = a.sub(l, r);
        let mut all = vars.clone();
        if let Some(t) = a.find_sym(&SymKind::Time) {
            let one = a.one();
            all.push((t, one, None));
        }
        let grad: Vec<Id> = all.iter().map(|v| differ.diff(a, f, v.0)).collect();
        let mut row = vec![a.zero(); n];
        let mut b_terms = Vec::new();
        for (u, (_, _, drift)) in all.iter().enumerate() {
            if a.is_zero(grad[u]) {
                continue;
            }
            if let Some(d) = drift {
                b_terms.push(a.mul2(grad[u], *d));
            }
            for v in u..all.len() {
                let h = differ.diff(a, grad[u], all[v].0);
                if a.is_zero(h) {
                    continue;
                }
                let k = a.int(if u == v { 1 } else { 2 });
                b_terms.push(a.mul(&[k, h, all[u].1, all[v].1]));
            }
        }
        for (k, _) in model.points.iter().enumerate() {
            for r in 0..3 {
                let g = grad[3 * k + r];
                for (i, slot) in row.iter_mut().enumerate() {
                    let t = a.mul2(g, points[k].jacobian[i][r]);
                    *slot = a.add2(*slot, t);
                }
            }
        }
        let base = 3 * model.points.len();
        for (i, slot) in row.iter_mut().enumerate() {
            *slot = a.add2(*slot, grad[base + i]);
        }
        let ft = if all.len() > base + n { grad[base + n] } else { a.zero() };
        let b = a.add(&b_terms);
        let mut memo = HashMap::new();
        phi.push(a.substitute(f, &subst, &mut memo));
        rows.push(row.iter().map(|&x| a.substitute(x, &subst, &mut memo)).collect());
        phi_t.push(a.substitute(ft, &subst, &mut memo));
        bias.push(a.substitute(b, &subst, &mut memo));
    }
    (phi, rows, phi_t, bias)
}
