//! The task parser and validator: any text either loads as a valid task or gives an error
//! that names a field and a reason, never a panic. A task that loads must satisfy what the
//! validator promises.
#![no_main]

use libfuzzer_sys::fuzz_target;
use twopalm::task::Task;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match Task::from_json(text, "fuzz") {
        Ok(task) => {
            let n = task.part.len();
            assert!(n >= 3 && task.start_edge < n && task.goal_edge < n);
            assert_ne!(task.start_edge, task.goal_edge);
            assert!(task.part.edge_stability(task.start_edge).stable);
            assert!(task.part.edge_stability(task.goal_edge).stable);
            // What `twopalm check` prints must not panic either.
            for k in 0..n {
                let _ = task.part.edge_stability(k).class();
            }
        }
        Err(e) => {
            assert!(!e.field().is_empty(), "an error without a field: {e}");
            assert!(!e.to_string().is_empty());
        }
    }
});
