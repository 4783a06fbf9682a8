//! Classical RK4 with a fixed step over the state `(q, qd, z)`, and the run loop that records
//! every step. A fixed step because the paper's study uses one (`h = 1e-4 s`) and because the
//! recorded samples then line up in time across cases.

use super::stabilize::project;
use super::{finite, Problem, Settings, SimError, Stabilization};
use crate::drive::Forces;
use crate::record::{Recorder, Sample};
use crate::state::{RightHandSide, State};
use crate::Model;

/// Workspace of a run: the warm start of the friction loop and the run's statistics. It owns
/// neither the problem nor the state (both are passed in), so one workspace serves a controller
/// that steps a problem whose forces change between calls.
#[derive(Clone, Copy, Debug)]
pub struct Simulation<const N: usize, const M: usize> {
    pub settings: Settings,
    /// The last right-hand side's normal forces: the next one starts its friction loop there.
    pub(super) warm_normal_force: [f64; N],
    pub max_friction_iterations: usize,
    pub steps: usize,
}

impl<const N: usize, const M: usize> Simulation<N, M> {
    pub fn new(settings: Settings) -> Self {
        Simulation { settings, warm_normal_force: [0.0; N], max_friction_iterations: 0, steps: 0 }
    }

    /// One RK4 step from `s`; returns the new state and the evaluation at `s` (its first stage).
    pub fn step<Mo: Model<N, M>, E: Forces<N>>(
        &mut self,
        p: &Problem<Mo, E, N>,
        s: &State<N>,
    ) -> Result<(State<N>, RightHandSide<N, M>), SimError<N>> {
        let h = self.settings.h;
        let k1 = self.evaluate(p, s)?;
        let stage = |d: &RightHandSide<N, M>, dqd: &[f64; N], c: f64| {
            let mut x = *s;
            x.t = s.t + c;
            for j in 0..N {
                x.q[j] = s.q[j] + c * dqd[j];
                x.qd[j] = s.qd[j] + c * d.qdd[j];
                x.z[j] = s.z[j] + c * d.zdot[j];
            }
            x
        };
        let s2 = stage(&k1, &s.qd, h / 2.0);
        let k2 = self.evaluate(p, &s2)?;
        let s3 = stage(&k2, &s2.qd, h / 2.0);
        let k3 = self.evaluate(p, &s3)?;
        let s4 = stage(&k3, &s3.qd, h);
        let k4 = self.evaluate(p, &s4)?;
        let mut next = *s;
        next.t = s.t + h;
        for j in 0..N {
            next.q[j] = s.q[j] + h / 6.0 * (s.qd[j] + 2.0 * s2.qd[j] + 2.0 * s3.qd[j] + s4.qd[j]);
            next.qd[j] = s.qd[j] + h / 6.0 * (k1.qdd[j] + 2.0 * k2.qdd[j] + 2.0 * k3.qdd[j] + k4.qdd[j]);
            next.z[j] = s.z[j] + h / 6.0 * (k1.zdot[j] + 2.0 * k2.zdot[j] + 2.0 * k3.zdot[j] + k4.zdot[j]);
        }
        if !finite(&next.q) || !finite(&next.qd) || !finite(&next.z) {
            return Err(SimError::NonFinite { t: s.t, last: *s });
        }
        if self.settings.stabilization == Stabilization::Projection {
            project(p.model, &mut next, self.settings.projection_tolerance)
                .map_err(|residual| SimError::ConstraintsNotSatisfied { t: next.t, residual, last: *s })?;
        }
        self.steps += 1;
        Ok((next, k1))
    }

    /// Integrates from `initial` to `settings.t_end`, recording every step and the end state.
    /// On error the recorder holds the trajectory up to the last good state.
    pub fn run<Mo: Model<N, M>, E: Forces<N>, R: Recorder<N, M>>(
        &mut self,
        p: &Problem<Mo, E, N>,
        initial: State<N>,
        recorder: &mut R,
    ) -> Result<State<N>, SimError<N>> {
        let (h, t_end) = (self.settings.h, self.settings.t_end);
        if !(h > 0.0 && h.is_finite() && t_end >= 0.0 && t_end.is_finite()) {
            return Err(SimError::BadSettings);
        }
        let steps = libm::round(t_end / h) as usize;
        let mut s = initial;
        for k in 0..steps {
            let (next, eval) = self.step(p, &s)?;
            recorder.record(p.model, &Sample::new(p.model, &s, &eval));
            s = next;
            s.t = (k + 1) as f64 * h;
        }
        let eval = self.evaluate(p, &s)?;
        recorder.record(p.model, &Sample::new(p.model, &s, &eval));
        Ok(s)
    }
}
