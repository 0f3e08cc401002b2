//! The test FMU `FWMAVTrivial` (not shipped): the layer's C ABI over [`Trivial`], packaged by
//! `fwmav dist --trivial` for the Python tests and the layer-overhead benchmark.
#![allow(non_snake_case)]

use fmi2_export::trivial::Trivial;

fmi2_export::export_fmi2!(Trivial);
