//! Analyses built on the native simulator: periodic orbits, and (later) Poincaré sections,
//! orbit families and bifurcation diagrams.

pub mod orbit;
