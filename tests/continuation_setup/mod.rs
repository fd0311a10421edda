//! The section map both continuation test files start from: period one in q on the thesis's
//! section, from the default valve.

use relief_valve::analysis::bifurcation::Param;
use relief_valve::analysis::continuation::section_map::MapSetup;
use relief_valve::model::ValveParams;
use relief_valve::sim::SimOptions;

pub use relief_valve::analysis::poincare::THESIS_SECTION as SECTION;

pub fn setup(q: f64) -> MapSetup {
    MapSetup {
        params: ValveParams {
            q,
            ..ValveParams::default()
        },
        shape: None,
        param: Param::Q,
        section: SECTION,
        returns: 1,
        max_return_time: 50.0,
        sim: SimOptions::default(),
    }
}
