//! Time and memory budgets for hostile-input tests: a global allocator that tracks the bytes the
//! current thread holds and its peak, and [`measure`], which runs a closure and reports both.
//!
//! A test binary opts in with `#[global_allocator] static A: PeakAlloc = PeakAlloc;`. Only the
//! calling thread's allocations count (tests run on parallel threads; the readers are serial).
//! Plain std, no crate: the counting is a few lines and needs nothing more.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::time::{Duration, Instant};

thread_local! {
    /// (bytes held now, peak since the last reset) by this thread; `const` so no allocation.
    static HELD: Cell<(isize, isize)> = const { Cell::new((0, 0)) };
}

fn add(delta: isize) {
    let _ = HELD.try_with(|h| {
        let (now, peak) = h.get();
        let now = now + delta;
        h.set((now, peak.max(now)));
    });
}

/// The system allocator, counting per thread.
pub struct PeakAlloc;

unsafe impl GlobalAlloc for PeakAlloc {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(l) };
        if !p.is_null() {
            add(l.size() as isize);
        }
        p
    }
    unsafe fn alloc_zeroed(&self, l: Layout) -> *mut u8 {
        let p = unsafe { System.alloc_zeroed(l) };
        if !p.is_null() {
            add(l.size() as isize);
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) };
        add(-(l.size() as isize));
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, new: usize) -> *mut u8 {
        let q = unsafe { System.realloc(p, l, new) };
        if !q.is_null() {
            add(new as isize - l.size() as isize);
        }
        q
    }
}

/// What one run cost: wall time and the peak of bytes held above what was held at the start.
#[derive(Clone, Copy, Debug)]
pub struct Cost {
    pub time: Duration,
    pub peak_bytes: usize,
}

impl std::fmt::Display for Cost {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:.1} ms, peak {:.2} MB", self.time.as_secs_f64() * 1e3, self.peak_bytes as f64 / 1e6)
    }
}

/// Run `f` and measure it (peak memory counts only with [`PeakAlloc`] installed).
pub fn measure<T>(f: impl FnOnce() -> T) -> (T, Cost) {
    let start = HELD.with(|h| {
        let (now, _) = h.get();
        h.set((now, now));
        now
    });
    let t0 = Instant::now();
    let out = f();
    let time = t0.elapsed();
    let peak = HELD.with(|h| h.get().1);
    (out, Cost { time, peak_bytes: (peak - start).max(0) as usize })
}

#[allow(dead_code)] // not every test binary that includes this file uses it
/// Run `f`, panicking with `what` and the figures when it takes longer than `max_time` or holds
/// more than `max_bytes` at its peak. Returns `f`'s result and the cost.
pub fn within<T>(what: &str, max_time: Duration, max_bytes: usize, f: impl FnOnce() -> T) -> (T, Cost) {
    let (out, c) = measure(f);
    assert!(
        c.time <= max_time && c.peak_bytes <= max_bytes,
        "{what}: {c}; budget {:.0} ms, {:.1} MB",
        max_time.as_secs_f64() * 1e3,
        max_bytes as f64 / 1e6
    );
    (out, c)
}
