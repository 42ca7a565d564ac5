//! The accumulation buffer (GL 2.1 section 4.2.4): `glAccum`, `glClearAccum`, and its part of
//! `glClear`.
//!
//! Storage is Mesa's: signed 16-bit normalised RGBA (`GL_ACCUM_*_BITS` = 16), so values are
//! clamped to [-1, 1] and rounded to steps of 1/32767 after every operation, which is what
//! llvmpipe's `R16G16B16A16_SNORM` accumulation buffer does.

use tessera_raster::pipeline_state::Rect;

use super::codec::Format;
use super::codec::Groups;
use super::fragments::{Ops, PerPixel, PixelRect};
use crate::context::Context;
use crate::error::GlError;
use crate::gl::{self, GLenum, GLfloat};
use crate::lists::compiled;

/// Bits per channel of the accumulation buffer, when there is one.
pub const ACCUM_BITS: u8 = 16;

/// The accumulation buffer and its clear value.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Accum {
    /// Bits per channel (`GL_ACCUM_*_BITS`): 0 without a buffer.
    pub bits: u8,
    /// `GL_ACCUM_CLEAR_VALUE`, clamped to [-1, 1]; initially 0.
    pub clear: [f32; 4],
    /// RGBA per pixel, bottom row first, the surface's size (empty without a buffer).
    pub buffer: Vec<[f32; 4]>,
}

/// `v` as the 16-bit signed normalised buffer stores it.
fn store(v: f32) -> f32 {
    (v.clamp(-1.0, 1.0) * 32767.0).round() / 32767.0
}

impl Context {
    /// Gives the context an accumulation buffer of the surface's size (cleared to 0) when
    /// `bits` is non-zero, or removes it for 0: what a context created with an accumulation
    /// buffer has (`OSMesaCreateContextExt`'s `accumBits`, a GLX visual's). Any non-zero
    /// request gets Mesa's 16 bits per channel.
    pub fn set_accum_bits(&mut self, bits: u8) {
        let a = &mut self.pixel.accum;
        match (bits, self.output.fb.as_ref()) {
            (0, _) | (_, None) => {
                a.bits = 0;
                a.buffer = Vec::new();
            }
            (_, Some(fb)) => {
                a.bits = ACCUM_BITS;
                a.buffer = vec![[0.0; 4]; fb.width() as usize * fb.height() as usize];
            }
        }
    }

    /// `glClearAccum`: the clear value, each component clamped to [-1, 1].
    pub fn clear_accum(&mut self, r: GLfloat, g: GLfloat, b: GLfloat, a: GLfloat) {
        compiled!(self, move |c| c.clear_accum(r, g, b, a));
        if !self.check_outside_begin_end() {
            return;
        }
        self.pixel.accum.clear = [r, g, b, a].map(|v| v.clamp(-1.0, 1.0));
    }

    /// Reallocates the accumulation buffer (cleared to 0, as a new buffer's contents are
    /// undefined) when the surface changed size since it was made
    /// ([`Context::resize_surface`]).
    fn sync_accum_size(&mut self) {
        let a = &mut self.pixel.accum;
        if a.bits == 0 {
            return;
        }
        let n = self
            .output
            .fb
            .as_ref()
            .map_or(0, |fb| fb.width() as usize * fb.height() as usize);
        if a.buffer.len() != n {
            a.buffer = vec![[0.0; 4]; n];
        }
    }

    /// The region `glClear` and `glAccum` work on: the surface, cut to the scissor box when
    /// the scissor test is on; `None` when empty or without an accumulation buffer.
    fn accum_region(&self) -> Option<(Rect, usize)> {
        let fb = self.output.fb.as_ref()?;
        let (fw, fh) = (fb.width() as i32, fb.height() as i32);
        if self.pixel.accum.buffer.len() != fw as usize * fh as usize {
            return None;
        }
        let (mut x0, mut y0, mut x1, mut y1) = (0, 0, fw, fh);
        let r = &self.raster;
        if r.scissor_test {
            let [sx, sy, sw, sh] = r.scissor;
            x0 = x0.max(sx);
            y0 = y0.max(sy);
            x1 = x1.min(sx.saturating_add(sw));
            y1 = y1.min(sy.saturating_add(sh));
        }
        (x0 < x1 && y0 < y1).then(|| (Rect::new(x0, y0, x1 - x0, y1 - y0), fw as usize))
    }

    /// `glClear(GL_ACCUM_BUFFER_BIT)`'s part: the region takes the clear value.
    pub(crate) fn clear_accum_buffer(&mut self) {
        self.sync_accum_size();
        let Some((rect, stride)) = self.accum_region() else {
            return;
        };
        let a = &mut self.pixel.accum;
        let c = a.clear.map(store);
        for y in rect.y..rect.y + rect.height {
            let row = y as usize * stride;
            a.buffer[row + rect.x as usize..row + (rect.x + rect.width) as usize].fill(c);
        }
    }

    /// `glAccum`: `GL_ACCUM` adds `value` times the colour buffer, `GL_LOAD` replaces with
    /// it, `GL_ADD` adds `value`, `GL_MULT` multiplies by it, and `GL_RETURN` writes `value`
    /// times the buffer, clamped, to the colour buffer through the colour write mask; all
    /// inside the scissor box when the scissor test is on. An unknown operation is
    /// `GL_INVALID_ENUM`; without an accumulation buffer, or inside `glBegin`/`glEnd`,
    /// `GL_INVALID_OPERATION`.
    pub fn accum(&mut self, op: GLenum, value: GLfloat) {
        compiled!(self, move |c| c.accum(op, value));
        let r = self.try_accum(op, value);
        super::record_result(self, r);
    }

    fn try_accum(&mut self, op: GLenum, value: GLfloat) -> Result<(), GlError> {
        if self.in_begin_end() {
            return Err(GlError::InvalidOperation);
        }
        if !matches!(op, gl::ACCUM | gl::LOAD | gl::RETURN | gl::MULT | gl::ADD) {
            return Err(GlError::InvalidEnum);
        }
        if self.pixel.accum.bits == 0 {
            return Err(GlError::InvalidOperation);
        }
        self.sync_accum_size();
        let Some((rect, stride)) = self.accum_region() else {
            return Ok(());
        };
        let (w, h) = (rect.width as usize, rect.height as usize);
        let index = |k: usize| (rect.y as usize + k / w) * stride + rect.x as usize + k % w;
        match op {
            gl::ACCUM | gl::LOAD => {
                let groups = self.read_region(rect.x, rect.y, w, h, Format::Color(&[]))?;
                let Groups::Color(colors) = groups else {
                    return Ok(());
                };
                let buf = &mut self.pixel.accum.buffer;
                for (k, c) in colors.iter().enumerate() {
                    let a = &mut buf[index(k)];
                    for ch in 0..4 {
                        let base = if op == gl::ACCUM { a[ch] } else { 0.0 };
                        a[ch] = store(base + value * c[ch] as f32);
                    }
                }
            }
            gl::ADD | gl::MULT => {
                let buf = &mut self.pixel.accum.buffer;
                for k in 0..w * h {
                    let a = &mut buf[index(k)];
                    *a = a.map(|v| store(if op == gl::ADD { v + value } else { v * value }));
                }
            }
            _ => {
                let buf = &self.pixel.accum.buffer;
                let colors: Vec<[f32; 4]> = (0..w * h)
                    .map(|k| buf[index(k)].map(|v| (v * value).clamp(0.0, 1.0)))
                    .collect();
                let rect = PixelRect {
                    origin: [rect.x as f32, rect.y as f32],
                    zoom: [1.0, 1.0],
                    size: (w, h),
                    color: PerPixel::Image(&colors),
                    depth: PerPixel::Constant(0.0),
                    keep: None,
                };
                self.draw_pixel_rect(&rect, Ops::ColorWrite)?;
            }
        }
        Ok(())
    }
}
