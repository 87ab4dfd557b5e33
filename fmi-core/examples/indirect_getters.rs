//! What a value read costs through the getter table, and why: every value is an indirect
//! call from one call site to a different target (the variable's getter), which the CPU's
//! branch predictor gets wrong most of the time. Three ways to read the same 26 values,
//! each between rounds of a branchy workload (as a master reads between two doSteps):
//!
//! - `distinct`: the getters of 26 `variables!` outputs, in order (what fmi2GetReal does);
//! - `one target`: one of those getters 26 times (the same instructions, one target);
//! - `indexed`: the 26 values loaded from a dense array (no call at all).
//!
//! Prints ns per value, the fastest of 7 rounds of each.
//!   cargo run --release -p fmi-core --example indirect_getters
use std::hint::black_box;
use std::time::Instant;

use fmi_core::{Accessor, Variable, variables};

const N: usize = 26;
const STEPS: usize = 400_000;
const ROUNDS: usize = 7;

struct Model {
    y: [f64; N],
    /// The workload's state.
    w: [u64; 64],
}

fn table() -> Vec<Variable<Model>> {
    variables! { Model;
        for ($i) in [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25] {
            output ["y_", $i]: Float64 { unit: "", description: "Output", value: y[$i] },
        },
    }
}

/// A branchy stand-in for the doSteps between two reads (a few hundred instructions).
fn workload(m: &mut Model, k: usize) -> u64 {
    let mut s = 0u64;
    for i in 0..64 {
        let x = m.w[(i * 7 + k) & 63];
        s = match x % 3 {
            0 => s.wrapping_add(x >> 3),
            1 => s ^ x,
            _ => s.rotate_left(5),
        };
        m.w[i] = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    }
    s
}

/// Seconds for STEPS steps of the workload followed by `read`.
fn time(m: &mut Model, mut read: impl FnMut(&Model, &mut [f64; N])) -> f64 {
    let mut out = [0.0; N];
    let mut sink = 0u64;
    let start = Instant::now();
    for k in 0..STEPS {
        sink = sink.wrapping_add(workload(m, k));
        read(black_box(&*m), &mut out);
        sink = sink.wrapping_add(out[k % N].to_bits());
    }
    black_box(sink);
    start.elapsed().as_secs_f64()
}

fn main() {
    let getters: Vec<fn(&Model) -> f64> = table()
        .iter()
        .map(|v| match v.accessor {
            Accessor::Float64 { get, .. } => get,
            _ => unreachable!("every variable is Float64"),
        })
        .collect();
    let one_target: Vec<fn(&Model) -> f64> = vec![getters[3]; N];
    let mut m = Model { y: [0.0; N], w: [0; 64] };
    for (i, (y, w)) in m.y.iter_mut().zip(m.w.iter_mut()).enumerate() {
        *y = i as f64;
        *w = i as u64 * 2654435761;
    }
    let via = |table: &[fn(&Model) -> f64]| {
        let table = black_box(table).to_vec();
        move |m: &Model, out: &mut [f64; N]| {
            for (o, get) in out.iter_mut().zip(&table) {
                *o = get(m);
            }
        }
    };
    let (mut distinct, mut one, mut indexed, mut none) = (f64::MAX, f64::MAX, f64::MAX, f64::MAX);
    for _ in 0..ROUNDS {
        distinct = distinct.min(time(&mut m, via(&getters)));
        one = one.min(time(&mut m, via(&one_target)));
        indexed = indexed.min(time(&mut m, |m, out| out.copy_from_slice(&m.y)));
        none = none.min(time(&mut m, |_, _| {}));
    }
    let per_value = |t: f64| (t - none) * 1e9 / (STEPS * N) as f64;
    println!("ns per value read, beyond the workload ({STEPS} steps of {N} values, fastest of {ROUNDS}):");
    println!("  distinct getters (fmi2GetReal's way) {:6.2}", per_value(distinct));
    println!("  one getter, {N} times                {:6.2}", per_value(one));
    println!("  indexed loads, no call               {:6.2}", per_value(indexed));
    println!("  distinct / one target                {:6.2}", (distinct - none) / (one - none));
}
