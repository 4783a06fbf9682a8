//! One evaluation of every term at a state, for models of any size: what `gpme eval` prints and
//! what the tests compare between the generated and the numeric path.

use crate::numeric::NumericModel;
use crate::{Model, PointKinematics, Terms, Wrench};

/// Every term at one state `(q, qd, qdd, t)`. SI units, radians.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Evaluation {
    pub mass_matrix: Vec<Vec<f64>>,
    /// `C(q, qd) qd`, on the same side as `M qdd`.
    pub coriolis: Vec<f64>,
    /// `g(q)`, on the same side as `M qdd`.
    pub gravity: Vec<f64>,
    pub tip: [f64; 3],
    pub tip_jacobian: Vec<Vec<f64>>,
    /// `Jdot qd` of the tip.
    pub tip_drift: [f64; 3],
    pub constraint_jacobian: Vec<Vec<f64>>,
    /// `b` in `A qdd + b = 0`.
    pub constraint_bias: Vec<f64>,
    /// `M qdd + C qd + g`, from Newton-Euler.
    pub joint_torques: Vec<f64>,
    /// Per joint, the magnitude of the reaction force perpendicular to its axis.
    pub joint_normal_forces: Vec<f64>,
    pub kinetic_energy: f64,
    /// `-sum_l m_l gravity . c_l`.
    pub potential_energy: f64,
}

/// A model of any size behind one object-safe interface.
pub trait DynModel {
    fn name(&self) -> &str;
    fn coordinates(&self) -> Vec<String>;
    fn dof(&self) -> usize;
    fn n_constraints(&self) -> usize;
    /// Evaluates every term. `q`, `qd`, `qdd` must have `dof()` entries.
    fn evaluate(&self, q: &[f64], qd: &[f64], qdd: &[f64], t: f64) -> Evaluation;
}

/// A generated model behind [`DynModel`].
#[derive(Clone, Copy, Debug, Default)]
pub struct Generated<T, const N: usize, const M: usize>(pub T);

fn rows<const N: usize>(r: &[[f64; N]]) -> Vec<Vec<f64>> {
    r.iter().map(|x| x.to_vec()).collect()
}

impl<T: Model<N, M>, const N: usize, const M: usize> DynModel for Generated<T, N, M> {
    fn name(&self) -> &str {
        self.0.info().name
    }
    fn coordinates(&self) -> Vec<String> {
        self.0.info().coordinates.iter().map(|s| s.to_string()).collect()
    }
    fn dof(&self) -> usize {
        N
    }
    fn n_constraints(&self) -> usize {
        M
    }
    fn evaluate(&self, q: &[f64], qd: &[f64], qdd: &[f64], t: f64) -> Evaluation {
        let arr = |x: &[f64]| -> [f64; N] { core::array::from_fn(|i| x[i]) };
        let (q, qd, qdd) = (arr(q), arr(qd), arr(qdd));
        let mut terms = Terms::<N, M>::default();
        self.0.terms(&q, &qd, t, &mut terms);
        let mut tip = PointKinematics::<N>::default();
        self.0.tip(&q, &qd, &mut tip);
        let mut tau = [0.0; N];
        self.0.inverse_dynamics(&q, &qd, &qdd, &mut tau);
        let mut w = [Wrench::default(); N];
        self.0.joint_wrenches(&q, &qd, &qdd, &mut w);
        Evaluation {
            mass_matrix: rows(&terms.mass),
            coriolis: terms.coriolis.to_vec(),
            gravity: terms.gravity.to_vec(),
            tip: tip.position,
            tip_jacobian: rows(&tip.jacobian),
            tip_drift: tip.drift,
            constraint_jacobian: rows(&terms.a),
            constraint_bias: terms.b.to_vec(),
            joint_torques: tau.to_vec(),
            joint_normal_forces: w.iter().map(Wrench::normal_force).collect(),
            kinetic_energy: self.0.kinetic_energy(&q, &qd),
            potential_energy: self.0.potential_energy(&q),
        }
    }
}

impl DynModel for NumericModel {
    fn name(&self) -> &str {
        &self.name
    }
    fn coordinates(&self) -> Vec<String> {
        self.coordinates.clone()
    }
    fn dof(&self) -> usize {
        NumericModel::dof(self)
    }
    fn n_constraints(&self) -> usize {
        self.constraints.len()
    }
    fn evaluate(&self, q: &[f64], qd: &[f64], qdd: &[f64], t: f64) -> Evaluation {
        let n = NumericModel::dof(self);
        let m = self.mass_matrix(q);
        let tip = self.tip(q, qd);
        let c = self.constraint_terms(q, qd, t);
        let (tau, w) = self.inverse_dynamics(q, qd, qdd);
        Evaluation {
            mass_matrix: (0..n).map(|i| (0..n).map(|j| m[(i, j)]).collect()).collect(),
            coriolis: self.coriolis(q, qd),
            gravity: self.gravity(q),
            tip: tip.position,
            tip_jacobian: (0..3).map(|r| tip.jacobian.iter().map(|c| c[r]).collect()).collect(),
            tip_drift: tip.drift,
            constraint_jacobian: c.a,
            constraint_bias: c.b,
            joint_torques: tau,
            joint_normal_forces: w.iter().map(Wrench::normal_force).collect(),
            kinetic_energy: self.kinetic_energy(q, qd),
            potential_energy: self.potential_energy(q),
        }
    }
}
