//! Task patterns and time laws, end to end: a simulated point follows the closed form `p(s(t))`
//! of its timed pattern (or stays on the curve of a path-only one) to 1e-9 over the run, and the
//! joint torques a timed, frictionless run requires are Newton-Euler inverse dynamics at the
//! run's `(q, qd, qdd)`, with the numeric path as the oracle.

use gpme::runtime::numeric::NumericModel;
use gpme::runtime::pattern::{Field, Pattern, Shape};
use gpme::runtime::{consistent_initial_state, Drive, Model, Problem, Settings, Simulation, TimeLaw, VecRecorder};
use gpme_cli::model_file::ModelFile;
use gpme_models::{paper_4link, paper_4link_timed, planar_2r_line, puma560_circle, puma560_line};
use std::f64::consts::PI;

/// The Puma 560 of the library with the given tasks and time law.
macro_rules! puma {
    ($name:ident, $($task:tt)*) => {
        gpme::gpme_model! {
            pub mod $name {
                convention: standard;
                gravity: [0, 0, -9.81];
                coordinates { q1, q2, q3, q4, q5, q6 }
                link revolute { theta: q1, d: 0.67183, a: 0, alpha: 90 deg, mass: 0, inertia: { yy: 0.35 }, unphysical_inertia: allowed }
                link revolute { theta: q2, d: 0, a: 0.4318, alpha: 0 deg, mass: 17.4, com: [-0.3638, 0.006, 0.2275], inertia: { xx: 0.13, yy: 0.524, zz: 0.539 } }
                link revolute { theta: q3, d: 0.15005, a: 0.0203, alpha: -90 deg, mass: 4.8, com: [-0.0203, -0.0141, 0.07], inertia: { xx: 0.066, yy: 0.086, zz: 0.0125 }, unphysical_inertia: allowed }
                link revolute { theta: q4, d: 0.4318, a: 0, alpha: 90 deg, mass: 0.82, com: [0, 0.019, 0], inertia: { xx: 0.0018, yy: 0.0013, zz: 0.0018 } }
                link revolute { theta: q5, d: 0, a: 0, alpha: -90 deg, mass: 0.34, com: [0, 0, 0], inertia: { xx: 0.0003, yy: 0.0004, zz: 0.0003 } }
                link revolute { theta: q6, d: 0, a: 0, alpha: 0 deg, mass: 0.09, com: [0, 0, 0.032], inertia: { xx: 0.00015, yy: 0.00015, zz: 0.00004 } }
                point E: link 6, [0, 0, 0];
                $($task)*
            }
        }
    };
}

/// The paper's manipulator with a path-only task in place of its hand-written ellipse.
macro_rules! paper {
    ($name:ident, $($task:tt)*) => {
        gpme::gpme_model! {
            pub mod $name {
                convention: standard;
                gravity: [0, 0, -9.81];
                params { a: 0.3, b: 0.2, z_a: 0.1 }
                coordinates { psi1, psi2, psi3, z4 }
                link revolute { theta: psi1, d: 0.5, a: 0, alpha: 90 deg, mass: 15.0, com: [0, -0.25, 0], inertia: { xx: 0.9125, yy: 1.2, zz: 0.9125 } }
                link revolute { theta: psi2, d: 0, a: 0.4, alpha: 0 deg, mass: 3.0, com: [-0.2, 0, 0], inertia: { xx: 0.00135, yy: 0.040675, zz: 0.040675 } }
                link revolute { theta: psi3, d: 0, a: 0, alpha: 90 deg, mass: 3.0, com: [0, 0, 0], inertia: { xx: 0.0037, yy: 0.0024, zz: 0.0037 } }
                link prismatic { theta: 0 deg, d: z4, a: 0, alpha: 0 deg, mass: 1.0, com: [0, 0, -0.15], inertia: { xx: 0.007525, yy: 0.007525, zz: 0.00005 } }
                point E: link 4, [0, 0, 0];
                $($task)*
                independent { psi1, psi3 }
            }
        }
    };
}

puma!(puma_helix,
    constraint coil: E follows helix { center: [0.5, 0, 0.7], radius: 0.1, pitch: 0.05, start: 0 deg, end: 720 deg };
    constraint tool: link 6 z along [0, 0, -1];
    time_law: s_curve { T: 2.0, accel_fraction: 0.3, jerk_fraction: 0.2 };
    independent { q6 }
);
paper!(paper_on_ellipse, constraint path: E on ellipse { center: [0, 0, z_a], a: a, b: b };);
paper!(paper_on_circle, constraint path: E on circle { center: [0, 0, z_a], radius: a };);
// A raw identifier as the task's name (its equations are `loop_1`, `loop_2`).
paper!(paper_on_line, constraint r#loop: E on line { from: [-a, 0, z_a], to: [-a, 0.3, z_a] };);
paper!(paper_on_helix, constraint path: E on helix { center: [0, 0, z_a], radius: a, pitch: 0.2, x_axis: [-1, 0, 0] };);

/// A frictionless run from rest, the dependent coordinates solved from `guess`.
fn run<const N: usize, const M: usize, Mo: Model<N, M>>(
    model: &Mo,
    guess: [f64; N],
    drives: [Drive; N],
    t_end: f64,
) -> VecRecorder<N, M> {
    run_with(model, guess, drives, Settings { t_end, ..Settings::default() })
}

fn run_with<const N: usize, const M: usize, Mo: Model<N, M>>(
    model: &Mo,
    guess: [f64; N],
    drives: [Drive; N],
    settings: Settings,
) -> VecRecorder<N, M> {
    let start = consistent_initial_state(model, 0.0, guess, [0.0; N]).expect("a consistent start");
    let problem = Problem { model, drives, friction: None, extra: () };
    let mut sim = Simulation::<N, M>::new(settings);
    let mut rec = VecRecorder::default();
    sim.run(&problem, start, &mut rec).expect("the run completes");
    rec
}

fn pattern(shape: Shape, fields: &[(&str, Field<f64>)]) -> Pattern<f64> {
    Pattern::build(shape, |f| fields.iter().find(|(n, _)| *n == f.name).map(|(_, v)| v.clone())).unwrap()
}

/// The largest distance of the tip `k` from `p(s(t))` over the run (only the listed components).
fn path_error<const N: usize, const M: usize, Mo: Model<N, M>>(
    model: &Mo,
    rec: &VecRecorder<N, M>,
    k: usize,
    p: &Pattern<f64>,
    law: TimeLaw,
    components: &[usize],
) -> f64 {
    let mut worst = 0.0f64;
    for (i, s) in rec.samples.iter().enumerate() {
        let at = p.position(&law.at(s.t).s);
        let e = rec.point_series[k][i].position;
        let _ = model;
        for &r in components {
            worst = worst.max((e[r] - at[r]).abs());
        }
    }
    worst
}

/// The largest difference between the torques the run required and Newton-Euler inverse
/// dynamics of the numeric path at the same `(q, qd, qdd)`, relative to the largest torque.
fn torque_error<const N: usize, const M: usize>(rec: &VecRecorder<N, M>, oracle: &NumericModel) -> (f64, f64) {
    let (mut worst, mut peak) = (0.0f64, 0.0f64);
    for s in &rec.samples {
        let (tau, _) = oracle.inverse_dynamics(&s.q, &s.qd, &s.qdd);
        for j in 0..N {
            worst = worst.max((tau[j] - s.required[j]).abs());
            peak = peak.max(s.required[j].abs());
        }
    }
    (worst / peak, peak)
}

fn oracle(base: &str) -> NumericModel {
    let path = format!("{}/../models/data/{base}.json", env!("CARGO_MANIFEST_DIR"));
    ModelFile::read(&path).unwrap().numeric_model().unwrap()
}

#[test]
fn planar_line_is_inverse_dynamics_along_the_path() {
    let model = planar_2r_line::Model::default();
    let law = model.time_law.unwrap();
    let rec = run(&model, [-0.26, 1.49], [Drive::None; 2], 1.0);
    let line =
        pattern(Shape::Line, &[("from", Field::Vector([1.2, 0.4, 0.0])), ("to", Field::Vector([0.6, 1.0, 0.0]))]);
    let err = path_error(&model, &rec, 0, &line, law, &[0, 1]);
    assert!(err < 1e-9, "path error {err:e}");
    let (rel, peak) = torque_error(&rec, &oracle("planar_2r"));
    assert!(rel < 1e-9, "torque error {rel:e} of {peak}");
    eprintln!("planar_2r_line: path error {err:e} m, peak torque {peak} Nm");
    // The elbow stays far from its singularities at 0 and 180 deg, as the data file says.
    let q2 = range_deg(&rec, 1);
    assert!(q2.0 > 85.0 && q2.1 < 99.0, "q2 along the line: {q2:?} deg");
}

#[test]
fn paper_ellipse_timed() {
    let model = paper_4link_timed::Model::default();
    let law = model.time_law.unwrap();
    let rec = run(&model, [0.0, 4.71238898038469, 0.0, 0.3], [Drive::None; 4], 1.0);
    let ell = pattern(
        Shape::Ellipse,
        &[
            ("center", Field::Vector([0.0, 0.0, 0.1])),
            ("a", Field::Scalar(0.3)),
            ("b", Field::Scalar(0.2)),
            ("start", Field::Scalar(std::f64::consts::PI)),
        ],
    );
    let err = path_error(&model, &rec, 0, &ell, law, &[0, 1, 2]);
    let (rel, peak) = torque_error(&rec, &oracle("paper_4link"));
    eprintln!("paper_4link_timed: path error {err:e} m, peak torque {peak}, rel {rel:e}");
    assert!(err < 1e-9, "path error {err:e}");
    assert!(rel < 1e-9, "torque error {rel:e} of {peak}");
}

#[test]
fn puma_line_and_circle() {
    let guess = [19.5f64, 76.0, 154.4, 0.0, -50.4, 0.0].map(f64::to_radians);
    let model = puma560_line::Model::default();
    let law = model.time_law.unwrap();
    let rec = run(&model, guess, [Drive::None; 6], 1.0);
    let line =
        pattern(Shape::Line, &[("from", Field::Vector([0.5, -0.15, 0.8])), ("to", Field::Vector([0.5, 0.2, 0.8]))]);
    let err = path_error(&model, &rec, 0, &line, law, &[0, 1, 2]);
    let (rel, peak) = torque_error(&rec, &oracle("puma560"));
    let tilt = tool_tilt(&rec);
    // The wrist stays well bent (q5 = 0 is its singularity), as the data file says.
    let q5 = range_deg(&rec, 4);
    assert!(q5.0 > -55.0 && q5.1 < -52.0, "q5 over the line: {q5:?} deg");
    eprintln!("puma560_line: path error {err:e} m, peak torque {peak}, rel {rel:e}");
    let model = puma560_circle::Model::default();
    let law = model.time_law.unwrap();
    let rec = run(&model, guess, [Drive::None; 6], 2.0);
    let circle = pattern(
        Shape::Circle,
        &[
            ("center", Field::Vector([0.5, 0.0, 0.75])),
            ("radius", Field::Scalar(0.12)),
            ("normal", Field::Vector([1.0, 0.0, 0.0])),
        ],
    );
    let err2 = path_error(&model, &rec, 0, &circle, law, &[0, 1, 2]);
    let (rel2, peak2) = torque_error(&rec, &oracle("puma560"));
    eprintln!("puma560_circle: path error {err2:e} m, peak torque {peak2}, rel {rel2:e}");
    assert!(err < 1e-9 && err2 < 1e-9);
    assert!(tilt < 1e-9 && tool_tilt(&rec) < 1e-9);
    let q5 = range_deg(&rec, 4);
    assert!(q5.0 > -63.0 && q5.1 < -31.0, "q5 round the circle: {q5:?} deg");
    assert!(rel < 1e-9 && rel2 < 1e-9);
}

/// The paper's start, the 20 Nm drive on psi1, psi3 left free.
const PAPER_START: [f64; 4] = [0.0, 4.71238898038469, 0.0, 0.3];
const PAPER_DRIVES: [Drive; 4] = [Drive::Constant(20.0), Drive::None, Drive::None, Drive::None];

/// The largest path-only residual of the tip over the run.
fn off_path<const N: usize, const M: usize>(rec: &VecRecorder<N, M>, p: &Pattern<f64>) -> f64 {
    rec.point_series[0]
        .iter()
        .map(|pt| p.on_path(&pt.position).iter().fold(0.0f64, |m, r| m.max(r.abs())))
        .fold(0.0, f64::max)
}

#[test]
fn path_only_patterns_keep_the_point_on_the_curve() {
    let v = Field::Vector;
    let k = Field::Scalar;
    let c = || v([0.0, 0.0, 0.1]);
    let cases: [(Pattern<f64>, VecRecorder<4, 2>); 4] = [
        (
            pattern(Shape::Ellipse, &[("center", c()), ("a", k(0.3)), ("b", k(0.2))]),
            run(&paper_on_ellipse::Model::default(), PAPER_START, PAPER_DRIVES, 1.0),
        ),
        (
            pattern(Shape::Circle, &[("center", c()), ("radius", k(0.3))]),
            run(&paper_on_circle::Model::default(), PAPER_START, PAPER_DRIVES, 1.0),
        ),
        (
            pattern(Shape::Line, &[("from", v([-0.3, 0.0, 0.1])), ("to", v([-0.3, 0.3, 0.1]))]),
            run(&paper_on_line::Model::default(), PAPER_START, PAPER_DRIVES, 0.3),
        ),
        (
            pattern(
                Shape::Helix,
                &[("center", c()), ("radius", k(0.3)), ("pitch", k(0.2)), ("x_axis", v([-1.0, 0.0, 0.0]))],
            ),
            run(&paper_on_helix::Model::default(), PAPER_START, PAPER_DRIVES, 0.3),
        ),
    ];
    for (p, rec) in &cases {
        let err = off_path(rec, p);
        // The point moved along the curve: a run that stands still would pass trivially.
        let (first, last) = (rec.point_series[0][0].position, rec.point_series[0].last().unwrap().position);
        let travel = (0..3).map(|r| (last[r] - first[r]).powi(2)).sum::<f64>().sqrt();
        eprintln!("{:?}: off the curve by {err:e}, travelled {travel} m", p.shape());
        assert!(err < 1e-9, "{:?}: {err:e}", p.shape());
        assert!(travel > 0.01, "{:?}: travelled only {travel} m", p.shape());
    }
}

/// `E on ellipse` is the paper's hand-written eq. 9: the same residuals, rows and bias.
#[test]
fn the_path_only_ellipse_is_the_papers_equation() {
    let (hand, pattern) = (paper_4link::Model::default(), paper_on_ellipse::Model::default());
    for (q, qd) in gpme_tests::Rng::new(9).states::<4>(50) {
        let (mut p1, mut p2) = ([0.0; 2], [0.0; 2]);
        hand.constraints(&q, 0.0, &mut p1);
        pattern.constraints(&q, 0.0, &mut p2);
        let (mut b1, mut b2) = ([0.0; 2], [0.0; 2]);
        hand.constraint_bias(&q, &qd, 0.0, &mut b1);
        pattern.constraint_bias(&q, &qd, 0.0, &mut b2);
        for k in 0..2 {
            assert!((p1[k] - p2[k]).abs() < 1e-12 * (1.0 + p1[k].abs()), "{p1:?} {p2:?}");
            assert!((b1[k] - b2[k]).abs() < 1e-10 * (1.0 + b1[k].abs()), "{b1:?} {b2:?}");
        }
    }
}

/// Every time law, chosen at run time on the one compiled model, with its duration changed
/// through `set_param("T", ..)`: the tip follows `p(s(t))` and then holds at the end. The
/// trapezoidal law's `s''` jumps at its start, switches and end; RK4 splits its steps there.
#[test]
fn every_time_law_is_followed() {
    let line =
        pattern(Shape::Line, &[("from", Field::Vector([1.2, 0.4, 0.0])), ("to", Field::Vector([0.6, 1.0, 0.0]))]);
    for kind in TimeLaw::KINDS {
        let mut model = planar_2r_line::Model::default();
        model.set_time_law(TimeLaw::of_kind(kind, 1.0).unwrap()).unwrap();
        // 0.8 s with a fraction of 0.25 puts the trapezoid's switches on the step grid (h = 1e-4
        // s); 0.77777 s puts them (0.1944425 s, 0.5833275 s) and the end inside steps.
        for duration in [0.8, 0.77777] {
            model.set_param("T", duration).unwrap();
            let law = model.time_law().unwrap();
            assert_eq!((law.kind(), law.duration()), (kind, duration));
            let rec = run(&model, [-0.26, 1.49], [Drive::None; 2], 1.0);
            let err = path_error(&model, &rec, 0, &line, law, &[0, 1]);
            let end = *rec.point_series[0].last().unwrap();
            eprintln!("{kind}, T = {duration}: path error {err:e}");
            assert!(err < 1e-9, "{kind}: path error {err:e}");
            assert!(
                (end.position[0] - 0.6).abs() < 1e-9 && end.velocity.iter().all(|v| v.abs() < 1e-9),
                "{kind}: {end:?}"
            );
            // The samples stay on the step grid.
            assert!(rec.samples.iter().enumerate().all(|(k, s)| (s.t - k as f64 * 1e-4).abs() < 1e-12));
        }
    }
}

#[test]
fn timed_helix_with_the_tool_held() {
    let guess = [19.5f64, 76.0, 154.4, 0.0, -50.4, 0.0].map(f64::to_radians);
    let model = puma_helix::Model::default();
    let law = model.time_law.unwrap();
    let rec = run(&model, guess, [Drive::None; 6], 2.0);
    let helix = pattern(
        Shape::Helix,
        &[
            ("center", Field::Vector([0.5, 0.0, 0.7])),
            ("radius", Field::Scalar(0.1)),
            ("pitch", Field::Scalar(0.05)),
            ("end", Field::Scalar(4.0 * PI)),
        ],
    );
    let err = path_error(&model, &rec, 0, &helix, law, &[0, 1, 2]);
    let (rel, peak) = torque_error(&rec, &oracle("puma560"));
    assert!(err < 1e-9, "path error {err:e}");
    assert!(rel < 1e-9, "torque error {rel:e} of {peak}");
    assert!(tool_tilt(&rec) < 1e-9);
}

/// The largest component of the tool axis (frame 6's z, the points `tool_origin` and
/// `tool_axis`) off the vertical over a run.
fn tool_tilt<const M: usize>(rec: &VecRecorder<6, M>) -> f64 {
    let mut worst = 0.0f64;
    for (o, a) in rec.point_series[1].iter().zip(&rec.point_series[2]) {
        let (o, a) = (o.position, a.position);
        worst = worst.max((a[0] - o[0]).abs()).max((a[1] - o[1]).abs()).max((a[2] - o[2] + 1.0).abs());
    }
    worst
}

/// The smallest and largest value of coordinate `j` over a run, in degrees.
fn range_deg<const N: usize, const M: usize>(rec: &VecRecorder<N, M>, j: usize) -> (f64, f64) {
    let v = rec.samples.iter().map(|s| s.q[j].to_degrees());
    (v.clone().fold(f64::INFINITY, f64::min), v.fold(f64::NEG_INFINITY, f64::max))
}

/// A law with numbers it cannot run with (set through `set_param`, which does not check) is
/// refused by the integrator before the first step, not run with a jumping `s`.
#[test]
fn a_bad_time_law_is_not_run() {
    use gpme::runtime::{SimError, State, TimeLawError};
    let mut model = planar_2r_line::Model::default();
    model.set_param("T", -1.0).unwrap();
    let problem = Problem { model: &model, drives: [Drive::None; 2], friction: None, extra: () };
    let start = State { t: 0.0, q: [-0.26263589198648196, 1.4921438297562457], qd: [0.0; 2], z: [0.0; 2] };
    let mut sim = Simulation::<2, 2>::new(Settings::default());
    let mut rec = VecRecorder::default();
    assert_eq!(sim.run(&problem, start, &mut rec), Err(SimError::BadTimeLaw(TimeLawError::Duration)));
    assert!(rec.samples.is_empty());
    assert_eq!(sim.step(&problem, &start).map(|_| ()), Err(SimError::BadTimeLaw(TimeLawError::Duration)));
}
