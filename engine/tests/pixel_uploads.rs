//! Texture uploads of every format and type GL 2.1 allows (section 3.8.1 with tables
//! 3.5-3.8 and the packed layouts of tables 3.11-3.13), and `GL_DEPTH_STENCIL` pixel
//! transfers (`EXT_packed_depth_stencil`): uploads, `glGetTexImage`, `glReadPixels`,
//! `glDrawPixels` and `glCopyPixels` of `GL_UNSIGNED_INT_24_8`.
//!
//! Expected values are computed here from the conversion rules: an unsigned `b`-bit
//! component `c` is `c / (2^b - 1)`, a signed one `max(c / (2^(b-1) - 1), -1)` (the GL 4.2
//! rule Mesa follows; GL 2.1 writes `(2c + 1) / (2^b - 1)`), floats as they are; the
//! components go to R, G, B, A by the format (luminance to R, G and B; missing colour 0,
//! missing alpha 1). Images are uploaded into `GL_RGBA32F` so that storage does not round,
//! and read back with `glGetTexImage` as `GL_RGBA`/`GL_FLOAT`.

use tessera_engine::{gl, Context, GlError, Pixels};

/// Uploads a `w x h` image into a fresh `GL_RGBA32F` texture and reads it back as RGBA
/// floats, or the error the upload recorded.
fn upload_rgba32f(
    c: &mut Context,
    (w, h): (i32, i32),
    format: u32,
    ty: u32,
    data: &[u8],
) -> Result<Vec<[f32; 4]>, GlError> {
    let t = c.gen_textures(1)[0];
    c.bind_texture(gl::TEXTURE_2D, t);
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGBA32F as i32,
        w,
        h,
        0,
        format,
        ty,
        Pixels::U8(data),
    );
    if let Some(e) = c.get_error() {
        return Err(e);
    }
    Ok(read_back(c))
}

/// The bound 2D texture's level 0 as RGBA floats.
fn read_back(c: &mut Context) -> Vec<[f32; 4]> {
    let b = c.get_tex_image(gl::TEXTURE_2D, 0, gl::RGBA, gl::FLOAT);
    assert_eq!(c.get_error(), None);
    b.chunks_exact(16)
        .map(|p| {
            let f = |k: usize| f32::from_ne_bytes([p[k], p[k + 1], p[k + 2], p[k + 3]]);
            [f(0), f(4), f(8), f(12)]
        })
        .collect()
}

/// Which RGBA slot each component of a format goes to (4: luminance, R, G and B).
fn slots(format: u32) -> &'static [usize] {
    match format {
        gl::RED => &[0],
        gl::GREEN => &[1],
        gl::BLUE => &[2],
        gl::ALPHA => &[3],
        gl::RGB => &[0, 1, 2],
        gl::BGR => &[2, 1, 0],
        gl::RGBA => &[0, 1, 2, 3],
        gl::BGRA => &[2, 1, 0, 3],
        gl::LUMINANCE => &[4],
        gl::LUMINANCE_ALPHA => &[4, 3],
        _ => unreachable!("not a colour format"),
    }
}

/// An RGBA group from components in format order.
fn expand(format: u32, comps: &[f64]) -> [f32; 4] {
    let mut c = [0.0f64, 0.0, 0.0, 1.0];
    for (&s, &v) in slots(format).iter().zip(comps) {
        if s == 4 {
            c[0] = v;
            c[1] = v;
            c[2] = v;
        } else {
            c[s] = v;
        }
    }
    c.map(|v| v as f32)
}

const COLOR_FORMATS: [u32; 10] = [
    gl::RED,
    gl::GREEN,
    gl::BLUE,
    gl::ALPHA,
    gl::RGB,
    gl::BGR,
    gl::RGBA,
    gl::BGRA,
    gl::LUMINANCE,
    gl::LUMINANCE_ALPHA,
];

/// Element `k` of the test image of a scalar type, as raw bits and the value it stands for:
/// the extremes first, then a spread of values.
fn scalar_element(ty: u32, k: usize) -> (u32, f64) {
    let pick = |extremes: &[i64], lo: i64, hi: i64| -> i64 {
        if k < extremes.len() {
            extremes[k]
        } else {
            lo + ((k as i64 * 2_654_435_761) % (hi - lo + 1)).abs()
        }
    };
    match ty {
        gl::UNSIGNED_BYTE => {
            let v = pick(&[0, 255, 1, 128], 0, 255);
            (v as u32, v as f64 / 255.0)
        }
        gl::BYTE => {
            let v = pick(&[-128, -127, 127, 0, -1], -128, 127);
            (v as i8 as u8 as u32, (v as f64 / 127.0).max(-1.0))
        }
        gl::UNSIGNED_SHORT => {
            let v = pick(&[0, 65535, 1, 32768], 0, 65535);
            (v as u32, v as f64 / 65535.0)
        }
        gl::SHORT => {
            let v = pick(&[-32768, -32767, 32767, 0], -32768, 32767);
            (v as i16 as u16 as u32, (v as f64 / 32767.0).max(-1.0))
        }
        gl::UNSIGNED_INT => {
            let v = pick(&[0, 4_294_967_295, 1, 2_147_483_648], 0, 4_294_967_295);
            (v as u32, v as f64 / 4_294_967_295.0)
        }
        gl::INT => {
            let v = pick(
                &[-2_147_483_648, -2_147_483_647, 2_147_483_647, 0],
                -2_147_483_648,
                2_147_483_647,
            );
            (v as i32 as u32, (v as f64 / 2_147_483_647.0).max(-1.0))
        }
        gl::FLOAT => {
            let v = [0.0f32, 1.0, -2.5, 0.125, 1e-3, 7.0][k % 6] + k as f32 / 64.0;
            (v.to_bits(), f64::from(v))
        }
        _ => unreachable!(),
    }
}

fn type_size(ty: u32) -> usize {
    match ty {
        gl::UNSIGNED_BYTE | gl::BYTE => 1,
        gl::UNSIGNED_SHORT | gl::SHORT => 2,
        _ => 4,
    }
}

fn push_elem(out: &mut Vec<u8>, raw: u32, size: usize) {
    match size {
        1 => out.push(raw as u8),
        2 => out.extend_from_slice(&(raw as u16).to_ne_bytes()),
        _ => out.extend_from_slice(&raw.to_ne_bytes()),
    }
}

/// Every colour format with every scalar type, 3x2 pixels, alignment 1: the values read
/// back equal the conversion of the raw elements. Tolerance: none beyond f32 rounding —
/// the engine and this test each round the same f64 quotient once to f32, so the values
/// are compared exactly.
#[test]
fn every_colour_format_with_every_scalar_type() {
    let mut c = Context::new();
    c.pixel_store_i(gl::UNPACK_ALIGNMENT, 1);
    let types = [
        gl::UNSIGNED_BYTE,
        gl::BYTE,
        gl::UNSIGNED_SHORT,
        gl::SHORT,
        gl::UNSIGNED_INT,
        gl::INT,
        gl::FLOAT,
    ];
    let (w, h) = (3, 2);
    for format in COLOR_FORMATS {
        let n = slots(format).len();
        for ty in types {
            let mut data = Vec::new();
            let mut want = Vec::new();
            for p in 0..(w * h) as usize {
                let mut comps = Vec::new();
                for k in 0..n {
                    let (raw, v) = scalar_element(ty, p * n + k);
                    push_elem(&mut data, raw, type_size(ty));
                    comps.push(v);
                }
                want.push(expand(format, &comps));
            }
            let got = upload_rgba32f(&mut c, (w, h), format, ty, &data)
                .unwrap_or_else(|e| panic!("format {format:#x} type {ty:#x}: {e:?}"));
            assert_eq!(got, want, "format {format:#x} type {ty:#x}");
        }
    }
}

/// The packed types: component bit widths and their shifts in the element, written out from
/// tables 3.11-3.13 (the first component in the high bits, or in the low bits for `_REV`).
const PACKED: [(u32, usize, &[u32], &[u32]); 12] = [
    (gl::UNSIGNED_BYTE_3_3_2, 1, &[3, 3, 2], &[5, 2, 0]),
    (gl::UNSIGNED_BYTE_2_3_3_REV, 1, &[3, 3, 2], &[0, 3, 6]),
    (gl::UNSIGNED_SHORT_5_6_5, 2, &[5, 6, 5], &[11, 5, 0]),
    (gl::UNSIGNED_SHORT_5_6_5_REV, 2, &[5, 6, 5], &[0, 5, 11]),
    (gl::UNSIGNED_SHORT_4_4_4_4, 2, &[4, 4, 4, 4], &[12, 8, 4, 0]),
    (
        gl::UNSIGNED_SHORT_4_4_4_4_REV,
        2,
        &[4, 4, 4, 4],
        &[0, 4, 8, 12],
    ),
    (gl::UNSIGNED_SHORT_5_5_5_1, 2, &[5, 5, 5, 1], &[11, 6, 1, 0]),
    (
        gl::UNSIGNED_SHORT_1_5_5_5_REV,
        2,
        &[5, 5, 5, 1],
        &[0, 5, 10, 15],
    ),
    (gl::UNSIGNED_INT_8_8_8_8, 4, &[8, 8, 8, 8], &[24, 16, 8, 0]),
    (
        gl::UNSIGNED_INT_8_8_8_8_REV,
        4,
        &[8, 8, 8, 8],
        &[0, 8, 16, 24],
    ),
    (
        gl::UNSIGNED_INT_10_10_10_2,
        4,
        &[10, 10, 10, 2],
        &[22, 12, 2, 0],
    ),
    (
        gl::UNSIGNED_INT_2_10_10_10_REV,
        4,
        &[10, 10, 10, 2],
        &[0, 10, 20, 30],
    ),
];

/// Every packed type with each format table 3.8 pairs it with, bit by bit: every field
/// takes each of its values (0 to 2^b - 1) in turn, in its own pixel, and reads back as
/// `field / (2^b - 1)` in the format's component. Compared exactly, as above.
#[test]
fn packed_types_bit_by_bit() {
    let mut c = Context::new();
    c.pixel_store_i(gl::UNPACK_ALIGNMENT, 1);
    for (ty, size, widths, shifts) in PACKED {
        let formats: &[u32] = if widths.len() == 3 {
            &[gl::RGB]
        } else {
            &[gl::RGBA, gl::BGRA]
        };
        for &format in formats {
            for (field, &bits) in widths.iter().enumerate() {
                let max = (1u32 << bits) - 1;
                let mut data = Vec::new();
                let mut want = Vec::new();
                for v in 0..=max {
                    // The other fields hold their maximum, so a field that leaks into its
                    // neighbours shows.
                    let mut raw = 0u32;
                    let mut comps = Vec::new();
                    for (k, (&b, &s)) in widths.iter().zip(shifts).enumerate() {
                        let f = if k == field { v } else { (1 << b) - 1 };
                        raw |= f << s;
                        comps.push(f64::from(f) / f64::from((1u32 << b) - 1));
                    }
                    push_elem(&mut data, raw, size);
                    want.push(expand(format, &comps));
                }
                let w = (max + 1) as i32;
                let got = upload_rgba32f(&mut c, (w, 1), format, ty, &data)
                    .unwrap_or_else(|e| panic!("type {ty:#x} format {format:#x}: {e:?}"));
                assert_eq!(got, want, "type {ty:#x} format {format:#x} field {field}");
            }
        }
    }
}

/// The unpack state applies to every type: `GL_UNPACK_SWAP_BYTES` on 16- and 32-bit
/// elements, row length, skipped pixels and rows, alignment padding of 2-byte rows.
#[test]
fn pixel_store_with_wide_and_packed_types() {
    let mut c = Context::new();
    // 5_6_5, big-endian in memory with SWAP_BYTES: pure red, then pure blue.
    c.pixel_store_i(gl::UNPACK_SWAP_BYTES, 1);
    c.pixel_store_i(gl::UNPACK_ALIGNMENT, 1);
    let mut data = Vec::new();
    for raw in [0xf800u16, 0x001f] {
        let mut b = raw.to_ne_bytes();
        b.reverse();
        data.extend_from_slice(&b);
    }
    let got = upload_rgba32f(&mut c, (2, 1), gl::RGB, gl::UNSIGNED_SHORT_5_6_5, &data).unwrap();
    assert_eq!(got, [[1.0, 0.0, 0.0, 1.0], [0.0, 0.0, 1.0, 1.0]]);
    // Swapped floats.
    let mut data = Vec::new();
    for v in [0.25f32, -3.0] {
        let mut b = v.to_ne_bytes();
        b.reverse();
        data.extend_from_slice(&b);
    }
    let got = upload_rgba32f(&mut c, (1, 1), gl::LUMINANCE_ALPHA, gl::FLOAT, &data).unwrap();
    assert_eq!(got, [[0.25, 0.25, 0.25, -3.0]]);
    c.pixel_store_i(gl::UNPACK_SWAP_BYTES, 0);
    // A 2x2 window of a 3-wide image of unsigned shorts (LUMINANCE), one pixel and one row
    // skipped, rows padded to 8 bytes by the alignment: element (i, j) of the client image
    // is 1000 * j + i, at byte 8 * j + 2 * i.
    c.pixel_store_i(gl::UNPACK_ALIGNMENT, 8);
    c.pixel_store_i(gl::UNPACK_ROW_LENGTH, 3);
    c.pixel_store_i(gl::UNPACK_SKIP_PIXELS, 1);
    c.pixel_store_i(gl::UNPACK_SKIP_ROWS, 1);
    let mut data = vec![0u8; 8 * 3];
    for j in 0..3 {
        for i in 0..3 {
            let v = (1000 * j + i) as u16;
            data[8 * j + 2 * i..8 * j + 2 * i + 2].copy_from_slice(&v.to_ne_bytes());
        }
    }
    let got = upload_rgba32f(&mut c, (2, 2), gl::LUMINANCE, gl::UNSIGNED_SHORT, &data).unwrap();
    let l = |v: u16| {
        let f = (f64::from(v) / 65535.0) as f32;
        [f, f, f, 1.0]
    };
    assert_eq!(got, [l(1001), l(1002), l(2001), l(2002)]);
    // One byte short of the last pixel: GL_INVALID_VALUE (the slice is the client memory).
    assert_eq!(
        upload_rgba32f(
            &mut c,
            (2, 2),
            gl::LUMINANCE,
            gl::UNSIGNED_SHORT,
            &data[..8 * 2 + 2 * 3 - 1]
        ),
        Err(GlError::InvalidValue)
    );
}

/// 3D uploads of a non-byte type under `GL_UNPACK_IMAGE_HEIGHT` and `GL_UNPACK_SKIP_IMAGES`,
/// and a sub-image of a packed type into an 8-bit texture (quantised to k / 255, which
/// 4-bit values times 17 are exactly).
#[test]
fn volumes_and_sub_images() {
    let mut c = Context::new();
    c.pixel_store_i(gl::UNPACK_ALIGNMENT, 1);
    c.pixel_store_i(gl::UNPACK_IMAGE_HEIGHT, 3);
    c.pixel_store_i(gl::UNPACK_SKIP_IMAGES, 1);
    // 1x2x2 of ALPHA/BYTE in images of 3 rows, after one skipped image: the texel (0, y, z)
    // comes from byte 3 * (z + 1) + y.
    let data: Vec<u8> = (0..9).map(|k| (10 * k) as i8 as u8).collect();
    let t = c.gen_textures(1)[0];
    c.bind_texture(gl::TEXTURE_3D, t);
    c.tex_image_3d(
        gl::TEXTURE_3D,
        0,
        gl::ALPHA32F as i32,
        1,
        2,
        2,
        0,
        gl::ALPHA,
        gl::BYTE,
        Pixels::U8(&data),
    );
    assert_eq!(c.get_error(), None);
    let img = c.get_tex_image(gl::TEXTURE_3D, 0, gl::ALPHA, gl::FLOAT);
    let got: Vec<f32> = img
        .chunks_exact(4)
        .map(|b| f32::from_ne_bytes([b[0], b[1], b[2], b[3]]))
        .collect();
    let a = |k: i32| (f64::from(10 * k) / 127.0) as f32;
    assert_eq!(got, [a(3), a(4), a(6), a(7)]);
    c.pixel_store_i(gl::UNPACK_IMAGE_HEIGHT, 0);
    c.pixel_store_i(gl::UNPACK_SKIP_IMAGES, 0);

    let t = c.gen_textures(1)[0];
    c.bind_texture(gl::TEXTURE_2D, t);
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGBA8 as i32,
        2,
        1,
        0,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        Pixels::U8(&[0; 8]),
    );
    // BGRA 4_4_4_4_REV: B in bits 0-3, G 4-7, R 8-11, A 12-15.
    let raw: u16 = 0x1 | 0x2 << 4 | 0x3 << 8 | 0xf << 12;
    c.tex_sub_image_2d(
        gl::TEXTURE_2D,
        0,
        1,
        0,
        1,
        1,
        gl::BGRA,
        gl::UNSIGNED_SHORT_4_4_4_4_REV,
        Pixels::U8(&raw.to_ne_bytes()),
    );
    assert_eq!(c.get_error(), None);
    let got = c.get_tex_image(gl::TEXTURE_2D, 0, gl::RGBA, gl::UNSIGNED_BYTE);
    assert_eq!(got, [0, 0, 0, 0, 0x33, 0x22, 0x11, 0xff]);
}

/// The errors of table 3.8's pairing and section 3.8.1's format rules (those of the
/// packed types, `GL_DEPTH_STENCIL` and `GL_BITMAP` checked against Mesa's llvmpipe,
/// `libOSMesa.so.8`, by a C program run while writing this test: the same errors).
#[test]
fn upload_errors() {
    let mut c = Context::new();
    let px = [0u8; 64];
    let mut up = |internal: u32, format: u32, ty: u32, data: Pixels| {
        let t = c.gen_textures(1)[0];
        c.bind_texture(gl::TEXTURE_2D, t);
        c.tex_image_2d(
            gl::TEXTURE_2D,
            0,
            internal as i32,
            1,
            1,
            0,
            format,
            ty,
            data,
        );
        c.get_error()
    };
    let u8s = Pixels::U8(&px);
    assert_eq!(
        up(gl::RGBA, gl::RGBA, gl::BITMAP, u8s),
        Some(GlError::InvalidEnum)
    );
    assert_eq!(
        up(gl::RGBA, gl::STENCIL_INDEX, gl::UNSIGNED_BYTE, u8s),
        Some(GlError::InvalidEnum)
    );
    assert_eq!(
        up(gl::RGBA, gl::RGBA, 0x1234, u8s),
        Some(GlError::InvalidEnum)
    );
    assert_eq!(
        up(gl::RGBA, gl::RGBA, gl::UNSIGNED_SHORT_5_6_5, u8s),
        Some(GlError::InvalidOperation)
    );
    assert_eq!(
        up(gl::RGBA, gl::BGR, gl::UNSIGNED_SHORT_5_6_5, u8s),
        Some(GlError::InvalidOperation)
    );
    assert_eq!(
        up(gl::RGBA, gl::RGB, gl::UNSIGNED_INT_8_8_8_8, u8s),
        Some(GlError::InvalidOperation)
    );
    assert_eq!(
        up(gl::RGBA, gl::RGBA, gl::UNSIGNED_INT_24_8, u8s),
        Some(GlError::InvalidOperation)
    );
    assert_eq!(
        up(
            gl::DEPTH24_STENCIL8,
            gl::DEPTH_STENCIL,
            gl::UNSIGNED_INT,
            u8s
        ),
        Some(GlError::InvalidEnum)
    );
    assert_eq!(
        up(gl::RGBA8, gl::DEPTH_STENCIL, gl::UNSIGNED_INT_24_8, u8s),
        Some(GlError::InvalidOperation)
    );
    assert_eq!(
        up(gl::DEPTH24_STENCIL8, gl::RGBA, gl::UNSIGNED_BYTE, u8s),
        Some(GlError::InvalidOperation)
    );
    // Float slices go with GL_FLOAT only.
    assert_eq!(
        up(
            gl::RGBA,
            gl::RGBA,
            gl::UNSIGNED_BYTE,
            Pixels::F32(&[0.0; 4])
        ),
        Some(GlError::InvalidOperation)
    );
    // A depth-stencil image takes depth data too (GL 3.0's rule): stencil 0.
    assert_eq!(
        up(
            gl::DEPTH24_STENCIL8,
            gl::DEPTH_COMPONENT,
            gl::UNSIGNED_SHORT,
            u8s
        ),
        None
    );
    assert_eq!(
        up(gl::RGBA, gl::BGRA, gl::UNSIGNED_INT_8_8_8_8_REV, u8s),
        None
    );
}

/// `D << 8 | S` as `GL_UNSIGNED_INT_24_8` bytes.
fn ds_bytes(words: &[u32]) -> Vec<u8> {
    words.iter().flat_map(|w| w.to_ne_bytes()).collect()
}

fn words(b: &[u8]) -> Vec<u32> {
    b.chunks_exact(4)
        .map(|w| u32::from_ne_bytes([w[0], w[1], w[2], w[3]]))
        .collect()
}

/// A `GL_DEPTH24_STENCIL8` texture from `GL_UNSIGNED_INT_24_8` data reads back the same
/// words (a 24-bit depth k / (2^24 - 1) survives f32 storage: its rounding error times
/// 2^24 - 1 stays under one half), its depth as `k / (2^24 - 1)` and its stencil index.
#[test]
fn depth_stencil_texture_upload_and_get() {
    let mut c = Context::new();
    let src = [0x0000_0000u32, 0xffff_ffff, 0x1234_5678, 0x8000_00a5];
    let t = c.gen_textures(1)[0];
    c.bind_texture(gl::TEXTURE_2D, t);
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::DEPTH24_STENCIL8 as i32,
        2,
        2,
        0,
        gl::DEPTH_STENCIL,
        gl::UNSIGNED_INT_24_8,
        Pixels::U8(&ds_bytes(&src)),
    );
    assert_eq!(c.get_error(), None);
    let got = c.get_tex_image(gl::TEXTURE_2D, 0, gl::DEPTH_STENCIL, gl::UNSIGNED_INT_24_8);
    assert_eq!(c.get_error(), None);
    assert_eq!(words(&got), src);
    let depth = c.get_tex_image(gl::TEXTURE_2D, 0, gl::DEPTH_COMPONENT, gl::FLOAT);
    let depth: Vec<f32> = depth
        .chunks_exact(4)
        .map(|b| f32::from_ne_bytes([b[0], b[1], b[2], b[3]]))
        .collect();
    let want: Vec<f32> = src
        .iter()
        .map(|w| (f64::from(w >> 8) / 16_777_215.0) as f32)
        .collect();
    assert_eq!(depth, want);
    // A sub-image of one texel keeps the others.
    c.tex_sub_image_2d(
        gl::TEXTURE_2D,
        0,
        1,
        1,
        1,
        1,
        gl::DEPTH_STENCIL,
        gl::UNSIGNED_INT_24_8,
        Pixels::U8(&ds_bytes(&[0x00ab_cd07])),
    );
    assert_eq!(c.get_error(), None);
    let got = c.get_tex_image(gl::TEXTURE_2D, 0, gl::DEPTH_STENCIL, gl::UNSIGNED_INT_24_8);
    assert_eq!(words(&got), [src[0], src[1], src[2], 0x00ab_cd07]);
    // Reading a depth-only texture as DEPTH_STENCIL, or this one as colour.
    let _ = c.get_tex_image(gl::TEXTURE_2D, 0, gl::RGBA, gl::FLOAT);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::DEPTH_COMPONENT24 as i32,
        1,
        1,
        0,
        gl::DEPTH_COMPONENT,
        gl::FLOAT,
        Pixels::F32(&[0.5]),
    );
    let _ = c.get_tex_image(gl::TEXTURE_2D, 0, gl::DEPTH_STENCIL, gl::UNSIGNED_INT_24_8);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    let _ = c.get_tex_image(gl::TEXTURE_2D, 0, gl::DEPTH_STENCIL, gl::UNSIGNED_INT);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
}

const W: u32 = 16;

fn ds_context() -> Context {
    let mut c = Context::with_framebuffer(W, W, true);
    c.clear_depth(1.0);
    c.clear_stencil(0);
    c.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT | gl::STENCIL_BUFFER_BIT);
    c.pixel_store_i(gl::PACK_ALIGNMENT, 1);
    c
}

/// `glDrawPixels` of `GL_DEPTH_STENCIL` writes both buffers, `glReadPixels` packs them
/// back: the same words, the depth field as `DEPTH_COMPONENT`/`UNSIGNED_INT`
/// (`round(k / (2^24 - 1) * (2^32 - 1))`, i.e. `k << 8 | k >> 16` for these k, computed here
/// in f64) and the stencil as `STENCIL_INDEX`. Compared exactly: 24-bit depths are kept
/// exactly.
#[test]
fn depth_stencil_draw_and_read() {
    let mut c = ds_context();
    let src = [0x1234_5678u32, 0x0000_00ff, 0xffff_ff01, 0x8000_0080];
    c.window_pos_2i(3, 4);
    c.draw_pixels(
        2,
        2,
        gl::DEPTH_STENCIL,
        gl::UNSIGNED_INT_24_8,
        &ds_bytes(&src),
    );
    assert_eq!(c.get_error(), None);
    let got = c.read_pixels(3, 4, 2, 2, gl::DEPTH_STENCIL, gl::UNSIGNED_INT_24_8);
    assert_eq!(c.get_error(), None);
    assert_eq!(words(&got), src);
    let depth = words(&c.read_pixels(3, 4, 2, 2, gl::DEPTH_COMPONENT, gl::UNSIGNED_INT));
    let want: Vec<u32> = src
        .iter()
        .map(|w| (f64::from(w >> 8) / 16_777_215.0 * 4_294_967_295.0).round() as u32)
        .collect();
    assert_eq!(depth, want);
    let stencil = c.read_pixels(3, 4, 2, 2, gl::STENCIL_INDEX, gl::UNSIGNED_BYTE);
    assert_eq!(stencil, [0x78, 0xff, 0x01, 0x80]);
    // Outside the rectangle: the cleared values (depth 1.0, stencil 0).
    let got = c.read_pixels(5, 4, 1, 1, gl::DEPTH_STENCIL, gl::UNSIGNED_INT_24_8);
    assert_eq!(words(&got), [0xffff_ff00]);
    // The stencil write mask applies to the stencil part.
    c.stencil_mask(0x0f);
    c.window_pos_2i(0, 0);
    c.draw_pixels(
        1,
        1,
        gl::DEPTH_STENCIL,
        gl::UNSIGNED_INT_24_8,
        &ds_bytes(&[0x0000_01ff]),
    );
    let got = c.read_pixels(0, 0, 1, 1, gl::DEPTH_STENCIL, gl::UNSIGNED_INT_24_8);
    assert_eq!(words(&got), [0x0000_010f]);
}

/// `glCopyPixels(GL_DEPTH_STENCIL)` copies both buffers.
#[test]
fn depth_stencil_copy() {
    let mut c = ds_context();
    let src = [0x0102_0304u32, 0xa0b0_c0d0, 0x0000_0000, 0x7fff_ffff];
    c.window_pos_2i(1, 1);
    c.draw_pixels(
        2,
        2,
        gl::DEPTH_STENCIL,
        gl::UNSIGNED_INT_24_8,
        &ds_bytes(&src),
    );
    c.window_pos_2i(8, 9);
    c.copy_pixels(1, 1, 2, 2, gl::DEPTH_STENCIL);
    assert_eq!(c.get_error(), None);
    let got = c.read_pixels(8, 9, 2, 2, gl::DEPTH_STENCIL, gl::UNSIGNED_INT_24_8);
    assert_eq!(words(&got), src);
}

/// A `GL_DEPTH24_STENCIL8` texture copied from the framebuffer with `glCopyTexImage2D`
/// keeps both parts.
#[test]
fn depth_stencil_copy_tex_image() {
    let mut c = ds_context();
    let src = [0x0102_0304u32, 0xa0b0_c0d0];
    c.window_pos_2i(0, 0);
    c.draw_pixels(
        2,
        1,
        gl::DEPTH_STENCIL,
        gl::UNSIGNED_INT_24_8,
        &ds_bytes(&src),
    );
    let t = c.gen_textures(1)[0];
    c.bind_texture(gl::TEXTURE_2D, t);
    c.copy_tex_image_2d(gl::TEXTURE_2D, 0, gl::DEPTH24_STENCIL8, 0, 0, 2, 1, 0);
    assert_eq!(c.get_error(), None);
    let got = c.get_tex_image(gl::TEXTURE_2D, 0, gl::DEPTH_STENCIL, gl::UNSIGNED_INT_24_8);
    assert_eq!(words(&got), src);
}

/// The errors `EXT_packed_depth_stencil` names for pixel rectangles.
#[test]
fn depth_stencil_transfer_errors() {
    let mut c = ds_context();
    let _ = c.read_pixels(0, 0, 1, 1, gl::DEPTH_STENCIL, gl::UNSIGNED_INT);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    let _ = c.read_pixels(0, 0, 1, 1, gl::DEPTH_COMPONENT, gl::UNSIGNED_INT_24_8);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.draw_pixels(1, 1, gl::DEPTH_STENCIL, gl::FLOAT, &[0; 4]);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    c.draw_pixels(1, 1, gl::RGBA, gl::UNSIGNED_INT_24_8, &[0; 4]);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.draw_pixels(2, 1, gl::DEPTH_STENCIL, gl::UNSIGNED_INT_24_8, &[0; 7]);
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
    // Without depth and stencil buffers.
    let mut c = Context::with_framebuffer(4, 4, false);
    let _ = c.read_pixels(0, 0, 1, 1, gl::DEPTH_STENCIL, gl::UNSIGNED_INT_24_8);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.draw_pixels(1, 1, gl::DEPTH_STENCIL, gl::UNSIGNED_INT_24_8, &[0; 4]);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.copy_pixels(0, 0, 1, 1, gl::DEPTH_STENCIL);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
}

/// `GL_COLOR_INDEX` data becomes RGBA through the `I_TO_*` maps (section 3.6.5; an index
/// is masked by the map size): indices 0 and 3 of 2-entry maps read map entries 0 and 1.
#[test]
fn color_index_uploads_go_through_the_index_maps() {
    let mut c = Context::new();
    c.pixel_store_i(gl::UNPACK_ALIGNMENT, 1);
    c.pixel_map_fv(gl::PIXEL_MAP_I_TO_R, 2, &[0.25, 0.5]);
    c.pixel_map_fv(gl::PIXEL_MAP_I_TO_G, 2, &[1.0, 0.0]);
    c.pixel_map_fv(gl::PIXEL_MAP_I_TO_B, 2, &[0.0, 0.75]);
    c.pixel_map_fv(gl::PIXEL_MAP_I_TO_A, 2, &[1.0, 0.5]);
    let got = upload_rgba32f(&mut c, (2, 1), gl::COLOR_INDEX, gl::UNSIGNED_BYTE, &[0, 3]).unwrap();
    assert_eq!(got, [[0.25, 1.0, 0.0, 1.0], [0.5, 0.0, 0.75, 0.5]]);
}

/// `GL_DEPTH_STENCIL` data into a depth-only texture keeps the depth (GL 3.0's rule, and
/// Mesa's, which accepts the call); depth data into a depth-stencil texture leaves stencil 0.
#[test]
fn depth_stencil_data_and_depth_only_textures() {
    let mut c = Context::new();
    let t = c.gen_textures(1)[0];
    c.bind_texture(gl::TEXTURE_2D, t);
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::DEPTH_COMPONENT24 as i32,
        1,
        1,
        0,
        gl::DEPTH_STENCIL,
        gl::UNSIGNED_INT_24_8,
        Pixels::U8(&ds_bytes(&[0x8000_00ff])),
    );
    assert_eq!(c.get_error(), None);
    let d = c.get_tex_image(gl::TEXTURE_2D, 0, gl::DEPTH_COMPONENT, gl::FLOAT);
    let want = (f64::from(0x80_0000u32) / 16_777_215.0) as f32;
    assert_eq!(f32::from_ne_bytes([d[0], d[1], d[2], d[3]]), want);
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::DEPTH24_STENCIL8 as i32,
        1,
        1,
        0,
        gl::DEPTH_COMPONENT,
        gl::FLOAT,
        Pixels::F32(&[0.5]),
    );
    let got = c.get_tex_image(gl::TEXTURE_2D, 0, gl::DEPTH_STENCIL, gl::UNSIGNED_INT_24_8);
    // round(0.5 * (2^24 - 1)) = 8388608 (8388607.5 rounds up).
    assert_eq!(words(&got), [8_388_608 << 8]);
}

/// `glDrawPixels(GL_DEPTH_STENCIL)` writes the depth and stencil buffers whatever the depth
/// and stencil tests say, under the depth and stencil write masks and the scissor, and
/// writes no colour: the values below are what Mesa's llvmpipe (`libOSMesa.so.8`) gives
/// for the same calls (a C program run while writing this test).
#[test]
fn depth_stencil_draws_bypass_the_tests() {
    let mut c = Context::with_framebuffer(W, W, true);
    c.pixel_store_i(gl::PACK_ALIGNMENT, 1);
    c.clear_color(0.0, 0.0, 0.0, 0.0);
    c.clear_depth(0.0);
    c.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT | gl::STENCIL_BUFFER_BIT);
    c.color_4f(1.0, 1.0, 1.0, 1.0);
    let ds = ds_bytes(&[0x1234_5678]);
    let at = |c: &mut Context, x: i32| {
        let d = c.read_pixels(x, x, 1, 1, gl::DEPTH_STENCIL, gl::UNSIGNED_INT_24_8);
        let rgba = c.read_pixels(x, x, 1, 1, gl::RGBA, gl::UNSIGNED_BYTE);
        (words(&d)[0], rgba)
    };
    // A depth test no fragment passes.
    c.enable(gl::DEPTH_TEST);
    c.depth_func(gl::LESS);
    c.window_pos_2i(2, 2);
    c.draw_pixels(1, 1, gl::DEPTH_STENCIL, gl::UNSIGNED_INT_24_8, &ds);
    assert_eq!(at(&mut c, 2), (0x1234_5678, vec![0, 0, 0, 0]));
    // No depth test, depth writes masked: the stencil only.
    c.disable(gl::DEPTH_TEST);
    c.depth_mask(false);
    c.window_pos_2i(3, 3);
    c.draw_pixels(1, 1, gl::DEPTH_STENCIL, gl::UNSIGNED_INT_24_8, &ds);
    assert_eq!(at(&mut c, 3), (0x78, vec![0, 0, 0, 0]));
    c.depth_mask(true);
    // Scissored out: nothing.
    c.enable(gl::SCISSOR_TEST);
    c.scissor(0, 0, 4, 4);
    c.window_pos_2i(5, 5);
    c.draw_pixels(1, 1, gl::DEPTH_STENCIL, gl::UNSIGNED_INT_24_8, &ds);
    assert_eq!(at(&mut c, 5).0, 0);
    c.disable(gl::SCISSOR_TEST);
    // A stencil test no fragment passes.
    c.enable(gl::STENCIL_TEST);
    c.stencil_func(gl::NEVER, 0, 0xff);
    c.window_pos_2i(6, 6);
    c.draw_pixels(1, 1, gl::DEPTH_STENCIL, gl::UNSIGNED_INT_24_8, &ds);
    assert_eq!(at(&mut c, 6).0, 0x1234_5678);
    assert_eq!(c.get_error(), None);
}
