//! `twopalm check` on the paper's fixtures.

mod common;

use twopalm::task::Task;

fn check(args: &[&str]) -> String {
    let mut all = vec!["check"];
    all.extend_from_slice(args);
    common::twopalm(&all)
}

fn edge_line(report: &str, k: usize) -> String {
    report
        .lines()
        .find(|l| l.trim_start().starts_with(&format!("edge {k}:")))
        .unwrap_or_else(|| panic!("no line for edge {k} in\n{report}"))
        .to_string()
}

#[test]
fn figure4_edges_are_classified_as_in_the_paper() {
    let report = check(&["fixtures/figure4.json"]);
    for k in [0, 1, 3] {
        let line = edge_line(&report, k);
        assert!(line.contains(", stable: tipping margin"), "{line}");
    }
    let goal = edge_line(&report, 2);
    assert!(
        goal.contains("barely stable: tipping margin 4.11°"),
        "{goal}"
    );
    assert!(goal.ends_with("<- goal"), "{goal}");
    let e4 = edge_line(&report, 4);
    assert!(
        e4.contains("unstable: the centre of mass projects 14.161 mm beyond the edge"),
        "{e4}"
    );
}

#[test]
fn figure4_stability_is_exact() {
    let task = Task::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/fixtures/figure4.json"
    )))
    .unwrap();
    let part = &task.part;
    assert_eq!(part.area().to_string(), "1155");
    assert_eq!(part.centroid()[0].to_string(), "65123/2310");
    assert_eq!(part.centroid()[1].to_string(), "24749/2310");
    let classes: Vec<&str> = part.stabilities().iter().map(|s| s.class()).collect();
    assert_eq!(
        classes,
        ["stable", "stable", "barely stable", "stable", "unstable"]
    );
    // Edge 2's foot, exactly: the centre of mass projects 95.25…% of the way along it.
    let foot = &part.edge_stability(2).foot;
    assert!(foot > &num_rational::BigRational::new(95.into(), 100.into()));
    assert!(foot < &num_rational::BigRational::new(96.into(), 100.into()));
}

#[test]
fn figure3_block() {
    let report = check(&["fixtures/figure3.json"]);
    assert!(report.contains("area 1494.000 mm²"), "{report}");
    assert!(report.contains("centroid (41.500, 9.000) mm"), "{report}");
    assert!(report.contains("μ = 0.287 (exact 287/1000)"), "{report}");
    for k in 0..4 {
        assert!(edge_line(&report, k).contains(", stable: "));
    }
}

#[test]
fn figure4_json_report() {
    let report = check(&["fixtures/figure4.json", "--json"]);
    // Exact values are snapshotted as they are; f64 ones, from libm, to 9 significant digits.
    insta::assert_snapshot!("check_figure4", common::snapshot_json(&report));
}

#[test]
fn a_task_on_a_table_says_so_in_text_and_json() {
    let report = check(&["fixtures/figure3_table.json"]);
    assert!(
        report.contains("the part starts on a table: μ = 0.3 (exact 3/10)")
            && report.contains("20 mm from its edge"),
        "{report}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&check(&["fixtures/figure3_table.json", "--json"])).unwrap();
    assert_eq!(json["table"]["mu"], "3/10");
    assert_eq!(json["table"]["x_mm"], 20.0);
    // A task on palm 1 has no table in its report.
    let json: serde_json::Value =
        serde_json::from_str(&check(&["fixtures/figure3.json", "--json"])).unwrap();
    assert!(json.get("table").is_none());
}
