//! Per-step cost of the fractional operators.
//!
//! `cargo run --release --example fractional_bench -p controllers`
//!
//! Bounded engine: ns per step at t = 1 s and at t = 600 s (h = 1 ms; the ratio should be ~1,
//! since the cost does not depend on the step count), next to the full GL sum at t = 60 s,
//! and the bounded engine after 600 s of zero input (no subnormal slowdown).
//! Each figure times a batch of steps starting from a clone of the operator at that time
//! (clones are made outside the timed region), best of several repetitions.

use std::hint::black_box;
use std::time::Instant;

use controllers::fractional::{BoundedGl, FullGl, Kind};

const H: f64 = 1e-3;

fn input(k: usize) -> f64 {
    let t = k as f64 * H;
    libm::sin(2.0 * std::f64::consts::PI * 0.2 * t) + 0.5 * libm::cos(1.3 * t)
}

/// Best-of-`reps` ns per step over `batch` steps from `k0`; each repetition starts from a fresh
/// clone of the operator (`clone_op`) and steps it with `step`.
fn best_ns_per_step<T>(
    clone_op: impl Fn() -> T,
    mut step: impl FnMut(&mut T, f64) -> f64,
    k0: usize,
    batch: usize,
    reps: usize,
    input: fn(usize) -> f64,
) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..reps {
        let mut op = clone_op();
        let start = Instant::now();
        let mut acc = 0.0;
        for k in k0..k0 + batch {
            acc += step(&mut op, black_box(input(k)));
        }
        black_box(acc);
        best = best.min(start.elapsed().as_secs_f64() * 1e9 / batch as f64);
    }
    best
}

fn time_bounded(op: &BoundedGl, k0: usize, batch: usize, reps: usize, input: fn(usize) -> f64) -> f64 {
    best_ns_per_step(|| op.clone(), |op, u| op.step(u), k0, batch, reps, input)
}

fn time_full(op: &FullGl, k0: usize, batch: usize, reps: usize) -> f64 {
    best_ns_per_step(|| op.clone(), |op, u| op.step(u), k0, batch, reps, input)
}

fn main() {
    // Warm up (CPU frequency, caches).
    let warm = BoundedGl::new(Kind::Integral, 0.5, H).unwrap();
    black_box(time_bounded(&warm, 0, 200_000, 3, input));
    println!("h = {H} s; ns per step (best of 7 repetitions of 100 000 steps; full GL: 200 steps)");
    println!(
        "{:<16} {:>6} {:>12} {:>12} {:>8} {:>14} {:>16}",
        "operator", "floats", "bounded@1s", "bounded@600s", "ratio", "fullGL@60s", "bounded@600s u=0"
    );
    for (kind, order) in
        [(Kind::Derivative, 0.2), (Kind::Derivative, 0.8), (Kind::Integral, 0.4), (Kind::Integral, 0.6)]
    {
        let mut op = BoundedGl::new(kind, order, H).unwrap();
        let mut at_1s = None;
        for k in 0..600_000 {
            if k == 1_000 {
                at_1s = Some(op.clone());
            }
            op.step(input(k));
        }
        let at_1s = at_1s.unwrap();
        let t1 = time_bounded(&at_1s, 1_000, 100_000, 7, input);
        let t600 = time_bounded(&op, 600_000, 100_000, 7, input);

        let mut full = FullGl::new(kind, order, H).unwrap();
        for k in 0..60_000 {
            full.step(input(k));
        }
        let tf = time_full(&full, 60_000, 200, 7);

        // Zero input for 600 s after an impulse: the decaying modal sums must not get stuck
        // in the (slow) subnormal range.
        let mut quiet = BoundedGl::new(kind, order, H).unwrap();
        quiet.step(1.0);
        for _ in 1..600_000 {
            quiet.step(0.0);
        }
        let tz = time_bounded(&quiet, 600_000, 100_000, 7, |_| 0.0);
        let name = format!("{kind:?}^{order}");
        println!("{name:<16} {:>6} {t1:>12.1} {t600:>12.1} {:>8.3} {tf:>14.0} {tz:>16.1}", op.state_len(), t600 / t1);
    }
}
