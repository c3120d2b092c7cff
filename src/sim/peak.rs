//! Peaks of a curve: the largest single value, and the largest of a moving average.

/// Index of the value of largest magnitude, spikes included: the first of equal ones
/// (`None` for no value; NaN values are passed over).
pub fn largest(values: &[f64]) -> Option<usize> {
    let mut best: Option<usize> = None;
    for (k, v) in values.iter().enumerate() {
        if !v.is_nan() && best.is_none_or(|b| v.abs() > values[b].abs()) {
            best = Some(k);
        }
    }
    best
}

/// The magnitude of `f` averaged over `x ± half_window` at every row (`x` non-decreasing,
/// same units as `half_window`): `m_k = mean{ |f_j| : |x_j − x_k| ≤ half_window }`.
pub fn moving_magnitude(f: &[f64], x: &[f64], half_window: f64) -> Vec<f64> {
    let (mut lo, mut hi, mut sum) = (0, 0, 0.0);
    (0..f.len().min(x.len()))
        .map(|k| {
            while hi < f.len() && x[hi] <= x[k] + half_window {
                sum += f[hi].abs();
                hi += 1;
            }
            while lo < hi && x[lo] < x[k] - half_window {
                sum -= f[lo].abs();
                lo += 1;
            }
            sum / (hi - lo).max(1) as f64
        })
        .collect()
}

/// The peak of `|f|` averaged over `x ± half_window`: `(row, averaged magnitude)`, so that
/// short dynamic spikes (crack events, sliding) do not count as the capacity.
pub fn smoothed_peak(f: &[f64], x: &[f64], half_window: f64) -> Option<(usize, f64)> {
    let m = moving_magnitude(f, x, half_window);
    largest(&m).map(|k| (k, m[k]))
}

/// The magnitude of `f` averaged over `x ± half_window` at the row nearest to `at`, or
/// `None` when `at` lies outside the rows' range of `x` (a curve that stopped short of it).
pub fn moving_magnitude_at(f: &[f64], x: &[f64], half_window: f64, at: f64) -> Option<f64> {
    let n = f.len().min(x.len());
    if n == 0 || !(at >= x[0] && at <= x[n - 1]) {
        return None;
    }
    let k = (0..n).min_by(|&a, &b| (x[a] - at).abs().total_cmp(&(x[b] - at).abs()))?;
    moving_magnitude(&f[..n], &x[..n], half_window)
        .get(k)
        .copied()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn largest_keeps_the_sign_and_skips_nan() {
        assert_eq!(largest(&[]), None);
        assert_eq!(largest(&[1.0, -3.0, 2.0]), Some(1));
        assert_eq!(largest(&[f64::NAN, 0.5]), Some(1));
        assert_eq!(largest(&[2.0, -2.0]), Some(0));
    }

    /// A plateau of 10 with a one-row spike of 30: the spike is the largest value, the
    /// smoothed peak stays within the spike's share of the window.
    #[test]
    fn a_spike_is_averaged_out() {
        let x: Vec<f64> = (0..101).map(|k| k as f64 * 0.01).collect(); // 0 … 1 mm
        let mut f = vec![10.0; 101];
        f[50] = 30.0;
        assert_eq!(largest(&f), Some(50));
        let (k, p) = smoothed_peak(&f, &x, 0.125).unwrap();
        // the window holds 25 rows (12 on either side): 24 of 10 and the spike, (240 + 30)/25
        assert!((p - 10.8).abs() < 1e-12, "{p} at {k}");
        assert!((x[k] - 0.5).abs() <= 0.125 + 1e-12);
    }

    /// On a straight rise the average lags the end by half a window: a window of width w
    /// at the end holds the last w/2 of the curve only.
    #[test]
    fn a_ramp_peaks_at_its_end() {
        let x: Vec<f64> = (0..=100).map(|k| k as f64 * 0.01).collect();
        let f: Vec<f64> = x.iter().map(|v| -2.0 * v).collect();
        let (k, p) = smoothed_peak(&f, &x, 0.1).unwrap();
        assert_eq!(k, 100);
        // mean of 2x over x in [0.9, 1.0], 11 rows: 1.9
        assert!((p - 1.9).abs() < 1e-9, "{p}");
    }

    /// On the ramp |f| = 2x the average about an interior row is the ramp's value there,
    /// and a point past the curve's end has none.
    #[test]
    fn the_average_at_a_point_of_a_ramp_is_its_value() {
        let x: Vec<f64> = (0..=100).map(|k| k as f64 * 0.01).collect();
        let f: Vec<f64> = x.iter().map(|v| -2.0 * v).collect();
        let m = moving_magnitude_at(&f, &x, 0.1, 0.5).unwrap();
        assert!((m - 1.0).abs() < 1e-12, "{m}");
        // the row nearest to 0.504 is 0.50
        assert!((moving_magnitude_at(&f, &x, 0.1, 0.504).unwrap() - 1.0).abs() < 1e-12);
        assert_eq!(moving_magnitude_at(&f, &x, 0.1, 1.2), None);
        assert_eq!(moving_magnitude_at(&[], &[], 0.1, 0.0), None);
    }
}
