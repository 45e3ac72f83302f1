//! The filtered exact sign against exact evaluation: a random straight-line program over
//! hostile rationals (near 2⁵³ and 2⁶³, tiny and huge powers of two, cancellations such as
//! `x − x` and `(a + b)·c − (a·c + b·c)`) is decided by `ExactKernel`; its answer, and every
//! answer its f64 filters give, must be the sign of the exact rational evaluation.
#![no_main]

use libfuzzer_sys::fuzz_target;
use num_rational::BigRational;
use twopalm::algebra::{Bounded, ExactKernel, Interval, Kernel, Predicate, Rat, Scalar, Sign};
use twopalm_fuzz::Bytes;

/// One instruction of a stack machine; the value left on top is the predicate's sign.
#[derive(Debug)]
enum Op {
    Input(usize),
    Int(i64),
    Add,
    Sub,
    Mul,
    Neg,
    Dup,
    Swap,
}

struct Program {
    inputs: Vec<Rat>,
    ops: Vec<Op>,
}

impl Predicate for Program {
    type Output = Sign;
    fn eval<S: Scalar>(&self) -> Option<Sign> {
        let mut stack: Vec<S> = Vec::new();
        for op in &self.ops {
            match op {
                Op::Input(i) => stack.push(S::from_rat(&self.inputs[*i])),
                Op::Int(k) => stack.push(S::from_i64(*k)),
                Op::Neg | Op::Dup if stack.is_empty() => {}
                Op::Neg => {
                    let a = stack.pop().unwrap();
                    stack.push(-a);
                }
                Op::Dup => stack.push(stack.last().unwrap().clone()),
                _ if stack.len() < 2 => {}
                Op::Swap => {
                    let n = stack.len();
                    stack.swap(n - 1, n - 2);
                }
                Op::Add | Op::Sub | Op::Mul => {
                    let b = stack.pop().unwrap();
                    let a = stack.pop().unwrap();
                    stack.push(match op {
                        Op::Add => a + b,
                        Op::Sub => a - b,
                        _ => a * b,
                    });
                }
            }
        }
        match stack.pop() {
            Some(top) => top.sign(),
            None => Some(Sign::Zero),
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(data);
    let inputs: Vec<Rat> = (0..1 + b.u8() % 6)
        .map(|_| Rat::new(b.hostile_rational()))
        .collect();
    let mut ops = Vec::new();
    // Few multiplications, so the exact numbers stay small enough to be quick.
    let mut muls = 0;
    while !b.is_empty() && ops.len() < 40 {
        let op = match b.u8() % 9 {
            0 | 1 => Op::Input(b.u8() as usize % inputs.len()),
            2 => Op::Int(b.small(1 << 20)),
            3 => Op::Add,
            4 => Op::Sub,
            5 if muls < 8 => {
                muls += 1;
                Op::Mul
            }
            5 | 6 => Op::Neg,
            7 => Op::Dup,
            _ => Op::Swap,
        };
        ops.push(op);
    }
    let p = Program { inputs, ops };
    let exact = p.eval::<BigRational>().expect("exact signs are decided");
    assert_eq!(ExactKernel::decide(&p), exact, "{:?}", p.ops);
    if let Some(s) = p.eval::<Bounded>() {
        assert_eq!(s, exact, "the error-bounded f64 pass: {:?}", p.ops);
    }
    if let Some(s) = p.eval::<Interval>() {
        assert_eq!(s, exact, "the interval pass: {:?}", p.ops);
    }
});
