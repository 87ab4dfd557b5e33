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
        Ok(Self { kind, order, h, scale: h.powf(-a), weights: vec![1.0], history: Vec::new() })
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
        let sum: f64 = self.weights[..=k].iter().zip(self.history.iter().rev()).map(|(w, u)| w * u).sum();
        self.scale * sum
    }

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
