//! Drives: generalised forces applied at the joints, with the sign convention of the equations of
//! motion `M qdd + h + g = Q` (a positive force pushes its coordinate towards larger values).
//!
//! The paper writes `Q = -(g + t + f)` with `t_dr^(3) = -s (psi_a - psi3)`; on `psi3` that is the
//! restoring torque `+s (psi_a - psi3)`, which is what [`Drive::Spring`] applies. Read with the
//! same sign, its `t_dr^(1) = 20 Nm` would act as -20 Nm on `psi1`; the study applies +20 Nm
//! (the ellipse is symmetric, so only the direction of travel changes).

/// A target as a function of time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Profile {
    Constant(f64),
    /// `from` before `at`, `to` from `at` on.
    Step {
        from: f64,
        to: f64,
        at: f64,
    },
    /// Linear from `from` at `t0` to `to` at `t1`, constant outside.
    Ramp {
        from: f64,
        to: f64,
        t0: f64,
        t1: f64,
    },
    /// `from + (to - from) (1 - cos(pi (t - t0) / (t1 - t0))) / 2` on `[t0, t1]`, constant
    /// outside: zero velocity at both ends.
    CosineRamp {
        from: f64,
        to: f64,
        t0: f64,
        t1: f64,
    },
}

impl Profile {
    /// Inlined into the stage, as [`Drive::force`] is: compiled apart, the cosine ramp's
    /// polynomial ran outside the stage's AVX2 copy and behind a call (6 % of the paper arm's
    /// friction stage in perf).
    #[inline(always)]
    pub fn value(&self, t: f64) -> f64 {
        match *self {
            Profile::Constant(v) => v,
            Profile::Step { from, to, at } => {
                if t < at {
                    from
                } else {
                    to
                }
            }
            Profile::Ramp { from, to, t0, t1 } => from + (to - from) * unit(t, t0, t1),
            Profile::CosineRamp { from, to, t0, t1 } => {
                // `cos_pi` rather than the C library's call (4 % of the paper arm's friction
                // stage: `math/cos_pi.rs`); outside the ramp, where a stage still evaluates the
                // drive long after it, the cosine of 0 or pi is 1 or -1: the same bits, none of
                // the polynomial's work.
                let cos = if t <= t0 {
                    1.0
                } else if t >= t1 {
                    -1.0
                } else {
                    crate::math::cos_pi((t - t0) / (t1 - t0))
                };
                from + (to - from) * (1.0 - cos) / 2.0
            }
        }
    }
}

fn unit(t: f64, t0: f64, t1: f64) -> f64 {
    if t <= t0 {
        0.0
    } else if t >= t1 {
        1.0
    } else {
        (t - t0) / (t1 - t0)
    }
}

/// The drive of one joint.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Drive {
    #[default]
    None,
    /// A constant torque (revolute) or force (prismatic).
    Constant(f64),
    /// A flexible drive: `stiffness (target(t) - q) - damping qd`.
    Spring { stiffness: f64, damping: f64, target: Profile },
}

impl Drive {
    /// The generalised force at `(t, q, qd)` of the driven coordinate. Inlined: a stage calls
    /// it for every joint, and a constant drive is then one load.
    #[inline]
    pub fn force(&self, t: f64, q: f64, qd: f64) -> f64 {
        match *self {
            Drive::None => 0.0,
            Drive::Constant(f) => f,
            Drive::Spring { stiffness, damping, target } => stiffness * (target.value(t) - q) - damping * qd,
        }
    }
}

/// Extra generalised forces supplied by the user, added to drives; must not allocate.
pub trait Forces<const N: usize> {
    /// Adds this force's contribution at `(t, q, qd)` to `out`.
    fn add(&self, t: f64, q: &[f64; N], qd: &[f64; N], out: &mut [f64; N]);
}

/// No extra forces.
impl<const N: usize> Forces<N> for () {
    fn add(&self, _: f64, _: &[f64; N], _: &[f64; N], _: &mut [f64; N]) {}
}

/// Any closure `|t, q, qd, out|` that adds into `out`.
impl<const N: usize, F: Fn(f64, &[f64; N], &[f64; N], &mut [f64; N])> Forces<N> for F {
    fn add(&self, t: f64, q: &[f64; N], qd: &[f64; N], out: &mut [f64; N]) {
        self(t, q, qd, out)
    }
}

#[cfg(test)]
mod tests {
    use super::Profile;
    use core::f64::consts::PI;

    /// The cosine ramp is its formula with `cos(pi u)` (`math::cos_pi`) at every `t`, and its
    /// ends exactly: `from` up to `t0` and `to` from `t1` on (the cosine of 0 and pi is 1 and
    /// -1 exactly, and the formula gives `to` at its end only where `to - from` is exact: here
    /// it is not, so the end is `0.7 + (0.1 - 0.7)`, as the formula says). Within 1e-15 of the
    /// formula with the C library's cosine.
    #[test]
    fn the_cosine_ramp_is_its_formula_everywhere() {
        let (from, to, t0, t1) = (0.7, 0.1, 0.25, 0.5);
        let ramp = Profile::CosineRamp { from, to, t0, t1 };
        for k in 0..=1000 {
            let t = f64::from(k) * 1e-3;
            let u = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
            let formula = from + (to - from) * (1.0 - crate::math::cos_pi(u)) / 2.0;
            assert_eq!(ramp.value(t).to_bits(), formula.to_bits(), "t = {t}");
            let libm = from + (to - from) * (1.0 - crate::math::cos(PI * u)) / 2.0;
            assert!((ramp.value(t) - libm).abs() < 1e-15, "t = {t}");
        }
        assert_eq!((ramp.value(0.0), ramp.value(1.0)), (from, from + (to - from)));
    }
}
