//! The one progress callback of the long analyses (Campbell, unbalance sweeps, transients).

use std::sync::atomic::{AtomicUsize, Ordering};

/// Progress of a long analysis: called with the fraction of its work done (0 to 1), from any
/// of its threads.
pub type Progress<'a> = dyn Fn(f64) + Sync + 'a;

/// Reports finished items of a known total to a [`Progress`] as their fraction.
pub struct Counter<'a> {
    done: AtomicUsize,
    total: usize,
    to: &'a Progress<'a>,
}

impl<'a> Counter<'a> {
    /// A counter of `total` items reporting to `to`.
    pub fn new(total: usize, to: &'a Progress<'a>) -> Counter<'a> {
        Counter {
            done: AtomicUsize::new(0),
            total: total.max(1),
            to,
        }
    }

    /// Marks one more item done and reports the fraction.
    pub fn tick(&self) {
        let k = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        (self.to)((k as f64 / self.total as f64).min(1.0));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    #[test]
    fn a_counter_reports_fractions_up_to_one() {
        let seen = Mutex::new(vec![]);
        let report = |f: f64| seen.lock().unwrap().push(f);
        let c = Counter::new(4, &report);
        for _ in 0..4 {
            c.tick();
        }
        assert_eq!(*seen.lock().unwrap(), vec![0.25, 0.5, 0.75, 1.0]);
    }
}
