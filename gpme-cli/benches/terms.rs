//! One evaluation of M, h, g, A and b, and the paper's whole run: generated code against the
//! numeric path, in one run; and the macro's expansion time for every model.
//!
//! `cargo bench -p gpme-cli --bench terms`

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use gpme::{Model, Terms};
use gpme_cli::rng::Rng;
use gpme_cli::select::numeric_model;

/// `terms` at time `t` (inside a timed model's motion, so the time law is evaluated too).
fn terms<const N: usize, const M: usize>(c: &mut Criterion, name: &str, model: &impl Model<N, M>, t: f64) {
    let numeric = numeric_model(name).unwrap();
    let xs = Rng::new(0x2545_f491_4f6c_dd1d).states::<N>(64);
    let mut g = c.benchmark_group(format!("terms/{name}"));
    g.bench_function("generated", |b| {
        let mut out = Terms::<N, M>::default();
        let mut k = 0;
        b.iter(|| {
            let (q, qd) = &xs[k % xs.len()];
            k += 1;
            model.terms(black_box(q), black_box(qd), black_box(t), &mut out);
            black_box(&out);
        })
    });
    g.bench_function("numeric", |b| {
        let mut k = 0;
        b.iter(|| {
            let (q, qd) = &xs[k % xs.len()];
            k += 1;
            let m = numeric.mass_matrix(black_box(q));
            let h = numeric.coriolis(q, qd);
            let gr = numeric.gravity(q);
            let c = numeric.constraint_terms(q, qd, t);
            black_box((m, h, gr, c));
        })
    });
    g.finish();
}

/// The declaration tokens inside `gpme::gpme_model! { .. }` of a model's source file.
fn declaration(source: &str) -> proc_macro2::TokenStream {
    let file = syn::parse_file(source).unwrap();
    file.items
        .iter()
        .find_map(|i| match i {
            syn::Item::Macro(m) => Some(m.mac.tokens.clone()),
            _ => None,
        })
        .unwrap()
}

fn expansion(c: &mut Criterion) {
    let sources = [
        ("paper_4link", include_str!("../../models/src/robots/paper_4link.rs")),
        ("puma560", include_str!("../../models/src/robots/puma560.rs")),
        ("planar_2r", include_str!("../../models/src/robots/planar_2r.rs")),
        ("panda", include_str!("../../models/src/robots/panda.rs")),
    ];
    let mut g = c.benchmark_group("expand");
    g.sample_size(10);
    for (name, src) in sources {
        let tokens = declaration(src);
        g.bench_function(name, |b| b.iter(|| black_box(gpme_gen::expand(tokens.clone()))));
    }
    g.finish();
}

/// The paper's run (1 s, h = 1e-4, friction on), generated and numeric, side by side; and the
/// generated run recording every sample.
fn paper_run(c: &mut Criterion) {
    use gpme_cli::study::{numeric_paper_model, paper_setup, run_case};
    let setup = paper_setup().unwrap();
    let generated = gpme_models::paper_4link::Model::default();
    let numeric = numeric_paper_model().unwrap();
    let problem = |friction| gpme::runtime::Problem { model: &generated, drives: setup.drives, friction, extra: () };
    let mut g = c.benchmark_group("paper_run");
    g.sample_size(10);
    g.bench_function("generated", |b| {
        b.iter(|| {
            let mut sim = gpme::runtime::Simulation::<4, 2>::new(setup.settings);
            black_box(sim.run(&problem(Some(setup.lugre)), setup.initial, &mut ()).unwrap())
        })
    });
    g.bench_function("generated_recorded", |b| {
        b.iter(|| black_box(run_case(&generated, &setup, setup.settings, true)))
    });
    g.bench_function("numeric", |b| {
        b.iter(|| {
            let p = gpme::runtime::Problem {
                model: &numeric,
                drives: setup.drives,
                friction: Some(setup.lugre),
                extra: (),
            };
            let mut sim = gpme::runtime::Simulation::<4, 2>::new(setup.settings);
            black_box(sim.run(&p, setup.initial, &mut ()).unwrap())
        })
    });
    g.finish();
}

/// One right-hand side of eq. (12) as integration computes it (`Simulation::stage`) on the states of the paper's run (its
/// first 2 000 steps with friction, in order, so the friction loop starts warm as at a step's
/// first stage), without and with friction: what `gpme bench` reports as `stage_ns` and
/// `stage_friction_ns`.
fn stage(c: &mut Criterion) {
    use gpme::runtime::{Problem, Settings, Simulation, State, VecRecorder};
    use gpme_cli::study::paper_setup;
    let setup = paper_setup().unwrap();
    let model = gpme_models::paper_4link::Model::default();
    let settings = Settings { t_end: 0.2, ..setup.settings };
    let with = Problem { model: &model, drives: setup.drives, friction: Some(setup.lugre), extra: () };
    let mut rec = VecRecorder::default();
    Simulation::<4, 2>::new(settings).run(&with, setup.initial, &mut rec).unwrap();
    let states: Vec<State<4>> = rec.samples.iter().map(|x| State { t: x.t, q: x.q, qd: x.qd, z: x.z }).collect();
    let mut g = c.benchmark_group("stage/paper_4link");
    for (name, friction) in [("no_friction", None), ("friction", Some(setup.lugre))] {
        let p = Problem { friction, ..with };
        g.bench_function(name, |b| {
            let mut sim = Simulation::<4, 2>::new(settings);
            let mut k = 0;
            b.iter(|| {
                let x = &states[k % states.len()];
                k += 1;
                black_box(sim.stage(&p, black_box(x)).unwrap())
            })
        });
    }
    g.finish();
}

/// One tick of every tracking law on the generated model, and computed torque on the numeric
/// path (`gpme track`'s laws; a straight-line reference sampled every 1 ms).
fn ticks<const N: usize, const M: usize>(
    c: &mut Criterion,
    name: &str,
    model: &impl Model<N, M>,
    info: &'static gpme::runtime::ModelInfo,
) {
    use gpme::runtime::control::{
        ComputedTorque, Controller, FeedForwardPd, Gains, OpenLoop, ReferencePoint, Sampled, SlotineLi,
    };
    let numeric = gpme::runtime::numeric::Fixed::<N, M>::new(numeric_model(name).unwrap(), info).unwrap();
    let samples: Vec<ReferencePoint<N>> = (0..1001)
        .map(|k| {
            let t = k as f64 * 1e-3;
            ReferencePoint { t, q: [0.3 * t; N], qd: [0.3; N], qdd: [0.0; N], tau: [1.0; N] }
        })
        .collect();
    let reference = Sampled::new(&samples).unwrap();
    let gains = Gains::<N>::uniform(5.0, 1.0);
    let ff = FeedForwardPd::new(reference, &gains, model);
    let ct = ComputedTorque::new(model, reference, &gains);
    let sl = SlotineLi::new(model, reference, &gains).unwrap();
    let ct_numeric = ComputedTorque::new(&numeric, reference, &gains);
    let laws: [(&str, &dyn Controller<N>); 5] = [
        ("open_loop", &OpenLoop { reference }),
        ("ff_pd", &ff),
        ("computed_torque", &ct),
        ("slotine_li", &sl),
        ("computed_torque_numeric", &ct_numeric),
    ];
    let mut g = c.benchmark_group(format!("tick/{name}"));
    for (law, controller) in laws {
        g.bench_function(law, |b| {
            let mut k = 0;
            b.iter(|| {
                let t = (k % 1000) as f64 * 1e-3 + 3e-4;
                k += 1;
                black_box(controller.torque(black_box(t), &[0.3 * t + 1e-3; N], &[0.29; N]))
            })
        });
    }
    g.finish();
}

fn all(c: &mut Criterion) {
    ticks(c, "paper_4link", &gpme_models::paper_4link::Model::default(), &gpme_models::paper_4link::INFO);
    ticks(c, "puma560_circle", &gpme_models::puma560_circle::Model::default(), &gpme_models::puma560_circle::INFO);
    stage(c);
    terms(c, "paper_4link", &gpme_models::paper_4link::Model::default(), 0.0);
    terms(c, "puma560", &gpme_models::puma560::Model::default(), 0.0);
    terms(c, "paper_4link_timed", &gpme_models::paper_4link_timed::Model::default(), 0.37);
    terms(c, "puma560_line", &gpme_models::puma560_line::Model::default(), 0.37);
    terms(c, "puma560_circle", &gpme_models::puma560_circle::Model::default(), 0.37);
    terms(c, "planar_2r_line", &gpme_models::planar_2r_line::Model::default(), 0.37);
    expansion(c);
    paper_run(c);
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(std::time::Duration::from_secs(1))
        .measurement_time(std::time::Duration::from_secs(3));
    targets = all
}
criterion_main!(benches);
