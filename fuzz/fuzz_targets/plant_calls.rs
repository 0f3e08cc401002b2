#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| fwmav_fuzz::calls::run::<fmu_plant::PlantFmu>(data));
