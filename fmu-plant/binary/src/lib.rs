//! `FWMAVPlant.so`: the FMI 2.0 C ABI over [`fmu_plant::PlantFmu`].
#![allow(non_snake_case)]

fmi2_export::export_fmi2!(fmu_plant::PlantFmu);
