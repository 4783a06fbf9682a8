//! Keeping the state on the constraints `Phi(q, t) = 0` (eq. 9): Baumgarte's feedback in the
//! acceleration rows, the position projection after a step, and consistent initial conditions.
//! The paper integrates without stabilisation; these exist to measure that choice and to start
//! on the constraint manifold.

use super::SimError;
use crate::gpme;
use crate::state::State;
use crate::Model;

/// Adds Baumgarte's terms to the constraint bias: the rows become
/// `A qdd + b + 2 alpha dPhi/dt + beta^2 Phi = 0`, so drift decays instead of growing.
pub(super) fn baumgarte_bias<const N: usize, const M: usize, Mo: Model<N, M>>(
    model: &Mo,
    s: &State<N>,
    alpha: f64,
    beta: f64,
    bias: &mut [f64; M],
) {
    let (mut phi, mut a, mut phi_t) = ([0.0; M], [[0.0; N]; M], [0.0; M]);
    model.constraints(&s.q, s.t, &mut phi);
    model.constraint_jacobian(&s.q, s.t, &mut a, &mut phi_t);
    for k in 0..M {
        let rate = gpme::dot(&a[k], &s.qd) + phi_t[k];
        bias[k] += 2.0 * alpha * rate + beta * beta * phi[k];
    }
}

/// Newton on the dependent coordinates to `Phi = 0`, then dependent velocities from
/// `A qd + phi_t = 0`; the independent coordinates and velocities are kept, since they are what
/// the user prescribes. Returns the final residual on failure.
pub fn project<const N: usize, const M: usize, Mo: Model<N, M>>(
    model: &Mo,
    s: &mut State<N>,
    tolerance: f64,
) -> Result<(), f64> {
    // The split eq. (12) uses (a constant for a generated model); a model without one has no
    // dependent coordinates to solve for.
    let split = model.split();
    let (mut phi, mut a, mut phi_t) = ([0.0; M], [[0.0; N]; M], [0.0; M]);
    let mut residual = f64::INFINITY;
    for _ in 0..50 {
        model.constraints(&s.q, s.t, &mut phi);
        residual = phi.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if !residual.is_finite() {
            return Err(residual);
        }
        model.constraint_jacobian(&s.q, s.t, &mut a, &mut phi_t);
        if residual <= tolerance {
            break;
        }
        let split = split.ok_or(residual)?;
        let lu = gpme::factor_kdc(&a, &split).map_err(|_| residual)?;
        let mut dx = phi;
        lu.solve(&mut dx);
        for (l, &j) in split.dependent().iter().enumerate() {
            s.q[j] -= dx[l];
        }
    }
    if residual > tolerance {
        return Err(residual);
    }
    let split = split.ok_or(residual)?;
    let lu = gpme::factor_kdc(&a, &split).map_err(|_| residual)?;
    let mut rhs = [0.0; M];
    for k in 0..M {
        rhs[k] = -phi_t[k] - split.independent().iter().map(|&i| a[k][i] * s.qd[i]).sum::<f64>();
    }
    lu.solve(&mut rhs);
    for (l, &j) in split.dependent().iter().enumerate() {
        s.qd[j] = rhs[l];
    }
    Ok(())
}

/// A consistent initial state from the independent coordinates and velocities: the dependent
/// coordinates are solved from `Phi = 0` starting at `q_guess`, their velocities from
/// `dPhi/dt = 0`. Bristle states start at zero.
pub fn consistent_initial_state<const N: usize, const M: usize, Mo: Model<N, M>>(
    model: &Mo,
    t: f64,
    q_guess: [f64; N],
    qd_guess: [f64; N],
) -> Result<State<N>, SimError<N>> {
    let guess = State { t, q: q_guess, qd: qd_guess, z: [0.0; N] };
    let mut s = guess;
    project(model, &mut s, 1e-13).map_err(|residual| SimError::ConstraintsNotSatisfied {
        t,
        stage_t: t,
        residual,
        last: guess,
    })?;
    Ok(s)
}
