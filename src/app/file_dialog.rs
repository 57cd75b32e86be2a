//! A small in-app file dialog (a path field, the folder's listing, parent/home
//! buttons, a file-name filter) and the recent-files list, kept as a small JSON file
//! in the user's configuration folder (`$XDG_CONFIG_HOME/takt/recent.json`, else
//! `~/.config/takt/recent.json`).

use egui::{Key, Ui};
use std::path::{Path, PathBuf};

/// Most recent files kept.
const RECENT_LIMIT: usize = 10;

/// What the dialog is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Purpose {
    /// Open a cell file.
    OpenCell,
    /// Save the cell under a new name.
    SaveCellAs,
    /// Import targets from a CSV file.
    ImportCsv,
    /// Save the solution file.
    SaveSolution,
    /// Choose a folder for robot programs.
    ExportFolder,
    /// Save a film of the cycle (.mp4 or .gif).
    SaveVideo,
}

impl Purpose {
    fn title(self) -> &'static str {
        match self {
            Purpose::OpenCell => "Open cell",
            Purpose::SaveCellAs => "Save cell as",
            Purpose::ImportCsv => "Import targets from CSV",
            Purpose::SaveSolution => "Save solution",
            Purpose::ExportFolder => "Export robot programs to folder",
            Purpose::SaveVideo => "Export video of the cycle (.mp4 or .gif)",
        }
    }

    fn action(self) -> &'static str {
        match self {
            Purpose::OpenCell => "Open",
            Purpose::ImportCsv => "Import",
            Purpose::SaveCellAs | Purpose::SaveSolution => "Save",
            Purpose::SaveVideo => "Export",
            Purpose::ExportFolder => "Export here",
        }
    }

    /// File-name endings listed (others are hidden unless "all files" is on).
    fn endings(self) -> &'static [&'static str] {
        match self {
            Purpose::OpenCell | Purpose::SaveCellAs => &[".cell.json", ".json"],
            Purpose::ImportCsv => &[".csv", ".txt"],
            Purpose::SaveSolution => &[".solution.json", ".json"],
            Purpose::ExportFolder => &[],
            Purpose::SaveVideo => &[".mp4", ".gif"],
        }
    }

    fn saving(self) -> bool {
        matches!(self, Purpose::SaveCellAs | Purpose::SaveSolution | Purpose::SaveVideo)
    }

    fn folder_only(self) -> bool {
        matches!(self, Purpose::ExportFolder)
    }
}

/// One entry of a listing.
#[derive(Clone, Debug)]
struct Entry {
    name: String,
    dir: bool,
}

/// An open file dialog.
pub struct FileDialog {
    /// What it is for.
    pub purpose: Purpose,
    folder: PathBuf,
    /// The path field.
    name: String,
    entries: Vec<Entry>,
    error: Option<String>,
    all_files: bool,
    /// An existing file the user must confirm to overwrite.
    confirm_overwrite: Option<PathBuf>,
}

/// What the dialog did this frame.
pub enum DialogResult {
    /// Still open.
    Open,
    /// Closed without a choice.
    Cancelled,
    /// A path was chosen.
    Chosen(PathBuf),
}

impl FileDialog {
    /// A dialog for `purpose` starting in `folder` with `name` in the path field.
    pub fn new(purpose: Purpose, folder: PathBuf, name: &str) -> Self {
        let mut d = FileDialog { purpose, folder, name: name.to_string(), entries: Vec::new(), error: None, all_files: false, confirm_overwrite: None };
        d.refresh();
        d
    }

    /// A dialog starting next to `near` (a file) or in the current folder.
    pub fn near(purpose: Purpose, near: Option<&Path>, name: &str) -> Self {
        let folder = near
            .and_then(|p| if p.is_dir() { Some(p.to_path_buf()) } else { p.parent().map(Path::to_path_buf) })
            .filter(|p| !p.as_os_str().is_empty() && p.is_dir())
            .or_else(|| std::env::current_dir().ok())
            .unwrap_or_else(|| PathBuf::from("."));
        FileDialog::new(purpose, folder, name)
    }

    fn refresh(&mut self) {
        self.entries.clear();
        self.error = None;
        match std::fs::read_dir(&self.folder) {
            Ok(rd) => {
                for e in rd.flatten() {
                    let name = e.file_name().to_string_lossy().into_owned();
                    if name.starts_with('.') {
                        continue;
                    }
                    let dir = e.file_type().map(|t| t.is_dir()).unwrap_or(false) || e.path().is_dir();
                    if !dir && (self.purpose.folder_only() || (!self.all_files && !self.purpose.endings().iter().any(|end| name.to_lowercase().ends_with(end)))) {
                        continue;
                    }
                    self.entries.push(Entry { name, dir });
                }
                self.entries.sort_by(|a, b| b.dir.cmp(&a.dir).then_with(|| a.name.to_lowercase().cmp(&b.name.to_lowercase())));
            }
            Err(e) => self.error = Some(format!("{}: {e}", self.folder.display())),
        }
    }

    fn go(&mut self, folder: PathBuf) {
        self.folder = folder;
        self.refresh();
    }

    /// The path the field names (relative names are in the current folder).
    fn chosen(&self) -> PathBuf {
        let p = PathBuf::from(self.name.trim());
        if self.name.trim().is_empty() {
            self.folder.clone()
        } else if p.is_absolute() {
            p
        } else {
            self.folder.join(p)
        }
    }

    /// Shows the dialog as a modal window.
    pub fn show(&mut self, ctx: &egui::Context) -> DialogResult {
        let mut result = DialogResult::Open;
        let modal = egui::Modal::new(egui::Id::unique("takt-file-dialog")).show(ctx, |ui| {
            ui.set_width(560.0);
            ui.heading(self.purpose.title());
            result = self.body(ui);
        });
        if modal.should_close() && matches!(result, DialogResult::Open) {
            result = DialogResult::Cancelled;
        }
        result
    }

    fn body(&mut self, ui: &mut Ui) -> DialogResult {
        let mut result = DialogResult::Open;
        ui.horizontal(|ui| {
            if ui.button("⬆ Up").on_hover_text("Parent folder").clicked() {
                if let Some(p) = self.folder.parent() {
                    let p = p.to_path_buf();
                    self.go(p);
                }
            }
            if let Some(home) = home_dir() {
                if ui.button("🏠 Home").clicked() {
                    self.go(home);
                }
            }
            if let Ok(cwd) = std::env::current_dir() {
                if ui.button("Working folder").clicked() {
                    self.go(cwd);
                }
            }
            if ui.checkbox(&mut self.all_files, "all files").changed() {
                self.refresh();
            }
        });
        ui.label(egui::RichText::new(self.folder.display().to_string()).monospace().weak());
        if let Some(e) = &self.error {
            ui.colored_label(egui::Color32::from_rgb(230, 80, 80), e);
        }
        let mut go_to = None;
        let mut pick = None;
        egui::ScrollArea::vertical().max_height(300.0).auto_shrink([false, false]).show(ui, |ui| {
            for e in &self.entries {
                let label = if e.dir { format!("📁 {}", e.name) } else { format!("📄 {}", e.name) };
                let selected = !e.dir && self.name == e.name;
                let r = ui.selectable_label(selected, label);
                if r.clicked() {
                    if e.dir {
                        go_to = Some(self.folder.join(&e.name));
                    } else {
                        self.name = e.name.clone();
                    }
                }
                if r.double_clicked() && !e.dir {
                    pick = Some(self.folder.join(&e.name));
                }
            }
            if self.entries.is_empty() && self.error.is_none() {
                ui.weak("(nothing here)");
            }
        });
        if let Some(dir) = go_to {
            self.go(dir);
        }
        ui.separator();
        let mut enter = false;
        ui.horizontal(|ui| {
            let label = ui.label(if self.purpose.folder_only() { "Folder:" } else { "File:" });
            let r = ui.add(egui::TextEdit::singleline(&mut self.name).desired_width(380.0).hint_text("name or full path")).labelled_by(label.id);
            enter = r.lost_focus() && ui.input(|i| i.key_pressed(Key::Enter));
        });
        if let Some(path) = self.confirm_overwrite.clone() {
            // In place of the buttons, so the dialog keeps its size and place.
            ui.label(format!("{} exists. Replace it? (The old file is kept as .bak.)", path.display()));
            ui.horizontal(|ui| {
                if ui.button("Replace").clicked() {
                    result = DialogResult::Chosen(path.clone());
                }
                if ui.button("Back").clicked() {
                    self.confirm_overwrite = None;
                }
            });
            return result;
        }
        ui.horizontal(|ui| {
            let act = ui.button(self.purpose.action()).clicked();
            if ui.button("Cancel").clicked() {
                result = DialogResult::Cancelled;
            }
            if act || enter {
                let p = self.chosen();
                if p.is_dir() && !self.purpose.folder_only() {
                    self.name.clear();
                    self.go(p);
                } else if self.purpose.folder_only() {
                    if p.is_dir() || std::fs::create_dir_all(&p).is_ok() {
                        pick = Some(p);
                    } else {
                        self.error = Some(format!("{}: cannot create the folder", p.display()));
                    }
                } else if self.purpose.saving() {
                    let p = with_ending(p, self.purpose);
                    if p.exists() {
                        self.confirm_overwrite = Some(p);
                    } else {
                        pick = Some(p);
                    }
                } else if p.is_file() {
                    pick = Some(p);
                } else {
                    self.error = Some(format!("{}: no such file", p.display()));
                }
            }
        });
        if let Some(p) = pick {
            result = DialogResult::Chosen(p);
        }
        result
    }
}

/// A save path with the purpose's ending added when the name has none.
fn with_ending(p: PathBuf, purpose: Purpose) -> PathBuf {
    let name = p.file_name().map(|n| n.to_string_lossy().to_lowercase()).unwrap_or_default();
    let endings = purpose.endings();
    match endings.first() {
        Some(end) if !endings.iter().any(|e| name.ends_with(e)) && !name.ends_with(".json") => {
            let mut s = p.into_os_string();
            s.push(end);
            PathBuf::from(s)
        }
        _ => p,
    }
}

fn home_dir() -> Option<PathBuf> {
    std::env::var_os("HOME").map(PathBuf::from).filter(|p| p.is_dir())
}

/// The recent cell files, most recent first, persisted between runs.
#[derive(Clone, Debug, Default)]
pub struct Recent {
    /// The files.
    pub files: Vec<PathBuf>,
    /// Where the list is kept (`None`: not persisted, e.g. in tests).
    store: Option<PathBuf>,
}

impl Recent {
    /// The list kept in the user's configuration folder.
    pub fn load_default() -> Recent {
        match config_dir() {
            Some(dir) => Recent::load(dir.join("takt").join("recent.json")),
            None => Recent::default(),
        }
    }

    /// The list kept in `store` (missing or unreadable: empty).
    pub fn load(store: PathBuf) -> Recent {
        let files = std::fs::read_to_string(&store).ok().and_then(|t| serde_json::from_str::<Vec<PathBuf>>(&t).ok()).unwrap_or_default();
        Recent { files, store: Some(store) }
    }

    /// A list that is not persisted.
    pub fn in_memory() -> Recent {
        Recent::default()
    }

    /// Puts `path` first and saves the list.
    pub fn add(&mut self, path: &Path) {
        let p = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
        self.files.retain(|f| f != &p);
        self.files.insert(0, p);
        self.files.truncate(RECENT_LIMIT);
        self.save();
    }

    /// Drops `path` (it could not be opened) and saves the list.
    pub fn remove(&mut self, path: &Path) {
        self.files.retain(|f| f != path);
        self.save();
    }

    fn save(&self) {
        let Some(store) = &self.store else { return };
        if let Some(dir) = store.parent() {
            let _ = std::fs::create_dir_all(dir);
        }
        if let Ok(text) = serde_json::to_string_pretty(&self.files) {
            // Written whole to a temporary file and renamed: never half a list.
            let tmp = store.with_extension("json.tmp");
            if std::fs::write(&tmp, text).is_ok() {
                let _ = std::fs::rename(&tmp, store);
            }
        }
    }
}

fn config_dir() -> Option<PathBuf> {
    let absolute = |v: std::ffi::OsString| {
        let p = PathBuf::from(v);
        p.is_absolute().then_some(p)
    };
    std::env::var_os("XDG_CONFIG_HOME").and_then(absolute).or_else(|| std::env::var_os("HOME").and_then(absolute).map(|h| h.join(".config")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recent_files_persist_most_recent_first() {
        let dir = tempfile::tempdir().unwrap();
        let store = dir.path().join("cfg").join("recent.json");
        let a = dir.path().join("a.cell.json");
        let b = dir.path().join("b.cell.json");
        std::fs::write(&a, "{}").unwrap();
        std::fs::write(&b, "{}").unwrap();
        let mut r = Recent::load(store.clone());
        r.add(&a);
        r.add(&b);
        r.add(&a);
        let back = Recent::load(store);
        assert_eq!(back.files.len(), 2);
        assert!(back.files[0].ends_with("a.cell.json"));
    }

    #[test]
    fn save_names_get_the_cell_ending() {
        assert_eq!(with_ending(PathBuf::from("/x/station"), Purpose::SaveCellAs), PathBuf::from("/x/station.cell.json"));
        assert_eq!(with_ending(PathBuf::from("/x/s.cell.json"), Purpose::SaveCellAs), PathBuf::from("/x/s.cell.json"));
    }
}
