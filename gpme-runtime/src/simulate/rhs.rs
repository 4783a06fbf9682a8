//! The right-hand side at one state: eq. (12) with drives, extra forces and LuGre friction.
//!
//! One generated `terms` call gives `M, h, g, A, b`; eq. (12) is factorised once (or the
//! multiplier form is used, see [`Form`]); the friction loop then re-solves only for new forces.
//! The warm start of that loop is the only thing kept between calls, which is why this is a
//! method of the workspace [`Simulation`] rather than a free function.

use super::stabilize::baumgarte_bias;
use super::{finite, friction, Form, Problem, SimError, Simulation, Stabilization};
use crate::drive::Forces;
use crate::gpme::{self, Gpme, Split};
use crate::state::{RightHandSide, State};
use crate::{Model, Terms};

impl<const N: usize, const M: usize> Simulation<N, M> {
    /// The right-hand side at `s`: `qdd` from eq. (12) with friction resolved by fixed-point
    /// iteration on the normal forces, `zdot` from eq. (6).
    pub fn evaluate<Mo: Model<N, M>, E: Forces<N>>(
        &mut self,
        p: &Problem<Mo, E, N>,
        s: &State<N>,
    ) -> Result<RightHandSide<N, M>, SimError<N>> {
        let model = p.model;
        let info = model.info();
        let split = Split { independent: info.independent, dependent: info.dependent };
        let mut terms = Terms::<N, M>::default();
        model.terms(&s.q, &s.qd, s.t, &mut terms);
        let mut bias = terms.b;
        if let Stabilization::Baumgarte { alpha, beta } = self.settings.stabilization {
            baumgarte_bias(model, s, alpha, beta, &mut bias);
        }
        let mut applied = [0.0; N];
        for j in 0..N {
            applied[j] = p.drives[j].force(s.t, s.q[j], s.qd[j]);
        }
        p.extra.add(s.t, &s.q, &s.qd, &mut applied);
        let (mut mu, mut zdot) = ([0.0; N], [0.0; N]);
        if let Some(fr) = &p.friction {
            for j in 0..N {
                (mu[j], zdot[j]) = fr[j].coefficient(s.qd[j], s.z[j]);
            }
        }
        let gpme_sys = match self.settings.form {
            Form::Projected => Some(Gpme::assemble(&terms, split).map_err(|reason| SimError::Singular {
                t: s.t,
                stage_t: s.t,
                reason,
                last: *s,
            })?),
            Form::Multipliers => None,
        };
        // The bias is the same for every solve of this stage: its part is computed once.
        let projected = gpme_sys.as_ref().map(|g| (g, g.bias(&bias)));
        let solve = |friction: &[f64; N]| -> Result<[f64; N], SimError<N>> {
            let mut f = [0.0; N];
            for j in 0..N {
                f[j] = applied[j] + friction[j] - terms.coriolis[j] - terms.gravity[j];
            }
            match &projected {
                Some((g, prepared)) => Ok(g.solve_with(&f, prepared)),
                None => gpme::multiplier_form(&terms, &f, &bias)
                    .map(|(qdd, _)| qdd)
                    .map_err(|reason| SimError::Singular { t: s.t, stage_t: s.t, reason, last: *s }),
            }
        };
        let (qdd, friction, normal, iterations) = match &p.friction {
            None => (solve(&[0.0; N])?, [0.0; N], self.warm_normal_force, 0),
            Some(fr) => {
                let r = friction::resolve(model, s, fr, &mu, self.warm_normal_force, &self.settings, solve)?;
                (r.qdd, r.friction, r.normal_force, r.iterations)
            }
        };
        if !finite(&qdd) || !finite(&zdot) {
            return Err(SimError::NonFinite { t: s.t, stage_t: s.t, last: *s });
        }
        self.warm_normal_force = normal;
        self.max_friction_iterations = self.max_friction_iterations.max(iterations);
        self.stages += 1;
        self.friction_iterations += iterations;
        Ok(RightHandSide {
            terms,
            qdd,
            zdot,
            friction,
            normal_force: normal,
            applied,
            bias,
            friction_iterations: iterations,
        })
    }
}
