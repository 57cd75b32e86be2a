//! The cell file (`takt-cell/1`): its serde form in file units (mm, degrees) and the
//! conversion to and from the in-memory [`Cell`] (SI). Loading resolves robot models
//! and loads meshes, collecting every problem before it fails.

use super::error::{CellError, Problem, Report};
use super::units::{deg_from_rad, m_from_mm, mm_from_m, xyz_mm, WprMemo};
use super::validate::{check_all, obstacle_location, robot_location, target_location, RobotFacts};
use super::{json, paths, pretty, Cell, CellRobot, Metric, ModelRef, Obstacle, ObstacleShape, Settings, Target, CELL_FORMAT};
use crate::geom::{joints_from_deg, Joints, Pose};
use crate::robot::spec::RobotSpec;
use crate::robot::{self, RobotModel, TriMesh};
use glam::{DMat3, DVec3};
use serde::de::{self, MapAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use serde_json::{Map, Value};
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

/// The whole file.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "cell file")]
struct CellDoc {
    #[serde(default)]
    format: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    name: Option<String>,
    #[serde(default)]
    robots: Vec<RobotDoc>,
    #[serde(default)]
    targets: Vec<TargetDoc>,
    #[serde(default)]
    obstacles: Vec<ObstacleDoc>,
    #[serde(default)]
    settings: SettingsDoc,
    #[serde(default, skip_serializing_if = "Map::is_empty")]
    meta: Map<String, Value>,
}

/// `{ "xyz": [mm], "wpr": [deg] }`.
#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "pose")]
struct PoseDoc {
    #[serde(default, deserialize_with = "crate::fixed_array::exact")]
    xyz: [f64; 3],
    #[serde(default, deserialize_with = "crate::fixed_array::exact")]
    wpr: [f64; 3],
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "robot")]
struct RobotDoc {
    name: String,
    model: ModelRef,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    base: Option<PoseDoc>,
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "crate::fixed_array::exact_opt")]
    home: Option<[f64; 6]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    tool: Option<PoseDoc>,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "target")]
struct TargetDoc {
    id: String,
    #[serde(deserialize_with = "crate::fixed_array::exact")]
    xyz: [f64; 3],
    #[serde(deserialize_with = "crate::fixed_array::exact")]
    wpr: [f64; 3],
    #[serde(default)]
    process_time: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    robots: Option<Vec<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    spin_step: Option<f64>,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "obstacle")]
struct ObstacleDoc {
    #[serde(default)]
    name: String,
    #[serde(rename = "box", default, skip_serializing_if = "Option::is_none")]
    box_shape: Option<BoxDoc>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    cylinder: Option<CylinderDoc>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    mesh: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pose: Option<PoseDoc>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    scale: Option<f64>,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "box")]
struct BoxDoc {
    #[serde(deserialize_with = "crate::fixed_array::exact")]
    center: [f64; 3],
    #[serde(deserialize_with = "crate::fixed_array::exact")]
    size: [f64; 3],
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "crate::fixed_array::exact_opt")]
    wpr: Option<[f64; 3]>,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "cylinder")]
struct CylinderDoc {
    #[serde(deserialize_with = "crate::fixed_array::exact")]
    center: [f64; 3],
    radius: f64,
    length: f64,
    #[serde(default, skip_serializing_if = "Option::is_none", deserialize_with = "crate::fixed_array::exact_opt")]
    wpr: Option<[f64; 3]>,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default, rename = "settings")]
struct SettingsDoc {
    alpha: f64,
    beta: f64,
    metric: Metric,
    /// Millimetres.
    safety_margin: f64,
    seed: u64,
    seconds: f64,
    /// Millimetres.
    approach_radius: f64,
    /// Millimetres.
    approach_depth: f64,
}

impl Default for SettingsDoc {
    fn default() -> Self {
        settings_doc(&Settings::default())
    }
}

fn settings_doc(s: &Settings) -> SettingsDoc {
    SettingsDoc {
        alpha: s.alpha,
        beta: s.beta,
        metric: s.metric,
        safety_margin: mm_from_m(s.safety_margin),
        seed: s.seed,
        seconds: s.seconds,
        approach_radius: mm_from_m(s.approach_radius),
        approach_depth: mm_from_m(s.approach_depth),
    }
}

impl Serialize for ModelRef {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self {
            ModelRef::Name(name) => serializer.serialize_str(name),
            ModelRef::Spec(spec) => spec.serialize(serializer),
        }
    }
}

impl<'de> Deserialize<'de> for ModelRef {
    /// A string, or an inline robot object read as a [`RobotSpec`] (so its errors keep
    /// their field path).
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct ModelVisitor;
        impl<'de> Visitor<'de> for ModelVisitor {
            type Value = ModelRef;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a built-in model name, a robot file or URDF path, or an inline model object { \"urdf\": ... }")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<ModelRef, E> {
                Ok(ModelRef::Name(v.to_string()))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<ModelRef, A::Error> {
                RobotSpec::deserialize(de::value::MapAccessDeserializer::new(map)).map(|s| ModelRef::Spec(Box::new(s)))
            }
        }
        deserializer.deserialize_any(ModelVisitor)
    }
}

/// Parses, converts and checks cell-file text (see [`Cell::from_json_str`]).
pub(crate) fn cell_from_text(text: &str, origin: &Path, base_dir: &Path) -> Result<Cell, CellError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text); // a byte-order mark from some editors
    let parsed = json::parse::<CellDoc>(text, origin, format_problem)?;
    let doc = parsed.doc;
    let non_finite: Vec<Problem> = parsed.non_finite.into_iter().map(|p| Problem { location: decorate(&p.location, &doc), message: p.message }).collect();
    let mut report = Report::default();
    let cell = build(doc, origin, base_dir, &mut report);
    if !non_finite.is_empty() {
        // A replaced number can trip a range check at the same place: say it once.
        report.retain(|p| !non_finite.iter().any(|n| overlaps(&n.location, &p.location)));
        report.extend(non_finite);
    }
    match cell {
        Some(cell) if report.is_empty() => Ok(cell),
        _ => Err(CellError::Invalid { path: origin.to_path_buf(), problems: report.into_sorted() }),
    }
}

/// When the text's `format` is another one, that explains unknown keys better.
fn format_problem(text: &str) -> Option<Problem> {
    #[derive(Deserialize)]
    struct Probe {
        format: Option<Value>,
    }
    let probe: Probe = serde_json::from_str(text).ok()?;
    match probe.format? {
        Value::String(f) if f == CELL_FORMAT => None,
        other => Some(Problem::new("format", format!("expected \"{CELL_FORMAT}\", found {other}"))),
    }
}

/// True when one location is the other or inside it.
fn overlaps(a: &str, b: &str) -> bool {
    let inside = |outer: &str, inner: &str| inner.strip_prefix(outer).is_some_and(|rest| rest.is_empty() || rest.starts_with(['.', '[']));
    inside(a, b) || inside(b, a)
}

/// `targets[3].xyz[1]` → `targets[3] (id "W004").xyz[1]`, like the checks' locations.
fn decorate(path: &str, doc: &CellDoc) -> String {
    let Some(open) = path.find('[') else { return path.to_string() };
    let Some(close) = path[open..].find(']').map(|c| open + c) else { return path.to_string() };
    let Ok(index) = path[open + 1..close].parse::<usize>() else { return path.to_string() };
    let head = match &path[..open] {
        "robots" => doc.robots.get(index).map(|r| robot_location(index, &r.name)),
        "targets" => doc.targets.get(index).map(|t| target_location(index, &t.id)),
        "obstacles" => doc.obstacles.get(index).map(|o| obstacle_location(index, &o.name)),
        _ => None,
    };
    match head {
        Some(h) => format!("{h}{}", &path[close + 1..]),
        None => path.to_string(),
    }
}

/// The default cell name: the file name without `.cell.json` / `.json`.
fn default_name(origin: &Path) -> String {
    let file = origin.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
    let stem = file.strip_suffix(".cell.json").or_else(|| file.strip_suffix(".json")).unwrap_or(&file);
    stem.to_string()
}

fn pose_of(doc: &Option<PoseDoc>, memo: &mut WprMemo) -> Pose {
    doc.as_ref().map_or(Pose::IDENTITY, |p| pose_from(p.xyz, p.wpr, memo))
}

fn pose_from(xyz_mm: [f64; 3], wpr_deg: [f64; 3], memo: &mut WprMemo) -> Pose {
    Pose::new(memo.rotation(wpr_deg), DVec3::from(xyz_mm.map(m_from_mm)))
}

/// A robot read from the file, its model resolved if it could be.
struct RobotDraft {
    doc: RobotDoc,
    base: Pose,
    home: Joints,
    tool: Pose,
    model: Option<Arc<RobotModel>>,
}

/// Converts the document, resolving models and loading meshes. Problems go to
/// `report`; the cell is returned only when every model and mesh loaded.
fn build(doc: CellDoc, origin: &Path, base_dir: &Path, report: &mut Report) -> Option<Cell> {
    match &doc.format {
        None => report.push("format", format!("missing; a cell file says \"format\": \"{CELL_FORMAT}\"")),
        Some(f) if f != CELL_FORMAT => report.push("format", format!("expected \"{CELL_FORMAT}\", found {f:?}")),
        Some(_) => {}
    }
    let mut memo = WprMemo::default();

    let mut models = ModelCache::default();
    let robots: Vec<RobotDraft> = doc
        .robots
        .into_iter()
        .enumerate()
        .map(|(i, r)| {
            let model = match models.get(&r.model, base_dir) {
                Ok(m) => Some(m),
                Err(message) => {
                    report.push(format!("{}.model", robot_location(i, &r.name)), message);
                    None
                }
            };
            RobotDraft { base: pose_of(&r.base, &mut memo), tool: pose_of(&r.tool, &mut memo), home: joints_from_deg(r.home.unwrap_or([0.0; 6])), model, doc: r }
        })
        .collect();

    let targets: Vec<Target> = doc
        .targets
        .into_iter()
        .map(|t| Target { pose: pose_from(t.xyz, t.wpr, &mut memo), id: t.id, process_time: t.process_time, robots: t.robots, spin_step: t.spin_step.map(f64::to_radians) })
        .collect();

    let mut all_meshes = true;
    let mut obstacles = Vec::with_capacity(doc.obstacles.len());
    for (i, o) in doc.obstacles.into_iter().enumerate() {
        let loc = obstacle_location(i, &o.name);
        let (obstacle, ok) = obstacle_from(o, &loc, base_dir, &mut memo, report);
        all_meshes &= ok;
        obstacles.push(obstacle);
    }

    let s = &doc.settings;
    let settings = Settings {
        alpha: s.alpha,
        beta: s.beta,
        metric: s.metric,
        safety_margin: m_from_mm(s.safety_margin),
        seed: s.seed,
        seconds: s.seconds,
        approach_radius: m_from_mm(s.approach_radius),
        approach_depth: m_from_mm(s.approach_depth),
    };

    let facts: Vec<RobotFacts> = robots.iter().map(|r| RobotFacts { name: &r.doc.name, model: r.model.as_deref(), base: &r.base, home: &r.home, tool: &r.tool }).collect();
    check_all(&facts, &targets, &obstacles, &settings, report);

    let all_models = robots.iter().all(|r| r.model.is_some());
    if !(all_models && all_meshes) {
        return None;
    }
    let robots = robots.into_iter().filter_map(|r| Some(CellRobot { name: r.doc.name, model_ref: r.doc.model, model: r.model?, base: r.base, home: r.home, tool: r.tool })).collect();
    Some(Cell { name: doc.name.unwrap_or_else(|| default_name(origin)), robots, targets, obstacles, settings, meta: doc.meta, path: None, base_dir: base_dir.to_path_buf(), written_wpr: memo })
}

/// One obstacle, and false when it is unusable: its shape keys are wrong (it is then a
/// stand-in box, so the indices of the others stay right for the checks) or its mesh
/// did not load (it then holds an empty stand-in mesh).
fn obstacle_from(o: ObstacleDoc, loc: &str, base_dir: &Path, memo: &mut WprMemo, report: &mut Report) -> (Obstacle, bool) {
    let given: Vec<&str> = [("box", o.box_shape.is_some()), ("cylinder", o.cylinder.is_some()), ("mesh", o.mesh.is_some())].into_iter().filter_map(|(k, present)| present.then_some(k)).collect();
    if given.len() != 1 {
        let found = if given.is_empty() { "none".to_string() } else { given.join(" and ") };
        report.push(loc, format!("needs exactly one shape: \"box\", \"cylinder\" or \"mesh\" (found {found})"));
        let stand_in = ObstacleShape::Box { pose: Pose::IDENTITY, size: DVec3::ONE };
        return (Obstacle { name: o.name, shape: stand_in }, false);
    }
    if o.mesh.is_none() {
        if o.pose.is_some() {
            report.push(format!("{loc}.pose"), "only mesh obstacles take a pose (a box or cylinder has \"center\" and \"wpr\")");
        }
        if o.scale.is_some() {
            report.push(format!("{loc}.scale"), "only mesh obstacles take a scale");
        }
    }
    let mut mesh_ok = true;
    let shape = if let Some(b) = o.box_shape {
        ObstacleShape::Box { pose: pose_from(b.center, b.wpr.unwrap_or([0.0; 3]), memo), size: DVec3::from(b.size.map(m_from_mm)) }
    } else if let Some(c) = o.cylinder {
        ObstacleShape::Cylinder { pose: pose_from(c.center, c.wpr.unwrap_or([0.0; 3]), memo), radius: m_from_mm(c.radius), length: m_from_mm(c.length) }
    } else {
        let file = o.mesh.unwrap_or_default();
        let unit = m_from_mm(o.scale.unwrap_or(1.0));
        let mesh = if file.trim().is_empty() || !(unit.is_finite() && unit > 0.0) {
            // The checks report the empty name or the bad scale.
            mesh_ok = false;
            Arc::new(TriMesh::default())
        } else {
            match TriMesh::load(&base_dir.join(&file), [unit; 3]) {
                Ok(m) => Arc::new(m),
                Err(e) => {
                    report.push(format!("{loc}.mesh"), format!("cannot load {file:?}: {e}"));
                    mesh_ok = false;
                    Arc::new(TriMesh::default())
                }
            }
        };
        ObstacleShape::Mesh { file, pose: pose_of(&o.pose, memo), unit, mesh }
    };
    (Obstacle { name: o.name, shape }, mesh_ok)
}

/// Resolves each distinct model name once per load.
#[derive(Default)]
struct ModelCache {
    by_name: HashMap<String, Result<Arc<RobotModel>, String>>,
}

impl ModelCache {
    fn get(&mut self, model: &ModelRef, base_dir: &Path) -> Result<Arc<RobotModel>, String> {
        match model {
            ModelRef::Name(name) => self.by_name.entry(name.clone()).or_insert_with(|| robot::load_model(name, base_dir).map_err(|e| e.to_string())).clone(),
            ModelRef::Spec(spec) => spec.build(base_dir).map(Arc::new).map_err(|e| e.to_string()),
        }
    }
}

/// The cell as file text. With `save_dir`, relative paths are rewritten from the cell's
/// folder to that folder.
pub(crate) fn cell_to_text(cell: &Cell, save_dir: Option<&Path>) -> String {
    let rebase = |reference: &str| match save_dir {
        Some(dir) => paths::rebase(reference, &cell.base_dir, dir),
        None => reference.to_string(),
    };
    let memo = &cell.written_wpr;
    let pose_doc = |p: &Pose| PoseDoc { xyz: xyz_mm(p.translation), wpr: memo.wpr_deg(&p.rotation) };
    let wpr_opt = |r: &DMat3| (*r != DMat3::IDENTITY).then(|| memo.wpr_deg(r));
    let doc = CellDoc {
        format: Some(CELL_FORMAT.to_string()),
        name: Some(cell.name.clone()),
        robots: cell
            .robots
            .iter()
            .map(|r| RobotDoc {
                name: r.name.clone(),
                model: match &r.model_ref {
                    ModelRef::Name(n) if names_a_file(n) => ModelRef::Name(rebase(n)),
                    ModelRef::Name(n) => ModelRef::Name(n.clone()),
                    ModelRef::Spec(spec) => ModelRef::Spec(Box::new(RobotSpec { urdf: rebase(&spec.urdf), ..(**spec).clone() })),
                },
                base: Some(pose_doc(&r.base)),
                home: Some(r.home.map(deg_from_rad)),
                tool: Some(pose_doc(&r.tool)),
            })
            .collect(),
        targets: cell
            .targets
            .iter()
            .map(|t| TargetDoc {
                id: t.id.clone(),
                xyz: xyz_mm(t.pose.translation),
                wpr: memo.wpr_deg(&t.pose.rotation),
                process_time: t.process_time,
                robots: t.robots.clone(),
                spin_step: t.spin_step.map(deg_from_rad),
            })
            .collect(),
        obstacles: cell
            .obstacles
            .iter()
            .map(|o| {
                let mut d = ObstacleDoc { name: o.name.clone(), box_shape: None, cylinder: None, mesh: None, pose: None, scale: None };
                match &o.shape {
                    ObstacleShape::Box { pose, size } => {
                        d.box_shape = Some(BoxDoc { center: xyz_mm(pose.translation), size: xyz_mm(*size), wpr: wpr_opt(&pose.rotation) });
                    }
                    ObstacleShape::Cylinder { pose, radius, length } => {
                        d.cylinder = Some(CylinderDoc { center: xyz_mm(pose.translation), radius: mm_from_m(*radius), length: mm_from_m(*length), wpr: wpr_opt(&pose.rotation) });
                    }
                    ObstacleShape::Mesh { file, pose, unit, .. } => {
                        d.mesh = Some(rebase(file));
                        d.pose = Some(pose_doc(pose));
                        let scale = mm_from_m(*unit);
                        d.scale = (scale != 1.0).then_some(scale);
                    }
                }
                d
            })
            .collect(),
        settings: settings_doc(&cell.settings),
        meta: cell.meta.clone(),
    };
    pretty::to_string(&doc)
}

/// True when a model name is a robot file or URDF path rather than a built-in name
/// (the rule of [`robot::load_model`]).
fn names_a_file(name: &str) -> bool {
    !robot::catalog::names().iter().any(|b| b == name) && (name.ends_with(".json") || name.ends_with(".urdf") || name.contains('/'))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locations_get_their_labels() {
        let doc: CellDoc = serde_json::from_str(r#"{ "targets": [ { "id": "W1", "xyz": [0,0,0], "wpr": [0,0,0] } ] }"#).unwrap();
        assert_eq!(decorate("targets[0].xyz[1]", &doc), "targets[0] (id \"W1\").xyz[1]");
        assert_eq!(decorate("targets[5].xyz[1]", &doc), "targets[5].xyz[1]");
        assert_eq!(decorate("settings.alpha", &doc), "settings.alpha");
        assert!(overlaps("settings", "settings.alpha"));
        assert!(overlaps("a.b[1]", "a.b"));
        assert!(!overlaps("a.bc", "a.b"));
    }

    #[test]
    fn default_names() {
        assert_eq!(default_name(Path::new("/x/p4.cell.json")), "p4");
        assert_eq!(default_name(Path::new("q.json")), "q");
        assert_eq!(default_name(Path::new("r")), "r");
    }

    #[test]
    fn settings_default_when_absent() {
        let d: SettingsDoc = serde_json::from_str(r#"{ "alpha": 2 }"#).unwrap();
        assert_eq!((d.alpha, d.beta, d.safety_margin, d.seed, d.seconds, d.metric), (2.0, 1.0, 50.0, 1, 10.0, Metric::Trapezoid));
    }
}
