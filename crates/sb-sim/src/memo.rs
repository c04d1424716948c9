//! Designs shared between runs: a study flies one nominal robot over dozens of noise seeds and
//! drawn plants, and every run would otherwise repeat the same gain schedule and Kalman-filter
//! design (about a fifth of a 22 s climb run: five LQR designs and twenty `dlqe`s).
//!
//! A [`Memo`] maps the exact inputs of a design to its result. The key is the `Debug` text of
//! the inputs, which prints every `f64` as its shortest round-trip decimal, so two keys are
//! equal exactly when the inputs are equal bit for bit (up to the sign of zero and NaN payloads,
//! which no valid design input has). A cached design is therefore the one the run would compute:
//! `tests/memo.rs` checks runs through the cache against runs that compute everything.
//! Bounded: past [`CAPACITY`] entries it starts again from empty.

use std::collections::HashMap;
use std::sync::Mutex;

/// Entries a memo holds before it is cleared.
pub const CAPACITY: usize = 256;

/// A thread-safe map from a design's inputs (as text) to its result.
pub struct Memo<V> {
    map: Mutex<Option<HashMap<String, V>>>,
}

impl<V: Clone> Memo<V> {
    /// An empty memo (`const`, for a `static`).
    #[must_use]
    pub const fn new() -> Self {
        Self { map: Mutex::new(None) }
    }

    /// The value for `key`, computed by `f` (outside the lock) when it is not held yet. Errors
    /// are not cached.
    ///
    /// # Errors
    /// Whatever `f` returns.
    pub fn get_or_try_insert<E>(&self, key: String, f: impl FnOnce() -> Result<V, E>) -> Result<V, E> {
        if !enabled() {
            return f();
        }
        if let Some(v) = self.lock().as_ref().and_then(|m| m.get(&key)) {
            return Ok(v.clone());
        }
        let v = f()?;
        let mut guard = self.lock();
        let map = guard.get_or_insert_with(HashMap::new);
        if map.len() >= CAPACITY {
            map.clear();
        }
        map.insert(key, v.clone());
        Ok(v)
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Option<HashMap<String, V>>> {
        // A panic while holding the lock leaves a map that is still consistent (inserts are
        // whole): keep using it.
        self.map.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}

impl<V: Clone> Default for Memo<V> {
    fn default() -> Self {
        Self::new()
    }
}

static ENABLED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(true);

/// Turns the design memos on or off (on by default; off computes every design, for checking the
/// cache and for timing the design itself).
pub fn set_enabled(on: bool) {
    ENABLED.store(on, std::sync::atomic::Ordering::Relaxed);
}

/// Whether the design memos are on.
#[must_use]
pub fn enabled() -> bool {
    ENABLED.load(std::sync::atomic::Ordering::Relaxed)
}
