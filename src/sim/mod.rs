//! The hybrid simulator.
