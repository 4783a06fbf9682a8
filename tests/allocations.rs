//! The step loop, a controller tick and a tick of every tracking law allocate nothing: a
//! counting global allocator around them.
// A global allocator can only be written with `unsafe`; it only forwards to `System`.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use gpme::runtime::{Problem, Settings, Simulation};
use gpme_cli::study::paper_setup;
use gpme_models::paper_4link;

struct Counting;

thread_local! {
    // Per thread: the test harness runs tests (and itself) on other threads at the same time.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn no_allocation_inside_the_step_loop() {
    let model = paper_4link::Model::default();
    let setup = paper_setup().unwrap();
    let problem = Problem { model: &model, drives: setup.drives, friction: Some(setup.lugre), extra: () };
    let mut sim = Simulation::<4, 2>::new(Settings { t_end: 0.1, ..setup.settings });
    let before = allocations();
    let end = sim.run(&problem, setup.initial, &mut ());
    let after = allocations();
    assert!(end.is_ok());
    assert_eq!(sim.steps, 1000);
    assert_eq!(after - before, 0, "{} allocations in 1000 steps", after - before);
}

#[test]
fn no_allocation_in_a_controller_tick() {
    use gpme::{Model, Terms};
    let model = gpme_models::puma560::Model::default();
    let mut terms = Terms::<6, 0>::default();
    let (mut q, qd) = ([0.1; 6], [0.2; 6]);
    let before = allocations();
    for k in 0..1000 {
        q[k % 6] += 1e-3;
        model.terms(&q, &qd, 0.0, &mut terms);
        let mut w = [gpme::Wrench::default(); 6];
        model.joint_wrenches(&q, &qd, &[0.0; 6], &mut w);
        std::hint::black_box((&terms, &w));
    }
    assert_eq!(allocations() - before, 0);
}

/// A tick of every tracking law (`gpme::runtime::control`) allocates nothing: the reference's
/// samples are built before, the tick only reads them.
#[test]
fn no_allocation_in_a_tick_of_any_tracking_law() {
    use gpme::runtime::control::{
        ComputedTorque, Controller, FeedForwardPd, Gains, OpenLoop, ReferencePoint, Sampled, SlotineLi,
    };
    let model = gpme_models::puma560::Model::default();
    let samples: Vec<ReferencePoint<6>> = (0..1001)
        .map(|k| {
            let t = k as f64 * 1e-3;
            ReferencePoint { t, q: [0.3 * t; 6], qd: [0.3; 6], qdd: [0.0; 6], tau: [1.0; 6] }
        })
        .collect();
    let reference = Sampled::new(&samples).unwrap();
    let gains = Gains::<6>::uniform(5.0, 1.0);
    let laws: [&dyn Controller<6>; 4] = [
        &OpenLoop { reference },
        &FeedForwardPd::new(reference, &gains, &model),
        &ComputedTorque::new(&model, reference, &gains),
        &SlotineLi::new(&model, reference, &gains).unwrap(),
    ];
    for law in laws {
        let before = allocations();
        for k in 0..1000 {
            let t = k as f64 * 1e-3 + 3e-4;
            std::hint::black_box(law.torque(t, &[0.3 * t + 1e-3; 6], &[0.29; 6]));
        }
        assert_eq!(allocations() - before, 0);
    }
}
