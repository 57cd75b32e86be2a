//! Fuzzes [`takt::fuzzing::targets_csv`].
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| takt::fuzzing::targets_csv(data));
