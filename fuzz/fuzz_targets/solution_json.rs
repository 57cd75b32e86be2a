//! Fuzzes [`takt::fuzzing::solution_json`].
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| takt::fuzzing::solution_json(data));
