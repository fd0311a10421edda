//! Embedded Runge–Kutta steppers with dense output.
