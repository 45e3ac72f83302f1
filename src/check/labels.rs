//! The plan file's contact lists compared with the checker's own: a palm touches one vertex
//! (`{"vertex": j}`) or lies flush on edge k (`{"edge": k}`, vertices k and k + 1). The
//! comparison goes through the file's JSON form, so the checker names no mechanics type.

use serde::Serialize;
use serde_json::{json, Value};

use super::geometry::Verdict;

/// The JSON a plan file writes for the vertices `vs` touching one palm of an `n`-gon, or
/// `None` when they are neither one vertex nor the two ends of an edge.
pub(crate) fn contact_json(vs: &[usize], n: usize) -> Option<Value> {
    match *vs {
        [j] => Some(json!({ "vertex": j })),
        [a, b] if b == a + 1 => Some(json!({ "edge": a })),
        [0, b] if b + 1 == n => Some(json!({ "edge": b })),
        _ => None,
    }
}

/// Whether the checker's contacts (per palm) are the ones `written` states, palm 1 first.
pub(crate) fn contacts_match(mine: &[Vec<usize>; 2], written: &impl Serialize, n: usize) -> bool {
    let Ok(Value::Array(written)) = serde_json::to_value(written) else {
        return false;
    };
    let mine: Option<Vec<Value>> = mine.iter().map(|vs| contact_json(vs, n)).collect();
    mine.is_some_and(|m| m == written)
}

/// The contacts of a verdict as text for messages: `[vertex 0, edge 2]`.
pub(crate) fn contacts_text(v: &Verdict, n: usize) -> String {
    let one = |vs: &[usize]| match contact_json(vs, n) {
        Some(Value::Object(m)) => m
            .iter()
            .map(|(k, x)| format!("{k} {x}"))
            .collect::<String>(),
        _ => format!("vertices {vs:?}"),
    };
    format!("[{}, {}]", one(&v.contacts[0]), one(&v.contacts[1]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_edge_wraps_round_the_last_vertex() {
        assert_eq!(contact_json(&[0, 3], 4), Some(json!({ "edge": 3 })));
        assert_eq!(contact_json(&[1, 2], 4), Some(json!({ "edge": 1 })));
        assert_eq!(contact_json(&[0, 2], 4), None);
        let v = Verdict {
            contacts: [vec![0], vec![1, 2]],
            bits: None,
        };
        assert!(contacts_match(
            &v.contacts,
            &json!([{ "vertex": 0 }, { "edge": 1 }]),
            4
        ));
        assert_eq!(contacts_text(&v, 4), "[vertex 0, edge 1]");
    }
}
