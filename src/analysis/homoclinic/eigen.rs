//! The eigenbasis of the saddle-focus: the stable eigenvector `v_s` (real eigenvalue λ < 0) and
//! the real basis `a`, `b` of the unstable eigenplane (eigenvalues σ ± iω, σ > 0), with the
//! coordinates of a state in that basis.

use nalgebra::{Complex, Matrix3, Vector3};

use super::super::equilibrium::equilibrium;
use super::super::poincare::AnalysisError;
use crate::model::{State, ValveParams, jacobian};

/// The equilibrium E and its eigenbasis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Eigenbasis {
    pub centre: State<3>,
    /// Unit stable eigenvector, oriented towards larger lift.
    pub stable: Vector3<f64>,
    /// Real and imaginary parts of the unstable eigenvector, scaled to a largest norm of 1.
    pub a: Vector3<f64>,
    pub b: Vector3<f64>,
    pub lambda: f64,
    pub sigma: f64,
    pub omega: f64,
    /// The inverse of the matrix with columns `stable, a, b`.
    to_coordinates: Matrix3<f64>,
}

/// The null vector of a singular 3 × 3 matrix: the longest cross product of two of its rows
/// (the product is bilinear, so it is a null vector of a complex matrix too).
fn null_vector(m: &Matrix3<Complex<f64>>) -> Vector3<Complex<f64>> {
    let rows = [
        m.row(0).transpose(),
        m.row(1).transpose(),
        m.row(2).transpose(),
    ];
    let candidates = [
        rows[0].cross(&rows[1]),
        rows[0].cross(&rows[2]),
        rows[1].cross(&rows[2]),
    ];
    candidates
        .into_iter()
        .max_by(|x, y| x.norm().total_cmp(&y.norm()))
        .unwrap_or_else(Vector3::zeros)
}

impl Eigenbasis {
    /// The eigenbasis at `params`; an error unless E is a saddle-focus with a 1-D stable and a
    /// 2-D unstable manifold, off the seat.
    pub fn new(params: &ValveParams) -> Result<Self, AnalysisError> {
        let e = equilibrium(params);
        if !(e.saddle_focus && e.real_eigenvalue < 0.0 && e.lift > 0.0) {
            return Err(AnalysisError::Invalid(format!(
                "the equilibrium at q = {}, delta = {} is not a saddle-focus off the seat with a \
                 1-D stable and a 2-D unstable manifold (eigenvalues {:?})",
                params.q, params.delta, e.eigenvalues
            )));
        }
        let centre = State::<3>::new(e.lift, e.velocity, e.pressure);
        let j = jacobian::flight_field_jacobian(params, &centre).wrt_state;
        let complex = |z: Complex<f64>| j.map(|v| Complex::new(v, 0.0)) - Matrix3::identity() * z;
        let vs = null_vector(&complex(Complex::new(e.real_eigenvalue, 0.0))).map(|z| z.re);
        let vs = vs.normalize();
        let stable = if vs[0] < 0.0 { -vs } else { vs };
        let w = null_vector(&complex(Complex::new(
            e.complex_real_part,
            e.complex_imag_part,
        )));
        let (a, b) = (w.map(|z| z.re), w.map(|z| z.im));
        let scale = a.norm().max(b.norm());
        let (a, b) = (a / scale, b / scale);
        let basis = Matrix3::from_columns(&[stable, a, b]);
        let to_coordinates = basis.try_inverse().ok_or_else(|| {
            AnalysisError::Invalid("the eigenvectors of the equilibrium are degenerate".into())
        })?;
        Ok(Self {
            centre,
            stable,
            a,
            b,
            lambda: e.real_eigenvalue,
            sigma: e.complex_real_part,
            omega: e.complex_imag_part,
            to_coordinates,
        })
    }

    /// The coordinates `(c_s, c_a, c_b)` of `y − E` in the eigenbasis.
    pub fn coordinates(&self, y: &State<3>) -> Vector3<f64> {
        self.to_coordinates * (y - self.centre)
    }

    /// The matrix `P` of the quadratic form `c_a² + c_b²` (the squared amplitude in the
    /// unstable eigenplane) in the state: `(y − E)ᵀ P (y − E)`.
    pub fn unstable_form(&self) -> Matrix3<f64> {
        let m = self.to_coordinates;
        let d = Matrix3::from_diagonal(&Vector3::new(0.0, 1.0, 1.0));
        m.transpose() * d * m
    }

    /// The point at angle `theta` on the circle of radius `radius` in the unstable eigenplane
    /// (a circle of the eigen-coordinates, crossed once by every orbit of the linear flow).
    pub fn unstable_point(&self, theta: f64, radius: f64) -> State<3> {
        self.centre + (self.a * theta.cos() + self.b * theta.sin()) * radius
    }
}
