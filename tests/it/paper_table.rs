//! The paper-reproduction tables in docs/src/paper.md (the book's "Reproducing the paper") come
//! from solving tasks/spartan_circle.yaml: this test solves it again and fails if any torque or
//! angle in the tables drifts by more than 0.01.

use std::path::PathBuf;

use evasolve::report::summarise;

fn readme_rows(header: &str) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("docs/src/paper.md")).unwrap();
    let start = text
        .find(header)
        .unwrap_or_else(|| panic!("docs/src/paper.md has no table headed '{header}'"));
    text[start..]
        .lines()
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(|l| l.trim_matches('|').split('|').map(|c| c.trim().to_string()).collect())
        .collect()
}

fn number(cell: &str) -> f64 {
    cell.parse().unwrap_or_else(|_| panic!("'{cell}' is not a number"))
}

#[test]
fn readme_paper_table_matches_a_fresh_solve() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let task = evasolve::task::load(&root.join("tasks/spartan_circle.yaml")).unwrap();
    let sol = evasolve::solve::solve(&task).unwrap();
    let joints = summarise(&task, &sol);
    let find = |name: &str| {
        joints
            .iter()
            .find(|j| j.name == name)
            .unwrap_or_else(|| panic!("no joint {name}"))
    };

    let torques = readme_rows("| joint | upper, evasolve |");
    assert_eq!(torques.len(), 6, "six joints in the torque table");
    for row in &torques {
        let j = find(&row[0]);
        assert!(
            (number(&row[1]) - j.tau.max).abs() < 0.01,
            "{}: upper torque {} vs {}",
            row[0],
            row[1],
            j.tau.max
        );
        assert!(
            (number(&row[4]) - j.tau.min).abs() < 0.01,
            "{}: lower torque {} vs {}",
            row[0],
            row[4],
            j.tau.min
        );
    }
    let angles = readme_rows("| joint | min, evasolve |");
    assert_eq!(angles.len(), 6, "six joints in the angle table");
    for row in &angles {
        let j = find(&row[0]);
        assert!(
            (number(&row[1]) - j.q.min.to_degrees()).abs() < 0.01,
            "{}: min angle",
            row[0]
        );
        assert!(
            (number(&row[2]) - j.q.max.to_degrees()).abs() < 0.01,
            "{}: max angle",
            row[0]
        );
    }
}
