//! The floating-point environment kernels run in.
//!
//! GLSL allows denormals to be flushed, and on x86-64 a denormal operand or result costs a
//! micro-code assist of about a hundred cycles: flushing was worth 3-3.7x on lighting code
//! (see `docs/kernel-abi.md`). So every thread that calls a kernel sets MXCSR's FTZ
//! (flush-to-zero) and DAZ (denormals-are-zero) bits for the duration, and puts the previous
//! value back afterwards so that the caller's own arithmetic is unaffected.

use std::marker::PhantomData;

/// MXCSR bit 15: results that would be denormal are flushed to zero.
#[cfg(target_arch = "x86_64")]
const MXCSR_FTZ: u32 = 1 << 15;
/// MXCSR bit 6: denormal operands are read as zero.
#[cfg(target_arch = "x86_64")]
const MXCSR_DAZ: u32 = 1 << 6;

/// Sets FTZ|DAZ on the current thread while alive and restores the previous MXCSR on drop.
///
/// Not `Send`: MXCSR is per-thread state, so the guard must be dropped on the thread that
/// created it. On targets other than x86-64 it does nothing.
#[must_use = "the mode is restored as soon as the guard is dropped"]
pub struct FtzGuard {
    #[cfg(target_arch = "x86_64")]
    saved: u32,
    _not_send: PhantomData<*const ()>,
}

impl FtzGuard {
    /// Enables flush-to-zero and denormals-are-zero on this thread.
    pub fn new() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            let saved = read_mxcsr();
            write_mxcsr(saved | MXCSR_FTZ | MXCSR_DAZ);
            Self {
                saved,
                _not_send: PhantomData,
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            Self {
                _not_send: PhantomData,
            }
        }
    }
}

impl Default for FtzGuard {
    fn default() -> Self {
        Self::new()
    }
}

impl Drop for FtzGuard {
    fn drop(&mut self) {
        #[cfg(target_arch = "x86_64")]
        write_mxcsr(self.saved);
    }
}

#[cfg(target_arch = "x86_64")]
fn read_mxcsr() -> u32 {
    let mut value: u32 = 0;
    // SAFETY: `stmxcsr` stores the 32-bit MXCSR to the given address, which is a live local.
    unsafe {
        std::arch::asm!("stmxcsr [{}]", in(reg) &mut value, options(nostack, preserves_flags));
    }
    value
}

#[cfg(target_arch = "x86_64")]
fn write_mxcsr(value: u32) {
    // SAFETY: `ldmxcsr` loads MXCSR from a live local; callers only pass values read from
    // MXCSR with the FTZ/DAZ bits changed, so no reserved bit is set (which would fault).
    unsafe {
        std::arch::asm!("ldmxcsr [{}]", in(reg) &value, options(nostack, preserves_flags));
    }
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::*;

    /// The smallest positive normal f32 halved: a denormal, unless FTZ flushes it.
    fn halve_min_positive() -> f32 {
        std::hint::black_box(f32::MIN_POSITIVE) * std::hint::black_box(0.5)
    }

    /// MXCSR without its sticky exception flags (bits 0-5), which any arithmetic may set.
    fn control_bits() -> u32 {
        read_mxcsr() & !0x3f
    }

    #[test]
    fn flushes_inside_and_restores_after() {
        let before = control_bits();
        assert!(halve_min_positive() > 0.0, "denormals are kept by default");
        {
            let _guard = FtzGuard::new();
            assert_eq!(
                read_mxcsr() & (MXCSR_FTZ | MXCSR_DAZ),
                MXCSR_FTZ | MXCSR_DAZ
            );
            assert_eq!(halve_min_positive(), 0.0);
            // DAZ: a denormal input reads as zero.
            let denormal = std::hint::black_box(f32::from_bits(1));
            assert_eq!(std::hint::black_box(denormal * 2.0), 0.0);
        }
        assert_eq!(control_bits(), before);
        assert!(halve_min_positive() > 0.0);
    }

    #[test]
    fn nested_guards_restore_in_order() {
        let before = control_bits();
        let outer = FtzGuard::new();
        let inner = FtzGuard::new();
        drop(inner);
        assert_eq!(halve_min_positive(), 0.0, "the outer guard still holds");
        drop(outer);
        assert_eq!(control_bits(), before);
    }
}
