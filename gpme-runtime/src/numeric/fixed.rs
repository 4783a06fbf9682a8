//! The numeric path behind [`Model<N, M>`](crate::Model), so that the integrator can run on it
//! and the same study can be compared (and timed) on both paths. Allocates: this is the oracle,
//! not the embedded path.

use super::NumericModel;
use crate::{Model, ModelInfo, PointKinematics, Terms, TimeLaw, UnknownParam, Untimed, Wrench};

/// A [`NumericModel`] with `N` coordinates and `M` constraints, described by `info` (usually the
/// generated twin's, for names and the coordinate split).
#[derive(Clone, Debug)]
pub struct Fixed<const N: usize, const M: usize> {
    pub model: NumericModel,
    pub info: &'static ModelInfo,
}

/// Why a numeric model cannot stand in for a fixed size.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SizeMismatch(pub String);

impl<const N: usize, const M: usize> Fixed<N, M> {
    pub fn new(model: NumericModel, info: &'static ModelInfo) -> Result<Self, SizeMismatch> {
        if model.dof() != N || model.constraints.len() != M {
            return Err(SizeMismatch(format!(
                "`{}` has {} coordinates and {} constraints, not {N} and {M}",
                model.name,
                model.dof(),
                model.constraints.len()
            )));
        }
        Ok(Fixed { model, info })
    }
}

fn point_kin<const N: usize>(p: super::PointState) -> PointKinematics<N> {
    let mut out = PointKinematics::<N> { position: p.position, drift: p.drift, ..Default::default() };
    for i in 0..N {
        for r in 0..3 {
            out.jacobian[r][i] = p.jacobian[i][r];
        }
    }
    out
}

impl<const N: usize, const M: usize> Model<N, M> for Fixed<N, M> {
    fn info(&self) -> &'static ModelInfo {
        self.info
    }
    /// The numeric path has no named parameters of its own (a model file's constants are folded
    /// into its equations); the time law's numbers (`T`, the fractions) are its parameters.
    fn set_param(&mut self, name: &str, value: f64) -> Result<(), UnknownParam> {
        match &mut self.model.time_law {
            Some(law) => law.set_param(name, value).map_err(|_| UnknownParam),
            None => Err(UnknownParam),
        }
    }
    fn param(&self, name: &str) -> Option<f64> {
        self.model.time_law.as_ref().and_then(|l| l.param(name))
    }
    fn time_law(&self) -> Option<TimeLaw> {
        self.model.time_law
    }
    fn set_time_law(&mut self, law: TimeLaw) -> Result<(), Untimed> {
        match &mut self.model.time_law {
            Some(current) => {
                *current = law;
                Ok(())
            }
            None => Err(Untimed),
        }
    }
    fn transforms(&self, q: &[f64; N], out: &mut [[[f64; 4]; 4]; N]) {
        for (l, p) in self.model.chain.poses(q).iter().enumerate() {
            for r in 0..4 {
                for c in 0..4 {
                    out[l][r][c] = p.frame[(r, c)];
                }
            }
        }
    }
    fn mass_matrix(&self, q: &[f64; N], out: &mut [[f64; N]; N]) {
        let m = self.model.mass_matrix(q);
        for i in 0..N {
            for j in 0..N {
                out[i][j] = m[(i, j)];
            }
        }
    }
    fn coriolis(&self, q: &[f64; N], qd: &[f64; N], out: &mut [f64; N]) {
        out.copy_from_slice(&self.model.coriolis(q, qd));
    }
    fn gravity(&self, q: &[f64; N], out: &mut [f64; N]) {
        out.copy_from_slice(&self.model.gravity(q));
    }
    fn terms(&self, q: &[f64; N], qd: &[f64; N], t: f64, out: &mut Terms<N, M>) {
        self.mass_matrix(q, &mut out.mass);
        self.coriolis(q, qd, &mut out.coriolis);
        self.gravity(q, &mut out.gravity);
        let c = self.model.constraint_terms(q, qd, t);
        for k in 0..M {
            out.a[k].copy_from_slice(&c.a[k]);
            out.b[k] = c.b[k];
        }
    }
    fn constraints(&self, q: &[f64; N], t: f64, out: &mut [f64; M]) {
        out.copy_from_slice(&self.model.constraint_terms(q, &[0.0; N], t).phi);
    }
    fn constraint_jacobian(&self, q: &[f64; N], t: f64, a: &mut [[f64; N]; M], phi_t: &mut [f64; M]) {
        let c = self.model.constraint_terms(q, &[0.0; N], t);
        for k in 0..M {
            a[k].copy_from_slice(&c.a[k]);
        }
        phi_t.copy_from_slice(&c.phi_t);
    }
    fn constraint_bias(&self, q: &[f64; N], qd: &[f64; N], t: f64, b: &mut [f64; M]) {
        b.copy_from_slice(&self.model.constraint_terms(q, qd, t).b);
    }
    fn point(&self, k: usize, q: &[f64; N], qd: &[f64; N], out: &mut PointKinematics<N>) {
        *out = point_kin(self.model.point(k, q, qd));
    }
    fn tip(&self, q: &[f64; N], qd: &[f64; N], out: &mut PointKinematics<N>) {
        *out = point_kin(self.model.tip(q, qd));
    }
    fn kinetic_energy(&self, q: &[f64; N], qd: &[f64; N]) -> f64 {
        self.model.kinetic_energy(q, qd)
    }
    fn potential_energy(&self, q: &[f64; N]) -> f64 {
        self.model.potential_energy(q)
    }
    fn inverse_dynamics(&self, q: &[f64; N], qd: &[f64; N], qdd: &[f64; N], tau: &mut [f64; N]) {
        tau.copy_from_slice(&self.model.inverse_dynamics(q, qd, qdd).0);
    }
    fn joint_force_map(&self, q: &[f64; N], qd: &[f64; N], f0: &mut [[f64; 3]; N], f1: &mut [[[f64; N]; 3]; N]) {
        // Exact for a map that is affine in qdd: the response to each unit acceleration.
        let base = self.model.inverse_dynamics(q, qd, &[0.0; N]).1;
        for i in 0..N {
            f0[i] = base[i].force;
        }
        for c in 0..N {
            let mut e = [0.0; N];
            e[c] = 1.0;
            let w = self.model.inverse_dynamics(q, qd, &e).1;
            for i in 0..N {
                for r in 0..3 {
                    f1[i][r][c] = w[i].force[r] - base[i].force[r];
                }
            }
        }
    }
    fn joint_wrenches(&self, q: &[f64; N], qd: &[f64; N], qdd: &[f64; N], out: &mut [Wrench; N]) {
        out.copy_from_slice(&self.model.inverse_dynamics(q, qd, qdd).1);
    }
}
