//! Texture formats: the internal formats GL 2.1 (plus `ARB_texture_float`) names, the
//! checks of an upload's external format and type, the unpacking of client pixels (every
//! format and type of tables 3.5-3.8 and `GL_DEPTH_STENCIL`, decoded by
//! [`crate::pixel::codec`] under the unpack `glPixelStore` state, with a direct path for
//! `GL_RGBA`/`GL_UNSIGNED_BYTE` into 8-bit RGBA), and the conversion to the stored
//! representation. The pixel transfer operations are not applied to uploads (scale, bias
//! and the colour maps), except the index-to-RGBA maps that `GL_COLOR_INDEX` data needs.
//!
//! Storage: every texel is four f32 (RGBA), already expanded from the base internal format
//! as table 3.20 of the GL 2.1 specification says a lookup sees it (`LUMINANCE` L becomes
//! (L, L, L, 1), `INTENSITY` I becomes (I, I, I, I), `ALPHA` A becomes (0, 0, 0, A)). Values
//! are quantised at upload to the precision GL would store: 8-bit unsigned normalised for the
//! unsized formats and sized formats of up to 8 bits per channel, 16-bit for the 10-, 12- and
//! 16-bit formats, binary16 or binary32 for the float formats. Depth texels hold the depth,
//! clamped to [0, 1] and unquantised, in R (G and B copy it, A = 1); the sampler applies the
//! comparison and `GL_DEPTH_TEXTURE_MODE`.

use crate::error::GlError;
use crate::gl::{self, GLenum};
use crate::pixel::codec;
use tessera_jit::sample::UNORM8;

/// The base internal format: which components a texture has (table 3.15).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BaseFormat {
    /// `GL_ALPHA`.
    Alpha,
    /// `GL_LUMINANCE`.
    Luminance,
    /// `GL_LUMINANCE_ALPHA`.
    LuminanceAlpha,
    /// `GL_INTENSITY`.
    Intensity,
    /// `GL_RGB`.
    Rgb,
    /// `GL_RGBA`.
    Rgba,
    /// `GL_DEPTH_COMPONENT`.
    Depth,
}

impl BaseFormat {
    /// The GL enumerant.
    pub fn to_gl(self) -> GLenum {
        match self {
            BaseFormat::Alpha => gl::ALPHA,
            BaseFormat::Luminance => gl::LUMINANCE,
            BaseFormat::LuminanceAlpha => gl::LUMINANCE_ALPHA,
            BaseFormat::Intensity => gl::INTENSITY,
            BaseFormat::Rgb => gl::RGB,
            BaseFormat::Rgba => gl::RGBA,
            BaseFormat::Depth => gl::DEPTH_COMPONENT,
        }
    }
}

/// How stored values are quantised.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Storage {
    /// 8-bit unsigned normalised.
    Unorm8,
    /// 16-bit unsigned normalised.
    Unorm16,
    /// IEEE binary16.
    Float16,
    /// IEEE binary32.
    Float32,
    /// A depth value in [0, 1], kept at f32 precision.
    Depth,
}

impl Storage {
    /// Bits per stored component (for `GL_TEXTURE_*_SIZE`).
    pub fn bits(self) -> i32 {
        match self {
            Storage::Unorm8 => 8,
            Storage::Unorm16 | Storage::Float16 => 16,
            Storage::Float32 => 32,
            Storage::Depth => 24,
        }
    }

    /// `v` as it reads back after storage.
    pub fn quantize(self, v: f32) -> f32 {
        match self {
            Storage::Unorm8 => unorm(v, 255.0),
            Storage::Unorm16 => unorm(v, 65535.0),
            Storage::Float16 => round_to_f16(v),
            Storage::Float32 => v,
            Storage::Depth => clamp01(v),
        }
    }
}

fn clamp01(v: f32) -> f32 {
    if v >= 1.0 {
        1.0
    } else if v > 0.0 {
        v
    } else {
        0.0
    }
}

/// Float to `bits`-bit unsigned normalised and back: `round(clamp(v) * max) / max`, ties to
/// even as C's `lrintf` in Mesa's conversion.
fn unorm(v: f32, max: f32) -> f32 {
    (round_ties_even_small(clamp01(v) * max)) / max
}

/// `x.round_ties_even()` for `0 <= x <= 2^23` without the libm call it is on a baseline
/// x86-64 target (a third of a texture upload): adding and removing 2^23 leaves the nearest
/// integer, ties to even, in round-to-nearest arithmetic.
#[inline]
fn round_ties_even_small(x: f32) -> f32 {
    const TWO_23: f32 = 8_388_608.0;
    (x + TWO_23) - TWO_23
}

/// Rounds a binary32 value to the nearest binary16 value (ties to even), returned as f32.
/// Overflow gives infinity, as a conversion to half does.
pub(crate) fn round_to_f16(v: f32) -> f32 {
    if !v.is_finite() {
        return v;
    }
    let a = v.abs();
    // Largest finite half is 65504; values rounding above it overflow.
    if a >= 65520.0 {
        return f32::INFINITY.copysign(v);
    }
    // Spacing of halves: 2^(e - 10) for normals (e >= -14), 2^-24 for subnormals.
    let e = if a < f32::MIN_POSITIVE {
        -14
    } else {
        ((a.to_bits() >> 23) as i32 - 127).max(-14)
    };
    let ulp = 2f32.powi(e - 10);
    ((a / ulp).round_ties_even() * ulp).copysign(v)
}

/// The base format and storage of an internal format (`internalformat` of `glTexImage`).
/// `None` for values GL 2.1 does not accept (`GL_INVALID_VALUE`). The legacy component
/// counts 1-4 are accepted.
pub fn internal_format(internal: i32) -> Option<(BaseFormat, Storage)> {
    use BaseFormat::*;
    use Storage::{Float16, Float32, Unorm16, Unorm8};
    let f = u32::try_from(internal).ok()?;
    Some(match f {
        1 | gl::LUMINANCE | gl::LUMINANCE4 | gl::LUMINANCE8 => (Luminance, Unorm8),
        gl::LUMINANCE12 | gl::LUMINANCE16 => (Luminance, Unorm16),
        2
        | gl::LUMINANCE_ALPHA
        | gl::LUMINANCE4_ALPHA4
        | gl::LUMINANCE6_ALPHA2
        | gl::LUMINANCE8_ALPHA8 => (LuminanceAlpha, Unorm8),
        gl::LUMINANCE12_ALPHA4 | gl::LUMINANCE12_ALPHA12 | gl::LUMINANCE16_ALPHA16 => {
            (LuminanceAlpha, Unorm16)
        }
        gl::ALPHA | gl::ALPHA4 | gl::ALPHA8 => (Alpha, Unorm8),
        gl::ALPHA12 | gl::ALPHA16 => (Alpha, Unorm16),
        gl::INTENSITY | gl::INTENSITY4 | gl::INTENSITY8 => (Intensity, Unorm8),
        gl::INTENSITY12 | gl::INTENSITY16 => (Intensity, Unorm16),
        3 | gl::RGB | gl::R3_G3_B2 | gl::RGB4 | gl::RGB5 | gl::RGB8 => (Rgb, Unorm8),
        gl::RGB10 | gl::RGB12 | gl::RGB16 => (Rgb, Unorm16),
        4 | gl::RGBA | gl::RGBA2 | gl::RGBA4 | gl::RGB5_A1 | gl::RGBA8 => (Rgba, Unorm8),
        gl::RGB10_A2 | gl::RGBA12 | gl::RGBA16 => (Rgba, Unorm16),
        gl::RGBA32F => (Rgba, Float32),
        gl::RGB32F => (Rgb, Float32),
        gl::ALPHA32F => (Alpha, Float32),
        gl::INTENSITY32F => (Intensity, Float32),
        gl::LUMINANCE32F => (Luminance, Float32),
        gl::LUMINANCE_ALPHA32F => (LuminanceAlpha, Float32),
        gl::RGBA16F => (Rgba, Float16),
        gl::RGB16F => (Rgb, Float16),
        gl::ALPHA16F => (Alpha, Float16),
        gl::INTENSITY16F => (Intensity, Float16),
        gl::LUMINANCE16F => (Luminance, Float16),
        gl::LUMINANCE_ALPHA16F => (LuminanceAlpha, Float16),
        gl::DEPTH_COMPONENT
        | gl::DEPTH_COMPONENT16
        | gl::DEPTH_COMPONENT24
        | gl::DEPTH_COMPONENT32 => (Depth, Storage::Depth),
        // EXT_packed_depth_stencil: allocated without data (`check_upload`); the stencil
        // index a framebuffer object renders into it is kept in A (`crate::fbo`), which a
        // depth lookup does not read.
        gl::DEPTH_STENCIL | gl::DEPTH24_STENCIL8 => (Depth, Storage::Depth),
        _ => return None,
    })
}

/// Client pixel data for an upload.
#[derive(Clone, Copy, Debug)]
pub enum Pixels<'a> {
    /// No data: the image is allocated with undefined (here: zero) contents.
    None,
    /// The bytes of client memory, of any type (`GL_FLOAT` included), in the host's byte
    /// order; the upload's `type` says how to read them.
    U8(&'a [u8]),
    /// Floats: only with `GL_FLOAT`.
    F32(&'a [f32]),
    /// The image at this byte offset of the buffer bound to `GL_PIXEL_UNPACK_BUFFER`: what
    /// C's pointer argument means while one is bound (`ARB_pixel_buffer_object`). With no
    /// unpack buffer bound, with the buffer mapped, with an offset that is not a multiple
    /// of the size of the type's datum, or with an image that passes the buffer's end, the
    /// upload is `GL_INVALID_OPERATION` (after its other checks, as in Mesa).
    Buffer(usize),
}

/// `glPixelStore` state of one direction.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelLayout {
    /// `GL_*_ALIGNMENT`: row start alignment in bytes (1, 2, 4 or 8).
    pub alignment: i32,
    /// `GL_*_ROW_LENGTH` (0: the image width).
    pub row_length: i32,
    /// `GL_*_SKIP_ROWS`.
    pub skip_rows: i32,
    /// `GL_*_SKIP_PIXELS`.
    pub skip_pixels: i32,
    /// `GL_*_IMAGE_HEIGHT` (0: the image height).
    pub image_height: i32,
    /// `GL_*_SKIP_IMAGES`.
    pub skip_images: i32,
}

impl Default for PixelLayout {
    fn default() -> Self {
        Self {
            alignment: 4,
            row_length: 0,
            skip_rows: 0,
            skip_pixels: 0,
            image_height: 0,
            skip_images: 0,
        }
    }
}

impl PixelLayout {
    /// The bytes a `w x h x d` client image of `format` and `ty` spans under this layout
    /// (from its first byte to the end of its last pixel, skips included), for bindings that
    /// receive a bare pointer; `None` for a format or type GL does not define for pixel
    /// data, a mismatched pair, or a size that overflows. Zero for an empty image.
    pub fn client_len(
        &self,
        dims: (usize, usize, usize),
        format: GLenum,
        ty: GLenum,
    ) -> Option<usize> {
        let (f, t) = codec::parse(format, ty).ok()?;
        let store = codec::Store {
            layout: self,
            swap_bytes: false,
            lsb_first: false,
        };
        codec::volume(&store, dims, f, t).map(|v| v.end)
    }
}

/// The stored texel of an RGBA group for a base format and storage (table 3.15 selects the
/// components, table 3.20 expands them).
pub fn store(base: BaseFormat, storage: Storage, c: [f32; 4]) -> [f32; 4] {
    let q = |v: f32| storage.quantize(v);
    match base {
        BaseFormat::Alpha => [0.0, 0.0, 0.0, q(c[3])],
        BaseFormat::Luminance => {
            let l = q(c[0]);
            [l, l, l, 1.0]
        }
        BaseFormat::LuminanceAlpha => {
            let l = q(c[0]);
            [l, l, l, q(c[3])]
        }
        BaseFormat::Intensity => {
            let i = q(c[0]);
            [i, i, i, i]
        }
        BaseFormat::Rgb => [q(c[0]), q(c[1]), q(c[2]), 1.0],
        // Spelled out: `c.map(q)` stays an out-of-line `try_map` call per texel.
        BaseFormat::Rgba => [q(c[0]), q(c[1]), q(c[2]), q(c[3])],
        BaseFormat::Depth => {
            let d = q(c[0]);
            [d, d, d, 1.0]
        }
    }
}

/// The external format and type of an upload, checked against the image's base format
/// (GL 2.1 section 3.8.1 and `EXT_packed_depth_stencil`): unknown values, `GL_BITMAP` and
/// `GL_STENCIL_INDEX` (no stencil texture exists) `GL_INVALID_ENUM`; a packed type of
/// another component count, float slices with a type other than `GL_FLOAT`, depth or
/// depth-stencil data for a non-depth image, or colour data for a depth image
/// `GL_INVALID_OPERATION`. Depth-stencil data for a depth image without stencil, and depth
/// data for a depth-stencil image, are accepted (GL 3.0's rule, and Mesa's): the stencil
/// part is dropped, or 0. `GL_COLOR_INDEX` data is accepted, mapped to RGBA (`unpack`).
pub fn check_upload(
    base: BaseFormat,
    format: GLenum,
    ty: GLenum,
    pixels: &Pixels,
) -> Result<(codec::Format, codec::Type), GlError> {
    let (f, t) = codec::parse(format, ty)?;
    match (f, t) {
        (codec::Format::Stencil, _) | (_, codec::Type::Bitmap) => return Err(GlError::InvalidEnum),
        _ => {}
    }
    if matches!(pixels, Pixels::F32(_)) && ty != gl::FLOAT {
        return Err(GlError::InvalidOperation);
    }
    let depth_data = matches!(f, codec::Format::Depth | codec::Format::DepthStencil);
    if depth_data != (base == BaseFormat::Depth) {
        return Err(GlError::InvalidOperation);
    }
    Ok((f, t))
}

/// Whether an internal format is a packed depth-stencil one, whose texels keep the stencil
/// index in A (`crate::fbo`).
pub fn is_depth_stencil(internal: GLenum) -> bool {
    matches!(internal, gl::DEPTH_STENCIL | gl::DEPTH24_STENCIL8)
}

/// Reads a `w x h x d` block of client pixels of the checked `format`/`ty`
/// ([`check_upload`]) into stored texels, calling `put(x, y, z, t)` for each. `stencil`:
/// the image keeps a stencil index in A (set from `GL_DEPTH_STENCIL` data, 0 from depth
/// data). `index` maps a `GL_COLOR_INDEX` index to RGBA (the context's shift, offset and
/// `I_TO_*` maps, section 3.6.5). The data must cover every addressed byte
/// (`GL_INVALID_VALUE` otherwise). A [`Pixels::Buffer`] is the caller's to read: here it
/// is `GL_INVALID_OPERATION`.
#[allow(clippy::too_many_arguments)] // the dimensions and formats of a GL upload
pub fn unpack(
    client: &codec::Store,
    (w, h, d): (usize, usize, usize),
    (format, ty): (codec::Format, codec::Type),
    pixels: &Pixels,
    (base, storage, stencil): (BaseFormat, Storage, bool),
    index: impl Fn(i64) -> [f64; 4],
    mut put: impl FnMut(usize, usize, usize, [f32; 4]),
) -> Result<(), GlError> {
    let texel = |c: [f32; 4]| {
        let t = store(base, storage, c);
        if stencil {
            [t[0], t[1], t[2], 0.0]
        } else {
            t
        }
    };
    let floats;
    let bytes: &[u8] = match pixels {
        Pixels::None => {
            let t = texel([0.0; 4]);
            for z in 0..d {
                for y in 0..h {
                    for x in 0..w {
                        put(x, y, z, t);
                    }
                }
            }
            return Ok(());
        }
        Pixels::U8(s) => s,
        Pixels::Buffer(_) => return Err(GlError::InvalidOperation),
        Pixels::F32(s) => {
            floats = s.iter().flat_map(|v| v.to_ne_bytes()).collect::<Vec<u8>>();
            &floats
        }
    };
    if w == 0 || h == 0 || d == 0 {
        return Ok(());
    }
    // RGBA bytes into an 8-bit RGBA texture: each channel is k / 255 already, which the
    // conversion and the quantisation leave as it is (the unit test below checks), so the
    // texel is four table reads.
    const RGBA: codec::Format = codec::Format::Color(&[
        codec::Role::R,
        codec::Role::G,
        codec::Role::B,
        codec::Role::A,
    ]);
    const UBYTE: codec::Type = codec::Type::Scalar {
        size: 1,
        signed: false,
        float: false,
    };
    if (format, ty, base, storage) == (RGBA, UBYTE, BaseFormat::Rgba, Storage::Unorm8) {
        let v = codec::volume(client, (w, h, d), format, ty).ok_or(GlError::OutOfMemory)?;
        if v.end > bytes.len() {
            return Err(GlError::InvalidValue);
        }
        for z in 0..d {
            for y in 0..h {
                let start = v.first + z * v.image + y * v.row;
                for (x, t) in bytes[start..start + 4 * w].chunks_exact(4).enumerate() {
                    let c = |k: usize| UNORM8[t[k] as usize];
                    put(x, y, z, [c(0), c(1), c(2), c(3)]);
                }
            }
        }
        return Ok(());
    }
    let groups = codec::unpack_volume(client, (w, h, d), format, ty, bytes)?;
    let mut each = |i: usize, t: [f32; 4]| put(i % w, i / w % h, i / (w * h), t);
    match groups {
        codec::Groups::Color(v) => {
            for (i, c) in v.into_iter().enumerate() {
                each(i, texel(c.map(|x| x as f32)));
            }
        }
        codec::Groups::Depth(v) => {
            for (i, z) in v.into_iter().enumerate() {
                each(i, texel([z as f32, 0.0, 0.0, 1.0]));
            }
        }
        codec::Groups::DepthStencil(v) => {
            for (i, (z, s)) in v.into_iter().enumerate() {
                let t = texel([z as f32, 0.0, 0.0, 1.0]);
                let a = if stencil { (s & 0xff) as f32 } else { t[3] };
                each(i, [t[0], t[1], t[2], a]);
            }
        }
        codec::Groups::Index(v) => {
            for (i, k) in v.into_iter().enumerate() {
                each(i, texel(index(k).map(|x| x as f32)));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rounding_shortcut_is_round_ties_even() {
        for i in 0..=(1u32 << 20) {
            let x = i as f32 / 16.0;
            assert_eq!(round_ties_even_small(x), x.round_ties_even(), "{x}");
        }
        for x in [0.5f32, 1.5, 2.5, 65534.5, 65535.0, 0.49999997, 8_388_607.5] {
            assert_eq!(round_ties_even_small(x), x.round_ties_even(), "{x}");
        }
    }

    #[test]
    fn unorm8_quantisation_matches_u8_round_trip() {
        for i in 0..=255u32 {
            let f = i as f32 / 255.0;
            assert_eq!(Storage::Unorm8.quantize(f), f);
        }
        assert_eq!(Storage::Unorm8.quantize(0.5), 128.0 / 255.0);
        assert_eq!(Storage::Unorm8.quantize(-3.0), 0.0);
        assert_eq!(Storage::Unorm8.quantize(f32::NAN), 0.0);
    }

    #[test]
    fn half_rounding() {
        assert_eq!(round_to_f16(1.0), 1.0);
        assert_eq!(round_to_f16(1.0 + 1.0 / 4096.0), 1.0); // below half an ulp (2^-10)
        assert_eq!(round_to_f16(1.0 + 3.0 / 2048.0), 1.0 + 2.0 / 1024.0); // tie to even
        assert_eq!(round_to_f16(65504.0), 65504.0);
        assert_eq!(round_to_f16(70000.0), f32::INFINITY);
        assert_eq!(round_to_f16(2f32.powi(-24)), 2f32.powi(-24)); // smallest subnormal
        assert_eq!(round_to_f16(2f32.powi(-26)), 0.0);
        assert_eq!(round_to_f16(-341.0 / 1024.0), -341.0 / 1024.0); // exactly representable
    }

    #[test]
    fn luminance_and_alpha_expansion() {
        let l = store(
            BaseFormat::Luminance,
            Storage::Float32,
            [0.25, 0.5, 0.75, 0.5],
        );
        assert_eq!(l, [0.25, 0.25, 0.25, 1.0]);
        let i = store(
            BaseFormat::Intensity,
            Storage::Float32,
            [0.25, 0.5, 0.75, 0.5],
        );
        assert_eq!(i, [0.25; 4]);
        let a = store(BaseFormat::Alpha, Storage::Float32, [0.25, 0.5, 0.75, 0.5]);
        assert_eq!(a, [0.0, 0.0, 0.0, 0.5]);
    }

    #[test]
    fn unpack_alignment_pads_rgb_rows() {
        // 3x2 RGB bytes with the default alignment of 4: rows are 9 bytes padded to 12.
        let mut data = vec![0u8; 12 + 9];
        data[12] = 255; // pixel (0, 1) red
        let layout = PixelLayout::default();
        let client = codec::Store {
            layout: &layout,
            swap_bytes: false,
            lsb_first: false,
        };
        let ft = codec::parse(gl::RGB, gl::UNSIGNED_BYTE).unwrap();
        let rgb8 = (BaseFormat::Rgb, Storage::Unorm8, false);
        let mut got = Vec::new();
        unpack(
            &client,
            (3, 2, 1),
            ft,
            &Pixels::U8(&data),
            rgb8,
            |_| [0.0; 4],
            |x, y, _, t| got.push((x, y, t)),
        )
        .unwrap();
        assert_eq!(got[3], (0, 1, [1.0, 0.0, 0.0, 1.0]));
        // One byte short of the padded layout's last pixel.
        let short = &data[..20];
        let r = unpack(
            &client,
            (3, 2, 1),
            ft,
            &Pixels::U8(short),
            rgb8,
            |_| [0.0; 4],
            |_, _, _, _| {},
        );
        assert_eq!(r, Err(GlError::InvalidValue));
    }
}
