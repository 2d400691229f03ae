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
    inner: Inner,
}

/// Where a native pool runs.
#[cfg(not(target_arch = "wasm32"))]
enum Inner {
    /// On the caller's thread.
    Serial,
    /// On rayon's global pool, whose threads live as long as the process
    /// (when it has the number asked for: starting threads for every
    /// sweep costs a short sweep a tenth of its time).
    Global,
    /// On a pool of its own.
    Own(rayon::ThreadPool),
}

impl Pool {
    /// A pool of `threads` threads (0 and 1: the caller's thread only; so
    /// is the wasm build, and a native build whose threads cannot start).
    pub(crate) fn new(threads: usize) -> Pool {
        #[cfg(not(target_arch = "wasm32"))]
        {
            let inner = if Pool::surely_serial(threads) {
                Inner::Serial
            } else if threads == rayon::current_num_threads() {
                Inner::Global
            } else {
                rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_or(Inner::Serial, Inner::Own)
            };
            Pool { inner }
        }
        #[cfg(target_arch = "wasm32")]
        {
            let _ = threads;
            Pool {}
        }
    }

    /// True when a pool of `threads` threads runs on the caller's thread
    /// whatever the machine (0 or 1 thread, or the wasm build).
    pub(crate) fn surely_serial(threads: usize) -> bool {
        threads <= 1 || cfg!(target_arch = "wasm32")
    }

    /// True when the pool runs everything on the caller's thread.
    pub(crate) fn is_serial(&self) -> bool {
        #[cfg(not(target_arch = "wasm32"))]
        {
            matches!(self.inner, Inner::Serial)
        }
        #[cfg(target_arch = "wasm32")]
        {
            true
        }
    }

    /// `f(0)`, …, `f(n − 1)`, in that order, on the pool's threads.
    pub(crate) fn map<R: Send>(&self, n: usize, f: &(dyn Fn(usize) -> R + Sync)) -> Vec<R> {
        #[cfg(not(target_arch = "wasm32"))]
        {
            use rayon::prelude::*;
            match &self.inner {
                Inner::Serial => {}
                Inner::Global => return (0..n).into_par_iter().map(f).collect(),
                Inner::Own(p) => return p.install(|| (0..n).into_par_iter().map(f).collect()),
            }
        }
        (0..n).map(f).collect()
    }
}
