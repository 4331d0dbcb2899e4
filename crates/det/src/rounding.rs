//! How the steps a·b + c of the hand-written transcendentals ([`crate::turns`],
//! [`crate::exponential`]) are rounded.
//!
//! Both ways give the same bits on every machine. A fused multiply-add is
//! one instruction only inside a function compiled for a CPU with FMA
//! (pulp's dispatch); elsewhere `f64::mul_add` is a call to libm's `fma`,
//! correct but slow. So code inside a dispatched kernel (the single
//! evaluation of det A) rounds once per step, and code outside (a segment's
//! set-up, the labels) rounds twice.

/// The rounding of one step a·b + c.
pub(crate) trait Rounding {
    /// a·b + c.
    fn mul_add(a: f64, b: f64, c: f64) -> f64;
}

/// The product rounded, then the sum: two instructions on every CPU.
pub(crate) struct Separate;

impl Rounding for Separate {
    #[inline(always)]
    fn mul_add(a: f64, b: f64, c: f64) -> f64 {
        a * b + c
    }
}

/// One rounding (a fused multiply-add): one instruction where inlined into
/// a function compiled with FMA, a libm call elsewhere.
pub(crate) struct Fused;

impl Rounding for Fused {
    #[inline(always)]
    fn mul_add(a: f64, b: f64, c: f64) -> f64 {
        a.mul_add(b, c)
    }
}
