//! The control laws: each takes `(t, q, qd)` and returns the joint torques (forces), from the
//! reference and, where the law needs one, the nominal model's generated `M, h, g`. A tick
//! allocates nothing: every array is on the stack.

use super::reference::Reference;
use crate::{Model, Terms};

/// Per joint, the closed loop's natural frequency (rad/s) and damping ratio, from which each
/// law derives its gains (see each law).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains<const N: usize> {
    pub omega: [f64; N],
    pub zeta: [f64; N],
}

impl<const N: usize> Gains<N> {
    /// The same natural frequency `hz` (Hz) and damping ratio for every joint.
    pub fn uniform(hz: f64, zeta: f64) -> Gains<N> {
        Gains { omega: [2.0 * core::f64::consts::PI * hz; N], zeta: [zeta; N] }
    }
}

/// Joint torques from the time and the measured state. `&self`: the laws here keep no state
/// between ticks, so one can also be evaluated inside a plant's integration (an ideal continuous
/// controller).
pub trait Controller<const N: usize> {
    fn torque(&self, t: f64, q: &[f64; N], qd: &[f64; N]) -> [f64; N];
}

/// The reference torques alone, without feedback: what the reference dynamics say the motion
/// needs, applied open loop (the baseline every law is measured against).
#[derive(Clone, Copy, Debug)]
pub struct OpenLoop<R> {
    pub reference: R,
}

impl<const N: usize, R: Reference<N>> Controller<N> for OpenLoop<R> {
    fn torque(&self, t: f64, _: &[f64; N], _: &[f64; N]) -> [f64; N] {
        self.reference.at(t).tau
    }
}

/// `tau = tau_r + K_p e + K_d e'`, `e = q_r - q`. The gains are those of a unit-free second-order
/// loop scaled by each joint's own inertia at the reference's start, `K_p = m_jj omega^2`,
/// `K_d = 2 zeta omega m_jj`: decoupled and at that configuration, each joint's error then has
/// the natural frequency and damping asked for.
#[derive(Clone, Copy, Debug)]
pub struct FeedForwardPd<R, const N: usize> {
    pub reference: R,
    pub kp: [f64; N],
    pub kd: [f64; N],
}

impl<R: Reference<N>, const N: usize> FeedForwardPd<R, N> {
    pub fn new<const M: usize>(reference: R, gains: &Gains<N>, model: &impl Model<N, M>) -> Self {
        let start = reference.at(f64::NEG_INFINITY);
        let mut m = [[0.0; N]; N];
        model.mass_matrix(&start.q, &mut m);
        let mut kp = [0.0; N];
        let mut kd = [0.0; N];
        for j in 0..N {
            kp[j] = m[j][j] * gains.omega[j] * gains.omega[j];
            kd[j] = 2.0 * gains.zeta[j] * gains.omega[j] * m[j][j];
        }
        FeedForwardPd { reference, kp, kd }
    }
}

impl<const N: usize, R: Reference<N>> Controller<N> for FeedForwardPd<R, N> {
    fn torque(&self, t: f64, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        let r = self.reference.at(t);
        let mut tau = r.tau;
        for j in 0..N {
            tau[j] += self.kp[j] * (r.q[j] - q[j]) + self.kd[j] * (r.qd[j] - qd[j]);
        }
        tau
    }
}

/// Computed torque around the reference: `tau = M(q) (qdd_r + K_d e' + K_p e) + h(q, qd) + g(q)`
/// with the nominal model's generated terms, `K_p = omega^2`, `K_d = 2 zeta omega`. With an
/// exact model the error obeys `e'' + K_d e' + K_p e = 0` per joint.
#[derive(Clone, Copy, Debug)]
pub struct ComputedTorque<'m, Mo, R, const N: usize, const M: usize> {
    pub model: &'m Mo,
    pub reference: R,
    pub kp: [f64; N],
    pub kd: [f64; N],
}

impl<'m, Mo: Model<N, M>, R, const N: usize, const M: usize> ComputedTorque<'m, Mo, R, N, M> {
    pub fn new(model: &'m Mo, reference: R, gains: &Gains<N>) -> Self {
        let (mut kp, mut kd) = ([0.0; N], [0.0; N]);
        for j in 0..N {
            kp[j] = gains.omega[j] * gains.omega[j];
            kd[j] = 2.0 * gains.zeta[j] * gains.omega[j];
        }
        ComputedTorque { model, reference, kp, kd }
    }
}

impl<const N: usize, const M: usize, Mo: Model<N, M>, R: Reference<N>> Controller<N>
    for ComputedTorque<'_, Mo, R, N, M>
{
    fn torque(&self, t: f64, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        let r = self.reference.at(t);
        let mut terms = Terms::<N, M>::default();
        self.model.terms(q, qd, t, &mut terms);
        let mut a = [0.0; N];
        for j in 0..N {
            a[j] = r.qdd[j] + self.kd[j] * (r.qd[j] - qd[j]) + self.kp[j] * (r.q[j] - q[j]);
        }
        let mut tau = [0.0; N];
        for i in 0..N {
            tau[i] = terms.coriolis[i] + terms.gravity[i] + (0..N).map(|j| terms.mass[i][j] * a[j]).sum::<f64>();
        }
        tau
    }
}

/// Slotine and Li's passivity-based law: with `e = q_r - q`, `qd_s = qd_r + Lambda e`,
/// `qdd_s = qdd_r + Lambda e'` and `sigma = qd_s - qd`,
/// `tau = M(q) qdd_s + C(q, qd) qd_s + g(q) + K sigma`.
///
/// Stability: `V = sigma' M sigma / 2` has `V' = -sigma' K sigma` when `M' - 2C` is
/// skew-symmetric, which holds for the Christoffel-symbol `C`; then `sigma -> 0` and, since
/// `e' + Lambda e = sigma`, `e -> 0` (Slotine & Li 1987). The generated `h(q, qd) = C(q, qd) qd`
/// is the quadratic form `Gamma_q(qd, qd)` of those symbols, so `C(q, qd) v = Gamma_q(qd, v)` is
/// `(h(q, qd + v) - h(q, qd - v)) / 4` by polarisation: two more `h` evaluations, no new code.
///
/// Gains: the decoupled nominal error is a cascade of two first-order loops with rates
/// `Lambda` and `K / m_jj`; they are the two real roots of `x^2 - 2 zeta omega x + omega^2`
/// (so `zeta >= 1`; `zeta = 1` puts both at `omega`), with `m_jj` at the reference's start.
#[derive(Clone, Copy, Debug)]
pub struct SlotineLi<'m, Mo, R, const N: usize, const M: usize> {
    pub model: &'m Mo,
    pub reference: R,
    pub lambda: [f64; N],
    pub k: [f64; N],
}

/// Slotine-Li's error dynamics have real rates only: a damping ratio below 1 has none.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnderDamped {
    pub joint: usize,
    pub zeta: f64,
}

impl<'m, Mo: Model<N, M>, R: Reference<N>, const N: usize, const M: usize> SlotineLi<'m, Mo, R, N, M> {
    pub fn new(model: &'m Mo, reference: R, gains: &Gains<N>) -> Result<Self, UnderDamped> {
        let start = reference.at(f64::NEG_INFINITY);
        let mut m = [[0.0; N]; N];
        model.mass_matrix(&start.q, &mut m);
        let (mut lambda, mut k) = ([0.0; N], [0.0; N]);
        for j in 0..N {
            let (w, z) = (gains.omega[j], gains.zeta[j]);
            if z.is_nan() || z < 1.0 {
                return Err(UnderDamped { joint: j, zeta: z });
            }
            let root = crate::math::sqrt(z * z - 1.0);
            lambda[j] = w * (z - root);
            k[j] = w * (z + root) * m[j][j];
        }
        Ok(SlotineLi { model, reference, lambda, k })
    }
}

impl<const N: usize, const M: usize, Mo: Model<N, M>, R: Reference<N>> Controller<N> for SlotineLi<'_, Mo, R, N, M> {
    fn torque(&self, t: f64, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        let r = self.reference.at(t);
        let mut terms = Terms::<N, M>::default();
        self.model.terms(q, qd, t, &mut terms);
        let (mut qd_s, mut qdd_s, mut sigma) = ([0.0; N], [0.0; N], [0.0; N]);
        let (mut plus, mut minus) = ([0.0; N], [0.0; N]);
        for j in 0..N {
            qd_s[j] = r.qd[j] + self.lambda[j] * (r.q[j] - q[j]);
            qdd_s[j] = r.qdd[j] + self.lambda[j] * (r.qd[j] - qd[j]);
            sigma[j] = qd_s[j] - qd[j];
            plus[j] = qd[j] + qd_s[j];
            minus[j] = qd[j] - qd_s[j];
        }
        let (mut h_plus, mut h_minus) = ([0.0; N], [0.0; N]);
        self.model.coriolis(q, &plus, &mut h_plus);
        self.model.coriolis(q, &minus, &mut h_minus);
        let mut tau = [0.0; N];
        for i in 0..N {
            let c_qd_s = 0.25 * (h_plus[i] - h_minus[i]);
            let m_qdd_s: f64 = (0..N).map(|j| terms.mass[i][j] * qdd_s[j]).sum();
            tau[i] = m_qdd_s + c_qd_s + terms.gravity[i] + self.k[i] * sigma[i];
        }
        tau
    }
}
