//! Dormand–Prince 5(4) as in Hairer's `dopri5.f`, with its 4th-order continuous extension
//! (`contd5`). Coefficients are the published rationals, evaluated at compile time.

use super::{N_CONT, N_STAGES, OdeSystem, State, Tolerances, Trial, mean_sq, scale, stage_point};

/// Index of f(t+h, y_new) among the stages (FSAL: it is stage 7).
pub(super) const FNEW: usize = 6;

/// Nodes c_i (0-based stage index).
pub(super) const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];

/// Rows a_ij as (j, a_ij), zero entries omitted. Row 6 is the 5th-order solution b_j.
pub(super) const A: [&[(usize, f64)]; 7] = [
    &[],
    &[(0, 1.0 / 5.0)],
    &[(0, 3.0 / 40.0), (1, 9.0 / 40.0)],
    &[(0, 44.0 / 45.0), (1, -56.0 / 15.0), (2, 32.0 / 9.0)],
    &[
        (0, 19372.0 / 6561.0),
        (1, -25360.0 / 2187.0),
        (2, 64448.0 / 6561.0),
        (3, -212.0 / 729.0),
    ],
    &[
        (0, 9017.0 / 3168.0),
        (1, -355.0 / 33.0),
        (2, 46732.0 / 5247.0),
        (3, 49.0 / 176.0),
        (4, -5103.0 / 18656.0),
    ],
    &[
        (0, 35.0 / 384.0),
        (2, 500.0 / 1113.0),
        (3, 125.0 / 192.0),
        (4, -2187.0 / 6784.0),
        (5, 11.0 / 84.0),
    ],
];

/// Error coefficients e_j = b_j - bhat_j (Hairer's e1..e7; stage 6 is f(t+h, y_new)).
pub(super) const E: [(usize, f64); 6] = [
    (0, 71.0 / 57600.0),
    (2, -71.0 / 16695.0),
    (3, 71.0 / 1920.0),
    (4, -17253.0 / 339200.0),
    (5, 22.0 / 525.0),
    (6, -1.0 / 40.0),
];

/// Dense-output coefficients d_j of Hairer's `dopri5.f` (Shampine's optimal c6 variant).
pub(super) const D: [(usize, f64); 6] = [
    (0, -12715105075.0 / 11282082432.0),
    (2, 87487479700.0 / 32700410799.0),
    (3, -10690763975.0 / 1880347072.0),
    (4, 701980252875.0 / 199316789632.0),
    (5, -1453857185.0 / 822651844.0),
    (6, 69997945.0 / 29380423.0),
];

/// One DOPRI5 attempt of size h from (t, y) with k1 = dy; fills k[0..7] (k[6] = f(t_new, y_new)).
/// Costs 6 evaluations.
#[allow(clippy::too_many_arguments)] // internal; mirrors Hairer's argument list
pub(super) fn attempt<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    t: f64,
    y: &State<N>,
    dy: &State<N>,
    h: f64,
    t_new: f64,
    tol: &Tolerances,
    w: &State<N>,
    k: &mut [State<N>; N_STAGES],
) -> Trial<N> {
    k[0] = *dy;
    for s in 1..6 {
        let ys = stage_point(y, h, k, A[s]);
        k[s] = sys.rhs(t + C[s] * h, &ys);
    }
    let y_new = stage_point(y, h, k, A[6]);
    // Stage 7 at t_new (== t + h up to the exact landing on t_max).
    k[FNEW] = sys.rhs(t_new, &y_new);
    let mut e = State::<N>::zeros();
    for &(j, c) in &E {
        e.axpy(c, &k[j], 1.0);
    }
    e *= h;
    let err = mean_sq(&e, &scale(tol, w, y, &y_new)).sqrt();
    Trial {
        y_new,
        err,
        evals: 6,
    }
}

/// Hairer's dense-output preparation for `contd5` (no evaluations).
pub(super) fn dense_coefficients<const N: usize>(
    y: &State<N>,
    y_new: &State<N>,
    h: f64,
    k: &[State<N>; N_STAGES],
    cont: &mut [State<N>; N_CONT],
) {
    let ydiff = y_new - y;
    let bspl = k[0] * h - ydiff;
    let mut c4 = State::<N>::zeros();
    for &(j, d) in &D {
        c4.axpy(d, &k[j], 1.0);
    }
    cont[0] = *y;
    cont[1] = ydiff;
    cont[2] = bspl;
    cont[3] = ydiff - k[FNEW] * h - bspl;
    cont[4] = c4 * h;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tableau_is_consistent() {
        // Row sums equal the nodes; the 5th- and 4th-order weights both sum to 1.
        for (i, row) in A.iter().enumerate() {
            let s: f64 = row.iter().map(|&(_, a)| a).sum();
            assert!((s - C[i]).abs() < 1e-15, "row {i}: {s} vs {}", C[i]);
        }
        let e: f64 = E.iter().map(|&(_, e)| e).sum();
        assert!(e.abs() < 1e-16);
        // Order condition sum b_j c_j^4 = 1/5 (5th order).
        let s: f64 = A[6].iter().map(|&(j, b)| b * C[j].powi(4)).sum();
        assert!((s - 0.2).abs() < 1e-15);
    }
}
