use std::time::Instant;
use twopalm::search::{check_plan, plan, PlanOptions};
use twopalm::task::Task;
fn main() {
    for f in std::env::args().skip(1) {
        let task = Task::load(f.as_ref()).unwrap();
        let t = Instant::now();
        let r = plan(&task, &PlanOptions::default());
        println!("{f}: {:?}", t.elapsed());
        match r {
            Ok(p) => {
                println!("{:?}", p.stats);
                for s in &p.steps {
                    println!("  {s}");
                }
                println!("check: {:?}", check_plan(&task, &p));
            }
            Err(e) => println!("error: {e}"),
        }
    }
}
