//! `FWMAVController.so`: the FMI 2.0 C ABI over [`fmu_controller::ControllerFmu`].
#![allow(non_snake_case)]

fmi2_export::export_fmi2!(fmu_controller::ControllerFmu);
