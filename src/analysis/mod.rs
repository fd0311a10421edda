//! Analyses built on the native simulator (thesis ch. 3–4): periodic orbits, the orbit family and
//! its border, Poincaré sections, bifurcation diagrams, the approximate 1-D map, the free-flight
//! equilibrium, and the plots of them.

pub mod bifurcation;
pub mod border;
pub mod chart;
pub mod continuation;
pub mod equilibrium;
pub mod family;
pub mod fit;
pub mod homoclinic;
pub mod map;
pub mod orbit;
pub mod plot;
pub mod poincare;
pub mod regime;
pub mod regime_map;
