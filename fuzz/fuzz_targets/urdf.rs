//! Fuzzes [`takt::fuzzing::urdf`].
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| takt::fuzzing::urdf(data));
