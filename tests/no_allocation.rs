//! The event loop does not allocate: a long run with events allocates nothing once started.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use relief_valve::model::{PRESSURE, ReliefValve, State, ValveParams};
use relief_valve::sim::{Crossing, Section, SimOptions, Simulator};
use relief_valve::solver::Method;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Only the test's own thread is counted: the test harness's main thread allocates now and
    /// then while a test runs (measured: 4 allocations in about half of the runs that took over
    /// 0.15 s on a loaded machine), which is not the simulator's doing.
    static COUNTED: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTED.try_with(Cell::get).unwrap_or(false) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn advancing_allocates_nothing() {
    // Every method, without and with a Poincaré section (located on the Taylor polynomial by
    // root isolation, on the Runge–Kutta dense output by bracketing).
    let section = Section {
        component: PRESSURE,
        value: 9.8,
        direction: Crossing::Falling,
    };
    for (method, section) in Method::ALL
        .into_iter()
        .flat_map(|m| [(m, None), (m, Some(section))])
    {
        let params = ValveParams::default();
        let options = SimOptions {
            method,
            section,
            ..SimOptions::default()
        };
        let start = State::<3>::from(params.release_state());
        let mut sim =
            Simulator::new(ReliefValve::new(params).unwrap(), 0.0, start, options).unwrap();
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        COUNTED.set(true);
        for k in 1..=1000 {
            sim.advance_to(f64::from(k) * 0.02, &mut ()).unwrap();
        }
        COUNTED.set(false);
        let after = ALLOCATIONS.load(Ordering::Relaxed);
        assert!(sim.counts().impacts > 100 && sim.counts().bypasses >= 5);
        assert_eq!(
            after - before,
            0,
            "{method}, section {section:?}: {} allocations",
            after - before
        );
    }
}
