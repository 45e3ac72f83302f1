//! Temporary: try a decomposition.
use twopalm::algebra::*;
use twopalm::arrangement::Slice;
use twopalm::task::Task;
fn main() {
    let task = Task::load("fixtures/figure18.json".as_ref()).unwrap();
    let theta = Angle::from_degrees(20.0).angle;
    let s = Slice::new(&task, theta.clone()).unwrap();
    reset_filter_stats();
    let t = std::time::Instant::now();
    let s2 = Slice::new(&task, theta).unwrap();
    println!("{:?} {:?}", t.elapsed(), filter_stats());
    println!("{} {}", s.cells.len(), s2.regions.len());
    // Which polys fall back in isolation?
    for r in &s.rectangles[..1] {
        for c in r.curves() {
            println!("{:?} {}", c.kind, c.poly);
        }
    }
}
