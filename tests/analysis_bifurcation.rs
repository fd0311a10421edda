//! Bifurcation sweeps (issue 4): the same diagram serially and in parallel, bit for bit.

use relief_valve::analysis::bifurcation::{
    Column, Coordinate, Param, Sweep, chain_ranges, sweep, trend,
};
use relief_valve::analysis::family::linspace;
use relief_valve::analysis::poincare::{ReturnOptions, THESIS_SECTION};
use relief_valve::model::ValveParams;
use relief_valve::sim::SimOptions;

type Bits = Vec<(u64, Vec<(u64, u64, u64, u64)>)>;

fn bits(columns: &[Column]) -> Bits {
    columns
        .iter()
        .map(|c| {
            (
                c.value.to_bits(),
                c.points
                    .iter()
                    .map(|p| {
                        (
                            p.time.to_bits(),
                            p.lift.to_bits(),
                            p.velocity.to_bits(),
                            p.impacts,
                        )
                    })
                    .collect(),
            )
        })
        .collect()
}

fn small_sweep(param: Param, from: f64, to: f64, continuation: bool) -> Sweep {
    Sweep {
        param,
        // Past the border, where the steady states are sensitive: any difference in how a value
        // is computed shows.
        values: linspace(from, to, 9),
        section: THESIS_SECTION,
        returns: ReturnOptions {
            transient: 15,
            samples: 10,
            ..Default::default()
        },
        continuation,
        chains: 3,
    }
}

#[test]
fn parallel_and_serial_sweeps_agree_bit_for_bit() {
    let base = ValveParams::default();
    let options = SimOptions::default();
    for continuation in [false, true] {
        let spec = small_sweep(Param::Q, 0.0202, 0.024, continuation);
        let serial = sweep(&base, &options, &spec, false, &|| {});
        let count = std::sync::atomic::AtomicUsize::new(0);
        let parallel = sweep(&base, &options, &spec, true, &|| {
            count.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        });
        assert_eq!(count.into_inner(), spec.values.len());
        assert_eq!(serial.len(), spec.values.len());
        assert!(
            serial
                .iter()
                .all(|c| c.error.is_none() && c.points.len() == 10)
        );
        assert_eq!(
            bits(&serial),
            bits(&parallel),
            "continuation = {continuation}"
        );
        // The order is the order of the values.
        for (c, v) in serial.iter().zip(&spec.values) {
            assert_eq!(c.value, *v);
        }
    }
}

#[test]
fn continuation_changes_the_start_but_not_the_order() {
    let base = ValveParams::default();
    let options = SimOptions::default();
    let fresh = sweep(
        &base,
        &options,
        &small_sweep(Param::Q, 0.0202, 0.024, false),
        true,
        &|| {},
    );
    let cont = sweep(
        &base,
        &options,
        &small_sweep(Param::Q, 0.0202, 0.024, true),
        true,
        &|| {},
    );
    // The first value of each chain starts from release, as without continuation.
    for r in chain_ranges(9, 3) {
        assert_eq!(
            bits(&fresh[r.start..r.start + 1]),
            bits(&cont[r.start..r.start + 1])
        );
    }
    // A continued value starts on the section, at time 0: its first kept crossing comes earlier
    // than from release (which spends half an oscillation before its first crossing).
    assert_ne!(bits(&fresh[1..2]), bits(&cont[1..2]));
}

#[test]
fn chains_cover_the_values_in_order() {
    for (n, k) in [(200, 1), (200, 3), (7, 7), (5, 9), (1, 2)] {
        let r = chain_ranges(n, k);
        assert_eq!(r.first().unwrap().start, 0);
        assert_eq!(r.last().unwrap().end, n);
        for w in r.windows(2) {
            assert_eq!(w[0].end, w[1].start);
            assert!(w[0].len().abs_diff(w[1].len()) <= 1);
        }
    }
}

#[test]
fn delta_and_q_sweeps_drift_linearly_and_detrending_removes_it() {
    let base = ValveParams {
        q: 0.016,
        ..Default::default()
    };
    let options = SimOptions::default();
    // Below the border the steady state is the period-1 orbit, whose section point drifts
    // smoothly with the parameter: a linear fit leaves residuals far below the drift.
    for (param, from, to) in [(Param::Delta, 9.9, 10.1), (Param::Q, 0.015, 0.017)] {
        let spec = Sweep {
            values: linspace(from, to, 5),
            ..small_sweep(param, from, to, false)
        };
        let cols = sweep(&base, &options, &spec, true, &|| {});
        assert!(
            cols.iter().all(|c| c.error.is_none()),
            "{param:?}: {cols:?}"
        );
        let fit = trend(&cols, Coordinate::Velocity, 1).unwrap();
        let raw: Vec<f64> = cols.iter().map(|c| c.points[0].velocity).collect();
        let drift = raw.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - raw.iter().cloned().fold(f64::INFINITY, f64::min);
        let resid = cols
            .iter()
            .flat_map(|c| {
                c.points
                    .iter()
                    .map(|p| (p.velocity - fit.eval(c.value)).abs())
            })
            .fold(0.0, f64::max);
        assert!(
            drift > 0.0 && resid < 0.2 * drift,
            "{param:?}: drift {drift}, residual {resid}"
        );
    }
}

#[test]
fn an_r_sweep_below_the_border_keeps_the_section_point() {
    // With complete chatter every oscillation restarts at release (0, 0, δ), and the flight from
    // release to the falling crossing has no impact: the section point cannot depend on r (a period-1 sweep's points are the same to solver
    // precision, where a q sweep's drift by about 1e-3, see above), while
    // the impacts per return do.
    let base = ValveParams {
        q: 0.016,
        ..Default::default()
    };
    let spec = Sweep {
        values: linspace(0.76, 0.79, 4),
        ..small_sweep(Param::R, 0.76, 0.79, false)
    };
    let cols = sweep(&base, &SimOptions::default(), &spec, true, &|| {});
    let first = cols[0].points[0];
    for c in &cols {
        // Equal to solver precision (the release times differ, so the rounding does).
        for p in &c.points {
            assert!((p.lift - first.lift).abs() < 1e-9, "{p:?} vs {first:?}");
            assert!(
                (p.velocity - first.velocity).abs() < 1e-9,
                "{p:?} vs {first:?}"
            );
        }
    }
    let impacts: Vec<u64> = cols.iter().map(|c| c.points[0].impacts).collect();
    assert!(impacts.windows(2).all(|w| w[1] > w[0]), "{impacts:?}");
}
