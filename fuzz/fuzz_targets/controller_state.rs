#![no_main]

libfuzzer_sys::fuzz_target!(
    |data: &[u8]| fwmav_fuzz::state::run::<fmu_controller::ControllerFmu>(data)
);
