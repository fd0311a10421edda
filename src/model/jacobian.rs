//! The analytic Jacobians of the vector fields (spec §2) and of the valve flow, with respect to
//! the state `y = (y1, y2, y3)` and the pump flow `q`, per mode. Exact derivatives of exactly
//! the functions in `flight` and `stick` (the FMU's directional derivatives come from here).
//!
//! ```text
//! flight  f(y) = (y2, −κ·y2 − (y1+δ) + y3, β·(q − y1·√y3))
//!   ∂f/∂y = [ 0      1   0          ]     ∂f/∂q = (0, 0, β)
//!           [ −1    −κ   1          ]
//!           [ −β√y3  0  −β·y1/(2√y3)]
//! stick   f(y) = (0, 0, β·q)            ∂f/∂y = 0,  ∂f/∂q = (0, 0, β)
//! valve flow  y1·√y3                   ∇ = (√y3, 0, y1/(2√y3)),  ∂/∂q = 0
//! ```
//! The flow takes √ of `max(y3, 0)` (see [`super::flight::valve_flow`]): for `y3 ≤ 0` it is the
//! constant 0 and so are its derivatives (at `y3 = 0` this is the derivative from below, the
//! one from above being infinite for `y1 ≠ 0`; the domain is `y3 ≥ 0` and the pressure of a
//! run stays near δ).

use super::{State, ValveParams};

/// A Jacobian of three components with respect to the state and to `q`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jacobian {
    /// `∂f_i/∂y_j`.
    pub wrt_state: nalgebra::SMatrix<f64, 3, 3>,
    /// `∂f_i/∂q`.
    pub wrt_q: State<3>,
}

/// The gradient of a scalar with respect to the state and to `q`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gradient {
    pub wrt_state: State<3>,
    pub wrt_q: f64,
}

/// The gradient of the valve flow `y1·√y3` (`√` of `max(y3, 0)`).
pub fn valve_flow_gradient(y: &State<3>) -> Gradient {
    let wrt_state = if y[2] > 0.0 {
        let s = y[2].sqrt();
        State::<3>::new(s, 0.0, y[0] / (2.0 * s))
    } else {
        State::<3>::zeros()
    };
    Gradient {
        wrt_state,
        wrt_q: 0.0,
    }
}

/// The Jacobian of the flight vector field `f(y)`.
pub fn flight_field_jacobian(p: &ValveParams, y: &State<3>) -> Jacobian {
    let flow = valve_flow_gradient(y).wrt_state;
    Jacobian {
        wrt_state: nalgebra::SMatrix::<f64, 3, 3>::new(
            0.0,
            1.0,
            0.0,
            -1.0,
            -p.kappa,
            1.0,
            -p.beta * flow[0],
            0.0,
            -p.beta * flow[2],
        ),
        wrt_q: State::<3>::new(0.0, 0.0, p.beta),
    }
}

/// The Jacobian of the stick vector field `(0, 0, β·q)`.
pub fn stick_field_jacobian(p: &ValveParams) -> Jacobian {
    Jacobian {
        wrt_state: nalgebra::SMatrix::<f64, 3, 3>::zeros(),
        wrt_q: State::<3>::new(0.0, 0.0, p.beta),
    }
}

#[cfg(test)]
mod tests {
    use super::super::{flight, stick};
    use super::*;

    /// Central differences of `g` in each of y1, y2, y3, q.
    fn central(
        p: &ValveParams,
        y: &State<3>,
        g: impl Fn(&ValveParams, &State<3>) -> State<3>,
    ) -> [State<3>; 4] {
        let mut cols = [State::<3>::zeros(); 4];
        for (j, col) in cols.iter_mut().enumerate() {
            let scale = if j < 3 { y[j].abs() } else { p.q.abs() };
            let h = 1e-6 * scale.max(1e-3);
            let (mut pp, mut pm, mut yp, mut ym) = (*p, *p, *y, *y);
            if j < 3 {
                yp[j] += h;
                ym[j] -= h;
            } else {
                pp.q += h;
                pm.q -= h;
            }
            *col = (g(&pp, &yp) - g(&pm, &ym)) / (2.0 * h);
        }
        cols
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-6 * a.abs().max(b.abs()).max(1.0)
    }

    #[test]
    fn flight_and_stick_jacobians_match_central_differences() {
        let p = ValveParams::default();
        let y = State::<3>::new(0.01, -0.05, 9.8);
        let j = flight_field_jacobian(&p, &y);
        let fd = central(&p, &y, flight::flight_field);
        for (c, col) in fd.iter().enumerate() {
            for r in 0..3 {
                let exact = if c < 3 {
                    j.wrt_state[(r, c)]
                } else {
                    j.wrt_q[r]
                };
                assert!(close(exact, col[r]), "({r},{c}): {exact} vs {}", col[r]);
            }
        }
        let j = stick_field_jacobian(&p);
        let fd = central(&p, &y, |p, _| stick::stick_field(p));
        for (c, col) in fd.iter().enumerate() {
            for r in 0..3 {
                let exact = if c < 3 {
                    j.wrt_state[(r, c)]
                } else {
                    j.wrt_q[r]
                };
                assert!(close(exact, col[r]));
            }
        }
    }

    #[test]
    fn the_flow_gradient_is_zero_where_the_flow_is_clamped() {
        let g = valve_flow_gradient(&State::<3>::new(0.1, 0.0, -1e-12));
        assert_eq!(g.wrt_state, State::<3>::zeros());
    }
}
