//! Runtime dispatch to code compiled for a wider instruction set than the target's baseline:
//! the one module of the core allowed `unsafe` (the crate denies it everywhere else), for
//! the single call into a `#[target_feature]` function once the CPU is known to have it, and
//! for the cache hint of [`prefetch`].
//!
//! **Bit-identical by construction.** [`Isa::run`] compiles the caller's [`Kernel`] (inlined
//! into the feature function) for AVX2 or AVX-512F but enables no FMA, so the compiler may use wider
//! registers and no other roundings: each multiply and each add is the same IEEE operation
//! in the same order as in the baseline build. Callers still test both builds against each
//! other ([`Isa::Baseline`] can always be forced).

#![allow(unsafe_code)]

/// The instruction sets a hot loop is compiled for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Isa {
    /// The target's baseline (SSE2 on x86-64).
    Baseline,
    /// x86-64 with AVX2, where the CPU has it.
    Avx2,
    /// x86-64 with AVX-512F (and AVX2), where the CPU has it.
    Avx512,
}

impl Isa {
    /// The widest set this CPU runs.
    pub fn detect() -> Isa {
        Isa::ALL
            .into_iter()
            .rev()
            .find(|isa| isa.available())
            .unwrap_or(Isa::Baseline)
    }

    /// Every set, narrowest first.
    pub const ALL: [Isa; 3] = [Isa::Baseline, Isa::Avx2, Isa::Avx512];

    /// Whether this CPU runs code compiled for `self`.
    pub fn available(self) -> bool {
        match self {
            Isa::Baseline => true,
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => {
                std::arch::is_x86_feature_detected!("avx2")
                    && std::arch::is_x86_feature_detected!("avx512f")
            }
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// Runs `kernel` compiled for `self` (for [`Isa::Baseline`] where the CPU lacks
    /// `self`'s features). Its [`Kernel::run`] must be `#[inline(always)]`, and so must what
    /// it calls, to be compiled into the feature function rather than called from it.
    #[inline(always)]
    pub fn run<K: Kernel>(self, kernel: K) -> K::Output {
        match self {
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 if self.available() => {
                // SAFETY: `with_avx2` only requires the CPU to have AVX2, checked just above.
                unsafe { with_avx2(kernel) }
            }
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 if self.available() => {
                // SAFETY: `with_avx512` only requires AVX2 and AVX-512F, checked just above.
                unsafe { with_avx512(kernel) }
            }
            _ => kernel.run(),
        }
    }
}

/// A hot loop with its inputs, to be compiled for several instruction sets ([`Isa::run`]).
pub trait Kernel {
    /// What it returns.
    type Output;
    /// The loop; implementations are `#[inline(always)]`.
    fn run(self) -> Self::Output;
}

/// `kernel.run()` compiled with AVX2 enabled.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn with_avx2<K: Kernel>(kernel: K) -> K::Output {
    kernel.run()
}

/// `kernel.run()` compiled with AVX2 and AVX-512F enabled.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,avx512f")]
unsafe fn with_avx512<K: Kernel>(kernel: K) -> K::Output {
    kernel.run()
}

/// Asks the CPU to bring `value`'s bytes into the cache, for a read soon: a hint that changes
/// no value (nothing is loaded into a register, and a prefetch never faults). The scanline
/// engines visit a line's triangles in index order, scattered over a list that outgrows the
/// caches on dense scenes, and ask for the triangle a few places ahead
/// ([`crate::engine::scanline::bands::prefetching`]). Elsewhere than on x86-64 it does
/// nothing.
#[inline(always)]
pub fn prefetch<T>(value: &T) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        let start = (value as *const T).cast::<i8>();
        let len = std::mem::size_of::<T>();
        let mut offset = 0;
        while offset < len {
            // SAFETY: `_mm_prefetch` needs SSE, part of the x86-64 baseline; the address is
            // inside `value`, which the reference keeps alive, and a prefetch reads nothing
            // into the program and cannot fault.
            unsafe { _mm_prefetch::<_MM_HINT_T0>(start.wrapping_add(offset)) };
            offset += 64;
        }
        // The last byte, whose cache line the steps of 64 miss when `value` is not aligned
        // to one.
        if len > 0 {
            // SAFETY: as above.
            unsafe { _mm_prefetch::<_MM_HINT_T0>(start.wrapping_add(len - 1)) };
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = value;
}
