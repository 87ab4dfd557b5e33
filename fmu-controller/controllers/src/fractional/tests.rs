//! Tests of the fractional operators: closed forms and convergence, the accuracy contract of
//! the bounded engine against the full GL sum, integer limits, state size, clone/serde.
//!
//! Run with `cargo test -p controllers fractional -- --nocapture` to see the measured tables.

use super::bounded::{BoundedGlState, MAX_STATE_FLOATS};
use super::{BoundedConfig, BoundedGl, FullGl, Kind, gl_exponent};

const ORDERS: [f64; 4] = [0.2, 0.4, 0.6, 0.8];
const KINDS: [Kind; 2] = [Kind::Derivative, Kind::Integral];

/// Accuracy contract: max |y_bounded - y_full| <= CONTRACT * max |y_full|.
const CONTRACT: f64 = 1e-6;

// ---------------------------------------------------------------------------------------------
// Support: deterministic inputs, Gamma function, exact weights.

/// SplitMix64 (Steele, Lea, Flood 2014): a tiny deterministic PRNG for the noisy input.
#[derive(Debug, Clone)]
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [-1, 1).
    fn next_signed(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (2.0 / (1u64 << 53) as f64) - 1.0
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Input {
    /// `sin(2 pi 0.2 t) + 0.5 cos(1.3 t)`.
    Smooth,
    /// 0 before t = 0.5 s, 1 after.
    Step,
    /// Uniform in [-1, 1), fixed seed.
    Noise,
}
const INPUTS: [Input; 3] = [Input::Smooth, Input::Step, Input::Noise];

fn input_samples(input: Input, h: f64, n: usize) -> Vec<f64> {
    let mut rng = SplitMix64(0x5EED_F0F7_5AC0_0001);
    (0..n)
        .map(|k| {
            let t = k as f64 * h;
            match input {
                Input::Smooth => libm::sin(2.0 * std::f64::consts::PI * 0.2 * t) + 0.5 * libm::cos(1.3 * t),
                Input::Step => {
                    if t >= 0.5 - 1e-12 {
                        1.0
                    } else {
                        0.0
                    }
                }
                Input::Noise => rng.next_signed(),
            }
        })
        .collect()
}

/// Gamma function, Lanczos approximation (g = 7, 9 terms; ~1e-15 relative), reflection for
/// x < 1/2.
fn gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        std::f64::consts::PI / (libm::sin(std::f64::consts::PI * x) * gamma(1.0 - x))
    } else {
        let x = x - 1.0;
        let mut s = C[0];
        for (i, c) in C.iter().enumerate().skip(1) {
            s += c / (x + i as f64);
        }
        let t = x + G + 0.5;
        (2.0 * std::f64::consts::PI).sqrt() * libm::pow(t, x + 0.5) * libm::exp(-t) * s
    }
}

/// Exact GL weights w_0..w_{n-1} by the recurrence (as FullGl).
fn gl_weights(a: f64, n: usize) -> Vec<f64> {
    let mut w = Vec::with_capacity(n);
    w.push(1.0);
    for j in 1..n {
        let prev = w[j - 1];
        w.push(prev * (1.0 - (a + 1.0) / j as f64));
    }
    w
}

/// Runs the bounded engine on `u` and returns all outputs.
fn run_bounded(kind: Kind, order: f64, h: f64, u: &[f64]) -> Vec<f64> {
    let mut op = BoundedGl::new(kind, order, h).unwrap();
    u.iter().map(|&x| op.step(x)).collect()
}

/// Max |y - y_ref| / max |y_ref| over the index set.
fn rel_err(y: &[f64], y_ref: &[f64]) -> f64 {
    let scale = y_ref.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let err = y.iter().zip(y_ref).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    err / scale
}

fn kind_name(kind: Kind) -> &'static str {
    match kind {
        Kind::Derivative => "D",
        Kind::Integral => "I",
    }
}

// ---------------------------------------------------------------------------------------------
// Accuracy contract against the full GL sum: 60 s at h = 1 ms, every step.

fn contract_for_order(order: f64) {
    let h = 1e-3;
    let n = 60_000;
    for kind in KINDS {
        for input in INPUTS {
            let u = input_samples(input, h, n);
            let y_bounded = run_bounded(kind, order, h, &u);
            let mut full = FullGl::new(kind, order, h).unwrap();
            let y_full: Vec<f64> = u.iter().map(|&x| full.step(x)).collect();
            let e = rel_err(&y_bounded, &y_full);
            println!("contract 60 s h=1ms {}^{order} {input:?}: max rel err {e:.2e}", kind_name(kind));
            assert!(e <= CONTRACT, "{}^{order} {input:?}: relative error {e:e} > {CONTRACT:e}", kind_name(kind));
        }
    }
}

#[test]
fn fractional_contract_60s_order_0_2() {
    contract_for_order(0.2);
}
#[test]
fn fractional_contract_60s_order_0_4() {
    contract_for_order(0.4);
}
#[test]
fn fractional_contract_60s_order_0_6() {
    contract_for_order(0.6);
}
#[test]
fn fractional_contract_60s_order_0_8() {
    contract_for_order(0.8);
}

/// Exact GL output at selected steps: `y_k = h^{-a} sum_j w_j u_{k-j}` (O(k) each), for
/// horizons where the O(k^2) FullGl over every step would be too slow for a unit test.
fn check_at_checkpoints(kind: Kind, order: f64, h: f64, n: usize, every: usize, input: Input) -> f64 {
    let a = gl_exponent(kind, order);
    let u = input_samples(input, h, n);
    let w = gl_weights(a, n);
    let y_bounded = run_bounded(kind, order, h, &u);
    let scale = libm::pow(h, -a);
    let ks: Vec<usize> = (0..n).step_by(every).chain([n - 1]).collect();
    let y_ref: Vec<f64> = ks.iter().map(|&k| scale * (0..=k).map(|j| w[j] * u[k - j]).sum::<f64>()).collect();
    let y_b: Vec<f64> = ks.iter().map(|&k| y_bounded[k]).collect();
    rel_err(&y_b, &y_ref)
}

#[test]
fn fractional_contract_600s_checkpoints() {
    // 600 s at 1 ms = 600 000 steps; exact sum at 121 checkpoints (every 5 s and the end).
    for order in ORDERS {
        for kind in KINDS {
            for input in INPUTS {
                let e = check_at_checkpoints(kind, order, 1e-3, 600_000, 5_000, input);
                println!("contract 600 s h=1ms {}^{order} {input:?}: max rel err {e:.2e}", kind_name(kind));
                assert!(e <= CONTRACT, "{}^{order} {input:?} 600 s: {e:e}", kind_name(kind));
            }
        }
    }
}

#[test]
fn fractional_contract_other_sample_periods() {
    // 60 s at h = 0.5 ms, 2 ms, 10 ms; exact sum every 0.5 s.
    for h in [5e-4, 2e-3, 1e-2] {
        let n = (60.0 / h) as usize;
        let every = (0.5 / h) as usize;
        for order in ORDERS {
            for kind in KINDS {
                for input in INPUTS {
                    let e = check_at_checkpoints(kind, order, h, n, every, input);
                    println!("contract 60 s h={h} {}^{order} {input:?}: max rel err {e:.2e}", kind_name(kind));
                    assert!(e <= CONTRACT, "{}^{order} {input:?} h = {h}: {e:e}", kind_name(kind));
                }
            }
        }
    }
}

/// The engine is linear and time-invariant, so its impulse response is its weight sequence:
/// y_j / h^{-a} = w_hat_j. Compare with the exact weights up to j = 1e6 (1000 s at 1 ms), also
/// for orders close to the integer limits. The L1 norm of the weight error bounds the output
/// error for any input with |u| <= 1: |dy_k| <= h^{-a} sum_j |w_hat_j - w_j|.
#[test]
fn fractional_impulse_response_matches_gl_weights() {
    let h = 1e-3;
    let n = 1_000_000;
    for order in [1e-6, 0.2, 0.5, 0.8, 0.99, 1.0 - 1e-6] {
        for kind in KINDS {
            let a = gl_exponent(kind, order);
            let w = gl_weights(a, n);
            let mut op = BoundedGl::new(kind, order, h).unwrap();
            let scale = libm::pow(h, -a);
            let (mut max_rel, mut l1_err, mut l1) = (0.0f64, 0.0, 0.0);
            for (j, wj) in w.iter().enumerate() {
                let w_hat = op.step(if j == 0 { 1.0 } else { 0.0 }) / scale;
                let d = (w_hat - wj).abs();
                if *wj != 0.0 {
                    max_rel = max_rel.max(d / wj.abs());
                }
                l1_err += d;
                l1 += wj.abs();
            }
            println!(
                "impulse {}^{order}: {} modes, max rel weight err {max_rel:.2e}, L1 err {l1_err:.2e} (L1 norm {l1:.3e})",
                kind_name(kind),
                op.mode_count()
            );
            assert!(max_rel < 2e-8, "{}^{order}: weight error {max_rel:e}", kind_name(kind));
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Closed forms and convergence order.

/// D^a t^b = Gamma(b+1)/Gamma(b+1-a) t^(b-a), with a signed (a < 0: the integral I^{-a}).
fn power_law_exact(a: f64, b: f64, t: f64) -> f64 {
    gamma(b + 1.0) / gamma(b + 1.0 - a) * libm::pow(t, b - a)
}

/// Error at t = 1 of the operator applied to samples of t^b. (b = a is avoided in the
/// convergence test: there the O(h) term of GL, proportional to D^{a+1} t^b, vanishes.)
fn power_law_error(kind: Kind, order: f64, b: f64, steps: usize, full: bool) -> f64 {
    let h = 1.0 / steps as f64;
    let a = gl_exponent(kind, order);
    let mut y = 0.0;
    if full {
        let mut op = FullGl::new(kind, order, h).unwrap();
        for k in 0..=steps {
            y = op.step(libm::pow(k as f64 * h, b));
        }
    } else {
        let mut op = BoundedGl::new(kind, order, h).unwrap();
        for k in 0..=steps {
            y = op.step(libm::pow(k as f64 * h, b));
        }
    }
    (y - power_law_exact(a, b, 1.0)).abs()
}

#[test]
fn fractional_closed_forms_converge_first_order() {
    for kind in KINDS {
        for order in [0.2, 0.5, 0.8, 1.0] {
            for b in [0.0, 1.0, 1.5, 2.0] {
                let errs: Vec<f64> =
                    [1000, 2000, 4000, 8000].iter().map(|&n| power_law_error(kind, order, b, n, false)).collect();
                let rates: Vec<f64> = errs.windows(2).map(|e| libm::log2(e[0] / e[1])).collect();
                let exact = power_law_exact(gl_exponent(kind, order), b, 1.0);
                if kind == Kind::Derivative && order == 1.0 && b <= 1.0 {
                    // The backward difference is exact on 1 and t at t = 1 (k >= 1).
                    assert!(errs.iter().all(|e| *e < 1e-9), "{errs:?}");
                    continue;
                }
                println!(
                    "closed form {}^{order} t^{b}: errors {:.3e} {:.3e} {:.3e} {:.3e}, observed orders {:.3} {:.3} {:.3}",
                    kind_name(kind),
                    errs[0],
                    errs[1],
                    errs[2],
                    errs[3],
                    rates[0],
                    rates[1],
                    rates[2]
                );
                assert!(
                    errs[3] < 0.05 * exact.abs().max(1.0),
                    "{}^{order} t^{b}: error {:e}",
                    kind_name(kind),
                    errs[3]
                );
                assert!(
                    rates.iter().all(|r| (0.95..=1.05).contains(r)),
                    "{}^{order} t^{b}: observed orders {rates:?} (errors {errs:?})",
                    kind_name(kind)
                );
                // Full GL gives the same value (bounded engine error far below the O(h) error).
                let full = power_law_error(kind, order, b, 2000, true);
                assert!((full - errs[1]).abs() <= 1e-8 * exact.abs().max(1.0));
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Integer-order limits, exact.

#[test]
fn fractional_integer_limits_exact() {
    let h = 1e-3;
    let u = input_samples(Input::Noise, h, 20_000);
    for kind in KINDS {
        // Order 0: identity, bit for bit.
        let mut op = BoundedGl::new(kind, 0.0, h).unwrap();
        for &x in &u {
            assert_eq!(op.step(x).to_bits(), x.to_bits());
        }
        assert_eq!(op.state_len(), 0);
    }
    // D^1: backward difference, bit for bit.
    let mut op = BoundedGl::new(Kind::Derivative, 1.0, h).unwrap();
    let mut prev = 0.0;
    for &x in &u {
        assert_eq!(op.step(x).to_bits(), ((x - prev) / h).to_bits());
        prev = x;
    }
    // I^1: rectangle sum h sum u_j, bit for bit.
    let mut op = BoundedGl::new(Kind::Integral, 1.0, h).unwrap();
    let mut sum = 0.0;
    for &x in &u {
        sum += x;
        assert_eq!(op.step(x).to_bits(), (h * sum).to_bits());
    }
    // And the full GL agrees to round-off at the limits.
    for (kind, order) in
        [(Kind::Derivative, 0.0), (Kind::Integral, 0.0), (Kind::Derivative, 1.0), (Kind::Integral, 1.0)]
    {
        let y_b = run_bounded(kind, order, h, &u);
        let mut full = FullGl::new(kind, order, h).unwrap();
        let y_f: Vec<f64> = u.iter().map(|&x| full.step(x)).collect();
        let e = rel_err(&y_b, &y_f);
        assert!(e < 1e-12, "{}^{order}: bounded vs full {e:e}", kind_name(kind));
    }
}

// ---------------------------------------------------------------------------------------------
// State size.

#[test]
fn fractional_state_is_bounded() {
    let mut orders: Vec<f64> = (0..=100).map(|i| i as f64 / 100.0).collect();
    orders.extend([1e-9, 1.0 - 1e-9, 1e-300]);
    for h in [1e-6, 1e-5, 1e-4, 5e-4, 1e-3, 2e-3, 1e-2, 0.1, 1.0, 100.0] {
        for &order in &orders {
            for kind in KINDS {
                let op = BoundedGl::new(kind, order, h).unwrap();
                assert!(op.state_len() <= MAX_STATE_FLOATS, "{}^{order} h={h}: {}", kind_name(kind), op.state_len());
            }
        }
    }
    // It does not grow with the step count.
    let mut op = BoundedGl::new(Kind::Integral, 0.6, 1e-3).unwrap();
    let before = op.state_len();
    for k in 0..100_000 {
        op.step(libm::sin(k as f64 * 1e-3));
    }
    assert_eq!(op.state_len(), before);
    assert_eq!(op.steps(), 100_000);
    let default_len = BoundedGl::new(Kind::Derivative, 0.4, 1e-3).unwrap().state_len();
    println!("state floats at h = 1 ms, default config: {default_len}");
    assert!(default_len <= MAX_STATE_FLOATS);
    // A config that would need more than the bound is an error, not a bigger state.
    let huge = BoundedConfig { window: 64, log_spacing: 0.2, horizon: 1e9 };
    let err = BoundedGl::with_config(Kind::Integral, 0.5, 1e-3, huge).unwrap_err();
    assert!(matches!(err, super::OperatorError::TooManyModes { window: 64, max_modes: 63, .. }), "{err}");
    assert!(err.to_string().contains("limited to 128 floats"), "{err}");
}

// ---------------------------------------------------------------------------------------------
// Clone, serde round trips, corrupted states.

fn drive(op: &mut BoundedGl, u: &[f64]) -> Vec<u64> {
    u.iter().map(|&x| op.step(x).to_bits()).collect()
}

#[test]
fn fractional_clone_and_postcard_round_trip_continue_bit_identically() {
    let h = 1e-3;
    let u = input_samples(Input::Noise, h, 10_000);
    for order in [0.0, 0.2, 0.5, 0.8, 1.0] {
        for kind in KINDS {
            let mut op = BoundedGl::new(kind, order, h).unwrap();
            drive(&mut op, &u[..4_321]);
            let mut cloned = op.clone();
            let bytes = postcard::to_allocvec(&op).unwrap();
            let mut restored: BoundedGl = postcard::from_bytes(&bytes).unwrap();
            let reference = drive(&mut op, &u[4_321..]);
            assert_eq!(drive(&mut cloned, &u[4_321..]), reference, "clone {}^{order}", kind_name(kind));
            assert_eq!(drive(&mut restored, &u[4_321..]), reference, "postcard {}^{order}", kind_name(kind));
            assert_eq!(restored.steps(), op.steps());
            // Serialized size: parameters + dynamic state only (no coefficients).
            assert!(bytes.len() <= 8 * op.state_len() + 64, "{} bytes for {} floats", bytes.len(), op.state_len());
        }
    }
    // A non-default config survives the round trip.
    let config = BoundedConfig { window: 8, log_spacing: 0.5, horizon: 3600.0 };
    let mut op = BoundedGl::with_config(Kind::Integral, 0.3, 2e-3, config).unwrap();
    drive(&mut op, &u[..777]);
    let mut restored: BoundedGl = postcard::from_bytes(&postcard::to_allocvec(&op).unwrap()).unwrap();
    assert_eq!(restored.config(), config);
    assert_eq!(drive(&mut restored, &u[777..]), drive(&mut op, &u[777..]));
}

#[test]
fn fractional_reset_equals_fresh() {
    let h = 1e-3;
    let u = input_samples(Input::Smooth, h, 3_000);
    let mut op = BoundedGl::new(Kind::Integral, 0.4, h).unwrap();
    drive(&mut op, &u);
    op.reset();
    assert_eq!(op.steps(), 0);
    let mut fresh = BoundedGl::new(Kind::Integral, 0.4, h).unwrap();
    assert_eq!(drive(&mut op, &u), drive(&mut fresh, &u));
}

/// A valid serialized state of D^0.5 at 1 ms after 100 steps, as the plain state struct.
fn valid_state() -> BoundedGlState {
    let mut op = BoundedGl::new(Kind::Derivative, 0.5, 1e-3).unwrap();
    for k in 0..100 {
        op.step(k as f64);
    }
    postcard::from_bytes(&postcard::to_allocvec(&op).unwrap()).unwrap()
}

#[test]
fn fractional_serialized_layout_is_the_state_struct() {
    // The borrowed serializer and the owned state struct must stay in sync on the wire.
    let mut op = BoundedGl::new(Kind::Integral, 0.6, 1e-3).unwrap();
    for k in 0..1000 {
        op.step((k as f64).sqrt());
    }
    let bytes = postcard::to_allocvec(&op).unwrap();
    let state: BoundedGlState = postcard::from_bytes(&bytes).unwrap();
    assert_eq!(postcard::to_allocvec(&state).unwrap(), bytes);
    assert_eq!(state.ring.len(), 16);
    assert_eq!(state.ring.len() + state.modal.len(), op.state_len());
    assert_eq!(state.head, (1000 % 16) as u32);
    assert_eq!(state.steps, 1000);
}

#[test]
fn fractional_corrupted_states_rejected() {
    let ok = valid_state();
    assert!(BoundedGl::try_from(ok.clone()).is_ok());
    let n_modal = ok.modal.len();
    type Corruption = Box<dyn Fn(&mut BoundedGlState)>;
    let cases: Vec<(&str, Corruption, &str)> = vec![
        ("ring too short", Box::new(|w| w.ring.truncate(15)), "expected ring length 16 but got 15"),
        ("ring too long", Box::new(|w| w.ring.push(0.0)), "expected ring length 16 but got 17"),
        (
            "modal too short",
            Box::new(|w| {
                w.modal.pop();
            }),
            "modal sums but got",
        ),
        ("modal too long", Box::new(|w| w.modal.push(0.0)), "modal sums but got"),
        ("head out of range", Box::new(|w| w.head = 16), "expected ring head < 16 but got 16"),
        ("NaN in ring", Box::new(|w| w.ring[2] = f64::NAN), "ring[2] is not finite (NaN)"),
        ("inf in modal", Box::new(|w| w.modal[5] = f64::INFINITY), "modal[5] is not finite (inf)"),
        ("order out of range", Box::new(|w| w.order = 1.5), "fractional order must be in [0, 1], got 1.5"),
        ("negative order", Box::new(|w| w.order = -0.1), "got -0.1"),
        ("NaN order", Box::new(|w| w.order = f64::NAN), "got NaN"),
        ("h = 0", Box::new(|w| w.h = 0.0), "sample period h must be finite and > 0, got 0"),
        ("h infinite", Box::new(|w| w.h = f64::INFINITY), "got inf"),
        ("window 0", Box::new(|w| w.config.window = 0), "window must be in 1..=64, got 0"),
        ("window changed", Box::new(|w| w.config.window = 8), "expected ring length 8 but got 16"),
        ("bad spacing", Box::new(|w| w.config.log_spacing = f64::NAN), "log_spacing"),
        ("bad horizon", Box::new(|w| w.config.horizon = -1.0), "horizon"),
        // Integer order: the method changes, so the state no longer fits.
        ("order changed to 1", Box::new(|w| w.order = 1.0), "expected ring length 1 but got 16"),
        ("h changed", Box::new(|w| w.h = 1e-6), "modal sums but got"),
    ];
    for (name, corrupt, expected) in cases {
        let mut w = ok.clone();
        corrupt(&mut w);
        let err = BoundedGl::try_from(w.clone()).expect_err(name).to_string();
        println!("{name}: {err}");
        assert!(err.starts_with("invalid BoundedGl state: "), "{name}: {err}");
        assert!(err.contains(expected), "{name}: '{err}' does not mention '{expected}'");
        // The same through the wire format.
        let bytes = postcard::to_allocvec(&w).unwrap();
        assert!(postcard::from_bytes::<BoundedGl>(&bytes).is_err(), "{name} accepted via postcard");
    }
    assert_eq!(n_modal, BoundedGl::new(Kind::Derivative, 0.5, 1e-3).unwrap().mode_count());
    // Truncated and garbage bytes.
    let op = BoundedGl::new(Kind::Integral, 0.5, 1e-3).unwrap();
    let bytes = postcard::to_allocvec(&op).unwrap();
    for cut in [0, 1, 10, bytes.len() / 2, bytes.len() - 1] {
        assert!(postcard::from_bytes::<BoundedGl>(&bytes[..cut]).is_err(), "truncated at {cut}");
    }
    assert!(postcard::from_bytes::<BoundedGl>(&[0xFF; 64]).is_err());
}

#[test]
fn fractional_bad_arguments_rejected_with_messages() {
    let msg = |r: Result<BoundedGl, super::OperatorError>| r.unwrap_err().to_string();
    assert_eq!(msg(BoundedGl::new(Kind::Derivative, 1.2, 1e-3)), "fractional order must be in [0, 1], got 1.2");
    assert_eq!(msg(BoundedGl::new(Kind::Integral, -0.5, 1e-3)), "fractional order must be in [0, 1], got -0.5");
    assert!(msg(BoundedGl::new(Kind::Integral, f64::NAN, 1e-3)).contains("got NaN"));
    assert_eq!(msg(BoundedGl::new(Kind::Derivative, 0.5, 0.0)), "sample period h must be finite and > 0, got 0");
    assert!(msg(BoundedGl::new(Kind::Derivative, 0.5, f64::NAN)).contains("got NaN"));
    assert!(msg(BoundedGl::new(Kind::Derivative, 0.5, -1e-3)).contains("got -0.001"));
    let cfg = |window, log_spacing, horizon| BoundedConfig { window, log_spacing, horizon };
    assert_eq!(
        msg(BoundedGl::with_config(Kind::Derivative, 0.5, 1e-3, cfg(0, 0.4, 1e5))),
        "bounded GL window must be in 1..=64, got 0"
    );
    assert!(msg(BoundedGl::with_config(Kind::Derivative, 0.5, 1e-3, cfg(65, 0.4, 1e5))).contains("got 65"));
    assert!(msg(BoundedGl::with_config(Kind::Derivative, 0.5, 1e-3, cfg(16, 0.0, 1e5))).contains("log_spacing"));
    assert!(msg(BoundedGl::with_config(Kind::Derivative, 0.5, 1e-3, cfg(16, 0.4, 0.0))).contains("horizon"));
    // FullGl shares the order/step checks.
    assert!(FullGl::new(Kind::Derivative, 2.0, 1e-3).is_err());
}

/// Smaller configs (window 1, coarse spacing) still work and converge as the spacing shrinks.
#[test]
fn fractional_config_variants() {
    let h = 1e-3;
    let n = 20_000;
    for kind in KINDS {
        let u = input_samples(Input::Smooth, h, n);
        let mut full = FullGl::new(kind, 0.5, h).unwrap();
        let y_full: Vec<f64> = u.iter().map(|&x| full.step(x)).collect();
        let mut prev = f64::INFINITY;
        for dx in [1.0, 0.7, 0.5, 0.4] {
            let config = BoundedConfig { window: 1, log_spacing: dx, horizon: 100.0 };
            let mut op = BoundedGl::with_config(kind, 0.5, h, config).unwrap();
            let y: Vec<f64> = u.iter().map(|&x| op.step(x)).collect();
            let e = rel_err(&y, &y_full);
            println!("window 1, dx {dx}: {} modes, rel err {e:.2e}", op.mode_count());
            assert!(e < prev.max(1e-12) * 1.01, "dx {dx}: {e:e} not below {prev:e}");
            prev = e;
        }
        assert!(prev < 1e-7);
    }
}

/// After an impulse and a long run of zero input, no modal sum is left in the (slow)
/// subnormal range: decaying sums are flushed to zero.
#[test]
fn fractional_zero_input_leaves_no_subnormal_state() {
    for kind in KINDS {
        let mut op = BoundedGl::new(kind, 0.5, 1e-3).unwrap();
        op.step(1.0);
        for _ in 0..300_000 {
            op.step(0.0);
        }
        let state: BoundedGlState = postcard::from_bytes(&postcard::to_allocvec(&op).unwrap()).unwrap();
        assert!(state.modal.iter().all(|z| !z.is_subnormal()), "{:?}", state.modal);
        assert!(state.modal.contains(&0.0), "fast modes should have been flushed");
    }
}

/// The sample count only sets the phase of the periodic flush: a restored state with any
/// count, the largest included (it wraps), keeps flushing.
#[test]
fn restored_step_count_at_its_maximum_keeps_flushing() {
    for kind in KINDS {
        let mut op = BoundedGl::new(kind, 0.5, 1e-3).unwrap();
        for _ in 0..1000 {
            op.step(1.0);
        }
        let mut state: BoundedGlState = postcard::from_bytes(&postcard::to_allocvec(&op).unwrap()).unwrap();
        state.steps = u64::MAX;
        let mut op: BoundedGl = postcard::from_bytes(&postcard::to_allocvec(&state).unwrap()).unwrap();
        for _ in 0..300_000 {
            op.step(0.0);
        }
        let state: BoundedGlState = postcard::from_bytes(&postcard::to_allocvec(&op).unwrap()).unwrap();
        assert!(state.modal.iter().all(|z| !z.is_subnormal()), "{:?}", state.modal);
    }
}
