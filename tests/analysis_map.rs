//! The approximate 1-D map (issue 4, thesis ch. 3.2): the fitted Π̃ reproduces the measured
//! lobes it was fitted to, within the errors stated in docs/reproducing-the-thesis.md.

use relief_valve::analysis::map::{MapOptions, analyse_map, iterate};
use relief_valve::model::ValveParams;
use relief_valve::sim::SimOptions;

#[test]
fn the_fitted_map_reproduces_the_measured_lobes() {
    let params = ValveParams::default();
    let opts = MapOptions {
        scan: 600,
        border_tol: 1e-12,
        ..MapOptions::default()
    };
    let a = analyse_map(&params, &SimOptions::default(), &opts).unwrap();
    let e = &a.errors;
    assert!(a.lobes.len() >= 10, "{} lobes", a.lobes.len());
    // Lobes are indexed by consecutive impact counts, left to right, and accumulate on 0.
    for w in a.lobes.windows(2) {
        assert_eq!(w[1].impacts, w[0].impacts + 1);
        assert_eq!(w[0].right, w[1].left);
        assert!(w[1].right - w[1].left < w[0].right - w[0].left);
    }
    assert!(a.lobes.last().unwrap().right < 0.0);
    // The first lobe: p(u) = cubic + d·√u within 5 % of the lobe's height at every fit point,
    // 2 % RMS.
    assert!(e.first_lobe_max < 0.05, "{e:?}");
    assert!(e.first_lobe_rms < 0.02, "{e:?}");
    // Every fitted lobe through the self-similar model: within 10 % RMS of its height.
    assert!(
        e.per_lobe_rms.iter().all(|&r| r < 0.1),
        "{:?}",
        e.per_lobe_rms
    );
    // Successive chatter flights shrink by r, so the lobe widths should too.
    assert!(
        (a.map.m.exp() - params.r).abs() < 0.01,
        "e^M = {}",
        a.map.m.exp()
    );
    // The geometric series of the first lobe must land near the border point and flat value.
    let m = &a.map;
    assert!(m.x_inf_series.abs() < 0.01 * m.x0.abs(), "{m:?}");
    assert!((m.y_inf_series - m.flat).abs() < 0.02 * m.y0.abs(), "{m:?}");
    // The complete-chatter side maps to the border orbit itself.
    assert!(m.flat.abs() < 1e-8, "{m:?}");
    // At q_c the border point is a fixed point of the approximate map.
    let orbit = iterate(m, 0.0, 1e-6, 5, 5);
    assert!(
        orbit.iter().all(|x| (x - m.flat).abs() < 1e-12),
        "{orbit:?}"
    );
}
