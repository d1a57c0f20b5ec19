//! Where the parallel work of a study ran: every task that runs one
//! emulated instance (a Monte Carlo draw, a drift measurement, a harness
//! run of one part, instance and track) calls [`task_started`], and other
//! parallel work calls [`started`] with its [`Task`] kind (a sweep's point,
//! a fit of one method); while a [`Recorder`] is alive, the names of the
//! threads those tasks ran on are kept. A test builds a named thread pool, runs a study in it and checks
//! that both threads took instances: a fact about placement, which a
//! timing on a shared machine cannot give.
//!
//! When nothing records, [`task_started`] is one relaxed atomic load.

use std::collections::BTreeSet;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

static RECORDERS: AtomicUsize = AtomicUsize::new(0);
static SEEN: Mutex<Vec<(Task, String)>> = Mutex::new(Vec::new());

/// What kind of parallel task started.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Task {
    /// One emulated instance's run (of a study, or of the harness over one
    /// source, instance and track).
    Instance,
    /// One point of a parameter sweep.
    SweepPoint,
    /// The fit of one method's parameters on a measured file.
    Fit,
}

/// Notes that one instance's task starts on the current thread.
#[inline]
pub fn task_started() {
    started(Task::Instance);
}

/// Notes that a task of kind `task` starts on the current thread.
#[inline]
pub fn started(task: Task) {
    if RECORDERS.load(Ordering::Relaxed) == 0 {
        return;
    }
    if let Some(name) = std::thread::current().name() {
        SEEN.lock()
            .unwrap_or_else(|e| e.into_inner())
            .push((task, name.to_string()));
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

    /// The instance tasks recorded so far on threads whose name starts
    /// with `prefix`, by thread name (another test's pool has other names).
    pub fn tasks_by_thread(&self, prefix: &str) -> Vec<(String, usize)> {
        self.by_thread(Task::Instance, prefix)
    }

    /// The tasks of kind `task` recorded so far on threads whose name
    /// starts with `prefix`, by thread name.
    pub fn by_thread(&self, task: Task, prefix: &str) -> Vec<(String, usize)> {
        let seen = SEEN.lock().unwrap_or_else(|e| e.into_inner());
        let mine: Vec<&String> = seen
            .iter()
            .filter(|(t, n)| *t == task && n.starts_with(prefix))
            .map(|(_, n)| n)
            .collect();
        let names: BTreeSet<&String> = mine.iter().copied().collect();
        names
            .into_iter()
            .map(|n| (n.clone(), mine.iter().filter(|m| **m == n).count()))
            .collect()
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        RECORDERS.fetch_sub(1, Ordering::SeqCst);
    }
}
