//! The model contract lives below both the physics and the simulator, in
//! [`crate::model::hybrid_model`]; it is re-exported here, where the simulator's users find it.

pub use crate::model::hybrid_model::{HybridModel, SeriesModel};
