//! The relief valve physics (spec §1–4).
