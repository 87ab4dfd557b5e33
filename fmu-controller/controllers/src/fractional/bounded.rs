//! Bounded-memory Grunwald-Letnikov engine: exact short window + sum-of-exponentials tail.
//!
//! # The representation
//!
//! With the signed exponent `a` (`+alpha` for D^alpha, `-alpha` for I^alpha) the GL weights
//! are `w_j = (-1)^j binom(a, j) = Gamma(j - a) / (Gamma(-a) Gamma(j + 1))`. Euler's Beta
//! integral `B(x, y) = Gamma(x) Gamma(y) / Gamma(x + y) = int_0^1 t^{x-1} (1-t)^{y-1} dt`
//! with `x = j - a`, `y = 1 + a`, the substitution `t = e^{-s}` and the reflection formula
//! `Gamma(-a) Gamma(1 + a) = -pi / sin(pi a)` give, for 0 < |a| < 1,
//!
//! ```text
//! w_j = -(sin(pi a)/pi) B(j - a, 1 + a)
//!     = -(sin(pi a)/pi) int_0^inf e^{-s j} e^{a s} (1 - e^{-s})^a ds,
//! ```
//!
//! valid whenever `j - a > 0` and `1 + a > 0`:
//! - derivative (0 < a < 1): for j >= 1; `-sin(pi a) < 0`, so every w_j (j >= 1) is negative;
//!   the integrand is bounded (`~ s^a` at 0);
//! - integral (a = -mu, 0 < mu < 1): for every j >= 0; `-sin(pi a) = sin(pi mu) > 0`, so the
//!   weights are positive, `w_j = (sin(pi mu)/pi) B(j + mu, 1 - mu)`; `(1 - e^{-s})^{-mu}` is
//!   real and positive for s > 0 (no branch issue) and the integrand has the integrable
//!   singularity `s^{-mu}` at 0, whose slow decay in log s is handled by the lumped mode below.
//!
//! The tail only uses j >= W >= 1, so one formula serves both signs. The integer limits
//! (a = 0, a = +1, a = -1, where `sin(pi a) = 0` and the Beta integral degenerates) are exact
//! special cases: identity, backward difference, rectangle (running) sum.
//!
//! # The discretisation
//!
//! In `x = ln s` the integrand `e^{(1+a) x} e^{a s} ((1 - e^{-s})/s)^a e^{-j e^x}` is analytic
//! in a strip around the real axis and decays on both sides, so the trapezoid rule with step
//! `dx` converges geometrically, error ~ `exp(-c / dx)` (Trefethen & Weideman, "The
//! exponentially convergent trapezoidal rule", SIAM Review 56(3), 2014; the same construction
//! for the continuous kernel `t^{-beta}` is W. McLean, "Exponential sum approximations for
//! t^{-beta}", Contemporary Computational Mathematics, Springer 2018). Each node `s_n` becomes
//! one mode, a first-order recursion, so
//!
//! ```text
//! y_k = h^{-a} [ sum_{j<W} w_j u_{k-j}  +  sum_n b_n Z_{n,k} ],
//! Z_{n,k} = e^{-s_n} Z_{n,k-1} + u_{k-W} = sum_{j>=W} e^{-s_n (j-W)} u_{k-j},
//! b_n = c_n e^{-s_n W},   c_n = -(sin(pi a)/pi) dx s_n e^{a s_n} (1 - e^{-s_n})^a.
//! ```
//!
//! - The first W weights are the exact GL weights (the same recurrence as [`super::FullGl`]).
//! - Nodes `x_n = ln s_min + n dx`, n = 0, 1, ... up to where `|b_n|` falls below
//!   `1e-17 max |b_m|` (about `s = 3` for W = 16).
//! - `s_min = 1e-4 / N`, `N = max(horizon / h, 1e6)` steps. Every node below `s_min` (the
//!   infinite left end of the trapezoid sum, summed exactly as a geometric series once
//!   `s < 1e-30`) is lumped into one mode whose weight and rate match the zeroth and first
//!   moments of the lumped nodes, `C = sum c_n`, `sigma = sum c_n s_n / C`: the error of that is
//!   second order in `j s_min` and stays below the trapezoid error for j <= 10 N; beyond the
//!   horizon the accuracy degrades gracefully (measured on the weights with a numpy prototype
//!   of the same construction: ~1e-6 at 100 N, ~1e-4 at 1000 N for integrals) instead of
//!   failing abruptly.
//!
//! With the defaults (W = 16, dx = 0.4, horizon 1e5 s) at h = 1 ms there are 72 modes + 1
//! lumped mode and 89 floats of state; the tail weights match the exact ones to a few 1e-9
//! relative for all j up to the horizon.

use super::{Kind, OperatorError, check_order_and_step, gl_exponent};

/// Upper bound on the dynamic state (ring buffer + modal sums) of one operator, in f64.
pub const MAX_STATE_FLOATS: usize = 128;

/// Largest exact window accepted by [`BoundedConfig`].
pub const MAX_WINDOW: usize = 64;

/// Lumping threshold: nodes with `s < LUMP_TAU / N` form the single lumped mode.
const LUMP_TAU: f64 = 1e-4;
/// Minimum accuracy horizon in steps, whatever `horizon / h` is.
const MIN_HORIZON_STEPS: f64 = 1e6;
/// Fast modes (s > 1) are dropped once `|b_n| <= DROP_REL max_m |b_m|`.
const DROP_REL: f64 = 1e-17;
/// Modal sums below this magnitude are flushed to zero (see [`flush_tiny`]).
const FLUSH_BELOW: f64 = 1e-200;
/// Between two flushes no modal sum decays below this magnitude (far above the subnormal
/// range, 2.2e-308); this sets [`Coefficients::flush_period`].
const DECAY_FLOOR: f64 = 1e-300;
/// Below this node value the remaining trapezoid nodes are summed as a geometric series.
const GEOMETRIC_BELOW: f64 = 1e-30;

/// Discretisation parameters of [`BoundedGl`]. Coefficients depend only on
/// (kind, order, h, config); the defaults give ~1e-9 weight accuracy up to the horizon.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BoundedConfig {
    /// Exact window W: the weights w_0..w_{W-1} are applied to stored samples (1..=64).
    pub window: usize,
    /// Trapezoid node spacing dx in `ln s` (0.05..=2). Error ~ `exp(-c/dx)`.
    pub log_spacing: f64,
    /// Accuracy horizon, s: the sum-of-exponentials tail is accurate for `t <= horizon`
    /// (at least 1e6 steps), degrading slowly beyond it.
    pub horizon: f64,
}

impl Default for BoundedConfig {
    fn default() -> Self {
        Self { window: 16, log_spacing: 0.4, horizon: 1e5 }
    }
}

impl BoundedConfig {
    /// Checks the ranges documented on the fields.
    pub fn validate(&self) -> Result<(), OperatorError> {
        if !(1..=MAX_WINDOW).contains(&self.window) {
            return Err(OperatorError::WindowOutOfRange(self.window));
        }
        if !(0.05..=2.0).contains(&self.log_spacing) {
            return Err(OperatorError::LogSpacingOutOfRange(self.log_spacing));
        }
        if !(self.horizon.is_finite() && self.horizon > 0.0) {
            return Err(OperatorError::HorizonNotPositive(self.horizon));
        }
        Ok(())
    }
}

/// How a given (kind, order) is evaluated. Integer orders are exact special cases.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Method {
    /// Order 0: `y_k = u_k`.
    Identity,
    /// Derivative of order 1: `y_k = (u_k - u_{k-1}) / h`; ring holds u_{k-1}.
    BackwardDifference,
    /// Integral of order 1: `y_k = h sum_{j<=k} u_j`; modal[0] holds the sum.
    RunningSum,
    /// 0 < order < 1: exact window + sum-of-exponentials tail.
    WindowTail,
}

impl Method {
    /// How many copies of the ring the dynamic state keeps: the window engine stores it twice
    /// (see [`Dynamic::ring`]).
    fn ring_copies(self) -> usize {
        if self == Method::WindowTail { 2 } else { 1 }
    }
}

/// Everything derived from (kind, order, h, config); recomputed, never serialized.
#[derive(Debug, Clone)]
struct Coefficients {
    method: Method,
    /// `h^{-a}`.
    scale: f64,
    /// Exact GL weights in reverse, w_{W-1}..w_0 (the order of the samples in the window).
    window_weights: Vec<f64>,
    /// Per-mode decay `q_n = e^{-s_n}` (the lumped mode last).
    decay: Vec<f64>,
    /// Per-mode output gain `b_n = c_n e^{-s_n W}`.
    gain: Vec<f64>,
    /// Tiny modal sums are flushed on the steps that are multiples of this period (see
    /// `window_tail_step`): the fastest mode takes at least this many steps to decay from
    /// [`FLUSH_BELOW`] to [`DECAY_FLOOR`]. A power of two, so that the test is a mask.
    flush_period: u64,
}

/// Dynamic state: fixed length once constructed.
#[derive(Debug, Clone, PartialEq)]
struct Dynamic {
    /// Last W samples; `ring[head]` is the oldest (u_{k-W} before the next push). The window
    /// engine stores them twice, `ring[j + W]` repeating `ring[j]`, so that the window is
    /// always the contiguous slice `ring[head..head + W]`, oldest first (a plain dot product);
    /// only the first copy is serialized.
    ring: Vec<f64>,
    head: usize,
    /// Modal sums Z_n (or the running sum for `Method::RunningSum`).
    modal: Vec<f64>,
    /// Number of samples pushed since construction or reset, modulo 2^64 (sets the flushing
    /// steps).
    steps: u64,
}

/// Bounded-memory fractional operator: D^alpha or I^alpha, GL convention, fixed-size state.
///
/// Serialized form: (kind, order, h, config, ring, head, modal, steps); the coefficients are
/// recomputed on deserialize and the state is checked against them (lengths, finite values).
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(try_from = "BoundedGlState")]
pub struct BoundedGl {
    kind: Kind,
    order: f64,
    h: f64,
    config: BoundedConfig,
    coef: Coefficients,
    state: Dynamic,
}

impl BoundedGl {
    /// Builds D^order (`Kind::Derivative`) or I^order (`Kind::Integral`) sampled every `h`
    /// seconds, with the default [`BoundedConfig`].
    pub fn new(kind: Kind, order: f64, h: f64) -> Result<Self, OperatorError> {
        Self::with_config(kind, order, h, BoundedConfig::default())
    }

    /// As [`BoundedGl::new`] with explicit discretisation parameters.
    pub fn with_config(kind: Kind, order: f64, h: f64, config: BoundedConfig) -> Result<Self, OperatorError> {
        check_order_and_step(order, h)?;
        config.validate()?;
        let coef = Coefficients::build(kind, order, h, &config)?;
        let (ring_len, modal_len) = coef.state_lengths(&config);
        let ring = vec![0.0; ring_len * coef.method.ring_copies()];
        let state = Dynamic { ring, head: 0, modal: vec![0.0; modal_len], steps: 0 };
        Ok(Self { kind, order, h, config, coef, state })
    }

    /// Pushes sample u_k and returns y_k. No allocation; cost independent of k.
    pub fn step(&mut self, u: f64) -> f64 {
        let st = &mut self.state;
        // Wraps: the count only sets the phase of the periodic flush (any restored value works).
        st.steps = st.steps.wrapping_add(1);
        match self.coef.method {
            Method::Identity => u,
            Method::BackwardDifference => {
                let previous = st.ring[0];
                st.ring[0] = u;
                (u - previous) / self.h
            }
            Method::RunningSum => {
                st.modal[0] += u;
                self.h * st.modal[0]
            }
            Method::WindowTail => self.coef.scale * window_tail_step(&self.coef, st, u),
        }
    }

    /// Forgets all past samples (as if freshly constructed).
    pub fn reset(&mut self) {
        self.state.ring.fill(0.0);
        self.state.modal.fill(0.0);
        self.state.head = 0;
        self.state.steps = 0;
    }

    pub fn kind(&self) -> Kind {
        self.kind
    }
    pub fn order(&self) -> f64 {
        self.order
    }
    /// Sample period h, s.
    pub fn sample_period(&self) -> f64 {
        self.h
    }
    pub fn config(&self) -> BoundedConfig {
        self.config
    }
    /// Floats of dynamic state (ring buffer + modal sums); at most [`MAX_STATE_FLOATS`].
    pub fn state_len(&self) -> usize {
        self.ring_len() + self.state.modal.len()
    }
    /// Number of exponential modes of the tail, the lumped one included (0 for integer orders,
    /// except the running sum of I^1 which counts as one).
    pub fn mode_count(&self) -> usize {
        self.state.modal.len()
    }
    /// Samples pushed since construction or the last reset (modulo 2^64).
    pub fn steps(&self) -> u64 {
        self.state.steps
    }

    /// Samples in the ring (one copy of it).
    fn ring_len(&self) -> usize {
        self.state.ring.len() / self.coef.method.ring_copies()
    }
}

/// One step of the window + tail engine; returns `sum_{j<W} w_j u_{k-j} + sum_n b_n Z_n`
/// (without the `h^{-a}` factor).
fn window_tail_step(coef: &Coefficients, st: &mut Dynamic, u: f64) -> f64 {
    let w_len = st.ring.len() / 2;
    // u_{k-W} leaves the window and enters the tail; u_k takes its place in both copies.
    let leaving = st.ring[st.head];
    st.ring[st.head] = u;
    st.ring[st.head + w_len] = u;
    st.head += 1;
    if st.head == w_len {
        st.head = 0;
    }
    // Window: u_{k-W+1}..u_{k-1} against w_{W-1}..w_1, plus w_0 u_k (u_k is not read back:
    // a vector load of the value just stored would stall on store-to-load forwarding).
    let older = w_len - 1;
    let w = &coef.window_weights;
    let window = dot(&w[..older], &st.ring[st.head..st.head + older]) + w[older] * u;
    // Tail. Only a run of zero inputs can drive the modal sums towards the subnormal range, so
    // only then are tiny sums flushed (see `flush_tiny`), and only every `flush_period` steps
    // (the check costs about as much as the update): in between, a sum not flushed
    // (>= FLUSH_BELOW) stays above DECAY_FLOOR. Both variants give the same result whenever
    // nothing is flushed.
    let tail = if leaving == 0.0 && st.steps & (coef.flush_period - 1) == 0 {
        modal_update::<true>(&mut st.modal, &coef.decay, &coef.gain, leaving)
    } else {
        modal_update::<false>(&mut st.modal, &coef.decay, &coef.gain, leaving)
    };
    window + tail
}

/// `Z_n <- q_n Z_n + u_{k-W}` for every mode; returns `sum_n b_n Z_n`, accumulated in 4 fixed
/// chains (mode n goes to chain n mod 4: independent dependency chains) summed as
/// `(c0 + c2) + (c1 + c3)`, so that chains (0, 1) and (2, 3) are the two lanes of SSE2
/// vectors; the order is fixed, so the result is deterministic.
///
/// Not inlined, so that the slices keep their no-alias guarantee: inlined, the state and the
/// tables are reached through the same structs and LLVM keeps the updates scalar.
///
/// On x86-64 CPUs with AVX the update without flushing (every step but the rare flushing
/// ones) runs as [`modal_update_avx`] instead, chosen at run time: the four chains are the
/// four lanes of one 256-bit vector. Each element sees the same multiplication and addition
/// (Rust never fuses them into FMAs), each chain the same additions in the same order and the
/// chains are summed in the same order, so both give the same bits, here and on the other
/// platforms.
#[inline(never)]
fn modal_update<const FLUSH: bool>(modal: &mut [f64], decay: &[f64], gain: &[f64], leaving: f64) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if !FLUSH && std::arch::is_x86_feature_detected!("avx") {
        #[allow(unsafe_code)]
        // SAFETY: the CPU has AVX (checked just above), the one requirement of the function.
        return unsafe { modal_update_avx(modal, decay, gain, leaving) };
    }
    modal_update_body::<FLUSH>(modal, decay, gain, leaving)
}

/// [`modal_update_body`] without flushing, in 256-bit AVX vectors: lane c of `chains` is
/// chain c, `z q + leaving` and `chain + b v` per lane are the same IEEE operations.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[allow(unsafe_code)]
fn modal_update_avx(modal: &mut [f64], decay: &[f64], gain: &[f64], leaving: f64) -> f64 {
    use std::arch::x86_64::{
        _mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_set1_pd, _mm256_setzero_pd, _mm256_storeu_pd,
    };
    let n = modal.len().min(decay.len()).min(gain.len());
    let (modal, decay, gain) = (&mut modal[..n], &decay[..n], &gain[..n]);
    let full = n - n % 4;
    let add = _mm256_set1_pd(leaving);
    let mut chains = _mm256_setzero_pd();
    let mut k = 0;
    while k < full {
        // SAFETY: k + 4 <= full <= n, the length of the three slices.
        unsafe {
            let v = _mm256_add_pd(
                _mm256_mul_pd(_mm256_loadu_pd(decay.as_ptr().add(k)), _mm256_loadu_pd(modal.as_ptr().add(k))),
                add,
            );
            _mm256_storeu_pd(modal.as_mut_ptr().add(k), v);
            chains = _mm256_add_pd(chains, _mm256_mul_pd(_mm256_loadu_pd(gain.as_ptr().add(k)), v));
        }
        k += 4;
    }
    let mut c = [0.0f64; 4];
    // SAFETY: `c` holds the 4 doubles stored.
    unsafe { _mm256_storeu_pd(c.as_mut_ptr(), chains) };
    let mut rest = 0.0;
    for ((z, q), b) in modal[full..].iter_mut().zip(&decay[full..]).zip(&gain[full..]) {
        *z = q * *z + leaving;
        rest += b * *z;
    }
    ((c[0] + c[2]) + (c[1] + c[3])) + rest
}

/// The body of [`modal_update`].
#[inline(always)]
fn modal_update_body<const FLUSH: bool>(modal: &mut [f64], decay: &[f64], gain: &[f64], leaving: f64) -> f64 {
    let mut chains = [0.0f64; 4];
    let mut z_chunks = modal.chunks_exact_mut(4);
    let mut q_chunks = decay.chunks_exact(4);
    let mut b_chunks = gain.chunks_exact(4);
    for ((z, q), b) in (&mut z_chunks).zip(&mut q_chunks).zip(&mut b_chunks) {
        for c in 0..4 {
            let v = q[c] * z[c] + leaving;
            let v = if FLUSH { flush_tiny(v) } else { v };
            z[c] = v;
            chains[c] += b[c] * v;
        }
    }
    let mut rest = 0.0;
    for ((z, q), b) in z_chunks.into_remainder().iter_mut().zip(q_chunks.remainder()).zip(b_chunks.remainder()) {
        let v = q * *z + leaving;
        *z = if FLUSH { flush_tiny(v) } else { v };
        rest += b * *z;
    }
    ((chains[0] + chains[2]) + (chains[1] + chains[3])) + rest
}

/// `sum_j a_j x_j`, accumulated in 4 chains as in [`modal_update`].
fn dot(a: &[f64], x: &[f64]) -> f64 {
    let mut chains = [0.0f64; 4];
    let mut a_chunks = a.chunks_exact(4);
    let mut x_chunks = x.chunks_exact(4);
    for (a, x) in (&mut a_chunks).zip(&mut x_chunks) {
        for c in 0..4 {
            chains[c] += a[c] * x[c];
        }
    }
    let rest: f64 = a_chunks.remainder().iter().zip(x_chunks.remainder()).fold(0.0, |s, (a, x)| s + a * x);
    ((chains[0] + chains[2]) + (chains[1] + chains[3])) + rest
}

/// Sets |z| < [`FLUSH_BELOW`] to 0. A decaying mode fed zeros would otherwise reach the
/// subnormal range and stay there (`q z` rounds back to `z` for a subnormal z and q > 1/2),
/// making every later step ~20x slower. Inputs are assumed to be far above 1e-150 in magnitude,
/// so the flushed contributions (< 1e-200 |b_n|) are far below round-off.
#[inline(always)]
fn flush_tiny(z: f64) -> f64 {
    if z.abs() < FLUSH_BELOW { 0.0 } else { z }
}

/// `sin(pi a)` accurate near the integers (uses `1 - |a|`, exact for |a| in [0.5, 1]).
fn sin_pi(a: f64) -> f64 {
    let r = a.abs();
    let s = if r > 0.5 { libm::sin(std::f64::consts::PI * (1.0 - r)) } else { libm::sin(std::f64::consts::PI * r) };
    s.copysign(a)
}

impl Coefficients {
    fn build(kind: Kind, order: f64, h: f64, config: &BoundedConfig) -> Result<Self, OperatorError> {
        let a = gl_exponent(kind, order);
        let method = if order == 0.0 {
            Method::Identity
        } else if order == 1.0 {
            match kind {
                Kind::Derivative => Method::BackwardDifference,
                Kind::Integral => Method::RunningSum,
            }
        } else {
            Method::WindowTail
        };
        if method != Method::WindowTail {
            let scale = match method {
                Method::Identity => 1.0,
                Method::BackwardDifference => 1.0 / h,
                _ => h,
            };
            return Ok(Self {
                method,
                scale,
                window_weights: Vec::new(),
                decay: Vec::new(),
                gain: Vec::new(),
                flush_period: 1,
            });
        }

        // Exact window weights, the same recurrence (and rounding) as FullGl.
        let w_len = config.window;
        let mut window_weights = Vec::with_capacity(w_len);
        window_weights.push(1.0);
        let mut w_last = 1.0;
        for j in 1..=w_len {
            w_last *= 1.0 - (a + 1.0) / j as f64;
            if j < w_len {
                window_weights.push(w_last);
            }
        }

        let dx = config.log_spacing;
        let k = -sin_pi(a) / std::f64::consts::PI;
        // Trapezoid weight of node s (ds = s dx).
        let node_weight = |s: f64| k * dx * s * libm::exp(a * s) * libm::pow(-libm::expm1(-s), a);

        let horizon_steps = (config.horizon / h).max(MIN_HORIZON_STEPS);
        let x_min = libm::log(LUMP_TAU / horizon_steps);
        let max_modes = MAX_STATE_FLOATS - w_len - 1;
        let mut decay = Vec::new();
        let mut gain = Vec::new();
        let mut peak_gain = 0.0f64;
        for n in 0.. {
            let s = libm::exp(x_min + n as f64 * dx);
            let b = node_weight(s) * libm::exp(-s * w_len as f64);
            peak_gain = peak_gain.max(b.abs());
            if s > 1.0 && b.abs() <= DROP_REL * peak_gain {
                break;
            }
            if decay.len() == max_modes {
                return Err(OperatorError::TooManyModes {
                    max_modes,
                    window: w_len,
                    log_spacing: dx,
                    horizon: config.horizon,
                    horizon_steps,
                    h,
                });
            }
            decay.push(libm::exp(-s));
            gain.push(b);
        }

        // Lumped mode: all trapezoid nodes below s_min, moment-matched.
        let (mut m0, mut m1) = (0.0, 0.0);
        for m in 1.. {
            let s = libm::exp(x_min - m as f64 * dx);
            let c = node_weight(s);
            m0 += c;
            m1 += c * s;
            if s < GEOMETRIC_BELOW {
                // c(s) ~ s^{1+a}: the remaining nodes form geometric series.
                let r0 = libm::exp(-(1.0 + a) * dx);
                let r1 = libm::exp(-(2.0 + a) * dx);
                m0 += c * r0 / -libm::expm1(-(1.0 + a) * dx);
                m1 += c * s * r1 / -libm::expm1(-(2.0 + a) * dx);
                break;
            }
        }
        let sigma = m1 / m0;
        decay.push(libm::exp(-sigma));
        gain.push(m0 * libm::exp(-sigma * w_len as f64));

        let all_finite = window_weights.iter().chain(&decay).chain(&gain).all(|v| v.is_finite());
        let scale = libm::pow(h, -a);
        if !all_finite || !scale.is_finite() {
            return Err(OperatorError::CoefficientsNotFinite { order, h });
        }
        // The fastest mode decays by e^{-s_max} per step.
        let s_max = -libm::log(decay.iter().fold(1.0f64, |m, &q| m.min(q)));
        let max_period = (libm::log(FLUSH_BELOW / DECAY_FLOOR) / s_max).floor().max(1.0) as u64;
        let flush_period = 1 << max_period.ilog2();
        window_weights.reverse();
        Ok(Self { method, scale, window_weights, decay, gain, flush_period })
    }

    /// (ring length, modal length) of the dynamic state for this method.
    fn state_lengths(&self, config: &BoundedConfig) -> (usize, usize) {
        match self.method {
            Method::Identity => (0, 0),
            Method::BackwardDifference => (1, 0),
            Method::RunningSum => (0, 1),
            Method::WindowTail => (config.window, self.decay.len()),
        }
    }
}

/// Serialized form of [`BoundedGl`]: parameters + dynamic state, no coefficients.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub(super) struct BoundedGlState {
    pub(super) kind: Kind,
    pub(super) order: f64,
    pub(super) h: f64,
    pub(super) config: BoundedConfig,
    /// Ring buffer as stored (oldest sample at `head`), one copy.
    pub(super) ring: Vec<f64>,
    pub(super) head: u32,
    pub(super) modal: Vec<f64>,
    pub(super) steps: u64,
}

/// Borrowed twin of [`BoundedGlState`] (same field order and types on the wire), so that
/// serializing needs no clone.
#[derive(serde::Serialize)]
struct BoundedGlStateRef<'a> {
    kind: Kind,
    order: f64,
    h: f64,
    config: BoundedConfig,
    ring: &'a [f64],
    head: u32,
    modal: &'a [f64],
    steps: u64,
}

impl serde::Serialize for BoundedGl {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        BoundedGlStateRef {
            kind: self.kind,
            order: self.order,
            h: self.h,
            config: self.config,
            ring: &self.state.ring[..self.ring_len()],
            // head < window <= MAX_WINDOW, so it fits.
            head: self.state.head as u32,
            modal: &self.state.modal,
            steps: self.state.steps,
        }
        .serialize(serializer)
    }
}

impl TryFrom<BoundedGlState> for BoundedGl {
    type Error = OperatorError;

    fn try_from(s: BoundedGlState) -> Result<Self, Self::Error> {
        let mut op = BoundedGl::with_config(s.kind, s.order, s.h, s.config)
            .map_err(|e| OperatorError::StateParameters(Box::new(e)))?;
        let (ring_len, modal_len) = (op.ring_len(), op.state.modal.len());
        if s.ring.len() != ring_len {
            return Err(OperatorError::StateRingLength { expected: ring_len, got: s.ring.len() });
        }
        if s.modal.len() != modal_len {
            return Err(OperatorError::StateModalLength { expected: modal_len, got: s.modal.len() });
        }
        let head = s.head as usize;
        if head >= ring_len.max(1) {
            return Err(OperatorError::StateHead { bound: ring_len.max(1), head });
        }
        if let Some(i) = s.ring.iter().position(|v| !v.is_finite()) {
            return Err(OperatorError::StateRingNotFinite { index: i, value: s.ring[i] });
        }
        if let Some(i) = s.modal.iter().position(|v| !v.is_finite()) {
            return Err(OperatorError::StateModalNotFinite { index: i, value: s.modal[i] });
        }
        let mut ring = s.ring;
        if op.coef.method.ring_copies() == 2 {
            ring.extend_from_within(..);
        }
        op.state = Dynamic { ring, head, modal: s.modal, steps: s.steps };
        Ok(op)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The dispatched update (AVX on x86-64 CPUs that have it) leaves the same modal sums and
    /// returns the same bits as the portable body, for every remainder length.
    #[test]
    fn modal_update_dispatch_equals_portable_body() {
        let mut state = 0x2545F4914F6CDD1Du64;
        let mut uniform = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for n in 0..=80 {
            let decay: Vec<f64> = (0..n).map(|_| uniform()).collect();
            let gain: Vec<f64> = (0..n).map(|_| 1e-3 * (uniform() - 0.5)).collect();
            let mut a: Vec<f64> = (0..n).map(|_| 100.0 * (uniform() - 0.5)).collect();
            let mut b = a.clone();
            for step in 0..50 {
                let leaving = if step % 7 == 0 { 0.0 } else { uniform() - 0.5 };
                let ya = modal_update::<false>(&mut a, &decay, &gain, leaving);
                let yb = modal_update_body::<false>(&mut b, &decay, &gain, leaving);
                assert_eq!(ya.to_bits(), yb.to_bits(), "n = {n}, step {step}");
                assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()), "n = {n}, step {step}");
            }
        }
    }
}
