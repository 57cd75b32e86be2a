//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

/// `../shared` beside the repository, or `None` when absent outside CI.
/// With `CI` set a missing folder fails the test loudly instead of skipping it.
pub fn shared() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared");
    if dir.join("robots").is_dir() {
        return Some(dir);
    }
    if std::env::var_os("CI").is_some() {
        panic!("../shared/robots is missing: CI must run with the shared data beside the repo ({})", dir.display());
    }
    eprintln!("skipping: ../shared is not present");
    None
}

/// Parses a YAML file from `../shared`.
pub fn yaml(path: &std::path::Path) -> serde_yaml::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_yaml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A YAML sequence of numbers as f64s.
pub fn floats(v: &serde_yaml::Value) -> Vec<f64> {
    v.as_sequence().expect("sequence").iter().map(|x| x.as_f64().expect("number")).collect()
}

/// Whether a graphics adapter opens here (rendering tests skip without one); with `CI`
/// set a missing adapter fails the test instead.
pub fn adapter_available() -> bool {
    match takt::render::headless::Headless::new() {
        Ok(_) => true,
        Err(e) if std::env::var_os("CI").is_some() => panic!("CI needs a graphics adapter: {e}"),
        Err(e) => {
            eprintln!("skipping: {e}");
            false
        }
    }
}
