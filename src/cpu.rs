//! What the CPU running this can do, for the hot loops compiled twice (portable and AVX).
//!
//! The step of a simulation, the centreline projection and the power sweep of the transmission
//! report run a copy compiled with `target_feature(enable = "avx")` where the CPU has AVX: their
//! row-by-row loops then take four values per instruction instead of two. AVX without FMA rounds every operation as SSE2 does,
//! so both copies give the same bits.

/// Whether the CPU has AVX (always false off x86-64). The standard library caches the answer,
/// so a call costs a load and a test.
#[inline]
pub fn has_avx() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}
