//! Fixed internal sub-steps for any communication step.

/// Splits a communication step `h` into `n` equal sub-steps no longer than `max_step`:
/// `n = ceil(h / max_step)`, robust to round-off (0.001 / 0.001 gives 1, not 2).
pub fn split(h: f64, max_step: f64) -> (usize, f64) {
    let ratio = h / max_step;
    let n = (ratio - 1e-9 * ratio.max(1.0)).ceil().max(1.0) as usize;
    (n, h / n as f64)
}

#[cfg(test)]
mod tests {
    use super::split;

    #[test]
    fn exact_multiples_and_fractions() {
        assert_eq!(split(0.001, 0.001), (1, 0.001));
        assert_eq!(split(0.01, 0.001).0, 10);
        assert_eq!(split(0.0005, 0.001), (1, 0.0005));
        assert_eq!(split(0.0015, 0.001).0, 2);
        assert_eq!(split(0.1 + 0.2, 0.1).0, 3);
    }
}
