//! Timing statistics and machine-load readings for the benchmark output.

use std::time::Duration;

/// Median, minimum and maximum of a set of frame times.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FrameStats {
    /// Number of samples.
    pub count: usize,
    /// Median (mean of the two middle samples for an even count).
    pub median: Duration,
    /// Fastest sample.
    pub min: Duration,
    /// Slowest sample.
    pub max: Duration,
}

impl FrameStats {
    /// Statistics of `samples`; `None` when there are none.
    pub fn of(samples: &[Duration]) -> Option<FrameStats> {
        let mut sorted = samples.to_vec();
        sorted.sort_unstable();
        let n = sorted.len();
        let (&min, &max) = (sorted.first()?, sorted.last()?);
        let median = if n % 2 == 1 {
            sorted[n / 2]
        } else {
            (sorted[n / 2 - 1] + sorted[n / 2]) / 2
        };
        Some(FrameStats {
            count: n,
            median,
            min,
            max,
        })
    }

    /// Millions of pixels per second at the median frame time, for `pixels` per frame.
    pub fn mpix_per_s(&self, pixels: u64) -> f64 {
        pixels as f64 / self.median.as_secs_f64() / 1e6
    }
}

/// CPU time consumed so far by all threads of this process (driver threads included), from
/// the nanosecond counters of `/proc/self/task/*/schedstat`; `None` where unavailable.
///
/// On a machine shared with other jobs the wall time of a frame grows with the contention while
/// its CPU time mostly does not, so the two together tell how loaded a measurement was.
pub fn process_cpu_time() -> Option<Duration> {
    let mut total = 0u64;
    for task in std::fs::read_dir("/proc/self/task").ok()? {
        let stat = std::fs::read_to_string(task.ok()?.path().join("schedstat")).ok()?;
        total += stat.split_whitespace().next()?.parse::<u64>().ok()?;
    }
    Some(Duration::from_nanos(total))
}

/// The three load averages of `/proc/loadavg` (1, 5 and 15 minutes), when readable.
pub fn load_average() -> Option<[f64; 3]> {
    let text = std::fs::read_to_string("/proc/loadavg").ok()?;
    let mut it = text.split_whitespace().map(|f| f.parse::<f64>().ok());
    Some([it.next()??, it.next()??, it.next()??])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ms(v: u64) -> Duration {
        Duration::from_millis(v)
    }

    #[test]
    fn median_of_odd_and_even_counts() {
        let s = FrameStats::of(&[ms(5), ms(1), ms(3)]).unwrap();
        assert_eq!((s.count, s.median, s.min, s.max), (3, ms(3), ms(1), ms(5)));
        let s = FrameStats::of(&[ms(4), ms(1), ms(2), ms(10)]).unwrap();
        assert_eq!(s.median, ms(3));
        assert_eq!(FrameStats::of(&[]), None);
        // 1920x1080 in 20 ms is 103.68 Mpix/s.
        let s = FrameStats::of(&[ms(20)]).unwrap();
        assert!((s.mpix_per_s(1920 * 1080) - 103.68).abs() < 1e-9);
    }

    #[test]
    fn process_cpu_time_counts_this_thread_spinning() {
        let before = process_cpu_time().unwrap();
        let start = std::time::Instant::now();
        let mut x = 0u64;
        while start.elapsed() < Duration::from_millis(30) {
            x = std::hint::black_box(x.wrapping_mul(31).wrapping_add(7));
        }
        let spent = process_cpu_time().unwrap() - before;
        // The spin is on the CPU for (nearly all of) its 30 ms unless the machine is very busy;
        // it can never use more CPU than wall time plus what the other test threads ran.
        assert!(spent > Duration::from_millis(1), "{spent:?}");
    }
}
