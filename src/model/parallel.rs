//! Work shared among threads: a pool that maps `0..n` to results in index
//! order. Natively a pool of more than one thread runs on rayon; the wasm
//! build has no threads, and a pool of one runs on the caller's thread.
//!
//! The contract every parallel computation of the model builds on: the
//! results come back in index order and each is computed by the same code
//! whichever thread runs it, so a caller that combines them in that order
//! gets the serial answer bit for bit, for any number of threads.

/// A pool of threads (see the module docs).
pub(crate) struct Pool {
    #[cfg(not(target_arch = "wasm32"))]
    inner: Option<rayon::ThreadPool>,
}

impl Pool {
    /// A pool of `threads` threads (0 and 1: the caller's thread only; so
    /// is the wasm build, and a native build whose threads cannot start).
    pub(crate) fn new(threads: usize) -> Pool {
        #[cfg(not(target_arch = "wasm32"))]
        {
            let inner = (threads > 1).then(|| rayon::ThreadPoolBuilder::new().num_threads(threads).build().ok());
            Pool { inner: inner.flatten() }
        }
        #[cfg(target_arch = "wasm32")]
        {
            let _ = threads;
            Pool {}
        }
    }

    /// True when the pool runs everything on the caller's thread.
    pub(crate) fn is_serial(&self) -> bool {
        #[cfg(not(target_arch = "wasm32"))]
        {
            self.inner.is_none()
        }
        #[cfg(target_arch = "wasm32")]
        {
            true
        }
    }

    /// `f(0)`, …, `f(n − 1)`, in that order, on the pool's threads.
    pub(crate) fn map<R: Send>(&self, n: usize, f: &(dyn Fn(usize) -> R + Sync)) -> Vec<R> {
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(p) = &self.inner {
            use rayon::prelude::*;
            return p.install(|| (0..n).into_par_iter().map(f).collect());
        }
        (0..n).map(f).collect()
    }
}
