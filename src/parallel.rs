//! Deterministic parallel map over indices on scoped threads (`std::thread::scope`).
//!
//! Work item `i` always computes the same value whatever the thread count, and results come back
//! in index order, so a parallel run is bit-identical to a serial one.

use std::sync::atomic::{AtomicUsize, Ordering};

/// The environment variable that sets the worker count of every command with `--threads`
/// when the flag is not given.
pub const THREADS_ENV: &str = "TRACKSIM_THREADS";

/// Parses a worker count (`--threads`, [`THREADS_ENV`]): a whole number, at least 1.
pub fn parse_threads(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err(format!(
            "expected a whole number of worker threads, at least 1, found `{s}`"
        )),
    }
}

/// The number of worker threads to use by default: the machine's available parallelism.
pub fn default_threads() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
}

/// The asked thread count, or [`default_threads`] when none was asked.
pub fn threads_or_default(asked: Option<usize>) -> usize {
    asked.unwrap_or_else(default_threads)
}

/// `(0..n).map(f)` on up to `threads` scoped threads. Items are handed out one at a time from a
/// shared counter, so uneven items (a slow lap, an expensive table row) balance themselves.
pub fn map<T: Send>(n: usize, threads: usize, f: impl Fn(usize) -> T + Sync) -> Vec<T> {
    let threads = threads.clamp(1, n.max(1));
    if threads == 1 {
        return (0..n).map(f).collect();
    }
    let next = AtomicUsize::new(0);
    let mut parts: Vec<Vec<(usize, T)>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                s.spawn(|| {
                    let mut out = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        if i >= n {
                            break out;
                        }
                        out.push((i, f(i)));
                    }
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a parallel worker panicked"))
            .collect()
    });
    let mut all: Vec<(usize, T)> = parts.drain(..).flatten().collect();
    all.sort_by_key(|(i, _)| *i);
    all.into_iter().map(|(_, t)| t).collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn parallel_map_keeps_order_and_values() {
        let serial = super::map(100, 1, |i| i * i);
        let par = super::map(100, 4, |i| i * i);
        assert_eq!(serial, par);
        assert_eq!(par[7], 49);
        assert!(super::map(0, 3, |i| i).is_empty());
    }

    #[test]
    fn thread_counts_parse_as_whole_numbers_from_one() {
        assert_eq!(super::parse_threads("8"), Ok(8));
        assert_eq!(super::parse_threads(" 1 "), Ok(1));
        for bad in ["0", "-2", "two", "", "1.5"] {
            let e = super::parse_threads(bad).unwrap_err();
            assert!(e.contains(&format!("`{bad}`")), "{e}");
        }
    }
}
