//! A criterion measurement of the benchmark thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`)
//! instead of wall time. On a machine shared with builds, wall time also counts the time the
//! thread waited for a core; CPU time does not, so single-threaded figures stay comparable
//! across loads (caches and frequency still vary: quote the load average with them).
//! Selected with `TESSERA_BENCH_CLOCK=cpu`; wall time stays the default.

use std::time::Duration;

use criterion::measurement::{Measurement, ValueFormatter, WallTime};
use criterion::{Criterion, Throughput};

/// The benchmark thread's CPU time.
pub struct ThreadCpuTime;

fn thread_cpu_now() -> Duration {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid timespec; the clock id is a constant Linux supports.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "CLOCK_THREAD_CPUTIME_ID is available on Linux");
    Duration::new(ts.tv_sec as u64, ts.tv_nsec as u32)
}

impl Measurement for ThreadCpuTime {
    type Intermediate = Duration;
    type Value = Duration;

    fn start(&self) -> Duration {
        thread_cpu_now()
    }
    fn end(&self, start: Duration) -> Duration {
        thread_cpu_now().saturating_sub(start)
    }
    fn add(&self, a: &Duration, b: &Duration) -> Duration {
        *a + *b
    }
    fn zero(&self) -> Duration {
        Duration::ZERO
    }
    fn to_f64(&self, d: &Duration) -> f64 {
        d.as_nanos() as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        &CpuFormatter
    }
}

/// Nanoseconds scaled like criterion's wall-time formatter, with "cpu" in the unit so a
/// report cannot be mistaken for wall time.
struct CpuFormatter;

impl ValueFormatter for CpuFormatter {
    fn scale_values(&self, ns: f64, values: &mut [f64]) -> &'static str {
        let (factor, unit) = if ns < 1e3 {
            (1.0, "ns cpu")
        } else if ns < 1e6 {
            (1e-3, "µs cpu")
        } else if ns < 1e9 {
            (1e-6, "ms cpu")
        } else {
            (1e-9, "s cpu")
        };
        values.iter_mut().for_each(|v| *v *= factor);
        unit
    }
    fn scale_throughputs(&self, ns: f64, t: &Throughput, values: &mut [f64]) -> &'static str {
        let per_iter = match *t {
            Throughput::Bytes(n) | Throughput::BytesDecimal(n) | Throughput::Elements(n) => n,
        } as f64;
        let typical = per_iter * 1e9 / ns;
        let (factor, unit) = if typical < 1e3 {
            (1.0, "elem/cpu-s")
        } else if typical < 1e6 {
            (1e-3, "Kelem/cpu-s")
        } else if typical < 1e9 {
            (1e-6, "Melem/cpu-s")
        } else {
            (1e-9, "Gelem/cpu-s")
        };
        values
            .iter_mut()
            .for_each(|v| *v = per_iter * 1e9 / *v * factor);
        unit
    }
    fn scale_for_machines(&self, _values: &mut [f64]) -> &'static str {
        "ns"
    }
}

/// Whether `TESSERA_BENCH_CLOCK=cpu` asks for CPU time.
pub fn cpu_clock_requested() -> bool {
    std::env::var("TESSERA_BENCH_CLOCK").is_ok_and(|v| v == "cpu")
}

/// Runs `groups` with the clock `TESSERA_BENCH_CLOCK` selects.
pub fn run(groups: &[fn(&mut Criterion<ThreadCpuTime>)], wall: &[fn(&mut Criterion<WallTime>)]) {
    if cpu_clock_requested() {
        let mut c = Criterion::default()
            .with_measurement(ThreadCpuTime)
            .configure_from_args();
        groups.iter().for_each(|g| g(&mut c));
        c.final_summary();
    } else {
        let mut c = Criterion::default().configure_from_args();
        wall.iter().for_each(|g| g(&mut c));
        c.final_summary();
    }
}
