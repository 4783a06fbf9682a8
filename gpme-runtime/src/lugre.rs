//! LuGre friction, eqs. (6) to (8) of the paper, one bristle state `z` per joint.
//!
//! `zdot = qd (1 - sigma0 z sgn(qd) / g(qd))`, `g(v) = mu_k + (mu_s - mu_k) exp(-(v / v_s)^2)`,
//! `mu = sigma0 z + sigma1 zdot + sigma2 qd`; the friction torque of a revolute joint is
//! `mu f_n d / 2`, the force of a prismatic joint `mu f_n`, opposing the motion (it enters the
//! equations of motion as `-mu f_n r`). `f_n` is the joint's normal force, from Newton-Euler.

/// LuGre parameters of one joint (Table 1 of the paper).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LuGre {
    pub mu_s: f64,
    pub mu_k: f64,
    /// Bristle stiffness.
    pub sigma0: f64,
    /// Bristle damping.
    pub sigma1: f64,
    /// Viscous coefficient.
    pub sigma2: f64,
    /// Stribeck velocity.
    pub stribeck_velocity: f64,
    /// Lever of the normal force: `d / 2` for a revolute joint of diameter `d`, 1 for a
    /// prismatic joint.
    pub lever: f64,
}

impl LuGre {
    /// `g(v)`: must stay positive, since it divides.
    pub fn stribeck(&self, v: f64) -> f64 {
        let r = v / self.stribeck_velocity;
        self.mu_k + (self.mu_s - self.mu_k) * crate::math::exp(-r * r)
    }

    /// `zdot` of eq. (6).
    pub fn zdot(&self, v: f64, z: f64) -> f64 {
        let sgn = if v > 0.0 {
            1.0
        } else if v < 0.0 {
            -1.0
        } else {
            0.0
        };
        v * (1.0 - self.sigma0 * z * sgn / self.stribeck(v))
    }

    /// The friction coefficient `mu` of eq. (7), with `zdot` from eq. (6).
    pub fn coefficient(&self, v: f64, z: f64) -> (f64, f64) {
        let zd = self.zdot(v, z);
        (self.sigma0 * z + self.sigma1 * zd + self.sigma2 * v, zd)
    }

    /// The generalised friction force for a normal force `f_n` (eq. 8), opposing the motion.
    pub fn force(&self, mu: f64, normal_force: f64) -> f64 {
        -mu * normal_force * self.lever
    }
}
