//! Time laws: how fast a timed pattern is travelled. A law maps time to the path parameter
//! `s(t)` from 0 (at t = 0) to 1 (at t = T), at rest at both ends, and holds there outside
//! `[0, T]`; it gives `s`, `s'`, `s''` and `s'''` (for jerk) at any `t`, without allocating.
//! The duration and the fractions are plain numbers chosen at run time.

use core::f64::consts::PI;

/// A rest-to-rest time law of duration `duration` (s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TimeLaw {
    /// Trapezoidal velocity: constant acceleration for `accel_fraction * T`, cruise, and the
    /// mirror deceleration. Its jerk is zero between the switches and unbounded at them.
    Trapezoidal { duration: f64, accel_fraction: f64 },
    /// The quintic `10 tau^3 - 15 tau^4 + 6 tau^5`: zero velocity and acceleration at both ends.
    Quintic { duration: f64 },
    /// The cycloid `tau - sin(2 pi tau) / (2 pi)`: zero velocity and acceleration at both ends.
    Cycloidal { duration: f64 },
    /// Jerk-limited S-curve: each acceleration phase (`accel_fraction * T`) ramps its
    /// acceleration up and down with constant jerk over `jerk_fraction` of the phase at each
    /// end; in between the acceleration is constant.
    SCurve { duration: f64, accel_fraction: f64, jerk_fraction: f64 },
}

/// `s` and its first three time derivatives at one time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PathParameter {
    pub s: f64,
    pub ds: f64,
    pub dds: f64,
    pub ddds: f64,
}

/// A name that is not one of a law's numbers (see [`TimeLaw::param_names`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NotALawParam;

/// Why a time law's numbers cannot be used.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TimeLawError {
    /// The duration must be finite and > 0.
    Duration,
    /// `accel_fraction` must be in (0, 0.5].
    AccelFraction,
    /// `jerk_fraction` must be in (0, 0.5].
    JerkFraction,
}

impl core::fmt::Display for TimeLawError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            TimeLawError::Duration => "the duration T must be a finite number of seconds > 0",
            TimeLawError::AccelFraction => "the fraction of accelerating time must be in (0, 0.5]",
            TimeLawError::JerkFraction => "the fraction of jerk-limited time must be in (0, 0.5]",
        })
    }
}

#[cfg(feature = "std")]
impl std::error::Error for TimeLawError {}

fn fraction(x: f64, err: TimeLawError) -> Result<(), TimeLawError> {
    if x > 0.0 && x <= 0.5 {
        Ok(())
    } else {
        Err(err)
    }
}

impl TimeLaw {
    pub fn duration(&self) -> f64 {
        match *self {
            TimeLaw::Trapezoidal { duration, .. }
            | TimeLaw::Quintic { duration }
            | TimeLaw::Cycloidal { duration }
            | TimeLaw::SCurve { duration, .. } => duration,
        }
    }

    /// The law's kind as written in model declarations, data files and on the command line.
    pub fn kind(&self) -> &'static str {
        match self {
            TimeLaw::Trapezoidal { .. } => "trapezoidal",
            TimeLaw::Quintic { .. } => "quintic",
            TimeLaw::Cycloidal { .. } => "cycloidal",
            TimeLaw::SCurve { .. } => "s_curve",
        }
    }

    /// A law of kind `kind` (see [`TimeLaw::kind`]) with duration `duration` and, where the
    /// kind has them, fractions of 1/4 (accelerating) and 1/4 (jerk-limited); `None` for an
    /// unknown kind.
    pub fn of_kind(kind: &str, duration: f64) -> Option<TimeLaw> {
        Some(match kind {
            "trapezoidal" => TimeLaw::Trapezoidal { duration, accel_fraction: 0.25 },
            "quintic" => TimeLaw::Quintic { duration },
            "cycloidal" => TimeLaw::Cycloidal { duration },
            "s_curve" => TimeLaw::SCurve { duration, accel_fraction: 0.25, jerk_fraction: 0.25 },
            _ => return None,
        })
    }

    /// The names of every kind, for listings and suggestions.
    pub const KINDS: [&'static str; 4] = ["trapezoidal", "quintic", "cycloidal", "s_curve"];

    /// The law's numbers by name, as model parameters: `T` (s), and where the kind has them
    /// `accel_fraction` and `jerk_fraction`. `None` for a name the kind does not have.
    pub fn param(&self, name: &str) -> Option<f64> {
        match (*self, name) {
            (_, "T") => Some(self.duration()),
            (TimeLaw::Trapezoidal { accel_fraction, .. }, "accel_fraction")
            | (TimeLaw::SCurve { accel_fraction, .. }, "accel_fraction") => Some(accel_fraction),
            (TimeLaw::SCurve { jerk_fraction, .. }, "jerk_fraction") => Some(jerk_fraction),
            _ => None,
        }
    }

    /// The names [`TimeLaw::param`] knows for this kind.
    pub fn param_names(&self) -> &'static [&'static str] {
        match self {
            TimeLaw::Trapezoidal { .. } => &["T", "accel_fraction"],
            TimeLaw::Quintic { .. } | TimeLaw::Cycloidal { .. } => &["T"],
            TimeLaw::SCurve { .. } => &["T", "accel_fraction", "jerk_fraction"],
        }
    }

    /// Sets one of [`TimeLaw::param_names`]; the value is checked by [`TimeLaw::validate`].
    pub fn set_param(&mut self, name: &str, value: f64) -> Result<(), NotALawParam> {
        match (self, name) {
            (
                TimeLaw::Trapezoidal { duration, .. }
                | TimeLaw::Quintic { duration }
                | TimeLaw::Cycloidal { duration }
                | TimeLaw::SCurve { duration, .. },
                "T",
            ) => *duration = value,
            (
                TimeLaw::Trapezoidal { accel_fraction, .. } | TimeLaw::SCurve { accel_fraction, .. },
                "accel_fraction",
            ) => *accel_fraction = value,
            (TimeLaw::SCurve { jerk_fraction, .. }, "jerk_fraction") => *jerk_fraction = value,
            _ => return Err(NotALawParam),
        }
        Ok(())
    }

    /// The times at which `s''` or `s'''` jumps: every law's start and end, the trapezoidal
    /// law's switches, the S-curve's jerk phases. A fixed-step integrator loses its order across
    /// such a jump, so [`crate::Simulation`] splits its steps there.
    pub fn jumps(&self) -> [Option<f64>; 8] {
        let t = self.duration();
        let mut out = [None; 8];
        out[0] = Some(0.0);
        out[1] = Some(t);
        match *self {
            TimeLaw::Trapezoidal { accel_fraction, .. } => {
                let ta = accel_fraction * t;
                out[2] = Some(ta);
                out[3] = Some(t - ta);
            }
            TimeLaw::SCurve { accel_fraction, jerk_fraction, .. } => {
                let (ta, tj) = (accel_fraction * t, jerk_fraction * accel_fraction * t);
                for (slot, b) in out[2..].iter_mut().zip([tj, ta - tj, ta, t - ta, t - ta + tj, t - tj]) {
                    *slot = Some(b);
                }
            }
            TimeLaw::Quintic { .. } | TimeLaw::Cycloidal { .. } => {}
        }
        out
    }

    /// Checks the law's numbers; [`TimeLaw::at`] assumes a law that passed.
    pub fn validate(&self) -> Result<(), TimeLawError> {
        let t = self.duration();
        if !(t.is_finite() && t > 0.0) {
            return Err(TimeLawError::Duration);
        }
        match *self {
            TimeLaw::Trapezoidal { accel_fraction, .. } => fraction(accel_fraction, TimeLawError::AccelFraction),
            TimeLaw::SCurve { accel_fraction, jerk_fraction, .. } => {
                fraction(accel_fraction, TimeLawError::AccelFraction)?;
                fraction(jerk_fraction, TimeLawError::JerkFraction)
            }
            TimeLaw::Quintic { .. } | TimeLaw::Cycloidal { .. } => Ok(()),
        }
    }

    /// `s, s', s'', s'''` at `t`; 0 before the start and 1 after the end, at rest.
    pub fn at(&self, t: f64) -> PathParameter {
        let big_t = self.duration();
        if t <= 0.0 {
            return PathParameter::default();
        }
        if t >= big_t {
            return PathParameter { s: 1.0, ..PathParameter::default() };
        }
        match *self {
            TimeLaw::Quintic { .. } => {
                let u = t / big_t;
                let (u2, u3) = (u * u, u * u * u);
                PathParameter {
                    s: u3 * (10.0 - 15.0 * u + 6.0 * u2),
                    ds: 30.0 * u2 * (1.0 - u) * (1.0 - u) / big_t,
                    dds: 60.0 * u * (1.0 - 3.0 * u + 2.0 * u2) / (big_t * big_t),
                    ddds: 60.0 * (1.0 - 6.0 * u + 6.0 * u2) / (big_t * big_t * big_t),
                }
            }
            TimeLaw::Cycloidal { .. } => {
                let u = t / big_t;
                let (sin, cos) = crate::math::sin_cos(2.0 * PI * u);
                PathParameter {
                    s: u - sin / (2.0 * PI),
                    ds: (1.0 - cos) / big_t,
                    dds: 2.0 * PI * sin / (big_t * big_t),
                    ddds: 4.0 * PI * PI * cos / (big_t * big_t * big_t),
                }
            }
            TimeLaw::Trapezoidal { accel_fraction, .. } => {
                // As an S-curve whose jerk phases have shrunk to nothing.
                mirrored(t, big_t, |u| trapezoid_accel(u, accel_fraction * big_t, big_t))
            }
            TimeLaw::SCurve { accel_fraction, jerk_fraction, .. } => {
                let ta = accel_fraction * big_t;
                mirrored(t, big_t, |u| s_curve_accel(u, ta, jerk_fraction * ta, big_t))
            }
        }
    }
}

/// A symmetric law from its first half: `accel(u)` for `u <= T/2` (acceleration and cruise);
/// the second half mirrors it, `s(t) = 1 - s(T - t)`.
fn mirrored(t: f64, big_t: f64, accel: impl Fn(f64) -> PathParameter) -> PathParameter {
    if t <= big_t / 2.0 {
        return accel(t);
    }
    let p = accel(big_t - t);
    PathParameter { s: 1.0 - p.s, ds: p.ds, dds: -p.dds, ddds: p.ddds }
}

/// Constant acceleration over `[0, ta]`, then cruise at `v = 1 / (T - ta)`.
fn trapezoid_accel(u: f64, ta: f64, big_t: f64) -> PathParameter {
    let v = 1.0 / (big_t - ta);
    let a = v / ta;
    if u <= ta {
        PathParameter { s: a * u * u / 2.0, ds: a * u, dds: a, ddds: 0.0 }
    } else {
        PathParameter { s: v * ta / 2.0 + v * (u - ta), ds: v, dds: 0.0, ddds: 0.0 }
    }
}

/// The acceleration phase `[0, ta]` of an S-curve with jerk phases of `tj`, then cruise. The
/// cruise velocity `v = 1 / (T - ta)` makes the whole law travel 1: the phase's acceleration
/// profile is symmetric, so it covers `v ta / 2`, and so does the deceleration.
fn s_curve_accel(u: f64, ta: f64, tj: f64, big_t: f64) -> PathParameter {
    let v = 1.0 / (big_t - ta);
    let a = v / (ta - tj);
    let j = a / tj;
    if u <= tj {
        PathParameter { s: j * u * u * u / 6.0, ds: j * u * u / 2.0, dds: j * u, ddds: j }
    } else if u <= ta - tj {
        let w = u - tj;
        let (s1, v1) = (j * tj * tj * tj / 6.0, j * tj * tj / 2.0);
        PathParameter { s: s1 + v1 * w + a * w * w / 2.0, ds: v1 + a * w, dds: a, ddds: 0.0 }
    } else if u <= ta {
        // The last jerk phase mirrors the first: v(u) = v - v_first(ta - u).
        let w = ta - u;
        PathParameter { s: v * ta / 2.0 - v * w + j * w * w * w / 6.0, ds: v - j * w * w / 2.0, dds: j * w, ddds: -j }
    } else {
        PathParameter { s: v * ta / 2.0 + v * (u - ta), ds: v, dds: 0.0, ddds: 0.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LAWS: [TimeLaw; 5] = [
        TimeLaw::Trapezoidal { duration: 0.8, accel_fraction: 0.25 },
        TimeLaw::Quintic { duration: 0.8 },
        TimeLaw::Cycloidal { duration: 0.8 },
        TimeLaw::SCurve { duration: 0.8, accel_fraction: 0.3, jerk_fraction: 0.25 },
        TimeLaw::SCurve { duration: 2.0, accel_fraction: 0.5, jerk_fraction: 0.5 },
    ];

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * (1.0 + b.abs())
    }

    #[test]
    fn every_law_goes_from_rest_at_zero_to_rest_at_one_and_holds() {
        for law in LAWS {
            law.validate().unwrap();
            let t = law.duration();
            for (time, s) in [(-1.0, 0.0), (0.0, 0.0), (t, 1.0), (t + 5.0, 1.0)] {
                let p = law.at(time);
                assert_eq!((p.s, p.ds, p.dds, p.ddds), (s, 0.0, 0.0, 0.0), "{law:?} at {time}");
            }
            // Continuous at the ends: just inside, s is near 0 or 1 and s' near 0.
            let (a, b) = (law.at(1e-9), law.at(t - 1e-9));
            assert!(a.s < 1e-6 && b.s > 1.0 - 1e-6 && a.ds < 1e-3 && b.ds < 1e-3, "{law:?}: {a:?} {b:?}");
            // Symmetric: s(T - t) = 1 - s(t), and s' >= 0 throughout.
            for k in 1..100 {
                let x = t * k as f64 / 100.0;
                assert!(close(law.at(t - x).s, 1.0 - law.at(x).s, 1e-12), "{law:?} at {x}");
                assert!(law.at(x).ds >= 0.0, "{law:?} at {x}");
            }
        }
    }

    #[test]
    fn derivatives_agree_with_finite_differences() {
        let h = 1e-6;
        for law in LAWS {
            let t = law.duration();
            for k in 1..200 {
                let x = t * (k as f64 + 0.37) / 200.0;
                // No sample is within h of a switch of the piecewise laws.
                let (m, p, c) = (law.at(x - h), law.at(x + h), law.at(x));
                let scale = 1.0 / t;
                assert!(close((p.s - m.s) / (2.0 * h), c.ds, 1e-6), "{law:?} s' at {x}");
                assert!(close((p.ds - m.ds) / (2.0 * h), c.dds, 1e-6 * scale.max(1.0)), "{law:?} s'' at {x}");
                if !matches!(law, TimeLaw::Trapezoidal { .. }) {
                    let d = (p.dds - m.dds) / (2.0 * h);
                    assert!(close(d, c.ddds, 1e-5 * scale.powi(2).max(1.0)), "{law:?} s''' at {x}: {d} vs {}", c.ddds);
                }
            }
        }
    }

    #[test]
    fn closed_forms_at_hand_values() {
        let t = 0.8;
        // Quintic: s(T/2) = 1/2, peak velocity 15 / (8 T), zero acceleration at the middle.
        let q = TimeLaw::Quintic { duration: t }.at(t / 2.0);
        assert!(close(q.s, 0.5, 1e-15) && close(q.ds, 15.0 / (8.0 * t), 1e-15) && q.dds.abs() < 1e-12);
        // Cycloid: peak velocity 2 / T, jerk -4 pi^2 / T^3 at the middle.
        let c = TimeLaw::Cycloidal { duration: t }.at(t / 2.0);
        assert!(close(c.ds, 2.0 / t, 1e-15) && close(c.ddds, -4.0 * PI * PI / (t * t * t), 1e-12));
        // Trapezoid with a quarter of the time accelerating: cruise at 1 / (T - ta).
        let law = TimeLaw::Trapezoidal { duration: t, accel_fraction: 0.25 };
        let (ta, v) = (0.2, 1.0 / 0.6);
        assert!(close(law.at(0.4).ds, v, 1e-15) && close(law.at(0.1).dds, v / ta, 1e-15));
        assert!(close(law.at(ta).s, v * ta / 2.0, 1e-15));
        // S-curve: the jerk is a / tj in the first jerk phase, the cruise as for the trapezoid.
        let law = TimeLaw::SCurve { duration: t, accel_fraction: 0.25, jerk_fraction: 0.25 };
        let (tj, a) = (0.05, v / (0.2 - 0.05));
        assert!(close(law.at(0.4).ds, v, 1e-15) && close(law.at(0.1).dds, a, 1e-15));
        assert!(close(law.at(0.01).ddds, a / tj, 1e-15) && close(law.at(0.19).ddds, -a / tj, 1e-15));
    }

    #[test]
    fn bad_numbers_are_refused() {
        let bad = [
            (TimeLaw::Quintic { duration: 0.0 }, TimeLawError::Duration),
            (TimeLaw::Cycloidal { duration: f64::NAN }, TimeLawError::Duration),
            (TimeLaw::Trapezoidal { duration: 1.0, accel_fraction: 0.6 }, TimeLawError::AccelFraction),
            (TimeLaw::Trapezoidal { duration: 1.0, accel_fraction: 0.0 }, TimeLawError::AccelFraction),
            (TimeLaw::SCurve { duration: 1.0, accel_fraction: 0.3, jerk_fraction: 0.0 }, TimeLawError::JerkFraction),
        ];
        for (law, err) in bad {
            assert_eq!(law.validate(), Err(err), "{law:?}");
        }
    }

    #[test]
    fn every_kind_round_trips_through_its_name_and_its_numbers() {
        for kind in TimeLaw::KINDS {
            let law = TimeLaw::of_kind(kind, 0.8).unwrap();
            assert_eq!(law.kind(), kind);
            assert_eq!(law.duration(), 0.8);
            law.validate().unwrap();
            assert_eq!(law.param_names()[0], "T");
            for (k, name) in law.param_names().iter().enumerate() {
                let mut changed = law;
                let v = 0.1 + 0.05 * k as f64;
                changed.set_param(name, v).unwrap();
                assert_eq!(changed.param(name), Some(v), "{kind}.{name}");
                assert_eq!(changed.kind(), kind);
                // Only that number changed.
                for other in law.param_names().iter().filter(|o| *o != name) {
                    assert_eq!(changed.param(other), law.param(other), "{kind}: setting {name} changed {other}");
                }
            }
        }
        assert_eq!(TimeLaw::of_kind("cycloid", 1.0), None);
    }

    #[test]
    fn a_number_a_kind_does_not_have_is_refused_and_reads_as_none() {
        let names = ["T", "accel_fraction", "jerk_fraction", "t", "duration"];
        for kind in TimeLaw::KINDS {
            let law = TimeLaw::of_kind(kind, 1.0).unwrap();
            for name in names.iter().filter(|n| !law.param_names().contains(n)) {
                let mut l = law;
                assert_eq!(l.set_param(name, 0.3), Err(NotALawParam), "{kind}.{name}");
                assert_eq!((l, l.param(name)), (law, None), "{kind}.{name}");
            }
        }
    }

    #[test]
    fn set_param_leaves_the_check_to_validate() {
        let mut law = TimeLaw::of_kind("s_curve", 1.0).unwrap();
        law.set_param("jerk_fraction", 0.9).unwrap();
        assert_eq!(law.validate(), Err(TimeLawError::JerkFraction));
        law.set_param("jerk_fraction", 0.5).unwrap();
        law.set_param("T", -2.0).unwrap();
        assert_eq!(law.validate(), Err(TimeLawError::Duration));
        assert_eq!(TimeLawError::Duration.to_string(), "the duration T must be a finite number of seconds > 0");
    }

    /// `jumps` lists exactly the times where s'' or s''' jumps: across each one they change, and
    /// between neighbouring ones the law has no jump (sampled finely).
    #[test]
    fn jumps_are_where_the_law_jumps() {
        for kind in TimeLaw::KINDS {
            let law = TimeLaw::of_kind(kind, 0.9).unwrap();
            let jump = |a: PathParameter, b: PathParameter| (a.dds - b.dds).abs() + (a.ddds - b.ddds).abs();
            let mut times = [f64::NAN; 8];
            let mut n = 0;
            for b in law.jumps().into_iter().flatten() {
                times[n] = b;
                n += 1;
            }
            let times = &mut times[..n];
            times.sort_by(|a, b| a.total_cmp(b));
            let eps = 1e-9;
            for &b in times.iter() {
                assert!(jump(law.at(b - eps), law.at(b + eps)) > 1e-3, "{kind}: no jump at {b}");
            }
            // Between neighbouring jumps the second and third derivatives change by far less from
            // sample to sample than across a jump: by under half their largest magnitude.
            let samples: Vec<PathParameter> = (0..=2000).map(|i| law.at(0.9 * i as f64 / 2000.0)).collect();
            let peak = |f: fn(&PathParameter) -> f64| samples.iter().map(|p| f(p).abs()).fold(0.0, f64::max);
            let (dds_max, ddds_max) = (peak(|p| p.dds), peak(|p| p.ddds));
            for w in times.windows(2) {
                let (lo, hi) = (w[0] + eps, w[1] - eps);
                let grid: Vec<f64> = (0..=200).map(|i| lo + (hi - lo) * i as f64 / 200.0).collect();
                for pair in grid.windows(2) {
                    let (a, b) = (law.at(pair[0]), law.at(pair[1]));
                    assert!(
                        (a.dds - b.dds).abs() <= 0.5 * dds_max && (a.ddds - b.ddds).abs() <= 0.5 * ddds_max,
                        "{kind}: a jump between {} and {}",
                        pair[0],
                        pair[1]
                    );
                }
            }
        }
    }
}
