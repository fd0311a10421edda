//! Impact at the seat (spec §2): `g(y) = (y1, −r·y2, y3) = y + W·v(y)` with `W = (0, −(1+r), 0)`.

use super::{State, VELOCITY};

/// The reset direction `W = (0, −(1 + r), 0, …)`: the velocity component only.
pub fn reset_direction<const N: usize>(r: f64) -> State<N> {
    let mut w = State::<N>::zeros();
    w[VELOCITY] = -(1.0 + r);
    w
}

/// The impact reset `g(y) = y + W·v(y)`, reversing the velocity with restitution `r`.
pub fn impact<const N: usize>(r: f64, y: &State<N>) -> State<N> {
    let mut out = *y;
    // Written as −r·v rather than v + W·v so the outgoing speed is exact.
    out[VELOCITY] = -r * y[VELOCITY];
    out
}

/// The inverse of [`impact`]: the pre-impact state of a post-impact one (velocity `−v/r`), for
/// orbits run backwards in time.
pub fn inverse_impact<const N: usize>(r: f64, y: &State<N>) -> State<N> {
    let mut out = *y;
    out[VELOCITY] = -y[VELOCITY] / r;
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reset_agrees_with_its_w_form() {
        let y = State::<3>::new(0.0, -0.3, 9.9);
        let g = impact(0.8, &y);
        let w_form = y + reset_direction::<3>(0.8) * y[VELOCITY];
        assert!((g - w_form).amax() < 1e-16);
        assert_eq!(g[VELOCITY], 0.8 * 0.3);
        assert_eq!((g[0], g[2]), (y[0], y[2]));
    }

    #[test]
    fn the_inverse_impact_undoes_the_impact() {
        let y = State::<3>::new(0.0, -0.3, 9.9);
        let back = inverse_impact(0.8, &impact(0.8, &y));
        assert!((back - y).amax() < 1e-16, "{back:?}");
    }
}
