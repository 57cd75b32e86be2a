//! Replays the fuzz corpus on stable: every input the fuzzers kept under
//! `fuzz/corpus/<target>/` (seeds, inputs that found new coverage, and the crashes found
//! and fixed) goes through the same harness as under libFuzzer (`takt::fuzzing`), so a
//! finding stays fixed.

use std::path::{Path, PathBuf};

fn corpus_dir(target: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus").join(target)
}

#[test]
fn every_kept_fuzz_input_is_read_without_a_finding() {
    let mut findings = Vec::new();
    let mut replayed = 0;
    for (target, harness) in takt::fuzzing::HARNESSES {
        let dir = corpus_dir(target);
        let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e} (the corpus is part of the repository)", dir.display()))
            .map(|entry| entry.expect("a corpus entry").path())
            .filter(|p| p.is_file())
            .collect();
        files.sort();
        assert!(files.len() >= 3, "{}: only {} inputs; the seeds at least belong here", dir.display(), files.len());
        for file in files {
            let data = std::fs::read(&file).expect("a corpus file reads");
            if std::panic::catch_unwind(|| harness(&data)).is_err() {
                findings.push(file.display().to_string());
            }
            replayed += 1;
        }
    }
    assert!(findings.is_empty(), "{} of {replayed} fuzz inputs fail their harness:\n{}", findings.len(), findings.join("\n"));
}
