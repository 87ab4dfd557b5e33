//! A global allocator that keeps process-wide counts of live heap bytes, allocations and
//! frees. Install it in a binary with
//! `#[global_allocator] static A: LiveMemory = LiveMemory;` (the benchmark and the bounds
//! tests do); without it, [`snapshot`] reads zeros (see [`installed`]).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicI64, AtomicU64, Ordering::Relaxed};

static LIVE_BYTES: AtomicI64 = AtomicI64::new(0);
static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);
static FREES: AtomicU64 = AtomicU64::new(0);

/// Forwards to the system allocator and counts.
#[derive(Debug)]
pub struct LiveMemory;

// SAFETY: every call is forwarded unchanged to the system allocator; the counters are atomics.
unsafe impl GlobalAlloc for LiveMemory {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: forwarded with the caller's layout.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            LIVE_BYTES.fetch_add(layout.size() as i64, Relaxed);
            ALLOCATIONS.fetch_add(1, Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System` with this layout.
        unsafe { System.dealloc(ptr, layout) };
        LIVE_BYTES.fetch_sub(layout.size() as i64, Relaxed);
        FREES.fetch_add(1, Relaxed);
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: forwarded unchanged.
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            // A realloc frees one block and allocates one.
            LIVE_BYTES.fetch_add(new_size as i64 - layout.size() as i64, Relaxed);
            ALLOCATIONS.fetch_add(1, Relaxed);
            FREES.fetch_add(1, Relaxed);
        }
        p
    }
}

/// The process-wide counts at one moment.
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
    Snapshot { live_bytes: LIVE_BYTES.load(Relaxed), allocations: ALLOCATIONS.load(Relaxed), frees: FREES.load(Relaxed) }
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
