#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| fwmav_fuzz::files::identify_config(data));
