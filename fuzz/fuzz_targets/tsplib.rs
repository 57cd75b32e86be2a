//! Fuzzes [`takt::fuzzing::tsplib_file`].
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| takt::fuzzing::tsplib_file(data));
