//! The desktop app driven through egui_kittest, headless, with the real wgpu renderer
//! (lavapipe on a machine without a GPU): open the default cell, edit through the UI,
//! run the optimiser on a small cell, see the results and plots, undo, stale marker,
//! bad files, unsaved changes, and a snapshot of the whole window.
//!
//! Without a graphics adapter the tests that need one skip, except in CI (`CI` set),
//! where a missing adapter fails them.

use egui::accesskit::Role;
use egui_kittest::kittest::Queryable;
use egui_kittest::{Harness, SnapshotOptions};
use std::time::{Duration, Instant};
use takt::app::file_dialog::Recent;
use takt::app::{initial_document, AppOptions, Command, Document, TaktApp};

/// A wgpu render state for the harness and the app's 3D view, or `None` (skip) when
/// there is no adapter outside CI.
fn render_state() -> Option<egui_wgpu::RenderState> {
    let made = std::panic::catch_unwind(|| egui_kittest::wgpu::create_render_state(egui_kittest::wgpu::default_wgpu_setup(), egui_wgpu::RendererOptions::PREDICTABLE));
    match made {
        Ok(rs) => Some(rs),
        Err(_) if std::env::var_os("CI").is_some() => panic!("no wgpu adapter: install mesa-vulkan-drivers (lavapipe) to run the app tests"),
        Err(_) => {
            eprintln!("skipping: no wgpu adapter (install mesa-vulkan-drivers)");
            None
        }
    }
}

fn options() -> AppOptions {
    AppOptions { recent: Some(Recent::in_memory()), painted_background: true, ..AppOptions::default() }
}

/// The app on `doc` in a harness of `size`, with the GPU renderer.
fn harness(doc: Document, size: [f32; 2]) -> Option<Harness<'static, TaktApp>> {
    harness_with(doc, size, options())
}

/// [`harness`] with other app options.
fn harness_with(doc: Document, size: [f32; 2], opts: AppOptions) -> Option<Harness<'static, TaktApp>> {
    let rs = render_state()?;
    let app = TaktApp::new(Some(&rs), doc, opts);
    let h = Harness::builder()
        .with_size(egui::vec2(size[0], size[1]))
        .with_pixels_per_point(1.0)
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(rs))
        .build_ui_state(|ui, app: &mut TaktApp| app.frame(ui), app);
    Some(h)
}

fn demo(name: &str) -> Document {
    Document::new(takt::cell::demo::load(name).unwrap(), None)
}

/// Steps the harness until `done` holds (the worker runs on its own thread).
fn step_until(h: &mut Harness<'_, TaktApp>, limit: Duration, done: impl Fn(&TaktApp) -> bool) {
    let start = Instant::now();
    while !done(h.state()) {
        assert!(start.elapsed() < limit, "timed out after {limit:?}");
        h.step();
        std::thread::sleep(Duration::from_millis(20));
    }
    h.run_steps(3);
}

/// Replaces the text of the numeric field labelled `label` and commits it with Enter.
fn type_into(h: &mut Harness<'_, TaktApp>, label: &str, text: &str) {
    h.get_by_role_and_label(Role::TextInput, label).click();
    h.run_steps(2);
    // The field selects its text on focus: typing replaces it.
    h.get_by_role_and_label(Role::TextInput, label).type_text(text);
    h.run_steps(1);
    h.key_press(egui::Key::Enter);
    h.run_steps(2);
}

/// In the open file dialog: replaces the text of the field labelled `field` (`File:`
/// or `Folder:`) with `path`, then presses `button`.
fn choose_in_dialog(h: &mut Harness<'_, TaktApp>, field: &str, path: &std::path::Path, button: &str) {
    h.get_by_role_and_label(Role::TextInput, field).click();
    h.run_steps(1);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.run_steps(1);
    h.get_by_role_and_label(Role::TextInput, field).type_text(path.to_str().unwrap());
    h.run_steps(1);
    h.get_by_label(button).click();
    h.run();
}

#[test]
fn the_default_cell_is_the_six_robot_demo() {
    let doc = initial_document(None).unwrap();
    assert_eq!(doc.cell().robots.len(), 6);
    assert_eq!(doc.cell().targets.len(), 50);
    let Some(mut h) = harness(doc, [1400.0, 860.0]) else { return };
    h.run_steps(3);
    // The targets table lists them; the status bar says the cell is valid.
    assert!(h.query_by_label_contains("50 targets").is_some());
    assert!(h.query_by_label_contains("valid").is_some());
    assert!(!h.state().document().is_dirty());
}

#[test]
fn run_on_a_small_cell_shows_the_table_the_plot_then_stale_and_undo() {
    let Some(mut h) = harness(initial_document(None).unwrap(), [1400.0, 900.0]) else { return };
    h.run_steps(2);
    // Open the small demo through the menu: File → Open demo → p1.
    h.get_by_label("File").click();
    h.run_steps(2);
    h.get_by_label("Open demo").hover();
    h.run_steps(2);
    h.get_by_label("p1").click();
    h.run_steps(3);
    assert_eq!(h.state().document().cell().targets.len(), 10);

    // Settings: the MM preset changes α and β, a 1 s time limit, steps 1–2 only.
    h.get_by_label("Settings").click();
    h.run_steps(2);
    h.get_by_label("MM").click();
    h.run_steps(2);
    let s = h.state().document().cell().settings;
    assert_eq!((s.alpha, s.beta), (1.0, 10.0));
    type_into(&mut h, "α", "2");
    assert_eq!(h.state().document().cell().settings.alpha, 2.0, "α typed into its field");
    type_into(&mut h, "time limit", "1");
    assert_eq!(h.state().document().cell().settings.seconds, 1.0);
    h.get_by_label("Plan collision-free paths (step 3: PRM, via points)").click();
    h.run_steps(2);
    assert!(!h.state_mut().ui_state_mut().plan_paths);
    assert!(h.state().document().is_dirty());
    assert!(h.state().title().starts_with('●'), "unsaved marker in the title: {}", h.state().title());

    // Run and wait for the worker.
    h.get_by_label("▶ Run").click();
    h.run_steps(1);
    assert!(h.state().is_solving());
    step_until(&mut h, Duration::from_secs(120), |a| !a.is_solving());
    assert!(h.state().error().is_none(), "{:?}", h.state().error());
    let sol = h.state().solution().expect("a solution").clone();
    assert_eq!(sol.alpha, 2.0);
    assert_eq!(sol.robots.iter().map(|r| r.targets.len()).sum::<usize>(), 10);

    // The per-robot table, the slowest robot starred.
    assert!(h.query_by_label("busy s").is_some());
    for r in &sol.robots {
        assert!(h.query_by_label(&r.name).is_some() || h.query_by_label(&format!("{} ★", r.name)).is_some(), "row of {}", r.name);
    }
    assert_eq!(h.query_all_by_label_contains("★").count(), 1);
    // A non-empty convergence plot.
    assert!(!h.state().samples().is_empty());
    h.get_by_label("Convergence").click();
    h.run_steps(2);
    assert!(h.query_by_label_contains("best objective").is_some());
    assert!(!h.state().is_stale());
    assert!(h.query_by_label_contains("STALE").is_none());

    // An edit makes the result stale, visibly.
    h.get_by_label("EQ 1:1").click();
    h.run_steps(2);
    assert!(h.state().is_stale());
    assert!(h.query_by_label_contains("STALE").is_some());

    // Undo (Ctrl+Z) brings the weights back and the result is current again.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(h.state().document().cell().settings.alpha, 2.0);
    assert!(!h.state().is_stale());
    assert!(h.query_by_label_contains("STALE").is_none());
    // Redo (Ctrl+Shift+Z) makes it stale again.
    h.key_press_modifiers(egui::Modifiers::COMMAND | egui::Modifiers::SHIFT, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(h.state().document().cell().settings.alpha, 1.0);
    assert!(h.state().is_stale());
}

#[test]
fn numeric_fields_reject_nan_and_out_of_range_values() {
    let Some(mut h) = harness(demo("p1"), [1400.0, 860.0]) else { return };
    h.get_by_label("Settings").click();
    h.run_steps(2);
    let before = h.state().document().cell().settings;
    type_into(&mut h, "time limit", "NaN");
    type_into(&mut h, "α", "-1");
    type_into(&mut h, "β", "1e999");
    assert_eq!(h.state().document().cell().settings, before);
    assert!(!h.state().document().is_dirty());
    assert!(h.state().document().undo_label().is_none());
}

#[test]
fn a_malformed_file_is_reported_with_its_line_and_the_cell_kept() {
    let Some(mut h) = harness(demo("p1"), [1400.0, 860.0]) else { return };
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("broken.cell.json");
    std::fs::write(&bad, "{\n  \"format\": \"takt-cell/1\",\n  \"robots\": [\n    { \"name\": \"R1\", \"model\": 7 }\n  ]\n}\n").unwrap();
    h.state_mut().command(Command::OpenPath(bad.clone()));
    h.run_steps(3);
    let (title, lines) = h.state().error().expect("an error dialog");
    assert!(title.contains("broken.cell.json"), "{title}");
    let text = lines.join("\n");
    assert!(text.contains("line 4"), "{text}");
    assert!(text.contains("robots[0]"), "{text}");
    assert!(h.query_by_label_contains("line 4").is_some(), "shown in the dialog");
    assert_eq!(h.state().document().cell().targets.len(), 10, "the open cell is kept");
    h.get_by_label("OK").click();
    h.run_steps(2);
    assert!(h.state().error().is_none());
}

#[test]
fn closing_with_unsaved_changes_asks_first() {
    let Some(mut h) = harness(demo("p1"), [1400.0, 860.0]) else { return };
    h.get_by_label("Settings").click();
    h.run_steps(2);
    h.get_by_label("MS").click();
    h.run_steps(2);
    assert!(h.state().document().is_dirty());
    h.state_mut().command(Command::Quit);
    h.run();
    assert!(h.query_by_label("Unsaved changes").is_some());
    h.get_by_label("Cancel").click();
    h.run_steps(2);
    assert!(h.query_by_label("Unsaved changes").is_none());
    assert!(h.state().document().is_dirty());
}

#[test]
fn save_as_through_the_dialog_writes_the_cell_and_keeps_a_backup() {
    let Some(mut h) = harness(demo("p1"), [1400.0, 860.0]) else { return };
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("station.cell.json");
    std::fs::write(&path, "old").unwrap();
    h.get_by_label("Settings").click();
    h.run_steps(2);
    h.get_by_label("MM").click();
    h.run_steps(1);
    h.state_mut().command(Command::SaveAs);
    h.run();
    choose_in_dialog(&mut h, "File:", &path, "Save");
    // The file exists: confirm the replacement.
    h.get_by_label("Replace").click();
    h.run_steps(3);
    assert!(!h.state().document().is_dirty(), "{:?}", h.state().error());
    assert!(!h.state().title().starts_with('●'));
    let back = takt::cell::Cell::load(&path).unwrap();
    assert_eq!(back.settings.beta, 10.0);
    assert_eq!(std::fs::read_to_string(dir.path().join("station.cell.json.bak")).unwrap(), "old");
}

#[test]
fn targets_can_be_added_duplicated_and_deleted() {
    let Some(mut h) = harness(demo("p1"), [1400.0, 860.0]) else { return };
    h.run_steps(2);
    h.get_by_label("➕ Add").click();
    h.run_steps(2);
    assert_eq!(h.state().document().cell().targets.len(), 11);
    h.get_by_label("📋 Duplicate").click();
    h.run_steps(2);
    assert_eq!(h.state().document().cell().targets.len(), 12);
    h.get_by_label("🗑 Delete").click();
    h.run_steps(2);
    assert_eq!(h.state().document().cell().targets.len(), 11);
    for _ in 0..3 {
        h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
        h.run_steps(1);
    }
    assert_eq!(h.state().document().cell().targets.len(), 10);
    assert!(!h.state().document().is_dirty());
}

/// Steps until the 3D view has been drawn at full quality.
fn settle(h: &mut Harness<'_, TaktApp>) {
    for _ in 0..120 {
        if h.state().view_settled() {
            break;
        }
        h.step();
    }
    assert!(h.state().view_settled(), "the view never settled");
    h.run_steps(1);
}

#[test]
fn the_lean_painter_draws_what_eguis_painter_draws() {
    let Some(mut lean) = harness(demo("p1"), [1100.0, 720.0]) else { return };
    let Some(mut plain) = harness_with(demo("p1"), [1100.0, 720.0], AppOptions { egui_painter: true, ..options() }) else { return };
    for h in [&mut lean, &mut plain] {
        h.run_steps(3);
        settle(h);
    }
    assert_eq!(plain.state().lean_painted_frames(), 0);
    if !lean.state().cpu_renderer() {
        assert_eq!(lean.state().lean_painted_frames(), 0, "the lean painter is for CPU renderers only");
        return;
    }
    assert!(lean.state().lean_painted_frames() >= 3, "the lean painter did not take over");
    let (a, b) = (lean.render().unwrap(), plain.render().unwrap());
    assert_eq!(a.dimensions(), b.dimensions());
    let differ = a.pixels().zip(b.pixels()).filter(|(p, q)| p.0.iter().zip(q.0.iter()).any(|(x, y)| x.abs_diff(*y) > 24)).count();
    let share = differ as f64 / (a.width() * a.height()) as f64;
    // Only glyph edges may differ (hardware against egui's software bilinear filter).
    assert!(share < 0.003, "{differ} pixels ({:.2} %) differ between the painters", share * 100.0);
    // Both show the window: the 3D view (light floor) and the panels (dark).
    let light = a.pixels().filter(|p| p.0[0] > 180 && p.0[1] > 180).count();
    assert!(light > 20_000, "the 3D view is missing from the lean-painted window ({light} light pixels)");
}

#[test]
fn the_window_matches_its_snapshot() {
    let Some(mut h) = harness(demo("p1"), [1400.0, 860.0]) else { return };
    h.run_steps(3);
    // Select a target so its move handles show in the view.
    h.get_all_by_label("·").next().expect("a target row").click();
    h.run_steps(3);
    // The view draws drafts while it changes; the snapshot is of the settled view.
    settle(&mut h);
    h.snapshot_options("app_window_p1", &SnapshotOptions::new().threshold(1.0).max_failed_pixels(6000));
}

#[test]
fn a_full_run_with_paths_shows_the_roadmap_plays_back_and_exports() {
    let Some(mut h) = harness(demo("p1"), [1400.0, 900.0]) else { return };
    let cache = tempfile::tempdir().unwrap();
    h.state_mut().ui_state_mut().roadmap_cache = Some(cache.path().to_path_buf());
    h.state_mut().document_mut().edit("time limit", None, |c| c.settings.seconds = 2.0);
    h.run_steps(2);
    // Coordination off, through the Settings combo box.
    h.get_by_label("Settings").click();
    h.run_steps(2);
    h.get_by_label("coordination").click_accesskit();
    h.run_steps(2);
    h.get_by_label("off").click_accesskit();
    h.run_steps(2);
    assert_eq!(h.state_mut().ui_state_mut().coordination, takt::solve::coord::Coordination::Off);
    h.get_by_label("▶ Run").click();
    h.run_steps(1);
    step_until(&mut h, Duration::from_secs(180), |a| !a.is_solving());
    assert!(h.state().error().is_none(), "{:?}", h.state().error());
    let sol = h.state().solution().expect("a solution").clone();
    assert!(sol.interlocks.is_empty() && sol.robots.iter().flat_map(|r| &r.path).all(|p| p.acquire.is_empty() && p.wait == 0.0), "off: no zones, no waits");
    // Every segment is clear of the obstacles; a robot may still reach into a neighbour
    // standing at home where planning could not avoid it, which no interlock zone can
    // resolve (then the solution says so and is not collision-free).
    assert!(sol.collision_free || sol.solver.planned_segments.is_some(), "every segment checked");
    assert!(h.query_all_by_label_contains("collision-free").next().is_some());

    // The roadmap of R1 in joints 2 and 3 (the paper's Fig. 9), and in the 3D view.
    h.get_by_label("Roadmap").click();
    h.run_steps(2);
    assert!(h.query_by_label_contains("R1:").is_some_and(|n| format!("{n:?}").contains("nodes")));
    let before = h.state_mut().ui_state_mut().layers.roadmap;
    // Through accesskit: the warnings of a run may push panels over the checkbox.
    h.get_by_label("show in 3D view").click_accesskit();
    h.run_steps(2);
    assert_ne!(h.state_mut().ui_state_mut().layers.roadmap, before, "the checkbox toggles the roadmap layer");

    // Playback: the clock runs.
    h.get_by_label("▶ Play").click();
    h.run_steps(4);
    assert!(h.query_by_label("⏸ Pause").is_some());
    h.get_by_label("⏸ Pause").click();
    h.run_steps(2);
    assert!(h.query_by_label_contains("0.000 /").is_none(), "time moved on");

    // Export CSV programs through the folder dialog.
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("programs");
    h.get_by_label("📤 Export programs").click();
    h.run_steps(2);
    h.get_by_label("CSV (every path point)").click();
    h.run();
    choose_in_dialog(&mut h, "Folder:", &dir, "Export here");
    assert!(h.query_by_label_contains("exported").is_some());
    let files: Vec<String> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    // One program per robot, and the zones for the cell controller when there are any.
    let programs = files.iter().filter(|f| *f != "interlocks.csv").count();
    assert_eq!(programs, 3, "one program per robot: {files:?}");
    assert_eq!(files.iter().any(|f| f == "interlocks.csv"), !sol.interlocks.is_empty(), "{files:?}");

    // Presentation mode: F11 hides the panels and shows the film's caption; Esc returns.
    h.key_press(egui::Key::F11);
    h.run_steps(3);
    assert!(h.state().is_presenting());
    assert!(h.query_by_label("📤 Export programs").is_none(), "panels hidden");
    assert!(h.query_by_label_contains("R1 ").is_some() && h.query_by_label_contains("t = ").is_some(), "caption with the robots' states and the clock");
    h.key_press(egui::Key::Escape);
    h.run_steps(2);
    assert!(!h.state().is_presenting());
    assert!(h.query_by_label("📤 Export programs").is_some());

    // Export video: a GIF through the dialog, made in the background, that decodes.
    let gif = out.path().join("cycle.gif");
    h.get_by_label("🎬 Export video…").click();
    h.run();
    choose_in_dialog(&mut h, "File:", &gif, "Export");
    step_until(&mut h, Duration::from_secs(180), |a| !a.is_exporting_video());
    assert!(h.query_all_by_label_contains("exported the video").next().is_some(), "{:?}", h.state().error());
    let frames = gif::DecodeOptions::new().read_info(std::fs::File::open(&gif).unwrap()).unwrap().into_iter().count();
    assert!(frames > 10, "{frames} frames");
}

#[test]
fn csv_targets_import_as_one_undoable_edit() {
    let Some(mut h) = harness(demo("p1"), [1400.0, 860.0]) else { return };
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("more.csv");
    std::fs::write(&csv, "id,x,y,z,w,p,r\nN1,-1295,-830,1300,0,-90,-90\nN2,1100,-830,1260,0,-90,-90\n").unwrap();
    h.state_mut().command(Command::ImportCsv);
    h.run();
    choose_in_dialog(&mut h, "File:", &csv, "Import");
    assert_eq!(h.state().document().cell().targets.len(), 12);
    assert!(h.query_by_label_contains("imported 2 targets").is_some());
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(h.state().document().cell().targets.len(), 10);

    // A bad line is reported with its line and column; nothing is added.
    std::fs::write(&csv, "id,x,y,z,w,p,r\nN1,-1295,abc,1300,0,-90,-90\n").unwrap();
    h.state_mut().command(Command::ImportCsv);
    h.run();
    choose_in_dialog(&mut h, "File:", &csv, "Import");
    let (_, lines) = h.state().error().expect("an error");
    assert!(lines.join(" ").contains("line 2, column \"y\""), "{lines:?}");
    assert_eq!(h.state().document().cell().targets.len(), 10);
}

#[test]
fn a_crash_in_the_optimiser_is_shown_and_the_cell_untouched() {
    let Some(mut h) = harness(demo("p1"), [1400.0, 860.0]) else { return };
    let before = h.state().document().cell().clone();
    let worker = takt::app::worker::Worker::spawn(|_| panic!("index out of bounds: the len is 3 but the index is 7"), || {});
    h.state_mut().start_worker(worker);
    step_until(&mut h, Duration::from_secs(30), |a| !a.is_solving());
    let (title, lines) = h.state().error().expect("an error dialog");
    assert_eq!(title, "The optimiser failed");
    assert!(lines[0].contains("crashed") && lines[0].contains("index out of bounds"), "{lines:?}");
    assert!(h.query_by_label_contains("crashed").is_some());
    assert!(*h.state().document().cell() == before);
    assert!(!h.state().document().is_dirty());
}

#[test]
fn without_a_display_takt_names_the_headless_commands_and_exits_1() {
    for args in [&[][..], &["gui", "--demo", "p1"][..]] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_takt")).args(args).env_remove("DISPLAY").env_remove("WAYLAND_DISPLAY").output().unwrap();
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("no display") && err.contains("takt solve") && err.contains("takt render"), "{err}");
        assert_eq!(err.trim().lines().count(), 1, "one line: {err}");
    }
    // A bad cell is bad input (exit 2) whatever the display.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_takt")).args(["gui", "/no/such.cell.json"]).env_remove("DISPLAY").env_remove("WAYLAND_DISPLAY").output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

/// eframe calls only `logic` while the window is hidden: that alone must drain the
/// solver's channel and finish the run (no frame is drawn here at all).
#[test]
fn a_hidden_window_still_drains_the_solver_and_finishes_the_run() {
    let mut doc = demo("p1");
    doc.edit("seconds", None, |c| c.settings.seconds = 1.0);
    let mut app = TaktApp::new(None, doc, options());
    app.ui_state_mut().plan_paths = false;
    let ctx = egui::Context::default();
    app.command(Command::Run);
    app.logic(&ctx);
    assert!(app.is_solving(), "the queued run starts from logic alone");
    let start = Instant::now();
    while app.is_solving() {
        assert!(start.elapsed() < Duration::from_secs(60), "the run did not finish under logic alone");
        app.logic(&ctx);
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(app.solution().is_some(), "the finished run's solution is shown");
}

/// An uncoordinated plan run as planned: at the instant two robots first come closer
/// than the margin (found by the timeline's own sampling, not the app's), the playback
/// bar names the touching bodies; at the start (all at home) it names none.
#[test]
fn an_uncoordinated_plan_marks_the_robots_that_meet_during_playback() {
    // Two FANUCs 2.4 m apart facing each other, each with one weld in the middle, 200 mm
    // from the other's: started together, their arms meet.
    let text = r#"{"format": "takt-cell/1", "name": "face to face",
      "robots": [
        {"name": "R1", "model": "fanuc-r2000ic-165f", "base": {"xyz": [0, 0, 0], "wpr": [0, 0, 0]}, "home": [0, -30, 15, 0, -105, 0], "tool": {"xyz": [0, 0, 450]}},
        {"name": "R2", "model": "fanuc-r2000ic-165f", "base": {"xyz": [2400, 0, 0], "wpr": [0, 0, 180]}, "home": [0, -30, 15, 0, -105, 0], "tool": {"xyz": [0, 0, 450]}}],
      "targets": [
        {"id": "A", "xyz": [1100, 0, 900], "wpr": [180, 0, 0], "robots": ["R1"]},
        {"id": "B", "xyz": [1300, 0, 900], "wpr": [180, 0, 0], "robots": ["R2"]}],
      "settings": {"seconds": 1}}"#;
    let cell = takt::cell::Cell::from_json_str(text, std::path::Path::new("face.cell.json"), std::path::Path::new(".")).unwrap();
    let Some(mut h) = harness(Document::new(cell, None), [1400.0, 900.0]) else { return };
    h.state_mut().ui_state_mut().plan_paths = false;
    h.state_mut().ui_state_mut().coordination = takt::solve::coord::Coordination::Off;
    h.state_mut().command(Command::Run);
    h.run_steps(1);
    step_until(&mut h, Duration::from_secs(120), |a| !a.is_solving());
    let sol = h.state().solution().expect("a solution").clone();
    let cell = h.state().document().cell().clone();
    let tl = takt::timeline::Timeline::new(&cell, &sol).expect("the solution fits the cell");
    let world = takt::collide::World::new(&cell).unwrap();
    let meets = tl.first_contacts(&world, 0.01);
    assert!(!meets.is_empty(), "the two robots meet in the middle when not coordinated");
    h.state_mut().seek(meets[0].2);
    h.run_steps(3);
    let label = h.query_by_label_contains("robots interfere now").map(|n| format!("{n:?}"));
    let (a, b) = (&cell.robots[meets[0].0].name, &cell.robots[meets[0].1].name);
    assert!(label.as_ref().is_some_and(|l| l.contains(&format!("{a} ")) && l.contains(&format!("↔ {b} "))), "{label:?}");
    h.state_mut().seek(0.0);
    h.run_steps(3);
    assert!(h.query_by_label_contains("robots interfere now").is_none(), "all at home: nothing touches");
}
