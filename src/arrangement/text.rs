//! The canonical text dump and the JSON form of a slice.
//!
//! The dump is exact and the same on every machine: its angles and directions are written as
//! [`angle_text`] and [`direction_text`] write them.

use std::fmt::Write;

use serde::Serialize;

use super::exact_text::{angle_text, direction_text};
use super::{Adjacency, Bound, Slice};

impl Slice {
    /// The canonical text dump: sorted, exact, the same on every machine.
    pub fn canonical_dump(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "slice θ = {}: {} vertices, {} rectangles, {} cells, {} curve pieces, {} regions",
            angle_text(self.theta()),
            self.arcs.len(),
            self.rectangles.len(),
            self.cells.len(),
            self.pieces.len(),
            self.regions.len()
        );
        for (j, (lo, hi)) in self.arcs.iter().enumerate() {
            let _ = writeln!(
                s,
                "vertex {j}: φ in ({}, {})",
                angle_text(lo),
                angle_text(hi)
            );
        }
        for (ri, r) in self.rectangles.iter().enumerate() {
            let _ = writeln!(
                s,
                "rectangle {ri}: palm 1 on vertex {}, palm 2 on vertex {}",
                r.pair.0, r.pair.1
            );
            for (k, c) in r.curves().iter().enumerate() {
                let _ = writeln!(s, "  curve {k}: {:?}: {}", c.kind, c.poly);
            }
            for v in r.verticals() {
                let _ = writeln!(s, "  vertical: {:?}: {}", v.kind, v.poly.display_in("t1"));
            }
            for e in &r.events {
                let _ = writeln!(s, "  event φ₁ = {}", angle_text(e));
            }
            for (j, st) in r.strips.iter().enumerate() {
                let _ = writeln!(s, "  strip {j}: sample φ₁ = {}", angle_text(&st.sample));
                let mut k = 0;
                for b in &st.bounds {
                    if let Bound::Curve(c) = b {
                        let d = &st.positions[k];
                        let _ = writeln!(s, "    curve {c} at φ₂ {}", direction_text(d));
                        k += 1;
                    }
                }
                for &c in &st.cells {
                    let cell = &self.cells[c];
                    let _ = writeln!(
                        s,
                        "    cell {c}: sample φ₂ = {}, label {}, region {}",
                        angle_text(&cell.sample.1),
                        cell.label.letter(),
                        cell.region
                    );
                }
            }
        }
        let mut adj: Vec<(usize, usize, String)> = self
            .graph
            .edge_indices()
            .filter_map(|e| {
                let (u, v) = self.graph.edge_endpoints(e)?;
                let (u, v) = (u.index().min(v.index()), u.index().max(v.index()));
                let kind = match self.graph[e] {
                    Adjacency::Curve(k) => format!("{k:?}"),
                    Adjacency::Event => "event".to_string(),
                    Adjacency::RectangleSide => "rectangle side".to_string(),
                };
                Some((u, v, kind))
            })
            .collect();
        adj.sort();
        adj.dedup();
        let _ = writeln!(s, "adjacency:");
        for (u, v, k) in adj {
            let _ = writeln!(s, "  {u} - {v}: {k}");
        }
        let _ = writeln!(s, "regions:");
        for r in &self.regions {
            let _ = writeln!(
                s,
                "  region {}: label {}, cells {:?}",
                r.id,
                r.label.letter(),
                r.cells
            );
        }
        s
    }

    /// The JSON form: the slice's counts, arcs, rectangles with their events and strips, cells,
    /// curve pieces, adjacency and regions. Exact values as canonical text, degrees as numbers.
    pub fn to_json(&self) -> serde_json::Value {
        #[derive(Serialize)]
        struct StripJson {
            from: String,
            to: String,
            from_deg: f64,
            to_deg: f64,
            sample: String,
            curves: Vec<usize>,
            cells: Vec<usize>,
        }
        let rects: Vec<serde_json::Value> = self
            .rectangles
            .iter()
            .map(|r| {
                let strips: Vec<StripJson> = r
                    .strips
                    .iter()
                    .map(|st| StripJson {
                        from: angle_text(&st.x_range.0),
                        to: angle_text(&st.x_range.1),
                        from_deg: st.x_range.0.to_degrees_from_zero(),
                        to_deg: st.x_range.1.to_degrees_from_zero(),
                        sample: angle_text(&st.sample),
                        curves: st
                            .bounds
                            .iter()
                            .filter_map(|b| match b {
                                Bound::Curve(k) => Some(*k),
                                _ => None,
                            })
                            .collect(),
                        cells: st.cells.clone(),
                    })
                    .collect();
                serde_json::json!({
                    "pair": [r.pair.0, r.pair.1],
                    "phi1_arc": [angle_text(&r.x_arc.0), angle_text(&r.x_arc.1)],
                    "phi2_arc": [angle_text(&r.y_arc.0), angle_text(&r.y_arc.1)],
                    "curves": r.curves().iter().map(|c| serde_json::json!({"kind": c.kind, "poly": c.poly.to_string()})).collect::<Vec<_>>(),
                    "events": r.events.iter().map(angle_text).collect::<Vec<_>>(),
                    "strips": strips,
                })
            })
            .collect();
        let adjacency: Vec<serde_json::Value> = self
            .graph
            .edge_indices()
            .filter_map(|e| {
                let (u, v) = self.graph.edge_endpoints(e)?;
                Some(serde_json::json!({"cells": [u.index(), v.index()], "via": self.graph[e]}))
            })
            .collect();
        serde_json::json!({
            "theta": angle_text(self.theta()),
            "theta_deg": self.theta().to_degrees(),
            "arcs": self.arcs.iter().map(|(a, b)| [angle_text(a), angle_text(b)]).collect::<Vec<_>>(),
            "rectangles": rects,
            "cells": self.cells,
            "curve_pieces": self.pieces,
            "adjacency": adjacency,
            "regions": self.regions,
        })
    }
}
