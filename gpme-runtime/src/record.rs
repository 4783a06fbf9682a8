//! What a run records: one [`Sample`] per step, handed to a [`Recorder`].

use crate::gpme::{self, GpmeError};
use crate::state::{RightHandSide, State};
use crate::{Model, PointKinematics};

/// Everything known at one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample<const N: usize, const M: usize> {
    pub t: f64,
    pub q: [f64; N],
    pub qd: [f64; N],
    pub qdd: [f64; N],
    /// LuGre bristle states and their rates.
    pub z: [f64; N],
    pub zdot: [f64; N],
    /// Generalised friction forces (opposing the motion).
    pub friction: [f64; N],
    /// Normal force of every joint, `f_n` of eq. (8).
    pub normal_force: [f64; N],
    /// Drive and extra forces.
    pub applied: [f64; N],
    /// The Lagrange multipliers of the constraint rows (see [`crate::gpme`]).
    pub lambda: [f64; M],
    /// `A' lambda`: what actuators at the joints would supply to realise the constraints.
    pub constraint_force: [f64; N],
    /// The torque (force) each joint must receive to realise the motion: drives plus constraint
    /// forces, i.e. `M qdd + h + g - friction`.
    pub required: [f64; N],
    /// `required * qd` per joint (W).
    pub power: [f64; N],
    pub total_power: f64,
    /// Constraint residuals Phi and dPhi/dt = A qd + Phi_t.
    pub phi: [f64; M],
    pub phi_dot: [f64; M],
    pub friction_iterations: usize,
    pub kinetic_energy: f64,
    pub potential_energy: f64,
}

impl<const N: usize, const M: usize> Sample<N, M> {
    /// The sample at `s` from its right-hand side `e`. The multipliers, powers and residuals are
    /// computed here and not in the right-hand side because only recorded states need them, not
    /// the inner stages of RK4.
    ///
    /// Fails with [`GpmeError::SingularMultipliers`] when `A A'` is singular: a sample never
    /// carries NaN multipliers (NaN would pass every limit check and turn the constraint forces,
    /// the powers and the run's work into NaN). [`Simulation::run`](crate::Simulation::run)
    /// then stops with [`SimError::Singular`](crate::SimError::Singular) at this sample's time.
    /// `A A'` squares the conditioning of `A`, so this can fail where eq. (12) still solves (for
    /// rows of `A` within about 1e-6 of dependent).
    pub fn new<Mo: Model<N, M> + ?Sized>(
        model: &Mo,
        s: &State<N>,
        e: &RightHandSide<N, M>,
    ) -> Result<Sample<N, M>, GpmeError> {
        let mut f = [0.0; N];
        for j in 0..N {
            f[j] = e.applied[j] + e.friction[j] - e.terms.coriolis[j] - e.terms.gravity[j];
        }
        let lambda = gpme::multipliers(&e.terms, &f, &e.qdd)?;
        let mut constraint_force = [0.0; N];
        for k in 0..M {
            for j in 0..N {
                constraint_force[j] += e.terms.a[k][j] * lambda[k];
            }
        }
        let (mut required, mut power) = ([0.0; N], [0.0; N]);
        for j in 0..N {
            required[j] = e.applied[j] + constraint_force[j];
            power[j] = required[j] * s.qd[j];
        }
        let (mut phi, mut a, mut phi_t) = ([0.0; M], [[0.0; N]; M], [0.0; M]);
        let (kinetic_energy, potential_energy) = model.sample_terms(&s.q, &s.qd, s.t, &mut phi, &mut a, &mut phi_t);
        let mut phi_dot = phi_t;
        for k in 0..M {
            phi_dot[k] += gpme::dot(&a[k], &s.qd);
        }
        Ok(Sample {
            t: s.t,
            q: s.q,
            qd: s.qd,
            qdd: e.qdd,
            z: s.z,
            zdot: e.zdot,
            friction: e.friction,
            normal_force: e.normal_force,
            applied: e.applied,
            lambda,
            constraint_force,
            required,
            power,
            total_power: power.iter().sum(),
            phi,
            phi_dot,
            friction_iterations: e.friction_iterations,
            kinetic_energy,
            potential_energy,
        })
    }

    /// Position, velocity `C qd` and acceleration `C qdd + d` of declared point `k`.
    pub fn point<Mo: Model<N, M> + ?Sized>(&self, model: &Mo, k: usize) -> PointMotion {
        let mut p = PointKinematics::<N>::default();
        model.point(k, &self.q, &self.qd, &mut p);
        let mut m = PointMotion { position: p.position, velocity: [0.0; 3], acceleration: p.drift };
        for r in 0..3 {
            m.velocity[r] = gpme::dot(&p.jacobian[r], &self.qd);
            m.acceleration[r] += gpme::dot(&p.jacobian[r], &self.qdd);
        }
        m
    }
}

/// Position, velocity and acceleration of a point, base coordinates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointMotion {
    pub position: [f64; 3],
    pub velocity: [f64; 3],
    pub acceleration: [f64; 3],
}

/// Receives every sample of a run.
pub trait Recorder<const N: usize, const M: usize> {
    fn record(&mut self, model: &dyn Model<N, M>, sample: &Sample<N, M>);

    /// Called by [`crate::Simulation::run`] once, before its first sample, where
    /// [`Recorder::wants_samples`]: with the number of samples the run records if it reaches its
    /// end (fewer if it stops early), so that a recorder that keeps them allocates once.
    fn reserve(&mut self, model: &dyn Model<N, M>, samples: usize) {
        let _ = (model, samples);
    }

    /// Whether [`Recorder::record`] reads its samples. A recorder that does not is handed none,
    /// so the run skips what only samples need (multipliers, powers, residuals, energies: about
    /// 15 % of a frictionless step of the paper's model), and with it the check that `A A'` is
    /// invertible, which only the multipliers need.
    fn wants_samples(&self) -> bool {
        true
    }
}

/// Records nothing (the run's statistics are still in the `Simulation`).
impl<const N: usize, const M: usize> Recorder<N, M> for () {
    fn record(&mut self, _: &dyn Model<N, M>, _: &Sample<N, M>) {}

    fn wants_samples(&self) -> bool {
        false
    }
}

/// Keeps every sample and the motion of every declared point.
#[cfg(feature = "std")]
#[derive(Clone, Debug, Default)]
pub struct VecRecorder<const N: usize, const M: usize> {
    pub samples: Vec<Sample<N, M>>,
    /// `point_series[k][i]`: point `k` at sample `i`, one series a point (the layout its readers
    /// want, and no allocation a sample).
    pub point_series: Vec<Vec<PointMotion>>,
}

#[cfg(feature = "std")]
impl<const N: usize, const M: usize> VecRecorder<N, M> {
    /// A series for every point of `model` (a recorder serves one model: the series only grow).
    fn grow_series(&mut self, model: &dyn Model<N, M>) {
        let n_points = model.info().points.len();
        if self.point_series.len() < n_points {
            self.point_series.resize_with(n_points, Vec::new);
        }
    }
}

#[cfg(feature = "std")]
impl<const N: usize, const M: usize> Recorder<N, M> for VecRecorder<N, M> {
    fn record(&mut self, model: &dyn Model<N, M>, sample: &Sample<N, M>) {
        self.grow_series(model);
        for (k, series) in self.point_series.iter_mut().enumerate().take(model.info().points.len()) {
            series.push(sample.point(model, k));
        }
        self.samples.push(*sample);
    }

    /// The run's samples fill vectors sized once. Grown by doubling, with a vector of points
    /// for every sample, their copies (the C library's `realloc` copies blocks below its adaptive
    /// mmap threshold) and allocations were about 5 % of a sweep's instructions (BENCHMARKS.md).
    fn reserve(&mut self, model: &dyn Model<N, M>, samples: usize) {
        self.grow_series(model);
        self.samples.reserve_exact(samples);
        for series in &mut self.point_series {
            series.reserve_exact(samples);
        }
    }
}

/// Figures of a whole run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Summary {
    pub samples: usize,
    pub max_phi: f64,
    pub max_phi_dot: f64,
    pub max_friction_iterations: usize,
    /// `E(t_end) - E(0)`, with `E = E_k + E_p`.
    pub energy_change: f64,
    /// Work of drives, friction and constraint forces (trapezoidal rule over the samples).
    pub work: f64,
    /// `energy_change - work`: zero up to the integration error.
    pub energy_balance_error: f64,
}

#[cfg(feature = "std")]
impl<const N: usize, const M: usize> VecRecorder<N, M> {
    pub fn summary(&self) -> Summary {
        let s = &self.samples;
        let mut out = Summary { samples: s.len(), ..Summary::default() };
        if s.is_empty() {
            return out;
        }
        let power = |x: &Sample<N, M>| -> f64 {
            (0..N).map(|j| (x.applied[j] + x.friction[j] + x.constraint_force[j]) * x.qd[j]).sum()
        };
        for (i, x) in s.iter().enumerate() {
            out.max_phi = x.phi.iter().fold(out.max_phi, |m, v| m.max(v.abs()));
            out.max_phi_dot = x.phi_dot.iter().fold(out.max_phi_dot, |m, v| m.max(v.abs()));
            out.max_friction_iterations = out.max_friction_iterations.max(x.friction_iterations);
            if i > 0 {
                out.work += 0.5 * (power(&s[i - 1]) + power(x)) * (x.t - s[i - 1].t);
            }
        }
        let e = |x: &Sample<N, M>| x.kinetic_energy + x.potential_energy;
        out.energy_change = e(&s[s.len() - 1]) - e(&s[0]);
        out.energy_balance_error = out.energy_change - out.work;
        out
    }
}
