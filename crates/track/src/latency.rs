//! Latency quantiles in constant memory: a stream may run for days, so its
//! p50/p99 come from a log-spaced histogram, not a list of every latency.

/// Shortest latency resolved, s (below it, the first bin).
const MIN_S: f64 = 1e-7;
/// Ratio between neighbouring bin edges: quantiles within ±0.5 %.
const BIN_RATIO: f64 = 1.01;
/// Bins from 0.1 µs to ≈ 1000 s (longer latencies go to the last bin).
const BINS: usize = 2315;

/// Counts of latencies in log-spaced bins.
#[derive(Debug, Clone)]
pub struct LatencyHistogram {
    counts: Vec<u64>,
    total: u64,
}

impl Default for LatencyHistogram {
    fn default() -> Self {
        Self {
            counts: vec![0; BINS],
            total: 0,
        }
    }
}

impl LatencyHistogram {
    /// Counts one latency of `s` seconds (negative or NaN counts as 0).
    pub fn add(&mut self, s: f64) {
        let bin = if s > MIN_S {
            ((s / MIN_S).ln() / BIN_RATIO.ln()) as usize + 1
        } else {
            0
        };
        if let Some(c) = self.counts.get_mut(bin.min(BINS - 1)) {
            *c += 1;
        }
        self.total += 1;
    }

    /// The `q` quantile (nearest rank), s: the geometric middle of its
    /// bin; 0 when nothing was counted.
    pub fn quantile_s(&self, q: f64) -> f64 {
        if self.total == 0 {
            return 0.0;
        }
        let rank = ((self.total - 1) as f64 * q.clamp(0.0, 1.0)).round() as u64;
        let mut seen = 0;
        for (bin, &c) in self.counts.iter().enumerate() {
            seen += c;
            if seen > rank {
                return match bin {
                    0 => MIN_S,
                    _ => MIN_S * BIN_RATIO.powf(bin as f64 - 0.5),
                };
            }
        }
        MIN_S * BIN_RATIO.powf(BINS as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_match_the_sorted_list_within_the_bin_width() {
        let mut h = LatencyHistogram::default();
        // 1000 latencies from 10 µs to 10 ms, log-uniform.
        let values: Vec<f64> = (0..1000)
            .map(|i| 1e-5 * 1000f64.powf(i as f64 / 999.0))
            .collect();
        for v in values.iter().rev() {
            h.add(*v);
        }
        for (q, exact) in [(0.5, values[500]), (0.99, values[989])] {
            let got = h.quantile_s(q);
            assert!((got / exact - 1.0).abs() < 0.006, "q {q}: {got} vs {exact}");
        }
        assert_eq!(LatencyHistogram::default().quantile_s(0.5), 0.0);
    }
}
