//! The free-flight equilibrium (thesis ch. 4): at rest off the seat, `y2 = 0`, the spring
//! balances the pressure, `y3 = y1 + δ`, and the valve passes the pump flow, `q = y1·√y3`.
//! Its linearisation decides whether a homoclinic orbit to it is of Shilnikov type.

use nalgebra::Complex;
use serde::Serialize;

use crate::model::{State, ValveParams, jacobian};

/// The equilibrium, its Jacobian's eigenvalues, and their classification.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Equilibrium {
    pub lift: f64,
    pub velocity: f64,
    pub pressure: f64,
    /// The Jacobian of the flight field at the equilibrium, by rows.
    pub jacobian: [[f64; 3]; 3],
    /// Eigenvalues as `[re, im]`, the real one first, then the pair with `im > 0` first.
    pub eigenvalues: Vec<[f64; 2]>,
    /// One real eigenvalue and a complex pair whose real part has the opposite sign.
    pub saddle_focus: bool,
    /// The real eigenvalue `λ` and the real part `ρ` of the complex pair.
    pub real_eigenvalue: f64,
    pub complex_real_part: f64,
    pub complex_imag_part: f64,
    /// `|ρ| / |λ|`: the Shilnikov condition is that it is below 1.
    pub shilnikov_ratio: f64,
    /// `saddle_focus` and `|ρ| < |λ|`: the leading (complex) eigenvalues are weaker than the real
    /// one, so a homoclinic orbit to the equilibrium implies a horseshoe (chaos) nearby. For a
    /// pair unstable with `λ < 0` this is the same condition in reversed time.
    pub shilnikov: bool,
    /// The saddle quantity `λ + ρ` (its sign says which way the homoclinic orbit is attracting).
    pub saddle_quantity: f64,
}

/// The lift at the equilibrium: the root of `y1·√(y1 + δ) = q`, which increases in `y1 >= 0`.
pub fn equilibrium_lift(p: &ValveParams) -> f64 {
    if p.q == 0.0 {
        return 0.0;
    }
    let g = |y: f64| y * (y + p.delta).sqrt() - p.q;
    // Bracket [0, hi] with g(hi) > 0, then Newton safeguarded by bisection.
    let (mut lo, mut hi) = (0.0, (p.q / p.delta.sqrt()).max(p.q.powf(2.0 / 3.0)));
    while g(hi) <= 0.0 {
        hi *= 2.0;
    }
    let mut y = 0.5 * (lo + hi);
    for _ in 0..200 {
        let gy = g(y);
        if gy > 0.0 {
            hi = y;
        } else {
            lo = y;
        }
        let dg = (y + p.delta).sqrt() + y / (2.0 * (y + p.delta).sqrt());
        let newton = y - gy / dg;
        let next = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - y).abs() <= 4.0 * f64::EPSILON * y.abs() {
            return next;
        }
        y = next;
    }
    y
}

pub fn equilibrium(p: &ValveParams) -> Equilibrium {
    let lift = equilibrium_lift(p);
    let pressure = lift + p.delta;
    let at_rest = State::<3>::new(lift, 0.0, pressure);
    let j = jacobian::flight_field_jacobian(p, &at_rest).wrt_state;
    let mut ev: Vec<Complex<f64>> = j.complex_eigenvalues().iter().copied().collect();
    // Real ones first (smallest |im|), then by decreasing imaginary part.
    ev.sort_by(|a, b| {
        a.im.abs()
            .partial_cmp(&b.im.abs())
            .unwrap_or(std::cmp::Ordering::Equal)
            .then(b.im.partial_cmp(&a.im).unwrap_or(std::cmp::Ordering::Equal))
    });
    let scale = ev.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let is_real = |z: &Complex<f64>| z.im.abs() <= 1e-12 * scale;
    let complex_pair = !is_real(&ev[1]) && !is_real(&ev[2]) && is_real(&ev[0]);
    let (lambda, rho, omega) = (ev[0].re, ev[1].re, ev[1].im.abs());
    let saddle_focus = complex_pair && lambda * rho < 0.0;
    let ratio = rho.abs() / lambda.abs();
    Equilibrium {
        lift,
        velocity: 0.0,
        pressure,
        jacobian: [
            [j[(0, 0)], j[(0, 1)], j[(0, 2)]],
            [j[(1, 0)], j[(1, 1)], j[(1, 2)]],
            [j[(2, 0)], j[(2, 1)], j[(2, 2)]],
        ],
        eigenvalues: ev.iter().map(|z| [z.re, z.im]).collect(),
        saddle_focus,
        real_eigenvalue: lambda,
        complex_real_part: if complex_pair { rho } else { f64::NAN },
        complex_imag_part: if complex_pair { omega } else { f64::NAN },
        shilnikov_ratio: if complex_pair { ratio } else { f64::NAN },
        shilnikov: saddle_focus && ratio < 1.0,
        saddle_quantity: if complex_pair { lambda + rho } else { f64::NAN },
    }
}
