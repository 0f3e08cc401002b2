//! The `fwmav` tools as a library: the FMU registry, packaging and generated descriptions,
//! used by the `fwmav` command and its tests.

pub mod benchmark;
pub mod binary_check;
pub mod closed_loop;
pub mod cross;
pub mod csv_file;
pub mod describe;
pub mod dist;
pub mod fmus;
pub mod identify;
pub mod master;
pub mod paper;
pub mod platform;
pub mod plot;
pub mod ssp;
pub mod sweep;
pub mod universal;
