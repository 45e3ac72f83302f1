//! The filter statistics: how often, on this thread, a filtered decision (a kernel's predicate,
//! a polynomial's sign, a root count) was reached by f64 interval arithmetic alone and how often
//! it needed exact arithmetic. Every filtered stage records here, the kernel and the polynomial
//! code alike, so the counters sit below both.

use std::cell::Cell;

/// How a filtered decision was reached.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum FilterOutcome {
    /// The f64 interval pass decided.
    Filtered,
    /// Exact arithmetic was needed.
    Exact,
}

thread_local! {
    static FILTERED: Cell<u64> = const { Cell::new(0) };
    static EXACT: Cell<u64> = const { Cell::new(0) };
}

/// Counts one decision on this thread.
pub(crate) fn record(outcome: FilterOutcome) {
    let counter = match outcome {
        FilterOutcome::Filtered => &FILTERED,
        FilterOutcome::Exact => &EXACT,
    };
    counter.with(|c| c.set(c.get() + 1));
}

/// How often the interval filter decided on this thread, since the last reset.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FilterStats {
    /// Decisions made by f64 interval arithmetic alone.
    pub filtered: u64,
    /// Decisions that needed exact arithmetic.
    pub exact: u64,
}

impl FilterStats {
    /// The fraction of decisions the filter made, or 1 when there were none.
    pub fn filter_rate(&self) -> f64 {
        let total = self.filtered + self.exact;
        if total == 0 {
            1.0
        } else {
            self.filtered as f64 / total as f64
        }
    }
}

/// The filter counters of this thread.
pub fn filter_stats() -> FilterStats {
    FilterStats {
        filtered: FILTERED.with(Cell::get),
        exact: EXACT.with(Cell::get),
    }
}

/// Resets this thread's filter counters.
pub fn reset_filter_stats() {
    FILTERED.with(|c| c.set(0));
    EXACT.with(|c| c.set(0));
}
