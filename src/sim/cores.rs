//! How many cores other processes keep busy, from the kernel's counters (Linux), so that
//! a run's thread team can shrink while they do: a member whose core is taken stalls
//! every stage's barrier, and two threads then step slower than one.
//!
//! Over a window, with the counters of `/proc/stat` (all cores) and `/proc/self/stat`
//! (this process):
//!
//! ```text
//! other = (Δbusy − Δown) / Δtotal · cores,    busy = user + system + irq + softirq + steal
//! ```
//!
//! Time of processes with a raised nice value (the `nice` column) is not counted: the
//! scheduler gives this run their cores when it needs them. Elsewhere than on Linux
//! nothing is measured and the team keeps every member.

/// One reading of the counters (clock ticks).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Counters {
    total: u64,
    busy: u64,
    own: u64,
    /// The machine's cores (the `cpuN` lines).
    pub cores: usize,
}

/// The counters now, if the system has them.
pub(crate) fn read() -> Option<Counters> {
    let stat = std::fs::read_to_string("/proc/stat").ok()?;
    let own = std::fs::read_to_string("/proc/self/stat").ok()?;
    parse(&stat, &own)
}

/// [`Counters`] from the texts of `/proc/stat` and `/proc/self/stat`.
fn parse(stat: &str, own: &str) -> Option<Counters> {
    let line = stat.lines().find(|l| l.starts_with("cpu "))?;
    let f: Vec<u64> = line
        .split_whitespace()
        .skip(1)
        .take(8)
        .map(|v| v.parse().ok())
        .collect::<Option<_>>()?;
    let [user, niced, system, idle, iowait, irq, softirq, steal] = f[..] else {
        return None;
    };
    // the fields after the command name, which is in parentheses and may hold spaces
    let rest: Vec<&str> = own.rsplit_once(')')?.1.split_whitespace().collect();
    let field = |k: usize| rest.get(k - 3).and_then(|v| v.parse::<i64>().ok());
    let (utime, stime, nice) = (field(14)?, field(15)?, field(19)?);
    Some(Counters {
        total: user + niced + system + idle + iowait + irq + softirq + steal,
        busy: user + system + irq + softirq + steal,
        // a niced run's own time is in the nice column, not in `busy`
        own: if nice > 0 {
            0
        } else {
            (utime + stime).max(0) as u64
        },
        cores: stat
            .lines()
            .filter(|l| l.starts_with("cpu") && l.as_bytes().get(3).is_some_and(u8::is_ascii_digit))
            .count()
            .max(1),
    })
}

/// Cores that other processes kept busy between two readings, on a machine of `cores`.
pub(crate) fn other_busy(before: Counters, after: Counters, cores: usize) -> f64 {
    let total = after.total.saturating_sub(before.total);
    if total == 0 {
        return 0.0;
    }
    let busy = after.busy.saturating_sub(before.busy);
    let own = after.own.saturating_sub(before.own);
    (busy.saturating_sub(own) as f64 / total as f64 * cores as f64).max(0.0)
}

/// The team members to keep when `other` cores are busy elsewhere on `cores`: the free
/// cores, rounded up from 0.6 of one, at least 1 and at most `members`.
pub(crate) fn members_for(other: f64, cores: usize, members: usize) -> usize {
    let free = cores as f64 - other;
    ((free + 0.4).floor() as usize).clamp(1, members.max(1))
}

#[cfg(test)]
mod tests {
    use super::*;

    const OWN: &str = "4242 (fdem (a run)) R 1 2 3 4 5 6 7 8 9 10 300 100 0 0 20 0 3 0";

    /// Two readings 1,000 ticks apart on two cores: the machine was busy for 1,600 of
    /// them (`user + system + steal`), this process for 800 (utime 300 → 900, stime 100
    /// → 300), so others kept 0.8 of 2 cores busy; a niced process's time is not theirs.
    #[test]
    fn other_processes_busy_cores_from_the_counters() {
        let a = parse("cpu  1000 50 500 3000 0 0 0 0 0 0\ncpu0 1 1 1 1\n", OWN).unwrap();
        let own_after = OWN.replace(" 300 100 ", " 900 300 ");
        let b = parse("cpu  2400 250 600 3000 0 0 0 100 0 0\n", &own_after).unwrap();
        assert_eq!(b.total - a.total, 1800);
        assert_eq!((a.cores, b.cores), (1, 1));
        let other = other_busy(a, b, 2);
        assert!((other - 2.0 * 800.0 / 1800.0).abs() < 1e-12, "{other}");
        let niced = parse(
            "cpu  1000 50 500 3000 0 0 0 0\n",
            &OWN.replace(" 20 0 3", " 20 5 3"),
        )
        .unwrap();
        assert_eq!(niced.own, 0);
        assert!(parse("cpu  1 2 3\n", OWN).is_none());
    }

    #[test]
    fn members_follow_the_free_cores() {
        assert_eq!(members_for(0.0, 2, 2), 2);
        assert_eq!(members_for(0.3, 2, 2), 2);
        assert_eq!(members_for(0.9, 2, 2), 1);
        assert_eq!(members_for(2.0, 2, 2), 1);
        assert_eq!(members_for(2.0, 8, 8), 6);
        assert_eq!(members_for(0.0, 8, 4), 4);
    }
}
