//! 256-bit versions of the rasterizer's per-block loops, for CPUs with AVX2.
//!
//! Why intrinsics: the baseline build of `block` and `tile` is for x86-64's SSE2, and LLVM
//! does not widen those fixed 8-lane (and 16-lane) loops to 256-bit registers even inside a
//! `#[target_feature(enable = "avx2")]` function; it keeps two 128-bit halves and shuffles
//! between them. Here each 8-lane array is one register.
//!
//! Each function computes exactly what its baseline counterpart does, bit for bit: the same
//! operations in the same order on the same types (f32 adds and multiplies, never a fused
//! multiply-add; `maxps` returns its second operand for NaN, as `f32::max(NaN, 0)` gives 0;
//! integer compares on values below 2^24). The tests run both on the same inputs and compare
//! every lane and every byte written. [`enabled`] is read once per process; callers
//! dispatch on it.

#![cfg(target_arch = "x86_64")]

use std::arch::x86_64::*;

use crate::abi::{Plane, LANES};
use crate::blend::IntBlend;
use crate::pipeline_state::{BlendEquation, BlendFactor, CompareFunc};
use crate::setup::{Edge, PixRect};
use crate::tile::Classes;

/// The variable that, set to `baseline`, keeps this process on the baseline loops: the one
/// `tessera_jit::baseline_forced` reads, so CI's baseline pass covers both crates (this crate
/// does not depend on the JIT).
const FORCE_BASELINE_VAR: &str = "TESSERA_CPU";

/// Whether the AVX2 loops run: the CPU has AVX2 and `TESSERA_CPU=baseline` is not set.
#[inline]
pub(crate) fn enabled() -> bool {
    static ENABLED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *ENABLED.get_or_init(|| {
        std::arch::is_x86_feature_detected!("avx2")
            && !std::env::var(FORCE_BASELINE_VAR).is_ok_and(|v| v == "baseline")
    })
}

/// Lane `l`'s bit, `1 << l`, for turning a bit mask into lane masks.
#[inline]
#[target_feature(enable = "avx2")]
fn lane_masks(bits: u32) -> __m256i {
    let sel = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(bits as i32), sel), sel)
}

/// `c.max(0.0).min(1.0)` of 8 lanes: `maxps` returns its second operand (0) for NaN.
#[inline]
#[target_feature(enable = "avx2")]
fn saturate(c: __m256) -> __m256 {
    _mm256_min_ps(_mm256_max_ps(c, _mm256_setzero_ps()), _mm256_set1_ps(1.0))
}

/// Loads a block: row 0 at `p` in the low half, row 1 at `p + stride` in the high half.
///
/// # Safety
/// Both rows of four words must be readable.
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn load(p: *const u32, stride: usize) -> __m256i {
    // SAFETY: forwarded to the caller; rows may be unaligned.
    unsafe {
        let lo = _mm_loadu_si128(p.cast());
        let hi = _mm_loadu_si128(p.add(stride).cast());
        _mm256_inserti128_si256::<1>(_mm256_castsi128_si256(lo), hi)
    }
}

/// Stores a block laid out as [`load`] reads it.
///
/// # Safety
/// Both rows of four words must be writable and owned by the caller.
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn store(p: *mut u32, stride: usize, v: __m256i) {
    // SAFETY: forwarded to the caller.
    unsafe {
        _mm_storeu_si128(p.cast(), _mm256_castsi256_si128(v));
        _mm_storeu_si128(p.add(stride).cast(), _mm256_extracti128_si256::<1>(v));
    }
}

/// `block::depth_d24(func, write, p, stride, mask, &block::plane(z, fx, fy))` in 8 lanes.
///
/// # Safety
/// As for `block::depth_d24`; the CPU must have AVX2.
#[inline]
#[target_feature(enable = "avx2")]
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
    // block::plane: a + dx * (fx + col) + dy * (fy + row), left to right.
    let xs = _mm256_add_ps(
        _mm256_set1_ps(fx),
        _mm256_setr_ps(0.0, 1.0, 2.0, 3.0, 0.0, 1.0, 2.0, 3.0),
    );
    let ys = _mm256_add_ps(
        _mm256_set1_ps(fy),
        _mm256_setr_ps(0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0),
    );
    let zs = _mm256_add_ps(
        _mm256_add_ps(_mm256_set1_ps(z.a), _mm256_mul_ps(_mm256_set1_ps(z.dx), xs)),
        _mm256_mul_ps(_mm256_set1_ps(z.dy), ys),
    );
    // block::d24: n = trunc(s * 2^24), then n + 1 if f - 1/2 >= s, n - 1 if f + 1/2 < s.
    let s = saturate(zs);
    let big = _mm256_mul_ps(s, _mm256_set1_ps(16_777_216.0));
    let n = _mm256_cvttps_epi32(big);
    let f = _mm256_sub_ps(big, _mm256_cvtepi32_ps(n));
    let up = _mm256_cmp_ps::<_CMP_GE_OQ>(_mm256_sub_ps(f, _mm256_set1_ps(0.5)), s);
    let down = _mm256_cmp_ps::<_CMP_LT_OQ>(_mm256_add_ps(f, _mm256_set1_ps(0.5)), s);
    // Compare masks are -1 where true.
    let zf = _mm256_add_epi32(
        _mm256_sub_epi32(n, _mm256_castps_si256(up)),
        _mm256_castps_si256(down),
    );
    // SAFETY: forwarded to the caller.
    let stored = unsafe { load(p, stride) };
    let ones = _mm256_set1_epi32(-1);
    // Values below 2^24 order the same signed or unsigned.
    let t = match func {
        CompareFunc::Never => _mm256_setzero_si256(),
        CompareFunc::Less => _mm256_cmpgt_epi32(stored, zf),
        CompareFunc::Equal => _mm256_cmpeq_epi32(zf, stored),
        CompareFunc::Lequal => _mm256_xor_si256(_mm256_cmpgt_epi32(zf, stored), ones),
        CompareFunc::Greater => _mm256_cmpgt_epi32(zf, stored),
        CompareFunc::Notequal => _mm256_xor_si256(_mm256_cmpeq_epi32(zf, stored), ones),
        CompareFunc::Gequal => _mm256_xor_si256(_mm256_cmpgt_epi32(stored, zf), ones),
        CompareFunc::Always => ones,
    };
    let pass = mask & _mm256_movemask_ps(_mm256_castsi256_ps(t)) as u32;
    if write && pass != 0 {
        let out = _mm256_blendv_epi8(stored, zf, lane_masks(pass));
        // SAFETY: forwarded to the caller.
        unsafe { store(p, stride, out) };
    }
    pass
}

/// `block::unorm8` of 8 lanes: truncate, plus one when the remainder is at least 1/2.
#[inline]
#[target_feature(enable = "avx2")]
fn unorm8(c: __m256) -> __m256i {
    let v = _mm256_mul_ps(saturate(c), _mm256_set1_ps(255.0));
    let t = _mm256_cvttps_epi32(v);
    let half =
        _mm256_cmp_ps::<_CMP_GE_OQ>(_mm256_sub_ps(v, _mm256_cvtepi32_ps(t)), _mm256_set1_ps(0.5));
    _mm256_sub_epi32(t, _mm256_castps_si256(half))
}

/// `block::rgba8(color)` in 8 lanes.
///
/// # Safety
/// `color` has at least four channels; the CPU must have AVX2.
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn rgba8(color: &[[f32; LANES]]) -> __m256i {
    // Two 128-bit loads, not one of 256: the kernel wrote each channel as two 128-bit halves
    // (Cranelift's widest vectors), and a load spanning two recent stores cannot take its
    // value from the store buffer (a stall of the order of 15 cycles per channel).
    // SAFETY: each channel is 8 f32s; `loadu` has no alignment requirement.
    let ch = |k: usize| {
        let c = color[k].as_ptr();
        unorm8(unsafe { _mm256_loadu2_m128(c.add(4), c) })
    };
    _mm256_or_si256(
        _mm256_or_si256(ch(0), _mm256_slli_epi32::<8>(ch(1))),
        _mm256_or_si256(
            _mm256_slli_epi32::<16>(ch(2)),
            _mm256_slli_epi32::<24>(ch(3)),
        ),
    )
}

/// `trunc(min(1, c) * 255 + 1/2)` of 8 lanes (see `block::rgba8_nearest_row`).
#[inline]
#[target_feature(enable = "avx2")]
fn nearest_255(c: __m256) -> __m256i {
    let v = _mm256_mul_ps(_mm256_min_ps(_mm256_set1_ps(1.0), c), _mm256_set1_ps(255.0));
    _mm256_cvttps_epi32(_mm256_add_ps(v, _mm256_set1_ps(0.5)))
}

/// `block::rgba8_nearest(color)` in 8 lanes: `block::rgba8_nearest_row`'s packs and
/// interleaves, which work within 128-bit halves, so each half is one row.
///
/// # Safety
/// `color` has at least four channels; the CPU must have AVX2.
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn rgba8_nearest(color: &[[f32; LANES]]) -> __m256i {
    // SAFETY: each channel is 8 f32s; two 128-bit loads as in `rgba8`.
    let ch = |k: usize| {
        let c = color[k].as_ptr();
        unsafe { _mm256_loadu2_m128(c.add(4), c) }
    };
    let rb = _mm256_packs_epi32(nearest_255(ch(0)), nearest_255(ch(2)));
    let ga = _mm256_packs_epi32(nearest_255(ch(1)), nearest_255(ch(3)));
    let (rg, ba) = (_mm256_unpacklo_epi16(rb, ga), _mm256_unpackhi_epi16(rb, ga));
    _mm256_packus_epi16(_mm256_unpacklo_epi32(rg, ba), _mm256_unpackhi_epi32(rg, ba))
}

/// `block::store_rgba8(p, stride, color, mask, nearest)` in 8 lanes.
///
/// # Safety
/// As for `block::store_masked`; `color` has at least four channels; the CPU must have AVX2.
#[inline]
#[target_feature(enable = "avx2")]
pub(crate) unsafe fn store_rgba8(
    p: *mut u32,
    stride: usize,
    color: &[[f32; LANES]],
    mask: u32,
    nearest: bool,
) {
    // SAFETY: forwarded to the caller.
    let px = unsafe {
        if nearest {
            rgba8_nearest(color)
        } else {
            rgba8(color)
        }
    };
    let out = if mask == 0xff {
        px
    } else {
        // SAFETY: forwarded to the caller.
        let old = unsafe { load(p, stride) };
        _mm256_blendv_epi8(old, px, lane_masks(mask))
    };
    // SAFETY: forwarded to the caller.
    unsafe { store(p, stride, out) };
}

/// Lane `k` of every pixel is channel `k` of `c`.
#[inline]
#[target_feature(enable = "avx2")]
fn channels(c: &[u16; 4]) -> __m256i {
    let [r, g, b, a] = c.map(|v| v as i16);
    _mm256_setr_epi16(r, g, b, a, r, g, b, a, r, g, b, a, r, g, b, a)
}

/// Each pixel's alpha in all four of its lanes.
#[inline]
#[target_feature(enable = "avx2")]
fn alpha(v: __m256i) -> __m256i {
    _mm256_shufflehi_epi16::<0xff>(_mm256_shufflelo_epi16::<0xff>(v))
}

/// `255 - v` (lanes are at most 255).
#[inline]
#[target_feature(enable = "avx2")]
fn inv(v: __m256i) -> __m256i {
    _mm256_xor_si256(v, _mm256_set1_epi16(255))
}

/// R, G, B from `rgb`, A from `a` (lanes 3 and 7 of each 128-bit half).
#[inline]
#[target_feature(enable = "avx2")]
fn merge(rgb: __m256i, a: __m256i) -> __m256i {
    _mm256_blend_epi16::<0x88>(rgb, a)
}

/// `blend::sse2`'s factor on 256-bit registers.
#[inline]
#[target_feature(enable = "avx2")]
fn factor(f: BlendFactor, s: __m256i, d: __m256i, c: __m256i) -> __m256i {
    use BlendFactor::*;
    match f {
        Zero => _mm256_setzero_si256(),
        One => _mm256_set1_epi16(255),
        SrcColor => s,
        OneMinusSrcColor => inv(s),
        DstColor => d,
        OneMinusDstColor => inv(d),
        SrcAlpha => alpha(s),
        OneMinusSrcAlpha => inv(alpha(s)),
        DstAlpha => alpha(d),
        OneMinusDstAlpha => inv(alpha(d)),
        ConstantColor => c,
        OneMinusConstantColor => inv(c),
        ConstantAlpha => alpha(c),
        OneMinusConstantAlpha => inv(alpha(c)),
        // Lanes are at most 255, so the signed minimum is the unsigned one.
        SrcAlphaSaturate => _mm256_min_epi16(alpha(s), inv(alpha(d))),
    }
}

/// The factors of every lane: `rgb`'s form for R, G, B and `a`'s for A.
#[inline]
#[target_feature(enable = "avx2")]
fn factors(rgb: BlendFactor, a: BlendFactor, s: __m256i, d: __m256i, c: __m256i) -> __m256i {
    if rgb == a && rgb != BlendFactor::SrcAlphaSaturate {
        factor(rgb, s, d, c)
    } else {
        let fa = if a == BlendFactor::SrcAlphaSaturate {
            _mm256_set1_epi16(255)
        } else {
            factor(a, s, d, c)
        };
        merge(factor(rgb, s, d, c), fa)
    }
}

/// `blend::div255` of every lane.
#[inline]
#[target_feature(enable = "avx2")]
fn div255(t: __m256i) -> __m256i {
    let x = _mm256_adds_epu16(t, _mm256_set1_epi16(128));
    _mm256_srli_epi16::<8>(_mm256_adds_epu16(x, _mm256_srli_epi16::<8>(x)))
}

/// Equation `eq` of every lane: exact 16-bit products, saturating sum or difference, one
/// rounded division by 255.
#[inline]
#[target_feature(enable = "avx2")]
fn combine(eq: BlendEquation, s: __m256i, fs: __m256i, d: __m256i, fd: __m256i) -> __m256i {
    let (p, q) = (_mm256_mullo_epi16(s, fs), _mm256_mullo_epi16(d, fd));
    match eq {
        BlendEquation::Add => div255(_mm256_adds_epu16(p, q)),
        BlendEquation::Subtract => div255(_mm256_subs_epu16(p, q)),
        BlendEquation::ReverseSubtract => div255(_mm256_subs_epu16(q, p)),
        BlendEquation::Min => _mm256_min_epi16(s, d),
        BlendEquation::Max => _mm256_max_epi16(s, d),
    }
}

/// `IntBlend::apply` of four pixels widened to 16 bits (two in each 128-bit half).
#[inline]
#[target_feature(enable = "avx2")]
fn blend_pixels(b: &IntBlend, s: __m256i, d: __m256i) -> __m256i {
    let c = channels(&b.color);
    let fs = factors(b.src_rgb, b.src_alpha, s, d, c);
    let fd = factors(b.dst_rgb, b.dst_alpha, s, d, c);
    if b.eq_rgb == b.eq_alpha {
        combine(b.eq_rgb, s, fs, d, fd)
    } else {
        merge(
            combine(b.eq_rgb, s, fs, d, fd),
            combine(b.eq_alpha, s, fs, d, fd),
        )
    }
}

/// `block::blend_masked(p, stride, color, mask, blend)` in 256-bit registers: the
/// conversion of [`rgba8_nearest`], then the block's 32 bytes as two registers of 16-bit
/// lanes (the unpacks and the pack work within 128-bit halves, so pixels return to their
/// places).
///
/// # Safety
/// As for `block::store_masked`; `color` has at least four channels; the CPU must have AVX2.
#[inline]
#[target_feature(enable = "avx2")]
pub(crate) unsafe fn blend_rgba8(
    p: *mut u32,
    stride: usize,
    color: &[[f32; LANES]],
    mask: u32,
    blend: &IntBlend,
) {
    // SAFETY: forwarded to the caller.
    let (src, old) = unsafe { (rgba8_nearest(color), load(p, stride)) };
    let z = _mm256_setzero_si256();
    let lo = blend_pixels(
        blend,
        _mm256_unpacklo_epi8(src, z),
        _mm256_unpacklo_epi8(old, z),
    );
    let hi = blend_pixels(
        blend,
        _mm256_unpackhi_epi8(src, z),
        _mm256_unpackhi_epi8(old, z),
    );
    let px = _mm256_packus_epi16(lo, hi);
    let out = _mm256_blendv_epi8(old, px, lane_masks(mask));
    // SAFETY: forwarded to the caller.
    unsafe { store(p, stride, out) };
}

/// `tile::coverage_4x4`: bit `4 * j + i` is set when pixel `(x + i, y + j)` is inside all
/// three edges (no edge value negative), from 64-bit edge values, four pixels per register.
#[inline]
#[target_feature(enable = "avx2")]
pub(crate) fn coverage_4x4(edges: &[Edge; 3], x: i32, y: i32) -> u32 {
    let mut any_negative = [_mm256_setzero_si256(); 4];
    for e in edges {
        let v = e.at(i64::from(x), i64::from(y));
        let row0 = _mm256_add_epi64(
            _mm256_set1_epi64x(v),
            _mm256_setr_epi64x(0, e.a, 2 * e.a, 3 * e.a),
        );
        for (j, acc) in any_negative.iter_mut().enumerate() {
            let row = _mm256_add_epi64(row0, _mm256_set1_epi64x(e.b * j as i64));
            *acc = _mm256_or_si256(*acc, row);
        }
    }
    let mut negative = 0u32;
    for (j, acc) in any_negative.iter().enumerate() {
        negative |= (_mm256_movemask_pd(_mm256_castsi256_pd(*acc)) as u32) << (4 * j);
    }
    !negative & 0xffff
}

/// `tile::classify_grid`: the reject and per-edge accept tests of the 4x4 grid of
/// `sub`-square blocks at `(x, y)`, four blocks per register.
#[inline]
#[target_feature(enable = "avx2")]
pub(crate) fn classify(
    edges: &[Edge; 3],
    hi: &[i64; 3],
    lo: &[i64; 3],
    x: i32,
    y: i32,
    sub: i32,
    inside: u32,
) -> Classes {
    let last = i64::from(sub - 1);
    let mut c = Classes {
        reject: 0,
        accept: [0; 3],
    };
    for (k, e) in edges.iter().enumerate() {
        if inside & (1 << k) != 0 {
            continue;
        }
        let v = e.at(i64::from(x), i64::from(y));
        let (sa, sb) = (e.a * i64::from(sub), e.b * i64::from(sub));
        let row0 = _mm256_add_epi64(
            _mm256_set1_epi64x(v),
            _mm256_setr_epi64x(0, sa, 2 * sa, 3 * sa),
        );
        let (h, l) = (
            _mm256_set1_epi64x(hi[k] * last),
            _mm256_set1_epi64x(lo[k] * last),
        );
        let mut outside = 0u32;
        for j in 0..4 {
            let row = _mm256_add_epi64(row0, _mm256_set1_epi64x(sb * j as i64));
            let sign = |v| _mm256_movemask_pd(_mm256_castsi256_pd(v)) as u32;
            c.reject |= sign(_mm256_add_epi64(row, h)) << (4 * j);
            outside |= sign(_mm256_add_epi64(row, l)) << (4 * j);
        }
        c.accept[k] = !outside & 0xffff;
    }
    c
}

/// `setup::small_coverage_steps`: bit `8 * j + i` is set when pixel `(b.x0 + i, b.y0 + j)`
/// of a bounding box at most 8 pixels square is inside all three edges; a row of eight
/// pixels is two registers per edge (the edge values are the same integers, `c + a * x +
/// b * y`, stepped by additions).
#[inline]
#[target_feature(enable = "avx2")]
pub(crate) fn small_coverage(edges: &[Edge; 3], b: &PixRect) -> u64 {
    let (w, h) = (b.x1 - b.x0, b.y1 - b.y0);
    let cols = (1u64 << w.clamp(0, 8)) - 1;
    let mut lo = [_mm256_setzero_si256(); 3];
    let mut hi = [_mm256_setzero_si256(); 3];
    let mut step = [_mm256_setzero_si256(); 3];
    for (k, e) in edges.iter().enumerate() {
        let v = _mm256_set1_epi64x(e.at(i64::from(b.x0), i64::from(b.y0)));
        lo[k] = _mm256_add_epi64(v, _mm256_setr_epi64x(0, e.a, 2 * e.a, 3 * e.a));
        hi[k] = _mm256_add_epi64(lo[k], _mm256_set1_epi64x(4 * e.a));
        step[k] = _mm256_set1_epi64x(e.b);
    }
    let sign = |v| _mm256_movemask_pd(_mm256_castsi256_pd(v)) as u64;
    let mut mask = 0u64;
    for j in 0..h.clamp(0, 8) {
        let any_lo = _mm256_or_si256(_mm256_or_si256(lo[0], lo[1]), lo[2]);
        let any_hi = _mm256_or_si256(_mm256_or_si256(hi[0], hi[1]), hi[2]);
        let negative = sign(any_lo) | sign(any_hi) << 4;
        mask |= (!negative & cols) << (8 * j);
        for k in 0..3 {
            lo[k] = _mm256_add_epi64(lo[k], step[k]);
            hi[k] = _mm256_add_epi64(hi[k], step[k]);
        }
    }
    mask
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::block;
    use crate::framebuffer::depth_to_d24;

    /// A small xorshift generator: the tests need many varied inputs, not statistical quality.
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            self.0
        }

        /// Mostly ordinary values in and around [0, 1], sometimes special ones.
        fn f32(&mut self) -> f32 {
            let r = self.next();
            match r % 16 {
                0 => {
                    [f32::NAN, f32::INFINITY, -f32::INFINITY, -0.0, 0.0, 1.0][(r >> 8) as usize % 6]
                }
                1 => f32::from_bits((r >> 16) as u32),
                // Next to a half step of the 8-bit conversion.
                2 => (((r >> 20) % 256) as f32 + 0.5) / 255.0,
                _ => (r >> 11) as f32 / (1u64 << 53) as f32 * 1.5 - 0.25,
            }
        }
    }

    const FUNCS: [CompareFunc; 8] = [
        CompareFunc::Never,
        CompareFunc::Less,
        CompareFunc::Equal,
        CompareFunc::Lequal,
        CompareFunc::Greater,
        CompareFunc::Notequal,
        CompareFunc::Gequal,
        CompareFunc::Always,
    ];

    /// Both builds of the depth step, on random planes, stored depths (half of them equal to
    /// the incoming value, so that `EQUAL` and the boundaries of the others are hit), masks,
    /// functions and write flags: the same passing lanes and the same buffer, exactly.
    #[test]
    fn depth_plane_d24_equals_the_baseline() {
        if !enabled() {
            eprintln!("no AVX2 (or TESSERA_CPU=baseline): nothing to compare");
            return;
        }
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        for _ in 0..200_000 {
            let z = Plane {
                a: rng.f32(),
                dx: rng.f32() * 1e-2,
                dy: rng.f32() * 1e-2,
            };
            let (fx, fy) = (
                (rng.next() % 4096) as f32 - 64.0,
                (rng.next() % 4096) as f32,
            );
            let want_z = block::plane(&z, fx, fy);
            // Two rows of four inside rows of six, so that stray writes show.
            let buf: Vec<u32> = (0..12usize)
                .map(|i| {
                    let l = (i / 6) * 4 + (i % 6).saturating_sub(1).min(3);
                    match rng.next() % 3 {
                        0 => depth_to_d24(want_z[l]),
                        1 => depth_to_d24(want_z[l]).wrapping_add(1) & 0xff_ffff,
                        _ => (rng.next() as u32) & 0xff_ffff,
                    }
                })
                .collect();
            let func = FUNCS[(rng.next() % 8) as usize];
            let write = rng.next() & 1 == 0;
            let mask = (rng.next() % 256) as u32;
            let (mut a, mut b) = (buf.clone(), buf.clone());
            let got =
                unsafe { depth_plane_d24(func, write, a.as_mut_ptr().add(1), 6, mask, &z, fx, fy) };
            let want =
                unsafe { block::depth_d24(func, write, b.as_mut_ptr().add(1), 6, mask, &want_z) };
            assert_eq!(got, want, "{func:?} {z:?} at ({fx}, {fy})");
            assert_eq!(a, b, "{func:?} {z:?} at ({fx}, {fy})");
        }
    }

    /// Both builds of the colour conversions (exact and `integer_color`'s) and store, on
    /// random colours (with NaN, infinities and values next to every half step) and masks:
    /// the same bytes.
    #[test]
    fn store_rgba8_equals_the_baseline() {
        if !enabled() {
            eprintln!("no AVX2 (or TESSERA_CPU=baseline): nothing to compare");
            return;
        }
        let mut rng = Rng(0x2545_f491_4f6c_dd1d);
        for _ in 0..200_000 {
            let color: [[f32; LANES]; 4] =
                std::array::from_fn(|_| std::array::from_fn(|_| rng.f32()));
            let mask = match rng.next() % 4 {
                0 => 0xff,
                _ => (rng.next() % 256) as u32,
            };
            let buf: Vec<u32> = (0..12).map(|_| rng.next() as u32).collect();
            let nearest = rng.next() & 1 == 0;
            let (mut a, mut b) = (buf.clone(), buf);
            unsafe { store_rgba8(a.as_mut_ptr().add(1), 6, &color, mask, nearest) };
            let px = if nearest {
                block::rgba8_nearest(&color)
            } else {
                block::rgba8(&color)
            };
            unsafe { block::store_masked(b.as_mut_ptr().add(1), 6, &px, mask) };
            assert_eq!(a, b, "{color:?} mask {mask:#x} nearest {nearest}");
        }
    }

    /// Both builds of the unorm8 blend, on random states (every factor and equation, RGB
    /// and alpha chosen apart), colours, destinations and masks: the same bytes.
    #[test]
    fn blend_rgba8_equals_the_baseline() {
        use crate::pipeline_state::BlendState;
        if !enabled() {
            eprintln!("no AVX2 (or TESSERA_CPU=baseline): nothing to compare");
            return;
        }
        use BlendEquation as E;
        use BlendFactor as F;
        let factors = [
            F::Zero,
            F::One,
            F::SrcColor,
            F::OneMinusSrcColor,
            F::DstColor,
            F::OneMinusDstColor,
            F::SrcAlpha,
            F::OneMinusSrcAlpha,
            F::DstAlpha,
            F::OneMinusDstAlpha,
            F::ConstantColor,
            F::OneMinusConstantColor,
            F::ConstantAlpha,
            F::OneMinusConstantAlpha,
            F::SrcAlphaSaturate,
        ];
        let equations = [E::Add, E::Subtract, E::ReverseSubtract, E::Min, E::Max];
        let mut rng = Rng(0x6c07_8965_d5b1_3a2f);
        for _ in 0..200_000 {
            let mut pick = |n: usize| (rng.next() % n as u64) as usize;
            let b = BlendState {
                src_rgb: factors[pick(15)],
                dst_rgb: factors[pick(15)],
                src_alpha: factors[pick(15)],
                dst_alpha: factors[pick(15)],
                eq_rgb: equations[pick(5)],
                eq_alpha: equations[pick(5)],
                color: [0.0; 4],
            };
            let constant: [f32; 4] = std::array::from_fn(|_| rng.f32());
            let ib = IntBlend::new(&b, &constant.map(crate::framebuffer::saturate));
            let color: [[f32; LANES]; 4] =
                std::array::from_fn(|_| std::array::from_fn(|_| rng.f32()));
            let mask = match rng.next() % 4 {
                0 => 0xff,
                _ => (rng.next() % 256) as u32,
            };
            let buf: Vec<u32> = (0..12).map(|_| rng.next() as u32).collect();
            let (mut a, mut c) = (buf.clone(), buf);
            unsafe { blend_rgba8(a.as_mut_ptr().add(1), 6, &color, mask, &ib) };
            unsafe { block::blend_masked(c.as_mut_ptr().add(1), 6, &color, mask, &ib) };
            assert_eq!(a, c, "{ib:?} {color:?} mask {mask:#x}");
        }
    }

    /// Both builds of the 4x4 coverage, of the small triangles' coverage (every box size up to
    /// 8x8) and of the block classification, on random edges
    /// (large and small coefficients, edge values near zero so that both signs occur in one
    /// block, every subset of edges already known inside).
    #[test]
    fn coverage_and_classify_equal_the_baseline() {
        if !enabled() {
            eprintln!("no AVX2 (or TESSERA_CPU=baseline): nothing to compare");
            return;
        }
        let mut rng = Rng(0x1234_5678_9abc_def1);
        let coef = |rng: &mut Rng| {
            let bits = 1 + rng.next() % 24;
            (rng.next() % (1 << bits)) as i64 - (1 << (bits - 1))
        };
        // Boxes with some pixels in and some out, which the inputs must produce in numbers.
        let mut partial = 0u32;
        for _ in 0..200_000 {
            let (x, y) = ((rng.next() % 8192) as i32 - 16, (rng.next() % 8192) as i32);
            let edges: [Edge; 3] = std::array::from_fn(|_| {
                let (a, b) = (coef(&mut rng), coef(&mut rng));
                let near = coef(&mut rng) % 64;
                Edge {
                    a,
                    b,
                    c: near - a * i64::from(x) - b * i64::from(y) - a - b,
                }
            });
            let want = crate::tile::coverage_4x4(&edges, x, y);
            assert_eq!(
                unsafe { coverage_4x4(&edges, x, y) },
                want,
                "{edges:?} at ({x}, {y})"
            );
            let hi = edges.map(|e| e.a.max(0) + e.b.max(0));
            let lo = edges.map(|e| e.a.min(0) + e.b.min(0));
            let sub = [4, 16][(rng.next() % 2) as usize];
            let inside = (rng.next() % 8) as u32;
            let bbox = PixRect {
                x0: x,
                y0: y,
                x1: x + 1 + (rng.next() % 8) as i32,
                y1: y + 1 + (rng.next() % 8) as i32,
            };
            let want = crate::setup::small_coverage_steps(&edges, &bbox);
            let full = (0..bbox.y1 - bbox.y0).fold(0u64, |m, j| {
                m | ((1u64 << (bbox.x1 - bbox.x0)) - 1) << (8 * j)
            });
            partial += u32::from(want != 0 && want != full);
            assert_eq!(
                unsafe { small_coverage(&edges, &bbox) },
                want,
                "{edges:?} {bbox:?}"
            );
            let want = crate::tile::classify_grid(&edges, &hi, &lo, x, y, sub, inside);
            let got = unsafe { classify(&edges, &hi, &lo, x, y, sub, inside) };
            assert_eq!(
                (got.reject, got.accept),
                (want.reject, want.accept),
                "{edges:?}"
            );
        }
        assert!(partial > 20_000, "only {partial} partial boxes");
    }
}
