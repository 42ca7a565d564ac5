//! State-setting calls: capabilities, matrices, lighting, fog, per-fragment and
//! rasterization state, clear values, hints and pixel storage.
//!
//! Vector forms read as many values as the parameter takes: the largest GL defines for the
//! call (4 for colours and positions), which the engine checks against `pname`.

use super::{arr, slice};
use crate::types::*;

/// Values a `*v` setter with this `pname` reads (the engine rejects a wrong count).
fn count(pname: GLenum) -> usize {
    match pname {
        // GL_AMBIENT, GL_DIFFUSE, GL_SPECULAR, GL_POSITION, GL_EMISSION,
        // GL_AMBIENT_AND_DIFFUSE, GL_LIGHT_MODEL_AMBIENT, GL_FOG_COLOR,
        // GL_TEXTURE_ENV_COLOR, GL_TEXTURE_BORDER_COLOR, GL_OBJECT_PLANE, GL_EYE_PLANE.
        0x1200 | 0x1201 | 0x1202 | 0x1203 | 0x1600 | 0x1602 | 0x0B53 | 0x0B66 | 0x2201 | 0x1004
        | 0x2501 | 0x2502 => 4,
        // GL_SPOT_DIRECTION, GL_COLOR_INDEXES, GL_POINT_DISTANCE_ATTENUATION.
        0x1204 | 0x1603 | 0x8129 => 3,
        _ => 1,
    }
}

entries! {
    fn glEnable(cap: GLenum) = gl |c| c.enable(cap);
    fn glDisable(cap: GLenum) = gl |c| c.disable(cap);
    fn glIsEnabled(cap: GLenum) -> GLboolean = gl |c| GLboolean::from(c.is_enabled(cap));

    fn glMatrixMode(mode: GLenum) = gl |c| c.matrix_mode(mode);
    fn glPushMatrix() = gl |c| c.push_matrix();
    fn glPopMatrix() = gl |c| c.pop_matrix();
    fn glLoadIdentity() = gl |c| c.load_identity();
    fn glLoadMatrixf(m: *const GLfloat) = gl |c| if let Some(m) = arr(m) { c.load_matrix_f(&m) };
    fn glLoadMatrixd(m: *const GLdouble) = gl |c| if let Some(m) = arr(m) { c.load_matrix_d(&m) };
    fn glMultMatrixf(m: *const GLfloat) = gl |c| if let Some(m) = arr(m) { c.mult_matrix_f(&m) };
    fn glMultMatrixd(m: *const GLdouble) = gl |c| if let Some(m) = arr(m) { c.mult_matrix_d(&m) };
    fn glLoadTransposeMatrixf(m: *const GLfloat) = gl |c| if let Some(m) = arr(m) { c.load_transpose_matrix_f(&m) };
    fn glLoadTransposeMatrixd(m: *const GLdouble) = gl |c| if let Some(m) = arr(m) { c.load_transpose_matrix_d(&m) };
    fn glMultTransposeMatrixf(m: *const GLfloat) = gl |c| if let Some(m) = arr(m) { c.mult_transpose_matrix_f(&m) };
    fn glMultTransposeMatrixd(m: *const GLdouble) = gl |c| if let Some(m) = arr(m) { c.mult_transpose_matrix_d(&m) };
    fn glRotatef(angle: GLfloat, x: GLfloat, y: GLfloat, z: GLfloat) = gl |c| c.rotate_f(angle, x, y, z);
    fn glRotated(angle: GLdouble, x: GLdouble, y: GLdouble, z: GLdouble) = gl |c| c.rotate_d(angle, x, y, z);
    fn glTranslatef(x: GLfloat, y: GLfloat, z: GLfloat) = gl |c| c.translate_f(x, y, z);
    fn glTranslated(x: GLdouble, y: GLdouble, z: GLdouble) = gl |c| c.translate_d(x, y, z);
    fn glScalef(x: GLfloat, y: GLfloat, z: GLfloat) = gl |c| c.scale_f(x, y, z);
    fn glScaled(x: GLdouble, y: GLdouble, z: GLdouble) = gl |c| c.scale_d(x, y, z);
    fn glOrtho(left: GLdouble, right: GLdouble, bottom: GLdouble, top: GLdouble, zNear: GLdouble, zFar: GLdouble) = gl |c| c.ortho(left, right, bottom, top, zNear, zFar);
    fn glFrustum(left: GLdouble, right: GLdouble, bottom: GLdouble, top: GLdouble, zNear: GLdouble, zFar: GLdouble) = gl |c| c.frustum(left, right, bottom, top, zNear, zFar);
    fn glClipPlane(plane: GLenum, equation: *const GLdouble) = gl |c| if let Some(e) = arr(equation) { c.clip_plane(plane, &e) };
    fn glGetClipPlane(plane: GLenum, equation: *mut GLdouble) = gl |c| if let Some(e) = c.get_clip_plane(plane) { super::out(equation, &e) };

    fn glLightf(light: GLenum, pname: GLenum, param: GLfloat) = gl |c| c.light_f(light, pname, param);
    fn glLighti(light: GLenum, pname: GLenum, param: GLint) = gl |c| c.light_i(light, pname, param);
    fn glLightfv(light: GLenum, pname: GLenum, params: *const GLfloat) = gl |c| c.light_fv(light, pname, slice(params, count(pname)));
    fn glLightiv(light: GLenum, pname: GLenum, params: *const GLint) = gl |c| c.light_iv(light, pname, slice(params, count(pname)));
    fn glGetLightfv(light: GLenum, pname: GLenum, params: *mut GLfloat) = gl |c| super::out(params, &c.get_light_fv(light, pname));
    fn glLightModelf(pname: GLenum, param: GLfloat) = gl |c| c.light_model_f(pname, param);
    fn glLightModeli(pname: GLenum, param: GLint) = gl |c| c.light_model_i(pname, param);
    fn glLightModelfv(pname: GLenum, params: *const GLfloat) = gl |c| c.light_model_fv(pname, slice(params, count(pname)));
    fn glLightModeliv(pname: GLenum, params: *const GLint) = gl |c| c.light_model_iv(pname, slice(params, count(pname)));
    fn glMaterialf(face: GLenum, pname: GLenum, param: GLfloat) = gl |c| c.material_f(face, pname, param);
    fn glMateriali(face: GLenum, pname: GLenum, param: GLint) = gl |c| c.material_i(face, pname, param);
    fn glMaterialfv(face: GLenum, pname: GLenum, params: *const GLfloat) = gl |c| c.material_fv(face, pname, slice(params, count(pname)));
    fn glMaterialiv(face: GLenum, pname: GLenum, params: *const GLint) = gl |c| c.material_iv(face, pname, slice(params, count(pname)));
    fn glGetMaterialfv(face: GLenum, pname: GLenum, params: *mut GLfloat) = gl |c| super::out(params, &c.get_material_fv(face, pname));
    fn glColorMaterial(face: GLenum, mode: GLenum) = gl |c| c.color_material(face, mode);
    fn glShadeModel(mode: GLenum) = gl |c| c.shade_model(mode);

    fn glFogf(pname: GLenum, param: GLfloat) = gl |c| c.fog_f(pname, param);
    fn glFogi(pname: GLenum, param: GLint) = gl |c| c.fog_i(pname, param);
    fn glFogfv(pname: GLenum, params: *const GLfloat) = gl |c| c.fog_fv(pname, slice(params, count(pname)));
    fn glFogiv(pname: GLenum, params: *const GLint) = gl |c| c.fog_iv(pname, slice(params, count(pname)));

    fn glDepthFunc(func: GLenum) = gl |c| c.depth_func(func);
    fn glDepthMask(flag: GLboolean) = gl |c| c.depth_mask(flag != 0);
    fn glDepthRange(near_val: GLclampd, far_val: GLclampd) = gl |c| c.depth_range(near_val, far_val);
    fn glStencilFunc(func: GLenum, ref_: GLint, mask: GLuint) = gl |c| c.stencil_func(func, ref_, mask);
    fn glStencilFuncSeparate(face: GLenum, func: GLenum, ref_: GLint, mask: GLuint) = gl |c| c.stencil_func_separate(face, func, ref_, mask);
    fn glStencilOp(fail: GLenum, zfail: GLenum, zpass: GLenum) = gl |c| c.stencil_op(fail, zfail, zpass);
    fn glStencilOpSeparate(face: GLenum, sfail: GLenum, dpfail: GLenum, dppass: GLenum) = gl |c| c.stencil_op_separate(face, sfail, dpfail, dppass);
    fn glStencilMask(mask: GLuint) = gl |c| c.stencil_mask(mask);
    fn glStencilMaskSeparate(face: GLenum, mask: GLuint) = gl |c| c.stencil_mask_separate(face, mask);
    fn glBlendFunc(sfactor: GLenum, dfactor: GLenum) = gl |c| c.blend_func(sfactor, dfactor);
    fn glBlendFuncSeparate(sfactorRGB: GLenum, dfactorRGB: GLenum, sfactorAlpha: GLenum, dfactorAlpha: GLenum) = gl |c| c.blend_func_separate(sfactorRGB, dfactorRGB, sfactorAlpha, dfactorAlpha);
    fn glBlendEquation(mode: GLenum) = gl |c| c.blend_equation(mode);
    fn glBlendEquationSeparate(modeRGB: GLenum, modeAlpha: GLenum) = gl |c| c.blend_equation_separate(modeRGB, modeAlpha);
    fn glBlendColor(red: GLclampf, green: GLclampf, blue: GLclampf, alpha: GLclampf) = gl |c| c.blend_color(red, green, blue, alpha);
    fn glClampColorARB(target: GLenum, clamp: GLenum) = gl |c| c.clamp_color(target, clamp);
    fn glColorMask(red: GLboolean, green: GLboolean, blue: GLboolean, alpha: GLboolean) = gl |c| c.color_mask(red != 0, green != 0, blue != 0, alpha != 0);
    fn glAlphaFunc(func: GLenum, ref_: GLclampf) = gl |c| c.alpha_func(func, ref_);
    fn glCullFace(mode: GLenum) = gl |c| c.cull_face(mode);
    fn glFrontFace(mode: GLenum) = gl |c| c.front_face(mode);
    fn glPointSize(size: GLfloat) = gl |c| c.point_size(size);
    fn glPointParameterf(pname: GLenum, param: GLfloat) = gl |c| c.point_parameter_f(pname, param);
    fn glPointParameteri(pname: GLenum, param: GLint) = gl |c| c.point_parameter_i(pname, param);
    fn glPointParameterfv(pname: GLenum, params: *const GLfloat) = gl |c| c.point_parameter_fv(pname, slice(params, count(pname)));
    fn glPointParameteriv(pname: GLenum, params: *const GLint) = gl |c| c.point_parameter_iv(pname, slice(params, count(pname)));
    fn glLineWidth(width: GLfloat) = gl |c| c.line_width(width);
    fn glPolygonMode(face: GLenum, mode: GLenum) = gl |c| c.polygon_mode(face, mode);
    fn glPolygonOffset(factor: GLfloat, units: GLfloat) = gl |c| c.polygon_offset(factor, units);
    fn glSampleCoverage(value: GLclampf, invert: GLboolean) = gl |c| c.sample_coverage(value, invert != 0);
    fn glLineStipple(factor: GLint, pattern: GLushort) = gl |c| c.line_stipple(factor, pattern);
    fn glPolygonStipple(mask: *const GLubyte) = gl |c| {
        let len = c.polygon_stipple_len(false);
        if c.pixel_buffer_bound(false) {
            c.polygon_stipple_from_buffer(mask as usize)
        } else {
            c.polygon_stipple(slice(mask, len))
        }
    };
    fn glGetPolygonStipple(mask: *mut GLubyte) = gl |c| {
        let len = c.polygon_stipple_len(true);
        if c.pixel_buffer_bound(true) {
            c.get_polygon_stipple_to_buffer(mask as usize)
        } else if !mask.is_null() {
            c.get_polygon_stipple(std::slice::from_raw_parts_mut(mask, len))
        }
    };
    fn glScissor(x: GLint, y: GLint, width: GLsizei, height: GLsizei) = gl |c| c.scissor(x, y, width, height);
    fn glViewport(x: GLint, y: GLint, width: GLsizei, height: GLsizei) = gl |c| c.viewport(x, y, width, height);
    fn glClearColor(red: GLclampf, green: GLclampf, blue: GLclampf, alpha: GLclampf) = gl |c| c.clear_color(red, green, blue, alpha);
    fn glClearDepth(depth: GLclampd) = gl |c| c.clear_depth(depth);
    fn glClearStencil(s: GLint) = gl |c| c.clear_stencil(s);
    fn glHint(target: GLenum, mode: GLenum) = gl |c| c.hint(target, mode);
    fn glPixelStorei(pname: GLenum, param: GLint) = gl |c| c.pixel_store_i(pname, param);
    fn glPixelStoref(pname: GLenum, param: GLfloat) = gl |c| c.pixel_store_f(pname, param);
}
