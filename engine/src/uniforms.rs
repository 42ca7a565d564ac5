//! Uniform locations and values (`glGetUniformLocation`, `glUniform*`, `glGetUniform*`,
//! OpenGL 2.1 section 2.15.3), written straight into the program's packed uniform block.
//!
//! Locations: each active uniform the application can set has `size` consecutive
//! locations, one per array element, in `glGetActiveUniform` order, so `t[1]` is the
//! location of `t` plus one. Errors follow the specification: no current program or a
//! location that is not one of the program's is `GL_INVALID_OPERATION` (location -1 is
//! silently ignored), as are type mismatches (a `float` set with `glUniform1i`, a `vec3`
//! with `glUniform4f`, a sampler with anything but `glUniform1i{v}`) and `count > 1` on a
//! non-array; `count < 0` and a sampler unit out of range are `GL_INVALID_VALUE`. Setting
//! past the end of an array writes the elements that exist. Booleans accept both float and
//! int calls and are stored as 0/1.

use std::collections::HashMap;

use tessera_glsl::program::GlType;

use crate::context::Context;
use crate::error::GlError;
use crate::gl::{GLboolean, GLfloat, GLint, GLsizei, GLuint};
use crate::lists::compiled;
use crate::objects::Linked;
use crate::pack::Executable;
use tessera_glsl::uniform_state::limits::MAX_COMBINED_TEXTURE_IMAGE_UNITS;

/// What one GL uniform location designates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Location {
    /// Index into `Program::active_uniforms`.
    pub active: u32,
    /// Array element of that active uniform.
    pub element: u32,
}

/// The scalar kind of a uniform type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Float,
    Int,
    Bool,
    Sampler,
}

/// Kind, components per element, and matrix shape (columns, rows) of a GL type.
fn shape(ty: GlType) -> (Kind, u32, Option<(u32, u32)>) {
    use GlType::*;
    let n = ty.components();
    match ty {
        Float | FloatVec2 | FloatVec3 | FloatVec4 => (Kind::Float, n, None),
        Int | IntVec2 | IntVec3 | IntVec4 => (Kind::Int, n, None),
        Bool | BoolVec2 | BoolVec3 | BoolVec4 => (Kind::Bool, n, None),
        FloatMat2 => (Kind::Float, n, Some((2, 2))),
        FloatMat3 => (Kind::Float, n, Some((3, 3))),
        FloatMat4 => (Kind::Float, n, Some((4, 4))),
        FloatMat2x3 => (Kind::Float, n, Some((2, 3))),
        FloatMat2x4 => (Kind::Float, n, Some((2, 4))),
        FloatMat3x2 => (Kind::Float, n, Some((3, 2))),
        FloatMat3x4 => (Kind::Float, n, Some((3, 4))),
        FloatMat4x2 => (Kind::Float, n, Some((4, 2))),
        FloatMat4x3 => (Kind::Float, n, Some((4, 3))),
        _ => (Kind::Sampler, 1, None),
    }
}

/// The form of a `glUniform*` call.
#[derive(Clone, Copy, Debug)]
enum Call {
    /// `glUniform{n}f[v]` or `glUniform{n}i[v]`.
    Vector { float: bool, n: u32 },
    /// `glUniformMatrix{c}x{r}fv`.
    Matrix {
        cols: u32,
        rows: u32,
        transpose: bool,
    },
}

/// The values of a call.
#[derive(Clone, Copy, Debug)]
enum Values<'a> {
    F(&'a [f32]),
    I(&'a [i32]),
}

impl Values<'_> {
    fn len(&self) -> usize {
        match self {
            Values::F(v) => v.len(),
            Values::I(v) => v.len(),
        }
    }

    fn as_f32(&self, i: usize) -> f32 {
        match self {
            Values::F(v) => v[i],
            Values::I(v) => v[i] as f32,
        }
    }

    fn as_i32(&self, i: usize) -> i32 {
        match self {
            // Only reached for booleans from float calls, where just "non-zero" matters.
            Values::F(v) => (v[i] != 0.0) as i32,
            Values::I(v) => v[i],
        }
    }
}

/// Splits `t[12]` into `("t", Some(12))`; rejects malformed indices (`t[]`, `t[01]`, `t[-1]`).
fn split_index(name: &str) -> Option<(&str, Option<u32>)> {
    let Some(body) = name.strip_suffix(']') else {
        return Some((name, None));
    };
    let open = body.rfind('[')?;
    let digits = &body[open + 1..];
    let valid = !digits.is_empty()
        && digits.bytes().all(|b| b.is_ascii_digit())
        && (digits == "0" || !digits.starts_with('0'));
    if !valid {
        return None;
    }
    Some((&body[..open], Some(digits.parse().ok()?)))
}

/// The first location of each active uniform, by its GL name without a trailing `[0]`.
fn location_index(linked: &Linked) -> HashMap<&str, (u32, bool)> {
    let mut first = HashMap::new();
    for (loc, l) in linked.locations.iter().enumerate() {
        if l.element != 0 {
            continue;
        }
        if let Some(au) = linked
            .primary
            .program
            .active_uniforms
            .get(l.active as usize)
        {
            let (base, array) = match au.name.strip_suffix("[0]") {
                Some(b) => (b, true),
                None => (au.name.as_str(), false),
            };
            first.insert(base, (loc as u32, array));
        }
    }
    first
}

/// A description of the first pair of samplers of different types that share a unit, if
/// any (GL 2.1 section 2.15.4: such a program does not validate and draws fail).
pub(crate) fn sampler_conflict(exe: &Executable) -> Option<String> {
    let p = &exe.program;
    let words = exe.block.as_slice();
    let mut seen: HashMap<u32, (&str, tessera_glsl::ir::TexDim, bool)> = HashMap::new();
    for s in p.vertex.samplers.iter().chain(&p.fragment.samplers) {
        let e = p.uniforms.get(s.unit_entry as usize)?;
        let unit = words
            .get((e.offset + s.element * e.components) as usize)?
            .to_bits();
        match seen.get(&unit) {
            Some(&(other, dim, shadow)) if (dim, shadow) != (s.dim, s.shadow) => {
                return Some(format!(
                    "error: samplers `{other}` and `{}` of different types use texture unit {unit}\n",
                    s.name
                ));
            }
            Some(_) => {}
            None => {
                seen.insert(unit, (s.name.as_str(), s.dim, s.shadow));
            }
        }
    }
    None
}

impl Context {
    /// The current program's link result, for the uniform calls: `GL_INVALID_OPERATION`
    /// without a current, successfully linked program.
    fn current_linked(&mut self) -> Result<&mut Linked, GlError> {
        let cur = self.objects.current;
        match self.objects.programs.get_mut(&cur) {
            Some(p) if p.link_status => p.linked.as_mut().ok_or(GlError::InvalidOperation),
            _ => Err(GlError::InvalidOperation),
        }
    }

    /// `glGetUniformLocation`: -1 for unknown names and `gl_` built-ins;
    /// `GL_INVALID_OPERATION` for a program that is not linked.
    pub fn get_uniform_location(&mut self, program: GLuint, name: &str) -> GLint {
        let r = self.objects.program(program).and_then(|p| {
            let l = p
                .linked
                .as_ref()
                .filter(|_| p.link_status)
                .ok_or(GlError::InvalidOperation)?;
            if name.starts_with("gl_") {
                return Ok(-1);
            }
            let Some((base, index)) = split_index(name) else {
                return Ok(-1);
            };
            let index_map = location_index(l);
            let loc = match (index_map.get(base), index) {
                (Some(&(first, _)), None) => Some(first),
                (Some(&(first, true)), Some(i)) => {
                    let size = l.locations.get(first as usize).and_then(|loc| {
                        l.primary
                            .program
                            .active_uniforms
                            .get(loc.active as usize)
                            .map(|au| au.size)
                    });
                    size.filter(|&s| i < s).map(|_| first + i)
                }
                _ => None,
            };
            Ok(loc.map_or(-1, |v| v as GLint))
        });
        r.unwrap_or_else(|e| {
            self.record(e);
            -1
        })
    }

    fn uniform(&mut self, location: GLint, count: GLsizei, call: Call, values: Values) {
        if !self.check_outside_begin_end() {
            return;
        }
        if let Err(e) = self.try_uniform(location, count, call, values) {
            self.record(e);
        }
    }

    fn try_uniform(
        &mut self,
        location: GLint,
        count: GLsizei,
        call: Call,
        values: Values,
    ) -> Result<(), GlError> {
        let linked = self.current_linked()?;
        if count < 0 {
            return Err(GlError::InvalidValue);
        }
        if location == -1 {
            return Ok(());
        }
        let loc = usize::try_from(location)
            .ok()
            .and_then(|l| linked.locations.get(l))
            .copied()
            .ok_or(GlError::InvalidOperation)?;
        let program = std::sync::Arc::clone(&linked.primary.program);
        let au = program
            .active_uniforms
            .get(loc.active as usize)
            .ok_or(GlError::InvalidOperation)?;
        let entry = program
            .uniforms
            .get(au.entry as usize)
            .ok_or(GlError::InvalidOperation)?;
        let (kind, comps, matrix) = shape(au.ty);
        let compatible = match call {
            Call::Vector { float, n } => {
                matrix.is_none()
                    && n == comps
                    && match kind {
                        Kind::Float => float,
                        Kind::Int => !float,
                        Kind::Bool => true,
                        Kind::Sampler => !float && n == 1,
                    }
            }
            Call::Matrix { cols, rows, .. } => matrix == Some((cols, rows)),
        };
        if !compatible {
            return Err(GlError::InvalidOperation);
        }
        let is_array = au.name.ends_with(']');
        if count > 1 && !is_array {
            return Err(GlError::InvalidOperation);
        }
        let count = count as usize;
        if values.len() < count * comps as usize {
            return Err(GlError::InvalidValue);
        }
        let elements = count.min(au.size.saturating_sub(loc.element) as usize);
        if kind == Kind::Sampler {
            let units = (0..elements).map(|i| values.as_i32(i));
            if units
                .clone()
                .any(|u| !(0..MAX_COMBINED_TEXTURE_IMAGE_UNITS as i32).contains(&u))
            {
                return Err(GlError::InvalidValue);
            }
        }
        let words = linked.primary.block.as_mut_slice();
        let stride = entry.components as usize;
        for i in 0..elements {
            let element = (au.first_element + loc.element) as usize + i;
            let base = entry.offset as usize + element * stride;
            for k in 0..comps as usize {
                // Matrices are stored column-major; a transposed input is row-major.
                let src = match call {
                    Call::Matrix {
                        cols,
                        rows,
                        transpose: true,
                    } => {
                        let (c, r) = (k / rows as usize, k % rows as usize);
                        r * cols as usize + c
                    }
                    _ => k,
                } + i * comps as usize;
                let word = match kind {
                    Kind::Float => values.as_f32(src),
                    Kind::Int | Kind::Sampler => f32::from_bits(values.as_i32(src) as u32),
                    Kind::Bool => f32::from_bits((values.as_i32(src) != 0) as u32),
                };
                if let Some(w) = words.get_mut(base + k) {
                    *w = word;
                }
            }
        }
        linked.uniform_gen += 1;
        Ok(())
    }

    /// `glUniform1f`.
    pub fn uniform_1f(&mut self, location: GLint, v0: GLfloat) {
        compiled!(self, move |c| c.uniform_1f(location, v0));
        self.uniform(
            location,
            1,
            Call::Vector { float: true, n: 1 },
            Values::F(&[v0]),
        );
    }

    /// `glUniform2f`.
    pub fn uniform_2f(&mut self, location: GLint, v0: GLfloat, v1: GLfloat) {
        compiled!(self, move |c| c.uniform_2f(location, v0, v1));
        self.uniform(
            location,
            1,
            Call::Vector { float: true, n: 2 },
            Values::F(&[v0, v1]),
        );
    }

    /// `glUniform3f`.
    pub fn uniform_3f(&mut self, location: GLint, v0: GLfloat, v1: GLfloat, v2: GLfloat) {
        compiled!(self, move |c| c.uniform_3f(location, v0, v1, v2));
        self.uniform(
            location,
            1,
            Call::Vector { float: true, n: 3 },
            Values::F(&[v0, v1, v2]),
        );
    }

    /// `glUniform4f`.
    pub fn uniform_4f(
        &mut self,
        location: GLint,
        v0: GLfloat,
        v1: GLfloat,
        v2: GLfloat,
        v3: GLfloat,
    ) {
        compiled!(self, move |c| c.uniform_4f(location, v0, v1, v2, v3));
        self.uniform(
            location,
            1,
            Call::Vector { float: true, n: 4 },
            Values::F(&[v0, v1, v2, v3]),
        );
    }

    /// `glUniform1i` (also samplers: the value is a texture unit).
    pub fn uniform_1i(&mut self, location: GLint, v0: GLint) {
        compiled!(self, move |c| c.uniform_1i(location, v0));
        self.uniform(
            location,
            1,
            Call::Vector { float: false, n: 1 },
            Values::I(&[v0]),
        );
    }

    /// `glUniform2i`.
    pub fn uniform_2i(&mut self, location: GLint, v0: GLint, v1: GLint) {
        compiled!(self, move |c| c.uniform_2i(location, v0, v1));
        self.uniform(
            location,
            1,
            Call::Vector { float: false, n: 2 },
            Values::I(&[v0, v1]),
        );
    }

    /// `glUniform3i`.
    pub fn uniform_3i(&mut self, location: GLint, v0: GLint, v1: GLint, v2: GLint) {
        compiled!(self, move |c| c.uniform_3i(location, v0, v1, v2));
        self.uniform(
            location,
            1,
            Call::Vector { float: false, n: 3 },
            Values::I(&[v0, v1, v2]),
        );
    }

    /// `glUniform4i`.
    pub fn uniform_4i(&mut self, location: GLint, v0: GLint, v1: GLint, v2: GLint, v3: GLint) {
        compiled!(self, move |c| c.uniform_4i(location, v0, v1, v2, v3));
        self.uniform(
            location,
            1,
            Call::Vector { float: false, n: 4 },
            Values::I(&[v0, v1, v2, v3]),
        );
    }

    /// `glUniform1fv`: `count` elements from `v`.
    pub fn uniform_1fv(&mut self, location: GLint, count: GLsizei, v: &[GLfloat]) {
        compiled!(self, {
            let v = v.to_vec();
            move |c| c.uniform_1fv(location, count, &v)
        });
        self.uniform(
            location,
            count,
            Call::Vector { float: true, n: 1 },
            Values::F(v),
        );
    }

    /// `glUniform2fv`.
    pub fn uniform_2fv(&mut self, location: GLint, count: GLsizei, v: &[GLfloat]) {
        compiled!(self, {
            let v = v.to_vec();
            move |c| c.uniform_2fv(location, count, &v)
        });
        self.uniform(
            location,
            count,
            Call::Vector { float: true, n: 2 },
            Values::F(v),
        );
    }

    /// `glUniform3fv`.
    pub fn uniform_3fv(&mut self, location: GLint, count: GLsizei, v: &[GLfloat]) {
        compiled!(self, {
            let v = v.to_vec();
            move |c| c.uniform_3fv(location, count, &v)
        });
        self.uniform(
            location,
            count,
            Call::Vector { float: true, n: 3 },
            Values::F(v),
        );
    }

    /// `glUniform4fv`.
    pub fn uniform_4fv(&mut self, location: GLint, count: GLsizei, v: &[GLfloat]) {
        compiled!(self, {
            let v = v.to_vec();
            move |c| c.uniform_4fv(location, count, &v)
        });
        self.uniform(
            location,
            count,
            Call::Vector { float: true, n: 4 },
            Values::F(v),
        );
    }

    /// `glUniform1iv` (also sampler arrays).
    pub fn uniform_1iv(&mut self, location: GLint, count: GLsizei, v: &[GLint]) {
        compiled!(self, {
            let v = v.to_vec();
            move |c| c.uniform_1iv(location, count, &v)
        });
        self.uniform(
            location,
            count,
            Call::Vector { float: false, n: 1 },
            Values::I(v),
        );
    }

    /// `glUniform2iv`.
    pub fn uniform_2iv(&mut self, location: GLint, count: GLsizei, v: &[GLint]) {
        compiled!(self, {
            let v = v.to_vec();
            move |c| c.uniform_2iv(location, count, &v)
        });
        self.uniform(
            location,
            count,
            Call::Vector { float: false, n: 2 },
            Values::I(v),
        );
    }

    /// `glUniform3iv`.
    pub fn uniform_3iv(&mut self, location: GLint, count: GLsizei, v: &[GLint]) {
        compiled!(self, {
            let v = v.to_vec();
            move |c| c.uniform_3iv(location, count, &v)
        });
        self.uniform(
            location,
            count,
            Call::Vector { float: false, n: 3 },
            Values::I(v),
        );
    }

    /// `glUniform4iv`.
    pub fn uniform_4iv(&mut self, location: GLint, count: GLsizei, v: &[GLint]) {
        compiled!(self, {
            let v = v.to_vec();
            move |c| c.uniform_4iv(location, count, &v)
        });
        self.uniform(
            location,
            count,
            Call::Vector { float: false, n: 4 },
            Values::I(v),
        );
    }

    fn uniform_matrix(
        &mut self,
        cols: u32,
        rows: u32,
        location: GLint,
        count: GLsizei,
        transpose: GLboolean,
        v: &[GLfloat],
    ) {
        self.uniform(
            location,
            count,
            Call::Matrix {
                cols,
                rows,
                transpose,
            },
            Values::F(v),
        );
    }

    /// `glUniformMatrix2fv` (`transpose`: the values are row-major).
    pub fn uniform_matrix_2fv(
        &mut self,
        location: GLint,
        count: GLsizei,
        transpose: GLboolean,
        v: &[GLfloat],
    ) {
        compiled!(self, {
            let v = v.to_vec();
            move |c| c.uniform_matrix_2fv(location, count, transpose, &v)
        });
        self.uniform_matrix(2, 2, location, count, transpose, v);
    }

    /// `glUniformMatrix3fv`.
    pub fn uniform_matrix_3fv(
        &mut self,
        location: GLint,
        count: GLsizei,
        transpose: GLboolean,
        v: &[GLfloat],
    ) {
        compiled!(self, {
            let v = v.to_vec();
            move |c| c.uniform_matrix_3fv(location, count, transpose, &v)
        });
        self.uniform_matrix(3, 3, location, count, transpose, v);
    }

    /// `glUniformMatrix4fv`.
    pub fn uniform_matrix_4fv(
        &mut self,
        location: GLint,
        count: GLsizei,
        transpose: GLboolean,
        v: &[GLfloat],
    ) {
        compiled!(self, {
            let v = v.to_vec();
            move |c| c.uniform_matrix_4fv(location, count, transpose, &v)
        });
        self.uniform_matrix(4, 4, location, count, transpose, v);
    }

    /// `glUniformMatrix2x3fv` (2 columns, 3 rows).
    pub fn uniform_matrix_2x3fv(
        &mut self,
        location: GLint,
        count: GLsizei,
        transpose: GLboolean,
        v: &[GLfloat],
    ) {
        compiled!(self, {
            let v = v.to_vec();
            move |c| c.uniform_matrix_2x3fv(location, count, transpose, &v)
        });
        self.uniform_matrix(2, 3, location, count, transpose, v);
    }

    /// `glUniformMatrix3x2fv`.
    pub fn uniform_matrix_3x2fv(
        &mut self,
        location: GLint,
        count: GLsizei,
        transpose: GLboolean,
        v: &[GLfloat],
    ) {
        compiled!(self, {
            let v = v.to_vec();
            move |c| c.uniform_matrix_3x2fv(location, count, transpose, &v)
        });
        self.uniform_matrix(3, 2, location, count, transpose, v);
    }

    /// `glUniformMatrix2x4fv`.
    pub fn uniform_matrix_2x4fv(
        &mut self,
        location: GLint,
        count: GLsizei,
        transpose: GLboolean,
        v: &[GLfloat],
    ) {
        compiled!(self, {
            let v = v.to_vec();
            move |c| c.uniform_matrix_2x4fv(location, count, transpose, &v)
        });
        self.uniform_matrix(2, 4, location, count, transpose, v);
    }

    /// `glUniformMatrix4x2fv`.
    pub fn uniform_matrix_4x2fv(
        &mut self,
        location: GLint,
        count: GLsizei,
        transpose: GLboolean,
        v: &[GLfloat],
    ) {
        compiled!(self, {
            let v = v.to_vec();
            move |c| c.uniform_matrix_4x2fv(location, count, transpose, &v)
        });
        self.uniform_matrix(4, 2, location, count, transpose, v);
    }

    /// `glUniformMatrix3x4fv`.
    pub fn uniform_matrix_3x4fv(
        &mut self,
        location: GLint,
        count: GLsizei,
        transpose: GLboolean,
        v: &[GLfloat],
    ) {
        compiled!(self, {
            let v = v.to_vec();
            move |c| c.uniform_matrix_3x4fv(location, count, transpose, &v)
        });
        self.uniform_matrix(3, 4, location, count, transpose, v);
    }

    /// `glUniformMatrix4x3fv`.
    pub fn uniform_matrix_4x3fv(
        &mut self,
        location: GLint,
        count: GLsizei,
        transpose: GLboolean,
        v: &[GLfloat],
    ) {
        compiled!(self, {
            let v = v.to_vec();
            move |c| c.uniform_matrix_4x3fv(location, count, transpose, &v)
        });
        self.uniform_matrix(4, 3, location, count, transpose, v);
    }

    /// The words of one uniform element (its kind and raw words), for `glGetUniform*`.
    fn uniform_words(
        &mut self,
        program: GLuint,
        location: GLint,
    ) -> Result<(Kind, Vec<f32>), GlError> {
        let p = self.objects.program(program)?;
        let l = p
            .linked
            .as_ref()
            .filter(|_| p.link_status)
            .ok_or(GlError::InvalidOperation)?;
        let loc = usize::try_from(location)
            .ok()
            .and_then(|i| l.locations.get(i))
            .ok_or(GlError::InvalidOperation)?;
        let prog = &l.primary.program;
        let au = prog
            .active_uniforms
            .get(loc.active as usize)
            .ok_or(GlError::InvalidOperation)?;
        let e = prog
            .uniforms
            .get(au.entry as usize)
            .ok_or(GlError::InvalidOperation)?;
        let (kind, comps, _) = shape(au.ty);
        let at = (e.offset + (au.first_element + loc.element) * e.components) as usize;
        let words = l
            .primary
            .block
            .as_slice()
            .get(at..at + comps as usize)
            .ok_or(GlError::InvalidOperation)?;
        Ok((kind, words.to_vec()))
    }

    /// `glGetUniformfv`: the element's components (a matrix column-major); ints and bools
    /// converted to float.
    pub fn get_uniform_fv(&mut self, program: GLuint, location: GLint) -> Vec<GLfloat> {
        match self.uniform_words(program, location) {
            Ok((Kind::Float, w)) => w,
            Ok((_, w)) => w.into_iter().map(|v| v.to_bits() as i32 as f32).collect(),
            Err(e) => {
                self.record(e);
                Vec::new()
            }
        }
    }

    /// `glGetUniformiv`: floats rounded to the nearest integer.
    pub fn get_uniform_iv(&mut self, program: GLuint, location: GLint) -> Vec<GLint> {
        match self.uniform_words(program, location) {
            Ok((Kind::Float, w)) => w.into_iter().map(|v| v.round() as GLint).collect(),
            Ok((_, w)) => w.into_iter().map(|v| v.to_bits() as i32).collect(),
            Err(e) => {
                self.record(e);
                Vec::new()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_parsing() {
        assert_eq!(split_index("t"), Some(("t", None)));
        assert_eq!(split_index("t[1]"), Some(("t", Some(1))));
        assert_eq!(split_index("lights[2].pos"), Some(("lights[2].pos", None)));
        assert_eq!(split_index("s.a[10]"), Some(("s.a", Some(10))));
        assert_eq!(split_index("t[0]"), Some(("t", Some(0))));
        assert_eq!(split_index("t[01]"), None);
        assert_eq!(split_index("t[]"), None);
        assert_eq!(split_index("t[-1]"), None);
        assert_eq!(split_index("t[x]"), None);
        assert_eq!(split_index("t]"), None);
    }
}
