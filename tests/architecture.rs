//! The architecture ARCHITECTURE.md states, checked on the source tree: no import loop between
//! the files of any folder, and the stages that read plans never use the planner.

use std::path::Path;
use std::process::Command;

/// Every `.rs` file under `dir`, recursively.
fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn no_folder_has_an_import_loop() {
    let out = Command::new("python3")
        .args(["scripts/import-loops.py", "src"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("python3 runs scripts/import-loops.py");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
}

#[test]
fn the_stages_that_read_plans_never_use_the_planner() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    for stage in ["plan", "sim", "zebra", "render", "compare"] {
        rust_files(&src.join(stage), &mut files);
    }
    assert!(files.len() > 20, "only {} files found", files.len());
    let offenders: Vec<String> = files
        .iter()
        .flat_map(|f| {
            let text = std::fs::read_to_string(f).unwrap();
            text.lines()
                .enumerate()
                .filter(|(_, l)| l.contains("use crate::search"))
                .map(|(i, l)| format!("{}:{}: {l}", f.display(), i + 1))
                .collect::<Vec<_>>()
        })
        .collect();
    assert!(offenders.is_empty(), "{offenders:#?}");
}
