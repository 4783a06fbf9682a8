//! `--time-law` and the law's `--param`s on a timed model of the tests' own: the paper's model
//! with a time law attached (its constraints do not use it; the tool only chooses and reports it).

use gpme::runtime::{Model, ModelInfo, PointKinematics, Terms, TimeLaw, UnknownParam, Untimed, Wrench};
use gpme_models::paper_4link;
use gpme_models::registry;

use super::*;
use crate::commands::simulate::{Options, StudyJob};
use crate::select::{self, Job, Source};

#[derive(Default)]
struct Timed {
    inner: paper_4link::Model,
    law: Option<TimeLaw>,
}

fn timed(law: TimeLaw) -> Timed {
    Timed { inner: paper_4link::Model::default(), law: Some(law) }
}

impl Model<4, 2> for Timed {
    fn info(&self) -> &'static ModelInfo {
        self.inner.info()
    }
    fn set_param(&mut self, name: &str, value: f64) -> Result<(), UnknownParam> {
        self.inner.set_param(name, value)
    }
    fn param(&self, name: &str) -> Option<f64> {
        self.inner.param(name)
    }
    fn time_law(&self) -> Option<TimeLaw> {
        self.law
    }
    fn set_time_law(&mut self, law: TimeLaw) -> Result<(), Untimed> {
        let l = self.law.as_mut().ok_or(Untimed)?;
        *l = law;
        Ok(())
    }
    fn transforms(&self, q: &[f64; 4], out: &mut [[[f64; 4]; 4]; 4]) {
        self.inner.transforms(q, out)
    }
    fn mass_matrix(&self, q: &[f64; 4], out: &mut [[f64; 4]; 4]) {
        self.inner.mass_matrix(q, out)
    }
    fn coriolis(&self, q: &[f64; 4], qd: &[f64; 4], out: &mut [f64; 4]) {
        self.inner.coriolis(q, qd, out)
    }
    fn gravity(&self, q: &[f64; 4], out: &mut [f64; 4]) {
        self.inner.gravity(q, out)
    }
    fn terms(&self, q: &[f64; 4], qd: &[f64; 4], t: f64, out: &mut Terms<4, 2>) {
        self.inner.terms(q, qd, t, out)
    }
    fn constraints(&self, q: &[f64; 4], t: f64, out: &mut [f64; 2]) {
        self.inner.constraints(q, t, out)
    }
    fn constraint_jacobian(&self, q: &[f64; 4], t: f64, a: &mut [[f64; 4]; 2], phi_t: &mut [f64; 2]) {
        self.inner.constraint_jacobian(q, t, a, phi_t)
    }
    fn constraint_bias(&self, q: &[f64; 4], qd: &[f64; 4], t: f64, b: &mut [f64; 2]) {
        self.inner.constraint_bias(q, qd, t, b)
    }
    fn point(&self, k: usize, q: &[f64; 4], qd: &[f64; 4], out: &mut PointKinematics<4>) {
        self.inner.point(k, q, qd, out)
    }
    fn tip(&self, q: &[f64; 4], qd: &[f64; 4], out: &mut PointKinematics<4>) {
        self.inner.tip(q, qd, out)
    }
    fn kinetic_energy(&self, q: &[f64; 4], qd: &[f64; 4]) -> f64 {
        self.inner.kinetic_energy(q, qd)
    }
    fn potential_energy(&self, q: &[f64; 4]) -> f64 {
        self.inner.potential_energy(q)
    }
    fn inverse_dynamics(&self, q: &[f64; 4], qd: &[f64; 4], qdd: &[f64; 4], tau: &mut [f64; 4]) {
        self.inner.inverse_dynamics(q, qd, qdd, tau)
    }
    fn joint_force_map(&self, q: &[f64; 4], qd: &[f64; 4], f0: &mut [[f64; 3]; 4], f1: &mut [[[f64; 4]; 3]; 4]) {
        self.inner.joint_force_map(q, qd, f0, f1)
    }
    fn joint_wrenches(&self, q: &[f64; 4], qd: &[f64; 4], qdd: &[f64; 4], out: &mut [Wrench; 4]) {
        self.inner.joint_wrenches(q, qd, qdd, out)
    }
}

/// A short study of `model` with `time_law` and `params` as the flags give them.
fn study(model: Timed, time_law: Option<&str>, params: &[(&str, f64)]) -> Result<crate::report::Study, ToolError> {
    let mut opts = Options::new("paper_4link");
    opts.t_end = Some(0.002);
    opts.friction = Some(crate::model_file::FrictionChoice::Off);
    opts.time_law = time_law.map(str::to_string);
    opts.params = params.iter().map(|(n, v)| (n.to_string(), *v)).collect();
    let entry = registry::entry("paper_4link").unwrap();
    let file = select::data_file(entry)?;
    StudyJob(&opts).run(model, &file, Source::Compiled(entry))
}

fn error(r: Result<crate::report::Study, ToolError>) -> String {
    match r {
        Ok(_) => panic!("the study ran"),
        Err(e) => e.0,
    }
}

#[test]
fn the_kind_and_the_params_apply_in_either_order_and_the_report_says_so() {
    let declared = TimeLaw::Quintic { duration: 2.0 };
    let s = study(timed(declared), Some("cycloidal"), &[("T", 0.8)]).unwrap();
    assert_eq!(s.time_law, Some(TimeLaw::Cycloidal { duration: 0.8 }));
    assert!(s.summary_table().lines().any(|l| l == "time law: cycloidal, T = 0.8 s"), "{}", s.summary_table());
    assert_eq!(s.report()["time_law"], serde_json::json!({"kind": "cycloidal", "params": {"T": 0.8}}));
    // Without --param T the declared duration is kept; the fractions start at the kind's.
    let s = study(timed(declared), Some("s_curve"), &[("jerk_fraction", 0.5)]).unwrap();
    assert_eq!(s.time_law, Some(TimeLaw::SCurve { duration: 2.0, accel_fraction: 0.25, jerk_fraction: 0.5 }));
    // A model's own parameters still reach the model.
    let s = study(timed(declared), None, &[("b", 0.3), ("T", 1.5)]).unwrap();
    assert_eq!((s.time_law, s.ellipse.map(|e| e.1)), (Some(TimeLaw::Quintic { duration: 1.5 }), Some(0.3)));
}

/// A model, its `--time-law` and `--param`s, and what the error must say.
type Case = (Timed, Option<&'static str>, &'static [(&'static str, f64)], &'static [&'static str]);

#[test]
fn bad_kinds_values_and_names_are_one_line_naming_the_flag() {
    let law = TimeLaw::Trapezoidal { duration: 1.0, accel_fraction: 0.25 };
    let cases: [Case; 6] = [
        (
            timed(law),
            Some("cycloid"),
            &[],
            &[
                "--time-law: `cycloid` is not a time law; did you mean `cycloidal`?",
                "trapezoidal, quintic, cycloidal, s_curve",
            ],
        ),
        (Timed::default(), Some("quintic"), &[], &["--time-law: paper_4link has no timed pattern"]),
        (
            timed(law),
            None,
            &[("T", -1.0)],
            &["--param T: the duration T must be a finite number of seconds > 0, not -1"],
        ),
        (
            timed(law),
            None,
            &[("accel_fraction", 0.7)],
            &["--param accel_fraction: the fraction of accelerating time must be in (0, 0.5], not 0.7"],
        ),
        // The quintic has no fractions: after --time-law the name is unknown, and the listing has the law's numbers.
        (
            timed(law),
            Some("quintic"),
            &[("accel_fraction", 0.2)],
            &["`accel_fraction` is not a parameter of paper_4link", "its time law's T"],
        ),
        (
            timed(law),
            None,
            &[("TT", 1.0)],
            &["did you mean `T`?", "its parameters are a, b, z_a", "and its time law's T, accel_fraction"],
        ),
    ];
    for (model, kind, params, expect) in cases {
        let e = error(study(model, kind, params));
        assert_eq!(e.lines().count(), 1, "{e}");
        for x in expect {
            assert!(e.contains(x), "{kind:?} {params:?}: `{x}` not in: {e}");
        }
    }
}

#[test]
fn describe_prints_every_number_with_its_unit() {
    let law = TimeLaw::SCurve { duration: 1.0, accel_fraction: 0.25, jerk_fraction: 0.5 };
    assert_eq!(describe(&law), "s_curve, T = 1 s, accel_fraction = 0.25, jerk_fraction = 0.5");
    assert_eq!(describe(&TimeLaw::Quintic { duration: 0.8 }), "quintic, T = 0.8 s");
}

/// `--time-law` keeps the duration and the numbers the kinds share: the declared kind keeps
/// all of its numbers, a trapezoid chosen over an S-curve keeps its accelerating fraction.
#[test]
fn choosing_a_kind_keeps_the_numbers_it_shares() {
    let declared = TimeLaw::SCurve { duration: 0.9, accel_fraction: 0.3, jerk_fraction: 0.2 };
    let mut m = timed(declared);
    super::choose(&mut m, "s_curve").unwrap();
    assert_eq!(m.time_law(), Some(declared));
    super::choose(&mut m, "trapezoidal").unwrap();
    assert_eq!(m.time_law(), Some(TimeLaw::Trapezoidal { duration: 0.9, accel_fraction: 0.3 }));
    super::choose(&mut m, "quintic").unwrap();
    assert_eq!(m.time_law(), Some(TimeLaw::Quintic { duration: 0.9 }));
}
