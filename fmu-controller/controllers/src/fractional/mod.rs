//! Grunwald-Letnikov fractional operators of order 0 <= alpha <= 1 (docs/models.md, "The controllers": fractional memory).
//!
//! `y_k = h^{-a} sum_{j=0..k} w_j u_{k-j}`, `w_0 = 1`, `w_j = w_{j-1} (1 - (a + 1)/j)`, with
//! `a = alpha` for the derivative D^alpha and `a = -alpha` for the integral I^alpha.
//!
//! The sample u_k is the input at t_k = k h, u_j = 0 for j < 0 (the operator starts at t = 0),
//! so y_k approximates the Riemann-Liouville D^alpha / I^alpha at t_k to O(h). The integer
//! limits are exact: order 0 is the identity, D^1 the backward difference
//! `(u_k - u_{k-1})/h`, I^1 the rectangle sum `h sum_{j<=k} u_j`.
//!
//! Two engines with the same interface:
//! - [`FullGl`]: the exact full-memory sum, the test oracle (cost and memory grow with k);
//! - [`BoundedGl`]: fixed-size state (at most [`MAX_STATE_FLOATS`] floats), the engine the
//!   controllers use: exact window of the last 16 samples + a sum-of-exponentials tail from
//!   the Beta-integral representation of the weights (see `bounded.rs`), matching [`FullGl`]
//!   to ~1e-9 relative over the accuracy horizon ([`BoundedConfig::horizon`]).
//!
//! Measured with the default [`BoundedConfig`] at h = 1 ms (max |y_bounded - y_full| / max
//! |y_full|, orders 0.2..0.8, both kinds, smooth/step/noise inputs; `cargo test -p controllers
//! fractional -- --nocapture`): <= 4e-11 over 60 s, <= 1.1e-9 over 600 s. State: 89 floats
//! (16 samples + 73 modal sums); about 160 multiply-adds and 30 ns per step, independent of t
//! (`cargo run --release --example fractional_bench -p controllers`, whose figures include
//! ~20 ns for the input; full GL: ~18 us at 60 s).

mod bounded;
mod full_gl;
#[cfg(test)]
mod tests;

pub use bounded::{BoundedConfig, BoundedGl, MAX_STATE_FLOATS, MAX_WINDOW};
pub use full_gl::FullGl;

/// Which fractional operator: derivative D^alpha or integral I^alpha.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Kind {
    Derivative,
    Integral,
}

/// Signed GL exponent `a`: `+alpha` for D^alpha, `-alpha` for I^alpha.
pub fn gl_exponent(kind: Kind, order: f64) -> f64 {
    match kind {
        Kind::Derivative => order,
        Kind::Integral => -order,
    }
}

/// Error for an operator that cannot be built, or a serialized operator state that is not
/// one [`BoundedGl`] could have reached.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OperatorError {
    #[error("fractional order must be in [0, 1], got {0}")]
    OrderOutOfRange(f64),
    #[error("sample period h must be finite and > 0, got {0}")]
    SamplePeriodNotPositive(f64),
    #[error("bounded GL window must be in 1..={MAX_WINDOW}, got {0}")]
    WindowOutOfRange(usize),
    #[error("bounded GL log_spacing must be in [0.05, 2], got {0}")]
    LogSpacingOutOfRange(f64),
    #[error("bounded GL horizon must be finite and > 0 s, got {0}")]
    HorizonNotPositive(f64),
    /// The configuration needs more modal sums than the state may hold.
    #[error(
        "bounded GL needs more than {max_modes} modes (window {window}, log_spacing {log_spacing}, \
         horizon {horizon} s = {horizon_steps:e} steps at h = {h} s) but the state is limited to \
         {MAX_STATE_FLOATS} floats: reduce the horizon or the window, or increase log_spacing"
    )]
    TooManyModes { max_modes: usize, window: usize, log_spacing: f64, horizon: f64, horizon_steps: f64, h: f64 },
    #[error("bounded GL coefficients are not finite for order {order}, h = {h} s")]
    CoefficientsNotFinite { order: f64, h: f64 },
    /// A serialized state whose order, step or configuration is rejected.
    #[error("invalid BoundedGl state: {0}")]
    StateParameters(Box<OperatorError>),
    #[error("invalid BoundedGl state: expected ring length {expected} but got {got}")]
    StateRingLength { expected: usize, got: usize },
    #[error("invalid BoundedGl state: expected {expected} modal sums but got {got}")]
    StateModalLength { expected: usize, got: usize },
    #[error("invalid BoundedGl state: expected ring head < {bound} but got {head}")]
    StateHead { bound: usize, head: usize },
    #[error("invalid BoundedGl state: ring[{index}] is not finite ({value})")]
    StateRingNotFinite { index: usize, value: f64 },
    #[error("invalid BoundedGl state: modal[{index}] is not finite ({value})")]
    StateModalNotFinite { index: usize, value: f64 },
}

/// Checks the order and the sample period shared by both engines.
pub(crate) fn check_order_and_step(order: f64, h: f64) -> Result<(), OperatorError> {
    if !(0.0..=1.0).contains(&order) {
        return Err(OperatorError::OrderOutOfRange(order));
    }
    if !(h.is_finite() && h > 0.0) {
        return Err(OperatorError::SamplePeriodNotPositive(h));
    }
    Ok(())
}
