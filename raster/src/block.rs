//! Whole-block operations on a 4x2 block (the kernel's 8 lanes): plane evaluation, the
//! 24-bit depth conversion and test, and the RGBA8 conversion and store.
//!
//! Why a module of its own: these run once per block of every primitive, and written as
//! fixed 8-lane loops without lane-dependent branches LLVM turns each into a handful of SSE2
//! instructions (baseline x86-64). Each function computes
//! exactly what its scalar reference does (`Plane::at`, `depth_to_d24`, `unorm8`); the tests
//! compare them lane by lane, exhaustively where the input space allows. None of them uses
//! a fused multiply-add, so results do not depend on the CPU.
//!
//! Memory layout: a block is two rows of four pixels; row 0 at `p`, row 1 at `p + stride`.
//!
//! Two builds of the per-block steps: [`depth_plane_d24`], [`store_rgba8`] and [`blend_rgba8`]
//! (the `integer_color` knob's conversion and unorm8 blend) run either the
//! 8-lane loops here (baseline x86-64: two SSE2 halves per array) or their 256-bit AVX2
//! versions in `crate::avx2`, written with intrinsics (LLVM does not widen these loops to
//! 256 bits by itself), which compute the same bits; `avx2`'s tests compare the two.

use crate::abi::{Plane, LANES};
use crate::blend::IntBlend;
use crate::pipeline_state::CompareFunc;

/// Lane `l`'s column offset in the block.
const COL: [f32; LANES] = [0.0, 1.0, 2.0, 3.0, 0.0, 1.0, 2.0, 3.0];
/// Lane `l`'s row offset in the block.
const ROW: [f32; LANES] = [0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0];

/// `plane` at the 8 lanes of the block whose lane 0 is `(fx, fy)` pixels from the plane's
/// reference pixel: lane `l` is exactly `plane.at(fx + (l & 3), fy + (l >> 2))` (the offsets
/// are small integers, so adding them to `fx`, `fy` is exact).
#[inline(always)]
pub(crate) fn plane(p: &Plane, fx: f32, fy: f32) -> [f32; LANES] {
    let mut out = [0.0; LANES];
    for l in 0..LANES {
        out[l] = p.a + p.dx * (fx + COL[l]) + p.dy * (fy + ROW[l]);
    }
    out
}

/// `c` clamped to [0, 1] with NaN mapped to 0, as `framebuffer::saturate`.
#[inline(always)]
#[allow(clippy::manual_clamp)]
fn saturate(c: f32) -> f32 {
    c.max(0.0).min(1.0)
}

/// GL's 24-bit depth conversion `round(clamp(z) * (2^24 - 1))` of 8 lanes, equal to
/// `framebuffer::depth_to_d24` lane by lane but in f32 only.
///
/// With `s = clamp(z)`, `Z = s * 2^24` is exact, `n = trunc(Z)` and `f = Z - n` too, and the
/// product wanted is `Z - s = n + (f - s)` with `f - s` in (-1, 1): it rounds to `n + 1` when
/// `f - s >= 1/2`, to `n - 1` when `f - s < -1/2` and to `n` otherwise. `f - 1/2` and
/// `f + 1/2` are exact (for `Z >= 1`, `f` is a multiple of 2^-23 below 1; for `Z < 1` the
/// tests are decided by sign alone), so both comparisons are exact.
#[inline(always)]
pub(crate) fn d24(z: &[f32; LANES]) -> [u32; LANES] {
    let mut out = [0u32; LANES];
    for l in 0..LANES {
        let s = saturate(z[l]);
        let big = s * 16_777_216.0;
        // SAFETY: `big` is in [0, 2^24], which i32 holds (NaN became 0 in `saturate`).
        let n: i32 = unsafe { big.to_int_unchecked() };
        let f = big - n as f32;
        let up = i32::from(f - 0.5 >= s);
        let down = i32::from(f + 0.5 < s);
        out[l] = (n + up - down) as u32;
    }
    out
}

/// GL's RGBA8 conversion `round(clamp(c) * 255)` of 8 lanes, equal to
/// `framebuffer::unorm8`: truncate, then add one when the (exact) remainder is at least 1/2.
#[inline(always)]
fn unorm8(c: &[f32; LANES]) -> [u32; LANES] {
    let mut out = [0u32; LANES];
    for l in 0..LANES {
        let v = saturate(c[l]) * 255.0;
        // SAFETY: `v` is in [0, 255].
        let t: i32 = unsafe { v.to_int_unchecked() };
        out[l] = (t + i32::from(v - t as f32 >= 0.5)) as u32;
    }
    out
}

/// The 8 pixels of a colour output (`color[k][l]` = channel `k` of lane `l`) as RGBA8 words
/// in memory order (R in the lowest byte on little-endian targets, as `[u8; 4]` stores it).
#[inline(always)]
pub(crate) fn rgba8(color: &[[f32; LANES]]) -> [u32; LANES] {
    let (r, g, b, a) = (
        unorm8(&color[0]),
        unorm8(&color[1]),
        unorm8(&color[2]),
        unorm8(&color[3]),
    );
    let mut out = [0u32; LANES];
    for l in 0..LANES {
        out[l] = u32::to_le(r[l] | g[l] << 8 | b[l] << 16 | a[l] << 24);
    }
    out
}

/// The `integer_color` conversion of a block: `trunc(clamp(c) * 255 + 1/2)` with the
/// product and the sum in f32. It differs from [`rgba8`] (which truncates and compares the
/// exact remainder) only where the product lies less than half an ulp below `k + 1/2` and
/// the sum rounds up to `k + 1`: one more, in a window of one ulp per step. It is cheaper
/// because the rounding is two instructions and the saturating packs are the clamp.
#[inline(always)]
pub(crate) fn rgba8_nearest(color: &[[f32; LANES]]) -> [u32; LANES] {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::*;
        let mut out = [0u32; LANES];
        for row in 0..2 {
            // SAFETY: each channel is 8 f32s, each row of `out` four words; x86-64 has SSE2.
            unsafe {
                let ch = |k: usize| _mm_loadu_ps(color[k].as_ptr().add(4 * row));
                let px = rgba8_nearest_row(ch(0), ch(1), ch(2), ch(3));
                _mm_storeu_si128(out.as_mut_ptr().add(4 * row).cast(), px);
            }
        }
        out
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let ch = |k: usize| color[k].map(|c| (saturate(c) * 255.0 + 0.5) as u32);
        let (r, g, b, a) = (ch(0), ch(1), ch(2), ch(3));
        std::array::from_fn(|l| u32::to_le(r[l] | g[l] << 8 | b[l] << 16 | a[l] << 24))
    }
}

/// `trunc(min(1, c) * 255 + 1/2)` of one channel of four pixels, as 32-bit integers
/// (negative values stay negative; NaN and values beyond i32 become `i32::MIN`; the
/// saturating packs turn both into 0; `min(1, NaN)` is NaN because `minps` returns its
/// second operand for NaN).
#[cfg(target_arch = "x86_64")]
#[inline]
#[target_feature(enable = "sse2")]
fn nearest_255(c: std::arch::x86_64::__m128) -> std::arch::x86_64::__m128i {
    use std::arch::x86_64::*;
    let v = _mm_mul_ps(_mm_min_ps(_mm_set1_ps(1.0), c), _mm_set1_ps(255.0));
    _mm_cvttps_epi32(_mm_add_ps(v, _mm_set1_ps(0.5)))
}

/// Four pixels' channels as RGBA8 words by [`rgba8_nearest`]'s conversion: the signed
/// and unsigned saturating packs clamp to [0, 255], two interleaves put each pixel's
/// channels together.
#[cfg(target_arch = "x86_64")]
#[inline]
#[target_feature(enable = "sse2")]
pub(crate) fn rgba8_nearest_row(
    r: std::arch::x86_64::__m128,
    g: std::arch::x86_64::__m128,
    b: std::arch::x86_64::__m128,
    a: std::arch::x86_64::__m128,
) -> std::arch::x86_64::__m128i {
    use std::arch::x86_64::*;
    let rb = _mm_packs_epi32(nearest_255(r), nearest_255(b));
    let ga = _mm_packs_epi32(nearest_255(g), nearest_255(a));
    // r0 g0 r1 g1 r2 g2 r3 g3 and b0 a0 b1 a1 b2 a2 b3 a3, then pixels 0-1 and 2-3.
    let (rg, ba) = (_mm_unpacklo_epi16(rb, ga), _mm_unpackhi_epi16(rb, ga));
    _mm_packus_epi16(_mm_unpacklo_epi32(rg, ba), _mm_unpackhi_epi32(rg, ba))
}

/// Lane masks: all ones where bit `l` of `mask` is set.
#[inline(always)]
fn lanes(mask: u32) -> [u32; LANES] {
    let mut out = [0u32; LANES];
    for (l, o) in out.iter_mut().enumerate() {
        *o = 0u32.wrapping_sub((mask >> l) & 1);
    }
    out
}

/// Bit `l` set where `f(a[l], b[l])`.
#[inline(always)]
fn bits(a: &[i32; LANES], b: &[i32; LANES], f: impl Fn(i32, i32) -> bool) -> u32 {
    let mut m = 0;
    for l in 0..LANES {
        m |= u32::from(f(a[l], b[l])) << l;
    }
    m
}

/// Loads a block of 32-bit pixels.
///
/// # Safety
/// Both rows of four words at `p` and `p + stride` must be readable.
#[inline(always)]
unsafe fn load(p: *const u32, stride: usize) -> [u32; LANES] {
    // SAFETY: forwarded to the caller; rows may be unaligned (RGBA8 buffers are byte arrays).
    let (lo, hi) = unsafe {
        (
            std::ptr::read_unaligned(p.cast::<[u32; 4]>()),
            std::ptr::read_unaligned(p.add(stride).cast::<[u32; 4]>()),
        )
    };
    [lo[0], lo[1], lo[2], lo[3], hi[0], hi[1], hi[2], hi[3]]
}

/// Stores a block of 32-bit pixels.
///
/// # Safety
/// Both rows of four words at `p` and `p + stride` must be writable and owned by the caller.
#[inline(always)]
unsafe fn store(p: *mut u32, stride: usize, v: &[u32; LANES]) {
    // SAFETY: forwarded to the caller.
    unsafe {
        std::ptr::write_unaligned(p.cast::<[u32; 4]>(), [v[0], v[1], v[2], v[3]]);
        std::ptr::write_unaligned(p.add(stride).cast::<[u32; 4]>(), [v[4], v[5], v[6], v[7]]);
    }
}

/// The depth test of the lanes in `mask` against a 24-bit buffer block at `p`, writing the
/// passing lanes when `write`. Returns the lanes that pass.
///
/// # Safety
/// The block (rows at `p` and `p + stride`, four pixels each) must lie inside the buffer and
/// belong to the calling tile task.
#[inline(always)]
pub(crate) unsafe fn depth_d24(
    func: CompareFunc,
    write: bool,
    p: *mut u32,
    stride: usize,
    mask: u32,
    z: &[f32; LANES],
) -> u32 {
    let zf = d24(z);
    // SAFETY: forwarded to the caller.
    let stored = unsafe { load(p, stride) };
    // Stored and incoming values are below 2^24, so signed comparisons (which SSE2 has)
    // order them as unsigned ones would.
    let (a, b) = (zf.map(|v| v as i32), stored.map(|v| v as i32));
    let pass = mask
        & match func {
            CompareFunc::Never => 0,
            CompareFunc::Less => bits(&a, &b, |a, b| a < b),
            CompareFunc::Equal => bits(&a, &b, |a, b| a == b),
            CompareFunc::Lequal => bits(&a, &b, |a, b| a <= b),
            CompareFunc::Greater => bits(&a, &b, |a, b| a > b),
            CompareFunc::Notequal => bits(&a, &b, |a, b| a != b),
            CompareFunc::Gequal => bits(&a, &b, |a, b| a >= b),
            CompareFunc::Always => 0xff,
        };
    if write && pass != 0 {
        let m = lanes(pass);
        let mut out = [0u32; LANES];
        for l in 0..LANES {
            out[l] = (zf[l] & m[l]) | (stored[l] & !m[l]);
        }
        // SAFETY: forwarded to the caller.
        unsafe { store(p, stride, &out) };
    }
    pass
}

/// Stores the lanes in `mask` of an RGBA8 block (from [`rgba8`]) at `p`; a full mask is two
/// plain row stores, otherwise the block is merged with what is there.
///
/// # Safety
/// As for [`depth_d24`], for the colour buffer.
#[inline(always)]
pub(crate) unsafe fn store_masked(p: *mut u32, stride: usize, px: &[u32; LANES], mask: u32) {
    if mask == 0xff {
        // SAFETY: forwarded to the caller.
        unsafe { store(p, stride, px) };
        return;
    }
    // SAFETY: forwarded to the caller.
    let old = unsafe { load(p, stride) };
    // SAFETY: forwarded to the caller.
    unsafe { store(p, stride, &select(mask, px, &old)) };
}

/// `new` in the lanes of `mask`, `old` in the others.
#[inline(always)]
fn select(mask: u32, new: &[u32; LANES], old: &[u32; LANES]) -> [u32; LANES] {
    let m = lanes(mask);
    std::array::from_fn(|l| (new[l] & m[l]) | (old[l] & !m[l]))
}

/// [`rgba8_nearest`] of `color` blended over the block at `p` in unorm8 by `blend`
/// ([`IntBlend::apply`]); the lanes in `mask` are stored, the others keep what is there.
///
/// # Safety
/// As for [`store_masked`].
#[inline(always)]
pub(crate) unsafe fn blend_masked(
    p: *mut u32,
    stride: usize,
    color: &[[f32; LANES]],
    mask: u32,
    blend: &IntBlend,
) {
    // SAFETY: forwarded to the caller.
    let old = unsafe { load(p, stride) };
    let px = blend_block(blend, &rgba8_nearest(color), &old);
    // SAFETY: forwarded to the caller.
    unsafe { store(p, stride, &select(mask, &px, &old)) };
}

/// [`IntBlend::apply`] in SSE2 on x86-64 (the same bytes), one row at a time.
#[inline(always)]
fn blend_block(blend: &IntBlend, src: &[u32; LANES], dst: &[u32; LANES]) -> [u32; LANES] {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::*;
        let mut out = [0u32; LANES];
        for row in 0..2 {
            // SAFETY: each row is four words of the arrays.
            unsafe {
                let s = _mm_loadu_si128(src.as_ptr().add(4 * row).cast());
                let d = _mm_loadu_si128(dst.as_ptr().add(4 * row).cast());
                let px = crate::blend::sse2::blend(blend, s, d);
                _mm_storeu_si128(out.as_mut_ptr().add(4 * row).cast(), px);
            }
        }
        out
    }
    #[cfg(not(target_arch = "x86_64"))]
    blend.apply(src, dst)
}

/// [`blend_masked`] on the widest build this CPU runs.
///
/// # Safety
/// As for [`store_masked`].
#[inline]
pub(crate) unsafe fn blend_rgba8(
    p: *mut u32,
    stride: usize,
    color: &[[f32; LANES]],
    mask: u32,
    blend: &IntBlend,
) {
    #[cfg(target_arch = "x86_64")]
    if crate::avx2::enabled() {
        // SAFETY: `enabled` checked that the CPU has AVX2; the rest is the caller's contract.
        return unsafe { crate::avx2::blend_rgba8(p, stride, color, mask, blend) };
    }
    // SAFETY: forwarded to the caller.
    unsafe { blend_masked(p, stride, color, mask, blend) }
}

/// [`depth_d24`] of the block's depth from `z` at `(fx, fy)` (see [`plane`]), on the widest
/// build this CPU runs.
///
/// # Safety
/// As for [`depth_d24`].
#[inline]
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn depth_plane_d24(
    func: CompareFunc,
    write: bool,
    p: *mut u32,
    stride: usize,
    mask: u32,
    z: &Plane,
    fx: f32,
    fy: f32,
) -> u32 {
    #[cfg(target_arch = "x86_64")]
    if crate::avx2::enabled() {
        // SAFETY: `enabled` checked that the CPU has AVX2; the rest is the caller's contract.
        return unsafe { crate::avx2::depth_plane_d24(func, write, p, stride, mask, z, fx, fy) };
    }
    // SAFETY: forwarded to the caller.
    unsafe { depth_d24(func, write, p, stride, mask, &plane(z, fx, fy)) }
}

/// [`rgba8`] of `color` (or [`rgba8_nearest`] when `nearest`, the `integer_color`
/// knob), stored by [`store_masked`], on the widest build this CPU runs.
///
/// # Safety
/// As for [`store_masked`].
#[inline]
pub(crate) unsafe fn store_rgba8(
    p: *mut u32,
    stride: usize,
    color: &[[f32; LANES]],
    mask: u32,
    nearest: bool,
) {
    #[cfg(target_arch = "x86_64")]
    if crate::avx2::enabled() {
        // SAFETY: `enabled` checked that the CPU has AVX2; the rest is the caller's contract.
        return unsafe { crate::avx2::store_rgba8(p, stride, color, mask, nearest) };
    }
    let px = if nearest {
        rgba8_nearest(color)
    } else {
        rgba8(color)
    };
    // SAFETY: forwarded to the caller.
    unsafe { store_masked(p, stride, &px, mask) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::framebuffer::{depth_to_d24, unorm8 as unorm8_ref};

    /// Every f32 from 0 to 1 (about 1.07e9 values), eight at a time, plus values outside
    /// [0, 1], infinities and NaN.
    #[test]
    fn d24_equals_the_reference_for_every_depth() {
        let one = 1.0f32.to_bits();
        let mut bits = 0u32;
        while bits <= one {
            let z: [f32; LANES] =
                std::array::from_fn(|l| f32::from_bits((bits + l as u32).min(one)));
            let got = d24(&z);
            for l in 0..LANES {
                if got[l] != depth_to_d24(z[l]) {
                    panic!("{} -> {} (want {})", z[l], got[l], depth_to_d24(z[l]));
                }
            }
            bits += LANES as u32;
        }
        let odd = [
            -0.0,
            -1e-30,
            -2.0,
            1.0000001,
            3e38,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
        ];
        let got = d24(&odd);
        for l in 0..LANES {
            assert_eq!(got[l], depth_to_d24(odd[l]), "{}", odd[l]);
        }
    }

    #[test]
    fn rgba8_equals_the_reference_near_every_half_step() {
        let mut values = vec![f32::NAN, f32::INFINITY, -f32::INFINITY, -0.0, -1.0, 2.0];
        for k in 0..=255u32 {
            for ulps in -3i32..=3 {
                let half = (k as f32 + 0.5) / 255.0;
                values.push(f32::from_bits((half.to_bits() as i32 + ulps) as u32));
                values.push(k as f32 / 255.0);
            }
        }
        for chunk in values.chunks(LANES) {
            let mut c = [[0.0f32; LANES]; 4];
            for (l, &v) in chunk.iter().enumerate() {
                c[0][l] = v;
                c[1][l] = 1.0 - v;
                c[2][l] = v * 0.5;
                c[3][l] = -v;
            }
            let got = rgba8(&c);
            for l in 0..chunk.len() {
                let want = [c[0][l], c[1][l], c[2][l], c[3][l]].map(unorm8_ref);
                assert_eq!(got[l].to_le_bytes(), want, "{:?}", c.map(|ch| ch[l]));
            }
        }
    }

    /// `integer_color`'s conversion: `trunc(clamp(c) * 255 + 1/2)` in f32, near every half
    /// step and every step and at 0, 1, beyond them, the infinities and NaN; it equals GL's
    /// conversion except where the f32 sum rounded up past an exact value below `k + 1/2`.
    #[test]
    fn rgba8_nearest_rounds_half_up_in_f32_and_clamps() {
        let mut values = vec![
            f32::NAN,
            f32::INFINITY,
            -f32::INFINITY,
            -0.0,
            -1.0,
            2.0,
            3e38,
        ];
        for k in 0..=255u32 {
            for ulps in -3i32..=3 {
                let half = (k as f32 + 0.5) / 255.0;
                values.push(f32::from_bits((half.to_bits() as i32 + ulps) as u32));
                values.push(f32::from_bits(
                    ((k as f32 / 255.0).to_bits() as i32 + ulps) as u32,
                ));
            }
        }
        let mut up = 0;
        for chunk in values.chunks(LANES) {
            let mut c = [[0.0f32; LANES]; 4];
            for (l, &v) in chunk.iter().enumerate() {
                c[0][l] = v;
                c[1][l] = 1.0 - v;
                c[2][l] = v * 0.5;
                c[3][l] = -v;
            }
            let got = rgba8_nearest(&c);
            for l in 0..chunk.len() {
                for (k, ch) in c.iter().enumerate() {
                    let v = ch[l];
                    let product = if v.is_nan() {
                        0.0
                    } else {
                        v.clamp(0.0, 1.0) * 255.0
                    };
                    let byte = got[l].to_le_bytes()[k];
                    assert_eq!(byte, (product + 0.5).floor() as u8, "{v}");
                    let gl = unorm8_ref(v);
                    if byte != gl {
                        // The exact sum is below the step the f32 sum reached.
                        assert_eq!(byte, gl + 1, "{v}");
                        assert!(f64::from(product) + 0.5 < f64::from(byte), "{v}");
                        up += 1;
                    }
                }
            }
        }
        assert!(up > 0, "no input where the f32 sum rounds up");
    }

    #[test]
    fn plane_equals_plane_at() {
        let p = Plane {
            a: 0.3,
            dx: 1.7e-3,
            dy: -2.9e-2,
        };
        for (fx, fy) in [(0.0, 0.0), (4.0, 2.0), (8188.0, 8190.0), (-12.0, 3.0)] {
            let got = plane(&p, fx, fy);
            for (l, g) in got.iter().enumerate() {
                let want = p.at(fx + (l & 3) as f32, fy + (l >> 2) as f32);
                assert_eq!(g.to_bits(), want.to_bits());
            }
        }
    }

    #[test]
    fn depth_test_follows_each_function_and_writes_only_passing_lanes() {
        type Reference = fn(u32, u32) -> bool;
        let funcs: [(CompareFunc, Reference); 8] = [
            (CompareFunc::Never, |_, _| false),
            (CompareFunc::Less, |a, b| a < b),
            (CompareFunc::Equal, |a, b| a == b),
            (CompareFunc::Lequal, |a, b| a <= b),
            (CompareFunc::Greater, |a, b| a > b),
            (CompareFunc::Notequal, |a, b| a != b),
            (CompareFunc::Gequal, |a, b| a >= b),
            (CompareFunc::Always, |_, _| true),
        ];
        let z = [0.0, 0.25, 0.5, 0.75, 1.0, 0.5, 0.3, 0.9];
        // Three rows of six pixels; the block is at column 1 of rows 0 and 1.
        let stored: Vec<u32> = (0..18).map(|i| depth_to_d24(i as f32 / 17.0)).collect();
        for (func, reference) in funcs {
            for write in [false, true] {
                for mask in [0xff, 0b1010_0110, 0] {
                    let mut buf = stored.clone();
                    let pass =
                        unsafe { depth_d24(func, write, buf.as_mut_ptr().add(1), 6, mask, &z) };
                    for (l, &zl) in z.iter().enumerate().take(LANES) {
                        let i = (l >> 2) * 6 + 1 + (l & 3);
                        let want = mask & (1 << l) != 0 && reference(depth_to_d24(zl), stored[i]);
                        assert_eq!(pass & (1 << l) != 0, want, "{func:?} lane {l}");
                        let new = if want && write {
                            depth_to_d24(zl)
                        } else {
                            stored[i]
                        };
                        assert_eq!(buf[i], new, "{func:?} lane {l}");
                    }
                    let outside = [0, 5, 6, 11, 12, 13, 14, 15, 16, 17];
                    assert!(outside.iter().all(|&i| buf[i] == stored[i]));
                }
            }
        }
    }

    /// The unorm8 blend stores exactly the covered lanes, each as the full block's result,
    /// and leaves the others (and the pixels around the block) as they were.
    #[test]
    fn masked_blend_touches_only_covered_lanes() {
        use crate::pipeline_state::{BlendFactor, BlendState};
        let b = BlendState {
            src_rgb: BlendFactor::SrcAlpha,
            dst_rgb: BlendFactor::OneMinusSrcAlpha,
            ..BlendState::default()
        };
        let ib = IntBlend::new(&b, &[0.0; 4]);
        let color: [[f32; LANES]; 4] =
            std::array::from_fn(|k| std::array::from_fn(|l| (k * 8 + l) as f32 / 40.0));
        let old: Vec<u32> = (0..12).map(|i| 0x8040_2010u32.rotate_left(i)).collect();
        let mut full = old.clone();
        unsafe { blend_masked(full.as_mut_ptr().add(1), 6, &color, 0xff, &ib) };
        for mask in [0x81, 0x3c, 0] {
            let mut buf = old.clone();
            unsafe { blend_masked(buf.as_mut_ptr().add(1), 6, &color, mask, &ib) };
            for (i, &v) in buf.iter().enumerate() {
                let lane = match (i / 6, i % 6) {
                    (r @ 0..=1, c @ 1..=4) => Some(r * 4 + c - 1),
                    _ => None,
                };
                let want = match lane {
                    Some(l) if mask & (1 << l) != 0 => full[i],
                    _ => old[i],
                };
                assert_eq!(v, want, "mask {mask:#x} index {i}");
            }
        }
        assert_ne!(full, old);
    }

    #[test]
    fn masked_store_touches_only_covered_lanes() {
        let px: [u32; LANES] = std::array::from_fn(|l| 0x1000 + l as u32);
        for mask in [0xff, 0x81, 0x3c, 0] {
            let mut buf = vec![7u32; 12];
            unsafe { store_masked(buf.as_mut_ptr().add(1), 5, &px, mask) };
            for (i, &v) in buf.iter().enumerate() {
                let lane = match (i / 5, i % 5) {
                    (r @ 0..=1, c @ 1..=4) => Some(r * 4 + c - 1),
                    _ => None,
                };
                let want = match lane {
                    Some(l) if mask & (1 << l) != 0 => px[l],
                    _ => 7,
                };
                assert_eq!(v, want, "mask {mask:#x} index {i}");
            }
        }
    }
}
