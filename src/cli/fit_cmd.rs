//! `takt fit-collision`: the conservative box fit of a URDF's collision meshes, written
//! as `fit.json` (each link's boxes as URDF origins and sizes, and what they cost in
//! volume). Loading a URDF fits it the same way on the fly; this command is for looking
//! at the fit and for committing it (the built-in models' URDFs list its boxes).

use super::{out, CliError};
use crate::robot::collision::{fit_links, LinkCollisionReport};
use crate::robot::convex_fit::FitOptions;
use crate::robot::spec::RobotSpec;
use crate::robot::{CollisionMeshes, Shape};
use serde_json::json;
use std::path::Path;

/// Options of the command.
pub struct FitArgs<'a> {
    /// A URDF or a robot file.
    pub robot: &'a Path,
    /// The output folder.
    pub out: &'a Path,
    /// The boxes of the whole robot.
    pub boxes: usize,
    /// Fit the visual meshes (the real shape) instead of the collision meshes.
    pub from_visual: bool,
    /// Links whose collision meshes are fitted together with the visual ones (parts the
    /// visual mesh lacks, e.g. a parallel linkage drawn elsewhere).
    pub add_collision: &'a [String],
    /// Print JSON instead of a table.
    pub json: bool,
}

/// Runs the command.
pub fn run(args: &FitArgs<'_>) -> Result<(), CliError> {
    if !(1..=56).contains(&args.boxes) {
        return Err(CliError::bad_input(format!("--boxes {} must be between 1 and 56 (8 per link at most)", args.boxes)));
    }
    let name = args.robot.to_string_lossy();
    let mut spec = if name.ends_with(".urdf") { RobotSpec::for_urdf(&name) } else { RobotSpec::load(args.robot)? };
    // Load the meshes as they are; the fit below is the one this command reports.
    spec.collision_meshes = Some(CollisionMeshes::Convex);
    let base = if name.ends_with(".urdf") { Path::new(".") } else { args.robot.parent().unwrap_or(Path::new(".")) };
    let mut model = spec.build(base)?;
    if args.from_visual {
        for link in &mut model.links {
            let keep = args.add_collision.contains(&link.name);
            let mut meshes: Vec<_> = link.visual.iter().filter(|g| matches!(g.shape, Shape::Mesh(_))).cloned().collect();
            if keep {
                meshes.extend(link.collision.iter().filter(|g| matches!(g.shape, Shape::Mesh(_))).cloned());
            }
            link.collision = meshes;
        }
    }
    if let Some(missing) = args.add_collision.iter().find(|n| !model.links.iter().any(|l| &l.name == *n)) {
        return Err(CliError::bad_input(format!("--add-collision: no chain link '{missing}' in {}", args.robot.display())));
    }
    let mut reports = fit_links(&mut model.links, &model.steps, &FitOptions::default(), args.boxes).map_err(|e| CliError::bad_input(format!("{}: {e}", args.robot.display())))?;
    for r in reports.iter_mut().filter(|r| args.add_collision.contains(&r.link)) {
        // Two overlapping meshes have no single enclosed volume to compare with.
        r.mesh_volume = None;
    }
    if reports.is_empty() {
        return Err(CliError::bad_input(format!("{}: no link has mesh collision geometry to fit", args.robot.display())));
    }
    let mut links = Vec::new();
    for link in &model.links {
        let Some(r) = reports.iter().find(|r| r.link == link.name) else { continue };
        let boxes: Vec<_> = link
            .collision
            .iter()
            .filter_map(|g| match &g.shape {
                Shape::Box { half_extents } => Some(json!({
                    "xyz": g.origin.translation.to_array(),
                    "rpy": crate::geom::wpr_from_rotation(&g.origin.rotation),
                    "size": (*half_extents * 2.0).to_array(),
                })),
                Shape::Cylinder { radius, length } => Some(json!({
                    "xyz": g.origin.translation.to_array(),
                    "rpy": crate::geom::wpr_from_rotation(&g.origin.rotation),
                    "cylinder": [radius, length],
                })),
                _ => None,
            })
            .collect();
        links.push(json!({ "link": link.name, "boxes": boxes, "report": r, "over_coverage": r.over_coverage() }));
    }
    let summary = json!({ "format": "takt-collision-fit/1", "robot": model.name, "source": Path::new(&spec.urdf).file_name().map(|n| n.to_string_lossy().into_owned()), "boxes": args.boxes, "fitted": if args.from_visual { "visual meshes" } else { "collision meshes" }, "collision_added": args.add_collision, "units": "metres, radians (URDF)", "links": links });
    let files = [crate::export::ProgramFile { file_name: "fit.json".into(), robot: model.name.clone(), text: serde_json::to_string_pretty(&summary).expect("plain JSON") + "\n" }];
    crate::export::files::write_files(args.out, &files).map_err(|e| CliError::failed(e.to_string()))?;
    if args.json {
        out(&summary.to_string());
    } else {
        print_table(&reports);
        out(&format!("wrote {}", args.out.join("fit.json").display()));
    }
    Ok(())
}

/// The per-link table: pieces, volumes, over-coverage.
pub fn print_table(reports: &[LinkCollisionReport]) {
    out(&format!("{:<12} {:>6} {:>10} {:>10} {:>10} {:>9} {:>9}", "link", "boxes", "mesh dm³", "hull dm³", "model dm³", "over", "outside"));
    let dm3 = |v: f64| format!("{:.2}", v * 1e3);
    for r in reports {
        let mesh = r.mesh_volume.map(dm3).unwrap_or_else(|| "open".into());
        let over = r.over_coverage().map(|o| format!("{:+.1} %", o * 100.0)).unwrap_or_else(|| "n/a".into());
        out(&format!("{:<12} {:>6} {:>10} {:>10} {:>10} {:>9} {:>7.2}mm", r.link, r.pieces, mesh, dm3(r.hull_volume), dm3(r.model_volume), over, r.worst_outside * 1e3));
    }
}
