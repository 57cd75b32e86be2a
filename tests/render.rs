//! Renderer snapshots on the CPU (lavapipe): demo cell p1 with a committed solution from
//! two views, compared with committed reference PNGs under a per-pixel tolerance, plus
//! structural checks that do not depend on the references (size, robot colours where
//! the robots are, tour colour along the tool paths) and a check that the comparison
//! does catch a robot in another pose.
//!
//! Regenerate the references after an intended change of the drawing:
//! `TAKT_UPDATE_SNAPSHOTS=1 cargo test --test suite render::` (then look at them).
//! With `CI` set, a missing graphics adapter fails these tests instead of skipping them.

use glam::Vec2;
use std::path::{Path, PathBuf};
use takt::cell::Cell;
use takt::render::headless::Headless;
use takt::render::palette::{robot_color, robot_color_srgb8, srgb_to_linear};
use takt::render::{build_scene, OrbitCamera, SceneInput, ViewPreset};
use takt::solution::Solution;

const CELL: &str = "assets/cells/p1.cell.json";
const SOLUTION: &str = "tests/fixtures/render/p1.solution.json";
const SIZE: [u32; 2] = [480, 270];

fn headless() -> Option<Headless> {
    opened(Headless::new())
}

/// A device that renders without MSAA, as films do.
fn headless_one_sample() -> Option<Headless> {
    opened(Headless::with_samples(1))
}

fn opened(device: Result<Headless, takt::render::headless::RenderError>) -> Option<Headless> {
    match device {
        Ok(h) => Some(h),
        Err(e) if std::env::var_os("CI").is_some() => panic!("CI needs a graphics adapter for the snapshot tests: {e}"),
        Err(e) => {
            eprintln!("skipping: {e}");
            None
        }
    }
}

fn load() -> (Cell, Solution) {
    let cell = Cell::load(CELL).expect("demo cell");
    let sol = Solution::load(Path::new(SOLUTION)).expect("fixture solution");
    assert!(sol.mismatch(&cell).is_none(), "the fixture belongs to the demo cell");
    (cell, sol)
}

fn camera(view: ViewPreset, input: &SceneInput<'_>) -> (takt::render::Scene, OrbitCamera) {
    let scene = build_scene(input);
    let mut cam = OrbitCamera::default();
    cam.set_view(view);
    cam.fit_aspect(&scene.bounds(), SIZE[0] as f32 / SIZE[1] as f32);
    (scene, cam)
}

/// Share of pixels whose largest channel difference exceeds `tol`.
fn differing_share(a: &image::RgbaImage, b: &image::RgbaImage, tol: u8) -> f64 {
    assert_eq!(a.dimensions(), b.dimensions());
    let bad = a.pixels().zip(b.pixels()).filter(|(p, q)| (0..3).any(|c| p[c].abs_diff(q[c]) > tol)).count();
    bad as f64 / (a.width() * a.height()) as f64
}

/// Per-pixel tolerance (sRGB levels) and the share of pixels allowed beyond it: lavapipe
/// versions differ in rasterisation and MSAA resolve at edges, not in whole regions.
const TOLERANCE: u8 = 40;
const MAX_SHARE: f64 = 0.01;

fn reference(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots").join(format!("{name}.png"))
}

fn compare_with_reference(img: &image::RgbaImage, name: &str) {
    let path = reference(name);
    if std::env::var_os("TAKT_UPDATE_SNAPSHOTS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        img.save(&path).unwrap();
        return;
    }
    let want = image::open(&path).unwrap_or_else(|e| panic!("{}: {e} (TAKT_UPDATE_SNAPSHOTS=1 writes it)", path.display())).to_rgba8();
    let share = differing_share(img, &want, TOLERANCE);
    if share > MAX_SHARE {
        let got = std::env::temp_dir().join(format!("takt-{name}-actual.png"));
        img.save(&got).ok();
        panic!("{name}: {:.2} % of pixels differ from {} (actual image: {})", share * 100.0, path.display(), got.display());
    }
}

/// Is the sRGB pixel `p` a lit shade of the linear colour `c` (same hue, any brightness)?
fn is_shade_of(p: &image::Rgba<u8>, c: [f32; 3]) -> bool {
    let lin = [p[0], p[1], p[2]].map(srgb_to_linear);
    let n = |v: [f32; 3]| {
        let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        if l < 1e-3 {
            [0.0; 3]
        } else {
            v.map(|x| x / l)
        }
    };
    let (a, b) = (n(lin), n(c));
    let cos = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    cos > 0.995 && lin.iter().cloned().fold(0.0, f32::max) > 0.02
}

#[test]
fn snapshots_match_the_references() {
    let Some(mut gpu) = headless() else { return };
    let (cell, sol) = load();
    let input = SceneInput { solution: Some(&sol), ..SceneInput::new(&cell) };
    for view in [ViewPreset::Iso, ViewPreset::Top] {
        let (scene, cam) = camera(view, &input);
        let img = gpu.render(&scene, &cam, SIZE).unwrap();
        assert_eq!(img.dimensions(), (SIZE[0], SIZE[1]));
        compare_with_reference(&img, &format!("render_p1_{}", view.name()));
    }
}

/// wgpu's GL backend (Mesa llvmpipe through EGL here) renders the same snapshot: a
/// machine with GL but no Vulkan driver must work too. Skips only where no GL adapter
/// exists; under CI that fails.
#[test]
fn the_gl_backend_renders_the_same_snapshot() {
    let mut gpu = match Headless::with_backends(wgpu::Backends::GL) {
        Ok(h) => h,
        Err(e) if std::env::var_os("CI").is_some() => panic!("CI must render on GL too (Mesa's libegl1 / libgl1-mesa-dri): {e}"),
        Err(e) => {
            eprintln!("skipping: no GL adapter: {e}");
            return;
        }
    };
    assert_eq!(gpu.adapter.backend, wgpu::Backend::Gl);
    let (cell, sol) = load();
    let input = SceneInput { solution: Some(&sol), ..SceneInput::new(&cell) };
    let (scene, cam) = camera(ViewPreset::Iso, &input);
    let img = gpu.render(&scene, &cam, SIZE).unwrap();
    let want = image::open(reference("render_p1_iso")).unwrap().to_rgba8();
    let share = differing_share(&img, &want, TOLERANCE);
    assert!(share <= MAX_SHARE, "GL: {:.2} % of pixels differ from the Vulkan reference", share * 100.0);
}

#[test]
fn a_robot_in_another_pose_fails_the_comparison() {
    let Some(mut gpu) = headless() else { return };
    let (cell, sol) = load();
    let mut poses: Vec<_> = cell.robots.iter().map(|r| r.home).collect();
    poses[0][0] += 40f64.to_radians();
    poses[0][1] += 25f64.to_radians();
    let input = SceneInput { solution: Some(&sol), poses: Some(&poses), ..SceneInput::new(&cell) };
    let (scene, cam) = camera(ViewPreset::Iso, &input);
    let moved = gpu.render(&scene, &cam, SIZE).unwrap();
    let path = reference("render_p1_iso");
    if std::env::var_os("TAKT_UPDATE_SNAPSHOTS").is_some() {
        return;
    }
    let want = image::open(&path).unwrap().to_rgba8();
    assert!(differing_share(&moved, &want, TOLERANCE) > MAX_SHARE, "a moved robot must not pass the snapshot comparison");

    // And a missing tour does not either.
    let input = SceneInput { solution: Some(&sol), layers: takt::render::Layers { tours: false, ..Default::default() }, ..SceneInput::new(&cell) };
    let (scene, cam) = camera(ViewPreset::Iso, &input);
    let no_tours = gpu.render(&scene, &cam, SIZE).unwrap();
    assert!(differing_share(&no_tours, &want, 8) > 0.0005, "a missing tour must change the image");
}

/// Bodies said to touch another robot are drawn in the contact colour, on that robot
/// only, the gun included; none without contacts.
#[test]
fn touching_bodies_are_drawn_in_the_contact_colour() {
    let (cell, _) = load();
    let red = |scene: &takt::render::Scene| scene.solid.iter().filter(|(_, m)| m.color[..3] == takt::render::palette::CONTACT).count();
    assert_eq!(red(&build_scene(&SceneInput::new(&cell))), 0);
    let link = cell.robots[1].model.links[3].name.clone();
    let mut contacts = vec![Vec::new(); cell.robots.len()];
    contacts[1] = vec![link.clone()];
    let one = red(&build_scene(&SceneInput { contacts: Some(&contacts), ..SceneInput::new(&cell) }));
    let l = &cell.robots[1].model.links[3];
    let pieces = if l.visual.is_empty() { l.collision.len() } else { l.visual.len() };
    assert_eq!(one, pieces, "every piece of {link} of R2, nothing else");
    contacts[1].push(takt::collide::TOOL_BODY.into());
    assert_eq!(red(&build_scene(&SceneInput { contacts: Some(&contacts), ..SceneInput::new(&cell) })), pieces + 1, "and the gun");
}

#[test]
fn robots_and_tours_show_in_their_colours() {
    let Some(mut gpu) = headless() else { return };
    let (cell, sol) = load();
    let size = [960u32, 540];
    let input = SceneInput { solution: Some(&sol), ..SceneInput::new(&cell) };
    let scene = build_scene(&input);
    let mut cam = OrbitCamera::default();
    cam.set_view(ViewPreset::Iso);
    cam.fit_aspect(&scene.bounds(), size[0] as f32 / size[1] as f32);
    let img = gpu.render(&scene, &cam, size).unwrap();
    assert_eq!(img.dimensions(), (size[0], size[1]));
    let px = Vec2::new(size[0] as f32, size[1] as f32);
    for (i, robot) in cell.robots.iter().enumerate() {
        // Robot body: pixels of the robot's hue near where its links project.
        let frames = robot.model.link_frames(&robot.home);
        let mut hits = 0;
        for f in &frames[1..] {
            let w = robot.base.mul(f).translation.as_vec3();
            let Some(c) = cam.project(w, px) else { continue };
            for dy in -12i32..=12 {
                for dx in -12i32..=12 {
                    let (x, y) = (c.x as i32 + dx, c.y as i32 + dy);
                    if x >= 0 && y >= 0 && (x as u32) < size[0] && (y as u32) < size[1] && is_shade_of(img.get_pixel(x as u32, y as u32), robot_color(i)) {
                        hits += 1;
                    }
                }
            }
        }
        assert!(hits > 50, "robot {} ({}): only {hits} pixels of its colour near its links", robot.name, i);

        // Tour: the unlit tour colour along the robot's tool path, between its points
        // (the points themselves carry markers; some stretches pass behind obstacles).
        let rp = sol.robots.iter().find(|r| r.name == robot.name).unwrap();
        let want = robot_color_srgb8(i);
        let mut seen = 0;
        let mut tried = 0;
        for w in rp.path.windows(2) {
            for s in [0.3, 0.5, 0.7] {
                let q: [f64; 6] = std::array::from_fn(|j| w[0].joints[j] + s * (w[1].joints[j] - w[0].joints[j]));
                let tcp = robot.base.mul(&robot.model.fk_tcp(&q, &robot.tool)).translation.as_vec3();
                let Some(c) = cam.project(tcp, px) else { continue };
                tried += 1;
                let near = (-2i32..=2).any(|dy| {
                    (-2i32..=2).any(|dx| {
                        let (x, y) = (c.x as i32 + dx, c.y as i32 + dy);
                        x >= 0 && y >= 0 && (x as u32) < size[0] && (y as u32) < size[1] && {
                            let q = img.get_pixel(x as u32, y as u32);
                            (0..3).all(|k| q[k].abs_diff(want[k]) < 30)
                        }
                    })
                });
                seen += near as usize;
            }
        }
        assert!(tried > 0 && seen * 3 >= tried, "robot {}: tour colour at {seen} of {tried} path points", robot.name);
    }
}

#[test]
fn unchanged_scenes_upload_nothing() {
    let Some(gpu) = headless() else { return };
    let (cell, sol) = load();
    let input = SceneInput { solution: Some(&sol), ..SceneInput::new(&cell) };
    let (scene, cam) = camera(ViewPreset::Iso, &input);
    let mut r = takt::render::Renderer::new(&gpu.device, takt::render::gpu::COLOR_FORMAT, 1);
    r.prepare(&gpu.device, &gpu.queue, &scene, &cam, SIZE);
    let first = r.uploads();
    let again = build_scene(&input);
    r.prepare(&gpu.device, &gpu.queue, &again, &cam, SIZE);
    assert_eq!(r.uploads(), first, "the same content again must not be uploaded");
    let mut poses: Vec<_> = cell.robots.iter().map(|r| r.home).collect();
    poses[0][0] += 0.3;
    let moved = build_scene(&SceneInput { poses: Some(&poses), ..input });
    r.prepare(&gpu.device, &gpu.queue, &moved, &cam, SIZE);
    assert_eq!(r.uploads(), first + 1, "a moved robot re-uploads the solid layer only");
}

/// A device error outside an error scope (here a buffer usage wgpu refuses) comes back
/// from the next render as an error naming the adapter, where wgpu's default handler
/// would panic; the render after it works again.
#[test]
fn a_device_error_is_reported_by_the_next_render_not_a_panic() {
    let Some(mut gpu) = headless() else { return };
    let (cell, sol) = load();
    let input = SceneInput { solution: Some(&sol), ..SceneInput::new(&cell) };
    let (scene, cam) = camera(ViewPreset::Iso, &input);
    // MAP_READ may be combined with COPY_DST only.
    let _bad =
        gpu.device.create_buffer(&wgpu::BufferDescriptor { label: Some("invalid on purpose"), size: 4, usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::VERTEX, mapped_at_creation: false });
    let err = gpu.render(&scene, &cam, SIZE).expect_err("the device error is reported");
    assert!(err.to_string().contains("failed while rendering"), "{err}");
    assert!(gpu.render(&scene, &cam, SIZE).is_ok(), "the error is reported once");
}

/// Frames submitted ahead ([`Headless::submit`], two in flight) come back in order as
/// the same images as one-at-a-time renders; a frame overtaken by two later submissions
/// is an error from `finish`, not a wrong image.
#[test]
fn frames_submitted_ahead_read_back_as_rendered_and_an_overtaken_one_is_refused() {
    let Some(mut gpu) = headless_one_sample() else { return };
    let (cell, sol) = load();
    let mut poses: Vec<_> = cell.robots.iter().map(|r| r.home).collect();
    let input = SceneInput { solution: Some(&sol), ..SceneInput::new(&cell) };
    let (still, cam) = camera(ViewPreset::Iso, &input);
    poses[0][0] += 0.5;
    let moved = build_scene(&SceneInput { poses: Some(&poses), ..input });
    let (want_still, want_moved) = (gpu.render(&still, &cam, SIZE).unwrap(), gpu.render(&moved, &cam, SIZE).unwrap());
    assert!(differing_share(&want_still, &want_moved, 8) > 0.001, "the two scenes differ");
    let a = gpu.submit(&still, &cam, SIZE).unwrap();
    let b = gpu.submit(&moved, &cam, SIZE).unwrap();
    let got_a = gpu.finish(a, Vec::new()).unwrap();
    let got_b = gpu.finish(b, got_a.clone().into_raw()).unwrap();
    assert_eq!(got_a, want_still);
    assert_eq!(got_b, want_moved);
    // A third submission reuses the first frame's slot.
    let a = gpu.submit(&still, &cam, SIZE).unwrap();
    let b = gpu.submit(&moved, &cam, SIZE).unwrap();
    let c = gpu.submit(&still, &cam, SIZE).unwrap();
    assert!(gpu.finish(a, Vec::new()).is_err(), "overtaken");
    assert_eq!(gpu.finish(b, Vec::new()).unwrap(), want_moved);
    assert_eq!(gpu.finish(c, Vec::new()).unwrap(), want_still);
}

/// Frames drawn over a backdrop of the floor (rendered once, colour and depth copied in)
/// are the frames drawn with the floor in them: the floor hides what is below it and
/// shows around what stands on it. Another camera does not use the backdrop.
#[test]
fn a_floor_backdrop_gives_the_same_frame_as_drawing_the_floor() {
    let Some(mut gpu) = headless_one_sample() else { return };
    let (cell, sol) = load();
    let whole = SceneInput { solution: Some(&sol), ..SceneInput::new(&cell) };
    let (_, cam) = camera(ViewPreset::Iso, &whole);
    let bounds = build_scene(&whole).bounds();
    let mut with_floor = build_scene(&SceneInput { layers: takt::render::Layers { grid: false, ..Default::default() }, ..whole });
    let without_floor = with_floor.clone();
    takt::render::add_floor(&mut with_floor, bounds);
    let want = gpu.render(&with_floor, &cam, SIZE).unwrap();
    let used = gpu.set_backdrop(&takt::render::floor_scene(bounds), &cam, SIZE).unwrap();
    assert_eq!(used, gpu.adapter.backend != wgpu::Backend::Gl);
    if !used {
        return;
    }
    assert!(gpu.has_backdrop(&cam, SIZE));
    let got = gpu.render(&without_floor, &cam, SIZE).unwrap();
    // Only the order of the grid lines and the tours differs (blended edges).
    assert!(differing_share(&got, &want, 24) < 0.002, "{:.3} % differ", 100.0 * differing_share(&got, &want, 24));
    let turned = OrbitCamera { yaw: cam.yaw + 0.3, ..cam };
    let bare = gpu.render(&without_floor, &turned, SIZE).unwrap();
    gpu.clear_backdrop();
    assert!(!gpu.has_backdrop(&cam, SIZE));
    assert_eq!(bare, gpu.render(&without_floor, &turned, SIZE).unwrap(), "another camera starts from a cleared target");
    // Without the backdrop the floor is missing from a frame that leaves it out.
    let floorless = gpu.render(&without_floor, &cam, SIZE).unwrap();
    assert!(differing_share(&floorless, &want, 2) > 0.1, "{:.3} % differ", 100.0 * differing_share(&floorless, &want, 2));
}
