//! `calculate` and `Otg::update` do not allocate: a counting global allocator watches the
//! calling thread while they run.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use traj::{calculate, Input, Limits, Otg, State};

struct Counting;

thread_local! {
    static WATCH: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if WATCH.with(|w| w.get()) {
            COUNT.with(|c| c.set(c.get() + 1));
        }
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations(f: impl FnOnce()) -> usize {
    COUNT.with(|c| c.set(0));
    WATCH.with(|w| w.set(true));
    f();
    WATCH.with(|w| w.set(false));
    COUNT.with(|c| c.get())
}

#[test]
fn calculate_and_update_do_not_allocate() {
    let limits = Limits::new(10.0, 2.0, 4.0).with_min_acceleration(-5.0);
    let inputs = [
        Input::position(State::default(), State::new(100.0, 0.0, 0.0), limits),
        Input::position(
            State::new(0.0, 14.0, 3.0),
            State::new(-5.0, 1.0, 0.5),
            limits,
        ),
        Input::velocity(State::new(0.0, -3.0, 1.0), 7.0, 0.0, limits),
        Input::velocity(State::new(0.0, 12.0, -6.0), 0.0, 0.0, limits),
    ];
    let mut otg = Otg::new(0.01).unwrap();
    let mut sum = 0.0;
    let n = allocations(|| {
        for input in &inputs {
            let t = calculate(input).unwrap();
            sum += t.duration() + t.position_extrema().max;
            let mut step = *input;
            for _ in 0..500 {
                let (_, s) = otg.update(&step).unwrap();
                step.current = s;
            }
        }
    });
    assert!(sum.is_finite());
    assert_eq!(n, 0, "{n} allocations");
}
