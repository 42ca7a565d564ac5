//! Immediate mode: `glBegin`/`glEnd` and the current-attribute calls in every type.
//!
//! The engine takes floats; integer arguments of colours, normals and the `N` forms of
//! `glVertexAttrib` are converted by Table 2.9 of the GL 2.1 specification ([`Norm`]), other
//! integers and doubles by a plain conversion, as the specification says.

use super::arr;
use crate::types::*;

/// Table 2.9: an integer component as a normalized float (unsigned `c / (2^b - 1)`, signed
/// `(2c + 1) / (2^b - 1)`).
pub(crate) trait Norm: Copy {
    /// The component as GL converts it.
    fn norm(self) -> f32;
}

macro_rules! norm_unsigned {
    ($($t:ty),*) => {$(impl Norm for $t {
        fn norm(self) -> f32 {
            (f64::from(self) / f64::from(<$t>::MAX)) as f32
        }
    })*};
}
macro_rules! norm_signed {
    ($($t:ty => $u:ty),*) => {$(impl Norm for $t {
        fn norm(self) -> f32 {
            ((2.0 * f64::from(self) + 1.0) / f64::from(<$u>::MAX)) as f32
        }
    })*};
}
norm_unsigned!(u8, u16, u32);
norm_signed!(i8 => u8, i16 => u16, i32 => u32);

fn norm<T: Norm>(v: T) -> f32 {
    v.norm()
}

entries! {
    fn glBegin(mode: GLenum) = gl |c| c.begin(mode);
    fn glEnd() = gl |c| c.end();
    fn glEdgeFlag(flag: GLboolean) = gl |c| c.edge_flag(flag != 0);
    fn glEdgeFlagv(flag: *const GLboolean) = gl |c| if let Some([f]) = arr::<_, 1>(flag) { c.edge_flag(f != 0) };
    fn glVertex2s(x: GLshort, y: GLshort) = gl |c| c.vertex_4f(x as f32, y as f32, 0.0, 1.0);
    fn glVertex2sv(v: *const GLshort) = gl |c| if let Some(v) = arr::<_, 2>(v) { c.vertex_4f(v[0] as f32, v[1] as f32, 0.0, 1.0) };
    fn glVertex2i(x: GLint, y: GLint) = gl |c| c.vertex_4f(x as f32, y as f32, 0.0, 1.0);
    fn glVertex2iv(v: *const GLint) = gl |c| if let Some(v) = arr::<_, 2>(v) { c.vertex_4f(v[0] as f32, v[1] as f32, 0.0, 1.0) };
    fn glVertex2f(x: GLfloat, y: GLfloat) = gl |c| c.vertex_4f(x, y, 0.0, 1.0);
    fn glVertex2fv(v: *const GLfloat) = gl |c| if let Some(v) = arr::<_, 2>(v) { c.vertex_4f(v[0], v[1], 0.0, 1.0) };
    fn glVertex2d(x: GLdouble, y: GLdouble) = gl |c| c.vertex_4f(x as f32, y as f32, 0.0, 1.0);
    fn glVertex2dv(v: *const GLdouble) = gl |c| if let Some(v) = arr::<_, 2>(v) { c.vertex_4f(v[0] as f32, v[1] as f32, 0.0, 1.0) };
    fn glVertex3s(x: GLshort, y: GLshort, z: GLshort) = gl |c| c.vertex_4f(x as f32, y as f32, z as f32, 1.0);
    fn glVertex3sv(v: *const GLshort) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.vertex_4f(v[0] as f32, v[1] as f32, v[2] as f32, 1.0) };
    fn glVertex3i(x: GLint, y: GLint, z: GLint) = gl |c| c.vertex_4f(x as f32, y as f32, z as f32, 1.0);
    fn glVertex3iv(v: *const GLint) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.vertex_4f(v[0] as f32, v[1] as f32, v[2] as f32, 1.0) };
    fn glVertex3f(x: GLfloat, y: GLfloat, z: GLfloat) = gl |c| c.vertex_4f(x, y, z, 1.0);
    fn glVertex3fv(v: *const GLfloat) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.vertex_4f(v[0], v[1], v[2], 1.0) };
    fn glVertex3d(x: GLdouble, y: GLdouble, z: GLdouble) = gl |c| c.vertex_4f(x as f32, y as f32, z as f32, 1.0);
    fn glVertex3dv(v: *const GLdouble) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.vertex_4f(v[0] as f32, v[1] as f32, v[2] as f32, 1.0) };
    fn glVertex4s(x: GLshort, y: GLshort, z: GLshort, w: GLshort) = gl |c| c.vertex_4f(x as f32, y as f32, z as f32, w as f32);
    fn glVertex4sv(v: *const GLshort) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.vertex_4f(v[0] as f32, v[1] as f32, v[2] as f32, v[3] as f32) };
    fn glVertex4i(x: GLint, y: GLint, z: GLint, w: GLint) = gl |c| c.vertex_4f(x as f32, y as f32, z as f32, w as f32);
    fn glVertex4iv(v: *const GLint) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.vertex_4f(v[0] as f32, v[1] as f32, v[2] as f32, v[3] as f32) };
    fn glVertex4f(x: GLfloat, y: GLfloat, z: GLfloat, w: GLfloat) = gl |c| c.vertex_4f(x, y, z, w);
    fn glVertex4fv(v: *const GLfloat) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.vertex_4f(v[0], v[1], v[2], v[3]) };
    fn glVertex4d(x: GLdouble, y: GLdouble, z: GLdouble, w: GLdouble) = gl |c| c.vertex_4f(x as f32, y as f32, z as f32, w as f32);
    fn glVertex4dv(v: *const GLdouble) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.vertex_4f(v[0] as f32, v[1] as f32, v[2] as f32, v[3] as f32) };
    fn glTexCoord1s(s: GLshort) = gl |c| c.tex_coord_4f(s as f32, 0.0, 0.0, 1.0);
    fn glTexCoord1sv(v: *const GLshort) = gl |c| if let Some(v) = arr::<_, 1>(v) { c.tex_coord_4f(v[0] as f32, 0.0, 0.0, 1.0) };
    fn glMultiTexCoord1s(target: GLenum, s: GLshort) = gl |c| c.multi_tex_coord_4f(target, s as f32, 0.0, 0.0, 1.0);
    fn glMultiTexCoord1sv(target: GLenum, v: *const GLshort) = gl |c| if let Some(v) = arr::<_, 1>(v) { c.multi_tex_coord_4f(target, v[0] as f32, 0.0, 0.0, 1.0) };
    fn glTexCoord1i(s: GLint) = gl |c| c.tex_coord_4f(s as f32, 0.0, 0.0, 1.0);
    fn glTexCoord1iv(v: *const GLint) = gl |c| if let Some(v) = arr::<_, 1>(v) { c.tex_coord_4f(v[0] as f32, 0.0, 0.0, 1.0) };
    fn glMultiTexCoord1i(target: GLenum, s: GLint) = gl |c| c.multi_tex_coord_4f(target, s as f32, 0.0, 0.0, 1.0);
    fn glMultiTexCoord1iv(target: GLenum, v: *const GLint) = gl |c| if let Some(v) = arr::<_, 1>(v) { c.multi_tex_coord_4f(target, v[0] as f32, 0.0, 0.0, 1.0) };
    fn glTexCoord1f(s: GLfloat) = gl |c| c.tex_coord_4f(s, 0.0, 0.0, 1.0);
    fn glTexCoord1fv(v: *const GLfloat) = gl |c| if let Some(v) = arr::<_, 1>(v) { c.tex_coord_4f(v[0], 0.0, 0.0, 1.0) };
    fn glMultiTexCoord1f(target: GLenum, s: GLfloat) = gl |c| c.multi_tex_coord_4f(target, s, 0.0, 0.0, 1.0);
    fn glMultiTexCoord1fv(target: GLenum, v: *const GLfloat) = gl |c| if let Some(v) = arr::<_, 1>(v) { c.multi_tex_coord_4f(target, v[0], 0.0, 0.0, 1.0) };
    fn glTexCoord1d(s: GLdouble) = gl |c| c.tex_coord_4f(s as f32, 0.0, 0.0, 1.0);
    fn glTexCoord1dv(v: *const GLdouble) = gl |c| if let Some(v) = arr::<_, 1>(v) { c.tex_coord_4f(v[0] as f32, 0.0, 0.0, 1.0) };
    fn glMultiTexCoord1d(target: GLenum, s: GLdouble) = gl |c| c.multi_tex_coord_4f(target, s as f32, 0.0, 0.0, 1.0);
    fn glMultiTexCoord1dv(target: GLenum, v: *const GLdouble) = gl |c| if let Some(v) = arr::<_, 1>(v) { c.multi_tex_coord_4f(target, v[0] as f32, 0.0, 0.0, 1.0) };
    fn glTexCoord2s(s: GLshort, t: GLshort) = gl |c| c.tex_coord_4f(s as f32, t as f32, 0.0, 1.0);
    fn glTexCoord2sv(v: *const GLshort) = gl |c| if let Some(v) = arr::<_, 2>(v) { c.tex_coord_4f(v[0] as f32, v[1] as f32, 0.0, 1.0) };
    fn glMultiTexCoord2s(target: GLenum, s: GLshort, t: GLshort) = gl |c| c.multi_tex_coord_4f(target, s as f32, t as f32, 0.0, 1.0);
    fn glMultiTexCoord2sv(target: GLenum, v: *const GLshort) = gl |c| if let Some(v) = arr::<_, 2>(v) { c.multi_tex_coord_4f(target, v[0] as f32, v[1] as f32, 0.0, 1.0) };
    fn glTexCoord2i(s: GLint, t: GLint) = gl |c| c.tex_coord_4f(s as f32, t as f32, 0.0, 1.0);
    fn glTexCoord2iv(v: *const GLint) = gl |c| if let Some(v) = arr::<_, 2>(v) { c.tex_coord_4f(v[0] as f32, v[1] as f32, 0.0, 1.0) };
    fn glMultiTexCoord2i(target: GLenum, s: GLint, t: GLint) = gl |c| c.multi_tex_coord_4f(target, s as f32, t as f32, 0.0, 1.0);
    fn glMultiTexCoord2iv(target: GLenum, v: *const GLint) = gl |c| if let Some(v) = arr::<_, 2>(v) { c.multi_tex_coord_4f(target, v[0] as f32, v[1] as f32, 0.0, 1.0) };
    fn glTexCoord2f(s: GLfloat, t: GLfloat) = gl |c| c.tex_coord_4f(s, t, 0.0, 1.0);
    fn glTexCoord2fv(v: *const GLfloat) = gl |c| if let Some(v) = arr::<_, 2>(v) { c.tex_coord_4f(v[0], v[1], 0.0, 1.0) };
    fn glMultiTexCoord2f(target: GLenum, s: GLfloat, t: GLfloat) = gl |c| c.multi_tex_coord_4f(target, s, t, 0.0, 1.0);
    fn glMultiTexCoord2fv(target: GLenum, v: *const GLfloat) = gl |c| if let Some(v) = arr::<_, 2>(v) { c.multi_tex_coord_4f(target, v[0], v[1], 0.0, 1.0) };
    fn glTexCoord2d(s: GLdouble, t: GLdouble) = gl |c| c.tex_coord_4f(s as f32, t as f32, 0.0, 1.0);
    fn glTexCoord2dv(v: *const GLdouble) = gl |c| if let Some(v) = arr::<_, 2>(v) { c.tex_coord_4f(v[0] as f32, v[1] as f32, 0.0, 1.0) };
    fn glMultiTexCoord2d(target: GLenum, s: GLdouble, t: GLdouble) = gl |c| c.multi_tex_coord_4f(target, s as f32, t as f32, 0.0, 1.0);
    fn glMultiTexCoord2dv(target: GLenum, v: *const GLdouble) = gl |c| if let Some(v) = arr::<_, 2>(v) { c.multi_tex_coord_4f(target, v[0] as f32, v[1] as f32, 0.0, 1.0) };
    fn glTexCoord3s(s: GLshort, t: GLshort, r: GLshort) = gl |c| c.tex_coord_4f(s as f32, t as f32, r as f32, 1.0);
    fn glTexCoord3sv(v: *const GLshort) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.tex_coord_4f(v[0] as f32, v[1] as f32, v[2] as f32, 1.0) };
    fn glMultiTexCoord3s(target: GLenum, s: GLshort, t: GLshort, r: GLshort) = gl |c| c.multi_tex_coord_4f(target, s as f32, t as f32, r as f32, 1.0);
    fn glMultiTexCoord3sv(target: GLenum, v: *const GLshort) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.multi_tex_coord_4f(target, v[0] as f32, v[1] as f32, v[2] as f32, 1.0) };
    fn glTexCoord3i(s: GLint, t: GLint, r: GLint) = gl |c| c.tex_coord_4f(s as f32, t as f32, r as f32, 1.0);
    fn glTexCoord3iv(v: *const GLint) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.tex_coord_4f(v[0] as f32, v[1] as f32, v[2] as f32, 1.0) };
    fn glMultiTexCoord3i(target: GLenum, s: GLint, t: GLint, r: GLint) = gl |c| c.multi_tex_coord_4f(target, s as f32, t as f32, r as f32, 1.0);
    fn glMultiTexCoord3iv(target: GLenum, v: *const GLint) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.multi_tex_coord_4f(target, v[0] as f32, v[1] as f32, v[2] as f32, 1.0) };
    fn glTexCoord3f(s: GLfloat, t: GLfloat, r: GLfloat) = gl |c| c.tex_coord_4f(s, t, r, 1.0);
    fn glTexCoord3fv(v: *const GLfloat) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.tex_coord_4f(v[0], v[1], v[2], 1.0) };
    fn glMultiTexCoord3f(target: GLenum, s: GLfloat, t: GLfloat, r: GLfloat) = gl |c| c.multi_tex_coord_4f(target, s, t, r, 1.0);
    fn glMultiTexCoord3fv(target: GLenum, v: *const GLfloat) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.multi_tex_coord_4f(target, v[0], v[1], v[2], 1.0) };
    fn glTexCoord3d(s: GLdouble, t: GLdouble, r: GLdouble) = gl |c| c.tex_coord_4f(s as f32, t as f32, r as f32, 1.0);
    fn glTexCoord3dv(v: *const GLdouble) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.tex_coord_4f(v[0] as f32, v[1] as f32, v[2] as f32, 1.0) };
    fn glMultiTexCoord3d(target: GLenum, s: GLdouble, t: GLdouble, r: GLdouble) = gl |c| c.multi_tex_coord_4f(target, s as f32, t as f32, r as f32, 1.0);
    fn glMultiTexCoord3dv(target: GLenum, v: *const GLdouble) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.multi_tex_coord_4f(target, v[0] as f32, v[1] as f32, v[2] as f32, 1.0) };
    fn glTexCoord4s(s: GLshort, t: GLshort, r: GLshort, q: GLshort) = gl |c| c.tex_coord_4f(s as f32, t as f32, r as f32, q as f32);
    fn glTexCoord4sv(v: *const GLshort) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.tex_coord_4f(v[0] as f32, v[1] as f32, v[2] as f32, v[3] as f32) };
    fn glMultiTexCoord4s(target: GLenum, s: GLshort, t: GLshort, r: GLshort, q: GLshort) = gl |c| c.multi_tex_coord_4f(target, s as f32, t as f32, r as f32, q as f32);
    fn glMultiTexCoord4sv(target: GLenum, v: *const GLshort) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.multi_tex_coord_4f(target, v[0] as f32, v[1] as f32, v[2] as f32, v[3] as f32) };
    fn glTexCoord4i(s: GLint, t: GLint, r: GLint, q: GLint) = gl |c| c.tex_coord_4f(s as f32, t as f32, r as f32, q as f32);
    fn glTexCoord4iv(v: *const GLint) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.tex_coord_4f(v[0] as f32, v[1] as f32, v[2] as f32, v[3] as f32) };
    fn glMultiTexCoord4i(target: GLenum, s: GLint, t: GLint, r: GLint, q: GLint) = gl |c| c.multi_tex_coord_4f(target, s as f32, t as f32, r as f32, q as f32);
    fn glMultiTexCoord4iv(target: GLenum, v: *const GLint) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.multi_tex_coord_4f(target, v[0] as f32, v[1] as f32, v[2] as f32, v[3] as f32) };
    fn glTexCoord4f(s: GLfloat, t: GLfloat, r: GLfloat, q: GLfloat) = gl |c| c.tex_coord_4f(s, t, r, q);
    fn glTexCoord4fv(v: *const GLfloat) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.tex_coord_4f(v[0], v[1], v[2], v[3]) };
    fn glMultiTexCoord4f(target: GLenum, s: GLfloat, t: GLfloat, r: GLfloat, q: GLfloat) = gl |c| c.multi_tex_coord_4f(target, s, t, r, q);
    fn glMultiTexCoord4fv(target: GLenum, v: *const GLfloat) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.multi_tex_coord_4f(target, v[0], v[1], v[2], v[3]) };
    fn glTexCoord4d(s: GLdouble, t: GLdouble, r: GLdouble, q: GLdouble) = gl |c| c.tex_coord_4f(s as f32, t as f32, r as f32, q as f32);
    fn glTexCoord4dv(v: *const GLdouble) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.tex_coord_4f(v[0] as f32, v[1] as f32, v[2] as f32, v[3] as f32) };
    fn glMultiTexCoord4d(target: GLenum, s: GLdouble, t: GLdouble, r: GLdouble, q: GLdouble) = gl |c| c.multi_tex_coord_4f(target, s as f32, t as f32, r as f32, q as f32);
    fn glMultiTexCoord4dv(target: GLenum, v: *const GLdouble) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.multi_tex_coord_4f(target, v[0] as f32, v[1] as f32, v[2] as f32, v[3] as f32) };
    fn glNormal3b(x: GLbyte, y: GLbyte, z: GLbyte) = gl |c| c.normal_3f(norm(x), norm(y), norm(z));
    fn glNormal3bv(v: *const GLbyte) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.normal_3f(norm(v[0]), norm(v[1]), norm(v[2])) };
    fn glNormal3d(x: GLdouble, y: GLdouble, z: GLdouble) = gl |c| c.normal_3f(x as f32, y as f32, z as f32);
    fn glNormal3dv(v: *const GLdouble) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.normal_3f(v[0] as f32, v[1] as f32, v[2] as f32) };
    fn glNormal3f(x: GLfloat, y: GLfloat, z: GLfloat) = gl |c| c.normal_3f(x, y, z);
    fn glNormal3fv(v: *const GLfloat) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.normal_3f(v[0], v[1], v[2]) };
    fn glNormal3i(x: GLint, y: GLint, z: GLint) = gl |c| c.normal_3f(norm(x), norm(y), norm(z));
    fn glNormal3iv(v: *const GLint) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.normal_3f(norm(v[0]), norm(v[1]), norm(v[2])) };
    fn glNormal3s(x: GLshort, y: GLshort, z: GLshort) = gl |c| c.normal_3f(norm(x), norm(y), norm(z));
    fn glNormal3sv(v: *const GLshort) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.normal_3f(norm(v[0]), norm(v[1]), norm(v[2])) };
    fn glColor3b(r: GLbyte, g: GLbyte, b: GLbyte) = gl |c| c.color_4f(norm(r), norm(g), norm(b), 1.0);
    fn glColor3bv(v: *const GLbyte) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.color_4f(norm(v[0]), norm(v[1]), norm(v[2]), 1.0) };
    fn glColor3d(r: GLdouble, g: GLdouble, b: GLdouble) = gl |c| c.color_4f(r as f32, g as f32, b as f32, 1.0);
    fn glColor3dv(v: *const GLdouble) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.color_4f(v[0] as f32, v[1] as f32, v[2] as f32, 1.0) };
    fn glColor3f(r: GLfloat, g: GLfloat, b: GLfloat) = gl |c| c.color_4f(r, g, b, 1.0);
    fn glColor3fv(v: *const GLfloat) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.color_4f(v[0], v[1], v[2], 1.0) };
    fn glColor3i(r: GLint, g: GLint, b: GLint) = gl |c| c.color_4f(norm(r), norm(g), norm(b), 1.0);
    fn glColor3iv(v: *const GLint) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.color_4f(norm(v[0]), norm(v[1]), norm(v[2]), 1.0) };
    fn glColor3s(r: GLshort, g: GLshort, b: GLshort) = gl |c| c.color_4f(norm(r), norm(g), norm(b), 1.0);
    fn glColor3sv(v: *const GLshort) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.color_4f(norm(v[0]), norm(v[1]), norm(v[2]), 1.0) };
    fn glColor3ub(r: GLubyte, g: GLubyte, b: GLubyte) = gl |c| c.color_4f(norm(r), norm(g), norm(b), 1.0);
    fn glColor3ubv(v: *const GLubyte) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.color_4f(norm(v[0]), norm(v[1]), norm(v[2]), 1.0) };
    fn glColor3ui(r: GLuint, g: GLuint, b: GLuint) = gl |c| c.color_4f(norm(r), norm(g), norm(b), 1.0);
    fn glColor3uiv(v: *const GLuint) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.color_4f(norm(v[0]), norm(v[1]), norm(v[2]), 1.0) };
    fn glColor3us(r: GLushort, g: GLushort, b: GLushort) = gl |c| c.color_4f(norm(r), norm(g), norm(b), 1.0);
    fn glColor3usv(v: *const GLushort) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.color_4f(norm(v[0]), norm(v[1]), norm(v[2]), 1.0) };
    fn glColor4b(r: GLbyte, g: GLbyte, b: GLbyte, a: GLbyte) = gl |c| c.color_4f(norm(r), norm(g), norm(b), norm(a));
    fn glColor4bv(v: *const GLbyte) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.color_4f(norm(v[0]), norm(v[1]), norm(v[2]), norm(v[3])) };
    fn glColor4d(r: GLdouble, g: GLdouble, b: GLdouble, a: GLdouble) = gl |c| c.color_4f(r as f32, g as f32, b as f32, a as f32);
    fn glColor4dv(v: *const GLdouble) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.color_4f(v[0] as f32, v[1] as f32, v[2] as f32, v[3] as f32) };
    fn glColor4f(r: GLfloat, g: GLfloat, b: GLfloat, a: GLfloat) = gl |c| c.color_4f(r, g, b, a);
    fn glColor4fv(v: *const GLfloat) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.color_4f(v[0], v[1], v[2], v[3]) };
    fn glColor4i(r: GLint, g: GLint, b: GLint, a: GLint) = gl |c| c.color_4f(norm(r), norm(g), norm(b), norm(a));
    fn glColor4iv(v: *const GLint) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.color_4f(norm(v[0]), norm(v[1]), norm(v[2]), norm(v[3])) };
    fn glColor4s(r: GLshort, g: GLshort, b: GLshort, a: GLshort) = gl |c| c.color_4f(norm(r), norm(g), norm(b), norm(a));
    fn glColor4sv(v: *const GLshort) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.color_4f(norm(v[0]), norm(v[1]), norm(v[2]), norm(v[3])) };
    fn glColor4ub(r: GLubyte, g: GLubyte, b: GLubyte, a: GLubyte) = gl |c| c.color_4f(norm(r), norm(g), norm(b), norm(a));
    fn glColor4ubv(v: *const GLubyte) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.color_4f(norm(v[0]), norm(v[1]), norm(v[2]), norm(v[3])) };
    fn glColor4ui(r: GLuint, g: GLuint, b: GLuint, a: GLuint) = gl |c| c.color_4f(norm(r), norm(g), norm(b), norm(a));
    fn glColor4uiv(v: *const GLuint) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.color_4f(norm(v[0]), norm(v[1]), norm(v[2]), norm(v[3])) };
    fn glColor4us(r: GLushort, g: GLushort, b: GLushort, a: GLushort) = gl |c| c.color_4f(norm(r), norm(g), norm(b), norm(a));
    fn glColor4usv(v: *const GLushort) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.color_4f(norm(v[0]), norm(v[1]), norm(v[2]), norm(v[3])) };
    fn glSecondaryColor3b(red: GLbyte, green: GLbyte, blue: GLbyte) = gl |c| c.secondary_color_3f(norm(red), norm(green), norm(blue));
    fn glSecondaryColor3bv(v: *const GLbyte) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.secondary_color_3f(norm(v[0]), norm(v[1]), norm(v[2])) };
    fn glSecondaryColor3d(red: GLdouble, green: GLdouble, blue: GLdouble) = gl |c| c.secondary_color_3f(red as f32, green as f32, blue as f32);
    fn glSecondaryColor3dv(v: *const GLdouble) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.secondary_color_3f(v[0] as f32, v[1] as f32, v[2] as f32) };
    fn glSecondaryColor3f(red: GLfloat, green: GLfloat, blue: GLfloat) = gl |c| c.secondary_color_3f(red, green, blue);
    fn glSecondaryColor3fv(v: *const GLfloat) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.secondary_color_3f(v[0], v[1], v[2]) };
    fn glSecondaryColor3i(red: GLint, green: GLint, blue: GLint) = gl |c| c.secondary_color_3f(norm(red), norm(green), norm(blue));
    fn glSecondaryColor3iv(v: *const GLint) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.secondary_color_3f(norm(v[0]), norm(v[1]), norm(v[2])) };
    fn glSecondaryColor3s(red: GLshort, green: GLshort, blue: GLshort) = gl |c| c.secondary_color_3f(norm(red), norm(green), norm(blue));
    fn glSecondaryColor3sv(v: *const GLshort) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.secondary_color_3f(norm(v[0]), norm(v[1]), norm(v[2])) };
    fn glSecondaryColor3ub(red: GLubyte, green: GLubyte, blue: GLubyte) = gl |c| c.secondary_color_3f(norm(red), norm(green), norm(blue));
    fn glSecondaryColor3ubv(v: *const GLubyte) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.secondary_color_3f(norm(v[0]), norm(v[1]), norm(v[2])) };
    fn glSecondaryColor3ui(red: GLuint, green: GLuint, blue: GLuint) = gl |c| c.secondary_color_3f(norm(red), norm(green), norm(blue));
    fn glSecondaryColor3uiv(v: *const GLuint) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.secondary_color_3f(norm(v[0]), norm(v[1]), norm(v[2])) };
    fn glSecondaryColor3us(red: GLushort, green: GLushort, blue: GLushort) = gl |c| c.secondary_color_3f(norm(red), norm(green), norm(blue));
    fn glSecondaryColor3usv(v: *const GLushort) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.secondary_color_3f(norm(v[0]), norm(v[1]), norm(v[2])) };
    fn glFogCoordf(coord: GLfloat) = gl |c| c.fog_coord_f(coord);
    fn glFogCoordfv(coord: *const GLfloat) = gl |c| if let Some([v]) = arr::<_, 1>(coord) { c.fog_coord_f(v) };
    fn glFogCoordd(coord: GLdouble) = gl |c| c.fog_coord_f(coord as f32);
    fn glFogCoorddv(coord: *const GLdouble) = gl |c| if let Some([v]) = arr::<_, 1>(coord) { c.fog_coord_f(v as f32) };
    fn glVertexAttrib1s(index: GLuint, x: GLshort) = gl |c| c.vertex_attrib_4f(index, x as f32, 0.0, 0.0, 1.0);
    fn glVertexAttrib1sv(index: GLuint, v: *const GLshort) = gl |c| if let Some(v) = arr::<_, 1>(v) { c.vertex_attrib_4f(index, v[0] as f32, 0.0, 0.0, 1.0) };
    fn glVertexAttrib1f(index: GLuint, x: GLfloat) = gl |c| c.vertex_attrib_4f(index, x, 0.0, 0.0, 1.0);
    fn glVertexAttrib1fv(index: GLuint, v: *const GLfloat) = gl |c| if let Some(v) = arr::<_, 1>(v) { c.vertex_attrib_4f(index, v[0], 0.0, 0.0, 1.0) };
    fn glVertexAttrib1d(index: GLuint, x: GLdouble) = gl |c| c.vertex_attrib_4f(index, x as f32, 0.0, 0.0, 1.0);
    fn glVertexAttrib1dv(index: GLuint, v: *const GLdouble) = gl |c| if let Some(v) = arr::<_, 1>(v) { c.vertex_attrib_4f(index, v[0] as f32, 0.0, 0.0, 1.0) };
    fn glVertexAttrib2s(index: GLuint, x: GLshort, y: GLshort) = gl |c| c.vertex_attrib_4f(index, x as f32, y as f32, 0.0, 1.0);
    fn glVertexAttrib2sv(index: GLuint, v: *const GLshort) = gl |c| if let Some(v) = arr::<_, 2>(v) { c.vertex_attrib_4f(index, v[0] as f32, v[1] as f32, 0.0, 1.0) };
    fn glVertexAttrib2f(index: GLuint, x: GLfloat, y: GLfloat) = gl |c| c.vertex_attrib_4f(index, x, y, 0.0, 1.0);
    fn glVertexAttrib2fv(index: GLuint, v: *const GLfloat) = gl |c| if let Some(v) = arr::<_, 2>(v) { c.vertex_attrib_4f(index, v[0], v[1], 0.0, 1.0) };
    fn glVertexAttrib2d(index: GLuint, x: GLdouble, y: GLdouble) = gl |c| c.vertex_attrib_4f(index, x as f32, y as f32, 0.0, 1.0);
    fn glVertexAttrib2dv(index: GLuint, v: *const GLdouble) = gl |c| if let Some(v) = arr::<_, 2>(v) { c.vertex_attrib_4f(index, v[0] as f32, v[1] as f32, 0.0, 1.0) };
    fn glVertexAttrib3s(index: GLuint, x: GLshort, y: GLshort, z: GLshort) = gl |c| c.vertex_attrib_4f(index, x as f32, y as f32, z as f32, 1.0);
    fn glVertexAttrib3sv(index: GLuint, v: *const GLshort) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.vertex_attrib_4f(index, v[0] as f32, v[1] as f32, v[2] as f32, 1.0) };
    fn glVertexAttrib3f(index: GLuint, x: GLfloat, y: GLfloat, z: GLfloat) = gl |c| c.vertex_attrib_4f(index, x, y, z, 1.0);
    fn glVertexAttrib3fv(index: GLuint, v: *const GLfloat) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.vertex_attrib_4f(index, v[0], v[1], v[2], 1.0) };
    fn glVertexAttrib3d(index: GLuint, x: GLdouble, y: GLdouble, z: GLdouble) = gl |c| c.vertex_attrib_4f(index, x as f32, y as f32, z as f32, 1.0);
    fn glVertexAttrib3dv(index: GLuint, v: *const GLdouble) = gl |c| if let Some(v) = arr::<_, 3>(v) { c.vertex_attrib_4f(index, v[0] as f32, v[1] as f32, v[2] as f32, 1.0) };
    fn glVertexAttrib4s(index: GLuint, x: GLshort, y: GLshort, z: GLshort, w: GLshort) = gl |c| c.vertex_attrib_4f(index, x as f32, y as f32, z as f32, w as f32);
    fn glVertexAttrib4sv(index: GLuint, v: *const GLshort) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.vertex_attrib_4f(index, v[0] as f32, v[1] as f32, v[2] as f32, v[3] as f32) };
    fn glVertexAttrib4f(index: GLuint, x: GLfloat, y: GLfloat, z: GLfloat, w: GLfloat) = gl |c| c.vertex_attrib_4f(index, x, y, z, w);
    fn glVertexAttrib4fv(index: GLuint, v: *const GLfloat) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.vertex_attrib_4f(index, v[0], v[1], v[2], v[3]) };
    fn glVertexAttrib4d(index: GLuint, x: GLdouble, y: GLdouble, z: GLdouble, w: GLdouble) = gl |c| c.vertex_attrib_4f(index, x as f32, y as f32, z as f32, w as f32);
    fn glVertexAttrib4dv(index: GLuint, v: *const GLdouble) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.vertex_attrib_4f(index, v[0] as f32, v[1] as f32, v[2] as f32, v[3] as f32) };
    fn glVertexAttrib4bv(index: GLuint, v: *const GLbyte) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.vertex_attrib_4f(index, v[0] as f32, v[1] as f32, v[2] as f32, v[3] as f32) };
    fn glVertexAttrib4iv(index: GLuint, v: *const GLint) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.vertex_attrib_4f(index, v[0] as f32, v[1] as f32, v[2] as f32, v[3] as f32) };
    fn glVertexAttrib4ubv(index: GLuint, v: *const GLubyte) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.vertex_attrib_4f(index, v[0] as f32, v[1] as f32, v[2] as f32, v[3] as f32) };
    fn glVertexAttrib4uiv(index: GLuint, v: *const GLuint) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.vertex_attrib_4f(index, v[0] as f32, v[1] as f32, v[2] as f32, v[3] as f32) };
    fn glVertexAttrib4usv(index: GLuint, v: *const GLushort) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.vertex_attrib_4f(index, v[0] as f32, v[1] as f32, v[2] as f32, v[3] as f32) };
    fn glVertexAttrib4Nbv(index: GLuint, v: *const GLbyte) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.vertex_attrib_4f(index, norm(v[0]), norm(v[1]), norm(v[2]), norm(v[3])) };
    fn glVertexAttrib4Niv(index: GLuint, v: *const GLint) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.vertex_attrib_4f(index, norm(v[0]), norm(v[1]), norm(v[2]), norm(v[3])) };
    fn glVertexAttrib4Nsv(index: GLuint, v: *const GLshort) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.vertex_attrib_4f(index, norm(v[0]), norm(v[1]), norm(v[2]), norm(v[3])) };
    fn glVertexAttrib4Nubv(index: GLuint, v: *const GLubyte) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.vertex_attrib_4f(index, norm(v[0]), norm(v[1]), norm(v[2]), norm(v[3])) };
    fn glVertexAttrib4Nuiv(index: GLuint, v: *const GLuint) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.vertex_attrib_4f(index, norm(v[0]), norm(v[1]), norm(v[2]), norm(v[3])) };
    fn glVertexAttrib4Nusv(index: GLuint, v: *const GLushort) = gl |c| if let Some(v) = arr::<_, 4>(v) { c.vertex_attrib_4f(index, norm(v[0]), norm(v[1]), norm(v[2]), norm(v[3])) };
    fn glVertexAttrib4Nub(index: GLuint, x: GLubyte, y: GLubyte, z: GLubyte, w: GLubyte) = gl |c| c.vertex_attrib_4f(index, norm(x), norm(y), norm(z), norm(w));
}
