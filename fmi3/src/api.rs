//! The 75 exported functions as a table of typed function pointers, so tests (and the
//! conformance suite) can drive any FMU library in-process through the C ABI.

use crate::types::*;

crate::__fmi3_functions!(api);
