//! The free-flight equilibrium and its eigenvalues, checked against the characteristic
//! polynomial solved independently (real root by bisection, the pair by deflation).

use relief_valve::analysis::equilibrium::equilibrium;
use relief_valve::model::{State, ValveParams, flight};

/// The characteristic polynomial `λ³ + a2·λ² + a1·λ + a0` of the flight Jacobian, from its
/// invariants written out by hand: trace, principal minors, determinant.
fn char_poly(p: &ValveParams, y1: f64, y3: f64) -> (f64, f64, f64) {
    let s = y3.sqrt();
    let c = p.beta * y1 / (2.0 * s);
    let trace = -p.kappa - c;
    let minors = 1.0 + p.kappa * c;
    let det = -(c + p.beta * s);
    (-trace, minors, -det)
}

#[test]
fn equilibrium_solves_the_field_and_its_spectrum_the_cubic() {
    for q in [0.01, 0.02, 0.5] {
        let p = ValveParams {
            q,
            ..Default::default()
        };
        let e = equilibrium(&p);
        let f = flight::flight_field(&p, &State::<3>::new(e.lift, e.velocity, e.pressure));
        assert!(f.amax() < 1e-12, "{f:?}");
        assert!(e.lift > 0.0);
        let (a2, a1, a0) = char_poly(&p, e.lift, e.pressure);
        let cubic = |l: f64| ((l + a2) * l + a1) * l + a0;
        // One real root: bisection on a bracket that the cubic's sign change guarantees.
        let (mut lo, mut hi) = (-100.0, 100.0);
        assert!(cubic(lo) < 0.0 && cubic(hi) > 0.0);
        for _ in 0..200 {
            let m = 0.5 * (lo + hi);
            if cubic(m) < 0.0 { lo = m } else { hi = m }
        }
        let real = 0.5 * (lo + hi);
        // Deflate: λ² + b·λ + c with b = a2 + real, c = a1 + real·b.
        let b = a2 + real;
        let c = a1 + real * b;
        let disc = b * b - 4.0 * c;
        assert!(disc < 0.0, "the other two roots should be a complex pair");
        let (re, im) = (-b / 2.0, (-disc).sqrt() / 2.0);
        let tol = 1e-9 * (1.0 + real.abs());
        assert!(
            (e.real_eigenvalue - real).abs() < tol,
            "{} vs {real}",
            e.real_eigenvalue
        );
        assert!((e.complex_real_part - re).abs() < tol);
        assert!((e.complex_imag_part - im).abs() < tol);
        // Classification from the independent roots.
        assert_eq!(e.saddle_focus, real * re < 0.0);
        assert_eq!(e.shilnikov, real * re < 0.0 && re.abs() < real.abs());
        assert!((e.shilnikov_ratio - re.abs() / real.abs()).abs() < 1e-9);
    }
}

#[test]
fn a_heavily_damped_stiff_valve_is_a_stable_focus_not_a_saddle_focus() {
    // Heavy damping and a small compliance ratio make every eigenvalue stable: a complex pair
    // with the same sign of real part as the real eigenvalue is no saddle-focus.
    let p = ValveParams {
        kappa: 40.0,
        beta: 0.01,
        q: 0.01,
        ..Default::default()
    };
    let e = equilibrium(&p);
    assert!(
        e.eigenvalues.iter().all(|z| z[0] < 0.0),
        "{:?}",
        e.eigenvalues
    );
    assert!(!e.saddle_focus && !e.shilnikov);
}

#[test]
fn zero_flow_puts_the_equilibrium_on_the_seat() {
    let e = equilibrium(&ValveParams {
        q: 0.0,
        ..Default::default()
    });
    assert_eq!(e.lift, 0.0);
    assert_eq!(e.pressure, 10.0);
}
