//! Built-in robot models, embedded in the binary from `assets/robots/`.
//!
//! Each is a URDF plus a robot file with its OPW parameters and accelerations; the
//! URDF's mesh files (real visual meshes, fitted convex collision pieces) live in
//! `assets/robots/<model>/` and are embedded by `build.rs`. Models are built once, on first use, and shared.

use super::spec::RobotSpec;
use super::urdf::MeshFiles;
use super::{RobotError, RobotModel};
use std::collections::HashMap;
use std::path::Path;
use std::sync::{Arc, Mutex, OnceLock};

struct Builtin {
    name: &'static str,
    spec: &'static str,
    urdf: &'static str,
}

macro_rules! builtin {
    ($name:literal) => {
        Builtin { name: $name, spec: include_str!(concat!("../../assets/robots/", $name, ".robot.json")), urdf: include_str!(concat!("../../assets/robots/", $name, ".urdf")) }
    };
}

include!(concat!(env!("OUT_DIR"), "/builtin_files.rs"));

const BUILTINS: &[Builtin] = &[builtin!("fanuc-r2000ic-165f"), builtin!("abb-irb2400-10"), builtin!("kuka-kr6-r700-sixx")];

/// Names of the built-in models, in catalog order.
pub fn names() -> Vec<String> {
    BUILTINS.iter().map(|b| b.name.to_string()).collect()
}

/// The built-in model of this name, `Ok(None)` when there is none. An error means the
/// embedded description itself is broken (a bug caught by the tests).
pub fn builtin(name: &str) -> Result<Option<Arc<RobotModel>>, RobotError> {
    static CACHE: OnceLock<Mutex<HashMap<&'static str, Arc<RobotModel>>>> = OnceLock::new();
    let Some(b) = BUILTINS.iter().find(|b| b.name == name) else { return Ok(None) };
    let cache = CACHE.get_or_init(Default::default);
    if let Some(m) = cache.lock().unwrap_or_else(|e| e.into_inner()).get(b.name) {
        return Ok(Some(m.clone()));
    }
    let origin = Path::new("<built-in>").join(format!("{}.robot.json", b.name));
    let spec = RobotSpec::parse(b.spec, &origin)?;
    let urdf_origin = Path::new("<built-in>").join(&spec.urdf);
    let model = Arc::new(spec.build_from_urdf_text(b.urdf, &urdf_origin, MeshFiles::Embedded(BUILTIN_FILES))?);
    cache.lock().unwrap_or_else(|e| e.into_inner()).insert(b.name, model.clone());
    Ok(Some(model))
}

/// Every built-in model, in catalog order.
pub fn all() -> Result<Vec<Arc<RobotModel>>, RobotError> {
    BUILTINS.iter().map(|b| builtin(b.name).map(|m| m.expect("listed built-in"))).collect()
}
