//! Order-preserving parallel map: rayon's pool natively, a plain loop in wasm (the worker is
//! single-threaded). Results come back in input order, so callers that reduce them serially get
//! the same bits whatever the thread count.

/// `items.map(f)` (#I results, in order).
#[cfg(not(target_arch = "wasm32"))]
pub fn map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync + Send) -> Vec<R> {
    use rayon::prelude::*;
    items.par_iter().map(f).collect()
}

/// `items.map(f)` (#I results, in order).
#[cfg(target_arch = "wasm32")]
pub fn map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync + Send) -> Vec<R> {
    items.iter().map(f).collect()
}
