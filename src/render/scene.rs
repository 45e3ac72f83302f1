//! A scene drawn as the paper draws it in sections 5 and 6.1: the part, the table and the
//! palms, and
//!
//! - [`cones_svg`] (Figures 8, 10, 12, 14, 16 and 18): the two-sided friction cones at the
//!   contacts, the centre-of-mass vertical, where each cone edge crosses it, the key point of a
//!   sliding mode, and a point where edges of both cones meet on the vertical;
//! - [`snapshots_svg`] (Figures 9, 11, 13, 15 and 17): a few overlaid moments of a simulated run;
//! - [`notation_svg`] (Figure 19): the notation, θ, φ₁, φ₂, the contacts and the centre of mass.
//!
//! The drawing's frame is the scene's: x right, y up, the centre of mass at the origin. Every
//! position comes from the exact scene (vertex offsets, cone edges, crossings), rounded to f64
//! only here, for drawing.

use std::f64::consts::PI;
use std::fmt::Write;

use num_rational::BigRational;

use crate::algebra::{to_f64, ExactKernel};
use crate::mechanics::{Classification, ContactKind, Scene, SlipDir, Support};

use super::{caption_height, caption_lines, escape, write_caption};

/// The words around a figure.
#[derive(Clone, Copy, Debug)]
pub struct FigureText<'a> {
    /// One line above the drawing.
    pub title: &'a str,
    /// Paragraphs under the drawing.
    pub caption: &'a [String],
}

/// One moment of a simulated run, in the frame of the scene as drawn (the centre of mass at
/// the origin at the start).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Snapshot {
    /// Time, s.
    pub t_s: f64,
    /// The part's centre of mass, mm.
    pub com_mm: [f64; 2],
    /// The part's orientation θ, degrees.
    pub theta_deg: f64,
    /// How far the palm has moved since the start, mm.
    pub palm_offset_mm: [f64; 2],
}

/// The drawing's width, px.
const WIDTH: f64 = 560.0;
/// The tallest drawing, px.
const MAX_HEIGHT: f64 = 480.0;
/// Where the drawing starts, below the title, px.
const TOP: f64 = 34.0;
/// Where the drawing starts below the title and a legend line, px.
const TOP_WITH_LEGEND: f64 = 54.0;
const PAD: f64 = 14.0;

type P = [f64; 2];

fn f2(p: &[BigRational; 2]) -> P {
    [to_f64(&p[0]), to_f64(&p[1])]
}

fn add(a: P, b: P) -> P {
    [a[0] + b[0], a[1] + b[1]]
}

fn scaled(a: P, k: f64) -> P {
    [a[0] * k, a[1] * k]
}

fn unit(a: P) -> P {
    scaled(a, 1.0 / a[0].hypot(a[1]))
}

fn rotated(v: P, deg: f64) -> P {
    let (s, c) = deg.to_radians().sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

/// A surface as drawn: where it touches the part and the segment of it shown.
struct DrawnSurface {
    support: Support,
    /// The contact normal's angle, degrees.
    phi_deg: f64,
    /// The contact points (one vertex, or both ends of a flush edge), mm.
    contacts: Vec<P>,
    /// The shown segment's ends, mm.
    ends: [P; 2],
}

/// The scene's geometry in f64, for drawing.
struct Geometry {
    part: Vec<P>,
    surfaces: Vec<DrawnSurface>,
    /// The part's diameter, mm: the scale of what is drawn around it.
    size: f64,
}

impl Geometry {
    fn of(scene: &Scene, contacts: &[ContactKind]) -> Geometry {
        let n = scene.part().len();
        let part: Vec<P> = (0..n).map(|j| scene.world_offset_f64(j)).collect();
        let size = part
            .iter()
            .flat_map(|a| part.iter().map(move |b| (a[0] - b[0]).hypot(a[1] - b[1])))
            .fold(1.0, f64::max);
        let touching = |i: usize| -> Vec<P> {
            contacts
                .get(i)
                .map(|c| c.vertices(n).into_iter().map(|j| part[j]).collect())
                .unwrap_or_default()
        };
        let table_y = scene
            .surfaces()
            .iter()
            .enumerate()
            .find(|(_, s)| s.support == Support::Table)
            .and_then(|(i, _)| touching(i).first().map(|p| p[1]));
        let surfaces = scene
            .surfaces()
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let contacts = touching(i);
                let mid = scaled(
                    contacts.iter().fold([0.0, 0.0], |a, &b| add(a, b)),
                    1.0 / contacts.len().max(1) as f64,
                );
                let phi_deg = s.phi.to_degrees();
                let ends = if s.support == Support::Table {
                    let (lo, hi) = part
                        .iter()
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                            (lo.min(p[0]), hi.max(p[0]))
                        });
                    [[lo - 0.4 * size, mid[1]], [hi + 0.4 * size, mid[1]]]
                } else {
                    // Along the palm's tangent pointing up, and down only as far as the table
                    // leaves room, as the engine's section 5 scenes place it.
                    let t = rotated([1.0, 0.0], phi_deg + 90.0);
                    let up = if t[1] < 0.0 { scaled(t, -1.0) } else { t };
                    let reach = 0.6 * size;
                    let down = match table_y {
                        Some(y) if up[1] > 1e-9 => reach.min(((mid[1] - y - 2.0) / up[1]).max(0.0)),
                        _ => reach,
                    };
                    [add(mid, scaled(up, -down)), add(mid, scaled(up, reach))]
                };
                DrawnSurface {
                    support: s.support,
                    phi_deg,
                    contacts,
                    ends,
                }
            })
            .collect();
        Geometry {
            part,
            surfaces,
            size,
        }
    }
}

/// World millimetres to SVG pixels: y up, a box of the world fitted to the drawing.
struct Canvas {
    lo: P,
    hi: P,
    scale: f64,
    /// Where the drawing starts, px.
    top: f64,
    height: f64,
}

impl Canvas {
    /// The canvas that fits `points`, its drawing starting `top` px down.
    fn fitting(points: &[P], top: f64) -> Canvas {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        for p in points {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let margin = 0.08 * (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1.0);
        let (lo, hi) = (
            [lo[0] - margin, lo[1] - margin],
            [hi[0] + margin, hi[1] + margin],
        );
        let scale = ((WIDTH - 2.0 * PAD) / (hi[0] - lo[0])).min(MAX_HEIGHT / (hi[1] - lo[1]));
        Canvas {
            lo,
            hi,
            scale,
            top,
            height: (hi[1] - lo[1]) * scale,
        }
    }

    fn px(&self, p: P) -> P {
        let x0 = (WIDTH - (self.hi[0] - self.lo[0]) * self.scale) / 2.0;
        [
            x0 + (p[0] - self.lo[0]) * self.scale,
            self.top + (self.hi[1] - p[1]) * self.scale,
        ]
    }

    fn points(&self, ps: &[P]) -> String {
        ps.iter()
            .map(|&p| {
                let [x, y] = self.px(p);
                format!("{x:.2},{y:.2}")
            })
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// The world box's diagonal, mm: a line this long from any point in it leaves it.
    fn diagonal(&self) -> f64 {
        (self.hi[0] - self.lo[0]).hypot(self.hi[1] - self.lo[1])
    }
}

fn colour(support: Support) -> &'static str {
    match support {
        Support::Palm1 => "#1f5fa8",
        Support::Palm2 => "#b23a3a",
        Support::Table => "#555555",
    }
}

fn id(support: Support) -> &'static str {
    match support {
        Support::Palm1 => "palm1",
        Support::Palm2 => "palm2",
        Support::Table => "table",
    }
}

fn shown_name(support: Support) -> &'static str {
    match support {
        Support::Palm1 => "Palm 1",
        Support::Palm2 => "Palm 2",
        Support::Table => "table",
    }
}

/// The SVG's opening, with the title, the clip of the drawing and an arrow head.
fn open(svg: &mut String, canvas: &Canvas, lines: &[String], title: &str) {
    let height = canvas.top + canvas.height + 10.0 + caption_height(lines);
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{height:.0}" viewBox="0 0 {WIDTH} {height:.0}" font-family="sans-serif">"#
    );
    let [x0, y0] = canvas.px(canvas.lo);
    let [x1, y1] = canvas.px(canvas.hi);
    let _ = writeln!(
        svg,
        r##"<defs><clipPath id="drawing"><rect x="{x0:.2}" y="{y1:.2}" width="{:.2}" height="{:.2}"/></clipPath><marker id="arrow" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="7" markerHeight="7" orient="auto-start-reverse"><path d="M0,0 L10,5 L0,10 z" fill="#222"/></marker></defs>"##,
        x1 - x0,
        y0 - y1
    );
    let _ = writeln!(svg, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        svg,
        r#"<text id="title" x="8" y="22" font-size="14">{}</text>"#,
        escape(title)
    );
}

fn close(svg: &mut String, canvas: &Canvas, lines: &[String]) {
    write_caption(svg, lines, canvas.top + canvas.height + 10.0);
    svg.push_str("</svg>\n");
}

fn label(svg: &mut String, canvas: &Canvas, at: P, text: &str, class: &str) {
    let [x, y] = canvas.px(at);
    let _ = writeln!(
        svg,
        r#"<text class="label {class}" x="{x:.2}" y="{y:.2}" font-size="12">{}</text>"#,
        escape(text)
    );
}

/// A label whose text ends at `at`.
fn label_end(svg: &mut String, canvas: &Canvas, at: P, text: &str, class: &str) {
    let [x, y] = canvas.px(at);
    let _ = writeln!(
        svg,
        r#"<text class="label {class}" x="{x:.2}" y="{y:.2}" font-size="12" text-anchor="end">{}</text>"#,
        escape(text)
    );
}

/// A surface: a table as a line with hatching under it, a palm as a thick segment with its
/// back shaded. `offset` moves it (a palm in a simulated run); `opacity` fades it.
fn surface(svg: &mut String, canvas: &Canvas, s: &DrawnSurface, offset: P, opacity: f64) {
    let c = colour(s.support);
    let [a, b] = s.ends.map(|e| add(e, offset));
    let n = rotated([1.0, 0.0], s.phi_deg);
    let back = scaled(n, -3.0 / canvas.scale);
    let band = canvas.points(&[a, b, add(b, back), add(a, back)]);
    let class = match s.support {
        Support::Table => "table".to_string(),
        other => format!("palm {}", id(other)),
    };
    let id_attr = if opacity >= 1.0 {
        format!(r#" id="{}""#, id(s.support))
    } else {
        String::new()
    };
    let _ = writeln!(
        svg,
        r#"<g class="{class}"{id_attr} opacity="{opacity:.2}"><polygon points="{band}" fill="{c}" fill-opacity="0.3" stroke="none"/><polyline points="{}" stroke="{c}" stroke-width="2.4" fill="none"/></g>"#,
        canvas.points(&[a, b])
    );
}

fn part(svg: &mut String, canvas: &Canvas, vertices: &[P], class: &str, opacity: f64) {
    let _ = writeln!(
        svg,
        r##"<polygon class="{class}" points="{}" fill="#f4d58d" fill-opacity="{opacity:.2}" stroke="#6b4f1d" stroke-opacity="{:.2}" stroke-width="1.3"/>"##,
        canvas.points(vertices),
        opacity.max(0.35)
    );
}

fn dot(svg: &mut String, canvas: &Canvas, at: P, r: f64, fill: &str, attrs: &str) {
    let [x, y] = canvas.px(at);
    let _ = writeln!(
        svg,
        r#"<circle {attrs} cx="{x:.2}" cy="{y:.2}" r="{r}" fill="{fill}"/>"#
    );
}

/// The centre-of-mass vertical, the line of action of gravity.
/// The centre of mass, at the origin of a scene as drawn.
fn com_dot(svg: &mut String, canvas: &Canvas) {
    dot(
        svg,
        canvas,
        [0.0, 0.0],
        3.0,
        "#222",
        r#"id="com" class="com""#,
    );
}

fn com_vertical(svg: &mut String, canvas: &Canvas) {
    let (lo, hi) = ([0.0, canvas.lo[1]], [0.0, canvas.hi[1]]);
    let _ = writeln!(
        svg,
        r##"<polyline id="com-vertical" points="{}" stroke="#222" stroke-width="1" stroke-dasharray="5,4" fill="none"/>"##,
        canvas.points(&[lo, hi])
    );
}

/// A palm's (or the table's) contact point on the part.
fn contact_dot(svg: &mut String, canvas: &Canvas, at: P, support: Support) {
    dot(svg, canvas, at, 3.5, colour(support), r#"class="contact""#);
}

/// The heights worth showing on the centre-of-mass vertical: not absurdly far from the part.
fn shown(y: Option<f64>, size: f64) -> Option<f64> {
    y.filter(|y| y.abs() <= 4.0 * size)
}

/// The key point is the figure's subject, so it is shown further out than the crossings.
fn shown_key(y: Option<f64>, size: f64) -> Option<f64> {
    y.filter(|y| y.abs() <= 8.0 * size)
}

/// Figures 8, 10, 12, 14, 16 and 18: the scene with its two-sided friction cones, the
/// centre-of-mass vertical and the crossings of the cone edges with it. `key` names a sliding
/// mode (the slipping surface and direction) whose key point is drawn. Where edges of both
/// cones cross the vertical at exactly the same height (the paper's Figure 18), the point is
/// ringed.
pub fn cones_svg(
    scene: &Scene,
    c: &Classification,
    key: Option<(usize, SlipDir)>,
    text: FigureText,
) -> String {
    let g = Geometry::of(scene, &c.contacts);
    let key_point = key.and_then(|(surface, dir)| {
        c.key_points
            .iter()
            .find(|k| k.surface == surface && k.dir == dir)
    });
    let mut points: Vec<P> = g.part.clone();
    for s in &g.surfaces {
        points.extend(s.ends);
    }
    for x in &c.crossings {
        if let Some(y) = shown(x.y_mm, g.size) {
            points.push([0.0, y]);
        }
    }
    if let Some(y) = key_point.and_then(|k| shown_key(k.y_mm, g.size)) {
        points.push([0.0, y]);
    }
    let canvas = Canvas::fitting(&points, TOP);
    let lines = caption_lines(text.caption, WIDTH);
    let mut svg = String::new();
    open(&mut svg, &canvas, &lines, text.title);
    let _ = writeln!(svg, r#"<g clip-path="url(#drawing)">"#);
    // The cones under everything else: a wedge each way from every contact point.
    let reach = canvas.diagonal();
    for (i, s) in g.surfaces.iter().enumerate() {
        let edges = scene.surfaces()[i].cone_edges().map(|e| unit(f2(&e)));
        let col = colour(s.support);
        for p in &s.contacts {
            for side in [1.0, -1.0] {
                let [a, b] = edges.map(|e| add(*p, scaled(e, side * reach)));
                let _ = writeln!(
                    svg,
                    r#"<polygon class="cone" data-surface="{}" points="{}" fill="{col}" fill-opacity="0.14" stroke="{col}" stroke-width="1" stroke-opacity="0.8"/>"#,
                    id(s.support),
                    canvas.points(&[*p, a, b])
                );
            }
        }
    }
    com_vertical(&mut svg, &canvas);
    let _ = writeln!(svg, "</g>");
    for s in &g.surfaces {
        surface(&mut svg, &canvas, s, [0.0, 0.0], 1.0);
    }
    part(&mut svg, &canvas, &g.part, "part", 1.0);
    com_dot(&mut svg, &canvas);
    for s in &g.surfaces {
        for p in &s.contacts {
            contact_dot(&mut svg, &canvas, *p, s.support);
        }
        let far = s.ends[1];
        label(
            &mut svg,
            &canvas,
            add(far, [1.0, 1.0]),
            shown_name(s.support),
            "surface-name",
        );
    }
    for x in &c.crossings {
        if let Some(y) = shown(x.y_mm, g.size) {
            let col = colour(scene.surfaces()[x.surface].support);
            dot(
                &mut svg,
                &canvas,
                [0.0, y],
                2.2,
                col,
                &format!(r#"class="crossing" data-edge="{}""#, x.edge.symbol()),
            );
        }
    }
    // Edges of both cones meeting on the vertical, decided on the exact heights.
    for a in &c.crossings {
        for b in &c.crossings {
            if a.surface < b.surface && a.y_exact.is_some() && a.y_exact == b.y_exact {
                if let Some(y) = shown(a.y_mm, g.size) {
                    let [x, yy] = canvas.px([0.0, y]);
                    let _ = writeln!(
                        svg,
                        r##"<circle id="critical-point" class="critical-point" cx="{x:.2}" cy="{yy:.2}" r="6" fill="none" stroke="#222" stroke-width="1.6"/>"##
                    );
                    let name = |s: usize| shown_name(scene.surfaces()[s].support);
                    label_end(
                        &mut svg,
                        &canvas,
                        [-0.05 * g.size, y + 0.03 * g.size],
                        &format!(
                            "{} {} meets {} {}",
                            name(a.surface),
                            a.edge.symbol(),
                            name(b.surface),
                            b.edge.symbol()
                        ),
                        "critical",
                    );
                }
            }
        }
    }
    if let Some(k) = key_point {
        if let Some(y) = shown_key(k.y_mm, g.size) {
            let [x, yy] = canvas.px([0.0, y]);
            let _ = writeln!(
                svg,
                r##"<rect id="key-point" class="key-point" x="{:.2}" y="{:.2}" width="9" height="9" transform="rotate(45 {x:.2} {yy:.2})" fill="#e8a317" stroke="#222"/>"##,
                x - 4.5,
                yy - 4.5
            );
            label(
                &mut svg,
                &canvas,
                [0.05 * g.size, y - 0.02 * g.size],
                "key point",
                "key",
            );
        }
    }
    close(&mut svg, &canvas, &lines);
    svg
}

/// Figures 9, 11, 13, 15 and 17: moments of a simulated run overlaid, the earlier ones
/// fainter, with a legend of their times. The palm moves with each moment's offset; the
/// table stays. The contacts are the exact ones at the start.
pub fn snapshots_svg(scene: &Scene, snapshots: &[Snapshot], text: FigureText) -> String {
    let contacts = scene.static_outcome::<ExactKernel>().contacts;
    let g = Geometry::of(scene, &contacts);
    let theta0 = scene.theta().to_degrees();
    // The part frame's vertices, relative to the centre of mass.
    let local: Vec<P> = g.part.iter().map(|&p| rotated(p, -theta0)).collect();
    let at = |s: &Snapshot| -> Vec<P> {
        local
            .iter()
            .map(|&v| add(rotated(v, s.theta_deg), s.com_mm))
            .collect()
    };
    let mut points: Vec<P> = Vec::new();
    for s in snapshots {
        points.extend(at(s));
        for d in &g.surfaces {
            let moved = d.support != Support::Table;
            let off = if moved { s.palm_offset_mm } else { [0.0, 0.0] };
            points.extend(d.ends.map(|e| add(e, off)));
        }
    }
    let canvas = Canvas::fitting(&points, TOP_WITH_LEGEND);
    let lines = caption_lines(text.caption, WIDTH);
    let mut svg = String::new();
    open(&mut svg, &canvas, &lines, text.title);
    let count = snapshots.len();
    for (k, s) in snapshots.iter().enumerate() {
        let last = k + 1 == count;
        let opacity = if last {
            1.0
        } else {
            0.25 + 0.5 * k as f64 / count as f64
        };
        for d in &g.surfaces {
            if d.support == Support::Table {
                if k == 0 {
                    surface(&mut svg, &canvas, d, [0.0, 0.0], 1.0);
                }
            } else {
                surface(&mut svg, &canvas, d, s.palm_offset_mm, opacity);
            }
        }
        let class = if last { "part" } else { "part snapshot" };
        part(&mut svg, &canvas, &at(s), class, opacity);
        dot(&mut svg, &canvas, s.com_mm, 2.2, "#222", r#"class="com""#);
        // The legend, under the title: a swatch as faint as the moment's part, and its time.
        let x = 8.0 + 72.0 * k as f64;
        let _ = writeln!(
            svg,
            r##"<rect x="{x:.1}" y="32" width="12" height="12" fill="#f4d58d" fill-opacity="{opacity:.2}" stroke="#6b4f1d" stroke-opacity="{:.2}"/><text class="label time" x="{:.1}" y="42" font-size="12">{:.2} s</text>"##,
            opacity.max(0.35),
            x + 16.0,
            s.t_s
        );
    }
    for d in &g.surfaces {
        label(
            &mut svg,
            &canvas,
            add(d.ends[1], [1.0, 1.0]),
            shown_name(d.support),
            "surface-name",
        );
    }
    close(&mut svg, &canvas, &lines);
    svg
}

/// An arc of radius `r` about `c` from `a0` to `a1` degrees counter-clockwise, as points.
fn arc(c: P, r: f64, a0: f64, a1: f64) -> Vec<P> {
    let sweep = (a1 - a0).rem_euclid(360.0);
    (0..=24)
        .map(|k| {
            let a = (a0 + sweep * f64::from(k) / 24.0) * PI / 180.0;
            [c[0] + r * a.cos(), c[1] + r * a.sin()]
        })
        .collect()
}

fn arrow(svg: &mut String, canvas: &Canvas, from: P, to: P, class: &str) {
    let _ = writeln!(
        svg,
        r##"<polyline class="{class}" points="{}" stroke="#222" stroke-width="1.4" fill="none" marker-end="url(#arrow)"/>"##,
        canvas.points(&[from, to])
    );
}

fn dashed(svg: &mut String, canvas: &Canvas, ps: &[P], class: &str) {
    let _ = writeln!(
        svg,
        r##"<polyline class="{class}" points="{}" stroke="#555" stroke-width="1" stroke-dasharray="4,3" fill="none"/>"##,
        canvas.points(ps)
    );
}

/// Figure 19: the notation. The part at orientation θ (the angle of its edge 0 from the
/// horizontal) between the palms; each palm's contact normal nᵢ at angle φᵢ from the
/// horizontal; the contacts; the centre of mass and gravity.
pub fn notation_svg(scene: &Scene, text: FigureText) -> String {
    let contacts = scene.static_outcome::<ExactKernel>().contacts;
    let g = Geometry::of(scene, &contacts);
    let r = 0.3 * g.size;
    let mut points: Vec<P> = g.part.clone();
    for s in &g.surfaces {
        points.extend(s.ends);
        if let Some(p) = s.contacts.first() {
            points.push(add(*p, scaled(rotated([1.0, 0.0], s.phi_deg), 1.2 * r)));
            points.push(add(*p, [1.2 * r, 0.0]));
        }
    }
    points.push([0.0, -0.45 * g.size]);
    let canvas = Canvas::fitting(&points, TOP);
    let lines = caption_lines(text.caption, WIDTH);
    let mut svg = String::new();
    open(&mut svg, &canvas, &lines, text.title);
    for s in &g.surfaces {
        surface(&mut svg, &canvas, s, [0.0, 0.0], 1.0);
    }
    part(&mut svg, &canvas, &g.part, "part", 1.0);
    // θ: edge 0's direction against the horizontal, at vertex 0.
    let theta = scene.theta().to_degrees();
    let v0 = g.part[0];
    dashed(
        &mut svg,
        &canvas,
        &[v0, add(v0, [1.3 * r, 0.0])],
        "reference",
    );
    let _ = writeln!(
        svg,
        r##"<polyline class="angle" id="theta-arc" points="{}" stroke="#222" stroke-width="1.2" fill="none"/>"##,
        canvas.points(&arc(v0, r, 0.0_f64.min(theta), 0.0_f64.max(theta)))
    );
    label(
        &mut svg,
        &canvas,
        add(v0, rotated([1.08 * r, 0.0], theta / 2.0)),
        "θ",
        "symbol",
    );
    for (i, s) in g.surfaces.iter().enumerate() {
        let Some(&p) = s.contacts.first() else {
            continue;
        };
        let n = rotated([1.0, 0.0], s.phi_deg);
        dashed(&mut svg, &canvas, &[p, add(p, [1.2 * r, 0.0])], "reference");
        arrow(&mut svg, &canvas, p, add(p, scaled(n, 1.2 * r)), "normal");
        label(
            &mut svg,
            &canvas,
            add(p, scaled(n, 1.25 * r)),
            &format!("n{}", ["₁", "₂"][i.min(1)]),
            "symbol",
        );
        let phi = s.phi_deg.rem_euclid(360.0);
        let _ = writeln!(
            svg,
            r##"<polyline class="angle" id="phi{}-arc" points="{}" stroke="{}" stroke-width="1.2" fill="none"/>"##,
            i + 1,
            canvas.points(&arc(p, 0.55 * r, 0.0, phi)),
            colour(s.support)
        );
        label(
            &mut svg,
            &canvas,
            add(p, rotated([0.68 * r, 0.0], phi / 2.0)),
            &format!("φ{}", ["₁", "₂"][i.min(1)]),
            "symbol",
        );
        contact_dot(&mut svg, &canvas, p, s.support);
        label(
            &mut svg,
            &canvas,
            add(p, [-0.1 * g.size, -0.09 * g.size]),
            &format!("contact {}", i + 1),
            "contact-name",
        );
        label(
            &mut svg,
            &canvas,
            add(s.ends[1], [1.0, 1.0]),
            shown_name(s.support),
            "surface-name",
        );
    }
    com_dot(&mut svg, &canvas);
    label(
        &mut svg,
        &canvas,
        [0.03 * g.size, 0.03 * g.size],
        "centre of mass",
        "com-name",
    );
    arrow(
        &mut svg,
        &canvas,
        [0.0, 0.0],
        [0.0, -0.4 * g.size],
        "gravity",
    );
    label(
        &mut svg,
        &canvas,
        [0.02 * g.size, -0.38 * g.size],
        "g",
        "symbol",
    );
    close(&mut svg, &canvas, &lines);
    svg
}

/// One frame of the Figure 6 flip: the palm and the block, world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlipFrame {
    /// Time, s.
    pub t_s: f64,
    /// The centre of the palm's contact surface, mm, and its normal angle φ, degrees.
    pub palm: [f64; 3],
    /// The block's centre of mass, mm, and its orientation θ, degrees.
    pub block: [f64; 3],
}

/// The paper's Figure 6 as a filmstrip: one panel per frame, each centred on the palm (which
/// travels far in a few hundredths of a second), with the palm, the block and the time.
/// `block_mm` is the block's width and height, `palm_length_mm` the palm's length.
pub fn flip_svg(
    block_mm: [f64; 2],
    palm_length_mm: f64,
    frames: &[FlipFrame],
    text: FigureText,
) -> String {
    let [w, h] = block_mm;
    let pitch = 1.5 * palm_length_mm;
    let corners = [
        [-w / 2.0, -h / 2.0],
        [w / 2.0, -h / 2.0],
        [w / 2.0, h / 2.0],
        [-w / 2.0, h / 2.0],
    ];
    // Each frame relative to its palm's centre, shifted into its panel.
    let drawn: Vec<(Vec<P>, [P; 2])> = frames
        .iter()
        .enumerate()
        .map(|(k, f)| {
            let origin = [pitch * k as f64 - f.palm[0], -f.palm[1]];
            let block = corners
                .iter()
                .map(|&c| {
                    add(
                        add(rotated(c, f.block[2]), [f.block[0], f.block[1]]),
                        origin,
                    )
                })
                .collect();
            let along = rotated([palm_length_mm / 2.0, 0.0], f.palm[2] - 90.0);
            let centre = add([f.palm[0], f.palm[1]], origin);
            (
                block,
                [add(centre, scaled(along, -1.0)), add(centre, along)],
            )
        })
        .collect();
    let mut points: Vec<P> = drawn
        .iter()
        .flat_map(|(b, p)| b.iter().chain(p.iter()).copied())
        .collect();
    // Room under the palms for the times.
    points.push([0.0, -0.3 * palm_length_mm]);
    let canvas = Canvas::fitting(&points, TOP);
    let lines = caption_lines(text.caption, WIDTH);
    let mut svg = String::new();
    open(&mut svg, &canvas, &lines, text.title);
    for ((block, palm), f) in drawn.iter().zip(frames) {
        let _ = writeln!(
            svg,
            r##"<polyline class="palm" points="{}" stroke="{}" stroke-width="2.4" fill="none"/>"##,
            canvas.points(palm),
            colour(Support::Palm1)
        );
        part(&mut svg, &canvas, block, "part", 1.0);
        let [x, y] = canvas.px(add(
            scaled(add(palm[0], palm[1]), 0.5),
            [0.0, -0.25 * palm_length_mm],
        ));
        let _ = writeln!(
            svg,
            r#"<text class="label time" x="{x:.2}" y="{y:.2}" font-size="12" text-anchor="middle">{:.1}</text>"#,
            f.t_s * 100.0
        );
    }
    close(&mut svg, &canvas, &lines);
    svg
}
