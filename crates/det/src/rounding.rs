//! How the steps a·b + c of the hand-written transcendentals ([`crate::turns`],
//! [`crate::exponential`]) are rounded.
//!
//! Both ways give the same bits on every machine. A fused multiply-add is
//! one instruction only inside a function compiled for a CPU with FMA
//! (pulp's dispatch); elsewhere `f64::mul_add` is a call to libm's `fma`,
//! correct but slow. So code inside a dispatched kernel (the single
//! evaluation of det A) rounds once per step, and code outside (a segment's
//! set-up, the labels) rounds twice.

/// 1.5·2⁵²: x + this, for |x| < 2⁵¹, is x rounded to the nearest integer
/// (ties to even), because sums of that size have unit spacing; the low
/// mantissa bits of the sum are the integer, two's complement for negative
/// ones, and the sum minus this is the integer as an f64.
pub(crate) const INTEGER_ROUNDER: f64 = 6_755_399_441_055_744.0;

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
