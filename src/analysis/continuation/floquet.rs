//! Floquet multipliers of a periodic orbit (the eigenvalues of the Poincaré map's Jacobian at its
//! fixed point; the multiplier 1 along the flow is divided out by the section) and the test
//! functions whose zeros are the codimension-one bifurcations of a map.

use nalgebra::{Complex, Matrix2, Vector2};

/// The two eigenvalues of a 2 × 2 matrix, the larger modulus first.
pub fn multipliers(a: &Matrix2<f64>) -> [Complex<f64>; 2] {
    let half_trace = 0.5 * a.trace();
    let det = a.determinant();
    let disc = half_trace * half_trace - det;
    let (m1, m2) = if disc >= 0.0 {
        let s = disc.sqrt();
        // The root of the larger modulus first; the other from the product, without cancellation.
        let big = half_trace + s.copysign(half_trace);
        let small = if big != 0.0 { det / big } else { 0.0 };
        (Complex::new(big, 0.0), Complex::new(small, 0.0))
    } else {
        let s = (-disc).sqrt();
        (Complex::new(half_trace, s), Complex::new(half_trace, -s))
    };
    if m1.norm() >= m2.norm() {
        [m1, m2]
    } else {
        [m2, m1]
    }
}

/// `det(A − I) = (μ1 − 1)(μ2 − 1)`: changes sign where a multiplier passes +1 (saddle-node).
pub fn saddle_node_test(a: &Matrix2<f64>) -> f64 {
    (a - Matrix2::identity()).determinant()
}

/// `det(A + I) = (μ1 + 1)(μ2 + 1)`: changes sign where a multiplier passes −1 (period doubling).
pub fn period_doubling_test(a: &Matrix2<f64>) -> f64 {
    (a + Matrix2::identity()).determinant()
}

/// A unit vector `v` with `(A + I)·v ≈ 0`: the direction of the doubled orbit at a
/// period-doubling point (from the row of `A + I` of the larger norm).
pub fn flip_direction(a: &Matrix2<f64>) -> Vector2<f64> {
    let b = a + Matrix2::identity();
    let (r0, r1) = (b.row(0), b.row(1));
    let row = if r0.norm() >= r1.norm() { r0 } else { r1 };
    let v = Vector2::new(-row[1], row[0]);
    let n = v.norm();
    if n > 0.0 {
        v / n
    } else {
        Vector2::new(1.0, 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn multipliers_of_known_matrices() {
        let a = Matrix2::new(2.0, 0.0, 0.0, -0.5);
        let m = multipliers(&a);
        assert_eq!((m[0].re, m[1].re), (2.0, -0.5));
        // A rotation scaled by 0.9: a complex pair of modulus 0.9.
        let (c, s) = (0.3f64.cos(), 0.3f64.sin());
        let m = multipliers(&(Matrix2::new(c, -s, s, c) * 0.9));
        assert!((m[0].norm() - 0.9).abs() < 1e-15 && (m[0].im - 0.9 * s).abs() < 1e-15);
        assert!((saddle_node_test(&Matrix2::new(1.0, 5.0, 0.0, 3.0))).abs() < 1e-15);
        let flip = Matrix2::new(-1.0, 0.0, 0.2, 0.4);
        assert!(period_doubling_test(&flip).abs() < 1e-15);
        let v = flip_direction(&flip);
        assert!(((flip + Matrix2::identity()) * v).norm() < 1e-15);
    }
}
