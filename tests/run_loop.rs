//! The run loop's contract: where a run ends, and what it does when a sample cannot be built.

use gpme::runtime::gpme::GpmeError;
use gpme::runtime::{
    Drive, Model, ModelInfo, PointKinematics, Problem, Settings, SimError, Simulation, State, Terms, UnknownParam,
    VecRecorder, Wrench,
};
use gpme_cli::study::paper_setup;
use gpme_models::paper_4link;

gpme::gpme_model! {
    /// One slider with no gravity.
    pub mod slider {
        gravity: [0, 0, 0];
        coordinates { x }
        link prismatic { theta: 0 deg, d: x, a: 0, alpha: 0 deg, mass: 2.0 }
    }
}

/// 4 N on 2 kg from rest: `x = t^2`, which RK4 integrates exactly, so every step's length shows
/// in the end state.
fn push_run(h: f64, t_end: f64) -> (Result<State<1>, SimError<1>>, VecRecorder<1, 0>, usize) {
    let model = slider::Model::default();
    let problem = Problem { model: &model, drives: [Drive::Constant(4.0)], friction: None, extra: () };
    let mut sim = Simulation::<1, 0>::new(Settings { h, t_end, ..Settings::default() });
    let mut rec = VecRecorder::default();
    let end = sim.run(&problem, State { t: 0.0, q: [0.0], qd: [0.0], z: [0.0] }, &mut rec);
    (end, rec, sim.steps)
}

#[test]
fn t_end_between_steps_shortens_the_last_step() {
    let h = 0.1;
    let (end, rec, steps) = push_run(h, 1.5 * h);
    let end = end.unwrap();
    assert_eq!(end.t, 1.5 * h);
    assert_eq!(steps, 2);
    let times: Vec<f64> = rec.samples.iter().map(|s| s.t).collect();
    assert_eq!(times, [0.0, h, 1.5 * h]);
    // x = t^2, v = 2 t at exactly t_end: the last step was h / 2 long.
    let t = 1.5 * h;
    assert!((end.q[0] - t * t).abs() < 1e-15 && (end.qd[0] - 2.0 * t).abs() < 1e-15, "{end:?}");
    assert_eq!(rec.samples.last().unwrap().q, end.q);
}

#[test]
fn t_end_a_multiple_of_h_up_to_round_off_takes_no_extra_step() {
    // 0.3 / 0.1 and 0.7 / 1e-3 fall just below a whole number in floating point, 2.7 / 0.3 just
    // above it (9.000000000000002, where a sliver of a tenth step would follow).
    for (h, t_end, n) in [(1e-4, 1.0, 10_000), (0.1, 0.3, 3), (1e-3, 0.7, 700), (0.3, 2.7, 9)] {
        let (end, rec, steps) = push_run(h, t_end);
        let end = end.unwrap();
        assert_eq!(steps, n, "h = {h}, t_end = {t_end}");
        assert_eq!(rec.samples.len(), n + 1);
        assert_eq!(end.t, t_end);
        assert!((end.q[0] - t_end * t_end).abs() < 1e-12, "{end:?}");
        for (k, s) in rec.samples.iter().enumerate().take(n) {
            assert_eq!(s.t, k as f64 * h, "sample {k}");
        }
    }
    // Zero duration: only the initial sample.
    let (end, rec, steps) = push_run(0.1, 0.0);
    assert_eq!((end.unwrap().t, rec.samples.len(), steps), (0.0, 1, 0));
}

/// `paper_4link` with its second constraint replaced by `Phi_0 + eps Phi_1`: the same manifold
/// and the same motion, but rows of `A` within `eps` of dependent. Eq. (12) still solves
/// (conditioning about `1 / eps`), the multipliers' `A A'` (about `1 / eps^2`) does not.
struct Combined {
    inner: paper_4link::Model,
    eps: f64,
}

impl Combined {
    fn mix<const K: usize>(&self, rows: &mut [[f64; K]; 2]) {
        for c in 0..K {
            rows[1][c] = rows[0][c] + self.eps * rows[1][c];
        }
    }
    fn mix1(&self, v: &mut [f64; 2]) {
        v[1] = v[0] + self.eps * v[1];
    }
}

impl Model<4, 2> for Combined {
    fn info(&self) -> &'static ModelInfo {
        self.inner.info()
    }
    fn set_param(&mut self, name: &str, value: f64) -> Result<(), UnknownParam> {
        self.inner.set_param(name, value)
    }
    fn param(&self, name: &str) -> Option<f64> {
        self.inner.param(name)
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
        self.inner.terms(q, qd, t, out);
        self.mix(&mut out.a);
        self.mix1(&mut out.b);
    }
    fn constraints(&self, q: &[f64; 4], t: f64, out: &mut [f64; 2]) {
        self.inner.constraints(q, t, out);
        self.mix1(out);
    }
    fn constraint_jacobian(&self, q: &[f64; 4], t: f64, a: &mut [[f64; 4]; 2], phi_t: &mut [f64; 2]) {
        self.inner.constraint_jacobian(q, t, a, phi_t);
        self.mix(a);
        self.mix1(phi_t);
    }
    fn constraint_bias(&self, q: &[f64; 4], qd: &[f64; 4], t: f64, b: &mut [f64; 2]) {
        self.inner.constraint_bias(q, qd, t, b);
        self.mix1(b);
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

/// A sample never carries NaN multipliers: where `A A'` is singular the run stops with
/// `Singular` at that sample, and nothing is recorded there.
#[test]
fn a_singular_multiplier_solve_stops_the_run_instead_of_recording_nan() {
    let setup = paper_setup().unwrap();
    let run = |eps: f64| {
        let model = Combined { inner: paper_4link::Model::default(), eps };
        let problem = Problem { model: &model, drives: setup.drives, friction: None, extra: () };
        let mut rec = VecRecorder::default();
        let settings = Settings { t_end: 0.01, ..setup.settings };
        let out = Simulation::<4, 2>::new(settings).run(&problem, setup.initial, &mut rec);
        (out, rec)
    };
    // Control: a well-conditioned combination runs, with finite multipliers.
    let (ok, rec) = run(1.0);
    ok.unwrap();
    assert!(rec.samples.iter().all(|s| s.lambda.iter().all(|l| l.is_finite())));
    // eps = 1e-7: eq. (12) solves, A A' does not.
    let (err, rec) = run(1e-7);
    match err {
        Err(SimError::Singular { t, stage_t, reason: GpmeError::SingularMultipliers, last }) => {
            assert_eq!((t, stage_t), (0.0, 0.0));
            assert_eq!(last, setup.initial);
        }
        other => panic!("expected a singular multiplier solve, got {other:?}"),
    }
    assert!(rec.samples.is_empty(), "a sample was recorded: lambda {:?}", rec.samples[0].lambda);
}

/// A recorder that reads no samples is handed none, and the run it sees is the same run: the
/// samples' extra work (multipliers, powers, energies) feeds nothing back.
#[test]
fn a_recorder_that_wants_no_samples_gets_none_and_the_same_run() {
    struct Counting(usize, bool);
    impl gpme::runtime::Recorder<4, 2> for Counting {
        fn record(&mut self, _: &dyn Model<4, 2>, _: &gpme::runtime::Sample<4, 2>) {
            self.0 += 1;
        }
        fn wants_samples(&self) -> bool {
            self.1
        }
    }
    let setup = paper_setup().unwrap();
    let model = paper_4link::Model::default();
    let problem = Problem { model: &model, drives: setup.drives, friction: Some(setup.lugre), extra: () };
    let settings = Settings { t_end: 0.01, ..setup.settings };
    let run = |wants: bool| {
        let mut rec = Counting(0, wants);
        let end = Simulation::<4, 2>::new(settings).run(&problem, setup.initial, &mut rec).unwrap();
        (end, rec.0)
    };
    let (with, recorded) = run(true);
    let (without, none) = run(false);
    assert_eq!((recorded, none), (101, 0));
    assert_eq!(with, without);
}

/// A run tells its recorder once, before the first sample, how many it will record (a whole
/// number of steps, a shortened last step, no step at all), and a `VecRecorder` takes exactly that
/// much room: 101 samples, where doubling would leave room for 128. Its point motion is one
/// series a point, sample by sample.
#[test]
fn a_run_reserves_its_samples_once_and_the_recorder_sizes_to_them() {
    #[derive(Default)]
    struct Told(Vec<(usize, usize)>, usize);
    impl gpme::runtime::Recorder<4, 2> for Told {
        fn record(&mut self, _: &dyn Model<4, 2>, _: &gpme::runtime::Sample<4, 2>) {
            self.1 += 1;
        }
        fn reserve(&mut self, _: &dyn Model<4, 2>, samples: usize) {
            self.0.push((self.1, samples));
        }
    }
    let setup = paper_setup().unwrap();
    let model = paper_4link::Model::default();
    let problem = Problem { model: &model, drives: setup.drives, friction: Some(setup.lugre), extra: () };
    let (t0, h) = (setup.initial.t, setup.settings.h);
    for (t_end, samples) in [(t0 + 100.0 * h, 101), (t0 + 100.5 * h, 102), (t0, 1)] {
        let mut told = Told::default();
        Simulation::<4, 2>::new(Settings { t_end, ..setup.settings }).run(&problem, setup.initial, &mut told).unwrap();
        assert_eq!((told.0, told.1), (vec![(0, samples)], samples), "t_end = {t_end}");
    }
    let settings = Settings { t_end: t0 + 100.0 * h, ..setup.settings };
    let mut rec = VecRecorder::default();
    Simulation::<4, 2>::new(settings).run(&problem, setup.initial, &mut rec).unwrap();
    assert_eq!((rec.samples.len(), rec.samples.capacity()), (101, 101));
    assert_eq!(rec.point_series.len(), model.info().points.len());
    for (k, series) in rec.point_series.iter().enumerate() {
        assert_eq!((series.len(), series.capacity()), (101, 101));
        for (i, p) in series.iter().enumerate() {
            assert_eq!(*p, rec.samples[i].point(&model, k));
        }
    }
}

/// What an RK4 stage computes (`Simulation::stage`) is what `evaluate` computes, bit for bit (the
/// sign of a zero included), with the same statistics and the same warm start left for the next
/// stage: with friction, and without, where `stage` runs a copy of its own and `evaluate` the
/// friction copy's frictionless arm.
#[test]
fn a_stage_is_the_integrated_part_of_the_right_hand_side() {
    let setup = paper_setup().unwrap();
    let model = paper_4link::Model::default();
    for friction in [Some(setup.lugre), None] {
        let problem = Problem { model: &model, drives: setup.drives, friction, extra: () };
        let settings = Settings { t_end: 0.01, ..setup.settings };
        let mut rec = VecRecorder::default();
        Simulation::<4, 2>::new(settings).run(&problem, setup.initial, &mut rec).unwrap();
        let (mut lean, mut full) = (Simulation::<4, 2>::new(settings), Simulation::<4, 2>::new(settings));
        for x in &rec.samples {
            let s = State { t: x.t, q: x.q, qd: x.qd, z: x.z };
            let a = lean.stage(&problem, &s).unwrap();
            let b = full.evaluate(&problem, &s).unwrap();
            assert_eq!(format!("{a:?}"), format!("{:?}", b.stage()), "at t = {}, friction {}", s.t, friction.is_some());
        }
        assert_eq!(lean.friction_iterations > 0, friction.is_some());
        assert_eq!(
            (lean.stages, lean.friction_iterations, lean.max_friction_iterations),
            (full.stages, full.friction_iterations, full.max_friction_iterations)
        );
    }
}

/// A generated model's `split()` (a constant in the expansion, which `gpme-gen`'s
/// `the_split_is_emitted_as_a_constant` checks) is the split `INFO` declares.
#[test]
fn a_generated_split_is_the_declared_one() {
    fn check<const N: usize, const M: usize>(model: &impl Model<N, M>) {
        let info = model.info();
        let declared = gpme::runtime::fixed_split(info.independent, info.dependent);
        assert!(declared.is_some(), "{}", info.name);
        assert_eq!(model.split(), declared, "{}", info.name);
    }
    check(&paper_4link::Model::default());
    check(&gpme_models::paper_4link_timed::Model::default());
    check(&gpme_models::puma560_circle::Model::default());
    check(&gpme_models::planar_2r_line::Model::default());
    check(&slider::Model::default());
}
