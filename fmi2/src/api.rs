//! The 34 exported functions as a table of typed function pointers, so tests (and the
//! conformance suite) can drive any FMU library in-process through the C ABI.

use crate::types::*;

crate::__fmi2_functions!(api);
