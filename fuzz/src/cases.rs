//! Random numbers for the fuzzers: seeded generators, log-uniform values
//! across decades, and the floating-point values that break code (NaN, ±∞,
//! ±1e300, subnormals, signed zeros).

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use std::cell::RefCell;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// A generator for case `index` of a run seeded with `seed`: each case can
/// be replayed alone.
pub fn rng(seed: u64, index: u64) -> StdRng {
    StdRng::seed_from_u64(seed ^ index.wrapping_mul(0x9E37_79B9_7F4A_7C15))
}

/// Log-uniform in `[lo, hi]` (both > 0).
pub fn log_uniform(r: &mut StdRng, lo: f64, hi: f64) -> f64 {
    (r.random_range(lo.ln()..=hi.ln())).exp()
}

/// Either sign, log-uniform magnitude in `[lo, hi]`.
pub fn signed_log_uniform(r: &mut StdRng, lo: f64, hi: f64) -> f64 {
    let m = log_uniform(r, lo, hi);
    if r.random_bool(0.5) {
        -m
    } else {
        m
    }
}

/// Values at the edges of `f64`.
pub const SPECIAL: [f64; 16] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e300,
    -1e300,
    f64::MAX,
    f64::MIN,
    5e-324,
    -5e-324,
    f64::MIN_POSITIVE,
    1e-300,
    0.0,
    -0.0,
    1.0,
    -1.0,
    1e-12,
];

/// One of [`SPECIAL`].
pub fn special(r: &mut StdRng) -> f64 {
    SPECIAL[r.random_range(0..SPECIAL.len())]
}

/// A double from anywhere: special, any magnitude from 1e-300 to 1e300 of
/// either sign, or random bits (NaN payloads included).
pub fn any_double(r: &mut StdRng) -> f64 {
    match r.random_range(0..3) {
        0 => special(r),
        1 => signed_log_uniform(r, 1e-300, 1e300),
        _ => f64::from_bits(r.random()),
    }
}

thread_local! {
    /// The message of the last panic on this thread.
    static PANIC_MESSAGE: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// Runs `f`, returning its value or the message of its panic. The panic
/// hook is replaced once by one that records the message (with its
/// location) for the panicking thread instead of printing it, so that
/// cases on several threads keep their own messages.
pub fn guarded<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    static HOOK: std::sync::Once = std::sync::Once::new();
    HOOK.call_once(|| {
        std::panic::set_hook(Box::new(|info| {
            PANIC_MESSAGE.with(|m| *m.borrow_mut() = Some(info.to_string()));
        }))
    });
    catch_unwind(AssertUnwindSafe(f)).map_err(|_| PANIC_MESSAGE.with(|m| m.borrow_mut().take().unwrap_or_default()))
}

/// A finding: what went wrong, and the case that shows it.
#[derive(Clone, Debug)]
pub struct Finding {
    /// Index of the case in its run.
    pub case: u64,
    /// What happened, and with what input.
    pub what: String,
}

/// Findings of one kind, keeping the first few in full and counting all.
#[derive(Clone, Debug, Default)]
pub struct Findings {
    /// How many.
    pub count: u64,
    /// The first ones.
    pub first: Vec<Finding>,
}

impl Findings {
    /// Records one.
    pub fn add(&mut self, case: u64, what: String) {
        self.count += 1;
        if self.first.len() < 5 {
            self.first.push(Finding { case, what });
        }
    }

    /// Prints the count and the first ones under `title`.
    pub fn print(&self, title: &str) {
        println!("  {title}: {}", self.count);
        for f in &self.first {
            println!("    case {}: {}", f.case, f.what);
        }
    }
}
