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
    #[inline]
    pub fn stribeck(&self, v: f64) -> f64 {
        let r = v / self.stribeck_velocity;
        self.mu_k + (self.mu_s - self.mu_k) * gaussian(r)
    }

    /// `zdot` of eq. (6).
    #[inline]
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
    #[inline]
    pub fn coefficient(&self, v: f64, z: f64) -> (f64, f64) {
        let zd = self.zdot(v, z);
        (self.sigma0 * z + self.sigma1 * zd + self.sigma2 * v, zd)
    }

    /// The generalised friction force for a normal force `f_n` (eq. 8), opposing the motion.
    #[inline]
    pub fn force(&self, mu: f64, normal_force: f64) -> f64 {
        -mu * normal_force * self.lever
    }
}

/// `exp(-r^2)`, with the C library's exp only where it is not 0: beyond `|r| = 27.3` it
/// underflows, and the C library then takes a slow path that sets `errno` (a joint moving 27
/// Stribeck velocities fast does so at every stage). The same bits either way.
#[inline]
fn gaussian(r: f64) -> f64 {
    let x = -r * r;
    if x < UNDERFLOW {
        0.0
    } else {
        exp_not_hoisted(x)
    }
}

/// `exp` behind a call the optimiser may not move above the test in [`gaussian`]. Under `std`,
/// `exp` is an intrinsic that LLVM marks speculatable, and it was speculated: the stage's loop
/// over the joints was compiled without the branch, calling `exp(-1037)` and its slow path at
/// every stage (BENCHMARKS.md). LLVM speculates a call only to a function marked speculatable,
/// which it does not infer for one it compiles, so this call stays behind the test.
#[inline(never)]
fn exp_not_hoisted(x: f64) -> f64 {
    crate::math::exp(x)
}

/// Below this, `exp` rounds to 0 (its least positive value, 2^-1074, is `exp(-744.44)`; half of it
/// `exp(-745.13)`).
const UNDERFLOW: f64 = -746.0;

#[cfg(test)]
mod tests {
    //! Against closed forms worked by hand, with Table 1's revolute data (note `mu_s < mu_k`
    //! there) and a prismatic joint.

    use super::LuGre;

    /// Table 1, links 1 to 3, with a 50 mm joint (lever 0.025 m) and a nonzero `sigma2` so that
    /// the viscous term is seen.
    const REVOLUTE: LuGre = LuGre {
        mu_s: 0.1,
        mu_k: 0.2,
        sigma0: 2.5,
        sigma1: 1.5811388300841898,
        sigma2: 0.3,
        stribeck_velocity: 0.175,
        lever: 0.025,
    };
    /// Table 1, link 4, with `mu_s > mu_k` for a falling Stribeck curve.
    const PRISMATIC: LuGre =
        LuGre { mu_s: 0.3, mu_k: 0.2, sigma0: 25.0, sigma1: 5.0, sigma2: 0.0, stribeck_velocity: 0.001, lever: 1.0 };

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * (1.0 + b.abs())
    }

    /// The shortcut past the underflow returns what exp returns, on both sides of it (with the
    /// cut at -700, it went red).
    #[test]
    fn the_gaussian_is_exp_bit_for_bit() {
        for k in 0..400_000 {
            let r = f64::from(k) * 1e-4;
            assert_eq!(super::gaussian(r).to_bits(), crate::math::exp(-r * r).to_bits(), "r = {r}");
        }
    }

    #[test]
    fn stribeck_curve_matches_hand_values() {
        // g(v) = mu_k + (mu_s - mu_k) exp(-(v / v_s)^2); e^-1 = 0.36787944117144233,
        // e^-4 = 0.018_315_638_888_734_18.
        let cases = [
            (REVOLUTE, 0.0, 0.1),
            (REVOLUTE, 0.175, 0.2 - 0.1 * 0.36787944117144233),
            (REVOLUTE, -0.175, 0.2 - 0.1 * 0.36787944117144233),
            (REVOLUTE, 0.35, 0.2 - 0.1 * 0.018_315_638_888_734_18),
            (REVOLUTE, 100.0, 0.2),
            (PRISMATIC, 0.0, 0.3),
            (PRISMATIC, 0.001, 0.2 + 0.1 * 0.36787944117144233),
            (PRISMATIC, -0.002, 0.2 + 0.1 * 0.018_315_638_888_734_18),
        ];
        for (l, v, g) in cases {
            assert!(close(l.stribeck(v), g, 1e-15), "g({v}) = {} by hand {g}", l.stribeck(v));
        }
    }

    #[test]
    fn steady_state_friction_is_g_plus_sigma2_v_with_the_sign_of_v() {
        for l in [REVOLUTE, PRISMATIC] {
            for v in [0.01, 0.175, 2.0, -0.05, -3.0] {
                let g = l.stribeck(v);
                let z_ss = v.signum() * g / l.sigma0;
                let (mu, zdot) = l.coefficient(v, z_ss);
                assert!(zdot.abs() < 1e-15, "zdot at the steady bristle: {zdot}");
                let expected = v.signum() * g + l.sigma2 * v;
                assert!(close(mu, expected, 1e-14), "mu({v}) = {mu}, by hand {expected}");
                // The force opposes the motion whatever the normal force.
                assert!(l.force(mu, 40.0) * v < 0.0, "v = {v}: force {}", l.force(mu, 40.0));
            }
        }
    }

    #[test]
    fn bristle_rate_and_odd_symmetry() {
        let l = REVOLUTE;
        let (v, z) = (0.2, 0.03);
        // zdot = v (1 - sigma0 z sgn(v) / g(v)), mu = sigma0 z + sigma1 zdot + sigma2 v.
        let g = 0.2 - 0.1 * libm::exp(-(0.2f64 / 0.175).powi(2));
        let zdot = v * (1.0 - 2.5 * z / g);
        let (mu, zd) = l.coefficient(v, z);
        assert!(close(zd, zdot, 1e-15) && close(mu, 2.5 * z + 1.5811388300841898 * zdot + 0.3 * v, 1e-15));
        let (mu_neg, zd_neg) = l.coefficient(-v, -z);
        assert!(close(mu_neg, -mu, 1e-15) && close(zd_neg, -zd, 1e-15), "not odd: {mu_neg} {zd_neg}");
        // At rest the bristle does not move and only its deflection acts.
        assert_eq!(l.coefficient(0.0, z), (2.5 * z, 0.0));
    }

    /// At constant `v > 0`, eq. (6) is linear in `z`: `z(t) = g/sigma0 (1 - exp(-sigma0 v t / g))`.
    #[test]
    fn bristle_approaches_g_over_sigma0() {
        let l = PRISMATIC;
        // v = 10 v_s, so g = mu_k to 1e-43 and the time constant g / (sigma0 v) is 0.8 s.
        let v = 0.01;
        let g = l.stribeck(v);
        let (mut z, h) = (0.0, 1e-3);
        for k in 0..5000 {
            // RK4 on zdot(v, z).
            let k1 = l.zdot(v, z);
            let k2 = l.zdot(v, z + h / 2.0 * k1);
            let k3 = l.zdot(v, z + h / 2.0 * k2);
            let k4 = l.zdot(v, z + h * k3);
            z += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            let t = (k + 1) as f64 * h;
            let exact = g / l.sigma0 * (1.0 - libm::exp(-l.sigma0 * v * t / g));
            assert!((z - exact).abs() < 1e-12, "t = {t}: z {z}, closed form {exact}");
        }
        // After 6.25 time constants the bristle is within 0.2 % of g / sigma0, from below.
        let z_ss = g / l.sigma0;
        assert!(z < z_ss && (z_ss - z) < 2e-3 * z_ss, "z(5 s) = {z}, g / sigma0 = {z_ss}");
        assert!(l.zdot(v, z_ss).abs() < 1e-18 && l.zdot(v, 2.0 * z_ss) < 0.0 && l.zdot(v, 0.5 * z_ss) > 0.0);
    }

    #[test]
    fn revolute_lever_and_prismatic_force() {
        // Revolute: mu f_n d / 2 = 0.12 * 400 N * 0.025 m = 1.2 Nm, opposing.
        assert!(close(REVOLUTE.force(0.12, 400.0), -1.2, 1e-15), "{}", REVOLUTE.force(0.12, 400.0));
        // Prismatic: mu f_n = 0.12 * 400 N = 48 N.
        assert!(close(PRISMATIC.force(0.12, 400.0), -48.0, 1e-15));
        assert!(close(PRISMATIC.force(-0.12, 400.0), 48.0, 1e-15));
    }
}
