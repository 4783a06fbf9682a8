//! Classical RK4 with a fixed step over the state `(q, qd, z)`, and the run loop that records
//! every step. A fixed step because the paper's study uses one (`h = 1e-4 s`) and because the
//! recorded samples then line up in time across cases.

use super::stabilize::project;
use super::{finite, Problem, Settings, SimError, Stabilization};
use crate::drive::Forces;
use crate::record::{Recorder, Sample};
use crate::state::{RightHandSide, Stage, State};
use crate::{Model, NormalForceMap, Projected, Terms};

/// Workspace of a run: the warm start of the friction loop and the run's statistics. It owns
/// neither the problem nor the state (both are passed in), so one workspace serves a controller
/// that steps a problem whose forces change between calls.
#[derive(Clone, Copy, Debug)]
pub struct Simulation<const N: usize, const M: usize> {
    pub settings: Settings,
    /// The last right-hand side's normal forces: the next one starts its friction loop there.
    pub(super) warm_normal_force: [f64; N],
    /// The normal forces of the last full step's four stages and its length: a stage half a
    /// step from the one before starts its friction loop from that one's normal forces plus the
    /// change the last step saw over the same half step (see [`Simulation::advance`]).
    last_step_normal_force: Option<([[f64; N]; 4], f64)>,
    pub max_friction_iterations: usize,
    /// Right-hand sides evaluated, and the friction loop's iterations over all of them.
    pub stages: usize,
    pub friction_iterations: usize,
    /// Stages whose friction loop Newton's method gave up and the fixed-point loop finished
    /// ([`super::FrictionSolver::Newton`]).
    pub friction_fallbacks: usize,
    pub steps: usize,
    /// Scratch for a stage's terms, projection of eq. (12) and normal-force map, kept so that a
    /// stage does not clear them: every entry a solve reads is written first.
    pub(super) terms: Terms<N, M>,
    pub(super) projected: Projected<N, M>,
    pub(super) map: NormalForceMap<N>,
}

impl<const N: usize, const M: usize> Simulation<N, M> {
    pub fn new(settings: Settings) -> Self {
        Simulation {
            settings,
            warm_normal_force: [0.0; N],
            last_step_normal_force: None,
            max_friction_iterations: 0,
            stages: 0,
            friction_iterations: 0,
            friction_fallbacks: 0,
            steps: 0,
            terms: Terms::default(),
            projected: Projected::default(),
            map: NormalForceMap::default(),
        }
    }

    /// One RK4 step of `settings.h` from `s`; returns the new state and the evaluation at `s`
    /// (its first stage). On error `t` and `last` are `s` (see [`SimError`]).
    pub fn step<Mo: Model<N, M>, E: Forces<N>>(
        &mut self,
        p: &Problem<Mo, E, N>,
        s: &State<N>,
    ) -> Result<(State<N>, RightHandSide<N, M>), SimError<N>> {
        check_time_law(p.model)?;
        let k1 = self.evaluate(p, &after_jump(p.model, s, self.settings.h))?;
        let next = self.advance(p, s, &k1.stage(), self.settings.h)?;
        self.steps += 1;
        Ok((next, k1))
    }

    /// The rest of an RK4 step of length `h` from `s`, whose first stage `k1` is known. Errors
    /// in a later stage report the stage's time as `stage_t` and `s` as the last state.
    fn advance<Mo: Model<N, M>, E: Forces<N>>(
        &mut self,
        p: &Problem<Mo, E, N>,
        s: &State<N>,
        k1: &Stage<N>,
        h: f64,
    ) -> Result<State<N>, SimError<N>> {
        let stage_state = |d: &Stage<N>, dqd: &[f64; N], c: f64| {
            let mut x = *s;
            x.t = s.t + c;
            for j in 0..N {
                x.q[j] = s.q[j] + c * dqd[j];
                x.qd[j] = s.qd[j] + c * d.qdd[j];
                x.z[j] = s.z[j] + c * d.zdot[j];
            }
            x
        };
        // A jump of the time law's s'' or s''' inside the step: integrate up to it and on from it, so
        // that no stage samples s'' across the jump (RK4 would lose its order there).
        if let Some(b) = jump_within(p.model, s.t, h) {
            let mid = self.advance(p, s, k1, b - s.t)?;
            let rest = s.t + h - b;
            let k1m = self.stage(p, &after_jump(p.model, &mid, rest)).map_err(|e| e.in_step_from(s))?;
            let mut next = self.advance(p, &mid, &k1m, rest).map_err(|e| e.in_step_from(s))?;
            next.t = s.t + h;
            return Ok(next);
        }
        let in_step = |e: SimError<N>| e.in_step_from(s);
        // Stages 2 and 4 lie half a step past the stage before them; their normal forces differ
        // from its by about what they did in the last step (when it had this length), which
        // takes the friction loop about one iteration less than starting at the stage before.
        let last = self.last_step_normal_force.filter(|(_, last_h)| *last_h == h).map(|(f, _)| f);
        let ahead = |now: &[f64; N], from: usize, to: usize| -> [f64; N] {
            let mut w = *now;
            if let Some(f) = &last {
                for j in 0..N {
                    w[j] += f[to][j] - f[from][j];
                }
            }
            w
        };
        let s2 = stage_state(k1, &s.qd, h / 2.0);
        self.warm_normal_force = ahead(&k1.normal_force, 0, 1);
        let k2 = self.stage(p, &s2).map_err(in_step)?;
        let s3 = stage_state(&k2, &s2.qd, h / 2.0);
        let k3 = self.stage(p, &s3).map_err(in_step)?;
        let mut s4 = stage_state(&k3, &s3.qd, h);
        // Ending at a jump, the last stage takes s'' from before it.
        if jump_at(p.model, s4.t, h) {
            s4.t -= 2.0 * jump_tolerance(s4.t, h);
        }
        self.warm_normal_force = ahead(&k3.normal_force, 2, 3);
        let k4 = self.stage(p, &s4).map_err(in_step)?;
        self.last_step_normal_force = Some(([k1.normal_force, k2.normal_force, k3.normal_force, k4.normal_force], h));
        s4.t = s.t + h;
        let mut next = *s;
        next.t = s.t + h;
        for j in 0..N {
            next.q[j] = s.q[j] + h / 6.0 * (s.qd[j] + 2.0 * s2.qd[j] + 2.0 * s3.qd[j] + s4.qd[j]);
            next.qd[j] = s.qd[j] + h / 6.0 * (k1.qdd[j] + 2.0 * k2.qdd[j] + 2.0 * k3.qdd[j] + k4.qdd[j]);
            next.z[j] = s.z[j] + h / 6.0 * (k1.zdot[j] + 2.0 * k2.zdot[j] + 2.0 * k3.zdot[j] + k4.zdot[j]);
        }
        if !finite(&next.q) || !finite(&next.qd) || !finite(&next.z) {
            return Err(SimError::NonFinite { t: s.t, stage_t: next.t, last: *s });
        }
        if self.settings.stabilization == Stabilization::Projection {
            project(p.model, &mut next, self.settings.projection_tolerance).map_err(|residual| {
                SimError::ConstraintsNotSatisfied { t: s.t, stage_t: next.t, residual, last: *s }
            })?;
        }
        Ok(next)
    }

    /// Integrates from `initial` to `settings.t_end`, recording every step and the end state.
    /// Steps are `settings.h` long and step `k` ends at `initial.t + k h`; when `t_end` is not a
    /// whole number of steps after `initial.t` the last step is shortened to end exactly at
    /// `t_end` (a remainder of at most `1e-9 h` counts as none, so round-off in `t_end / h` never
    /// adds a sliver of a step). A step across which the model's time law jumps (see
    /// [`crate::TimeLaw::jumps`]) is integrated in parts that end at the jumps; its samples stay
    /// on the grid. On error the recorder holds the trajectory up to the error's `last` state
    /// (see [`SimError`]).
    pub fn run<Mo: Model<N, M>, E: Forces<N>, R: Recorder<N, M>>(
        &mut self,
        p: &Problem<Mo, E, N>,
        initial: State<N>,
        recorder: &mut R,
    ) -> Result<State<N>, SimError<N>> {
        let (h, t_end, t0) = (self.settings.h, self.settings.t_end, initial.t);
        if !(h > 0.0 && h.is_finite() && t0.is_finite() && t_end >= t0 && t_end.is_finite()) {
            return Err(SimError::BadSettings);
        }
        check_time_law(p.model)?;
        // A run does not continue an earlier one: no stage starts from another run's forces.
        self.last_step_normal_force = None;
        let (full, last_step) = step_plan(t_end - t0, h);
        let mut s = initial;
        let n = full + usize::from(last_step.is_some());
        if recorder.wants_samples() {
            // A sample at each step's start and one at the end.
            recorder.reserve(p.model, n.saturating_add(1));
        }
        for k in 0..n {
            // The sample at `s` is recorded as soon as its right-hand side is known, so that a
            // failure later in the step leaves the recorder ending at `s`, the error's `last`.
            let at = after_jump(p.model, &s, h);
            let k1 = if recorder.wants_samples() {
                let eval = self.evaluate(p, &at)?;
                recorder.record(p.model, &sample(p.model, &s, &eval)?);
                eval.stage()
            } else {
                self.stage(p, &at)?
            };
            let length = if k < full { h } else { last_step.unwrap_or(h) };
            s = self.advance(p, &s, &k1, length)?;
            self.steps += 1;
            // Times are set, not summed, so that they carry no accumulated round-off.
            s.t = if k + 1 == n { t_end } else { t0 + (k + 1) as f64 * h };
        }
        if recorder.wants_samples() {
            let eval = self.evaluate(p, &s)?;
            recorder.record(p.model, &sample(p.model, &s, &eval)?);
        } else {
            // The end state is checked as every other: a run that ends where eq. (12) fails fails.
            self.stage(p, &s)?;
        }
        Ok(s)
    }
}

/// How `duration` splits into steps of `h`: the number of full steps and the length of a
/// shortened last one, if any. A remainder within `1e-9 h` of zero or of `h` is round-off (or
/// within the round-off of `duration / h` itself, for runs of millions of steps).
fn step_plan(duration: f64, h: f64) -> (usize, Option<f64>) {
    let ratio = duration / h;
    let nearest = libm::round(ratio);
    if (ratio - nearest).abs() <= 1e-9f64.max(8.0 * f64::EPSILON * ratio) {
        return (nearest as usize, None);
    }
    let full = libm::floor(ratio);
    (full as usize, Some(duration - full * h))
}

/// The sample at `s`, or the run-stopping error when its multipliers cannot be determined.
fn sample<const N: usize, const M: usize, Mo: Model<N, M>>(
    model: &Mo,
    s: &State<N>,
    eval: &RightHandSide<N, M>,
) -> Result<Sample<N, M>, SimError<N>> {
    Sample::new(model, s, eval).map_err(|reason| SimError::Singular { t: s.t, stage_t: s.t, reason, last: *s })
}

/// How close to a jump of the time law a time counts as at it, and half of how far a stage
/// there is moved to the side it belongs to: a billionth of the step, far below anything else
/// that depends on time, and never below the round-off of `t`.
fn jump_tolerance(t: f64, h: f64) -> f64 {
    (1e-9 * h).max(16.0 * f64::EPSILON * t.abs().max(1.0))
}

/// A law whose numbers fail [`crate::TimeLaw::validate`] is not run: `s` would jump.
fn check_time_law<const N: usize, const M: usize, Mo: Model<N, M>>(model: &Mo) -> Result<(), SimError<N>> {
    match model.time_law() {
        Some(law) => law.validate().map_err(SimError::BadTimeLaw),
        None => Ok(()),
    }
}

/// Whether `t` is at a jump of the model's time law.
fn jump_at<const N: usize, const M: usize, Mo: Model<N, M>>(model: &Mo, t: f64, h: f64) -> bool {
    let Some(law) = model.time_law() else { return false };
    let tol = jump_tolerance(t, h);
    law.jumps().into_iter().flatten().any(|b| (t - b).abs() <= tol)
}

/// The first jump of the model's time law inside the step `(t, t + h)`, farther than the
/// tolerance from both ends (a jump within it is the end's, see [`jump_at`]).
fn jump_within<const N: usize, const M: usize, Mo: Model<N, M>>(model: &Mo, t: f64, h: f64) -> Option<f64> {
    let law = model.time_law()?;
    let (lo, hi) = (t + jump_tolerance(t, h), t + h - jump_tolerance(t + h, h));
    law.jumps().into_iter().flatten().filter(|b| *b > lo && *b < hi).reduce(f64::min)
}

/// `s` itself, or, at a jump of the time law, `s` moved past it: the first stage of a step of
/// length `h` that starts at a jump takes `s''` from after it.
fn after_jump<const N: usize, const M: usize, Mo: Model<N, M>>(model: &Mo, s: &State<N>, h: f64) -> State<N> {
    let mut x = *s;
    if jump_at(model, s.t, h) {
        x.t += 2.0 * jump_tolerance(s.t, h);
    }
    x
}
