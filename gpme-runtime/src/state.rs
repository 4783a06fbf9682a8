//! The state that is integrated and the right-hand side at a state: what the integrator
//! ([`crate::simulate`]) produces and the recorder ([`crate::record`]) consumes. They live apart
//! from both so that the dependency runs one way: `simulate` uses `record`, `record` uses only
//! these types.

use crate::Terms;

/// What is integrated: time, coordinates, velocities and the LuGre bristle states `z` (eq. 6).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State<const N: usize> {
    pub t: f64,
    pub q: [f64; N],
    pub qd: [f64; N],
    pub z: [f64; N],
}

/// The right-hand side at one state: the derivatives `qdd` and `zdot`, and the forces that
/// produced them. The recorder needs the forces to compute multipliers, power and work without
/// evaluating the model again.
#[derive(Clone, Copy, Debug)]
pub struct RightHandSide<const N: usize, const M: usize> {
    pub terms: Terms<N, M>,
    pub qdd: [f64; N],
    pub zdot: [f64; N],
    /// Generalised friction forces (opposing the motion).
    pub friction: [f64; N],
    pub normal_force: [f64; N],
    /// Drive and extra forces.
    pub applied: [f64; N],
    /// Constraint bias actually used (with Baumgarte terms if any).
    pub bias: [f64; M],
    pub friction_iterations: usize,
}

impl<const N: usize, const M: usize> RightHandSide<N, M> {
    /// What an RK4 stage reads of it.
    pub fn stage(&self) -> Stage<N> {
        Stage { qdd: self.qdd, zdot: self.zdot, normal_force: self.normal_force }
    }
}

/// The part of a right-hand side that integration reads: the derivatives, and the normal forces
/// that start the next stage's friction loop. [`Simulation::stage`](crate::Simulation::stage)
/// computes only this, for the stages no recorder sees (three of RK4's four, and all four when
/// nothing is recorded), so it does not copy `M, h, g, A, b` out of every stage.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stage<const N: usize> {
    pub qdd: [f64; N],
    pub zdot: [f64; N],
    pub normal_force: [f64; N],
}
