//! Bounded event lists: the times (and values) of events that a run may produce without limit,
//! such as surface crossings and zigzag reversals, kept in memory of fixed size.
//!
//! A run of any length keeps the first [`EVENT_CAPACITY`] events of each list and counts them
//! all, so a zigzag of 10⁸ steps (10⁶ reversals) holds as much as one of 10⁶ steps. The summary
//! writes the kept events and the count beside them (`reversal_count`,
//! `surface_crossing_count`); a count above the list's length says the list was cut.

/// Most events kept per list. 10 000 reversals are 2.8 h of the shipped 15/15 zigzag (one
/// reversal per second of run); three such lists of `f64` take 240 kB.
pub const EVENT_CAPACITY: usize = 10_000;

/// The first [`EVENT_CAPACITY`] values pushed, and how many were pushed.
#[derive(Debug, Clone, PartialEq)]
pub struct EventLog<T> {
    kept: Vec<T>,
    count: u64,
}

impl<T> Default for EventLog<T> {
    fn default() -> Self {
        Self {
            kept: Vec::new(),
            count: 0,
        }
    }
}

impl<T> EventLog<T> {
    /// Records an event: kept while fewer than [`EVENT_CAPACITY`] are, counted always.
    pub fn push(&mut self, value: T) {
        if self.kept.len() < EVENT_CAPACITY {
            self.kept.push(value);
        }
        self.count += 1;
    }

    /// The events kept, in the order they happened: all of them while
    /// [`EventLog::count`] ≤ [`EVENT_CAPACITY`].
    pub fn kept(&self) -> &[T] {
        &self.kept
    }

    /// How many events were pushed, kept or not.
    pub fn count(&self) -> u64 {
        self.count
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_events_are_kept_and_all_are_counted() {
        let mut log = EventLog::default();
        let n = EVENT_CAPACITY as u64 + 5;
        for k in 0..n {
            log.push(k);
        }
        assert_eq!(log.count(), n);
        assert_eq!(log.kept().len(), EVENT_CAPACITY);
        assert_eq!(log.kept()[0], 0);
        assert_eq!(log.kept()[EVENT_CAPACITY - 1], EVENT_CAPACITY as u64 - 1);
    }

    #[test]
    fn below_the_capacity_every_event_is_kept() {
        let mut log = EventLog::default();
        for k in 0..3 {
            log.push(f64::from(k));
        }
        assert_eq!(log.kept(), &[0.0, 1.0, 2.0]);
        assert_eq!(log.count(), 3);
    }
}
