//! Ctrl-C during a long run: the integration runs with the GIL released, so Python's
//! SIGINT handler (which raises `KeyboardInterrupt`) runs only when Python code does.
//! [`Interrupt::stop`], the run's stop flag, asks Python for pending signals
//! (`PyErr_CheckSignals`, [`Python::check_signals`]) at most every
//! [`Interrupt::POLL_MS`] ms, so a run stops at its last whole row soon after Ctrl-C and
//! raises `KeyboardInterrupt` ([`sam::SamError::Stopped`]), instead of going on to its end.
//!
//! Work whose stop checks all run on other threads (a sweep's cases on rayon's workers, a
//! chart's points) never asks from the calling thread: [`Interrupt::watch`] runs it on a
//! thread of its own while the calling thread asks.

use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::thread::ThreadId;
use std::time::{Duration, Instant};

/// The stop flag of one call: set once Python has seen a signal whose handler raised.
#[derive(Debug)]
pub struct Interrupt {
    /// The calling thread: Python runs signal handlers on the main thread only, so the
    /// workers of a parallel engine never re-attach to ask.
    thread: ThreadId,
    started: Instant,
    last_ms: AtomicU64,
    seen: AtomicBool,
}

impl Default for Interrupt {
    fn default() -> Self {
        Interrupt::new()
    }
}

impl Interrupt {
    /// Least time between two questions to Python, ms.
    pub const POLL_MS: u64 = 100;

    /// A flag for a run made on this thread.
    pub fn new() -> Interrupt {
        Interrupt {
            thread: std::thread::current().id(),
            started: Instant::now(),
            last_ms: AtomicU64::new(0),
            seen: AtomicBool::new(false),
        }
    }

    /// Whether a signal handler (Ctrl-C's) has raised during the run.
    pub fn seen(&self) -> bool {
        self.seen.load(Ordering::Relaxed)
    }

    /// Whether the run should stop: a signal handler (Ctrl-C's) has raised.
    pub fn stop(&self) -> bool {
        if self.seen.load(Ordering::Relaxed) {
            return true;
        }
        if std::thread::current().id() != self.thread {
            return false;
        }
        let now_ms = u64::try_from(self.started.elapsed().as_millis()).unwrap_or(u64::MAX);
        if now_ms < self.last_ms.load(Ordering::Relaxed) + Self::POLL_MS {
            return false;
        }
        self.last_ms.store(now_ms, Ordering::Relaxed);
        // The handler's exception (KeyboardInterrupt) is raised again by the caller, from
        // the run's `Stopped` error.
        let raised = Python::attach(|py| py.check_signals().is_err());
        if raised {
            self.seen.store(true, Ordering::Relaxed);
        }
        raised
    }

    /// Runs `work` on a thread of its own while this thread (the caller's, with the GIL
    /// released) asks Python for pending signals every [`Interrupt::POLL_MS`] ms, so that
    /// [`Interrupt::stop`] polled by `work`'s threads turns true soon after Ctrl-C. Returns
    /// what `work` returns (a panic of `work` goes on here).
    pub fn watch<T: Send>(&self, work: impl FnOnce() -> T + Send) -> T {
        let (done, result) = std::sync::mpsc::channel();
        std::thread::scope(|scope| {
            let worker = scope.spawn(move || {
                let _ = done.send(work());
            });
            loop {
                match result.recv_timeout(Duration::from_millis(Self::POLL_MS)) {
                    Ok(value) => return value,
                    Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                        self.stop();
                    }
                    // Closed without a value: the worker panicked.
                    Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                        let panic = worker.join().err();
                        std::panic::resume_unwind(
                            panic.unwrap_or_else(|| Box::new("a worker ended without its result")),
                        )
                    }
                }
            }
        })
    }
}
