//! The reference dynamics: eq. (12) with drives and LuGre friction, integrated by RK4.

use gpme::runtime::{
    consistent_initial_state, Drive, Form, FrictionSolver, Problem, Profile, RightHandSide, Settings, SimError,
    Simulation, Stabilization, State, VecRecorder,
};
use gpme::Model;
use gpme_cli::study::{paper_setup, run_case};
use gpme_models::paper_4link;
use gpme_tests::{rel_diff, Rng};

const Q0_GUESS: [f64; 4] = [0.0, 4.71238898038469, 0.0, 0.3];

/// psi1 = 0.6, psi3 = 0.8, psi1_dot = 3, psi3_dot = -5, dependents solved.
fn moving_start(model: &paper_4link::Model) -> State<4> {
    let q = [0.6, Q0_GUESS[1], 0.8, Q0_GUESS[3]];
    let qd = [3.0, 0.0, -5.0, 0.0];
    consistent_initial_state(model, 0.0, q, qd).unwrap()
}

fn free(model: &paper_4link::Model) -> Problem<'_, paper_4link::Model, (), 4> {
    Problem { model, drives: [Drive::None; 4], friction: None, extra: () }
}

#[test]
fn paper_initial_configuration_is_consistent() {
    let model = paper_4link::Model::default();
    let setup = paper_setup().unwrap();
    let mut phi = [0.0; 2];
    model.constraints(&setup.initial.q, 0.0, &mut phi);
    assert!(phi.iter().all(|p| p.abs() < 1e-15), "Phi(q0) = {phi:?}");
    let s = consistent_initial_state(&model, 0.0, setup.initial.q, setup.initial.qd).unwrap();
    assert!(rel_diff(&s.q, &setup.initial.q) < 1e-15);
}

#[test]
fn energy_is_conserved_without_drives_and_friction() {
    let model = paper_4link::Model::default();
    let start = moving_start(&model);
    let mut phi = [0.0; 2];
    model.constraints(&start.q, 0.0, &mut phi);
    assert!(phi.iter().all(|p| p.abs() < 1e-12));
    let settings = Settings { h: 1e-4, t_end: 1.0, ..Settings::default() };
    let mut rec = VecRecorder::default();
    Simulation::new(settings).run(&free(&model), start, &mut rec).unwrap();
    let e: Vec<f64> = rec.samples.iter().map(|s| s.kinetic_energy + s.potential_energy).collect();
    let scale = rec.samples[0].kinetic_energy;
    let drift = e.iter().map(|x| (x - e[0]).abs()).fold(0.0, f64::max) / scale;
    eprintln!("energy: E0 = {:.6} J, kinetic {scale:.6} J, max relative drift {drift:.2e}", e[0]);
    assert!(drift <= 1e-10, "relative energy drift {drift:e}");
}

#[test]
fn rk4_converges_with_order_four() {
    let model = paper_4link::Model::default();
    let start = moving_start(&model);
    let end = |h: f64| {
        let settings = Settings { h, t_end: 0.4, ..Settings::default() };
        Simulation::new(settings).run(&free(&model), start, &mut ()).unwrap().q
    };
    let reference = end(1.25e-4);
    let (e1, e2) = (end(4e-3), end(2e-3));
    let err = |q: [f64; 4]| q.iter().zip(&reference).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    let ratio = err(e1) / err(e2);
    eprintln!("RK4 error h = 4e-3: {:.3e}, h = 2e-3: {:.3e}, ratio {ratio:.2}", err(e1), err(e2));
    assert!((ratio - 16.0).abs() <= 3.0, "error ratio {ratio}");
}

/// With `sigma0 = sigma1 = sigma2 = 0`, eq. (7) gives `mu = 0` whatever the bristle does, so the
/// motion is the frictionless one (to rounding: a stage with friction takes M, h and g from the
/// pass that also gives the joint-force map, whose sums are grouped otherwise); every friction
/// force is exactly zero. LuGre still runs: eq. (6) reduces to
/// `zdot = qd`, so `z(t) = q(t) - q(0)`, and the friction loop still computes every joint's
/// normal force, which must be Newton-Euler's at the frictionless motion.
#[test]
fn lugre_with_zero_sigmas_gives_the_frictionless_trajectory_exactly() {
    let model = paper_4link::Model::default();
    let setup = paper_setup().unwrap();
    let mut zero = setup;
    for l in &mut zero.lugre {
        (l.sigma0, l.sigma1, l.sigma2) = (0.0, 0.0, 0.0);
    }
    let settings = Settings { t_end: 0.2, ..setup.settings };
    let a = run_case(&model, &zero, settings, true);
    let b = run_case(&model, &setup, settings, false);
    assert!(a.outcome.is_ok() && b.outcome.is_ok());
    assert_eq!(a.recorder.samples.len(), b.recorder.samples.len());
    let q0 = a.recorder.samples[0].q;
    let (mut travelled, mut apart) = (0.0f64, 0.0f64);
    for (x, y) in a.recorder.samples.iter().zip(&b.recorder.samples) {
        let motion = |s: &gpme::runtime::Sample<4, 2>| [s.q, s.qd, s.qdd].concat();
        apart = apart.max(rel_diff(&motion(x), &motion(y)));
        assert!(apart < 1e-12, "t = {}: {:?} vs {:?}", x.t, motion(x), motion(y));
        assert!(x.friction.iter().all(|f| *f == 0.0));
        assert!(x.friction_iterations >= 1, "t = {}: the friction loop did not run", x.t);
        for j in 0..4 {
            // RK4 integrates zdot = qd with the same weights as qd, so this holds to round-off.
            assert!(
                (x.z[j] - (x.q[j] - q0[j])).abs() < 1e-12,
                "t = {}: z{j} {} vs q - q0 {}",
                x.t,
                x.z[j],
                x.q[j] - q0[j]
            );
            assert_eq!(x.zdot[j], x.qd[j]);
        }
        let mut w = [gpme::runtime::Wrench::default(); 4];
        model.joint_wrenches(&y.q, &y.qd, &y.qdd, &mut w);
        for j in 0..4 {
            let fn_ne = w[j].normal_force();
            assert!(
                (x.normal_force[j] - fn_ne).abs() <= 1e-8 * (1.0 + fn_ne),
                "t = {}: f_n{j} {} vs {fn_ne}",
                x.t,
                x.normal_force[j]
            );
        }
        travelled = travelled.max(x.z.iter().fold(0.0f64, |m, z| m.max(z.abs())));
    }
    assert!(travelled > 0.1, "the bristles never moved: {travelled}");
    eprintln!("zero-sigma friction vs frictionless: largest relative difference {apart:.1e}");
}

/// `x` within a factor `f` of the README's figure `quoted`.
fn within_factor(x: f64, quoted: f64, f: f64) -> bool {
    x >= quoted / f && x <= quoted * f
}

/// The README's reference-dynamics figures, each in a window around the quoted value:
/// "Largest |Phi|: 4.3e-11 without friction and 1.8e-11 with it, unstabilised; 1e-12 with
/// projection", "At most 2 friction iterations per stage (1.17 on average ...), and no stage
/// handed from Newton's method to the fixed-point loop", "Halving h changes q(1 s) by 1.6e-8
/// without friction and 5.3e-8 with it".
#[test]
fn paper_study_reproduces_the_readme_figures() {
    let model = paper_4link::Model::default();
    let setup = paper_setup().unwrap();
    for (friction, phi_quoted, halving_quoted) in [(false, 4.3e-11, 1.6e-8), (true, 1.8e-11, 5.3e-8)] {
        let case = run_case(&model, &setup, setup.settings, friction);
        let end = case.outcome.unwrap_or_else(|e| panic!("friction {friction}: {e}"));
        assert_eq!(end.t, 1.0);
        let s = case.recorder.summary();
        eprintln!(
            "friction {friction}: max |Phi| {:.3e}, max |dPhi/dt| {:.3e}, friction iterations <= {}, energy balance error {:.2e} J of work {:.2} J",
            s.max_phi, s.max_phi_dot, case.max_friction_iterations, s.energy_balance_error, s.work
        );
        // Residuals near round-off: a factor-2 window.
        assert!(within_factor(s.max_phi, phi_quoted, 2.0), "friction {friction}: max |Phi| {:e}", s.max_phi);
        assert!(s.max_phi_dot < 1e-9, "friction {friction}: max |dPhi/dt| {:e}", s.max_phi_dot);
        if friction {
            let n = case.max_friction_iterations;
            assert_eq!(n, 2, "friction iterations per stage");
            let mean = case.mean_friction_iterations;
            assert!((mean - 1.17).abs() < 0.01, "{mean} friction iterations per stage on average");
            assert_eq!(case.friction_fallbacks, 0, "Newton's method gave up in some stages");
        } else {
            assert_eq!(case.max_friction_iterations, 0);
        }
        let half = run_case(&model, &setup, Settings { h: setup.settings.h / 2.0, ..setup.settings }, friction);
        let end_half = half.outcome.unwrap();
        let change = end.q.iter().zip(&end_half.q).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        eprintln!("friction {friction}: halving h changes q(1 s) by {change:.3e}");
        // Truncation error, not round-off: a 10 % window.
        assert!(
            within_factor(change, halving_quoted, 1.1),
            "friction {friction}: halving h changed q(1 s) by {change:e}"
        );
        let projected =
            run_case(&model, &setup, Settings { stabilization: Stabilization::Projection, ..setup.settings }, friction);
        projected.outcome.unwrap();
        let p = projected.recorder.summary();
        eprintln!("friction {friction}, projection: max |Phi| {:.3e}", p.max_phi);
        assert!(p.max_phi <= 1e-12, "friction {friction}, projection: max |Phi| {:e}", p.max_phi);
    }
}

/// On a case where the unstabilised drift is large (coarse step, 5 s), projection and Baumgarte
/// must act: the unstabilised residual is above 1e-5, projection holds it below 1e-10,
/// Baumgarte two orders of magnitude below the unstabilised one.
#[test]
fn stabilisation_removes_a_large_drift() {
    let model = paper_4link::Model::default();
    let setup = paper_setup().unwrap();
    let coarse = Settings { h: 1e-3, t_end: 5.0, ..setup.settings };
    let max_phi = |stabilization: Stabilization| {
        let case = run_case(&model, &setup, Settings { stabilization, ..coarse }, true);
        case.outcome.unwrap_or_else(|e| panic!("{stabilization:?}: {e}"));
        let s = case.recorder.summary();
        eprintln!("{stabilization:?}: max |Phi| {:.3e}, max |dPhi/dt| {:.3e}", s.max_phi, s.max_phi_dot);
        (s.max_phi, s.max_phi_dot)
    };
    let (none, _) = max_phi(Stabilization::None);
    let (projected, projected_dot) = max_phi(Stabilization::Projection);
    let (baumgarte, _) = max_phi(Stabilization::Baumgarte { alpha: 20.0, beta: 20.0 });
    assert!(none > 1e-5, "the unstabilised drift is too small to test anything: {none:e}");
    assert!(projected < 1e-10 && projected_dot < 1e-10, "projection: {projected:e} {projected_dot:e}");
    assert!(baumgarte < 1e-2 * none, "Baumgarte {baumgarte:e} vs unstabilised {none:e}");
}

/// Both forms from one state, with the given problem.
fn both_forms<E: gpme::runtime::Forces<4>>(
    p: &Problem<'_, paper_4link::Model, E, 4>,
    s: &State<4>,
) -> (RightHandSide<4, 2>, RightHandSide<4, 2>) {
    let eval = |form: Form| -> RightHandSide<4, 2> {
        let mut sim = Simulation::<4, 2>::new(Settings { form, ..Settings::default() });
        sim.evaluate(p, s).unwrap_or_else(|e| panic!("{e} at {s:?}"))
    };
    (eval(Form::Projected), eval(Form::Multipliers))
}

#[test]
fn projected_and_multiplier_forms_agree() {
    let model = paper_4link::Model::default();
    let setup = paper_setup().unwrap();
    // Random states (not on the constraint manifold; both forms solve the same linear system).
    let free = Problem { model: &model, drives: setup.drives, friction: None, extra: () };
    let mut rng = Rng::new(81);
    for _ in 0..200 {
        let s = State {
            t: rng.uniform(0.0, 1.0),
            q: [rng.uniform(-3.0, 3.0), rng.uniform(3.5, 5.5), rng.uniform(-3.0, 3.0), rng.uniform(0.05, 0.4)],
            qd: std::array::from_fn(|_| rng.uniform(-2.0, 2.0)),
            z: [0.0; 4],
        };
        let (a, b) = both_forms(&free, &s);
        assert!(rel_diff(&a.qdd, &b.qdd) < 1e-10, "{:?} vs {:?}", a.qdd, b.qdd);
    }
    // With friction, on states of the paper's run.
    let case = run_case(&model, &setup, setup.settings, true);
    let with = Problem { model: &model, drives: setup.drives, friction: Some(setup.lugre), extra: () };
    for x in case.recorder.samples.iter().step_by(250) {
        let s = State { t: x.t, q: x.q, qd: x.qd, z: x.z };
        let (a, b) = both_forms(&with, &s);
        assert!(rel_diff(&a.qdd, &b.qdd) < 1e-10, "t = {}: {:?} vs {:?}", x.t, a.qdd, b.qdd);
        assert!(rel_diff(&a.normal_force, &b.normal_force) < 1e-10);
    }
}

/// Each setting of the form solves in its own form, through `stage` and `evaluate`, with friction
/// and without (each form is a copy of its own, the form a constant in it; the forms agreeing,
/// tested above, would not see a setting that ran the other copy): with friction, Newton's
/// method, which only the projected form has, takes fewer evaluations than the multiplier form's
/// fixed-point loop (1.9 and 5.3 a stage on the run's samples, a step apart); without, the two
/// forms' solves (`T' M T` by LDLT, the multiplier system by LU) agree to 1e-10 but not to the
/// bit.
#[test]
fn each_form_setting_solves_in_its_own_form() {
    let model = paper_4link::Model::default();
    let setup = paper_setup().unwrap();
    let case = run_case(&model, &setup, setup.settings, true);
    let states: Vec<_> = case.recorder.samples.iter().map(|x| State { t: x.t, q: x.q, qd: x.qd, z: x.z }).collect();
    for friction in [Some(setup.lugre), None] {
        let problem = Problem { model: &model, drives: setup.drives, friction, extra: () };
        // Every stage's qdd, and the iterations, through `stage` and then through `evaluate`.
        let run = |form: Form| {
            let (mut staged, mut evaluated) = (
                Simulation::<4, 2>::new(Settings { form, ..setup.settings }),
                Simulation::new(Settings { form, ..setup.settings }),
            );
            let mut qdd = Vec::new();
            for s in &states {
                qdd.push(staged.stage(&problem, s).unwrap_or_else(|e| panic!("{e} at {s:?}")).qdd);
                qdd.push(evaluated.evaluate(&problem, s).unwrap_or_else(|e| panic!("{e} at {s:?}")).qdd);
            }
            (qdd, staged.friction_iterations, evaluated.friction_iterations)
        };
        let (projected, multipliers) = (run(Form::Projected), run(Form::Multipliers));
        if friction.is_some() {
            assert!(
                multipliers.1 > 2 * projected.1 && multipliers.2 > 2 * projected.2,
                "friction iterations, projected {:?} against multipliers {:?}",
                (projected.1, projected.2),
                (multipliers.1, multipliers.2)
            );
        } else {
            let (mut differ, mut worst) = ([0usize; 2], 0.0f64);
            for (k, (a, b)) in projected.0.iter().zip(&multipliers.0).enumerate() {
                differ[k % 2] += usize::from(a != b);
                worst = worst.max(rel_diff(a, b));
            }
            assert!(worst < 1e-10, "{worst:e}");
            assert!(differ[0] > 0 && differ[1] > 0, "stage and evaluate: {differ:?} of {} differ", states.len());
        }
    }
}

#[test]
fn step_target_with_friction_ends_in_a_friction_error_not_nan() {
    let model = paper_4link::Model::default();
    let mut setup = paper_setup().unwrap();
    if let Drive::Spring { target, .. } = &mut setup.drives[2] {
        *target = Profile::Step { from: 0.0, to: std::f64::consts::FRAC_PI_2, at: 0.0 };
    }
    let h = setup.settings.h;
    let case = run_case(&model, &setup, setup.settings, true);
    let err = case.outcome.unwrap_err();
    eprintln!("step target: {err}");
    let SimError::FrictionNotConverged { t, stage_t, last, iterations, change, grew } = err else {
        panic!("unexpected error {err}");
    };
    // `t` is the last completed step: a whole number of steps, not an RK4 stage.
    let k = (t / h).round();
    assert!(k >= 1.0 && (t - k * h).abs() <= 1e-12 * t, "t = {t} is not a multiple of h");
    assert!(t <= stage_t && stage_t <= t + h * (1.0 + 1e-12), "t = {t}, stage_t = {stage_t}");
    // README: "ends in a FrictionNotConverged error at 11.65 ms" (the stage; the step began at t).
    // The README's figures: the stage at 11.65 ms of the step from 11.60 ms.
    assert!((stage_t - 11.65e-3).abs() < 1e-9 && (t - 11.60e-3).abs() < 1e-9, "t = {t}, stage_t = {stage_t}");
    assert_eq!(iterations, setup.settings.friction_max_iterations);
    eprintln!("step target: t = {t}, stage_t = {stage_t}, change {change:.3e}, grew {grew}");
    // Observed divergence: the normal forces change by over 100 % per iteration at the cap (268 %
    // in the last measured run; whether that is more than 10 iterations before depends on where
    // the bouncing iterates are), which the message calls divergence.
    assert!(change > 1.0 && change.is_finite(), "change {change}, grew {grew}");
    assert!(err.to_string().contains("the iteration diverged or oscillated"), "{err}");
    // `last` is the state at `t`, and the recorder's last sample is that state.
    assert_eq!(last.t, t);
    assert!(last.q.iter().chain(&last.qd).chain(&last.z).all(|x| x.is_finite()));
    let end = case.recorder.samples.last().unwrap();
    assert!(stage_t > t, "the first stage failed: no sample at t");
    assert_eq!((end.t, end.q, end.qd, end.z), (last.t, last.q, last.qd, last.z));
    assert_eq!(case.recorder.samples.len(), k as usize + 1);
    assert!(case.recorder.samples.iter().all(|s| s.q.iter().chain(&s.qd).chain(&s.qdd).all(|x| x.is_finite())));
    // The message is one line and states what was observed, not a claim about existence.
    let text = err.to_string();
    assert!(!text.contains('\n') && text.contains(&format!("{iterations} iterations")), "{text}");
    assert!(!text.contains("no motion"), "{text}");
    // 15.7 kNm at t = 0: the spring's torque on psi3 when the target jumps to 90 deg.
    let t0 = case.recorder.samples[0].applied[2];
    assert!((t0 - 1e4 * std::f64::consts::FRAC_PI_2).abs() < 1e-9, "{t0}");
}

/// A cap the paper's run needs more than (the fixed-point loop takes up to 7 iterations; Newton's
/// method reports 2, and needs a cap of 3 to certify its step after the second) stops a loop that is still converging: the error says the change did not grow, and
/// the message says so. Newton gives up at the cap too, and the fixed-point loop then reports.
#[test]
fn a_friction_cap_reached_while_converging_is_reported_as_slow_not_divergent() {
    let model = paper_4link::Model::default();
    let setup = paper_setup().unwrap();
    for (solver, cap) in [(FrictionSolver::FixedPoint, 3), (FrictionSolver::Newton, 2)] {
        let settings = Settings { friction_max_iterations: cap, friction_solver: solver, ..setup.settings };
        let case = run_case(&model, &setup, settings, true);
        let err = case.outcome.unwrap_err();
        eprintln!("{solver:?}, cap {cap}: {err}");
        let SimError::FrictionNotConverged { iterations, change, grew, t, stage_t, .. } = err else {
            panic!("unexpected error {err}");
        };
        assert_eq!(iterations, cap);
        assert!(!grew && change > settings.friction_tolerance, "change {change}, grew {grew}");
        assert!(t <= stage_t);
        let trend = format!("did not grow over the last {} iterations", cap - 1);
        assert!(err.to_string().contains(&trend), "{err}");
    }
}

/// Newton's method and the fixed-point loop stop at the same tolerance on the same fixed point:
/// at states of the paper's run, from the same (cold) start, they agree on `qdd` and the normal
/// forces, and over the run on the end state; Newton takes at most 2 iterations a stage against
/// the fixed point's 7, never more at the sampled states, under 45 % of them in all, and never
/// hands a stage of the run to the fixed-point loop.
#[test]
fn newton_and_the_fixed_point_find_the_same_friction() {
    let model = paper_4link::Model::default();
    let setup = paper_setup().unwrap();
    let with = Problem { model: &model, drives: setup.drives, friction: Some(setup.lugre), extra: () };
    let settings = |friction_solver| Settings { friction_solver, ..setup.settings };
    let newton = run_case(&model, &setup, settings(FrictionSolver::Newton), true);
    let fixed = run_case(&model, &setup, settings(FrictionSolver::FixedPoint), true);
    let (a, b) = (newton.outcome.unwrap(), fixed.outcome.unwrap());
    let apart = rel_diff(&[a.q, a.qd, a.z].concat(), &[b.q, b.qd, b.z].concat());
    eprintln!("Newton vs fixed point: end states {apart:.1e} apart");
    assert!(apart < 1e-9, "{a:?} vs {b:?}");
    assert_eq!((newton.max_friction_iterations, fixed.max_friction_iterations), (2, 7));
    assert_eq!((newton.friction_fallbacks, fixed.friction_fallbacks), (0, 0));
    let mut iterations = (0, 0);
    for x in newton.recorder.samples.iter().step_by(250) {
        let s = State { t: x.t, q: x.q, qd: x.qd, z: x.z };
        let eval = |solver| Simulation::<4, 2>::new(settings(solver)).evaluate(&with, &s).unwrap();
        let (n, f) = (eval(FrictionSolver::Newton), eval(FrictionSolver::FixedPoint));
        assert!(rel_diff(&n.qdd, &f.qdd) < 1e-10, "t = {}: {:?} vs {:?}", x.t, n.qdd, f.qdd);
        assert!(rel_diff(&n.normal_force, &f.normal_force) < 1e-10, "t = {}", x.t);
        assert!(rel_diff(&n.friction, &f.friction) < 1e-10, "t = {}", x.t);
        // At rest (t = 0) there is no friction: Newton stops at its first iteration (its step is
        // zero, and certified), the fixed point at its second.
        assert!(n.friction_iterations <= f.friction_iterations, "t = {}", x.t);
        iterations = (iterations.0 + n.friction_iterations, iterations.1 + f.friction_iterations);
    }
    eprintln!("iterations from a cold start, Newton vs fixed point: {iterations:?}");
    // 109 against 273 when written (149 before Newton skipped its confirming evaluations):
    // Newton takes under 45 % of the fixed point's iterations.
    assert!(20 * iterations.0 < 9 * iterations.1, "{iterations:?}");
}

/// A stage runs one of two copies, for the x86-64 baseline or, where the processor has it, for
/// AVX2 (`Simulation::stage`): both compute the same bits at states of the paper's run, with and
/// without friction, for the projected form with each friction solver and for the multiplier
/// form (whose friction loop is always the fixed point), in sequence (so that the warm starts
/// the copies leave are compared too). Where the processor lacks AVX2 both sides are the baseline
/// copy and the test can only pass.
#[test]
fn the_stages_avx2_copy_computes_the_baseline_copys_bits() {
    eprintln!("AVX2 here: {}", gpme::runtime::cpu::avx2());
    let model = paper_4link::Model::default();
    let setup = paper_setup().unwrap();
    let run = run_case(&model, &setup, setup.settings, true);
    let states: Vec<_> =
        run.recorder.samples.iter().step_by(20).map(|x| State { t: x.t, q: x.q, qd: x.qd, z: x.z }).collect();
    for friction in [Some(setup.lugre), None] {
        let problem = Problem { model: &model, drives: setup.drives, friction, extra: () };
        for (form, friction_solver) in [
            (Form::Projected, FrictionSolver::Newton),
            (Form::Projected, FrictionSolver::FixedPoint),
            (Form::Multipliers, FrictionSolver::Newton),
        ] {
            let settings = Settings { form, friction_solver, ..setup.settings };
            let (mut chosen, mut baseline) = (Simulation::<4, 2>::new(settings), Simulation::<4, 2>::new(settings));
            for s in &states {
                let (a, b) = (chosen.stage(&problem, s).unwrap(), baseline.stage_baseline(&problem, s).unwrap());
                assert_eq!(format!("{a:?}"), format!("{b:?}"), "stage at t = {}, {settings:?}", s.t);
                let (a, b) = (chosen.evaluate(&problem, s).unwrap(), baseline.evaluate_baseline(&problem, s).unwrap());
                assert_eq!(format!("{a:?}"), format!("{b:?}"), "evaluate at t = {}, {settings:?}", s.t);
            }
            assert_eq!(format!("{chosen:?}"), format!("{baseline:?}"));
        }
    }
}

gpme::gpme_model! {
    /// One slider with no gravity, for the damper regression.
    pub mod slider {
        gravity: [0, 0, 0];
        coordinates { x }
        link prismatic { theta: 0 deg, d: x, a: 0, alpha: 0 deg, mass: 2.0 }
    }
}

/// Eq. (12) uses Q only: a viscous damper decays at c/m, not 2c/m (the printed extra term
/// `qd dQ/dqd` would double it).
#[test]
fn one_joint_viscous_damper_decays_at_c_over_m() {
    let model = slider::Model::default();
    let c = 3.0;
    let problem = Problem {
        model: &model,
        drives: [Drive::Spring { stiffness: 0.0, damping: c, target: Profile::Constant(0.0) }],
        friction: None,
        extra: (),
    };
    let start = State { t: 0.0, q: [0.0], qd: [1.0], z: [0.0] };
    let end = Simulation::<1, 0>::new(Settings { h: 1e-3, t_end: 1.0, ..Settings::default() })
        .run(&problem, start, &mut ())
        .unwrap();
    let rate = -end.qd[0].ln();
    assert!((rate - c / 2.0).abs() < 1e-9, "decay rate {rate}, c/m = {}", c / 2.0);
}

#[test]
fn user_forces_enter_as_q() {
    let model = slider::Model::default();
    let push = |_t: f64, _q: &[f64; 1], _qd: &[f64; 1], out: &mut [f64; 1]| out[0] += 4.0;
    let problem = Problem { model: &model, drives: [Drive::Constant(2.0)], friction: None, extra: push };
    let end = Simulation::<1, 0>::new(Settings { h: 1e-2, t_end: 1.0, ..Settings::default() })
        .run(&problem, State { t: 0.0, q: [0.0], qd: [0.0], z: [0.0] }, &mut ())
        .unwrap();
    // (2 + 4) N on 2 kg for 1 s: x = 1.5 m, v = 3 m/s.
    assert!((end.q[0] - 1.5).abs() < 1e-12 && (end.qd[0] - 3.0).abs() < 1e-12, "{end:?}");
}

#[test]
fn bad_settings_are_an_error() {
    let model = slider::Model::default();
    let problem = Problem { model: &model, drives: [Drive::None], friction: None, extra: () };
    let s = State { t: 0.0, q: [0.0], qd: [0.0], z: [0.0] };
    for h in [0.0, -1.0, f64::NAN] {
        let r = Simulation::<1, 0>::new(Settings { h, ..Settings::default() }).run(&problem, s, &mut ());
        assert_eq!(r, Err(SimError::BadSettings));
    }
}

/// The same study on the numeric path gives the same motion.
#[test]
fn numeric_path_run_matches_generated_run() {
    let setup = paper_setup().unwrap();
    let settings = Settings { t_end: 0.1, ..setup.settings };
    let g = run_case(&paper_4link::Model::default(), &setup, settings, true);
    let n = run_case(&gpme_cli::study::numeric_paper_model().unwrap(), &setup, settings, true);
    let (a, b) = (g.outcome.unwrap(), n.outcome.unwrap());
    let d = rel_diff(&a.q, &b.q).max(rel_diff(&a.qd, &b.qd));
    eprintln!("generated vs numeric run, q and qd at 0.1 s: {d:.2e}");
    assert!(d < 1e-9, "{a:?} vs {b:?}");
}

/// A viscous damper `Q_2 = -c psi2_dot` on `psi2`, a dependent coordinate of `paper_4link`, can act
/// only through `D'` in eq. (12). The constraints are scleronomic, so the constraint forces do no
/// work and the power balance is `dE/dt = -c psi2_dot^2`: the energy lost over the run must equal
/// the damper's dissipation, which it would not if the damper were dropped (no loss) or counted
/// twice (as the printed `qd_j dQ_j/dqd_i` term would).
#[test]
fn damper_on_a_dependent_coordinate_dissipates_through_d_transpose() {
    let model = paper_4link::Model::default();
    let c = 0.5;
    let mut drives = [Drive::None; 4];
    drives[1] = Drive::Spring { stiffness: 0.0, damping: c, target: Profile::Constant(0.0) };
    let problem = Problem { model: &model, drives, friction: None, extra: () };
    let mut rec = VecRecorder::default();
    let settings = Settings { h: 1e-4, t_end: 1.0, ..Settings::default() };
    Simulation::new(settings).run(&problem, moving_start(&model), &mut rec).unwrap();
    let e = |x: &gpme::runtime::Sample<4, 2>| x.kinetic_energy + x.potential_energy;
    let s = &rec.samples;
    // Trapezoidal rule on -c psi2_dot^2, computed here from the recorded velocities only.
    let mut dissipated = 0.0;
    for w in s.windows(2) {
        dissipated += 0.5 * c * (w[0].qd[1].powi(2) + w[1].qd[1].powi(2)) * (w[1].t - w[0].t);
    }
    let lost = e(&s[0]) - e(&s[s.len() - 1]);
    eprintln!("damper on psi2: energy lost {lost:.9} J, dissipated {dissipated:.9} J, E0 {:.6} J", e(&s[0]));
    assert!(dissipated > 0.05 * s[0].kinetic_energy, "the damper hardly acted: {dissipated} J");
    assert!((lost - dissipated).abs() < 1e-6 * dissipated, "lost {lost} J, dissipated {dissipated} J");
    // And at every sample, the applied power is the damper's alone.
    for x in s {
        let power: f64 = (0..4).map(|j| x.applied[j] * x.qd[j]).sum();
        assert!((power + c * x.qd[1] * x.qd[1]).abs() < 1e-12 * (1.0 + power.abs()));
    }
}
