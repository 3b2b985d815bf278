//! [`Stats`]: the statistics of evo's `get_all_statistics`.

/// rmse, mean, median, std (population), min, max and sse of a list of errors, as numpy
/// computes them for evo.
///
/// ```
/// use posekit_traj::Stats;
/// let s = Stats::of(&[1.0, 2.0, 3.0, 4.0]).unwrap();
/// assert_eq!((s.mean, s.median, s.sse), (2.5, 2.5, 30.0));
/// assert_eq!(s.std, 1.25f64.sqrt());
/// assert!(Stats::of(&[]).is_none());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stats {
    /// √(mean of squares).
    pub rmse: f64,
    /// Arithmetic mean.
    pub mean: f64,
    /// Median (the mean of the two middle values for an even count).
    pub median: f64,
    /// Population standard deviation.
    pub std: f64,
    /// Smallest.
    pub min: f64,
    /// Largest.
    pub max: f64,
    /// Sum of squares.
    pub sse: f64,
}

/// A sum with Neumaier's compensation (as accurate as numpy's pairwise sums or more).
pub(crate) fn sum(values: impl Iterator<Item = f64>) -> f64 {
    let (mut s, mut c) = (0.0_f64, 0.0_f64);
    for x in values {
        let t = s + x;
        if s.abs() >= x.abs() {
            c += (s - t) + x;
        } else {
            c += (x - t) + s;
        }
        s = t;
    }
    s + c
}

impl Stats {
    /// The names of the statistics, in evo's (alphabetical) order of printing.
    pub const NAMES: [&'static str; 7] = ["max", "mean", "median", "min", "rmse", "sse", "std"];

    /// The statistics of `errors`, or `None` if there are none.
    #[must_use]
    pub fn of(errors: &[f64]) -> Option<Self> {
        if errors.is_empty() {
            return None;
        }
        let n = errors.len() as f64;
        let sse = sum(errors.iter().map(|e| e * e));
        let mean = sum(errors.iter().copied()) / n;
        let var = sum(errors.iter().map(|e| (e - mean) * (e - mean))) / n;
        let mut sorted = errors.to_vec();
        sorted.sort_by(f64::total_cmp);
        let m = sorted.len() / 2;
        let median = if sorted.len() % 2 == 1 {
            sorted[m]
        } else {
            (sorted[m - 1] + sorted[m]) / 2.0
        };
        Some(Self {
            rmse: (sse / n).sqrt(),
            mean,
            median,
            std: var.sqrt(),
            min: sorted[0],
            max: sorted[sorted.len() - 1],
            sse,
        })
    }

    /// The statistic named `name` (one of [`Stats::NAMES`]).
    #[must_use]
    pub fn get(&self, name: &str) -> Option<f64> {
        Some(match name {
            "rmse" => self.rmse,
            "mean" => self.mean,
            "median" => self.median,
            "std" => self.std,
            "min" => self.min,
            "max" => self.max,
            "sse" => self.sse,
            _ => return None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics_as_numpy() {
        let s = Stats::of(&[1.0, 2.0, 3.0, 4.0]).unwrap();
        assert_eq!(s.mean, 2.5);
        assert_eq!(s.median, 2.5);
        assert_eq!(s.sse, 30.0);
        assert_eq!(s.rmse, 7.5f64.sqrt());
        assert_eq!(s.std, 1.25f64.sqrt());
        assert_eq!((s.min, s.max), (1.0, 4.0));
        assert_eq!(Stats::of(&[3.0, 1.0, 2.0]).unwrap().median, 2.0);
        for name in Stats::NAMES {
            assert!(s.get(name).is_some(), "{name}");
        }
    }

    #[test]
    fn compensated_sum_is_exact_where_naive_is_not() {
        // 1 + 1e-16 * 10 in order: the naive sum stays at 1.
        let v: Vec<f64> = std::iter::once(1.0).chain([1e-16; 10]).collect();
        assert_eq!(sum(v.iter().copied()), 1.000_000_000_000_001);
    }
}
