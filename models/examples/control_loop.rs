//! The generated dynamics inside a fixed-rate control loop: computed-torque tracking of a joint
//! trajectory on the Puma 560 at 1 kHz, with the plant integrated by the same generated model.
//!
//! Nothing in the loop allocates: every call writes into arrays on the stack, which is what an
//! embedded controller needs (the generated code also builds under `no_std`).
//!
//! `cargo run --release -p gpme-models --example control_loop`

use gpme::runtime::{Drive, Problem, Simulation, State};
use gpme::{Model, Terms};
use gpme_models::puma560;

const RATE_HZ: f64 = 1000.0;

/// Desired joint motion: each joint follows `0.4 sin(omega t + phase)`.
fn reference(t: f64) -> ([f64; 6], [f64; 6], [f64; 6]) {
    let (mut q, mut qd, mut qdd) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    for j in 0..6 {
        let (w, ph) = (1.5 + 0.2 * j as f64, 0.3 * j as f64);
        q[j] = 0.4 * (w * t + ph).sin();
        qd[j] = 0.4 * w * (w * t + ph).cos();
        qdd[j] = -0.4 * w * w * (w * t + ph).sin();
    }
    (q, qd, qdd)
}

fn main() {
    let model = puma560::Model::default();
    let (kp, kd) = (400.0, 40.0);
    let dt = 1.0 / RATE_HZ;
    let (q0, qd0, _) = reference(0.0);
    let mut plant = State { t: 0.0, q: q0, qd: qd0, z: [0.0; 6] };
    let mut terms = Terms::<6, 0>::default();
    let mut worst = 0.0f64;
    for tick in 0..2000 {
        let t = tick as f64 * dt;
        let (qr, qdr, qddr) = reference(t);
        // Controller: tau = M (qdd_ref + Kd e_dot + Kp e) + h + g, from one generated call.
        model.terms(&plant.q, &plant.qd, t, &mut terms);
        let mut a = [0.0; 6];
        for j in 0..6 {
            a[j] = qddr[j] + kd * (qdr[j] - plant.qd[j]) + kp * (qr[j] - plant.q[j]);
        }
        let mut tau = [0.0; 6];
        for i in 0..6 {
            tau[i] = terms.coriolis[i] + terms.gravity[i] + (0..6).map(|j| terms.mass[i][j] * a[j]).sum::<f64>();
        }
        // Plant: the torque held for one period (zero-order hold), integrated by RK4.
        let drives = tau.map(Drive::Constant);
        let problem = Problem { model: &model, drives, friction: None, extra: () };
        let mut sim = Simulation::<6, 0>::new(gpme::runtime::Settings { h: dt / 10.0, ..Default::default() });
        for _ in 0..10 {
            plant = sim.step(&problem, &plant).expect("the Puma's mass matrix is regular").0;
        }
        let err = (0..6).map(|j| (qr[j] - plant.q[j]).abs()).fold(0.0, f64::max);
        if tick > 100 {
            worst = worst.max(err);
        }
    }
    println!("2 s at {RATE_HZ} Hz: largest tracking error after the first 0.1 s {worst:.2e} rad");
    let info = model.info();
    println!("controller cost per tick: M, h and g in {} operations", info.ops_of("terms").map_or(0, |o| o.total()));
}
