//! Second-order command filter: gives the attitude loop reference angles together with their
//! first and second derivatives (docs/models.md, "The controllers", eqs. 21-23 need `Phidot^r`, `Phiddot^r`).
//!
//! Continuous model per channel: `xddot = wn^2 (r - x) - 2 zeta wn xdot`. It is discretised
//! exactly for a zero-order-hold input (`[x, xdot]_{k+1} = Ad [x, xdot]_k + Bd r_k`, with
//! `Ad`, `Bd` from the matrix exponential of the augmented system, computed once in `new`), so
//! the filter is stable and exact for any `wn h`. The output after pushing `r_k` is the state at
//! `t_{k+1}` and `xddot = wn^2 (r_k - x) - 2 zeta wn xdot` evaluated on it.

use crate::{ParameterError, check_nonnegative, check_positive};

/// Parameters of the command filter.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CommandFilterParams {
    /// Natural frequency `wn`, rad/s (default 50: well above the position loop's bandwidth
    /// (about 1-2 rad/s), far below the Nyquist rate at h = 1 ms; 50 gave lower attitude
    /// errors than 30 on the exact plant).
    pub natural_frequency: f64,
    /// Damping ratio `zeta`, dimensionless (default 1: no overshoot).
    pub damping: f64,
}

impl Default for CommandFilterParams {
    fn default() -> Self {
        Self { natural_frequency: 50.0, damping: 1.0 }
    }
}

/// Filtered value and its first two derivatives.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FilterOutput {
    /// `x`, in the unit of the input.
    pub value: f64,
    /// `xdot`, unit/s.
    pub rate: f64,
    /// `xddot`, unit/s^2.
    pub acc: f64,
}

/// One channel of the second-order command filter. All dynamic state is in fields.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CommandFilter {
    wn: f64,
    zeta: f64,
    /// Discrete transition matrix `Ad = e^{A h}`.
    ad: [[f64; 2]; 2],
    /// Discrete input vector `Bd = int_0^h e^{A s} ds B`.
    bd: [f64; 2],
    /// Filtered value `x`.
    x: f64,
    /// Its rate `xdot`.
    xdot: f64,
    /// False until the first sample, which initialises `x = r`, `xdot = 0` (no start transient).
    initialized: bool,
}

impl CommandFilter {
    /// Builds the filter for sample period `h` (s).
    pub fn new(params: CommandFilterParams, h: f64) -> Result<Self, ParameterError> {
        check_positive("command_filter.natural_frequency", params.natural_frequency)?;
        check_nonnegative("command_filter.damping", params.damping)?;
        check_positive("sample period h", h)?;
        let wn = params.natural_frequency;
        let zeta = params.damping;
        let m = [[0.0, 1.0, 0.0], [-wn * wn, -2.0 * zeta * wn, wn * wn], [0.0, 0.0, 0.0]];
        let e = expm3(m, h);
        Ok(Self {
            wn,
            zeta,
            ad: [[e[0][0], e[0][1]], [e[1][0], e[1][1]]],
            bd: [e[0][2], e[1][2]],
            x: 0.0,
            xdot: 0.0,
            initialized: false,
        })
    }

    /// Pushes the raw command `r_k` and returns the filtered value and its derivatives.
    pub fn step(&mut self, r: f64) -> FilterOutput {
        if !self.initialized {
            self.x = r;
            self.xdot = 0.0;
            self.initialized = true;
        } else {
            let x = self.ad[0][0] * self.x + self.ad[0][1] * self.xdot + self.bd[0] * r;
            let xdot = self.ad[1][0] * self.x + self.ad[1][1] * self.xdot + self.bd[1] * r;
            self.x = x;
            self.xdot = xdot;
        }
        FilterOutput {
            value: self.x,
            rate: self.xdot,
            acc: self.wn * self.wn * (r - self.x) - 2.0 * self.zeta * self.wn * self.xdot,
        }
    }

    /// Back to the state before the first sample.
    pub fn reset(&mut self) {
        self.x = 0.0;
        self.xdot = 0.0;
        self.initialized = false;
    }
}

/// `e^{M t}` for a 3x3 matrix: scaling and squaring with a 16-term Taylor series.
fn expm3(m: [[f64; 3]; 3], t: f64) -> [[f64; 3]; 3] {
    let norm: f64 = m.iter().map(|r| r.iter().map(|v| (v * t).abs()).sum::<f64>()).fold(0.0, f64::max);
    let mut squarings = 0;
    let mut scale = t;
    while norm * (scale / t) > 0.25 {
        scale *= 0.5;
        squarings += 1;
    }
    let a: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| m[i][j] * scale));
    let mul = |x: &[[f64; 3]; 3], y: &[[f64; 3]; 3]| -> [[f64; 3]; 3] {
        std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| x[i][k] * y[k][j]).sum()))
    };
    let mut result = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut term = result;
    for n in 1..=16 {
        term = mul(&term, &a);
        for i in 0..3 {
            for j in 0..3 {
                term[i][j] /= n as f64;
                result[i][j] += term[i][j];
            }
        }
    }
    for _ in 0..squarings {
        result = mul(&result, &result);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Max |rate - mean slope| and |acc - backward difference of rate| after the start
    /// transient, and max |rate| and the final tracking error, for sample period h.
    fn finite_difference_errors(h: f64) -> (f64, f64, f64, f64) {
        let mut f = CommandFilter::new(CommandFilterParams::default(), h).unwrap();
        let input = |t: f64| 0.2 * libm::sin(1.3 * t) + 0.05 * libm::cos(4.0 * t);
        let n = (4.0 / h) as usize;
        let out: Vec<FilterOutput> = (0..n).map(|k| f.step(input(k as f64 * h))).collect();
        let (mut rate_err, mut acc_err, mut max_rate) = (0.0_f64, 0.0_f64, 0.0_f64);
        for k in (0.5 / h) as usize..n {
            // out[k] is the state at t_{k+1}, reached from out[k-1] under the held input r_k
            let rate_fd = (out[k].value - out[k - 1].value) / h;
            let acc_fd = (out[k].rate - out[k - 1].rate) / h;
            rate_err = rate_err.max((rate_fd - 0.5 * (out[k].rate + out[k - 1].rate)).abs());
            acc_err = acc_err.max((acc_fd - out[k].acc).abs());
            max_rate = max_rate.max(out[k].rate.abs());
        }
        let lag = 2.0 / CommandFilterParams::default().natural_frequency; // 2 zeta / wn
        let track = (out[n - 1].value - input(n as f64 * h - lag)).abs();
        (rate_err, acc_err, max_rate, track)
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let wn: f64 = CommandFilterParams::default().natural_frequency;
        let mut acc_errs = Vec::new();
        for h in [1e-3, 1e-4] {
            let (rate_err, acc_err, max_rate, track) = finite_difference_errors(h);
            // trapezoid rule on x: O(h^2)
            assert!(rate_err < 1e-3 * max_rate, "h={h}: rate error {rate_err} (max |rate| {max_rate})");
            // `acc` is the end-of-interval value; under the held input it drifts by
            // wn^2 |xdot| h over one interval, so the mean slope differs by about half that.
            let bound = 0.6 * wn * wn * h * max_rate;
            assert!(acc_err < bound, "h={h}: acc error {acc_err} > {bound}");
            assert!(track < 5e-3, "h={h}: lagged tracking error {track}");
            acc_errs.push(acc_err);
        }
        // first-order convergence of acc in h
        assert!(acc_errs[1] < 0.15 * acc_errs[0], "{acc_errs:?}");
    }

    #[test]
    fn step_response_matches_continuous_solution() {
        // zeta = 1: x(t) = 1 - (1 + wn t) e^{-wn t} for a unit step from rest.
        let h = 1e-3;
        let wn = 30.0;
        let mut f = CommandFilter::new(CommandFilterParams { natural_frequency: wn, damping: 1.0 }, h).unwrap();
        f.step(0.0);
        for k in 1..=500 {
            let o = f.step(1.0);
            let t = k as f64 * h;
            let x = 1.0 - (1.0 + wn * t) * libm::exp(-wn * t);
            let xd = wn * wn * t * libm::exp(-wn * t);
            assert!((o.value - x).abs() < 1e-12, "k={k}: {} vs {x}", o.value);
            assert!((o.rate - xd).abs() < 1e-10);
        }
    }

    #[test]
    fn first_sample_initialises_without_transient() {
        let mut f = CommandFilter::new(CommandFilterParams::default(), 1e-3).unwrap();
        let o = f.step(0.3);
        assert_eq!((o.value, o.rate, o.acc), (0.3, 0.0, 0.0));
        let o = f.step(0.3);
        assert!((o.value - 0.3).abs() < 1e-15 && o.rate.abs() < 1e-12);
    }
}
