//! `takt bench paper` through the real binary on problem 1 with tiny budgets: the
//! Markdown tables (every run, the cycle-time changes) on stdout and in paper.md, the
//! chart as a PNG with the weightings' bars in it, the full pipeline's via points, and
//! bad options exiting 2.

use std::path::Path;
use std::process::{Command, Output};

fn takt(args: &[&str], cache: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_takt")).args(args).env("XDG_CACHE_HOME", cache).output().expect("run takt")
}

/// The rows of the Markdown table that follows `heading`.
fn table<'a>(md: &'a str, heading: &str) -> Vec<Vec<&'a str>> {
    let after = md.split(heading).nth(1).unwrap_or_else(|| panic!("no {heading} in\n{md}"));
    after.lines().skip_while(|l| !l.starts_with('|')).take_while(|l| l.starts_with('|')).skip(2).map(|l| l.trim_matches('|').split('|').map(str::trim).collect()).collect()
}

#[test]
fn steps_1_2_on_p1_give_both_tables_and_the_chart() {
    let dir = tempfile::tempdir().unwrap();
    let out = takt(&["bench", "paper", "--cells", "p1", "--seconds", "0.2", "--no-plan", "--out-dir", dir.path().to_str().unwrap()], dir.path());
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let md = std::fs::read_to_string(dir.path().join("paper.md")).unwrap();
    assert_eq!(md.trim_end(), stdout.trim_end(), "the file holds what was printed");
    let runs = table(&md, "## Every run");
    assert_eq!(runs.len(), 10, "5 weightings x 2 solvers");
    for (row, (solver, weighting)) in runs.iter().zip(["takt", "paper-ga"].iter().flat_map(|s| ["min-sum", "min-max", "EQ", "MM", "MS"].map(|w| (*s, w)))) {
        assert_eq!((row[0], row[1], row[2]), ("p1", solver, weighting));
        let (ct, total): (f64, f64) = (row[5].parse().unwrap(), row[6].parse().unwrap());
        assert!(ct > 0.0 && total >= ct, "{row:?}: the total motion includes the slowest robot's");
        assert_eq!(row[8], "0", "no via points without planning");
    }
    let changes = table(&md, "## Cycle-time change");
    assert_eq!(changes.len(), 2);
    for row in &changes {
        let best: f64 = row[4].split_whitespace().next().unwrap().parse().unwrap();
        let single = row[2].parse::<f64>().unwrap().min(row[3].parse().unwrap());
        let expect = 100.0 * (best - single) / single;
        let shown: f64 = row[7].trim_end_matches(" %").parse().unwrap();
        // The table's times are rounded to 1 ms and the change to 0.1 %: allow both.
        assert!((shown - expect).abs() <= 0.1, "{row:?}: {expect}");
        assert_eq!(row[8], "-11.9 %");
    }
    assert!(md.contains("--cells p1") && md.contains("--no-plan"), "the command that regenerates it");
    assert!(runs.iter().all(|r| r[9] == "not checked"), "robots are not checked without planning");
    assert!(md.contains("![") && md.contains("(paper.png)"));
    let png = image::open(dir.path().join("paper.png")).unwrap().to_rgb8();
    assert_eq!(png.dimensions(), (1600, 1000));
    for color in [[160, 160, 160], [80, 80, 80], [31, 119, 180], [255, 127, 14], [44, 160, 44]] {
        let n = png.pixels().filter(|p| p.0 == color).count();
        assert!(n > 2000, "bars of colour {color:?}: {n} pixels");
    }
}

#[test]
fn the_full_pipeline_on_p1_plans_via_points() {
    let dir = tempfile::tempdir().unwrap();
    let chart = dir.path().join("figure.png");
    let out =
        takt(&["bench", "paper", "--cells", "p1", "--solvers", "takt", "--seconds", "0.5", "--out-dir", dir.path().to_str().unwrap(), "--chart", chart.to_str().unwrap()], &dir.path().join("cache"));
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let md = std::fs::read_to_string(dir.path().join("paper.md")).unwrap();
    assert!(md.contains("steps 1–3"), "{md}");
    let runs = table(&md, "## Every run");
    assert_eq!(runs.len(), 5);
    assert!(runs.iter().any(|r| r[8].parse::<usize>().unwrap() > 0), "the body lies between welds: via points expected\n{md}");
    assert!(chart.is_file() && !dir.path().join("paper.png").exists());
}

/// `--coordination post` runs through the same entry as `takt solve`: the report says
/// so, and every run says whether its robots stay apart.
#[test]
fn coordinated_runs_say_whether_the_robots_stay_apart() {
    let dir = tempfile::tempdir().unwrap();
    let args = ["bench", "paper", "--cells", "p1", "--solvers", "takt", "--seconds", "0.5", "--coordination", "post", "--out-dir", dir.path().to_str().unwrap()];
    let out = takt(&args, &dir.path().join("cache"));
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let md = std::fs::read_to_string(dir.path().join("paper.md")).unwrap();
    assert!(md.contains("robots coordinated `post`") && md.contains("--coordination post"), "{md}");
    let runs = table(&md, "## Every run");
    assert_eq!(runs.len(), 5);
    assert!(runs.iter().all(|r| r[9] == "yes" || r[9] == "no"), "{runs:?}");
}

#[test]
fn bad_options_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    for (args, says) in [
        (vec!["--cells", "p9"], "p9"),
        (vec!["--cells", "p1,p1"], "twice"),
        (vec!["--solvers", "lkh"], "lkh"),
        (vec!["--seconds", "0"], "--seconds"),
        (vec!["--seconds", "-1"], "--seconds"),
        (vec!["--coordination", "bogus"], "bogus"),
        (vec!["--coordination", "post"], "planned paths"),
    ] {
        let mut all = vec!["bench", "paper", "--no-plan", "--out-dir", d];
        all.extend(&args);
        let out = takt(&all, dir.path());
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
    assert!(std::fs::read_dir(dir.path()).unwrap().next().is_none(), "nothing written");
}
