//! Where the parallel work of a study ran: every task that runs one
//! emulated instance (a Monte Carlo draw, a drift measurement, a harness
//! run of one part, instance and track) calls [`task_started`]; while a
//! [`Recorder`] is alive, the names of the threads those tasks ran on are
//! kept. A test builds a named thread pool, runs a study in it and checks
//! that both threads took instances: a fact about placement, which a
//! timing on a shared machine cannot give.
//!
//! When nothing records, [`task_started`] is one relaxed atomic load.

use std::collections::BTreeSet;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

static RECORDERS: AtomicUsize = AtomicUsize::new(0);
static SEEN: Mutex<Vec<String>> = Mutex::new(Vec::new());

/// Notes that one instance's task starts on the current thread.
#[inline]
pub fn task_started() {
    if RECORDERS.load(Ordering::Relaxed) == 0 {
        return;
    }
    if let Some(name) = std::thread::current().name() {
        SEEN.lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(name.to_string());
    }
}

/// Records the threads tasks start on while it lives.
#[derive(Debug)]
pub struct Recorder(());

impl Recorder {
    /// Starts recording.
    pub fn start() -> Self {
        RECORDERS.fetch_add(1, Ordering::SeqCst);
        Recorder(())
    }

    /// The tasks recorded so far on threads whose name starts with
    /// `prefix`, by thread name (another test's pool has other names).
    pub fn tasks_by_thread(&self, prefix: &str) -> Vec<(String, usize)> {
        let seen = SEEN.lock().unwrap_or_else(|e| e.into_inner());
        let names: BTreeSet<&String> = seen.iter().filter(|n| n.starts_with(prefix)).collect();
        names
            .into_iter()
            .map(|n| (n.clone(), seen.iter().filter(|m| *m == n).count()))
            .collect()
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        RECORDERS.fetch_sub(1, Ordering::SeqCst);
    }
}
