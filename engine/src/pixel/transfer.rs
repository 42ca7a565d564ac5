//! Pixel transfer (GL 2.1 section 3.6.5): `glPixelTransfer`, `glPixelMap`,
//! `glGetPixelMap`, and the operations they configure, applied to pixel groups by the draw,
//! copy and read paths.

use crate::context::Context;
use crate::error::GlError;
use crate::gl::{self, GLenum, GLfloat, GLint};
use crate::lists::compiled;

/// `GL_MAX_PIXEL_MAP_TABLE` (Mesa's value).
pub const MAX_PIXEL_MAP_TABLE: usize = 256;

/// `glPixelTransfer` state (table 6.17).
#[derive(Clone, Debug, PartialEq)]
pub struct Transfer {
    /// `GL_MAP_COLOR`.
    pub map_color: bool,
    /// `GL_MAP_STENCIL`.
    pub map_stencil: bool,
    /// `GL_INDEX_SHIFT`.
    pub index_shift: i32,
    /// `GL_INDEX_OFFSET`.
    pub index_offset: i32,
    /// `GL_RED_SCALE` .. `GL_ALPHA_SCALE`.
    pub scale: [f32; 4],
    /// `GL_RED_BIAS` .. `GL_ALPHA_BIAS`.
    pub bias: [f32; 4],
    /// `GL_DEPTH_SCALE`.
    pub depth_scale: f32,
    /// `GL_DEPTH_BIAS`.
    pub depth_bias: f32,
}

impl Default for Transfer {
    fn default() -> Self {
        Self {
            map_color: false,
            map_stencil: false,
            index_shift: 0,
            index_offset: 0,
            scale: [1.0; 4],
            bias: [0.0; 4],
            depth_scale: 1.0,
            depth_bias: 0.0,
        }
    }
}

/// The ten pixel maps, in enumerant order from `GL_PIXEL_MAP_I_TO_I`; each initially one
/// entry of 0.
#[derive(Clone, Debug, PartialEq)]
pub struct PixelMaps {
    /// `tables[map - GL_PIXEL_MAP_I_TO_I]`.
    pub tables: [Vec<f32>; 10],
}

impl Default for PixelMaps {
    fn default() -> Self {
        Self {
            tables: std::array::from_fn(|_| vec![0.0]),
        }
    }
}

const S_TO_S: usize = 1;
const I_TO_R: usize = 2;
const R_TO_R: usize = 6;

impl PixelMaps {
    /// `index` through an index-addressed map (`I_TO_*`, `S_TO_S`): entry `index & (size - 1)`
    /// (the sizes are powers of two).
    fn by_index(&self, map: usize, index: i64) -> f32 {
        let t = &self.tables[map];
        t[(index as usize) & (t.len() - 1)]
    }

    /// A colour component through `R_TO_R` + `c`: entry `round(c * (size - 1))` of the
    /// clamped component.
    fn by_color(&self, c: usize, v: f64) -> f64 {
        let t = &self.tables[R_TO_R + c];
        let i = (v.clamp(0.0, 1.0) * (t.len() - 1) as f64 + 0.5) as usize;
        t[i.min(t.len() - 1)].into()
    }
}

/// The map index of a `GL_PIXEL_MAP_*` enumerant.
pub(crate) fn map_index(map: GLenum) -> Result<usize, GlError> {
    let i = map.wrapping_sub(gl::PIXEL_MAP_I_TO_I) as usize;
    if i < 10 {
        Ok(i)
    } else {
        Err(GlError::InvalidEnum)
    }
}

/// Whether map `i` holds colours in [0, 1] (the others hold indices).
fn holds_colors(i: usize) -> bool {
    i >= I_TO_R
}

impl Context {
    /// `glPixelTransferf`. `GL_MAP_COLOR`/`GL_MAP_STENCIL` are true for a non-zero value,
    /// `GL_INDEX_SHIFT`/`_OFFSET` take the value rounded; other names are
    /// `GL_INVALID_ENUM`.
    pub fn pixel_transfer_f(&mut self, pname: GLenum, param: GLfloat) {
        compiled!(self, move |c| c.pixel_transfer_f(pname, param));
        if !self.check_outside_begin_end() {
            return;
        }
        let t = &mut self.pixel.transfer;
        match pname {
            gl::MAP_COLOR => t.map_color = param != 0.0,
            gl::MAP_STENCIL => t.map_stencil = param != 0.0,
            gl::INDEX_SHIFT => t.index_shift = param.round() as i32,
            gl::INDEX_OFFSET => t.index_offset = param.round() as i32,
            gl::RED_SCALE => t.scale[0] = param,
            gl::GREEN_SCALE => t.scale[1] = param,
            gl::BLUE_SCALE => t.scale[2] = param,
            gl::ALPHA_SCALE => t.scale[3] = param,
            gl::RED_BIAS => t.bias[0] = param,
            gl::GREEN_BIAS => t.bias[1] = param,
            gl::BLUE_BIAS => t.bias[2] = param,
            gl::ALPHA_BIAS => t.bias[3] = param,
            gl::DEPTH_SCALE => t.depth_scale = param,
            gl::DEPTH_BIAS => t.depth_bias = param,
            _ => self.record(GlError::InvalidEnum),
        }
    }

    /// `glPixelTransferi`.
    pub fn pixel_transfer_i(&mut self, pname: GLenum, param: GLint) {
        compiled!(self, move |c| c.pixel_transfer_i(pname, param));
        match pname {
            // Exact for every integer (a float would round large shifts and offsets).
            gl::INDEX_SHIFT | gl::INDEX_OFFSET => {
                if !self.check_outside_begin_end() {
                    return;
                }
                let t = &mut self.pixel.transfer;
                if pname == gl::INDEX_SHIFT {
                    t.index_shift = param;
                } else {
                    t.index_offset = param;
                }
            }
            _ => self.pixel_transfer_f(pname, param as f32),
        }
    }

    /// `glPixelMapfv`: the first `mapsize` values of `values` become `map`. Colour maps
    /// (`GL_PIXEL_MAP_I_TO_R` .. `_A_TO_A`) are clamped to [0, 1]. An unknown map is
    /// `GL_INVALID_ENUM`; a size below 1 or above `GL_MAX_PIXEL_MAP_TABLE`, an
    /// index-addressed map (`I_TO_*`, `S_TO_S`) whose size is not a power of two, or a slice
    /// shorter than `mapsize` `GL_INVALID_VALUE`.
    pub fn pixel_map_fv(&mut self, map: GLenum, mapsize: GLint, values: &[GLfloat]) {
        compiled!(self, {
            let values = values.to_vec();
            move |c| c.pixel_map_fv(map, mapsize, &values)
        });
        let r = self.set_pixel_map(map, mapsize, values.len(), |i| values[i], |v| v);
        super::record_result(self, r);
    }

    /// `glPixelMapuiv`: colour maps take `v / (2^32 - 1)`, index maps the value.
    pub fn pixel_map_uiv(&mut self, map: GLenum, mapsize: GLint, values: &[u32]) {
        compiled!(self, {
            let values = values.to_vec();
            move |c| c.pixel_map_uiv(map, mapsize, &values)
        });
        let r = self.set_pixel_map(
            map,
            mapsize,
            values.len(),
            |i| values[i] as f32,
            |v| (f64::from(v) / 4294967295.0) as f32,
        );
        super::record_result(self, r);
    }

    /// `glPixelMapusv`: colour maps take `v / 65535`, index maps the value.
    pub fn pixel_map_usv(&mut self, map: GLenum, mapsize: GLint, values: &[u16]) {
        compiled!(self, {
            let values = values.to_vec();
            move |c| c.pixel_map_usv(map, mapsize, &values)
        });
        let r = self.set_pixel_map(
            map,
            mapsize,
            values.len(),
            |i| f32::from(values[i]),
            |v| v / 65535.0,
        );
        super::record_result(self, r);
    }

    fn set_pixel_map(
        &mut self,
        map: GLenum,
        mapsize: GLint,
        len: usize,
        value: impl Fn(usize) -> f32,
        normalize: impl Fn(f32) -> f32,
    ) -> Result<(), GlError> {
        if self.in_begin_end() {
            return Err(GlError::InvalidOperation);
        }
        let i = map_index(map)?;
        let n = usize::try_from(mapsize).map_err(|_| GlError::InvalidValue)?;
        if !(1..=MAX_PIXEL_MAP_TABLE).contains(&n)
            || n > len
            || (i <= I_TO_R + 3 && !n.is_power_of_two())
        {
            return Err(GlError::InvalidValue);
        }
        self.pixel.maps.tables[i] = (0..n)
            .map(|k| {
                let v = value(k);
                if holds_colors(i) {
                    normalize(v).clamp(0.0, 1.0)
                } else {
                    v
                }
            })
            .collect();
        Ok(())
    }

    /// `glGetPixelMapfv`: the table of `map` (empty and `GL_INVALID_ENUM` for an unknown map).
    pub fn get_pixel_mapfv(&mut self, map: GLenum) -> Vec<GLfloat> {
        self.get_pixel_map(map, |v, _| v)
    }

    /// `glGetPixelMapuiv`: colour maps as `round(v * (2^32 - 1))`, index maps as integers.
    pub fn get_pixel_mapuiv(&mut self, map: GLenum) -> Vec<u32> {
        self.get_pixel_map(map, |v, color| {
            if color {
                (f64::from(v) * 4294967295.0).round() as u32
            } else {
                v as u32
            }
        })
    }

    /// `glGetPixelMapusv`: colour maps as `round(v * 65535)`, index maps as integers.
    pub fn get_pixel_mapusv(&mut self, map: GLenum) -> Vec<u16> {
        self.get_pixel_map(map, |v, color| {
            if color {
                (v * 65535.0).round() as u16
            } else {
                v as u16
            }
        })
    }

    fn get_pixel_map<T>(&mut self, map: GLenum, convert: impl Fn(f32, bool) -> T) -> Vec<T> {
        if !self.check_outside_begin_end() {
            return Vec::new();
        }
        match map_index(map) {
            Ok(i) => self.pixel.maps.tables[i]
                .iter()
                .map(|&v| convert(v, holds_colors(i)))
                .collect(),
            Err(e) => {
                self.record(e);
                Vec::new()
            }
        }
    }
}

impl Transfer {
    /// Whether colour groups change under transfer at all (the fast paths skip it).
    pub fn color_is_identity(&self) -> bool {
        !self.map_color && self.scale == [1.0; 4] && self.bias == [0.0; 4]
    }

    /// An RGBA group through scale and bias and, with `GL_MAP_COLOR`, the colour maps, then
    /// clamped to [0, 1] (the final conversion of section 3.6.5).
    pub fn color(&self, maps: &PixelMaps, c: [f64; 4]) -> [f64; 4] {
        self.color_clamped_if(maps, c, true)
    }

    /// [`Self::color`], clamped only when `clamp` (`glReadPixels` under
    /// `GL_CLAMP_READ_COLOR`, [`crate::color_clamp`]).
    pub fn color_clamped_if(&self, maps: &PixelMaps, c: [f64; 4], clamp: bool) -> [f64; 4] {
        std::array::from_fn(|k| {
            let v = c[k] * f64::from(self.scale[k]) + f64::from(self.bias[k]);
            let v = if self.map_color {
                maps.by_color(k, v)
            } else {
                v
            };
            if clamp {
                v.clamp(0.0, 1.0)
            } else {
                v
            }
        })
    }

    /// A colour index through shift and offset, then the `I_TO_R..A` maps (RGBA mode always
    /// maps indices to colours).
    pub fn index_to_color(&self, maps: &PixelMaps, index: i64) -> [f64; 4] {
        let i = self.shift_offset(index);
        std::array::from_fn(|k| f64::from(maps.by_index(I_TO_R + k, i).clamp(0.0, 1.0)))
    }

    /// A stencil index through shift and offset and, with `GL_MAP_STENCIL`, the `S_TO_S` map.
    pub fn stencil(&self, maps: &PixelMaps, index: i64) -> i64 {
        let i = self.shift_offset(index);
        if self.map_stencil {
            maps.by_index(S_TO_S, i) as i64
        } else {
            i
        }
    }

    /// `GL_INDEX_SHIFT` (left for positive values, right for negative) then `GL_INDEX_OFFSET`.
    fn shift_offset(&self, index: i64) -> i64 {
        let s = self.index_shift;
        let shifted = if s >= 0 {
            index.checked_shl(s as u32).unwrap_or(0)
        } else {
            index >> (-(s as i64)).min(63)
        };
        shifted.wrapping_add(self.index_offset.into())
    }

    /// A depth value through scale and bias, clamped to [0, 1].
    pub fn depth(&self, d: f64) -> f64 {
        (d * f64::from(self.depth_scale) + f64::from(self.depth_bias)).clamp(0.0, 1.0)
    }
}
