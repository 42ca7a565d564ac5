//! Client pixel memory (GL 2.1 sections 3.6.4 and 4.3.2): the formats and types of tables
//! 3.5-3.8, including the packed types and `GL_BITMAP`, and `GL_DEPTH_STENCIL` of
//! `GL_UNSIGNED_INT_24_8` (`EXT_packed_depth_stencil`), addressed under a `glPixelStore`
//! layout (alignment, row length, skipped pixels and rows, byte swapping, bit order; image
//! height and skipped images for the 3D images of texture uploads), read into pixel groups
//! and written back from them. Every path that takes client pixels uses this codec.
//!
//! Conversions (table 2.9 and the GL 4.2 signed rule Mesa follows): an unsigned `b`-bit
//! component `c` is `c / (2^b - 1)`; a signed one is `max(c / (2^(b-1) - 1), -1)` (GL 2.1
//! writes `(2c + 1) / (2^b - 1)`; the two differ by less than one step); back, a value `f`
//! is `round(f * (2^b - 1))`, or `round(f * (2^(b-1) - 1))` for signed types. Indices are
//! integers, masked to the type when written (`2^b - 1`, or `2^(b-1) - 1` for signed
//! types). Elements are in the host's byte order unless `*_SWAP_BYTES` is set.

use crate::error::GlError;
use crate::gl::{self, GLenum};
use crate::texture::format::PixelLayout;

/// Where a format component goes in an RGBA group.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// Red.
    R,
    /// Green.
    G,
    /// Blue.
    B,
    /// Alpha.
    A,
    /// Luminance: red, green and blue on input; their clamped sum on output.
    L,
}

/// What a pixel of a format holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Colour components, in memory order.
    Color(&'static [Role]),
    /// `GL_COLOR_INDEX`.
    ColorIndex,
    /// `GL_STENCIL_INDEX`.
    Stencil,
    /// `GL_DEPTH_COMPONENT`.
    Depth,
    /// `GL_DEPTH_STENCIL` (`EXT_packed_depth_stencil`): a depth value and a stencil index
    /// per pixel, in one `GL_UNSIGNED_INT_24_8` element.
    DepthStencil,
}

impl Format {
    /// The format of enumerant `format` (`GL_INVALID_ENUM` for others).
    pub fn parse(format: GLenum) -> Result<Self, GlError> {
        use Role::*;
        Ok(match format {
            gl::RED => Format::Color(&[R]),
            gl::GREEN => Format::Color(&[G]),
            gl::BLUE => Format::Color(&[B]),
            gl::ALPHA => Format::Color(&[A]),
            gl::RGB => Format::Color(&[R, G, B]),
            gl::BGR => Format::Color(&[B, G, R]),
            gl::RGBA => Format::Color(&[R, G, B, A]),
            gl::BGRA => Format::Color(&[B, G, R, A]),
            gl::LUMINANCE => Format::Color(&[L]),
            gl::LUMINANCE_ALPHA => Format::Color(&[L, A]),
            gl::COLOR_INDEX => Format::ColorIndex,
            gl::STENCIL_INDEX => Format::Stencil,
            gl::DEPTH_COMPONENT => Format::Depth,
            gl::DEPTH_STENCIL => Format::DepthStencil,
            _ => return Err(GlError::InvalidEnum),
        })
    }

    /// Components per pixel.
    pub fn components(self) -> usize {
        match self {
            Format::Color(r) => r.len(),
            _ => 1,
        }
    }
}

/// A pixel type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Type {
    /// `GL_BITMAP`: one bit per index.
    Bitmap,
    /// One component per element of `size` bytes; `signed` integers or `float`.
    Scalar {
        /// Bytes per element.
        size: usize,
        /// A signed integer type.
        signed: bool,
        /// `GL_FLOAT`.
        float: bool,
    },
    /// A packed type: one element of `size` bytes per pixel with the components' bit
    /// `widths` in component order, the first component in the most significant bits, or in
    /// the least significant ones for the `_REV` types (`rev`).
    Packed {
        /// Bytes per element.
        size: usize,
        /// Bits per component, in component order.
        widths: &'static [u32],
        /// `_REV`: the first component is in the low bits.
        rev: bool,
    },
    /// `GL_UNSIGNED_INT_24_8`: depth in the high 24 bits, the stencil index in the low 8.
    DepthStencil24_8,
}

impl Type {
    /// The type of enumerant `ty` (`GL_INVALID_ENUM` for others).
    pub fn parse(ty: GLenum) -> Result<Self, GlError> {
        let s = |size, signed, float| Type::Scalar {
            size,
            signed,
            float,
        };
        let p = |size, widths, rev| Type::Packed { size, widths, rev };
        Ok(match ty {
            gl::BITMAP => Type::Bitmap,
            gl::UNSIGNED_BYTE => s(1, false, false),
            gl::BYTE => s(1, true, false),
            gl::UNSIGNED_SHORT => s(2, false, false),
            gl::SHORT => s(2, true, false),
            gl::UNSIGNED_INT => s(4, false, false),
            gl::INT => s(4, true, false),
            gl::FLOAT => s(4, false, true),
            gl::UNSIGNED_BYTE_3_3_2 => p(1, &[3, 3, 2], false),
            gl::UNSIGNED_BYTE_2_3_3_REV => p(1, &[3, 3, 2], true),
            gl::UNSIGNED_SHORT_5_6_5 => p(2, &[5, 6, 5], false),
            gl::UNSIGNED_SHORT_5_6_5_REV => p(2, &[5, 6, 5], true),
            gl::UNSIGNED_SHORT_4_4_4_4 => p(2, &[4, 4, 4, 4], false),
            gl::UNSIGNED_SHORT_4_4_4_4_REV => p(2, &[4, 4, 4, 4], true),
            gl::UNSIGNED_SHORT_5_5_5_1 => p(2, &[5, 5, 5, 1], false),
            gl::UNSIGNED_SHORT_1_5_5_5_REV => p(2, &[5, 5, 5, 1], true),
            gl::UNSIGNED_INT_8_8_8_8 => p(4, &[8, 8, 8, 8], false),
            gl::UNSIGNED_INT_8_8_8_8_REV => p(4, &[8, 8, 8, 8], true),
            gl::UNSIGNED_INT_10_10_10_2 => p(4, &[10, 10, 10, 2], false),
            gl::UNSIGNED_INT_2_10_10_10_REV => p(4, &[10, 10, 10, 2], true),
            gl::UNSIGNED_INT_24_8 => Type::DepthStencil24_8,
            _ => return Err(GlError::InvalidEnum),
        })
    }
}

/// Parses and cross-checks a format and type as `glDrawPixels`/`glReadPixels` do: unknown
/// values and `GL_BITMAP` with a non-index format are `GL_INVALID_ENUM`; a packed type with
/// a format table 3.8 does not pair it with (`GL_RGB` for `3_3_2` and `5_6_5`, a
/// 4-component format for the others) is `GL_INVALID_OPERATION`, as are packed types
/// with index and depth formats. `GL_DEPTH_STENCIL` takes only `GL_UNSIGNED_INT_24_8`
/// (`GL_INVALID_ENUM` otherwise, `EXT_packed_depth_stencil`), and that type only that format
/// (`GL_INVALID_OPERATION`, the packed types' rule, as Mesa reports it).
pub fn parse(format: GLenum, ty: GLenum) -> Result<(Format, Type), GlError> {
    let f = Format::parse(format)?;
    let t = Type::parse(ty)?;
    match (f, t) {
        (Format::DepthStencil, Type::DepthStencil24_8) => {}
        (Format::DepthStencil, _) => return Err(GlError::InvalidEnum),
        (_, Type::DepthStencil24_8) => return Err(GlError::InvalidOperation),
        (Format::ColorIndex | Format::Stencil, Type::Bitmap) => {}
        (_, Type::Bitmap) => return Err(GlError::InvalidEnum),
        (Format::Color(roles), Type::Packed { widths, .. }) => {
            // Table 3.8: the 3-component packed types go with `GL_RGB` only.
            let rgb_like = roles == [Role::R, Role::G, Role::B];
            let rgba_like = roles.len() == 4;
            if !(widths.len() == 3 && rgb_like || widths.len() == 4 && rgba_like) {
                return Err(GlError::InvalidOperation);
            }
        }
        (_, Type::Packed { .. }) => return Err(GlError::InvalidOperation),
        _ => {}
    }
    Ok((f, t))
}

/// A `glPixelStore` direction with its byte and bit order flags.
#[derive(Clone, Copy, Debug)]
pub struct Store<'a> {
    /// Alignment, row length and skips.
    pub layout: &'a PixelLayout,
    /// `*_SWAP_BYTES`.
    pub swap_bytes: bool,
    /// `*_LSB_FIRST` (bitmaps).
    pub lsb_first: bool,
}

/// Where the pixels of a `w x h` image lie in client memory.
#[derive(Clone, Copy, Debug)]
struct Addressing {
    /// Byte offset of pixel (0, 0) (for bitmaps, of its row; see `first_bit`).
    first: usize,
    /// Bytes per row.
    row: usize,
    /// Bytes per pixel (0 for bitmaps).
    pixel: usize,
    /// Bytes per element.
    elem: usize,
    /// Bitmaps: the bit index of pixel 0 within its row (`SKIP_PIXELS`).
    first_bit: usize,
    /// Bytes the image spans from the start of memory.
    end: usize,
}

impl Addressing {
    /// GL 2.1 section 3.6.4's addressing (equation 3.1 and the bitmap rule); `None` when the
    /// layout overflows.
    fn new(store: &Store, w: usize, h: usize, format: Format, ty: Type) -> Option<Self> {
        let l = store.layout;
        let skip = |v: i32| v.max(0) as usize;
        let align = l.alignment.clamp(1, 8) as usize;
        let row_len = if l.row_length > 0 {
            l.row_length as usize
        } else {
            w
        };
        if ty == Type::Bitmap {
            let row = row_len.div_ceil(8).div_ceil(align).checked_mul(align)?;
            let first = skip(l.skip_rows).checked_mul(row)?;
            let first_bit = skip(l.skip_pixels);
            let end = if w == 0 || h == 0 {
                0
            } else {
                first
                    .checked_add((h - 1).checked_mul(row)?)?
                    .checked_add(first_bit.checked_add(w)?.div_ceil(8))?
            };
            return Some(Self {
                first,
                row,
                pixel: 0,
                elem: 0,
                first_bit,
                end,
            });
        }
        let (elem, per_pixel) = match ty {
            Type::Scalar { size, .. } => (size, format.components()),
            Type::Packed { size, .. } => (size, 1),
            Type::DepthStencil24_8 => (4, 1),
            Type::Bitmap => (1, 1),
        };
        let pixel = elem * per_pixel;
        let row_bytes = pixel.checked_mul(row_len)?;
        let row = if elem >= align {
            row_bytes
        } else {
            row_bytes.div_ceil(align).checked_mul(align)?
        };
        let first = skip(l.skip_rows)
            .checked_mul(row)?
            .checked_add(skip(l.skip_pixels).checked_mul(pixel)?)?;
        let end = if w == 0 || h == 0 {
            0
        } else {
            first
                .checked_add((h - 1).checked_mul(row)?)?
                .checked_add(w.checked_mul(pixel)?)?
        };
        Some(Self {
            first,
            row,
            pixel,
            elem,
            first_bit: 0,
            end,
        })
    }

    fn at(&self, i: usize, j: usize) -> usize {
        self.first + j * self.row + i * self.pixel
    }

    fn bit(&self, i: usize, j: usize, lsb_first: bool) -> (usize, u8) {
        let b = self.first_bit + i;
        let byte = self.first + j * self.row + b / 8;
        let bit = if lsb_first { b % 8 } else { 7 - b % 8 };
        (byte, 1u8 << bit)
    }
}

/// The bytes a `w x h` image of `format`/`ty` spans under `store` (what a caller must
/// provide or receive); `GL_OUT_OF_MEMORY` when that does not fit in memory.
pub fn image_bytes(
    store: &Store,
    w: usize,
    h: usize,
    format: Format,
    ty: Type,
) -> Result<usize, GlError> {
    Addressing::new(store, w, h, format, ty)
        .map(|a| a.end)
        .ok_or(GlError::OutOfMemory)
}

/// [`image_bytes`] rounded up to whole rows: the size of a buffer holding `h` full rows
/// after the skipped ones.
pub fn image_bytes_rows(
    store: &Store,
    w: usize,
    h: usize,
    format: Format,
    ty: Type,
) -> Result<usize, GlError> {
    let a = Addressing::new(store, w, h, format, ty).ok_or(GlError::OutOfMemory)?;
    if a.end == 0 {
        return Ok(0);
    }
    (store.layout.skip_rows.max(0) as usize)
        .checked_add(h)
        .and_then(|rows| rows.checked_mul(a.row))
        .map(|v| v.max(a.end))
        .ok_or(GlError::OutOfMemory)
}

/// Where a `w x h x d` image lies in client memory: the images of section 3.8.1 (each of
/// `IMAGE_HEIGHT` rows, or `h`, after `SKIP_IMAGES` of them), each laid out as a 2D image.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Volume {
    /// Byte offset of pixel (0, 0, 0).
    pub first: usize,
    /// Bytes per row.
    pub row: usize,
    /// Bytes per image.
    pub image: usize,
    /// Bytes the image spans from the start of memory (0 for an empty image).
    pub end: usize,
}

/// The [`Volume`] of a `w x h x d` image of `format`/`ty` under `store`; `None` when the
/// layout overflows.
pub fn volume(
    store: &Store,
    (w, h, d): (usize, usize, usize),
    format: Format,
    ty: Type,
) -> Option<Volume> {
    let a = Addressing::new(store, w, h, format, ty)?;
    let l = store.layout;
    let rows = if l.image_height > 0 {
        l.image_height as usize
    } else {
        h
    };
    let image = a.row.checked_mul(rows)?;
    let skipped = (l.skip_images.max(0) as usize).checked_mul(image)?;
    let end = if a.end == 0 || d == 0 {
        0
    } else {
        skipped
            .checked_add((d - 1).checked_mul(image)?)?
            .checked_add(a.end)?
    };
    Some(Volume {
        first: skipped.checked_add(a.first)?,
        row: a.row,
        image,
        end,
    })
}

/// [`unpack`] of a `w x h x d` image (texture uploads): the groups of image 0, then image 1,
/// and so on. A slice shorter than the span is `GL_INVALID_VALUE`.
pub fn unpack_volume(
    store: &Store,
    (w, h, d): (usize, usize, usize),
    format: Format,
    ty: Type,
    bytes: &[u8],
) -> Result<Groups, GlError> {
    if d == 0 {
        return unpack(store, (0, 0), format, ty, bytes);
    }
    let v = volume(store, (w, h, d), format, ty).ok_or(GlError::OutOfMemory)?;
    if v.end > bytes.len() {
        return Err(GlError::InvalidValue);
    }
    let skipped = v.first - Addressing::new(store, w, h, format, ty).map_or(0, |a| a.first);
    let mut out = unpack(
        store,
        (w, h),
        format,
        ty,
        bytes.get(skipped..).unwrap_or(&[]),
    )?;
    for z in 1..d {
        let at = skipped + z * v.image;
        let next = unpack(store, (w, h), format, ty, bytes.get(at..).unwrap_or(&[]))?;
        match (&mut out, next) {
            (Groups::Color(a), Groups::Color(b)) => a.extend(b),
            (Groups::Index(a), Groups::Index(b)) => a.extend(b),
            (Groups::Depth(a), Groups::Depth(b)) => a.extend(b),
            (Groups::DepthStencil(a), Groups::DepthStencil(b)) => a.extend(b),
            _ => return Err(GlError::InvalidOperation),
        }
    }
    Ok(out)
}

/// The offset of pixel (0, 0) and the row stride in bytes of a `GL_RGBA`/`GL_UNSIGNED_BYTE`
/// image `w` pixels wide.
pub fn rgba8_rows(store: &Store, w: usize) -> Result<(usize, usize), GlError> {
    let rgba = Format::Color(&[Role::R, Role::G, Role::B, Role::A]);
    let a = Addressing::new(store, w, 1, rgba, Type::parse(gl::UNSIGNED_BYTE)?)
        .ok_or(GlError::OutOfMemory)?;
    Ok((a.first, a.row))
}

/// Pixels read from client memory.
#[derive(Clone, Debug, PartialEq)]
pub enum Groups {
    /// RGBA groups (missing colour components 0, missing alpha 1, luminance in R, G and B).
    Color(Vec<[f64; 4]>),
    /// Colour or stencil indices.
    Index(Vec<i64>),
    /// Depth values, unclamped.
    Depth(Vec<f64>),
    /// Depth values and stencil indices (`GL_DEPTH_STENCIL`).
    DepthStencil(Vec<(f64, i64)>),
}

/// The largest 24-bit depth value, the divisor of `GL_UNSIGNED_INT_24_8`'s depth field.
const D24_MAX: f64 = 16_777_215.0;

fn read_elem(bytes: &[u8], at: usize, size: usize, swap: bool) -> u32 {
    let mut b = [0u8; 4];
    b[..size].copy_from_slice(&bytes[at..at + size]);
    if swap {
        b[..size].reverse();
    }
    match size {
        1 => u32::from(b[0]),
        2 => u32::from(u16::from_ne_bytes([b[0], b[1]])),
        _ => u32::from_ne_bytes(b),
    }
}

fn write_elem(bytes: &mut [u8], at: usize, size: usize, swap: bool, v: u32) {
    let mut b = [0u8; 4];
    match size {
        1 => b[0] = v as u8,
        2 => b[..2].copy_from_slice(&(v as u16).to_ne_bytes()),
        _ => b = v.to_ne_bytes(),
    }
    if swap {
        b[..size].reverse();
    }
    bytes[at..at + size].copy_from_slice(&b[..size]);
}

/// A scalar element as a normalised value (colour and depth components).
fn normalized(raw: u32, size: usize, signed: bool, float: bool) -> f64 {
    if float {
        return f32::from_bits(raw).into();
    }
    let bits = 8 * size as u32;
    if signed {
        let v = (i64::from(raw) << (64 - bits)) >> (64 - bits);
        let max = ((1u64 << (bits - 1)) - 1) as f64;
        ((v as f64) / max).max(-1.0)
    } else {
        f64::from(raw) / ((1u64 << bits) - 1) as f64
    }
}

/// A scalar element as an index.
fn index(raw: u32, size: usize, signed: bool, float: bool) -> i64 {
    if float {
        return f32::from_bits(raw) as i64;
    }
    let bits = 8 * size as u32;
    if signed {
        (i64::from(raw) << (64 - bits)) >> (64 - bits)
    } else {
        i64::from(raw)
    }
}

/// The fields of a packed element, in component order.
fn unpack_fields(raw: u32, size: usize, widths: &[u32], rev: bool) -> [f64; 4] {
    let mut out = [0.0; 4];
    let mut shift = if rev { 0 } else { 8 * size as u32 };
    for (k, &w) in widths.iter().enumerate() {
        if !rev {
            shift -= w;
        }
        let max = (1u32 << w) - 1;
        out[k] = f64::from((raw >> shift) & max) / f64::from(max);
        if rev {
            shift += w;
        }
    }
    out
}

fn pack_fields(c: &[f64], size: usize, widths: &[u32], rev: bool) -> u32 {
    let mut v = 0u32;
    let mut shift = if rev { 0 } else { 8 * size as u32 };
    for (k, &w) in widths.iter().enumerate() {
        if !rev {
            shift -= w;
        }
        let max = (1u32 << w) - 1;
        let f = (c[k].clamp(0.0, 1.0) * f64::from(max)).round() as u32;
        v |= (f & max) << shift;
        if rev {
            shift += w;
        }
    }
    v
}

/// An RGBA group from a pixel's components in format order.
fn expand(roles: &[Role], comps: &[f64]) -> [f64; 4] {
    let mut c = [0.0, 0.0, 0.0, 1.0];
    for (r, &v) in roles.iter().zip(comps) {
        match r {
            Role::R => c[0] = v,
            Role::G => c[1] = v,
            Role::B => c[2] = v,
            Role::A => c[3] = v,
            Role::L => {
                c[0] = v;
                c[1] = v;
                c[2] = v;
            }
        }
    }
    c
}

/// Reads a `w x h` image (rows bottom first) of `format`/`ty` from `bytes`. A slice shorter
/// than the image's span is `GL_INVALID_VALUE`.
pub fn unpack(
    store: &Store,
    (w, h): (usize, usize),
    format: Format,
    ty: Type,
    bytes: &[u8],
) -> Result<Groups, GlError> {
    let a = Addressing::new(store, w, h, format, ty).ok_or(GlError::OutOfMemory)?;
    if a.end > bytes.len() {
        return Err(GlError::InvalidValue);
    }
    let n = w * h;
    let swap = store.swap_bytes;
    if ty == Type::Bitmap {
        let mut out = Vec::with_capacity(n);
        for j in 0..h {
            for i in 0..w {
                let (byte, mask) = a.bit(i, j, store.lsb_first);
                out.push(i64::from(bytes[byte] & mask != 0));
            }
        }
        return Ok(Groups::Index(out));
    }
    match (format, ty) {
        (Format::Color(roles), Type::Packed { size, widths, rev }) => {
            let mut out = Vec::with_capacity(n);
            for j in 0..h {
                for i in 0..w {
                    let raw = read_elem(bytes, a.at(i, j), size, swap);
                    out.push(expand(roles, &unpack_fields(raw, size, widths, rev)));
                }
            }
            Ok(Groups::Color(out))
        }
        (
            Format::Color(roles),
            Type::Scalar {
                size,
                signed,
                float,
            },
        ) => {
            let mut out = Vec::with_capacity(n);
            let mut comps = [0.0f64; 4];
            for j in 0..h {
                for i in 0..w {
                    let at = a.at(i, j);
                    for (k, c) in comps.iter_mut().take(roles.len()).enumerate() {
                        let raw = read_elem(bytes, at + k * a.elem, size, swap);
                        *c = normalized(raw, size, signed, float);
                    }
                    out.push(expand(roles, &comps[..roles.len()]));
                }
            }
            Ok(Groups::Color(out))
        }
        (
            Format::Depth,
            Type::Scalar {
                size,
                signed,
                float,
            },
        ) => {
            let mut out = Vec::with_capacity(n);
            for j in 0..h {
                for i in 0..w {
                    let raw = read_elem(bytes, a.at(i, j), size, swap);
                    out.push(normalized(raw, size, signed, float));
                }
            }
            Ok(Groups::Depth(out))
        }
        (
            Format::ColorIndex | Format::Stencil,
            Type::Scalar {
                size,
                signed,
                float,
            },
        ) => {
            let mut out = Vec::with_capacity(n);
            for j in 0..h {
                for i in 0..w {
                    let raw = read_elem(bytes, a.at(i, j), size, swap);
                    out.push(index(raw, size, signed, float));
                }
            }
            Ok(Groups::Index(out))
        }
        (Format::DepthStencil, Type::DepthStencil24_8) => {
            let mut out = Vec::with_capacity(n);
            for j in 0..h {
                for i in 0..w {
                    let raw = read_elem(bytes, a.at(i, j), 4, swap);
                    out.push((f64::from(raw >> 8) / D24_MAX, i64::from(raw & 0xff)));
                }
            }
            Ok(Groups::DepthStencil(out))
        }
        // `parse` rejects the other combinations.
        _ => Err(GlError::InvalidOperation),
    }
}

/// Writes a `w x h` image (rows bottom first) of `format`/`ty` into `bytes`, touching only
/// the bytes (for bitmaps, the bits) the image addresses. Colour groups must be clamped
/// already; `Groups::Color` is required for colour formats, `Index` for index formats and
/// `Depth` for depth. A slice shorter than the span is `GL_INVALID_VALUE`.
pub fn pack(
    store: &Store,
    (w, h): (usize, usize),
    format: Format,
    ty: Type,
    groups: &Groups,
    bytes: &mut [u8],
) -> Result<(), GlError> {
    let a = Addressing::new(store, w, h, format, ty).ok_or(GlError::OutOfMemory)?;
    if a.end > bytes.len() {
        return Err(GlError::InvalidValue);
    }
    let swap = store.swap_bytes;
    let scalar = |v: f64, size: usize, signed: bool, float: bool| -> u32 {
        if float {
            return (v as f32).to_bits();
        }
        let bits = 8 * size as u32;
        if signed {
            let max = ((1u64 << (bits - 1)) - 1) as f64;
            ((v.clamp(-1.0, 1.0) * max).round() as i64) as u32
        } else {
            let max = ((1u64 << bits) - 1) as f64;
            (v.clamp(0.0, 1.0) * max).round() as u32
        }
    };
    match (format, ty, groups) {
        (Format::ColorIndex | Format::Stencil, Type::Bitmap, Groups::Index(v)) => {
            for j in 0..h {
                for i in 0..w {
                    let (byte, mask) = a.bit(i, j, store.lsb_first);
                    if v[j * w + i] & 1 != 0 {
                        bytes[byte] |= mask;
                    } else {
                        bytes[byte] &= !mask;
                    }
                }
            }
        }
        (Format::Color(roles), _, Groups::Color(v)) => {
            for j in 0..h {
                for i in 0..w {
                    let c = v[j * w + i];
                    let mut comps = [0.0f64; 4];
                    for (k, r) in roles.iter().enumerate() {
                        comps[k] = match r {
                            Role::R => c[0],
                            Role::G => c[1],
                            Role::B => c[2],
                            Role::A => c[3],
                            Role::L => (c[0] + c[1] + c[2]).clamp(0.0, 1.0),
                        };
                    }
                    let at = a.at(i, j);
                    match ty {
                        Type::Packed { size, widths, rev } => {
                            let raw = pack_fields(&comps, size, widths, rev);
                            write_elem(bytes, at, size, swap, raw);
                        }
                        Type::Scalar {
                            size,
                            signed,
                            float,
                        } => {
                            for (k, &f) in comps.iter().take(roles.len()).enumerate() {
                                let raw = scalar(f, size, signed, float);
                                write_elem(bytes, at + k * size, size, swap, raw);
                            }
                        }
                        Type::Bitmap | Type::DepthStencil24_8 => {
                            return Err(GlError::InvalidOperation)
                        }
                    }
                }
            }
        }
        (
            Format::Depth,
            Type::Scalar {
                size,
                signed,
                float,
            },
            Groups::Depth(v),
        ) => {
            for j in 0..h {
                for i in 0..w {
                    let raw = scalar(v[j * w + i], size, signed, float);
                    write_elem(bytes, a.at(i, j), size, swap, raw);
                }
            }
        }
        (
            Format::ColorIndex | Format::Stencil,
            Type::Scalar {
                size,
                signed,
                float,
            },
            Groups::Index(v),
        ) => {
            let bits = 8 * size as u32;
            let mask = if signed {
                (1i64 << (bits - 1)) - 1
            } else {
                ((1u64 << bits) - 1) as i64
            };
            for j in 0..h {
                for i in 0..w {
                    let x = v[j * w + i];
                    let raw = if float {
                        (x as f32).to_bits()
                    } else {
                        (x & mask) as u32
                    };
                    write_elem(bytes, a.at(i, j), size, swap, raw);
                }
            }
        }
        (Format::DepthStencil, Type::DepthStencil24_8, Groups::DepthStencil(v)) => {
            for j in 0..h {
                for i in 0..w {
                    let (d, s) = v[j * w + i];
                    let depth = (d.clamp(0.0, 1.0) * D24_MAX).round() as u32;
                    let raw = depth << 8 | (s & 0xff) as u32;
                    write_elem(bytes, a.at(i, j), 4, swap, raw);
                }
            }
        }
        _ => return Err(GlError::InvalidOperation),
    }
    Ok(())
}
