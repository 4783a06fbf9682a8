//! The constraint terms of timed constraints against finite differences along a path `q(t)`:
//! `dPhi/dt = A qd + Phi_t` and `d^2 Phi/dt^2 = A qdd + b` (so that `A qdd + b = 0` holds the
//! constraint), with `s(t)` from a time law.

use nalgebra::Vector3;

use super::{Chain, Expr, Joint, NumericConstraint, NumericModel, NumericPoint};
use crate::{Convention, JointKind, TimeLaw};

/// A spatial 3R arm with a point on link 2 and one on link 3, and constraints that use the
/// points, `t` and `s` nonlinearly (and in products), so that every term of b is exercised.
fn timed_model() -> NumericModel {
    let mut joints = vec![
        Joint::new(JointKind::Revolute, 0.0, 0.3, 0.4, core::f64::consts::FRAC_PI_2),
        Joint::new(JointKind::Revolute, 0.0, 0.0, 0.5, 0.0),
        Joint::new(JointKind::Revolute, 0.0, 0.0, 0.3, 0.0),
    ];
    for j in &mut joints {
        j.mass = 1.0;
    }
    let points = vec![
        NumericPoint { name: "B".into(), link: 1, position: Vector3::new(0.0, 0.0, 0.1) },
        NumericPoint { name: "E".into(), link: 2, position: Vector3::new(0.05, 0.02, 0.0) },
    ];
    // Variables: x_B y_B z_B x_E y_E z_E t s.
    let nv = 3 * points.len() + 2;
    let names = ["x_B", "y_B", "z_B", "x_E", "y_E", "z_E", "t", "s"];
    let resolve = |n: &str| names.iter().position(|x| *x == n).map(Ok);
    let constraints = [
        ("c1", "x_E - 0.5 - 0.3 * cos(3 * s) = 0"),
        ("c2", "y_E * s - 0.2 * sin(3 * s) + 0.1 * t * s = 0"),
        ("c3", "z_E * x_B + s^2 * y_B = 0"),
    ]
    .iter()
    .map(|(name, text)| NumericConstraint {
        name: name.to_string(),
        phi: Expr::parse_equation(text, nv, &resolve).unwrap(),
    })
    .collect();
    NumericModel {
        name: "timed".into(),
        coordinates: vec!["q1".into(), "q2".into(), "q3".into()],
        chain: Chain { convention: Convention::Standard, joints, gravity: Vector3::new(0.0, 0.0, -9.81) },
        points,
        constraints,
        independent: vec![],
        tip: Some(1),
        time_law: Some(TimeLaw::Quintic { duration: 1.0 }),
        tasks: vec![],
    }
}

/// A smooth path through joint space with its rates.
fn path(t: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let q = [0.3 + 0.7 * t.sin(), -0.4 + 0.5 * t * t, 1.1 - 0.8 * t + 0.3 * t * t * t];
    let qd = [0.7 * t.cos(), t, -0.8 + 0.9 * t * t];
    let qdd = [-0.7 * t.sin(), 1.0, 1.8 * t];
    (q, qd, qdd)
}

fn phi(m: &NumericModel, t: f64) -> Vec<f64> {
    m.constraint_terms(&path(t).0, &[0.0; 3], t).phi
}

#[test]
fn timed_constraint_terms_match_finite_differences() {
    let m = timed_model();
    // Inside the law's motion (s'' != 0 there), at rest points of q excluded.
    for t in [0.21, 0.47, 0.8] {
        let (q, qd, qdd) = path(t);
        let c = m.constraint_terms(&q, &qd, t);
        let h = 1e-4;
        let (p0, pp, pm) = (phi(&m, t), phi(&m, t + h), phi(&m, t - h));
        for k in 0..m.constraints.len() {
            let a_qd: f64 = (0..3).map(|i| c.a[k][i] * qd[i]).sum();
            let a_qdd: f64 = (0..3).map(|i| c.a[k][i] * qdd[i]).sum();
            let rate = (pp[k] - pm[k]) / (2.0 * h);
            let second = (pp[k] - 2.0 * p0[k] + pm[k]) / (h * h);
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-6 * (1.0 + b.abs());
            assert!(close(a_qd + c.phi_t[k], rate), "t = {t}, {k}: A qd + phi_t = {}, FD {rate}", a_qd + c.phi_t[k]);
            assert!(close(a_qdd + c.b[k], second), "t = {t}, {k}: A qdd + b = {}, FD {second}", a_qdd + c.b[k]);
        }
    }
}

#[test]
fn without_a_time_law_s_stays_zero() {
    let mut m = timed_model();
    m.time_law = None;
    let (q, qd, _) = path(0.4);
    let c = m.constraint_terms(&q, &qd, 0.4);
    // c1 at s = 0: x_E - 0.8.
    let e = m.point(1, &q, &qd);
    assert!((c.phi[0] - (e.position[0] - 0.8)).abs() < 1e-15);
    assert_eq!(c.phi_t[0], 0.0);
}

fn info() -> &'static crate::ModelInfo {
    Box::leak(Box::new(crate::ModelInfo {
        name: "timed",
        convention: "numeric",
        coordinates: &["q1", "q2", "q3"],
        joints: &[JointKind::Revolute; 3],
        ranges: &[None; 3],
        params: &[],
        points: &[],
        constraints: &["c1", "c2", "c3"],
        independent: &[],
        dependent: &[0, 1, 2],
        tasks: &[],
        time_law: Some(TimeLaw::Quintic { duration: 1.0 }),
        tip: Some(1),
        mass_algorithm: "",
        ops: &[],
        equations: "",
        equations_latex: "",
    }))
}

#[test]
fn fixed_hands_its_time_law_and_its_numbers_to_the_model_trait() {
    use crate::{Model, UnknownParam, Untimed};
    let mut f = super::Fixed::<3, 3>::new(timed_model(), info()).unwrap();
    assert_eq!(f.param("T"), Some(1.0));
    f.set_param("T", 2.0).unwrap();
    assert_eq!(f.time_law(), Some(TimeLaw::Quintic { duration: 2.0 }));
    // The law moves s: half as fast at twice the duration, so phi_t halves at the same s.
    let (q, t) = (path(0.3).0, 0.6);
    let (mut a, mut slow) = ([[0.0; 3]; 3], [0.0; 3]);
    f.constraint_jacobian(&q, t, &mut a, &mut slow);
    f.set_time_law(TimeLaw::Quintic { duration: 1.0 }).unwrap();
    let mut fast = [0.0; 3];
    f.constraint_jacobian(&q, t / 2.0, &mut a, &mut fast);
    // c1 has no t: its phi_t is Phi_s s' alone.
    assert!((slow[0] - fast[0] / 2.0).abs() < 1e-12, "{slow:?} {fast:?}");
    assert_eq!(f.set_param("accel_fraction", 0.2), Err(UnknownParam));
    f.set_time_law(TimeLaw::Trapezoidal { duration: 1.0, accel_fraction: 0.25 }).unwrap();
    f.set_param("accel_fraction", 0.2).unwrap();
    assert_eq!(f.param("accel_fraction"), Some(0.2));

    let mut untimed = timed_model();
    untimed.time_law = None;
    let mut f = super::Fixed::<3, 3>::new(untimed, info()).unwrap();
    assert_eq!((f.time_law(), f.param("T")), (None, None));
    assert_eq!(f.set_time_law(TimeLaw::Quintic { duration: 1.0 }), Err(Untimed));
    assert_eq!(f.set_param("T", 1.0), Err(UnknownParam));
}
