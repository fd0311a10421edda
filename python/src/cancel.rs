//! A regime map on all cores under a Python progress callback, for the thesis plane
//! (`regime_map`) and the SI plane (`si_regime_map`) alike: `progress(points_done)` is called
//! after each chunk, and an exception it raises ends the map (the chunks not yet started are
//! skipped) and is raised to the caller.

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use relief_valve::analysis::poincare::AnalysisError;
use relief_valve::analysis::regime::{Regime, RegimeKind};
use relief_valve::analysis::regime_map::{Grid, RegimePlane, regime_map};

/// A plane whose points are skipped once the map is cancelled; their placeholders are never
/// returned.
struct Cancellable<'a> {
    plane: &'a dyn RegimePlane,
    cancelled: &'a AtomicBool,
}

impl RegimePlane for Cancellable<'_> {
    fn check(&self, x: f64, y: f64) -> Result<(), AnalysisError> {
        self.plane.check(x, y)
    }

    fn classify(&self, x: f64, y: f64) -> Regime {
        if self.cancelled.load(Ordering::Relaxed) {
            Regime {
                kind: RegimeKind::Unresolved,
                period: None,
                impacts: 0,
                stop_impacts: 0,
                distinct_points: 0,
                error: None,
            }
        } else {
            self.plane.classify(x, y)
        }
    }
}

/// The whole map of `plane` over `grid` (rayon), the GIL released while it runs.
pub(crate) fn map_with_progress(
    py: Python<'_>,
    plane: &dyn RegimePlane,
    grid: &Grid,
    force: bool,
    progress: Option<Py<PyAny>>,
) -> PyResult<Vec<Regime>> {
    let done = AtomicUsize::new(0);
    let cancelled = AtomicBool::new(false);
    let failure: Mutex<Option<PyErr>> = Mutex::new(None);
    let report = |n: usize| {
        let total = done.fetch_add(n, Ordering::Relaxed) + n;
        let Some(f) = &progress else { return };
        // The test and the store are made holding the GIL, which serializes the callback's
        // calls: a chunk that finished while another chunk's call was raising sees the flag
        // and does not call again.
        Python::attach(|py| {
            if cancelled.load(Ordering::SeqCst) {
                return;
            }
            if let Err(e) = f.call1(py, (total,)) {
                cancelled.store(true, Ordering::SeqCst);
                if let Ok(mut first) = failure.lock() {
                    first.get_or_insert(e);
                }
            }
        });
    };
    let cancellable = Cancellable {
        plane,
        cancelled: &cancelled,
    };
    let regimes = py
        .detach(|| regime_map(&cancellable, grid, force, &report))
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    if let Some(e) = failure.into_inner().ok().flatten() {
        return Err(e);
    }
    Ok(regimes)
}
