//! FMU binary.
