//! The render target: colour buffers, depth and stencil, stored as linear rows in GL's
//! bottom-up order (row 0 is window y = 0).
//!
//! Tiles write the buffers concurrently through [`Targets`], a view of raw pointers; each
//! tile task touches only the pixels of its own tile, which is what makes that sound.

use crate::limits::{MAX_DRAW_BUFFERS, MAX_TARGET_SIZE};
use crate::pipeline_state::Rect;
use std::fmt;

/// A buffer of `n` zero pixels, asked to be backed by 2 MB pages where the kernel allows it.
///
/// Why: a 1080p RGBA8 or D24 buffer is 2048 4-KB pages, each faulted in by the first frame
/// (the warm-up frame of `hello` at 1080p took 12.7-20.5 ms with them, 8.7-9.2 ms with 2-MB
/// pages), and a tile's 64 rows, 7.5 KB apart, span more pages than the first-level TLB
/// holds. With transparent huge pages in `madvise` mode (Debian's default) only memory
/// marked so gets them. The buffer is fresh from `calloc` (untouched zero pages), so the
/// pages it faults in afterwards are large ones. The advice changes nothing but the page
/// size; if it is refused the buffer is the same.
fn zeroed<T: Clone + Default>(n: usize) -> Vec<T> {
    let v = vec![T::default(); n];
    #[cfg(target_os = "linux")]
    {
        const HUGE: usize = 2 << 20;
        let start = v.as_ptr() as usize;
        let end = start + std::mem::size_of_val(v.as_slice());
        let (lo, hi) = (start.next_multiple_of(HUGE), end & !(HUGE - 1));
        if lo < hi {
            // SAFETY: `[lo, hi)` lies inside the vector's allocation, which stays mapped while
            // `v` lives; MADV_HUGEPAGE does not change its contents.
            unsafe { libc::madvise(lo as *mut libc::c_void, hi - lo, libc::MADV_HUGEPAGE) };
        }
    }
    v
}

/// Storage format of a colour buffer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ColorFormat {
    /// 8-bit unsigned normalized RGBA; values are clamped to [0, 1] and rounded.
    Rgba8,
    /// 32-bit float RGBA; values are stored unclamped.
    Rgba32f,
}

/// A colour buffer's pixels ([`Framebuffer::color_pixels`]).
#[derive(Clone, Copy, Debug)]
pub enum ColorPixels<'a> {
    /// [`ColorFormat::Rgba8`].
    Rgba8(&'a [[u8; 4]]),
    /// [`ColorFormat::Rgba32f`].
    Rgba32f(&'a [[f32; 4]]),
}

/// A colour buffer's pixels for writing ([`Framebuffer::color_pixels_mut`]).
#[derive(Debug)]
pub enum ColorPixelsMut<'a> {
    /// [`ColorFormat::Rgba8`].
    Rgba8(&'a mut [[u8; 4]]),
    /// [`ColorFormat::Rgba32f`].
    Rgba32f(&'a mut [[f32; 4]]),
}

/// The depth buffer's values ([`Framebuffer::depth_pixels`]).
#[derive(Clone, Copy, Debug)]
pub enum DepthPixels<'a> {
    /// [`DepthFormat::D24`]: the 24-bit value in the low bits.
    D24(&'a [u32]),
    /// [`DepthFormat::F32`].
    F32(&'a [f32]),
}

/// The depth buffer's values for writing ([`Framebuffer::depth_pixels_mut`]).
#[derive(Debug)]
pub enum DepthPixelsMut<'a> {
    /// [`DepthFormat::D24`]: the 24-bit value in the low bits.
    D24(&'a mut [u32]),
    /// [`DepthFormat::F32`].
    F32(&'a mut [f32]),
}

/// Storage format of the depth buffer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DepthFormat {
    /// 24-bit unsigned normalized depth in the low bits of a `u32`.
    D24,
    /// 32-bit float depth.
    F32,
}

/// Why a framebuffer could not be made.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum FramebufferError {
    /// Width or height is 0 or above [`MAX_TARGET_SIZE`].
    BadSize {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
    /// More than [`MAX_DRAW_BUFFERS`] colour buffers.
    TooManyColorBuffers(usize),
}

impl fmt::Display for FramebufferError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::BadSize { width, height } => write!(
                f,
                "framebuffer size {width}x{height} is outside 1..={MAX_TARGET_SIZE} in each dimension"
            ),
            Self::TooManyColorBuffers(n) => {
                write!(f, "{n} colour buffers requested, at most {MAX_DRAW_BUFFERS} are supported")
            }
        }
    }
}

impl std::error::Error for FramebufferError {}

/// Largest value of a 24-bit depth buffer.
pub const D24_MAX: u32 = (1 << 24) - 1;

/// GL's conversion of a window depth to 24-bit fixed point: `round(clamp(z) * (2^24 - 1))`;
/// NaN is 0, the near plane.
#[inline]
pub fn depth_to_d24(z: f32) -> u32 {
    let v = f64::from(saturate(z)) * f64::from(D24_MAX);
    // Round half away from zero without `f64::round`, which is a libm call on baseline
    // x86-64: truncate, then compare the (exact) remainder with one half.
    let t = v as u32;
    t + u32::from(v - f64::from(t) >= 0.5)
}

/// `c` clamped to [0, 1], with NaN mapped to 0 (`f32::clamp` would keep the NaN, and a NaN
/// colour must still store as a defined value).
#[inline]
#[allow(clippy::manual_clamp)]
pub fn saturate(c: f32) -> f32 {
    c.max(0.0).min(1.0)
}

/// GL's conversion of a colour channel to 8 bits: `round(clamp(c, 0, 1) * 255)`; NaN is 0.
#[inline]
pub fn unorm8(c: f32) -> u8 {
    let v = saturate(c) * 255.0;
    // As in `depth_to_d24`: `v - t` is exact (Sterbenz), so this is `v.round()` without libm.
    let t = v as u8;
    t + u8::from(v - f32::from(t) >= 0.5)
}

enum ColorBuffer {
    Rgba8(Rgba8Store),
    Rgba32f(Vec<[f32; 4]>),
}

/// The pixels of an RGBA8 colour buffer: owned, or memory an application lends so that the
/// rasterizer draws straight into it ([`Framebuffer::lend_rgba8`]: an OSMesa buffer whose
/// layout is the framebuffer's, which then needs no copy at each `glFinish`).
enum Rgba8Store {
    Owned(Vec<[u8; 4]>),
    Lent(std::ptr::NonNull<[u8; 4]>, usize),
}

// SAFETY: lent memory is used only through the framebuffer that holds it, as owned memory
// is; the lender guarantees it stays valid and unaliased while lent.
unsafe impl Send for Rgba8Store {}

impl std::ops::Deref for Rgba8Store {
    type Target = [[u8; 4]];

    fn deref(&self) -> &[[u8; 4]] {
        match self {
            Rgba8Store::Owned(v) => v,
            // SAFETY: the lender's contract (`Framebuffer::lend_rgba8`).
            Rgba8Store::Lent(p, n) => unsafe { std::slice::from_raw_parts(p.as_ptr(), *n) },
        }
    }
}

impl std::ops::DerefMut for Rgba8Store {
    fn deref_mut(&mut self) -> &mut [[u8; 4]] {
        match self {
            Rgba8Store::Owned(v) => v,
            // SAFETY: the lender's contract (`Framebuffer::lend_rgba8`).
            Rgba8Store::Lent(p, n) => unsafe { std::slice::from_raw_parts_mut(p.as_ptr(), *n) },
        }
    }
}

enum DepthBuffer {
    D24(Vec<u32>),
    F32(Vec<f32>),
}

/// Colour buffers, an optional depth buffer and an optional 8-bit stencil buffer, all of
/// one size.
pub struct Framebuffer {
    width: u32,
    height: u32,
    colors: Vec<ColorBuffer>,
    depth: Option<DepthBuffer>,
    stencil: Option<Vec<u8>>,
    /// Setup chunks of the last draw, emptied, for the next draw into this framebuffer to
    /// fill: a draw of 20 000 triangles otherwise maps, zeroes and unmaps megabytes of fresh
    /// pages every time (5-8 % of a small frame in page faults).
    pub(crate) spare_chunks: Vec<crate::bin::Chunk>,
    /// The vertex buffers of the last draw, likewise.
    pub(crate) spare_vertices: crate::vertex::SpareVertices,
}

impl fmt::Debug for Framebuffer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Framebuffer")
            .field("width", &self.width)
            .field("height", &self.height)
            .field("colors", &self.color_formats())
            .field("depth", &self.depth_format())
            .field("stencil", &self.stencil.is_some())
            .finish()
    }
}

impl Framebuffer {
    /// A framebuffer with the given buffers, cleared to zero (depth to 0, not 1: clear it to
    /// the value you want, as GL applications do).
    pub fn new(
        width: u32,
        height: u32,
        colors: &[ColorFormat],
        depth: Option<DepthFormat>,
        stencil: bool,
    ) -> Result<Self, FramebufferError> {
        if width == 0 || height == 0 || width > MAX_TARGET_SIZE || height > MAX_TARGET_SIZE {
            return Err(FramebufferError::BadSize { width, height });
        }
        if colors.len() > MAX_DRAW_BUFFERS {
            return Err(FramebufferError::TooManyColorBuffers(colors.len()));
        }
        let n = width as usize * height as usize;
        Ok(Self {
            width,
            height,
            colors: colors
                .iter()
                .map(|f| match f {
                    ColorFormat::Rgba8 => ColorBuffer::Rgba8(Rgba8Store::Owned(zeroed(n))),
                    ColorFormat::Rgba32f => ColorBuffer::Rgba32f(zeroed(n)),
                })
                .collect(),
            depth: depth.map(|f| match f {
                DepthFormat::D24 => DepthBuffer::D24(zeroed(n)),
                DepthFormat::F32 => DepthBuffer::F32(zeroed(n)),
            }),
            stencil: stencil.then(|| vec![0; n]),
            spare_chunks: Vec::new(),
            spare_vertices: Default::default(),
        })
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The formats of the colour buffers, in order.
    pub fn color_formats(&self) -> Vec<ColorFormat> {
        self.colors
            .iter()
            .map(|c| match c {
                ColorBuffer::Rgba8(_) => ColorFormat::Rgba8,
                ColorBuffer::Rgba32f(_) => ColorFormat::Rgba32f,
            })
            .collect()
    }

    /// Number of colour buffers.
    pub fn color_buffer_count(&self) -> usize {
        self.colors.len()
    }

    /// The depth buffer's format, if there is one.
    pub fn depth_format(&self) -> Option<DepthFormat> {
        self.depth.as_ref().map(|d| match d {
            DepthBuffer::D24(_) => DepthFormat::D24,
            DepthBuffer::F32(_) => DepthFormat::F32,
        })
    }

    /// Whether there is a stencil buffer.
    pub fn has_stencil(&self) -> bool {
        self.stencil.is_some()
    }

    /// The rectangle `scissor` (or the whole buffer) clipped to the buffer, as
    /// `(x0, y0, x1, y1)` with exclusive upper bounds; `None` when empty.
    fn clip_rect(&self, scissor: Option<Rect>) -> Option<(usize, usize, usize, usize)> {
        let r = scissor.unwrap_or(Rect::new(0, 0, self.width as i32, self.height as i32));
        let x0 = i64::from(r.x).max(0);
        let y0 = i64::from(r.y).max(0);
        let x1 = (i64::from(r.x) + i64::from(r.width.max(0))).min(i64::from(self.width));
        let y1 = (i64::from(r.y) + i64::from(r.height.max(0))).min(i64::from(self.height));
        (x0 < x1 && y0 < y1).then_some((x0 as usize, y0 as usize, x1 as usize, y1 as usize))
    }

    /// The rectangle if it lies wholly inside the buffer and is not empty.
    fn inside(&self, r: Rect) -> Option<(usize, usize, usize, usize)> {
        let fits = r.x >= 0
            && r.y >= 0
            && r.width > 0
            && r.height > 0
            && i64::from(r.x) + i64::from(r.width) <= i64::from(self.width)
            && i64::from(r.y) + i64::from(r.height) <= i64::from(self.height);
        fits.then(|| {
            (
                r.x as usize,
                r.y as usize,
                (r.x + r.width) as usize,
                (r.y + r.height) as usize,
            )
        })
    }

    fn rows(
        &self,
        (x0, y0, x1, y1): (usize, usize, usize, usize),
    ) -> impl Iterator<Item = std::ops::Range<usize>> + '_ {
        let w = self.width as usize;
        (y0..y1).map(move |y| y * w + x0..y * w + x1)
    }

    /// `glClear(GL_COLOR_BUFFER_BIT)` of colour buffer `buffer`: channels whose `mask` is
    /// set take `rgba` (converted to the buffer's format) inside the scissor rectangle.
    /// Does nothing if `buffer` does not exist.
    pub fn clear_color(
        &mut self,
        buffer: usize,
        rgba: [f32; 4],
        mask: [bool; 4],
        scissor: Option<Rect>,
    ) {
        let Some(rect) = self.clip_rect(scissor) else {
            return;
        };
        let rows: Vec<_> = self.rows(rect).collect();
        match self.colors.get_mut(buffer) {
            Some(ColorBuffer::Rgba8(px)) => {
                let v = rgba.map(unorm8);
                if mask == [true; 4] {
                    // The common case as whole-row fills (a vectorised store loop, where the
                    // per-channel mask test was 10 % of a simple scene's frame).
                    rows.into_iter().for_each(|r| px[r].fill(v));
                    return;
                }
                for row in rows {
                    for p in &mut px[row] {
                        for k in 0..4 {
                            if mask[k] {
                                p[k] = v[k];
                            }
                        }
                    }
                }
            }
            Some(ColorBuffer::Rgba32f(px)) => {
                if mask == [true; 4] {
                    rows.into_iter().for_each(|r| px[r].fill(rgba));
                    return;
                }
                for row in rows {
                    for p in &mut px[row] {
                        for k in 0..4 {
                            if mask[k] {
                                p[k] = rgba[k];
                            }
                        }
                    }
                }
            }
            None => {}
        }
    }

    /// `glClear(GL_DEPTH_BUFFER_BIT)` inside the scissor rectangle (GL skips the clear when
    /// the depth write mask is off; the caller decides that). `depth` is clamped to [0, 1].
    pub fn clear_depth(&mut self, depth: f64, scissor: Option<Rect>) {
        let Some(rect) = self.clip_rect(scissor) else {
            return;
        };
        let rows: Vec<_> = self.rows(rect).collect();
        let z = depth.clamp(0.0, 1.0);
        match &mut self.depth {
            Some(DepthBuffer::D24(d)) => {
                let v = (z * f64::from(D24_MAX)).round() as u32;
                rows.into_iter().for_each(|r| d[r].fill(v));
            }
            Some(DepthBuffer::F32(d)) => rows.into_iter().for_each(|r| d[r].fill(z as f32)),
            None => {}
        }
    }

    /// `glClear(GL_STENCIL_BUFFER_BIT)`: bits of `write_mask` take `value` inside the scissor.
    pub fn clear_stencil(&mut self, value: i32, write_mask: u32, scissor: Option<Rect>) {
        let Some(rect) = self.clip_rect(scissor) else {
            return;
        };
        let rows: Vec<_> = self.rows(rect).collect();
        let mask = write_mask as u8;
        let v = value as u8 & mask;
        if let Some(s) = &mut self.stencil {
            for r in rows {
                for p in &mut s[r] {
                    *p = (*p & !mask) | v;
                }
            }
        }
    }

    /// Colour of one pixel as floats (RGBA8 is divided by 255); `None` outside the buffer or
    /// for a missing colour buffer.
    pub fn pixel(&self, buffer: usize, x: i32, y: i32) -> Option<[f32; 4]> {
        let (x0, y0, _, _) = self.inside(Rect::new(x, y, 1, 1))?;
        let i = y0 * self.width as usize + x0;
        Some(match self.colors.get(buffer)? {
            ColorBuffer::Rgba8(px) => px[i].map(|c| f32::from(c) / 255.0),
            ColorBuffer::Rgba32f(px) => px[i],
        })
    }

    /// `glReadPixels(GL_RGBA, GL_UNSIGNED_BYTE)`: the rectangle as RGBA8 rows, bottom row
    /// first; float buffers are converted with GL's rounding. `None` unless the rectangle
    /// lies inside the buffer.
    pub fn read_rgba8(&self, buffer: usize, rect: Rect) -> Option<Vec<u8>> {
        let r = self.inside(rect)?;
        let mut out = Vec::with_capacity((r.2 - r.0) * (r.3 - r.1) * 4);
        match self.colors.get(buffer)? {
            ColorBuffer::Rgba8(px) => self.rows(r).for_each(|row| {
                px[row].iter().for_each(|p| out.extend_from_slice(p));
            }),
            ColorBuffer::Rgba32f(px) => self.rows(r).for_each(|row| {
                px[row].iter().for_each(|p| out.extend(p.map(unorm8)));
            }),
        }
        Some(out)
    }

    /// `glReadPixels(GL_RGBA, GL_FLOAT)`: four floats per pixel, bottom row first.
    pub fn read_rgba_f32(&self, buffer: usize, rect: Rect) -> Option<Vec<f32>> {
        let r = self.inside(rect)?;
        let mut out = Vec::with_capacity((r.2 - r.0) * (r.3 - r.1) * 4);
        match self.colors.get(buffer)? {
            ColorBuffer::Rgba8(px) => self.rows(r).for_each(|row| {
                px[row]
                    .iter()
                    .for_each(|p| out.extend(p.map(|c| f32::from(c) / 255.0)));
            }),
            ColorBuffer::Rgba32f(px) => self.rows(r).for_each(|row| {
                px[row].iter().for_each(|p| out.extend_from_slice(p));
            }),
        }
        Some(out)
    }

    /// The whole colour buffer as RGBA8, top row first (image order, for PNG output).
    pub fn image_top_down(&self, buffer: usize) -> Option<Vec<u8>> {
        let bottom_up = self.read_rgba8(buffer, self.full())?;
        let row = self.width as usize * 4;
        Some(
            bottom_up
                .chunks_exact(row)
                .rev()
                .flatten()
                .copied()
                .collect(),
        )
    }

    fn full(&self) -> Rect {
        Rect::new(0, 0, self.width as i32, self.height as i32)
    }

    /// Window depth in [0, 1] of the rectangle's pixels, bottom row first (24-bit values are
    /// divided by 2^24 - 1). `None` without a depth buffer or outside the buffer.
    pub fn read_depth(&self, rect: Rect) -> Option<Vec<f32>> {
        let r = self.inside(rect)?;
        let mut out = Vec::with_capacity((r.2 - r.0) * (r.3 - r.1));
        match self.depth.as_ref()? {
            DepthBuffer::D24(d) => self.rows(r).for_each(|row| {
                out.extend(
                    d[row]
                        .iter()
                        .map(|&v| (f64::from(v) / f64::from(D24_MAX)) as f32),
                );
            }),
            DepthBuffer::F32(d) => self.rows(r).for_each(|row| out.extend_from_slice(&d[row])),
        }
        Some(out)
    }

    /// The raw 24-bit depth values of the rectangle, bottom row first; `None` unless the
    /// depth buffer is [`DepthFormat::D24`].
    pub fn read_depth_d24(&self, rect: Rect) -> Option<Vec<u32>> {
        let r = self.inside(rect)?;
        match self.depth.as_ref()? {
            DepthBuffer::D24(d) => Some(
                self.rows(r)
                    .flat_map(|row| d[row].iter().copied())
                    .collect(),
            ),
            DepthBuffer::F32(_) => None,
        }
    }

    /// Stencil values of the rectangle, bottom row first.
    pub fn read_stencil(&self, rect: Rect) -> Option<Vec<u8>> {
        let r = self.inside(rect)?;
        let s = self.stencil.as_ref()?;
        Some(
            self.rows(r)
                .flat_map(|row| s[row].iter().copied())
                .collect(),
        )
    }

    /// Raw pointers to the buffers for the tile tasks of one draw.
    /// The pixels of colour buffer `buffer`, `width` per row, bottom row first: the whole
    /// buffer at once, for a caller that converts it to its own layout (an OSMesa buffer).
    pub fn color_pixels(&self, buffer: usize) -> Option<ColorPixels<'_>> {
        Some(match self.colors.get(buffer)? {
            ColorBuffer::Rgba8(px) => ColorPixels::Rgba8(px),
            ColorBuffer::Rgba32f(px) => ColorPixels::Rgba32f(px),
        })
    }

    /// Colour buffer `buffer` for writing, as [`Framebuffer::color_pixels`] lays it out.
    pub fn color_pixels_mut(&mut self, buffer: usize) -> Option<ColorPixelsMut<'_>> {
        Some(match self.colors.get_mut(buffer)? {
            ColorBuffer::Rgba8(px) => ColorPixelsMut::Rgba8(px),
            ColorBuffer::Rgba32f(px) => ColorPixelsMut::Rgba32f(px),
        })
    }

    /// Makes `pixels` colour buffer `buffer`'s storage, content included: the rasterizer
    /// then draws into the caller's memory, and what it holds is the buffer's image (as an
    /// OSMesa buffer is). False, and no change, unless the buffer is RGBA8 and `pixels` is
    /// non-null.
    ///
    /// # Safety
    /// `pixels` addresses `width * height` writable pixels, laid out as
    /// [`Framebuffer::color_pixels`] (bottom row first, no padding), that nothing else reads
    /// or writes until [`Framebuffer::reclaim_rgba8`] or the framebuffer is dropped.
    pub unsafe fn lend_rgba8(&mut self, buffer: usize, pixels: *mut [u8; 4]) -> bool {
        let n = self.width as usize * self.height as usize;
        let (Some(ColorBuffer::Rgba8(store)), Some(p)) =
            (self.colors.get_mut(buffer), std::ptr::NonNull::new(pixels))
        else {
            return false;
        };
        *store = Rgba8Store::Lent(p, n);
        true
    }

    /// Whether colour buffer `buffer` draws into lent memory.
    pub fn is_lent(&self, buffer: usize) -> bool {
        matches!(
            self.colors.get(buffer),
            Some(ColorBuffer::Rgba8(Rgba8Store::Lent(..)))
        )
    }

    /// Copies lent storage back into memory the framebuffer owns (the lender leaves its
    /// memory with the last image).
    pub fn reclaim_rgba8(&mut self, buffer: usize) {
        if let Some(ColorBuffer::Rgba8(store)) = self.colors.get_mut(buffer) {
            if let Rgba8Store::Lent(..) = store {
                *store = Rgba8Store::Owned(store.to_vec());
            }
        }
    }

    /// The whole depth buffer, laid out as [`Framebuffer::color_pixels`].
    pub fn depth_pixels(&self) -> Option<DepthPixels<'_>> {
        Some(match self.depth.as_ref()? {
            DepthBuffer::D24(d) => DepthPixels::D24(d),
            DepthBuffer::F32(d) => DepthPixels::F32(d),
        })
    }

    /// The whole stencil buffer, laid out as [`Framebuffer::color_pixels`].
    pub fn stencil_pixels(&self) -> Option<&[u8]> {
        self.stencil.as_deref()
    }

    /// The whole depth buffer for writing (a blit or a copy into a render target), laid out
    /// as [`Framebuffer::color_pixels`].
    pub fn depth_pixels_mut(&mut self) -> Option<DepthPixelsMut<'_>> {
        Some(match self.depth.as_mut()? {
            DepthBuffer::D24(d) => DepthPixelsMut::D24(d),
            DepthBuffer::F32(d) => DepthPixelsMut::F32(d),
        })
    }

    /// The whole stencil buffer for writing, laid out as [`Framebuffer::color_pixels`].
    pub fn stencil_pixels_mut(&mut self) -> Option<&mut [u8]> {
        self.stencil.as_deref_mut()
    }

    pub(crate) fn targets(&mut self) -> Targets {
        let mut colors = [ColorTarget::None; MAX_DRAW_BUFFERS];
        for (slot, buf) in colors.iter_mut().zip(&mut self.colors) {
            *slot = match buf {
                ColorBuffer::Rgba8(px) => ColorTarget::Rgba8(px.as_mut_ptr()),
                ColorBuffer::Rgba32f(px) => ColorTarget::Rgba32f(px.as_mut_ptr()),
            };
        }
        Targets {
            width: self.width as usize,
            height: self.height as usize,
            colors,
            depth: match &mut self.depth {
                Some(DepthBuffer::D24(d)) => DepthTarget::D24(d.as_mut_ptr()),
                Some(DepthBuffer::F32(d)) => DepthTarget::F32(d.as_mut_ptr()),
                None => DepthTarget::None,
            },
            stencil: self
                .stencil
                .as_mut()
                .map_or(std::ptr::null_mut(), |s| s.as_mut_ptr()),
        }
    }
}

/// A colour buffer seen by the tile tasks.
#[derive(Clone, Copy)]
pub(crate) enum ColorTarget {
    None,
    Rgba8(*mut [u8; 4]),
    Rgba32f(*mut [f32; 4]),
}

/// The depth buffer seen by the tile tasks.
#[derive(Clone, Copy)]
pub(crate) enum DepthTarget {
    None,
    D24(*mut u32),
    F32(*mut f32),
}

/// Raw views of a [`Framebuffer`]'s buffers, valid while the `&mut Framebuffer` it came from
/// is borrowed by the draw. Pixel `(x, y)` is at index `y * width + x` of every buffer.
#[derive(Clone, Copy)]
pub(crate) struct Targets {
    pub width: usize,
    pub height: usize,
    pub colors: [ColorTarget; MAX_DRAW_BUFFERS],
    pub depth: DepthTarget,
    /// Null without a stencil buffer.
    pub stencil: *mut u8,
}

// SAFETY: the pointers come from a framebuffer mutably borrowed for the whole draw, and the
// tile scheduler gives each tile's pixels to exactly one task (see `sched`), so no two
// threads access the same pixel.
unsafe impl Send for Targets {}
// SAFETY: as above; shared references to `Targets` only copy the pointers.
unsafe impl Sync for Targets {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_rounding_equals_round_for_every_input_near_the_halves() {
        for k in 0..=255u32 {
            for ulps in -3i32..=3 {
                let half = (k as f32 + 0.5) / 255.0;
                let c = f32::from_bits((half.to_bits() as i32 + ulps) as u32);
                assert_eq!(unorm8(c), (c.clamp(0.0, 1.0) * 255.0).round() as u8, "{c}");
            }
        }
        for k in (0..D24_MAX).step_by(9973) {
            let z = ((f64::from(k) + 0.5) / f64::from(D24_MAX)) as f32;
            for ulps in -2i32..=2 {
                let z = f32::from_bits((z.to_bits() as i32 + ulps) as u32);
                assert_eq!(
                    depth_to_d24(z),
                    (f64::from(z) * f64::from(D24_MAX)).round() as u32,
                    "{z}"
                );
            }
        }
    }

    #[test]
    fn conversions_follow_gl_rounding() {
        assert_eq!(unorm8(0.5), 128); // 127.5 rounds half away from zero
        assert_eq!(unorm8(127.49 / 255.0), 127);
        assert_eq!(unorm8(-3.0), 0);
        assert_eq!(unorm8(7.0), 255);
        assert_eq!(unorm8(f32::NAN), 0);
        assert_eq!(depth_to_d24(1.0), D24_MAX);
        assert_eq!(depth_to_d24(0.5), 8_388_608); // 8388607.5 rounds up
        assert_eq!(depth_to_d24(f32::NAN), 0);
    }

    #[test]
    fn clears_honour_scissor_and_masks_and_reads_are_bottom_up() {
        let mut fb =
            Framebuffer::new(4, 3, &[ColorFormat::Rgba8], Some(DepthFormat::D24), true).unwrap();
        fb.clear_color(0, [1.0, 0.5, 0.0, 1.0], [true; 4], None);
        fb.clear_color(
            0,
            [0.0, 0.0, 1.0, 0.0],
            [false, false, true, true],
            Some(Rect::new(1, 0, 2, 1)),
        );
        assert_eq!(fb.pixel(0, 1, 0), Some([1.0, 128.0 / 255.0, 1.0, 0.0]));
        assert_eq!(fb.pixel(0, 3, 0), Some([1.0, 128.0 / 255.0, 0.0, 1.0]));
        let img = fb.image_top_down(0).unwrap();
        // Bottom-left pixel (0,0) is the first pixel of the last image row.
        assert_eq!(&img[2 * 16..2 * 16 + 4], &[255, 128, 0, 255]);
        assert_eq!(&img[2 * 16 + 4..2 * 16 + 8], &[255, 128, 255, 0]);
        fb.clear_stencil(0xff, 0x0f, Some(Rect::new(-5, 2, 100, 100)));
        assert_eq!(fb.read_stencil(Rect::new(0, 1, 1, 2)), Some(vec![0, 0x0f]));
        fb.clear_depth(2.0, None);
        assert_eq!(
            fb.read_depth_d24(Rect::new(3, 2, 1, 1)),
            Some(vec![D24_MAX])
        );
        assert_eq!(
            fb.read_depth(Rect::new(3, 2, 2, 1)),
            None,
            "outside the buffer"
        );
    }

    #[test]
    fn rejects_bad_sizes() {
        assert!(Framebuffer::new(0, 1, &[], None, false).is_err());
        assert!(Framebuffer::new(8193, 1, &[], None, false).is_err());
        assert!(Framebuffer::new(1, 1, &[ColorFormat::Rgba8; 9], None, false).is_err());
    }
}
