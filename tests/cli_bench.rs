//! `takt bench mtsp` / `takt bench gtsp`: contract JSON, known optima on small
//! instances, and exit 2 on bad instance files.

use crate::common;

use serde_json::Value;
use std::process::{Command, Output};

fn takt(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_takt")).args(args).output().expect("run takt")
}

fn json_of(out: &Output) -> Value {
    assert!(out.status.success(), "exit {:?}: {}", out.status.code(), String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn gtsp_small_instances_reach_the_known_optimum() {
    let Some(shared) = common::shared() else { return };
    for (name, best) in [("3burma14", 1805), ("4ulysses16", 4539), ("11eil51", 174)] {
        let file = shared.join(format!("bench/gtsplib/{name}.gtsp"));
        let v = json_of(&takt(&["bench", "gtsp", file.to_str().unwrap(), "--iterations", "3000", "--threads", "1"]));
        assert_eq!(v["instance"], name);
        assert_eq!(v["cost"].as_i64().unwrap(), best, "{name}: {v}");
        assert!(v["tour"].as_array().unwrap().len() >= 3);
    }
}

#[test]
fn mtsp_json_has_the_contract_shape_and_valid_tours() {
    let Some(shared) = common::shared() else { return };
    let file = shared.join("bench/mtsplib/eil51.tsp");
    let v = json_of(&takt(&["bench", "mtsp", file.to_str().unwrap(), "--salesmen", "3", "--objective", "minmax", "--iterations", "2000", "--threads", "1", "--seed", "3"]));
    assert_eq!((v["instance"].as_str(), v["salesmen"].as_u64(), v["objective"].as_str(), v["seed"].as_u64()), (Some("eil51"), Some(3), Some("minmax"), Some(3)));
    let tours = v["tours"].as_array().unwrap();
    assert_eq!(tours.len(), 3);
    let mut seen = vec![0; 52];
    for t in tours {
        let t: Vec<u64> = t.as_array().unwrap().iter().map(|x| x.as_u64().unwrap()).collect();
        assert_eq!((t[0], *t.last().unwrap()), (1, 1), "depot first and last");
        for &c in &t[1..t.len() - 1] {
            seen[c as usize] += 1;
        }
    }
    assert!(seen[2..].iter().all(|&k| k == 1), "every city once");
    // Within 2 % of the best known 159.572 after a short deterministic run.
    let max = v["max"].as_f64().unwrap();
    assert!(max < 159.572 * 1.02, "{max}");
    assert!(v["sum"].as_f64().unwrap() >= max);
}

#[test]
fn bad_instance_files_exit_2_naming_the_problem() {
    let Some(shared) = common::shared() else { return };
    let dir = tempfile::tempdir().unwrap();
    let eil = shared.join("bench/mtsplib/eil51.tsp");
    let gtsp = std::fs::read_to_string(shared.join("bench/gtsplib/3burma14.gtsp")).unwrap();
    let no_coords = dir.path().join("nocoords.tsp");
    std::fs::write(&no_coords, "NAME: x\nTYPE: TSP\nDIMENSION: 3\nEDGE_WEIGHT_TYPE: EUC_2D\nEOF\n").unwrap();
    let bad_set = dir.path().join("badset.gtsp");
    // Point the first set at node 99 of a 14-node instance.
    assert!(gtsp.contains("\n1 5 -1"));
    std::fs::write(&bad_set, gtsp.replacen("\n1 5 -1", "\n1 5 99 -1", 1)).unwrap();
    let no_sets = dir.path().join("nosets.gtsp");
    std::fs::write(&no_sets, &gtsp[..gtsp.find("GTSP_SET_SECTION").unwrap()]).unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["bench", "mtsp", no_coords.to_str().unwrap(), "--salesmen", "2"], "NODE_COORD_SECTION"),
        (vec!["bench", "gtsp", bad_set.to_str().unwrap()], "99"),
        (vec!["bench", "gtsp", no_sets.to_str().unwrap()], "GTSP_SET_SECTION"),
        (vec!["bench", "mtsp", eil.to_str().unwrap(), "--salesmen", "60"], "60 salesmen"),
        (vec!["bench", "mtsp", eil.to_str().unwrap(), "--salesmen", "2", "--objective", "fastest"], "fastest"),
        (vec!["bench", "mtsp", "no/such/file.tsp", "--salesmen", "2"], "no/such/file.tsp"),
    ];
    for (args, needle) in cases {
        let out = takt(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn demo_cells_are_written_and_solved() {
    let dir = tempfile::tempdir().unwrap();
    let out = takt(&["demo", "--list"]);
    assert!(out.status.success());
    let list = String::from_utf8_lossy(&out.stdout);
    for name in ["p1", "p2", "p3", "p4", "panel245", "shared2"] {
        assert!(list.contains(name), "{list}");
    }
    let cell = dir.path().join("p1.cell.json");
    assert!(takt(&["demo", "p1", "--out", cell.to_str().unwrap()]).status.success());
    let out = takt(&["solve", cell.to_str().unwrap(), "--no-plan", "--iterations", "200", "--threads", "1"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(takt(&["demo", "p9", "--out", cell.to_str().unwrap()]).status.code(), Some(2));
}
