//! Helpers shared by the integration tests.

use std::process::Command;

/// Runs the `twopalm` binary from the crate root and returns stdout, asserting success.
pub(crate) fn twopalm(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_twopalm"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "twopalm {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// A JSON value with every non-integer number replaced by a string with 9 significant digits,
/// so snapshots of f64 values (from libm) stay stable while exact values stay exact.
fn round_floats(v: serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    match v {
        Value::Number(n) if !(n.is_i64() || n.is_u64()) => {
            let x = n.as_f64().unwrap();
            Value::String(format!("{x:.9e}"))
        }
        Value::Array(a) => Value::Array(a.into_iter().map(round_floats).collect()),
        Value::Object(o) => {
            Value::Object(o.into_iter().map(|(k, v)| (k, round_floats(v))).collect())
        }
        other => other,
    }
}

/// Parses JSON output and pretty-prints it with floats rounded, for a snapshot.
pub(crate) fn snapshot_json(text: &str) -> String {
    let v: serde_json::Value = serde_json::from_str(text).unwrap();
    serde_json::to_string_pretty(&round_floats(v)).unwrap()
}
