//! `takt render CELL [--solution SOL] [--prm ROBOT] --out PNG [--size WxH] [--view V]`:
//! a headless snapshot with the app's renderer.
//!
//! Exit codes: 2 for bad input (size such as `0x0`, unknown view or robot, a solution of
//! another cell, unreadable files); 1 when no graphics adapter can be opened (the message
//! names the package that provides one) or the PNG cannot be written (no partial file).
//! `--json` prints `{"adapter", "backend", "samples", "size", "startup_s", "scene_s",
//! "first_frame_s", "frame_s", "encode_s"}` — the split the benchmark reports: adapter
//! and device start-up, scene building, the first frame (with shader compilation), a
//! second frame (steady state: draw, MSAA resolve and readback), PNG encoding.

use super::cell_cmd::cell_error;
use super::{out, CliError};
use crate::cell::Cell;
use crate::render::headless::{parse_size, save_png, Headless, RenderError};
use crate::render::{build_scene, OrbitCamera, RoadmapView, SceneInput, ViewPreset};
use crate::solution::Solution;
use std::path::Path;
use std::time::Instant;

/// What `takt render` was asked for.
pub struct RenderArgs<'a> {
    /// The cell file.
    pub cell: &'a Path,
    /// A solution file to draw.
    pub solution: Option<&'a Path>,
    /// A robot whose roadmap to draw.
    pub prm: Option<&'a str>,
    /// The PNG to write.
    pub out: &'a Path,
    /// `WxH`.
    pub size: &'a str,
    /// iso, top, front or side.
    pub view: &'a str,
    /// Print timings as JSON.
    pub json: bool,
    /// Draw the film frame at this cycle time (seconds) instead of the still.
    pub at: Option<f64>,
}

/// The solution at `path`, refused unless it belongs to `cell` (read from `cell_path`).
pub(super) fn load_solution_of(cell: &Cell, cell_path: &Path, path: &Path) -> Result<Solution, CliError> {
    let sol = Solution::load(path).map_err(|e| CliError::bad_input(e.to_string()))?;
    match sol.mismatch(cell) {
        Some(why) => Err(CliError::bad_input(format!("{}: does not belong to cell {}: {why}", path.display(), cell_path.display()))),
        None => Ok(sol),
    }
}

/// `--at T`: the frame `takt record` shows at cycle time `T` (same poses, tool paths so
/// far, welded targets and caption), with the film's renderer settings.
fn film_still(args: &RenderArgs<'_>, cell: &Cell, solution: &Solution, t: f64, size: [u32; 2]) -> Result<(), CliError> {
    use crate::record::{Film, FilmOptions, View};
    if !t.is_finite() || t < 0.0 {
        return Err(CliError::bad_input(format!("--at {t}: expected a time in seconds from 0")));
    }
    let view: View = args.view.parse().map_err(|e: String| CliError::bad_input(format!("--view: {e}")))?;
    let film = Film::new(cell, solution, FilmOptions { size, view, ..FilmOptions::default() }).map_err(|e| CliError::bad_input(format!("{}: {e}", args.cell.display())))?;
    if t > film.timeline().cycle {
        return Err(CliError::bad_input(format!("--at {t}: after the cycle's end ({:.3} s)", film.timeline().cycle)));
    }
    let mut gpu = Headless::with_samples(crate::record::FILM_SAMPLES).map_err(render_error)?;
    let img = film.frame_at(&mut gpu, t, &film.camera(0)).map_err(render_error)?;
    save_png(&img, args.out).map_err(render_error)?;
    eprintln!("{}: the cycle at {t:.3} s of {:.3} s, {}x{}", args.out.display(), film.timeline().cycle, size[0], size[1]);
    Ok(())
}

fn render_error(e: RenderError) -> CliError {
    CliError::failed(e.to_string())
}

/// Runs `takt render`.
pub fn render(args: &RenderArgs<'_>) -> Result<(), CliError> {
    let size = parse_size(args.size).map_err(|e| CliError::bad_input(format!("--size: {e}")))?;
    let view: ViewPreset = args.view.parse().map_err(|e: String| CliError::bad_input(format!("--view: {e}")))?;
    let mut inputs = vec![args.cell];
    inputs.extend(args.solution);
    crate::atomic::check_output(args.out, &inputs).map_err(|e| CliError::bad_input(format!("--out: {e}")))?;
    // Unreachable targets are drawn too (grey): a snapshot shows what is wrong.
    let cell = Cell::load(args.cell).map_err(cell_error)?;
    let solution = match args.solution {
        Some(p) => Some(load_solution_of(&cell, args.cell, p)?),
        None => None,
    };
    if let Some(t) = args.at {
        let Some(sol) = &solution else { return Err(CliError::bad_input("--at: needs --solution (the cycle to stop at a time of)")) };
        return film_still(args, &cell, sol, t, size);
    }
    let roadmap = match args.prm {
        Some(name) => Some(roadmap_view(&cell, name, solution.as_ref())?),
        None => None,
    };

    let t0 = Instant::now();
    let mut gpu = Headless::new().map_err(render_error)?;
    let startup = t0.elapsed().as_secs_f64();

    let t1 = Instant::now();
    let input = SceneInput { solution: solution.as_ref(), roadmap: roadmap.as_ref(), ..SceneInput::new(&cell) };
    let scene = build_scene(&input);
    let mut camera = OrbitCamera::default();
    camera.set_view(view);
    camera.fit_aspect(&scene.bounds(), size[0] as f32 / size[1] as f32);
    let scene_s = t1.elapsed().as_secs_f64();

    let t2 = Instant::now();
    let img = gpu.render(&scene, &camera, size).map_err(render_error)?;
    let first_frame_s = t2.elapsed().as_secs_f64();
    // The first frame includes the driver's shader compilation; with --json a second
    // one measures the steady frame time (what the app sees while it redraws).
    let frame_s = if args.json {
        let t = Instant::now();
        gpu.render(&scene, &camera, size).map_err(render_error)?;
        t.elapsed().as_secs_f64()
    } else {
        first_frame_s
    };
    let t3 = Instant::now();
    save_png(&img, args.out).map_err(render_error)?;
    let encode_s = t3.elapsed().as_secs_f64();
    if args.json {
        out(&serde_json::json!({
            "adapter": gpu.adapter.name,
            "backend": gpu.adapter.backend.to_string(),
            "samples": gpu.samples(),
            "size": size,
            "startup_s": startup,
            "scene_s": scene_s,
            "first_frame_s": first_frame_s,
            "frame_s": frame_s,
            "encode_s": encode_s,
        })
        .to_string());
    } else {
        eprintln!(
            "{}: {}x{} {} view ({} on {}, {}x MSAA; start-up {:.2} s, frame {:.3} s)",
            args.out.display(),
            size[0],
            size[1],
            view.name(),
            gpu.adapter.name,
            gpu.adapter.backend,
            gpu.samples(),
            startup,
            first_frame_s
        );
    }
    Ok(())
}

/// The roadmap of robot `name` (from the disk cache when a solve built it), with the
/// robot's planned path of `solution` highlighted.
fn roadmap_view(cell: &Cell, name: &str, solution: Option<&Solution>) -> Result<RoadmapView, CliError> {
    use crate::collide::World;
    use crate::solve::plan::{default_cache_dir, Roadmap, RoadmapParams};
    let robot = cell.robot_index(name).ok_or_else(|| {
        let known: Vec<&str> = cell.robots.iter().map(|r| r.name.as_str()).collect();
        CliError::bad_input(format!("--prm: unknown robot \"{name}\" (the cell's robots are {})", known.join(", ")))
    })?;
    let world = World::new(cell).map_err(|e| CliError::bad_input(format!("{}: {e}", cell.name)))?;
    let params = RoadmapParams { seed: cell.settings.seed, ..RoadmapParams::default() };
    let cache = default_cache_dir();
    let (map, _) = Roadmap::load_or_build(cell, &world, robot, &params, Some(&cache)).map_err(|e| CliError::failed(e.to_string()))?;
    let path: Option<Vec<_>> = solution.and_then(|s| s.robots.iter().find(|r| r.name == name)).map(|rp| rp.path.iter().map(|p| p.joints).collect());
    Ok(RoadmapView::from_roadmap(cell, &map, path.as_deref()))
}
