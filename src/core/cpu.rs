//! CPU time, for rates that do not depend on what else the machine runs.
//!
//! On a shared host the wall-clock rate of a run swings with the load of the other
//! cores and tenants; the CPU time a run's own thread used does not (much: caches and
//! memory bandwidth are still shared). Benchmarks report both.

/// CPU seconds used by the calling thread so far (`CLOCK_THREAD_CPUTIME_ID`); `NaN` if
/// the clock cannot be read.
pub fn thread_seconds() -> f64 {
    read(libc::CLOCK_THREAD_CPUTIME_ID)
}

/// CPU seconds used by the whole process so far, all threads
/// (`CLOCK_PROCESS_CPUTIME_ID`); `NaN` if the clock cannot be read.
pub fn process_seconds() -> f64 {
    read(libc::CLOCK_PROCESS_CPUTIME_ID)
}

fn read(clock: libc::clockid_t) -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec; the clock ids are POSIX constants.
    let rc = unsafe { libc::clock_gettime(clock, &mut ts) };
    if rc != 0 {
        return f64::NAN;
    }
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cpu_time_grows_with_work_and_not_with_sleep() {
        let (t0, p0) = (thread_seconds(), process_seconds());
        let mut x = 0.0f64;
        for i in 0..20_000_000u64 {
            x += (i as f64).sqrt();
        }
        std::hint::black_box(x);
        let (t1, p1) = (thread_seconds(), process_seconds());
        assert!(t1 > t0 && p1 >= t1 - t0 + p0 - 1e-3, "{t0} {t1} {p0} {p1}");
        std::thread::sleep(std::time::Duration::from_millis(200));
        let t2 = thread_seconds();
        assert!(t2 - t1 < 0.1, "sleeping used {} CPU seconds", t2 - t1);
    }
}
