//! Linear least squares: polynomials in a scaled variable, and general design matrices.

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// A polynomial `Σ c_k·u^k` in the scaled variable `u = (x − center) / scale`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Poly {
    pub center: f64,
    pub scale: f64,
    pub coefficients: Vec<f64>,
}

impl Poly {
    pub fn eval(&self, x: f64) -> f64 {
        let u = (x - self.center) / self.scale;
        self.coefficients
            .iter()
            .rev()
            .fold(0.0, |acc, c| acc * u + c)
    }
}

/// Least-squares solution of `A·c ≈ b` by SVD (robust to a nearly rank-deficient `A`).
pub fn least_squares(a: &DMatrix<f64>, b: &DVector<f64>) -> Option<DVector<f64>> {
    a.clone().svd(true, true).solve(b, 1e-14).ok()
}

/// The least-squares polynomial of `degree` through `(x, y)`; `None` with fewer points than
/// coefficients or a degenerate spread of `x`.
pub fn polyfit(points: &[(f64, f64)], degree: usize) -> Option<Poly> {
    if points.len() <= degree {
        return None;
    }
    let (lo, hi) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.0), hi.max(p.0))
        });
    let center = 0.5 * (lo + hi);
    let scale = if hi > lo { 0.5 * (hi - lo) } else { 1.0 };
    let a = DMatrix::from_fn(points.len(), degree + 1, |i, k| {
        ((points[i].0 - center) / scale).powi(k as i32)
    });
    let b = DVector::from_iterator(points.len(), points.iter().map(|p| p.1));
    let c = least_squares(&a, &b)?;
    Some(Poly {
        center,
        scale,
        coefficients: c.iter().copied().collect(),
    })
}
