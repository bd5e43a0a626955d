//! What the CPU running this can do, for the hot loops compiled twice (portable and AVX).
//!
//! The step of a simulation, the centreline projection, the power sweep of the transmission
//! report and the steady solve run a copy compiled with `target_feature(enable = "avx")` where
//! the CPU has AVX: their row-by-row loops then take four values per instruction instead of two.
//! AVX without FMA rounds every operation as SSE2 does, so both copies give the same bits. The
//! free functions among them are written with `avx_dispatch!`; the step, a method that checks
//! a flag it keeps, dispatches by hand in the same way.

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

/// Defines `fn NAME(args) -> R` that runs `BODY(args)` compiled for AVX (as `AVX_NAME`, a
/// `target_feature(enable = "avx")` copy) where the CPU has it ([`has_avx`]), and as it is
/// otherwise. `BODY` is `#[inline(always)]`, so each copy compiles the whole body for its target:
///
/// ```ignore
/// avx_dispatch! {
///     /// Docs of the dispatching function.
///     pub fn solve / solve_avx => solve_portable(x: f64, y: &[f64]) -> f64;
/// }
/// ```
macro_rules! avx_dispatch {
    (
        $(#[$attr:meta])*
        $vis:vis fn $name:ident / $avx:ident => $body:ident ($($arg:ident : $ty:ty),* $(,)?) -> $ret:ty;
    ) => {
        $(#[$attr])*
        $vis fn $name($($arg: $ty),*) -> $ret {
            #[cfg(target_arch = "x86_64")]
            if $crate::cpu::has_avx() {
                // SAFETY: the CPU reported AVX.
                return unsafe { $avx($($arg),*) };
            }
            $body($($arg),*)
        }

        #[doc = concat!("[`", stringify!($name), "`] compiled for AVX; the caller checks that the CPU has it.")]
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx")]
        fn $avx($($arg: $ty),*) -> $ret {
            $body($($arg),*)
        }
    };
}
pub(crate) use avx_dispatch;
