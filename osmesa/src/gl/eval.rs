//! Evaluators, and the selection and feedback render modes.
//!
//! The engine keeps the hit records and feedback values; the caller's buffers given to
//! `glSelectBuffer`/`glFeedbackBuffer` receive them when `glRenderMode` leaves the mode, as
//! GL specifies when their contents become defined.

use tessera_engine::{Context, GlError};

use super::{accepted, arr, integer, slice};
use crate::osmesa::OsContext;
use crate::types::*;

// GL_RENDER_MODE and its values; GL_ORDER, GL_COEFF, GL_DOMAIN.
const RENDER_MODE: GLenum = 0x0C40;
const SELECT: GLint = 0x1C02;
const FEEDBACK: GLint = 0x1C01;
const COEFF: GLenum = 0x0A00;
const ORDER: GLenum = 0x0A01;
const DOMAIN: GLenum = 0x0A02;

/// Components of one control point of map `target` (`GL_MAP1_*` 0x0D90..=0x0D98 and
/// `GL_MAP2_*` 0x0DB0..=0x0DB8 in the same order).
fn components(target: GLenum) -> usize {
    match target & 0xF {
        1 | 3 => 1,     // INDEX, TEXTURE_COORD_1
        4 => 2,         // TEXTURE_COORD_2
        2 | 5 | 7 => 3, // NORMAL, TEXTURE_COORD_3, VERTEX_3
        _ => 4,         // COLOR_4, TEXTURE_COORD_4, VERTEX_4
    }
}

/// Values `glMap*` reads: up to the last component of the last control point (the engine
/// checks the target, stride and order themselves).
fn map_len(target: GLenum, ustride: GLint, uorder: GLint, vstride: GLint, vorder: GLint) -> usize {
    let [us, uo, vs, vo] = [ustride, uorder, vstride, vorder].map(|v| v.max(0) as usize);
    if uo == 0 || vo == 0 {
        return 0;
    }
    (uo - 1) * us + (vo - 1) * vs + components(target)
}

/// Values `glGetMap*v` writes for `query`: the coefficients (order x components), two or
/// four domain values, one or two orders.
fn map_query_len(c: &mut Context, target: GLenum, query: GLenum) -> usize {
    // GL_MAP1_* targets are 0x0D90..=0x0D98, GL_MAP2_* 0x0DB0..=0x0DB8.
    let two = (0x0DB0..=0x0DB8).contains(&target);
    let components = components(target);
    match query {
        ORDER => 1 + usize::from(two),
        DOMAIN => 2 + 2 * usize::from(two),
        COEFF => {
            let mut order = [0; 2];
            let n = 1 + usize::from(two);
            c.get_map_iv(target, ORDER, &mut order[..n]);
            order[..n]
                .iter()
                .map(|&o| o.max(0) as usize)
                .product::<usize>()
                * components
        }
        // The engine records the error for any other query.
        _ => 1,
    }
}

fn render_mode(os: &mut OsContext, mode: GLenum) -> GLint {
    let before = integer(&mut os.gl, RENDER_MODE);
    let n = os.gl.render_mode(mode);
    let now = integer(&mut os.gl, RENDER_MODE);
    if now != before {
        // SAFETY: the buffers were given with their sizes (GL's contract); the engine
        // writes at most that many values.
        unsafe {
            if before == SELECT && !os.select_buffer.is_null() {
                let v = os.gl.selection_values();
                std::ptr::copy_nonoverlapping(v.as_ptr(), os.select_buffer, v.len());
            } else if before == FEEDBACK && !os.feedback_buffer.is_null() {
                let v = os.gl.feedback_values();
                std::ptr::copy_nonoverlapping(v.as_ptr(), os.feedback_buffer, v.len());
            }
        }
    }
    n
}

fn select_buffer(os: &mut OsContext, size: GLsizei, buffer: *mut GLuint) {
    if buffer.is_null() && size > 0 {
        return os.gl.record_error(GlError::InvalidValue);
    }
    if accepted(&mut os.gl, |c| c.select_buffer(size)) {
        os.select_buffer = buffer;
    }
}

fn feedback_buffer(os: &mut OsContext, size: GLsizei, ty: GLenum, buffer: *mut GLfloat) {
    if buffer.is_null() && size > 0 {
        return os.gl.record_error(GlError::InvalidValue);
    }
    if accepted(&mut os.gl, |c| c.feedback_buffer(size, ty)) {
        os.feedback_buffer = buffer;
    }
}

entries! {
    fn glMap1f(target: GLenum, u1: GLfloat, u2: GLfloat, stride: GLint, order: GLint, points: *const GLfloat) = gl |c| c.map_1f(target, u1, u2, stride, order, slice(points, map_len(target, stride, order, 0, 1)));
    fn glMap1d(target: GLenum, u1: GLdouble, u2: GLdouble, stride: GLint, order: GLint, points: *const GLdouble) = gl |c| c.map_1d(target, u1, u2, stride, order, slice(points, map_len(target, stride, order, 0, 1)));
    fn glMap2f(target: GLenum, u1: GLfloat, u2: GLfloat, ustride: GLint, uorder: GLint, v1: GLfloat, v2: GLfloat, vstride: GLint, vorder: GLint, points: *const GLfloat) = gl |c| c.map_2f(target, u1, u2, ustride, uorder, v1, v2, vstride, vorder, slice(points, map_len(target, ustride, uorder, vstride, vorder)));
    fn glMap2d(target: GLenum, u1: GLdouble, u2: GLdouble, ustride: GLint, uorder: GLint, v1: GLdouble, v2: GLdouble, vstride: GLint, vorder: GLint, points: *const GLdouble) = gl |c| c.map_2d(target, u1, u2, ustride, uorder, v1, v2, vstride, vorder, slice(points, map_len(target, ustride, uorder, vstride, vorder)));
    fn glGetMapdv(target: GLenum, query: GLenum, v: *mut GLdouble) = gl |c| {
        let n = map_query_len(c, target, query);
        if !v.is_null() && n > 0 {
            c.get_map_dv(target, query, std::slice::from_raw_parts_mut(v, n))
        }
    };
    fn glGetMapfv(target: GLenum, query: GLenum, v: *mut GLfloat) = gl |c| {
        let n = map_query_len(c, target, query);
        if !v.is_null() && n > 0 {
            c.get_map_fv(target, query, std::slice::from_raw_parts_mut(v, n))
        }
    };
    fn glGetMapiv(target: GLenum, query: GLenum, v: *mut GLint) = gl |c| {
        let n = map_query_len(c, target, query);
        if !v.is_null() && n > 0 {
            c.get_map_iv(target, query, std::slice::from_raw_parts_mut(v, n))
        }
    };
    fn glMapGrid1f(un: GLint, u1: GLfloat, u2: GLfloat) = gl |c| c.map_grid_1f(un, u1, u2);
    fn glMapGrid2f(un: GLint, u1: GLfloat, u2: GLfloat, vn: GLint, v1: GLfloat, v2: GLfloat) = gl |c| c.map_grid_2f(un, u1, u2, vn, v1, v2);
    fn glEvalCoord1f(u: GLfloat) = gl |c| c.eval_coord_1f(u);
    fn glEvalCoord1fv(u: *const GLfloat) = gl |c| if let Some(u) = arr(u) { c.eval_coord_1fv(&u) };
    fn glEvalCoord2f(u: GLfloat, v: GLfloat) = gl |c| c.eval_coord_2f(u, v);
    fn glEvalCoord2fv(u: *const GLfloat) = gl |c| if let Some(u) = arr(u) { c.eval_coord_2fv(&u) };
    fn glMapGrid1d(un: GLint, u1: GLdouble, u2: GLdouble) = gl |c| c.map_grid_1d(un, u1, u2);
    fn glMapGrid2d(un: GLint, u1: GLdouble, u2: GLdouble, vn: GLint, v1: GLdouble, v2: GLdouble) = gl |c| c.map_grid_2d(un, u1, u2, vn, v1, v2);
    fn glEvalCoord1d(u: GLdouble) = gl |c| c.eval_coord_1d(u);
    fn glEvalCoord1dv(u: *const GLdouble) = gl |c| if let Some(u) = arr(u) { c.eval_coord_1dv(&u) };
    fn glEvalCoord2d(u: GLdouble, v: GLdouble) = gl |c| c.eval_coord_2d(u, v);
    fn glEvalCoord2dv(u: *const GLdouble) = gl |c| if let Some(u) = arr(u) { c.eval_coord_2dv(&u) };
    fn glEvalPoint1(i: GLint) = gl |c| c.eval_point_1(i);
    fn glEvalPoint2(i: GLint, j: GLint) = gl |c| c.eval_point_2(i, j);
    fn glEvalMesh1(mode: GLenum, i1: GLint, i2: GLint) = gl |c| c.eval_mesh_1(mode, i1, i2);
    fn glEvalMesh2(mode: GLenum, i1: GLint, i2: GLint, j1: GLint, j2: GLint) = gl |c| c.eval_mesh_2(mode, i1, i2, j1, j2);
    fn glRenderMode(mode: GLenum) -> GLint = os |o| render_mode(o, mode);
    fn glSelectBuffer(size: GLsizei, buffer: *mut GLuint) = os |o| select_buffer(o, size, buffer);
    fn glFeedbackBuffer(size: GLsizei, type_: GLenum, buffer: *mut GLfloat) = os |o| feedback_buffer(o, size, type_, buffer);
    fn glPassThrough(token: GLfloat) = gl |c| c.pass_through(token);
    fn glInitNames() = gl |c| c.init_names();
    fn glPushName(name: GLuint) = gl |c| c.push_name(name);
    fn glPopName() = gl |c| c.pop_name();
    fn glLoadName(name: GLuint) = gl |c| c.load_name(name);
}
