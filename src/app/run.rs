//! The optimiser run: starting the worker on a copy of the cell, and draining its events
//! (live best, roadmaps, convergence samples, the result).

use super::*;

impl TaktApp {
    pub(super) fn start_run(&mut self, ctx: &egui::Context) {
        if self.run.is_some() {
            return;
        }
        let problems = &self.checks.2;
        if !problems.is_empty() {
            let mut lines = vec![format!("{} problem(s) must be fixed first:", problems.len())];
            lines.extend(problems.iter().map(|p| p.to_string()));
            self.modal = Some(Modal::Error { title: "Cannot run the optimiser".into(), lines });
            return;
        }
        let req = RunRequest {
            cell: self.doc.cell().clone(),
            solver: self.st.solver,
            coordination: self.st.coordination,
            plan_paths: self.st.plan_paths,
            threads: self.st.threads,
            cache_dir: self.st.roadmap_cache.clone(),
        };
        let c2 = ctx.clone();
        // The live view needs no more than ~10 frames a second; the solver keeps the rest.
        self.start_worker(Worker::start(req, move || c2.request_repaint_after(LIVE_REPAINT)));
    }

    /// Shows the progress and the result of `worker` as a run of the current cell
    /// (the optimiser, or any job in tests).
    pub fn start_worker(&mut self, worker: Worker) {
        if let Some(old) = self.run.take() {
            old.worker.cancel();
        }
        self.samples.clear();
        self.run = Some(Running { worker, state: self.doc.state(), stage: "starting".into(), live: None, roadmaps: Vec::new(), seconds: 0.0 });
        self.player.playing = false;
        self.status = String::new();
    }

    // ----- UI pieces ---------------------------------------------------------------

    pub(super) fn poll_worker(&mut self) {
        let Some(run) = &mut self.run else { return };
        let mut finished = None;
        for e in run.worker.poll() {
            match e {
                Event::Stage(s) => run.stage = s,
                Event::Sample(s) => self.samples.push(s),
                Event::Best(sol) => {
                    let timeline = Timeline::new(self.doc.cell(), &sol);
                    run.live = Some(Shown { solution: *sol, timeline, state: run.state, warnings: Vec::new(), roadmaps: Vec::new(), export_message: None });
                    self.generation += 1;
                }
                Event::Roadmap(m) => {
                    let r = m.data.robot;
                    if run.roadmaps.len() <= r {
                        run.roadmaps.resize_with(r + 1, || None);
                    }
                    run.roadmaps[r] = Some(*m);
                    self.generation += 1;
                }
                Event::Finished(f) => finished = Some(Ok(f)),
                Event::Failed(m) => finished = Some(Err(m)),
            }
        }
        run.seconds = run.worker.elapsed();
        let Some(result) = finished else { return };
        let run = self.run.take().expect("running");
        match result {
            Ok(f) => {
                let f = *f;
                let timeline = Timeline::new(self.doc.cell(), &f.solution);
                let roadmaps = if f.roadmaps.is_empty() { run.roadmaps } else { f.roadmaps.into_iter().map(Some).collect() };
                self.status = format!("solved in {:.1} s: cycle time {:.3} s, objective {:.4}", f.seconds, f.solution.cycle_time, f.solution.objective);
                self.shown = Some(Shown { solution: f.solution, timeline, state: run.state, warnings: f.warnings, roadmaps, export_message: None });
                self.player.time = 0.0;
            }
            Err(m) => {
                self.status = "the optimiser stopped with an error".into();
                self.modal = Some(Modal::Error { title: "The optimiser failed".into(), lines: vec![m, "The cell is unchanged.".into()] });
            }
        }
        self.generation += 1;
    }
}
