//! Point kinematics: world position, Jacobian `C` and drift `d` (eq. 10).

use crate::chain::Symbols;
use crate::diff::Differ;
use crate::expr::{Arena, Id};
use crate::linalg::{v_zero, V3};

#[derive(Debug, Clone)]
pub struct PointExpr {
    pub position: V3,
    /// `C`, 3 rows of n (eq. 10).
    pub jacobian: Vec<[Id; 3]>,
    /// `d = (dC/dt) qd` (eq. 10).
    pub drift: V3,
}

/// C = dp/dq and d = sum_i d(C qd)/dq_i qd_i (eq. 10).
pub(super) fn jacobian_and_drift(a: &mut Arena, differ: &mut Differ, syms: &Symbols, p: &V3) -> (Vec<[Id; 3]>, V3) {
    let jac: Vec<[Id; 3]> =
        syms.q.iter().map(|&q| [differ.diff(a, p[0], q), differ.diff(a, p[1], q), differ.diff(a, p[2], q)]).collect();
    let mut drift = v_zero(a);
    for k in 0..3 {
        let terms: Vec<Id> = jac.iter().zip(&syms.qd).map(|(c, &qd)| a.mul2(c[k], qd)).collect();
        let cqd = a.add(&terms);
        let dterms: Vec<Id> = syms
            .q
            .iter()
            .zip(&syms.qd)
            .map(|(&q, &qd)| {
                let d = differ.diff(a, cqd, q);
                a.mul2(d, qd)
            })
            .collect();
        drift[k] = a.add(&dterms);
    }
    (jac, drift)
}
