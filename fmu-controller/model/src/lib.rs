//! Control laws (FOFTSMC, FTSMC, PID) and the fractional-order operators they use.

pub mod fractional;
