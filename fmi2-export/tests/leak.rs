//! Alone in its process, so that other tests' allocations do not move the resident size.

use fmi2_export::abi::*;
use fmi2_export::trivial::{self, Trivial};
use fmi2_testing::*;
use std::ptr::null_mut;

fn resident_kib() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap();
    let pages: u64 = statm.split_whitespace().nth(1).unwrap().parse().unwrap();
    pages * 4
}

#[test]
fn thousands_of_instantiate_free_cycles_do_not_leak() {
    let cycle = || {
        let f = Fmu::running();
        f.set(trivial::U.vr(), 1.0);
        f.step(0.0, 0.01);
        let mut s: fmi2FMUstate = null_mut();
        unsafe {
            get_fmu_state::<Trivial>(f.desc, f.c, &mut s);
            free_fmu_state::<Trivial>(f.desc, f.c, &mut s);
        }
    };
    for _ in 0..2_000 {
        cycle();
    }
    let before = resident_kib();
    for _ in 0..20_000 {
        cycle();
    }
    let grown = resident_kib().saturating_sub(before);
    assert!(
        grown < 2048,
        "resident memory grew by {grown} KiB over 20,000 cycles"
    );
}
