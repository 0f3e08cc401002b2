//! The fuzz targets' shared parts: a byte decoder, a C-style master over the FMI layer's ABI
//! functions, and the checks each target makes. The targets in `fuzz_targets/` are one line
//! each, so that `tests/` and the seed generator run exactly what libFuzzer runs.

pub mod bytes;
pub mod calls;
pub mod files;
pub mod master;
pub mod state;
