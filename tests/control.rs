//! The tracking laws' model terms (`gpme::runtime::control`), against properties a wrong term
//! breaks: Slotine-Li's `C(q, qd) qd_s` makes `M' - 2C` skew-symmetric, and its gains are the two
//! rates asked for.

use gpme::runtime::control::{Controller, Gains, ReferencePoint, Sampled, SlotineLi};
use gpme::Model;

/// A reference that holds `q_r` with velocity `qd_r` and acceleration `qdd_r` at every sample.
fn reference<const N: usize>(q: [f64; N], qd: [f64; N], qdd: [f64; N]) -> Vec<ReferencePoint<N>> {
    (0..3).map(|k| ReferencePoint { t: k as f64, q, qd, qdd, tau: [0.0; N] }).collect()
}

/// `C(q, qd) qd_s` as Slotine-Li applies it is the Christoffel `C`: with it,
/// `qd_s' (M' - 2 C) qd_s = 0` for the `M' = dM/dt` along `qd` (here by central differences).
#[test]
fn slotine_lis_coriolis_term_makes_m_dot_minus_2c_skew() {
    let model = gpme_models::puma560::Model::default();
    let q = [0.3, -0.7, 0.4, 0.9, -0.5, 0.2];
    let qd = [0.8, -0.4, 1.1, -0.6, 0.7, 1.3];
    let (q_r, qd_r) = ([0.35, -0.6, 0.3, 1.0, -0.45, 0.1], [0.2, 0.9, -0.5, 0.4, -1.2, 0.6]);
    let samples = reference(q_r, qd_r, [0.0; 6]);
    let r = Sampled::new(&samples).unwrap();
    let gains = Gains::<6>::uniform(3.0, 1.0);
    let law = SlotineLi::new(&model, r, &gains).unwrap();
    let tau = law.torque(1.0, &q, &qd);
    // Take M qdd_s + g + K sigma back out of tau: what is left is C(q, qd) qd_s.
    let (mut m, mut g) = ([[0.0; 6]; 6], [0.0; 6]);
    model.mass_matrix(&q, &mut m);
    model.gravity(&q, &mut g);
    let mut c_qds = [0.0; 6];
    let mut qd_s = [0.0; 6];
    for i in 0..6 {
        qd_s[i] = qd_r[i] + law.lambda[i] * (q_r[i] - q[i]);
        let qdd_s: Vec<f64> = (0..6).map(|j| law.lambda[j] * (qd_r[j] - qd[j])).collect();
        let m_qdd: f64 = (0..6).map(|j| m[i][j] * qdd_s[j]).sum();
        c_qds[i] = tau[i] - m_qdd - g[i] - law.k[i] * (qd_s[i] - qd[i]);
    }
    let eps = 1e-6;
    let shifted = |sign: f64| -> [[f64; 6]; 6] {
        let mut x = q;
        for i in 0..6 {
            x[i] += sign * eps * qd[i];
        }
        let mut out = [[0.0; 6]; 6];
        model.mass_matrix(&x, &mut out);
        out
    };
    let mp = shifted(1.0);
    let mminus = shifted(-1.0);
    let mut quad = 0.0;
    let mut scale = 0.0;
    for i in 0..6 {
        for j in 0..6 {
            let mdot = (mp[i][j] - mminus[i][j]) / (2.0 * eps);
            quad += qd_s[i] * mdot * qd_s[j];
            scale += (qd_s[i] * mdot * qd_s[j]).abs();
        }
        quad -= 2.0 * qd_s[i] * c_qds[i];
    }
    assert!(quad.abs() < 1e-6 * scale.max(1.0), "qd_s' (M' - 2C) qd_s = {quad:e} (scale {scale:e})");
    // h(q, qd) in its place (a tempting shortcut) breaks it.
    let mut h = [0.0; 6];
    model.coriolis(&q, &qd, &mut h);
    let wrong: f64 = quad + 2.0 * (0..6).map(|i| qd_s[i] * (c_qds[i] - h[i])).sum::<f64>();
    assert!(wrong.abs() > 1e-3 * scale, "the check cannot tell h from C qd_s: {wrong:e}");
}

/// Slotine-Li's error is a cascade of two rates, `Lambda` and `K / m_jj`: the roots of
/// `x^2 - 2 zeta omega x + omega^2`.
#[test]
fn slotine_lis_gains_are_the_two_rates_of_the_damping_asked_for() {
    let model = gpme_models::puma560::Model::default();
    let samples = reference([0.1; 6], [0.0; 6], [0.0; 6]);
    let r = Sampled::new(&samples).unwrap();
    let (hz, zeta) = (4.0, 2.0);
    let law = SlotineLi::new(&model, r, &Gains::<6>::uniform(hz, zeta)).unwrap();
    let mut m = [[0.0; 6]; 6];
    model.mass_matrix(&[0.1; 6], &mut m);
    let w = 2.0 * std::f64::consts::PI * hz;
    for j in 0..6 {
        let (a, b) = (law.lambda[j], law.k[j] / m[j][j]);
        assert!(
            (a * b - w * w).abs() < 1e-9 * w * w && (a + b - 2.0 * zeta * w).abs() < 1e-9 * w,
            "joint {j}: {a} {b}"
        );
        assert!(a < b, "Lambda is the slower rate");
    }
    assert!(SlotineLi::new(&model, r, &Gains::<6>::uniform(hz, 0.9)).is_err());
}
