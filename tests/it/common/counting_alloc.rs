//! A counting global allocator for the allocation tests: it forwards to `System` and counts
//! every `alloc` and `realloc`; `tests/it/main.rs` and `tests/closed_loop/main.rs` declare it
//! their binary's global allocator.
//! Counts are per thread, so the other tests and the harness's own threads (which allocate
//! while a test runs) never leak into a count.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// The counting allocator.
pub struct Counting;

thread_local! {
    /// Allocations so far on this thread (const-initialised: touching it never allocates).
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn bump() {
    // `try_with`: during thread teardown the slot may be gone; such allocations are not ours.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: forwards to `System`, only counting calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        bump();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        bump();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Allocations so far on the calling thread.
pub fn count() -> usize {
    ALLOCATIONS.with(Cell::get)
}

/// The counter sees a real allocation on this thread (so the allocation tests, which assert a
/// count of zero, could fail).
#[test]
fn the_counter_sees_an_allocation() {
    let before = count();
    let v = std::hint::black_box(vec![1u8; 16]);
    assert!(count() > before && v.len() == 16);
}
