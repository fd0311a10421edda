//! The manifolds of the free-flight equilibrium on the sphere (issue 10, thesis ch. 5).

use relief_valve::analysis::equilibrium::equilibrium;
use relief_valve::analysis::homoclinic::{SphereSetup, sphere_cut};
use relief_valve::model::{ReliefValve, State, ValveParams};
use relief_valve::sim::{SimOptions, Simulator};

fn setup() -> SphereSetup {
    SphereSetup {
        radius: 1e-2,
        start: 1e-7,
        points: 24,
        max_time: 20.0,
        sim: SimOptions::default(),
    }
}

#[test]
fn the_stable_points_flow_into_the_equilibrium_at_its_stable_rate() {
    let params = ValveParams {
        q: 0.02,
        ..ValveParams::default()
    };
    let cut = sphere_cut(&params, &setup()).unwrap();
    let e = State::<3>::from(cut.equilibrium);
    let lambda = equilibrium(&params).real_eigenvalue;
    for s in cut.stable {
        let s = State::<3>::from(s);
        // On the sphere to the integration error of the distance, which is integrated as a
        // fourth state (measured 7e-12 here).
        assert!(((s - e).norm() - 1e-2).abs() < 1e-10, "{}", (s - e).norm());
        // Forwards from a point of the stable manifold the distance shrinks like e^{λ t}
        // (λ = −4.36); from any other point of the sphere it grows like e^{1.55 t}.
        let t = 3.0;
        let mut sim = Simulator::new(
            ReliefValve::new(params).unwrap(),
            0.0,
            s,
            SimOptions::default(),
        )
        .unwrap();
        sim.advance_to(t, &mut ()).unwrap();
        let d = (sim.state() - e).norm();
        let predicted = 1e-2 * (lambda * t).exp();
        assert!(
            d < 10.0 * predicted && d > 0.1 * predicted,
            "distance {d:e} after {t}, predicted {predicted:e}"
        );
    }
}

#[test]
fn the_unstable_trajectories_return_onto_the_sphere() {
    let params = ValveParams {
        q: 0.02,
        ..ValveParams::default()
    };
    let cut = sphere_cut(&params, &setup()).unwrap();
    let e = State::<3>::from(cut.equilibrium);
    let returned: Vec<State<3>> = cut
        .returns
        .iter()
        .filter_map(|r| r.1.map(State::<3>::from))
        .collect();
    assert!(returned.len() >= 20, "{} of 24 returned", returned.len());
    for y in &returned {
        assert!(((y - e).norm() - 1e-2).abs() < 1e-9, "{}", (y - e).norm());
    }
    // The nearest returned point to s− is refined below the sample spacing.
    let coarse = returned
        .iter()
        .map(|y| (y - State::<3>::from(cut.stable[1])).norm())
        .fold(f64::INFINITY, f64::min);
    assert!(cut.nearest[1].1 <= coarse);
    assert!(cut.signed_distance[1].abs() <= cut.nearest[1].1 * (1.0 + 1e-6));
}
