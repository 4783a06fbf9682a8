//! The reference a controller tracks: `q_r(t), qd_r(t), qdd_r(t)` and the torques `tau_r(t)` the
//! reference dynamics say the motion needs, sampled from a run.

/// The reference at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReferencePoint<const N: usize> {
    pub t: f64,
    pub q: [f64; N],
    pub qd: [f64; N],
    pub qdd: [f64; N],
    /// The torque (force) each joint must receive: `M qdd + h + g` of the reference motion.
    pub tau: [f64; N],
}

/// What a controller tracks.
pub trait Reference<const N: usize> {
    /// The reference at `t`; before its start and after its end, the first and last point held.
    fn at(&self, t: f64) -> ReferencePoint<N>;
}

/// Why samples cannot make a [`Sampled`] reference.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReferenceError {
    /// Fewer than two samples.
    TooFew,
    /// The samples are not on one uniform, increasing time grid (the sample named); only the
    /// last interval may be shorter (a run whose end is not a whole number of steps).
    NotUniform(usize),
}

impl core::fmt::Display for ReferenceError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ReferenceError::TooFew => f.write_str("a reference needs at least two samples"),
            ReferenceError::NotUniform(k) => {
                write!(
                    f,
                    "sample {k} of the reference is off its uniform time grid (only the last step may be shorter)"
                )
            }
        }
    }
}

/// A reference sampled on a uniform grid (a recorded run). Between two samples `q` is the quintic
/// that matches `q, qd, qdd` at both, so the interpolated `qd` and `qdd` are exactly its first and
/// second derivatives (a controller's feed-forward and feedback then agree), and `q` is twice
/// continuously differentiable across samples. `tau` is interpolated linearly.
#[derive(Clone, Copy, Debug)]
pub struct Sampled<'a, const N: usize> {
    samples: &'a [ReferencePoint<N>],
    t0: f64,
    dt: f64,
}

impl<'a, const N: usize> Sampled<'a, N> {
    pub fn new(samples: &'a [ReferencePoint<N>]) -> Result<Sampled<'a, N>, ReferenceError> {
        if samples.len() < 2 {
            return Err(ReferenceError::TooFew);
        }
        let t0 = samples[0].t;
        let dt = samples[1].t - t0;
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(ReferenceError::NotUniform(1));
        }
        let last = samples.len() - 1;
        for (k, s) in samples.iter().enumerate() {
            let on_grid = t0 + k as f64 * dt;
            let off = (s.t - on_grid).abs() > 1e-9 * dt + 1e-15 * s.t.abs();
            // The last sample may come early: a run's last step is shortened to end at t_end.
            let short_last = k == last && k > 1 && s.t > samples[k - 1].t && s.t < on_grid;
            if off && !short_last {
                return Err(ReferenceError::NotUniform(k));
            }
        }
        Ok(Sampled { samples, t0, dt })
    }

    pub fn start(&self) -> f64 {
        self.t0
    }

    pub fn end(&self) -> f64 {
        self.samples[self.samples.len() - 1].t
    }
}

impl<const N: usize> Reference<N> for Sampled<'_, N> {
    fn at(&self, t: f64) -> ReferencePoint<N> {
        let last = self.samples.len() - 1;
        if t.is_nan() || t <= self.t0 {
            return ReferencePoint { t, ..self.samples[0] };
        }
        if t >= self.samples[last].t {
            return ReferencePoint { t, ..self.samples[last] };
        }
        let x = (t - self.t0) / self.dt;
        let k = (libm::floor(x) as usize).min(last - 1);
        let (a, b) = (&self.samples[k], &self.samples[k + 1]);
        let h = b.t - a.t;
        let s = ((t - a.t) / h).clamp(0.0, 1.0);
        let (s2, s3) = (s * s, s * s * s);
        let (s4, s5) = (s3 * s, s3 * s2);
        // Quintic Hermite basis for p0, v0 h, a0 h^2, p1, v1 h, a1 h^2, and its derivatives in s.
        let base = [
            1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5,
            s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5,
            0.5 * (s2 - 3.0 * s3 + 3.0 * s4 - s5),
            10.0 * s3 - 15.0 * s4 + 6.0 * s5,
            -4.0 * s3 + 7.0 * s4 - 3.0 * s5,
            0.5 * (s3 - 2.0 * s4 + s5),
        ];
        let d1 = [
            -30.0 * s2 + 60.0 * s3 - 30.0 * s4,
            1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4,
            0.5 * (2.0 * s - 9.0 * s2 + 12.0 * s3 - 5.0 * s4),
            30.0 * s2 - 60.0 * s3 + 30.0 * s4,
            -12.0 * s2 + 28.0 * s3 - 15.0 * s4,
            0.5 * (3.0 * s2 - 8.0 * s3 + 5.0 * s4),
        ];
        let d2 = [
            -60.0 * s + 180.0 * s2 - 120.0 * s3,
            -36.0 * s + 96.0 * s2 - 60.0 * s3,
            0.5 * (2.0 - 18.0 * s + 36.0 * s2 - 20.0 * s3),
            60.0 * s - 180.0 * s2 + 120.0 * s3,
            -24.0 * s + 84.0 * s2 - 60.0 * s3,
            0.5 * (6.0 * s - 24.0 * s2 + 20.0 * s3),
        ];
        let mut out = ReferencePoint { t, q: [0.0; N], qd: [0.0; N], qdd: [0.0; N], tau: [0.0; N] };
        for j in 0..N {
            let c = [a.q[j], a.qd[j] * h, a.qdd[j] * h * h, b.q[j], b.qd[j] * h, b.qdd[j] * h * h];
            let dot = |w: &[f64; 6]| w.iter().zip(&c).map(|(w, c)| w * c).sum::<f64>();
            out.q[j] = dot(&base);
            out.qd[j] = dot(&d1) / h;
            out.qdd[j] = dot(&d2) / (h * h);
            out.tau[j] = a.tau[j] + s * (b.tau[j] - a.tau[j]);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A quintic in time is reproduced exactly, with its derivatives.
    #[test]
    fn a_quintic_is_interpolated_exactly_with_its_derivatives() {
        let q = |t: f64| 0.3 + t - 2.0 * t * t + 0.5 * t.powi(3) + 0.25 * t.powi(4) - 0.1 * t.powi(5);
        let qd = |t: f64| 1.0 - 4.0 * t + 1.5 * t * t + t.powi(3) - 0.5 * t.powi(4);
        let qdd = |t: f64| -4.0 + 3.0 * t + 3.0 * t * t - 2.0 * t.powi(3);
        let samples: [ReferencePoint<1>; 5] = core::array::from_fn(|k| {
            let t = 0.25 * k as f64;
            ReferencePoint { t, q: [q(t)], qd: [qd(t)], qdd: [qdd(t)], tau: [k as f64] }
        });
        let r = Sampled::new(&samples).unwrap();
        for t in [0.0, 0.1, 0.37, 0.5, 0.61, 0.99, 1.0] {
            let p = r.at(t);
            assert!((p.q[0] - q(t)).abs() < 1e-13, "q at {t}");
            assert!((p.qd[0] - qd(t)).abs() < 1e-12, "qd at {t}");
            assert!((p.qdd[0] - qdd(t)).abs() < 1e-10, "qdd at {t}");
            assert!((p.tau[0] - 4.0 * t).abs() < 1e-12, "tau at {t}");
        }
        assert_eq!(r.at(-1.0).q, samples[0].q);
        assert_eq!(r.at(7.0).qd, samples[4].qd);
    }

    #[test]
    fn samples_off_a_uniform_grid_are_refused() {
        let p = |t: f64| ReferencePoint { t, q: [0.0], qd: [0.0], qdd: [0.0], tau: [0.0] };
        assert_eq!(Sampled::new(&[p(0.0)]).unwrap_err(), ReferenceError::TooFew);
        assert_eq!(Sampled::new(&[p(0.0), p(0.1), p(0.25)]).unwrap_err(), ReferenceError::NotUniform(2));
        assert_eq!(Sampled::new(&[p(0.0), p(0.1), p(0.15), p(0.3)]).unwrap_err(), ReferenceError::NotUniform(2));
        // A shorter last step is a run's end between steps.
        assert!(Sampled::new(&[p(0.0), p(0.1), p(0.2), p(0.25)]).is_ok());
    }
}
