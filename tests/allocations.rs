//! The step loop allocates nothing: a counting global allocator around a whole friction run.
// A global allocator can only be written with `unsafe`; it only forwards to `System`.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use gpme::runtime::{Problem, Simulation};
use gpme_models::{paper_4link, study::paper_setup};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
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
    let mut sim = Simulation::<4, 2>::new(gpme::runtime::simulate::Settings { t_end: 0.1, ..setup.settings });
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let end = sim.run(&problem, setup.initial, &mut ());
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert!(end.is_ok());
    assert_eq!(sim.steps, 1000);
    assert_eq!(after - before, 0, "{} allocations in 1000 steps", after - before);
}
