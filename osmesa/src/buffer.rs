//! The caller's colour buffer: its pixel types and layouts, and the conversions between it
//! and the engine's surface (bottom row first, RGBA8 or RGBA32F).
//!
//! An RGBA `GL_UNSIGNED_BYTE` buffer with `OSMESA_Y_UP` and no extra row length is the
//! surface's own layout: the rasterizer draws straight into it (`Framebuffer::lend_rgba8`)
//! and nothing is converted. Other layouts are converted once per `glFinish`/`glFlush`/
//! release (store) and once per `OSMesaMakeCurrent` (load), rows in parallel on the rayon
//! pool for large buffers: at 1920x1080 a store is about 1 ms on one core.

use std::ffi::c_void;

use rayon::prelude::*;
use tessera_engine::{ColorFormat, ColorPixels, ColorPixelsMut, DepthPixels, Framebuffer};

use crate::osmesa::{
    OSMESA_ARGB, OSMESA_BGR, OSMESA_BGRA, OSMESA_RGB, OSMESA_RGBA, OSMESA_RGB_565,
};
use crate::types::GLenum;

const GL_UNSIGNED_BYTE: GLenum = 0x1401;
const GL_UNSIGNED_SHORT: GLenum = 0x1403;
const GL_FLOAT: GLenum = 0x1406;
const GL_UNSIGNED_SHORT_5_6_5: GLenum = 0x8363;

/// The type of one channel of the caller's buffer (`OSMesaMakeCurrent`'s `type`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum PixelType {
    /// `GL_UNSIGNED_BYTE`.
    U8,
    /// `GL_UNSIGNED_SHORT`.
    U16,
    /// `GL_FLOAT`.
    F32,
    /// `GL_UNSIGNED_SHORT_5_6_5`, one `u16` per pixel (`OSMESA_RGB_565` only).
    Packed565,
}

impl PixelType {
    /// The type for `format` and GL `ty`, if Mesa's OSMesa accepts the pair.
    pub(crate) fn for_format(format: GLenum, ty: GLenum) -> Option<Self> {
        let t = match ty {
            GL_UNSIGNED_BYTE => PixelType::U8,
            GL_UNSIGNED_SHORT => PixelType::U16,
            GL_FLOAT => PixelType::F32,
            GL_UNSIGNED_SHORT_5_6_5 => PixelType::Packed565,
            _ => return None,
        };
        let ok = match format {
            OSMESA_RGBA | OSMESA_BGRA | OSMESA_ARGB | OSMESA_RGB => t != PixelType::Packed565,
            OSMESA_BGR => t == PixelType::U8,
            OSMESA_RGB_565 => t == PixelType::Packed565,
            _ => false,
        };
        ok.then_some(t)
    }

    /// The GL enumerant.
    pub(crate) fn gl_type(self) -> GLenum {
        match self {
            PixelType::U8 => GL_UNSIGNED_BYTE,
            PixelType::U16 => GL_UNSIGNED_SHORT,
            PixelType::F32 => GL_FLOAT,
            PixelType::Packed565 => GL_UNSIGNED_SHORT_5_6_5,
        }
    }

    /// The surface format that keeps this type's precision.
    pub(crate) fn surface_format(self) -> ColorFormat {
        match self {
            PixelType::U8 | PixelType::Packed565 => ColorFormat::Rgba8,
            PixelType::U16 | PixelType::F32 => ColorFormat::Rgba32f,
        }
    }
}

/// Where the pixels of a bound buffer are.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Layout {
    pub format: GLenum,
    pub ty: PixelType,
    pub width: u32,
    pub height: u32,
    /// Pixels from one row to the next.
    pub row_length: u32,
    /// Whether the first row in memory is the bottom one.
    pub y_up: bool,
}

impl Layout {
    /// Whether the buffer is laid out as the engine's RGBA8 surface (RGBA bytes, bottom row
    /// first, no padding between rows), so that the rasterizer can draw into it directly.
    pub(crate) fn is_surface_layout(&self) -> bool {
        self.format == OSMESA_RGBA
            && self.ty == PixelType::U8
            && self.y_up
            && self.row_length == self.width
    }

    /// For each channel in memory order, the RGBA channel it holds.
    fn order(&self) -> &'static [usize] {
        match self.format {
            OSMESA_BGRA => &[2, 1, 0, 3],
            OSMESA_ARGB => &[3, 0, 1, 2],
            OSMESA_RGB => &[0, 1, 2],
            OSMESA_BGR => &[2, 1, 0],
            OSMESA_RGB_565 => &[0, 1, 2],
            _ => &[0, 1, 2, 3],
        }
    }

    /// Bytes of one pixel.
    fn pixel_bytes(&self) -> usize {
        let channel = match self.ty {
            PixelType::U8 => 1,
            PixelType::U16 => 2,
            PixelType::F32 => 4,
            PixelType::Packed565 => return 2,
        };
        channel * self.order().len()
    }

    /// Bytes from one row to the next.
    fn stride(&self) -> usize {
        self.row_length as usize * self.pixel_bytes()
    }

    /// Pixels of each row that are written: the width, or fewer when `ROW_LENGTH` is
    /// smaller (rows never overlap).
    fn row_pixels(&self) -> usize {
        self.width.min(self.row_length) as usize
    }

    /// The memory row of surface row `y`.
    fn memory_row(&self, y: usize) -> usize {
        if self.y_up {
            y
        } else {
            self.height as usize - 1 - y
        }
    }
}

/// Surface rows handed to tasks: large images in parallel, small ones in one go.
fn for_rows(height: usize, width: usize, f: impl Fn(usize) + Send + Sync) {
    if height * width >= 1 << 16 {
        (0..height).into_par_iter().for_each(f);
    } else {
        (0..height).for_each(f);
    }
}

/// Writes the surface into the caller's buffer (float channels clamped to [0, 1] when
/// `clamp`).
///
/// # Safety
/// `ptr` addresses `layout.height` rows of `layout.stride()` writable bytes.
pub(crate) unsafe fn store(fb: &Framebuffer, layout: &Layout, ptr: *mut c_void, clamp: bool) {
    let (w, h) = (fb.width() as usize, fb.height() as usize);
    if w != layout.width as usize || h != layout.height as usize {
        return;
    }
    let Some(px) = fb.color_pixels(0) else {
        return;
    };
    // As an integer, the address crosses to the pool's threads; each row task touches its
    // own bytes.
    let base = ptr as usize;
    let (order, n, stride) = (layout.order(), layout.row_pixels(), layout.stride());
    for_rows(h, w, move |y| {
        let row = (base + layout.memory_row(y) * stride) as *mut u8;
        let src = y * w..y * w + n;
        // SAFETY: the row lies inside the buffer the caller gave (the contract above), and
        // each task writes a different row.
        unsafe {
            match (px, layout.ty) {
                (ColorPixels::Rgba8(p), PixelType::U8) => {
                    let out = std::slice::from_raw_parts_mut(row, n * order.len());
                    if order.len() == 4 && order == [0, 1, 2, 3] {
                        out.copy_from_slice(p[src].as_flattened());
                    } else {
                        for (d, s) in out.chunks_exact_mut(order.len()).zip(&p[src]) {
                            for (k, &c) in order.iter().enumerate() {
                                d[k] = s[c];
                            }
                        }
                    }
                }
                (ColorPixels::Rgba8(p), PixelType::Packed565) => {
                    let out = std::slice::from_raw_parts_mut(row.cast::<u16>(), n);
                    for (d, s) in out.iter_mut().zip(&p[src]) {
                        *d = (u16::from(s[0] >> 3) << 11)
                            | (u16::from(s[1] >> 2) << 5)
                            | u16::from(s[2] >> 3);
                    }
                }
                (ColorPixels::Rgba32f(p), PixelType::U16) => {
                    let out = std::slice::from_raw_parts_mut(row.cast::<u16>(), n * order.len());
                    for (d, s) in out.chunks_exact_mut(order.len()).zip(&p[src]) {
                        for (k, &c) in order.iter().enumerate() {
                            d[k] = (s[c].clamp(0.0, 1.0) * 65535.0).round() as u16;
                        }
                    }
                }
                (ColorPixels::Rgba32f(p), PixelType::F32) => {
                    let out = std::slice::from_raw_parts_mut(row.cast::<f32>(), n * order.len());
                    for (d, s) in out.chunks_exact_mut(order.len()).zip(&p[src]) {
                        for (k, &c) in order.iter().enumerate() {
                            d[k] = if clamp { s[c].clamp(0.0, 1.0) } else { s[c] };
                        }
                    }
                }
                // The surface format follows the type (`PixelType::surface_format`).
                _ => {}
            }
        }
    });
}

/// Loads the caller's buffer into the surface (buffers without alpha load alpha 1).
///
/// # Safety
/// As [`store`], readable.
pub(crate) unsafe fn load(fb: &mut Framebuffer, layout: &Layout, ptr: *const c_void) {
    let (w, h) = (fb.width() as usize, fb.height() as usize);
    if w != layout.width as usize || h != layout.height as usize {
        return;
    }
    let Some(px) = fb.color_pixels_mut(0) else {
        return;
    };
    // As an integer, the address crosses to the pool's threads; each row task touches its
    // own bytes.
    let base = ptr as usize;
    let (order, n, stride, ty) = (
        layout.order(),
        layout.row_pixels(),
        layout.stride(),
        layout.ty,
    );
    let row_of = move |y: usize| (base + layout.memory_row(y) * stride) as *const u8;
    match px {
        ColorPixelsMut::Rgba8(p) => p.par_chunks_mut(w).enumerate().for_each(|(y, dst)| {
            let row = row_of(y);
            // SAFETY: the row lies inside the caller's buffer (the contract above).
            unsafe {
                if ty == PixelType::Packed565 {
                    let src = std::slice::from_raw_parts(row.cast::<u16>(), n);
                    for (d, &v) in dst.iter_mut().zip(src) {
                        let (r, g, b) = ((v >> 11) as u8, ((v >> 5) & 63) as u8, (v & 31) as u8);
                        *d = [
                            (r << 3) | (r >> 2),
                            (g << 2) | (g >> 4),
                            (b << 3) | (b >> 2),
                            255,
                        ];
                    }
                } else {
                    let src = std::slice::from_raw_parts(row, n * order.len());
                    for (d, s) in dst.iter_mut().zip(src.chunks_exact(order.len())) {
                        *d = [0, 0, 0, 255];
                        for (k, &c) in order.iter().enumerate() {
                            d[c] = s[k];
                        }
                    }
                }
            }
        }),
        ColorPixelsMut::Rgba32f(p) => p.par_chunks_mut(w).enumerate().for_each(|(y, dst)| {
            let row = row_of(y);
            // SAFETY: as above.
            unsafe {
                let channel = |i: usize| -> f32 {
                    if ty == PixelType::U16 {
                        f32::from(*row.cast::<u16>().add(i)) / 65535.0
                    } else {
                        *row.cast::<f32>().add(i)
                    }
                };
                for (x, d) in dst.iter_mut().take(n).enumerate() {
                    *d = [0.0, 0.0, 0.0, 1.0];
                    for (k, &c) in order.iter().enumerate() {
                        d[c] = channel(x * order.len() + k);
                    }
                }
            }
        }),
    }
}

/// Fills `out` with the depth buffer as `OSMesaGetDepthBuffer` gives it (one `u32` per
/// pixel: 24-bit depth in the low bits and stencil in the top 8, or 32-bit unsigned
/// normalized for a float buffer); false without a depth buffer.
pub(crate) fn depth_values(fb: &Framebuffer, out: &mut Vec<u32>) -> bool {
    let Some(depth) = fb.depth_pixels() else {
        return false;
    };
    out.clear();
    match depth {
        DepthPixels::D24(d) => match fb.stencil_pixels() {
            Some(s) => out.extend(d.iter().zip(s).map(|(&z, &s)| z | (u32::from(s) << 24))),
            None => out.extend_from_slice(d),
        },
        DepthPixels::F32(d) => out.extend(
            d.iter()
                .map(|&z| (f64::from(z.clamp(0.0, 1.0)) * f64::from(u32::MAX)).round() as u32),
        ),
    }
    true
}
