//! Input signals of time: constants, piecewise-linear ramps and piecewise-constant steps.

/// A scalar input as a function of time.
///
/// - `Constant(c)`: c for all t.
/// - `Linear`: linear between breakpoints (t_i, y_i), held before the first and after the last.
/// - `Step`: y_i for t_i ≤ t < t_{i+1}, y_0 before t_0 (a switch at t_i takes effect at t_i).
///
/// Evaluation is a binary search over the breakpoints: O(log n), no allocation.
#[derive(Debug, Clone, PartialEq)]
pub enum Signal {
    /// A constant value.
    Constant(f64),
    /// Linear interpolation between breakpoints.
    Linear(Breakpoints),
    /// Piecewise constant: each value holds from its time to the next.
    Step(Breakpoints),
}

/// Breakpoints (t_i, y_i) with strictly increasing t_i; at least one.
#[derive(Debug, Clone, PartialEq)]
pub struct Breakpoints {
    t_s: Vec<f64>,
    y: Vec<f64>,
}

impl Breakpoints {
    /// Breakpoints from pairs; `None` if empty or the times are not strictly increasing.
    pub fn new(points: &[[f64; 2]]) -> Option<Self> {
        if points.is_empty() || points.windows(2).any(|w| w[1][0] <= w[0][0]) {
            return None;
        }
        Some(Self {
            t_s: points.iter().map(|p| p[0]).collect(),
            y: points.iter().map(|p| p[1]).collect(),
        })
    }

    /// Index of the last breakpoint with t_i ≤ t, or None before the first.
    #[inline]
    fn last_at_or_before(&self, t: f64) -> Option<usize> {
        self.t_s.partition_point(|&ti| ti <= t).checked_sub(1)
    }
}

impl Signal {
    /// The value at time `t`, s.
    #[inline]
    pub fn at(&self, t: f64) -> f64 {
        match self {
            Signal::Constant(c) => *c,
            Signal::Step(b) => b.last_at_or_before(t).map_or(b.y[0], |i| b.y[i]),
            Signal::Linear(b) => match b.last_at_or_before(t) {
                None => b.y[0],
                Some(i) if i + 1 == b.t_s.len() => b.y[i],
                Some(i) => {
                    let s = (t - b.t_s[i]) / (b.t_s[i + 1] - b.t_s[i]);
                    b.y[i] + (b.y[i + 1] - b.y[i]) * s
                }
            },
        }
    }

    /// The left limit at `t`: the value just before `t`. It differs from [`Signal::at`] only
    /// for a step exactly at a breakpoint (`Step` at t_i gives y_{i-1}). Stages inside an
    /// integration step use it, so a switch at the end of a step acts from the next step on.
    #[inline]
    pub fn before(&self, t: f64) -> f64 {
        match self {
            Signal::Step(b) => b
                .t_s
                .partition_point(|&ti| ti < t)
                .checked_sub(1)
                .map_or(b.y[0], |i| b.y[i]),
            _ => self.at(t),
        }
    }

    /// The first breakpoint strictly after `t` (a step or a kink), where an integration step
    /// should end so that it does not straddle it; `None` for a constant or after the last.
    #[inline]
    pub fn next_breakpoint(&self, t: f64) -> Option<f64> {
        match self {
            Signal::Constant(_) => None,
            Signal::Step(b) | Signal::Linear(b) => {
                b.t_s.get(b.t_s.partition_point(|&ti| ti <= t)).copied()
            }
        }
    }

    /// The same signal with every value multiplied by `k` (unit conversion).
    pub fn scaled(&self, k: f64) -> Self {
        match self {
            Signal::Constant(c) => Signal::Constant(c * k),
            Signal::Linear(b) => Signal::Linear(Breakpoints {
                t_s: b.t_s.clone(),
                y: b.y.iter().map(|y| y * k).collect(),
            }),
            Signal::Step(b) => Signal::Step(Breakpoints {
                t_s: b.t_s.clone(),
                y: b.y.iter().map(|y| y * k).collect(),
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_and_step_semantics() {
        let b = Breakpoints::new(&[[1.0, 0.0], [3.0, 10.0], [4.0, 10.0]]).unwrap();
        let lin = Signal::Linear(b.clone());
        assert_eq!(lin.at(0.0), 0.0);
        assert_eq!(lin.at(2.0), 5.0);
        assert_eq!(lin.at(9.0), 10.0);
        let st =
            Signal::Step(Breakpoints::new(&[[0.0, 0.0], [10.0, 30.0], [20.0, -45.0]]).unwrap());
        assert_eq!(st.at(9.999), 0.0);
        assert_eq!(st.at(10.0), 30.0);
        assert_eq!(st.at(19.99), 30.0);
        assert_eq!(st.at(25.0), -45.0);
        assert_eq!(st.scaled(2.0).at(10.0), 60.0);
        assert!(Breakpoints::new(&[[1.0, 0.0], [1.0, 1.0]]).is_none());
        assert!(Breakpoints::new(&[]).is_none());
        // Left limits and breakpoints.
        assert_eq!(st.before(10.0), 0.0);
        assert_eq!(st.before(10.000001), 30.0);
        assert_eq!(lin.before(2.0), 5.0);
        assert_eq!(st.next_breakpoint(5.0), Some(10.0));
        assert_eq!(st.next_breakpoint(10.0), Some(20.0));
        assert_eq!(st.next_breakpoint(25.0), None);
        assert_eq!(Signal::Constant(1.0).next_breakpoint(0.0), None);
    }
}
