//! Stage 4, expressions: the terms of the paper's eq. (12) as arena expressions.
//!
//! The paper *defines* M, h and g by trace formulas (`m_ij = sum_l tr{T_i H T_j'}`); expanded
//! symbolically and CSE'd, the Puma 560's come to about 4000 operations (SymEngine, as measured
//! when the generator issue was written), against 535 here for M, h and g in one pass.
//! So, as SYMORO does, the recursions themselves are evaluated on symbols: Newton-Euler (in the
//! joint frames of [`crate::chain`], about their origins) gives h with `qdd = 0, g = 0`, the
//! joint torques and the joint wrenches; the gravity terms come from composite first moments (in
//! a uniform field a joint's gravity torque is the first moment of the links it moves crossed
//! with the field, `gravity.rs`); M comes from the composite-rigid-body algorithm or from
//! Newton-Euler with unit accelerations, whichever needs fewer operations. M, h, g and the
//! torques take the links' inertias regrouped into base parameters (`inertia.rs`: what moves as
//! the link before does is moved there), the wrenches the links' own. Every multiplication by a
//! structural zero or one disappears as the arena builds it.

use crate::chain::{self, Chain, Env, Symbols};
use crate::diff::Differ;
use crate::expr::{Arena, Id};
use crate::linalg::{cross, dot, mat_t_vec, mat_vec, v_add, v_zero, Frame, V3};
use crate::model::{JointKind, Model};
use crate::schedule::Program;
use std::collections::HashMap;

mod constraints;
mod crba;
mod gravity;
mod inertia;
mod newton_euler;
mod points;
mod projection;

use constraints::constraint_terms;
use crba::crba;
use newton_euler::newton_euler;
pub use newton_euler::WrenchExpr;
use points::jacobian_and_drift;
pub use points::PointExpr;
pub use projection::{ProjectionExpr, MAX_CONSTRAINTS};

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
    /// Eq. (12) projected onto the declared split (`projection.rs`); `None` for no constraints
    /// or more than [`MAX_CONSTRAINTS`].
    pub projection: Option<ProjectionExpr>,
}

/// Angular and linear velocity of every joint frame, in its own axes.
struct Kin {
    omega: Vec<V3>,
    vel: Vec<V3>,
}

/// Joint-frame transforms for the symbolic coordinates.
fn joint_frames(a: &mut Arena, chain: &Chain, syms: &Symbols) -> Vec<Frame> {
    chain.links.iter().map(|l| l.joint_transform(a, syms.q[l.coord.index()])).collect()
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
        let dq = qd[l.coord.index()];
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

    let own = inertia::of_links(&mut a, &chain);
    let grouped = inertia::regrouped(&mut a, &chain, &own);
    let (coriolis, _) = newton_euler(&mut a, &chain, &frames, &grouped, &syms.qd, &zeros, g0);
    let gravity = gravity::gravity(&mut a, &chain, &frames, &grouped, chain.gravity);
    let (torques, _) = newton_euler(&mut a, &chain, &frames, &grouped, &syms.qd, &syms.qdd, chain.gravity);
    let (_, wrenches) = newton_euler(&mut a, &chain, &frames, &own, &syms.qd, &syms.qdd, chain.gravity);

    // Two ways to the mass matrix; keep the one with fewer operations after sharing.
    let m_crba = crba(&mut a, &chain, &frames, &grouped);
    let mut m_ne = vec![vec![a.zero(); n]; n];
    for j in 0..n {
        let mut unit = zeros.clone();
        unit[j] = a.one();
        let (col, _) = newton_euler(&mut a, &chain, &frames, &grouped, &zeros, &unit, g0);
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
        let env = Env::new(&syms, &[]);
        let r: V3 = [
            chain::lower(&mut a, &env, &p.position[0]),
            chain::lower(&mut a, &env, &p.position[1]),
            chain::lower(&mut a, &env, &p.position[2]),
        ];
        let position = chain::point_world(&mut a, &chain, &world, p.link, r);
        let link = p.link.index();
        let in_joint = match chain.links.get(link) {
            Some(l) => l.post.apply(&mut a, r),
            None => r,
        };
        let (jacobian, drift) = jacobian_and_drift(&mut a, &chain, &frames, &world, &syms, link, in_joint);
        points.push(PointExpr { position, jacobian, drift });
    }

    // The origin of the last D-H frame, a point of the last link (a validated model has one).
    let tip_origin = match (transforms.last(), chain.links.last()) {
        (Some(t), Some(l)) => {
            let (origin, in_joint) = (t.p, l.post.p);
            let (jacobian, drift) = jacobian_and_drift(&mut a, &chain, &frames, &world, &syms, n - 1, in_joint);
            PointExpr { position: origin, jacobian, drift }
        }
        _ => {
            let z = v_zero(&mut a);
            PointExpr { position: z, jacobian: vec![z; n], drift: z }
        }
    };

    let (phi, arows, phi_t, b) = constraint_terms(&mut a, &mut differ, model, &syms, &points);
    let independent: Vec<usize> = model.independent.iter().map(|c| c.index()).collect();
    let dependent: Vec<usize> = model.dependent.iter().map(|c| c.index()).collect();
    let projection = projection::projection(&mut a, &mass, &arows, &independent, &dependent);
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
        projection,
    }
}
