//! Repeated benchmark runs with the thread counts alternating: best and median of each.

/// Every run of a repeated benchmark, in the order they ran.
#[derive(Clone, Debug, PartialEq)]
pub struct Repeated {
    /// What was run (the reference scene or a case), for the report's first line.
    pub what: String,
    /// `(threads, triangle-steps per second, wall time in s)` of every run.
    pub runs: Vec<(usize, f64, f64)>,
}

impl Repeated {
    /// The thread counts in the order they first ran.
    pub fn thread_counts(&self) -> Vec<usize> {
        let mut seen = vec![];
        for &(t, ..) in &self.runs {
            if !seen.contains(&t) {
                seen.push(t);
            }
        }
        seen
    }

    /// Best and median triangle-steps per second of the runs on `threads` (the median
    /// of an even count is the mean of the two middle runs).
    pub fn best_and_median(&self, threads: usize) -> Option<(f64, f64)> {
        let mut r: Vec<f64> = self
            .runs
            .iter()
            .filter(|(t, ..)| *t == threads)
            .map(|(_, rate, _)| *rate)
            .collect();
        if r.is_empty() {
            return None;
        }
        r.sort_by(f64::total_cmp);
        let n = r.len();
        let median = if n % 2 == 1 {
            r[n / 2]
        } else {
            0.5 * (r[n / 2 - 1] + r[n / 2])
        };
        Some((r[n - 1], median))
    }
}

impl std::fmt::Display for Repeated {
    /// Every run, then best and median per thread count and the median speed-up over the
    /// first count; the median of the last count alone on the last line.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(f, "{}, runs alternating between thread counts:", self.what)?;
        for (k, (t, rate, wall)) in self.runs.iter().enumerate() {
            writeln!(
                f,
                "  run {:>2}, {t} threads: {rate:.4e} triangle-steps/s, {wall:.2} s",
                k + 1
            )?;
        }
        let counts = self.thread_counts();
        let first = counts.first().and_then(|&t| self.best_and_median(t));
        let mut last = 0.0;
        for &t in &counts {
            let Some((best, median)) = self.best_and_median(t) else {
                continue;
            };
            let n = self.runs.iter().filter(|r| r.0 == t).count();
            write!(
                f,
                "{t} threads: best {best:.4e}, median {median:.4e} triangle-steps/s ({n} runs)"
            )?;
            match first {
                Some((_, m0)) if t != counts[0] => {
                    writeln!(f, "; median {:.2} x {} threads", median / m0, counts[0])?
                }
                _ => writeln!(f)?,
            }
            last = median;
        }
        writeln!(f, "triangle-steps/s")?;
        write!(f, "{last:.0}")
    }
}

/// Runs `run` `rounds` times on each of `threads` (a pool of that size each, the counts
/// alternating within a round); `run` returns its triangle-steps per second and wall time.
pub fn repeat(
    what: &str,
    rounds: usize,
    threads: &[usize],
    run: impl Fn() -> crate::Result<(f64, f64)> + Sync,
) -> crate::Result<Repeated> {
    let mut runs = vec![];
    for _ in 0..rounds {
        for &t in threads {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .map_err(|e| crate::FdemError::Invalid(format!("a pool of {t} threads: {e}")))?;
            let (rate, wall) = pool.install(&run)?;
            runs.push((t, rate, wall));
        }
    }
    Ok(Repeated {
        what: what.to_string(),
        runs,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn best_and_median_per_thread_count() {
        let r = Repeated {
            what: "test".into(),
            runs: vec![
                (1, 3.0, 1.0),
                (2, 5.0, 1.0),
                (1, 1.0, 1.0),
                (2, 7.0, 1.0),
                (1, 2.0, 1.0),
                (2, 6.2, 1.0),
                (2, 8.0, 1.0),
            ],
        };
        assert_eq!(r.thread_counts(), vec![1, 2]);
        assert_eq!(r.best_and_median(1), Some((3.0, 2.0)));
        assert_eq!(r.best_and_median(2), Some((8.0, 6.6)));
        assert_eq!(r.best_and_median(3), None);
        let text = r.to_string();
        assert!(text.contains("median 3.30 x 1 threads"), "{text}");
        assert_eq!(text.lines().last(), Some("7"));
    }

    #[test]
    fn runs_alternate_between_the_pools() {
        let r = repeat("count", 2, &[1, 2], || {
            Ok((rayon::current_num_threads() as f64, 0.0))
        })
        .unwrap();
        let threads: Vec<usize> = r.runs.iter().map(|r| r.0).collect();
        let rates: Vec<f64> = r.runs.iter().map(|r| r.1).collect();
        assert_eq!(threads, vec![1, 2, 1, 2]);
        assert_eq!(rates, vec![1.0, 2.0, 1.0, 2.0]);
    }
}
