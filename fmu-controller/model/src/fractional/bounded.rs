//! Bounded-memory GL engine: exact short window + sum-of-exponentials tail. (To be implemented:
//! for now it delegates to the full sum so that callers compile against the final interface.)

use super::{FullGl, Kind, OperatorError};

/// Bounded-memory fractional operator (interface fixed; engine pending).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct BoundedGl {
    inner: FullGl,
}

impl BoundedGl {
    pub fn new(kind: Kind, order: f64, h: f64) -> Result<Self, OperatorError> {
        Ok(Self { inner: FullGl::new(kind, order, h)? })
    }
    /// Pushes sample u_k and returns y_k.
    pub fn step(&mut self, u: f64) -> f64 {
        self.inner.step(u)
    }
    pub fn reset(&mut self) {
        self.inner.reset()
    }
}
