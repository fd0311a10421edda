//! Numerical continuation of the valve's periodic orbits on the Poincaré section `y3 = c`
//! (falling), with their stability (thesis ch. 3, the `bounce` toolbox):
//! - [`variational`]: the valve with its variational equations and saltation matrices, run by
//!   the simulator itself;
//! - [`section_map`]: the Poincaré map `P^k` and its exact Jacobian.

pub mod section_map;
pub mod variational;
