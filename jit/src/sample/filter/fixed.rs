//! Texture filtering of unorm8 textures in 8-bit fixed point (the `fixed_filter` knob), the
//! way llvmpipe filters 8-bit textures: each weight is quantised to 8 fraction bits, each lerp
//! runs on 8-bit values in 16-bit integer lanes and rounds its result back to 8 bits, and the
//! filtered value becomes a float once, at the end (`k / 255`). No texel is converted to float.
//!
//! # Arithmetic
//! Along an axis wrapped with REPEAT or CLAMP_TO_EDGE, the texel-space coordinate less 1/2 is
//! rounded to a multiple of 1/256 texel; its integer part picks the two texels, its 8
//! fraction bits are the weight `w` in [0, 255] ([`axis8`], as llvmpipe does). Elsewhere
//! (MIRRORED_REPEAT, and the mip weight) GL's float weight `a` in [0, 1) becomes
//! `w = floor(256 a + 1/2)` in [0, 256] (256 picks the second texel whole). Either way the
//! weight is within 1/512 of the exact one. A lerp of bytes `p`, `q` is
//! `(p (256 - w) + q w + 128) >> 8`, which is in [0, 255]; in 16-bit lanes it is computed as
//! `((p << 8) + (q - p) w + 128) >> 8` with wrapping arithmetic, exact because the true sum is
//! in [0, 65408]. Bilinear filtering lerps the two rows along s, then the results along t;
//! the `*_MIPMAP_LINEAR` filters lerp the two levels' results with the mip weight quantised
//! the same way. NEAREST texels and the level selection are GL's (the float path's).
//!
//! # Error bound (in units of 1/255, against the float filter at the same coordinates)
//! Quantising a weight moves it by at most 1/512, which moves a lerp of values at most 255
//! apart by at most 255/512 < 0.5; each rounding adds at most 0.5. (Rounding the coordinate
//! instead may pick the neighbouring texel pair, but the bilinear interpolant is continuous
//! and has slopes of at most 255 per texel, so a move of 1/512 texel costs the same 255/512.) Along s: two row lerps,
//! each within 0.5 + 255/512 of the exact row value; along t: a convex combination of them
//! (no larger error), plus 255/512 for the t weight, plus 0.5 for the rounding:
//! **bilinear <= 1 + 2 * 255/512 ~ 1.996 / 255** (below the `fast` tier's 2/255).
//! A mip lerp of two such results adds 255/512 + 0.5: **trilinear <= 1.5 + 3 * 255/512 ~
//! 2.994 / 255**. NEAREST filtering without a mip lerp is exact.
//! `tests::fixed_filter_error_bound` and `tests::fixed_filter_mipmaps_and_paths` measure the
//! errors against the float filter on random textures and coordinates (maxima 1.40 and 1.55).

use std::arch::x86_64::*;

use super::super::{BoundTexture, Image, TexelData};
use super::{axis, lane_lambda, pick_levels, Axis2, LevelPick, SamplerState, Wrap, UNORM8};
use tessera_glsl::interp::LodInput;
use tessera_glsl::ir::TexDim;

/// A float weight in [0, 1) (MIRRORED_REPEAT's, the mip lerp's) quantised to 8 fraction
/// bits, `floor(256 a + 1/2)` in [0, 256].
#[inline(always)]
fn weight8(a: f32) -> u32 {
    (a * 256.0 + 0.5) as u32
}

/// `(p (256 - w) + q w + 128) >> 8`: the lerp of two bytes with an 8-bit weight, rounded.
#[inline(always)]
fn lerp8(p: u32, q: u32, w: u32) -> u32 {
    (p * (256 - w) + q * w + 128) >> 8
}

/// [`lerp8`] per channel of two RGBA8 texels.
fn lerp8x4(p: [u8; 4], q: [u8; 4], w: u32) -> [u8; 4] {
    [0, 1, 2, 3].map(|k| lerp8(p[k] as u32, q[k] as u32, w) as u8)
}

/// Whether [`sample_lane8`] serves a texture with wrap mode `w` along an axis: every mode
/// whose texel indices stay inside the level (the border colour is not an 8-bit texel).
pub(super) fn wrap_ok(w: Wrap) -> bool {
    matches!(w, Wrap::Repeat | Wrap::ClampToEdge | Wrap::MirroredRepeat)
}

/// Whether the fixed-point paths serve a texture whose largest level is `base`: a side of
/// at most 2^15 texels keeps the 24.8 coordinates below 2^23 (exact in f32, and in `i32`
/// range), and at most 2^30 texels keep the gathers' `i32` indices in range. (The engine's
/// textures are at most 4096 wide.)
pub(super) fn size_ok(base: &Image) -> bool {
    const SIDE: u32 = 1 << 15;
    base.width <= SIDE && base.height <= SIDE && base.width as u64 * base.height as u64 <= 1 << 30
}

/// [`lerp8x4`] along s of the rows `(t00, t10)` and `(t01, t11)`, then along t: one lane's
/// bilinear lerps in SSE2, both rows' 8 channels in one register of 16-bit lanes (the same
/// integer arithmetic, so the same bytes).
#[inline]
fn bilerp8x4([t00, t10, t01, t11]: [[u8; 4]; 4], wx: u32, wy: u32) -> [u8; 4] {
    // SAFETY: SSE2 is part of x86-64, the only target of this crate.
    unsafe {
        let zero = _mm_setzero_si128();
        let pair = |a: [u8; 4], b: [u8; 4]| {
            let v = _mm_cvtsi64_si128(
                (u32::from_le_bytes(a) as u64 | (u32::from_le_bytes(b) as u64) << 32) as i64,
            );
            _mm_unpacklo_epi8(v, zero)
        };
        let lerp = |p: __m128i, q: __m128i, w: u32| {
            let t = _mm_add_epi16(
                _mm_slli_epi16::<8>(p),
                _mm_mullo_epi16(_mm_sub_epi16(q, p), _mm_set1_epi16(w as i16)),
            );
            _mm_srli_epi16::<8>(_mm_add_epi16(t, _mm_set1_epi16(128)))
        };
        // Rows 0 and 1 side by side, lerped along s at once.
        let rows = lerp(pair(t00, t01), pair(t10, t11), wx);
        let v = lerp(rows, _mm_srli_si128::<8>(rows), wy);
        (_mm_cvtsi128_si32(_mm_packus_epi16(v, v)) as u32).to_le_bytes()
    }
}

/// One level of a 2D RGBA8 texture at normalised coordinates (s, t), NEAREST or LINEAR, in
/// fixed point; the wrap modes must pass [`wrap_ok`].
pub(super) fn filter_level8(
    img: &Image,
    texels: &[[u8; 4]],
    st: &SamplerState,
    s: f32,
    t: f32,
    linear: bool,
) -> [u8; 4] {
    // REPEAT and CLAMP_TO_EDGE in fixed point (`axis8`, what the 8-lane paths compute);
    // MIRRORED_REPEAT and NEAREST through GL's `axis`, whose weight is then quantised.
    let lin = |c: f32, n: u32, wrap: Wrap| match Axis2::of(wrap).filter(|_| linear) {
        Some(a) => {
            let (i0, i1, w) = axis8(c, n, a);
            (i0 as i64, i1 as i64, w)
        }
        None => {
            let (i0, i1, a) = axis(c, n, wrap, linear, true);
            (i0, i1, weight8(a))
        }
    };
    let (x0, x1, wx) = lin(s, img.width, st.wrap[0]);
    let (y0, y1, wy) = lin(t, img.height, st.wrap[1]);
    let w = img.width as usize;
    // `wrap_ok` modes give indices inside the level; 0s rather than a panic if not.
    let fetch = |x: i64, y: i64| {
        texels
            .get(y as usize * w + x as usize)
            .copied()
            .unwrap_or([0; 4])
    };
    if !linear {
        return fetch(x0, y0);
    }
    bilerp8x4(
        [fetch(x0, y0), fetch(x1, y0), fetch(x0, y1), fetch(x1, y1)],
        wx,
        wy,
    )
}

/// One lane of a 2D RGBA8 texture in fixed point, any filter: GL's level of detail and level
/// selection (the float path's), then [`filter_level8`] per level and the mip lerp in fixed
/// point. The texture must be complete, RGBA8, with wrap modes passing [`wrap_ok`].
pub(super) fn sample_lane8(bt: &BoundTexture, c: [f32; 3], lod: LodInput) -> [f32; 4] {
    let st = &bt.state;
    let levels = bt.texture.levels();
    let level = |l: usize| -> (&Image, &[[u8; 4]]) {
        let img = &levels[l.min(levels.len() - 1)];
        match &img.data {
            TexelData::Rgba8(t) => (img, t.as_slice()),
            // `path` sends only RGBA8 textures here, and all levels share the format.
            _ => (img, &[]),
        }
    };
    let lam = lane_lambda(bt, TexDim::D2, c, lod);
    let one = |l: usize, linear: bool| {
        let (img, t) = level(l);
        filter_level8(img, t, st, c[0], c[1], linear)
    };
    let v = match pick_levels(bt, lam) {
        LevelPick::One { level, linear } => one(level, linear),
        LevelPick::Two { lo, hi, f, linear } => {
            lerp8x4(one(lo, linear), one(hi, linear), weight8(f))
        }
    };
    v.map(|k| UNORM8[k as usize])
}

/// The texel columns `(x0, x1)` and the 8-bit weight of `x1` of a LINEAR lookup along one
/// axis of `n` texels at normalised coordinate `s`, in fixed point as llvmpipe computes them:
/// the texel-space coordinate less 1/2 in units of 1/256 texel, rounded to an integer, whose
/// integer part picks the texels and whose low 8 bits are the weight (in [0, 255]). REPEAT
/// first drops the integer part of `s` exactly (GL 2.1 section 3.8.7), CLAMP_TO_EDGE clamps
/// to the centres of the edge texels; a NaN coordinate (or REPEAT of an infinite one) reads
/// some pair inside the level (GL leaves the result undefined). The rounding moves the sample point by at most 1/512 texel,
/// which moves the result as much as quantising the weight does (the module's bound).
/// Every step is one f32 operation the AVX2 path ([`axis8_avx2`]) repeats in the same order.
#[inline(always)]
fn axis8(s: f32, n: u32, wrap: Axis2) -> (u32, u32, u32) {
    let nf = n as f32;
    let u = match wrap {
        Axis2::Repeat => (s - super::floor(s)) * (nf * 256.0) - 128.0,
        Axis2::ClampToEdge => (s * nf).max(0.5).min(nf - 0.5) * 256.0 - 128.0,
    };
    // f32::max keeps -128 for NaN, as `maxps` does with -128 second; `cvtss2si` rounds to
    // nearest even as `cvtps2dq` does (`f32::round_ties_even` is a libm call on baseline
    // x86-64).
    // SAFETY: SSE is part of x86-64, the only target of this crate.
    let iu = unsafe { _mm_cvtss_si32(_mm_set_ss(u.max(-128.0))) };
    let (i0, w) = (iu >> 8, (iu & 255) as u32);
    match wrap {
        Axis2::Repeat => {
            let x0 = if i0 < 0 { n - 1 } else { i0 as u32 };
            let x1 = if i0 + 1 == n as i32 {
                0
            } else {
                (i0 + 1) as u32
            };
            (x0, x1, w)
        }
        Axis2::ClampToEdge => (i0 as u32, (i0 as u32 + 1).min(n - 1), w),
    }
}

/// Bilinear lookup of a 2D RGBA8 level with REPEAT or CLAMP_TO_EDGE wrapping in fixed point,
/// for the lanes set in `lanes` (the others keep their values in `out`): what
/// [`sample_lane8`] gives for LINEAR filtering of that level, bit for bit, with four lanes'
/// channels (16 values) in two 128-bit registers of 16-bit lanes.
pub(super) fn bilinear8_fixed(
    img: &Image,
    texels: &[[u8; 4]],
    wrap: (Axis2, Axis2),
    st: (&[f32; 8], &[f32; 8]),
    lanes: u32,
    out: &mut [[f32; 8]; 4],
) {
    let (ws, wt) = wrap;
    let width = img.width as usize;
    let get = |x: u32, y: u32| {
        texels
            .get(y as usize * width + x as usize)
            .map_or(0, |t| u32::from_le_bytes(*t))
    };
    let (mut taps, mut wx, mut wy) = ([[0u32; 8]; 4], [0i32; 8], [0i32; 8]);
    for l in 0..8 {
        let (x0, x1, a) = axis8(st.0[l], img.width, ws);
        let (y0, y1, b) = axis8(st.1[l], img.height, wt);
        (taps[0][l], taps[1][l], taps[2][l], taps[3][l]) =
            (get(x0, y0), get(x1, y0), get(x0, y1), get(x1, y1));
        (wx[l], wy[l]) = (a as i32, b as i32);
    }
    let mut res = [[0.0f32; 8]; 4];
    // SAFETY: SSE2 is part of x86-64, the only target of this crate; every load and store is
    // an unaligned access of 4 lanes inside the 8-lane arrays named (`h` is 0 or 4).
    unsafe {
        let zero = _mm_setzero_si128();
        let round = _mm_set1_epi16(128);
        let lerp = |p: __m128i, q: __m128i, w: __m128i| {
            let t = _mm_add_epi16(
                _mm_slli_epi16::<8>(p),
                _mm_mullo_epi16(_mm_sub_epi16(q, p), w),
            );
            _mm_srli_epi16::<8>(_mm_add_epi16(t, round))
        };
        // Each 32-bit weight w as the 16-bit pair (w, w), then each pair twice: lanes
        // (0, 1) and (2, 3) of the four, four channels each, as the texels unpack.
        let spread = |w: __m128i| {
            let w = _mm_or_si128(w, _mm_slli_epi32::<16>(w));
            (_mm_unpacklo_epi32(w, w), _mm_unpackhi_epi32(w, w))
        };
        let byte = _mm_set1_epi32(0xff);
        let scale = _mm_set1_ps(255.0);
        for h in [0, 4] {
            let load = |a: &[u32; 8]| _mm_loadu_si128(a.as_ptr().add(h).cast());
            let [t00, t10, t01, t11] = [0, 1, 2, 3].map(|k| load(&taps[k]));
            let (wx_lo, wx_hi) = spread(_mm_loadu_si128(wx.as_ptr().add(h).cast()));
            let (wy_lo, wy_hi) = spread(_mm_loadu_si128(wy.as_ptr().add(h).cast()));
            let bilerp = |[p00, p10, p01, p11]: [__m128i; 4], wx: __m128i, wy: __m128i| {
                lerp(lerp(p00, p10, wx), lerp(p01, p11, wx), wy)
            };
            let taps = [t00, t10, t01, t11];
            let lo = bilerp(taps.map(|t| _mm_unpacklo_epi8(t, zero)), wx_lo, wy_lo);
            let hi = bilerp(taps.map(|t| _mm_unpackhi_epi8(t, zero)), wx_hi, wy_hi);
            let v = _mm_packus_epi16(lo, hi);
            for (k, r) in res.iter_mut().enumerate() {
                let ch = match k {
                    0 => v,
                    1 => _mm_srli_epi32::<8>(v),
                    2 => _mm_srli_epi32::<16>(v),
                    _ => _mm_srli_epi32::<24>(v),
                };
                // A correctly rounded k / 255: exactly UNORM8[k].
                let f = _mm_div_ps(_mm_cvtepi32_ps(_mm_and_si128(ch, byte)), scale);
                _mm_storeu_ps(r.as_mut_ptr().add(h), f);
            }
        }
    }
    for l in (0..8).filter(|&l| lanes & (1 << l) != 0) {
        for k in 0..4 {
            out[k][l] = res[k][l];
        }
    }
}

/// [`bilinear8_fixed`] with the 8 lanes in 256-bit registers and the same arithmetic, so the
/// same bits. The texel fetch is most of the cost, so a row's two texels come in one 64-bit
/// gather when they are adjacent in memory ([`pair_weights`]); otherwise (a lane on REPEAT's
/// seam, a level 1 texel wide) each of the four taps is a 32-bit gather of 8 texels.
///
/// # Safety
/// The CPU must have AVX2, and `texels` must hold `img.width * img.height` texels (the texel
/// coordinates [`Axis2::linear8`] returns are inside the level, so every gathered index is).
#[target_feature(enable = "avx2")]
pub(super) unsafe fn bilinear8_fixed_avx2(
    img: &Image,
    texels: &[[u8; 4]],
    (ws, wt): (Axis2, Axis2),
    (s, t): (&[f32; 8], &[f32; 8]),
    lanes: u32,
    out: &mut [[f32; 8]; 4],
) {
    // SAFETY: AVX2 is present (the caller's contract); the loads are unaligned accesses of
    // exactly 8 lanes inside the arrays named; every 32-bit gather reads texel
    // `y * width + x` with x and y inside the level (`axis8_avx2`), every 64-bit one texels
    // `y * width + x` and the next with x <= width - 2, so all below `texels.len()`.
    unsafe {
        let (c0, c1, wx) = axis8_avx2(_mm256_loadu_ps(s.as_ptr()), img.width, ws);
        let (y0, y1, wy) = axis8_avx2(_mm256_loadu_ps(t.as_ptr()), img.height, wt);
        let width = _mm256_set1_epi32(img.width as i32);
        let (r0, r1) = (_mm256_mullo_epi32(y0, width), _mm256_mullo_epi32(y1, width));
        let base = texels.as_ptr().cast::<i32>();
        let v = match pair_weights(c0, c1, wx, img.width) {
            Some((pair, wx)) => bilerp_pairs(base.cast::<i64>(), (r0, r1), pair, (wx, wy)),
            None => {
                let gather = |r: __m256i, c: __m256i| {
                    _mm256_i32gather_epi32::<4>(base, _mm256_add_epi32(r, c))
                };
                let taps = [
                    gather(r0, c0),
                    gather(r0, c1),
                    gather(r1, c0),
                    gather(r1, c1),
                ];
                bilerp_taps(taps, (wx, wy))
            }
        };
        store_lanes(v, lanes, out);
    }
}

/// Converts 8 lanes of RGBA8 (one per 32-bit lane) to floats (`k / 255`, correctly rounded,
/// so exactly [`UNORM8`]) and stores the lanes set in `lanes` into `out`, channel-planar.
/// A whole block is stored directly; a partial one through a scalar loop, because a blend
/// with the old values followed by a store becomes `vmaskmovps`, which AMD's Zen cores run
/// microcoded (tens of cycles per store: half of the lookup's time, measured).
#[target_feature(enable = "avx2")]
fn store_lanes(v: __m256i, lanes: u32, out: &mut [[f32; 8]; 4]) {
    let byte = _mm256_set1_epi32(0xff);
    let scale = _mm256_set1_ps(255.0);
    let mut res = [[0.0f32; 8]; 4];
    let all = lanes & 0xff == 0xff;
    for (k, r) in res.iter_mut().enumerate() {
        let ch = _mm256_srlv_epi32(v, _mm256_set1_epi32(8 * k as i32));
        let f = _mm256_div_ps(_mm256_cvtepi32_ps(_mm256_and_si256(ch, byte)), scale);
        let dst = if all { &mut out[k] } else { r };
        // SAFETY: an unaligned store of 8 floats into an array of 8.
        unsafe { _mm256_storeu_ps(dst.as_mut_ptr(), f) };
    }
    if !all {
        for l in (0..8).filter(|&l| lanes & (1 << l) != 0) {
            for k in 0..4 {
                out[k][l] = res[k][l];
            }
        }
    }
}

/// [`axis8`] for 8 lanes: the same f32 operations in the same order (no FMA; `floor` is
/// exact either way), the texel columns and weights as 32-bit integers.
#[target_feature(enable = "avx2")]
fn axis8_avx2(s: __m256, n: u32, wrap: Axis2) -> (__m256i, __m256i, __m256i) {
    let nf = n as f32;
    let f = _mm256_set1_ps;
    let u = match wrap {
        Axis2::Repeat => _mm256_sub_ps(
            _mm256_mul_ps(_mm256_sub_ps(s, _mm256_floor_ps(s)), f(nf * 256.0)),
            f(128.0),
        ),
        Axis2::ClampToEdge => {
            let c = _mm256_min_ps(_mm256_max_ps(_mm256_mul_ps(s, f(nf)), f(0.5)), f(nf - 0.5));
            _mm256_sub_ps(_mm256_mul_ps(c, f(256.0)), f(128.0))
        }
    };
    // Rounds to nearest even, as `round_ties_even` (Rust keeps MXCSR at its default).
    let iu = _mm256_cvtps_epi32(_mm256_max_ps(u, f(-128.0)));
    let i0 = _mm256_srai_epi32::<8>(iu);
    let w = _mm256_and_si256(iu, _mm256_set1_epi32(255));
    let last = _mm256_set1_epi32(n as i32 - 1);
    let next = _mm256_add_epi32(i0, _mm256_set1_epi32(1));
    match wrap {
        Axis2::Repeat => {
            // i0 is -1 or in [0, n - 1]: its sign picks the last column.
            let x0 = _mm256_blendv_epi8(i0, last, _mm256_srai_epi32::<31>(i0));
            let x1 =
                _mm256_andnot_si256(_mm256_cmpeq_epi32(next, _mm256_set1_epi32(n as i32)), next);
            (x0, x1, w)
        }
        Axis2::ClampToEdge => (i0, _mm256_min_epi32(next, last), w),
    }
}

/// The lerp of [`lerp8`] on 16 bytes widened to 16-bit lanes, with wrapping arithmetic.
#[target_feature(enable = "avx2")]
fn lerp16(p: __m256i, q: __m256i, w: __m256i) -> __m256i {
    let t = _mm256_add_epi16(
        _mm256_slli_epi16::<8>(p),
        _mm256_mullo_epi16(_mm256_sub_epi16(q, p), w),
    );
    _mm256_srli_epi16::<8>(_mm256_add_epi16(t, _mm256_set1_epi16(128)))
}

/// Each lane's weight (8 lanes of `i32`) as `(w, w)` in its two 16-bit halves.
#[target_feature(enable = "avx2")]
fn doubled(w: __m256i) -> __m256i {
    _mm256_or_si256(w, _mm256_slli_epi32::<16>(w))
}

/// The bilinear result of 8 lanes (RGBA8 per 32-bit lane, lane order) from the four taps
/// `[t00, t10, t01, t11]` and the quantised weights along s and t.
#[target_feature(enable = "avx2")]
fn bilerp_taps(taps: [__m256i; 4], (wx, wy): (__m256i, __m256i)) -> __m256i {
    // The byte unpacks work within each 128-bit half, so the low result holds lanes
    // (0, 1 | 4, 5) and the high one (2, 3 | 6, 7), four channels each; so do the weights.
    let spread = |w: __m256i| {
        let w = doubled(w);
        (_mm256_unpacklo_epi32(w, w), _mm256_unpackhi_epi32(w, w))
    };
    let (wx_lo, wx_hi) = spread(wx);
    let (wy_lo, wy_hi) = spread(wy);
    let zero = _mm256_setzero_si256();
    let bilerp = |[p00, p10, p01, p11]: [__m256i; 4], wx: __m256i, wy: __m256i| {
        lerp16(lerp16(p00, p10, wx), lerp16(p01, p11, wx), wy)
    };
    let lo = bilerp(taps.map(|t| _mm256_unpacklo_epi8(t, zero)), wx_lo, wy_lo);
    let hi = bilerp(taps.map(|t| _mm256_unpackhi_epi8(t, zero)), wx_hi, wy_hi);
    // Packing within the halves undoes the unpacks: lane order 0..8 again.
    _mm256_packus_epi16(lo, hi)
}

/// Whether every lane's two texels along s are adjacent in memory, so that one 64-bit load
/// at column `pair` fetches both: then `Some((pair, weight))`. Clamped lanes read one texel
/// twice (x0 = x1, at 0 or at the last column); they load the pair starting at
/// `min(x0, width - 2)` and take its first or second texel whole (weight 0 or 256), which
/// [`lerp8`] gives exactly as it does for two equal texels. REPEAT's seam (x0 = last,
/// x1 = 0) and a level 1 texel wide have no such pair: `None`.
#[target_feature(enable = "avx2")]
fn pair_weights(c0: __m256i, c1: __m256i, wx: __m256i, width: u32) -> Option<(__m256i, __m256i)> {
    if width < 2 {
        return None;
    }
    let pair = _mm256_min_epi32(c0, _mm256_set1_epi32(width as i32 - 2));
    let adjacent = _mm256_cmpeq_epi32(c1, _mm256_add_epi32(c0, _mm256_set1_epi32(1)));
    let same = _mm256_cmpeq_epi32(c0, c1);
    if _mm256_movemask_epi8(_mm256_or_si256(adjacent, same)) != -1 {
        return None;
    }
    let second = _mm256_and_si256(_mm256_cmpgt_epi32(c0, pair), _mm256_set1_epi32(256));
    Some((pair, _mm256_blendv_epi8(wx, second, same)))
}

/// The bilinear result of 8 lanes (RGBA8 per 32-bit lane, lane order) from 64-bit gathers of
/// texel pairs: row `r0` or `r1` (texel index of the row's start) plus column `pair`, lerped
/// with the weights along s of [`pair_weights`] and the quantised ones along t.
///
/// # Safety
/// `base + r + pair` and the texel after it must be readable for every lane and both rows.
#[target_feature(enable = "avx2")]
unsafe fn bilerp_pairs(
    base: *const i64,
    (r0, r1): (__m256i, __m256i),
    pair: __m256i,
    (wx, wy): (__m256i, __m256i),
) -> __m256i {
    // Four lanes per register, as (0, 1 | 2, 3) and (4, 5 | 6, 7); a lane's weight as four
    // 16-bit copies, one per channel.
    let quad = |w: __m256i, first: i32| {
        let f = first;
        _mm256_permutevar8x32_epi32(
            doubled(w),
            _mm256_setr_epi32(f, f, f + 1, f + 1, f + 2, f + 2, f + 3, f + 3),
        )
    };
    let zero = _mm256_setzero_si256();
    let half = |first: i32| {
        let sel = |v: __m256i| {
            if first == 0 {
                _mm256_castsi256_si128(v)
            } else {
                _mm256_extracti128_si256::<1>(v)
            }
        };
        let p = sel(pair);
        let wxq = quad(wx, first);
        let row = |r: __m256i| {
            // SAFETY: the caller guarantees both texels of each pair are readable.
            let g = unsafe { _mm256_i32gather_epi64::<4>(base, _mm_add_epi32(sel(r), p)) };
            // Per 128-bit half: lane a's pair, then lane b's, as 16-bit channels.
            let (a, b) = (_mm256_unpacklo_epi8(g, zero), _mm256_unpackhi_epi8(g, zero));
            lerp16(
                _mm256_unpacklo_epi64(a, b),
                _mm256_unpackhi_epi64(a, b),
                wxq,
            )
        };
        lerp16(row(r0), row(r1), quad(wy, first))
    };
    let v = _mm256_packus_epi16(half(0), half(4));
    // The pack interleaves the halves: lanes (0, 1, 4, 5 | 2, 3, 6, 7).
    _mm256_permutevar8x32_epi32(v, _mm256_setr_epi32(0, 1, 4, 5, 2, 3, 6, 7))
}

/// [`bilinear8_fixed`] on the widest path this CPU runs ([`bilinear8_fixed_avx2`] or the
/// SSE2 one).
pub(super) fn bilinear8_fixed_best(
    img: &Image,
    texels: &[[u8; 4]],
    wrap: (Axis2, Axis2),
    st: (&[f32; 8], &[f32; 8]),
    lanes: u32,
    out: &mut [[f32; 8]; 4],
) {
    if super::avx2_sampling() && texels.len() >= img.width as usize * img.height as usize {
        // SAFETY: AVX2 was detected, and the level holds its width x height texels.
        unsafe { bilinear8_fixed_avx2(img, texels, wrap, st, lanes, out) }
    } else {
        bilinear8_fixed(img, texels, wrap, st, lanes, out)
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::super::super::{SamplerTable, SamplerUse, TexTarget, Texture};
    use super::super::{filter_level, sample_one, Filter, Lod, Path};
    use super::*;

    /// The analytic bounds of the module docs, in units of 1/255, plus a margin for the f32
    /// rounding of the float filter and of the weights' `256 a + 1/2` (both ~1e-5 units).
    const BILINEAR: f64 = 1.0 + 2.0 * 255.0 / 512.0 + 1e-3;
    const TRILINEAR: f64 = 1.5 + 3.0 * 255.0 / 512.0 + 1e-3;

    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            self.0
        }
        /// Uniform in [lo, hi).
        fn f(&mut self, lo: f32, hi: f32) -> f32 {
            lo + (hi - lo) * ((self.next() >> 40) as f32 / (1u64 << 24) as f32)
        }
        fn texels(&mut self, n: usize) -> Vec<[u8; 4]> {
            (0..n)
                .map(|_| {
                    let b = self.next().to_le_bytes();
                    [b[0], b[1], b[2], b[3]]
                })
                .collect()
        }
    }

    fn image(w: u32, h: u32, texels: Vec<[u8; 4]>) -> Image {
        Image {
            width: w,
            height: h,
            depth: 1,
            data: TexelData::Rgba8(texels),
        }
    }

    fn state(wrap: Wrap, min: Filter, mag: Filter) -> SamplerState {
        SamplerState {
            wrap: [wrap; 3],
            min_filter: min,
            mag_filter: mag,
            ..SamplerState::default()
        }
    }

    /// Textures of extreme contrast (0 and 255 alternating per texel and channel), random
    /// bytes, and a constant, in sizes from 1x1 to 256x256, odd ones included.
    fn textures(rng: &mut Rng) -> Vec<(u32, u32, Vec<[u8; 4]>)> {
        let mut v = Vec::new();
        for (w, h) in [(1, 1), (2, 2), (5, 3), (64, 32), (256, 256)] {
            v.push((w, h, rng.texels((w * h) as usize)));
            let checker = (0..w * h)
                .map(|i| {
                    let odd = (i % w + i / w) % 2 == 1;
                    if odd {
                        [255, 0, 255, 0]
                    } else {
                        [0, 255, 0, 255]
                    }
                })
                .collect();
            v.push((w, h, checker));
        }
        v.push((7, 9, vec![[17, 0, 255, 128]; 63]));
        v
    }

    /// The SSE2 and AVX2 8-lane paths give [`filter_level8`]'s bits in every lane asked for
    /// and leave the others alone, for both wrap modes, at coordinates inside, far outside
    /// and not finite.
    #[test]
    fn simd_paths_are_the_scalar_fixed_filter() {
        let mut rng = Rng(0x2545_f491_4f6c_dd1d);
        for (w, h, texels) in textures(&mut rng) {
            let img = image(w, h, texels.clone());
            for wrap in [Axis2::Repeat, Axis2::ClampToEdge] {
                let st = state(
                    match wrap {
                        Axis2::Repeat => Wrap::Repeat,
                        Axis2::ClampToEdge => Wrap::ClampToEdge,
                    },
                    Filter::Linear,
                    Filter::Linear,
                );
                for round in 0..300 {
                    let mut ss = [0.0f32; 8];
                    let mut ts = [0.0f32; 8];
                    for l in 0..8 {
                        ss[l] = rng.f(-3.0, 3.0);
                        ts[l] = rng.f(-3.0, 3.0);
                    }
                    if round == 0 {
                        ss = [0.0, 1.0, -1.0, 0.5, 1e10, -1e30, f32::NAN, f32::INFINITY];
                        ts = [0.5 / h as f32, 1.0, f32::NAN, -0.0, 1e30, 0.25, 2.0, -7.5];
                    }
                    let lanes = (rng.next() & 0xff) as u32 | 1;
                    let mut narrow = [[-1.0f32; 8]; 4];
                    bilinear8_fixed(&img, &texels, (wrap, wrap), (&ss, &ts), lanes, &mut narrow);
                    let mut wide = [[-1.0f32; 8]; 4];
                    let avx2 = std::arch::is_x86_feature_detected!("avx2");
                    if avx2 {
                        // SAFETY: AVX2 is present and the level holds w x h texels.
                        unsafe {
                            bilinear8_fixed_avx2(
                                &img,
                                &texels,
                                (wrap, wrap),
                                (&ss, &ts),
                                lanes,
                                &mut wide,
                            )
                        };
                    }
                    for l in 0..8 {
                        let want = if lanes & (1 << l) != 0 {
                            filter_level8(&img, &texels, &st, ss[l], ts[l], true)
                                .map(|k| UNORM8[k as usize])
                        } else {
                            [-1.0; 4]
                        };
                        let got = [0, 1, 2, 3].map(|k| narrow[k][l]);
                        assert_eq!(
                            got.map(f32::to_bits),
                            want.map(f32::to_bits),
                            "SSE2 {w}x{h} {wrap:?} at ({}, {}) lane {l}",
                            ss[l],
                            ts[l]
                        );
                        if avx2 {
                            let got = [0, 1, 2, 3].map(|k| wide[k][l]);
                            assert_eq!(
                                got.map(f32::to_bits),
                                want.map(f32::to_bits),
                                "AVX2 {w}x{h} {wrap:?} at ({}, {}) lane {l}",
                                ss[l],
                                ts[l]
                            );
                        }
                    }
                }
            }
        }
    }

    /// The SSE2 bilinear lerps of one lane are [`lerp8x4`] twice along s and once along t,
    /// for every weight and extreme and random bytes.
    #[test]
    fn bilerp8x4_is_three_lerps() {
        let mut rng = Rng(0x0bad_5eed_1234_5678);
        let mut quads = vec![
            [[0u8; 4]; 4],
            [[255; 4]; 4],
            [[0; 4], [255; 4], [255; 4], [0; 4]],
        ];
        quads.extend((0..200).map(|_| {
            let t = rng.texels(4);
            [t[0], t[1], t[2], t[3]]
        }));
        for q in quads {
            for wx in 0..=256 {
                let wy = (wx * 7 + 3) % 257;
                let want = lerp8x4(lerp8x4(q[0], q[1], wx), lerp8x4(q[2], q[3], wx), wy);
                assert_eq!(bilerp8x4(q, wx, wy), want, "{q:?} at ({wx}, {wy})");
            }
        }
    }

    /// The AVX2 path's two fetches are both exercised by the test above: a level at least 2
    /// wide loads texel pairs unless a lane sits on REPEAT's seam; CLAMP_TO_EDGE's clamped
    /// lanes take the first or second texel of their pair whole.
    #[test]
    fn pair_fetch_selection() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        let cols = |c: [i32; 8]| c.map(|x| x as u32);
        let pick = |c0: [i32; 8], c1: [i32; 8], width: u32| {
            // SAFETY: AVX2 is present; the loads read 8 lanes of 8-lane arrays.
            unsafe {
                let load = |a: &[i32; 8]| _mm256_loadu_si256(a.as_ptr().cast());
                pair_weights(load(&c0), load(&c1), _mm256_set1_epi32(77), width).map(|(p, w)| {
                    let t = |v: __m256i| std::mem::transmute::<__m256i, [i32; 8]>(v);
                    (cols(t(p)), t(w))
                })
            }
        };
        // Adjacent columns, and one texel read twice: the last column (3, 3) of 4, and the
        // first (0, 0) (which CLAMP_TO_EDGE's fixed point does not produce, but the pair
        // would serve).
        let got = pick([0, 1, 2, 3, 0, 1, 2, 2], [1, 2, 3, 3, 0, 2, 3, 3], 4);
        assert_eq!(
            got,
            Some(([0, 1, 2, 2, 0, 1, 2, 2], [77, 77, 77, 256, 0, 77, 77, 77]))
        );
        // REPEAT's seam (3, 0), and a level 1 texel wide.
        assert_eq!(
            pick([0, 1, 2, 3, 0, 1, 2, 2], [1, 2, 3, 0, 1, 2, 3, 3], 4),
            None
        );
        assert_eq!(pick([0; 8], [0; 8], 1), None);
    }

    /// Fixed-point bilinear filtering against the float filter over random textures and
    /// coordinates: within the analytic bound everywhere, exact at texel centres and on a
    /// constant texture. Prints the measured maximum and mean error.
    #[test]
    fn fixed_filter_error_bound() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let (mut max, mut sum, mut n) = (0.0f64, 0.0f64, 0u64);
        for (w, h, texels) in textures(&mut rng) {
            let constant = texels.iter().all(|t| *t == texels[0]);
            let img = image(w, h, texels.clone());
            for wrap in [Wrap::Repeat, Wrap::ClampToEdge, Wrap::MirroredRepeat] {
                let st = state(wrap, Filter::Linear, Filter::Linear);
                for i in 0..4000 {
                    let (s, t) = if i % 8 == 0 {
                        // Texel centres: every weight is 0.
                        let x = (rng.next() % w as u64) as f32;
                        let y = (rng.next() % h as u64) as f32;
                        ((x + 0.5) / w as f32, (y + 0.5) / h as f32)
                    } else {
                        (rng.f(-2.0, 2.0), rng.f(-2.0, 2.0))
                    };
                    let exact = filter_level(&img, TexDim::D2, &st, [s, t, 0.0], 0, true, None);
                    let fixed = filter_level8(&img, &texels, &st, s, t, true);
                    for k in 0..4 {
                        let e = (fixed[k] as f64 - exact[k] as f64 * 255.0).abs();
                        assert!(
                            e <= BILINEAR,
                            "{w}x{h} {wrap:?} at ({s}, {t}) channel {k}: {} vs {}",
                            fixed[k],
                            exact[k] * 255.0
                        );
                        if i % 8 == 0 && (s * w as f32).fract() == 0.5 || constant {
                            assert!(e < 1e-3, "{w}x{h} {wrap:?} at ({s}, {t}): not exact");
                        }
                        max = max.max(e);
                        sum += e;
                        n += 1;
                    }
                }
            }
        }
        println!(
            "fixed_filter bilinear vs float: max {max:.3}/255, mean {:.4}/255 over {n} channels (bound {BILINEAR:.3})",
            sum / n as f64
        );
        // The bound is nearly reached: the test's textures do exercise the worst case.
        assert!(max > 1.0, "max error {max} suspiciously small");
    }

    fn use_2d() -> SamplerUse {
        SamplerUse {
            stage: tessera_glsl::Stage::Fragment,
            name: "t".into(),
            unit_entry: 0,
            element: 0,
            dim: TexDim::D2,
            shadow: false,
        }
    }

    /// A 32x16 RGBA8 texture with a full random mipmap chain (down to 1x1).
    fn mipmapped(rng: &mut Rng) -> Arc<Texture> {
        let mut levels = Vec::new();
        let (mut w, mut h) = (32u32, 16u32);
        loop {
            levels.push(image(w, h, rng.texels((w * h) as usize)));
            if w == 1 && h == 1 {
                break;
            }
            (w, h) = ((w / 2).max(1), (h / 2).max(1));
        }
        Arc::new(Texture::new(TexTarget::D2, levels).unwrap_or_else(|e| panic!("{e}")))
    }

    /// Every minification and magnification filter through the sampler table with the knob
    /// on, explicit and implicit levels of detail, magnified and minified, against the same
    /// table with the knob off (the float filters): within the bilinear bound without a mip
    /// lerp, the trilinear one with it, and exact when only NEAREST texels of one level are
    /// read. CLAMP_TO_BORDER keeps the float path.
    #[test]
    fn fixed_filter_mipmaps_and_paths() {
        let mut rng = Rng(0x1234_5678_9abc_def1);
        let tex = mipmapped(&mut rng);
        let mins = [
            Filter::Nearest,
            Filter::Linear,
            Filter::NearestMipmapNearest,
            Filter::LinearMipmapNearest,
            Filter::NearestMipmapLinear,
            Filter::LinearMipmapLinear,
        ];
        let mut report = Vec::new();
        for wrap in [
            Wrap::Repeat,
            Wrap::ClampToEdge,
            Wrap::MirroredRepeat,
            Wrap::ClampToBorder,
        ] {
            for min in mins {
                for mag in [Filter::Nearest, Filter::Linear] {
                    let st = state(wrap, min, mag);
                    let bt = BoundTexture::new(Arc::clone(&tex), st);
                    let precise = SamplerTable::new(&[use_2d()], |_| Some(bt.clone()));
                    let fixed = precise.clone().with_fixed_filter(true);
                    let p = fixed.entries[0].path;
                    let nearest_only = min == Filter::Nearest && mag == Filter::Nearest;
                    let want_fixed = wrap != Wrap::ClampToBorder && !nearest_only;
                    assert_eq!(
                        matches!(p, Path::Fixed8 { .. } | Path::Fixed8Bilinear(..)),
                        want_fixed,
                        "{wrap:?} {min:?}/{mag:?}: path {p:?}"
                    );
                    assert!(!matches!(
                        precise.entries[0].path,
                        Path::Fixed8 { .. } | Path::Fixed8Bilinear(..)
                    ));
                    let mip_lerp = matches!(
                        min,
                        Filter::NearestMipmapLinear | Filter::LinearMipmapLinear
                    );
                    let texel_lerp = mag == Filter::Linear || min.linear_texels();
                    let bound = match (mip_lerp, texel_lerp) {
                        (true, _) => TRILINEAR,
                        (false, true) => BILINEAR,
                        (false, false) => 1e-6,
                    };
                    let (mut max, mut sum, mut n) = (0.0f64, 0.0f64, 0u64);
                    for i in 0..400 {
                        // A 4x2 block with a common footprint scale, magnified to minified
                        // by up to 2^6 (past the last level).
                        let (s0, t0) = (rng.f(-1.5, 1.5), rng.f(-1.5, 1.5));
                        let scale = 2f32.powf(rng.f(-4.0, 6.0)) / 32.0;
                        let c = [
                            std::array::from_fn(|l| s0 + (l % 4) as f32 * scale),
                            std::array::from_fn(|l| t0 + (l / 4) as f32 * scale),
                            std::array::from_fn(|_| rng.f(-1.0, 7.0)),
                        ];
                        let lod = if i % 2 == 0 {
                            Lod::Implicit
                        } else {
                            Lod::Explicit
                        };
                        let comps = [c[0], c[1], c[2]];
                        let a = precise.sample(0, &comps, lod);
                        let b = fixed.sample(0, &comps, lod);
                        for l in 0..8 {
                            for k in 0..4 {
                                let e = (a[k][l] as f64 - b[k][l] as f64).abs() * 255.0;
                                assert!(
                                    e <= bound,
                                    "{wrap:?} {min:?}/{mag:?} {lod:?} lane {l} at ({}, {}) lod {}: {} vs {}",
                                    c[0][l],
                                    c[1][l],
                                    c[2][l],
                                    a[k][l] * 255.0,
                                    b[k][l] * 255.0
                                );
                                max = max.max(e);
                                sum += e;
                                n += 1;
                            }
                        }
                    }
                    if want_fixed {
                        report.push(format!(
                            "{wrap:?} {min:?}/{mag:?}: max {max:.3}, mean {:.4}",
                            sum / n as f64
                        ));
                    }
                }
            }
        }
        println!("fixed_filter vs float, in 1/255:\n{}", report.join("\n"));
    }

    /// [`sample_lane8`] reads the levels the float path reads: on a texture whose every level
    /// is one colour it gives one level's colour exactly, the one the float path gives (to
    /// its rounding of the weighted sum).
    #[test]
    fn one_colour_levels_are_exact() {
        let colours = [
            [0u8, 255, 7, 128],
            [255, 0, 200, 1],
            [3, 3, 3, 3],
            [90, 91, 92, 93],
        ];
        let levels: Vec<Image> = (0..4u32)
            .map(|i| {
                image(
                    8 >> i,
                    8 >> i,
                    vec![colours[i as usize]; (64 >> (2 * i)) as usize],
                )
            })
            .collect();
        let tex = Arc::new(Texture::new(TexTarget::D2, levels).unwrap_or_else(|e| panic!("{e}")));
        for min in [Filter::LinearMipmapNearest, Filter::NearestMipmapNearest] {
            let bt = BoundTexture::new(Arc::clone(&tex), state(Wrap::Repeat, min, Filter::Linear));
            for lambda in [-1.0f32, 0.0, 0.7, 1.2, 2.0, 2.6, 3.0, 9.0] {
                let c = [0.3, 0.8, 0.0];
                let want = sample_one(
                    TexDim::D2,
                    false,
                    Some(&bt),
                    c,
                    None,
                    LodInput::Explicit(lambda),
                );
                let got = sample_lane8(&bt, c, LodInput::Explicit(lambda));
                let exact = colours.iter().any(|c| c.map(|k| UNORM8[k as usize]) == got);
                let near = (0..4).all(|k| (got[k] - want[k]).abs() < 1e-6);
                assert!(
                    exact && near,
                    "{min:?} at lod {lambda}: {got:?} vs {want:?}"
                );
            }
        }
    }
}
