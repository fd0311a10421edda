//! Packaging of the relief-valve FMU, and the native reference runs the FMU is tested against.

pub mod documentation;
pub mod reference;
pub mod ssp;
pub mod systems;
