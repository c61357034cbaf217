//! Turns a case that never finishes into a reported hang.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::thread;
use std::time::{Duration, Instant};

/// Exit code of a run stopped by its watchdog.
pub const HANG_EXIT_CODE: i32 = 3;

/// Watches a run: if no new case starts within `limit`, prints the case
/// that is stuck (reproducible from the seed and its index) and ends the
/// process with [`HANG_EXIT_CODE`]. It watches while it lives (a worker
/// thread of a run drops its own when it has no more cases).
pub struct Watchdog {
    case: Arc<AtomicU64>,
    beats: Arc<AtomicU64>,
    stopped: Arc<AtomicBool>,
}

impl Watchdog {
    /// Starts watching the run `what` (seeded with `seed`).
    pub fn start(what: &'static str, seed: u64, limit: Duration) -> Self {
        let (case, beats) = (Arc::new(AtomicU64::new(0)), Arc::new(AtomicU64::new(0)));
        let stopped = Arc::new(AtomicBool::new(false));
        let (c, b, s) = (case.clone(), beats.clone(), stopped.clone());
        thread::spawn(move || {
            let (mut last, mut since) = (u64::MAX, Instant::now());
            loop {
                thread::sleep(Duration::from_millis(200));
                if s.load(Ordering::Relaxed) {
                    return;
                }
                let now = b.load(Ordering::Relaxed);
                if now != last {
                    (last, since) = (now, Instant::now());
                } else if since.elapsed() > limit {
                    eprintln!(
                        "HANG: {what} (seed {seed}) case {} did not finish within {limit:?}",
                        c.load(Ordering::Relaxed)
                    );
                    std::process::exit(HANG_EXIT_CODE);
                }
            }
        });
        Self { case, beats, stopped }
    }

    /// Case `index` starts.
    pub fn case(&self, index: u64) {
        self.case.store(index, Ordering::Relaxed);
        self.beats.fetch_add(1, Ordering::Relaxed);
    }
}

impl Drop for Watchdog {
    fn drop(&mut self) {
        self.stopped.store(true, Ordering::Relaxed);
    }
}
