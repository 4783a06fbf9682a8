//! Constraint terms: Phi, A = dPhi/dq, Phi_t and the bias b, by the chain rule through the
//! point coordinates.

use super::PointExpr;
use crate::chain::{self, Env, Symbols};
use crate::diff::Differ;
use crate::expr::{Arena, Id, SymKind};
use crate::model::Model;
use std::collections::HashMap;

type ConstraintParts = (Vec<Id>, Vec<Vec<Id>>, Vec<Id>, Vec<Id>);

/// Phi, A, Phi_t and b of every constraint, by the chain rule through the point coordinates.
///
/// Each constraint is first built over stand-ins X for the point coordinates, so its derivatives
/// are small: with z = (X, q, t) and rates zdot = (C qd, qd, 1),
/// `A_i = sum_k dPhi/dX_k C_ki + dPhi/dq_i` and
/// `b = sum_k dPhi/dX_k d_k + sum_uv d2Phi/dz_u dz_v zdot_u zdot_v`,
/// which for the paper's ellipse is exactly its `u` and `v` (eq. 10) built on the point's `C`
/// and `d`. Differentiating the substituted Phi instead repeats the chain's derivatives inside
/// every term: for the paper's model that took `b` from 301 to 193 operations.
pub(super) fn constraint_terms(
    a: &mut Arena,
    differ: &mut Differ,
    model: &Model,
    syms: &Symbols,
    points: &[PointExpr],
) -> ConstraintParts {
    let n = syms.q.len();
    let mut stand_in = Vec::new();
    let mut subst = HashMap::new();
    // Variables z with their rates zdot and, for point coordinates, the drift d (the part of
    // zddot that does not multiply qdd).
    let mut vars: Vec<(Id, Id, Option<Id>)> = Vec::new();
    for (k, p) in model.points.iter().enumerate() {
        let mut xs = [a.zero(); 3];
        for r in 0..3 {
            let name = format!("{}.{}", p.name, ["x", "y", "z"][r]);
            let x = a.sym(&name, SymKind::Placeholder(3 * k + r));
            xs[r] = x;
            subst.insert(x, points[k].position[r]);
            let terms: Vec<Id> = (0..n).map(|i| a.mul2(points[k].jacobian[i][r], syms.qd[i])).collect();
            let v = a.add(&terms);
            vars.push((x, v, Some(points[k].drift[r])));
        }
        stand_in.push(xs);
    }
    for i in 0..n {
        vars.push((syms.q[i], syms.qd[i], None));
    }
    let env = Env::new(syms, &stand_in);
    let (mut phi, mut rows, mut phi_t, mut bias) = (vec![], vec![], vec![], vec![]);
    for c in &model.constraints {
        let l = chain::lower(a, &env, &c.lhs);
        let r = chain::lower(a, &env, &c.rhs);
        let f = a.sub(l, r);
        let mut all = vars.clone();
        if let Some(t) = a.find_sym(&SymKind::Time) {
            let one = a.one();
            all.push((t, one, None));
        }
        // s(t) of the timed patterns: rate s', and s'' as its drift (what of its second
        // derivative does not multiply qdd: all of it).
        if let Some(s) = a.find_sym(&SymKind::Path(0)) {
            let ds = a.sym("ds", SymKind::Path(1));
            let dds = a.sym("dds", SymKind::Path(2));
            all.push((s, ds, Some(dds)));
        }
        let grad: Vec<Id> = all.iter().map(|v| differ.diff(a, f, v.0)).collect();
        let mut row = vec![a.zero(); n];
        let mut b_terms = Vec::new();
        for (u, (_, _, drift)) in all.iter().enumerate() {
            if a.is_zero(grad[u]) {
                continue;
            }
            if let Some(d) = drift {
                b_terms.push(a.mul2(grad[u], *d));
            }
            for v in u..all.len() {
                let h = differ.diff(a, grad[u], all[v].0);
                if a.is_zero(h) {
                    continue;
                }
                let k = a.int(if u == v { 1 } else { 2 });
                b_terms.push(a.mul(&[k, h, all[u].1, all[v].1]));
            }
        }
        for (k, _) in model.points.iter().enumerate() {
            for r in 0..3 {
                let g = grad[3 * k + r];
                for (i, slot) in row.iter_mut().enumerate() {
                    let t = a.mul2(g, points[k].jacobian[i][r]);
                    *slot = a.add2(*slot, t);
                }
            }
        }
        let base = 3 * model.points.len();
        for (i, slot) in row.iter_mut().enumerate() {
            *slot = a.add2(*slot, grad[base + i]);
        }
        // dPhi/dt at fixed q: the explicit time and the path parameter's rate.
        let mut ft = a.zero();
        for (u, (_, rate, _)) in all.iter().enumerate().skip(base + n) {
            let term = a.mul2(grad[u], *rate);
            ft = a.add2(ft, term);
        }
        let b = a.add(&b_terms);
        let mut memo = HashMap::new();
        phi.push(a.substitute(f, &subst, &mut memo));
        rows.push(row.iter().map(|&x| a.substitute(x, &subst, &mut memo)).collect());
        phi_t.push(a.substitute(ft, &subst, &mut memo));
        bias.push(a.substitute(b, &subst, &mut memo));
    }
    (phi, rows, phi_t, bias)
}
