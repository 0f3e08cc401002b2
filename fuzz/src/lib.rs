//! The fuzz targets' shared parts: a byte decoder, a C-style master over the FMI layer's ABI
//! functions, and the checks each target makes. The targets in `fuzz_targets/` are one line
//! each, so that `tests/` and the seed generator run exactly what libFuzzer runs.

// The harness is a master: its functions take the handles (instances, states) the FMU gave
// it and pass them back to the C ABI, as every master does. Marking each unsafe would move the
// same trust to their callers, which are this crate's targets and seed generator.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

pub mod bytes;
pub mod calls;
pub mod files;
pub mod master;
pub mod state;
