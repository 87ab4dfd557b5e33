//! A global allocator that keeps per-thread counts of heap bytes (allocated minus freed),
//! allocations and frees: each thread's own work is counted, not a test harness's thread
//! beside it. Install it in a binary with
//! `#[global_allocator] static A: LiveMemory = LiveMemory;` (the benchmark and the bounds
//! tests do); without it, [`snapshot`] reads zeros (see [`installed`]).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    static LIVE_BYTES: Cell<i64> = const { Cell::new(0) };
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
    static FREES: Cell<u64> = const { Cell::new(0) };
}

/// Adds to this thread's counts (nothing while its thread-locals are torn down).
fn note(bytes: i64, allocations: u64, frees: u64) {
    let _ = LIVE_BYTES.try_with(|c| c.set(c.get() + bytes));
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + allocations));
    let _ = FREES.try_with(|c| c.set(c.get() + frees));
}

/// Forwards to the system allocator and counts.
#[derive(Debug)]
pub struct LiveMemory;

// SAFETY: every call is forwarded unchanged to the system allocator; the counters are
// thread-local cells with constant initializers, which never allocate.
unsafe impl GlobalAlloc for LiveMemory {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: forwarded with the caller's layout.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            note(layout.size() as i64, 1, 0);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System` with this layout.
        unsafe { System.dealloc(ptr, layout) };
        note(-(layout.size() as i64), 0, 1);
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: forwarded unchanged.
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            // A realloc frees one block and allocates one.
            note(new_size as i64 - layout.size() as i64, 1, 1);
        }
        p
    }
}

/// This thread's counts at one moment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Snapshot {
    pub live_bytes: i64,
    pub allocations: u64,
    pub frees: u64,
}

impl Snapshot {
    /// Live blocks (allocations minus frees).
    pub fn live_blocks(&self) -> i64 {
        self.allocations as i64 - self.frees as i64
    }
}

pub fn snapshot() -> Snapshot {
    Snapshot {
        live_bytes: LIVE_BYTES.with(Cell::get),
        allocations: ALLOCATIONS.with(Cell::get),
        frees: FREES.with(Cell::get),
    }
}

/// Whether [`LiveMemory`] is this binary's global allocator.
pub fn installed() -> bool {
    let before = snapshot().allocations;
    drop(std::hint::black_box(Box::new(1u8)));
    snapshot().allocations > before
}

/// The resident set size of this process [bytes], from `/proc/self/statm` (Linux; `None`
/// elsewhere).
pub fn rss_bytes() -> Option<u64> {
    let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
    let pages: u64 = statm.split_whitespace().nth(1)?.parse().ok()?;
    Some(pages * 4096)
}
