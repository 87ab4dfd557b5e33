//! Full-memory Grunwald-Letnikov sum: exact, O(k) per step. The oracle for [`super::BoundedGl`].

use super::{Kind, OperatorError, check_order_and_step, gl_exponent};

/// Full-memory GL operator: keeps every past sample.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct FullGl {
    kind: Kind,
    order: f64,
    h: f64,
    /// `h^{-a}`.
    scale: f64,
    /// GL weights w_0..w_k (grown on demand).
    weights: Vec<f64>,
    /// Samples u_0..u_k.
    history: Vec<f64>,
}

impl FullGl {
    pub fn new(kind: Kind, order: f64, h: f64) -> Result<Self, OperatorError> {
        check_order_and_step(order, h)?;
        let a = gl_exponent(kind, order);
        Ok(Self { kind, order, h, scale: libm::pow(h, -a), weights: vec![1.0], history: Vec::new() })
    }

    /// Pushes sample u_k and returns y_k.
    pub fn step(&mut self, u: f64) -> f64 {
        self.history.push(u);
        let k = self.history.len() - 1;
        let a = gl_exponent(self.kind, self.order);
        while self.weights.len() <= k {
            let j = self.weights.len() as f64;
            let w = self.weights[self.weights.len() - 1] * (1.0 - (a + 1.0) / j);
            self.weights.push(w);
        }
        self.scale * dot_reversed(&self.weights[..=k], &self.history)
    }

    /// Forgets all past samples.
    pub fn reset(&mut self) {
        self.history.clear();
    }

    pub fn kind(&self) -> Kind {
        self.kind
    }
    pub fn order(&self) -> f64 {
        self.order
    }
    pub fn sample_period(&self) -> f64 {
        self.h
    }
}

/// `sum_j w_j u_{n-1-j}` for `n = u.len() = w.len()`, in four fixed lanes (independent
/// dependency chains, so about four times faster than a serial sum; the order is fixed, so
/// the result is deterministic).
fn dot_reversed(w: &[f64], u: &[f64]) -> f64 {
    debug_assert_eq!(w.len(), u.len());
    let mut lanes = [0.0f64; 4];
    let mut wc = w.chunks_exact(4);
    let mut uc = u.rchunks_exact(4);
    for (w4, u4) in (&mut wc).zip(&mut uc) {
        for l in 0..4 {
            lanes[l] += w4[l] * u4[3 - l];
        }
    }
    let mut rest = 0.0;
    for (wi, ui) in wc.remainder().iter().zip(uc.remainder().iter().rev()) {
        rest += wi * ui;
    }
    ((lanes[0] + lanes[1]) + (lanes[2] + lanes[3])) + rest
}
