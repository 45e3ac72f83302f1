//! Oracle test: on 10,000 random rational configurations of the paper's block and pentagon, the
//! exact equilibrium and sliding labels agree with an independent check (tests/common/oracle.rs,
//! shared with the `classify` fuzz target).

mod common;
#[path = "common/oracle.rs"]
mod oracle;

use num_traits::Zero;
use oracle::{check_case, q, Q};
use twopalm::mechanics::ContactKind;
use twopalm::task::Task;

fn run(task_path: &str, seed: u64, count: usize) -> (usize, usize) {
    let task = Task::load(task_path.as_ref()).unwrap();
    let mut rng = common::Rng(seed);
    let (mut equilibria, mut slides) = (0, 0);
    for case in 0..count {
        let s = rng.rational(3, 997);
        let t1 = rng.rational(4, 997);
        let t2 = rng.rational(4, 997);
        let want = check_case(&task, &s, &t1, &t2, &format!("{task_path} case {case}"));
        equilibria += usize::from(want.equilibrium);
        slides += usize::from(want.sliding != 0);
    }
    (equilibria, slides)
}

#[test]
fn block_labels_match_the_oracle() {
    let (eq, sl) = run("fixtures/figure3.json", 0x5EED_0003, 5000);
    println!("figure 3 block: 5000 configurations, {eq} in equilibrium, {sl} with a sliding mode");
    // The sample must exercise both outcomes, or the agreement means little.
    assert!(
        eq > 200 && eq < 4800 && sl > 100,
        "{eq} equilibria, {sl} sliding"
    );
}

#[test]
fn pentagon_labels_match_the_oracle() {
    let (eq, sl) = run("fixtures/figure4.json", 0x5EED_0004, 5000);
    println!(
        "figure 4 pentagon: 5000 configurations, {eq} in equilibrium, {sl} with a sliding mode"
    );
    assert!(
        eq > 200 && eq < 4800 && sl > 100,
        "{eq} equilibria, {sl} sliding"
    );
}

#[test]
fn line_contacts_match_the_oracle() {
    // Palms flush on the block's edges at θ = 0: horizontal and vertical palms, and one palm
    // flush while the other touches a vertex.
    let task = Task::load("fixtures/figure3.json".as_ref()).unwrap();
    for (t1, t2) in [(q(1, 1), q(0, 1)), (q(1, 1), q(1, 2)), (q(1, 3), q(-1, 1))] {
        let want = check_case(&task, &Q::zero(), &t1, &t2, "line contact");
        assert!(want
            .contacts
            .iter()
            .any(|c| matches!(c, ContactKind::Edge(_))));
    }
}
