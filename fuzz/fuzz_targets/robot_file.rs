//! Fuzzes [`takt::fuzzing::robot_file`].
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| takt::fuzzing::robot_file(data));
