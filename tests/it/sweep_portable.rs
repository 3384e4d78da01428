//! A study sent to another process as bytes (`sweep::portable`): built again after every file
//! it read is gone, it gives the rows the original gives, split into any chunks; rows read back
//! from bytes are the same rows; the files from gathered rows are the command line's; and bad
//! bytes or an incomplete gathering are refused.

use std::path::{Path, PathBuf};
use std::process::Command;

use evasolve::sweep::portable::{self, Writer};
use evasolve::sweep::{self, parse_range, Grid, Shard, Study};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A folder of its own under the target directory, emptied.
fn scratch(name: &str) -> PathBuf {
    let dir = root().join("target").join("sweep_portable").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes into `dir` a task that reads three files beside it: the robot, the crew's strength,
/// and a samples path (the envelope circle's own end-effector trace, at 20 samples per second).
fn task_with_side_files(dir: &Path) -> PathBuf {
    for f in ["astronaut_emu.urdf", "astronaut_emu.crew.yaml"] {
        std::fs::copy(root().join("robots").join(f), dir.join(f)).unwrap();
    }
    let circle = "robot: astronaut_emu.urdf\nend_effector: hand_com\ngravity: [0, 0, 0]\n\
        duration: 20\nrate: 20\n\
        initial: { ankle: 21 deg, knee: 47 deg, hip: -52 deg, shoulder: 44 deg, elbow: 120 deg, wrist: -20 deg }\n\
        task_space: [x, y]\nredundancy: { method: min-norm }\ncapacity: astronaut_emu.crew.yaml\n";
    let path = dir.join("circle.yaml");
    let text = format!("{circle}path: {{ kind: circle, radius: 0.075, period: 20, plane: xy, direction: ccw }}\n");
    std::fs::write(&path, text).unwrap();
    let sol = evasolve::solve::solve(&evasolve::task::load(&path).unwrap()).unwrap();
    let mut csv = String::from("time,x,y,z\n");
    for (t, p) in sol.time.iter().zip(&sol.target) {
        csv.push_str(&format!("{t},{},{},{}\n", p.x, p.y, p.z));
    }
    std::fs::write(dir.join("trace.csv"), csv).unwrap();
    let path = dir.join("trace.yaml");
    std::fs::write(&path, format!("{circle}path: {{ kind: samples, file: trace.csv }}\n")).unwrap();
    path
}

fn grid() -> Grid {
    Grid::new(vec![
        parse_range("gravity.1", "0,-1.62,-3.71,-9.81").unwrap(),
        parse_range("gravity.0", "0,1,2").unwrap(),
    ])
    .unwrap()
}

#[test]
fn a_study_from_bytes_reads_no_file_and_gives_the_same_rows_in_any_chunks() {
    let dir = scratch("side_files");
    let path = task_with_side_files(&dir);
    let study = Study::load(&path).unwrap();
    let grid = grid();
    let keys = study.keys(&grid).unwrap();
    let whole = sweep::run(&study, &grid, &keys, Shard::whole(), 1, &|| {}).unwrap();
    // Every variant solved, each gravity giving its own margins: rows that would tell a wrong
    // variant or a lost samples file.
    let margins: Vec<u64> = whole
        .iter()
        .map(|r| r.outcome.as_ref().unwrap().min_margin_pct.unwrap().to_bits())
        .collect();
    let mut distinct = margins.clone();
    distinct.sort_unstable();
    distinct.dedup();
    assert_eq!(distinct.len(), margins.len());
    let bytes = study.to_bytes().unwrap();
    let grid_bytes = portable::grid_to_bytes(&grid);
    std::fs::remove_dir_all(&dir).unwrap();
    let there = Study::from_bytes(&bytes).unwrap();
    let grid2 = portable::grid_from_bytes(&grid_bytes).unwrap();
    assert_eq!(grid2, grid);
    assert_eq!(there.file, study.file);
    assert_eq!(there.doc_text, study.doc_text);
    assert_eq!(sweep::table::hash(&there, &grid2), sweep::table::hash(&study, &grid));
    let keys2 = there.keys(&grid2).unwrap();
    // Chunks out of order, of sizes 5, 1 and 6, each solved on its own.
    let mut rows = Vec::new();
    for chunk in [&[7usize, 8, 9, 10, 11][..], &[3], &[0, 1, 2, 4, 5, 6]] {
        rows.extend(portable::run_variants(&there, &grid2, &keys2, chunk).unwrap());
    }
    rows.sort_by_key(|r| r.variant);
    assert_eq!(rows, whole);
    assert!(portable::run_variants(&there, &grid2, &keys2, &[12])
        .unwrap_err()
        .to_string()
        .contains("variant 12 does not exist"));
}

#[test]
fn rows_from_bytes_and_files_are_the_command_lines() {
    let task = root().join("tasks").join("spartan_circle_envelope.yaml");
    let study = Study::load(&task).unwrap();
    let grid = Grid::new(vec![
        parse_range("path.period", "14..18:3").unwrap(),
        parse_range("path.radius", "0.05,6").unwrap(),
    ])
    .unwrap();
    let keys = study.keys(&grid).unwrap();
    let meta = portable::meta(&study, &grid, &keys).unwrap();
    let rows = portable::run_variants(&study, &grid, &keys, &[5, 4, 3, 2, 1, 0]).unwrap();
    assert!(rows.iter().any(|r| r.outcome.is_err()), "the 6 m circles fail");
    let back = portable::rows_from_bytes(&portable::rows_to_bytes(&rows, meta.joints.len()), &meta).unwrap();
    assert_eq!(back, rows);
    let (csv, json) = portable::files(&meta, back).unwrap();
    let out = scratch("cli");
    let status = Command::new(env!("CARGO_BIN_EXE_evasolve"))
        .args(["sweep", task.to_str().unwrap(), "--vary", "path.period=14..18:3"])
        .args([
            "--vary",
            "path.radius=0.05,6",
            "-o",
            out.to_str().unwrap(),
            "--jobs",
            "2",
        ])
        .output()
        .unwrap();
    assert!(status.status.success(), "{}", String::from_utf8_lossy(&status.stderr));
    assert_eq!(csv, std::fs::read_to_string(out.join("sweep.csv")).unwrap());
    assert_eq!(json, std::fs::read_to_string(out.join("sweep.json")).unwrap());
    let err = |rows: Vec<sweep::Row>| portable::files(&meta, rows).unwrap_err().to_string();
    assert!(err(rows[1..].to_vec()).contains("variant 5 is missing"));
    assert!(err(rows[..5].to_vec()).contains("variant 0 is missing"));
    let mut twice = rows.clone();
    twice[0] = rows[1].clone();
    assert!(err(twice).contains("variant 4 is given twice"));
}

#[test]
fn bytes_of_another_kind_or_version_or_cut_short_are_refused() {
    let study = Study::load(&root().join("tasks").join("spartan_circle_envelope.yaml")).unwrap();
    let bytes = study.to_bytes().unwrap();
    let msg = |b: &[u8]| Study::from_bytes(b).unwrap_err().to_string();
    assert!(
        msg(&bytes[..bytes.len() - 3]).contains("cut short"),
        "{}",
        msg(&bytes[..10])
    );
    assert!(msg(&portable::grid_to_bytes(&grid())).contains("not the bytes of an evasolve object"));
    assert!(msg(b"").contains("not the bytes"));
    let mut w = Writer::new("study");
    w.u64(0);
    let mut old = w.finish();
    // The version field follows the magic and the kind.
    let at = 8 + "evasolve".len() + 8 + "study".len();
    old[at..at + 8].copy_from_slice(&99u64.to_le_bytes());
    assert!(msg(&old).contains("version 99"));
    let mut long = bytes.clone();
    long.push(0);
    assert!(msg(&long).contains("left over"));
}
