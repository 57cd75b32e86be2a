//! Fuzzes [`takt::fuzzing::cell_json`].
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| takt::fuzzing::cell_json(data));
