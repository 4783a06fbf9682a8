//! The independent numeric path: a run-time D-H chain with Newton-Euler, a Jacobian mass
//! matrix and point kinematics. It is the oracle for generated code and the engine for models
//! read at run time (the `gpme` tool loads them from model files).

mod chain;
mod expr;
mod fixed;
mod rnea;
#[cfg(test)]
mod tests;

pub use chain::{Chain, Joint, LinkPose};
pub use expr::{Expr, Jet, ParseError};
pub use fixed::{Fixed, SizeMismatch};

use nalgebra::{DMatrix, Vector3};

use crate::{JointKind, TimeLaw, Wrench};

/// A point carried by a link, in link-frame coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct NumericPoint {
    pub name: String,
    pub link: usize,
    pub position: Vector3<f64>,
}

/// A constraint `Phi(points, t, s) = 0`; its variables are the point coordinates (3 per point, in
/// declaration order), then `t`, then the path parameter `s` of the timed patterns (`s(t)` from
/// the model's time law): `nv = 3 * points + 2`.
#[derive(Clone, Debug, PartialEq)]
pub struct NumericConstraint {
    pub name: String,
    pub phi: Expr,
}

/// A model evaluated at run time.
#[derive(Clone, Debug, PartialEq)]
pub struct NumericModel {
    pub name: String,
    pub coordinates: Vec<String>,
    pub chain: Chain,
    pub points: Vec<NumericPoint>,
    pub constraints: Vec<NumericConstraint>,
    pub independent: Vec<usize>,
    /// The point the constraints use; `None`: the origin of the last link frame.
    pub tip: Option<usize>,
    /// What moves `s` of the timed patterns; `None`: no constraint uses `s` (it stays 0).
    pub time_law: Option<TimeLaw>,
    /// The task patterns, one line each (`"seam: E follows line (timed)"`).
    pub tasks: Vec<String>,
}

/// Position, Jacobian and drift of a point, sized at run time.
#[derive(Clone, Debug, PartialEq)]
pub struct PointState {
    pub position: [f64; 3],
    pub jacobian: Vec<[f64; 3]>,
    pub drift: [f64; 3],
}

impl NumericModel {
    pub fn dof(&self) -> usize {
        self.chain.dof()
    }

    pub fn mass_matrix(&self, q: &[f64]) -> DMatrix<f64> {
        let n = self.dof();
        let poses = self.chain.poses(q);
        let mut m = DMatrix::zeros(n, n);
        for (l, p) in poses.iter().enumerate() {
            let (jv, jw) = self.chain.point_jacobian(&poses, l, &p.com);
            let mass = self.chain.joints[l].mass;
            for i in 0..n {
                for j in 0..n {
                    m[(i, j)] += mass * jv[i].dot(&jv[j]) + jw[i].dot(&(p.inertia * jw[j]));
                }
            }
        }
        m
    }

    /// `h = C(q, qd) qd`.
    pub fn coriolis(&self, q: &[f64], qd: &[f64]) -> Vec<f64> {
        self.inverse_dynamics_with(q, qd, &vec![0.0; self.dof()], Vector3::zeros()).0
    }

    /// `g(q) = -sum_l m_l J_l' gravity`.
    pub fn gravity(&self, q: &[f64]) -> Vec<f64> {
        let poses = self.chain.poses(q);
        let mut g = vec![0.0; self.dof()];
        for (l, p) in poses.iter().enumerate() {
            let (jv, _) = self.chain.point_jacobian(&poses, l, &p.com);
            for (gi, c) in g.iter_mut().zip(&jv) {
                *gi -= self.chain.joints[l].mass * c.dot(&self.chain.gravity);
            }
        }
        g
    }

    fn inverse_dynamics_with(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        base_acc: Vector3<f64>,
    ) -> (Vec<f64>, Vec<Wrench>) {
        let poses = self.chain.poses(q);
        let motion = rnea::motion(&self.chain, &poses, q, qd, qdd, base_acc);
        rnea::forces(&self.chain, &poses, &motion)
    }

    /// `M qdd + h + g` and the joint wrenches, by Newton-Euler with gravity.
    pub fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> (Vec<f64>, Vec<Wrench>) {
        self.inverse_dynamics_with(q, qd, qdd, -self.chain.gravity)
    }

    pub fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> f64 {
        let poses = self.chain.poses(q);
        let mut e = 0.0;
        for (l, p) in poses.iter().enumerate() {
            let (jv, jw) = self.chain.point_jacobian(&poses, l, &p.com);
            let v: Vector3<f64> = jv.iter().zip(qd).map(|(c, d)| c * *d).sum();
            let w: Vector3<f64> = jw.iter().zip(qd).map(|(c, d)| c * *d).sum();
            e += 0.5 * self.chain.joints[l].mass * v.norm_squared() + 0.5 * w.dot(&(p.inertia * w));
        }
        e
    }

    pub fn potential_energy(&self, q: &[f64]) -> f64 {
        let poses = self.chain.poses(q);
        poses.iter().zip(&self.chain.joints).map(|(p, j)| -j.mass * self.chain.gravity.dot(&p.com)).sum()
    }

    /// Kinematics of a point of link `link` at `r` (link-frame coordinates).
    pub fn point_state(&self, q: &[f64], qd: &[f64], link: usize, r: &Vector3<f64>) -> PointState {
        let poses = self.chain.poses(q);
        let f = &poses[link].frame;
        let rot = f.fixed_view::<3, 3>(0, 0).into_owned();
        let p = rot * r + Vector3::new(f[(0, 3)], f[(1, 3)], f[(2, 3)]);
        let (jv, _) = self.chain.point_jacobian(&poses, link, &p);
        // Drift: the point's acceleration at qdd = 0 without gravity, from the link's motion.
        let n = self.dof();
        let motion = rnea::motion(&self.chain, &poses, q, qd, &vec![0.0; n], Vector3::zeros());
        let rc = p - poses[link].com;
        let (w, wd) = (motion.omega[link], motion.alpha[link]);
        let a = motion.com_acc[link] + wd.cross(&rc) + w.cross(&w.cross(&rc));
        PointState {
            position: [p.x, p.y, p.z],
            jacobian: jv.iter().map(|c| [c.x, c.y, c.z]).collect(),
            drift: [a.x, a.y, a.z],
        }
    }

    pub fn point(&self, k: usize, q: &[f64], qd: &[f64]) -> PointState {
        let p = &self.points[k];
        self.point_state(q, qd, p.link, &p.position)
    }

    /// The tip: the constrained point, or the origin of the last link frame.
    pub fn tip(&self, q: &[f64], qd: &[f64]) -> PointState {
        match self.tip {
            Some(k) => self.point(k, q, qd),
            None => self.point_state(q, qd, self.dof() - 1, &Vector3::zeros()),
        }
    }

    /// Residuals Phi, Jacobian rows A, `Phi_t` and the bias b (`A qdd + b = 0`), by the chain
    /// rule through the point kinematics and the path parameter `s(t)`:
    /// `A = Phi_P C`, `Phi_t = Phi_t + Phi_s s'`, `b = Phi_P d + Phi_s s'' + v' Phi_xx v` where `v`
    /// are the rates of all the variables (`C qd`, 1 and `s'`).
    pub fn constraint_terms(&self, q: &[f64], qd: &[f64], t: f64) -> ConstraintTerms {
        let n = self.dof();
        let pts: Vec<PointState> = (0..self.points.len()).map(|k| self.point(k, q, qd)).collect();
        let nv = 3 * pts.len() + 2;
        let (it, is) = (nv - 2, nv - 1);
        let path = self.time_law.map(|l| l.at(t)).unwrap_or_default();
        let mut x = vec![0.0; nv];
        // Rates of the variables: point velocities C qd, dt/dt = 1 and ds/dt.
        let mut xd = vec![0.0; nv];
        for (k, p) in pts.iter().enumerate() {
            for r in 0..3 {
                x[3 * k + r] = p.position[r];
                xd[3 * k + r] = (0..n).map(|i| p.jacobian[i][r] * qd[i]).sum();
            }
        }
        x[it] = t;
        xd[it] = 1.0;
        x[is] = path.s;
        xd[is] = path.ds;
        let mut out = ConstraintTerms::default();
        for c in &self.constraints {
            let j = c.phi.jet(&x);
            let mut row = vec![0.0; n];
            // s is driven like a point: its drift (the acceleration at qdd = 0) is s''.
            let mut b = j.g[is] * path.dds;
            for (k, p) in pts.iter().enumerate() {
                for r in 0..3 {
                    let gk = j.g[3 * k + r];
                    for i in 0..n {
                        row[i] += gk * p.jacobian[i][r];
                    }
                    b += gk * p.drift[r];
                }
            }
            for u in 0..nv {
                for v in 0..nv {
                    b += xd[u] * j.h[u * nv + v] * xd[v];
                }
            }
            out.phi.push(j.v);
            out.a.push(row);
            out.phi_t.push(j.g[it] + j.g[is] * path.ds);
            out.b.push(b);
        }
        out
    }
}

/// Constraint quantities at one state.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ConstraintTerms {
    pub phi: Vec<f64>,
    pub a: Vec<Vec<f64>>,
    pub phi_t: Vec<f64>,
    pub b: Vec<f64>,
}

impl Joint {
    /// A joint with no offset; angles in radians.
    pub fn new(kind: JointKind, theta: f64, d: f64, a: f64, alpha: f64) -> Joint {
        Joint {
            kind,
            theta,
            d,
            a,
            alpha,
            offset: 0.0,
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: nalgebra::Matrix3::zeros(),
        }
    }
}
