//! Matrix stacks (OpenGL 2.1 section 2.11.2), user clip planes (2.12) and the GLU helpers a
//! GLUT program calls (`gluPerspective`, `gluLookAt`, `gluOrtho2D`), computed as SGI's libGLU
//! does: `gluPerspective` in double precision, `gluLookAt` in single precision, both handing
//! the result to `glMultMatrix`.

use crate::context::Context;
use crate::error::GlError;
use crate::fixed_state::Group;
use crate::gl::{self, GLdouble, GLenum, GLfloat, GLint};
use crate::lists::compiled;
use crate::math::{transform_plane, Matrix};
use tessera_glsl::uniform_state::limits::{MAX_CLIP_PLANES, MAX_TEXTURE_COORDS};

/// Depth of the modelview stack (`GL_MAX_MODELVIEW_STACK_DEPTH`).
pub const MAX_MODELVIEW_STACK_DEPTH: usize = 32;
/// Depth of the projection stack (`GL_MAX_PROJECTION_STACK_DEPTH`).
pub const MAX_PROJECTION_STACK_DEPTH: usize = 32;
/// Depth of each texture matrix stack (`GL_MAX_TEXTURE_STACK_DEPTH`).
pub const MAX_TEXTURE_STACK_DEPTH: usize = 10;

/// Which stack matrix operations apply to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum MatrixMode {
    ModelView,
    Projection,
    Texture,
    /// `GL_MATRIXi_ARB`, the program matrices of `ARB_vertex_program`.
    Program(u8),
}

/// `GL_MAX_PROGRAM_MATRICES_ARB` (the ARB_vertex_program minimum).
pub const MAX_PROGRAM_MATRICES: usize = 8;
/// `GL_MAX_PROGRAM_MATRIX_STACK_DEPTH_ARB`.
pub const MAX_PROGRAM_MATRIX_STACK_DEPTH: usize = 4;

/// A matrix stack; never empty.
#[derive(Clone, Debug)]
pub(crate) struct Stack {
    entries: Vec<Matrix>,
    max: usize,
}

impl Stack {
    fn new(max: usize) -> Self {
        Self {
            entries: vec![Matrix::identity()],
            max,
        }
    }

    pub fn top(&self) -> &Matrix {
        // The stack holds at least one entry by construction (pop refuses the last).
        &self.entries[self.entries.len() - 1]
    }

    pub fn top_mut(&mut self) -> &mut Matrix {
        let n = self.entries.len();
        &mut self.entries[n - 1]
    }

    pub fn depth(&self) -> usize {
        self.entries.len()
    }
}

/// The transformation state.
#[derive(Clone, Debug)]
pub(crate) struct Transform {
    pub mode: MatrixMode,
    pub modelview: Stack,
    pub projection: Stack,
    pub texture: Vec<Stack>,
    /// The program matrices (`state.matrix.program[n]`).
    pub program: Vec<Stack>,
    /// Clip planes in eye coordinates (transformed by the inverse modelview at the call).
    pub clip_planes: [[f32; 4]; MAX_CLIP_PLANES as usize],
    pub clip_enabled: [bool; MAX_CLIP_PLANES as usize],
    /// `projection * modelview`, recomputed when either changed after `mvp_gen`.
    mvp: Matrix,
    mvp_gen: u64,
}

impl Default for Transform {
    fn default() -> Self {
        Self {
            mode: MatrixMode::ModelView,
            modelview: Stack::new(MAX_MODELVIEW_STACK_DEPTH),
            projection: Stack::new(MAX_PROJECTION_STACK_DEPTH),
            texture: (0..MAX_TEXTURE_COORDS)
                .map(|_| Stack::new(MAX_TEXTURE_STACK_DEPTH))
                .collect(),
            program: (0..MAX_PROGRAM_MATRICES)
                .map(|_| Stack::new(MAX_PROGRAM_MATRIX_STACK_DEPTH))
                .collect(),
            clip_planes: [[0.0; 4]; MAX_CLIP_PLANES as usize],
            clip_enabled: [false; MAX_CLIP_PLANES as usize],
            mvp: Matrix::identity(),
            mvp_gen: 0,
        }
    }
}

impl Transform {
    /// The current modelview matrix.
    pub fn modelview(&self) -> &Matrix {
        self.modelview.top()
    }

    /// `projection * modelview`, brought up to date if needed (`now` is the current
    /// generation, `changed` the later of the modelview and projection generations).
    pub fn mvp(&mut self, changed: u64, now: u64) -> &mut Matrix {
        if changed > self.mvp_gen {
            self.mvp = Matrix::product(self.projection.top(), self.modelview.top());
            self.mvp_gen = now;
        }
        &mut self.mvp
    }
}

impl Context {
    /// The stack the matrix operations address now (`GL_CURRENT_MATRIX_ARB`); `None` for the
    /// texture stack of a unit without texture coordinates.
    pub(crate) fn current_stack_ref(&self) -> Option<&Stack> {
        let t = &self.transform;
        match t.mode {
            MatrixMode::ModelView => Some(&t.modelview),
            MatrixMode::Projection => Some(&t.projection),
            MatrixMode::Texture => t.texture.get(self.textures.active_unit()),
            MatrixMode::Program(i) => t.program.get(usize::from(i)),
        }
    }

    /// The stack the matrix operations address, and its dirty group; `GL_INVALID_OPERATION`
    /// for the texture stack of a unit without texture coordinates.
    fn current_stack(&mut self) -> Result<(&mut Stack, Group), GlError> {
        let t = &mut self.transform;
        match t.mode {
            MatrixMode::ModelView => Ok((&mut t.modelview, Group::ModelView)),
            MatrixMode::Projection => Ok((&mut t.projection, Group::Projection)),
            MatrixMode::Texture => {
                let unit = self.textures.active_unit();
                match t.texture.get_mut(unit) {
                    Some(s) => Ok((s, Group::TextureMatrix)),
                    None => Err(GlError::InvalidOperation),
                }
            }
            // No built-in uniform reads them: ARB programs get them copied at every draw
            // (`arb_program`), so the group bumped only makes a repack.
            MatrixMode::Program(i) => match t.program.get_mut(usize::from(i)) {
                Some(s) => Ok((s, Group::ModelView)),
                None => Err(GlError::InvalidOperation),
            },
        }
    }

    /// Applies `f` to the current matrix (outside `glBegin`/`glEnd`).
    fn edit_matrix(&mut self, f: impl FnOnce(&mut Matrix)) {
        if !self.check_outside_begin_end() {
            return;
        }
        match self.current_stack() {
            Ok((stack, group)) => {
                f(stack.top_mut());
                self.bump(group);
            }
            Err(e) => self.record(e),
        }
    }

    /// `glMatrixMode`.
    pub fn matrix_mode(&mut self, mode: GLenum) {
        compiled!(self, move |c| c.matrix_mode(mode));
        if !self.check_outside_begin_end() {
            return;
        }
        self.transform.mode = match mode {
            gl::MODELVIEW => MatrixMode::ModelView,
            gl::PROJECTION => MatrixMode::Projection,
            gl::TEXTURE => MatrixMode::Texture,
            m if m.wrapping_sub(gl::MATRIX0_ARB) < MAX_PROGRAM_MATRICES as GLenum => {
                MatrixMode::Program((m - gl::MATRIX0_ARB) as u8)
            }
            _ => return self.record(GlError::InvalidEnum),
        };
    }

    /// `glPushMatrix`: `GL_STACK_OVERFLOW` when the stack is full.
    pub fn push_matrix(&mut self) {
        compiled!(self, move |c| c.push_matrix());
        if !self.check_outside_begin_end() {
            return;
        }
        match self.current_stack() {
            Ok((stack, _)) => {
                if stack.entries.len() >= stack.max {
                    return self.record(GlError::StackOverflow);
                }
                let top = stack.top().clone();
                stack.entries.push(top);
            }
            Err(e) => self.record(e),
        }
    }

    /// `glPopMatrix`: `GL_STACK_UNDERFLOW` when only one matrix is left.
    pub fn pop_matrix(&mut self) {
        compiled!(self, move |c| c.pop_matrix());
        if !self.check_outside_begin_end() {
            return;
        }
        match self.current_stack() {
            Ok((stack, group)) => {
                if stack.entries.len() <= 1 {
                    return self.record(GlError::StackUnderflow);
                }
                stack.entries.pop();
                self.bump(group);
            }
            Err(e) => self.record(e),
        }
    }

    /// `glLoadIdentity`.
    pub fn load_identity(&mut self) {
        compiled!(self, move |c| c.load_identity());
        self.edit_matrix(|m| m.set_identity());
    }

    /// `glLoadMatrixf` (column-major).
    pub fn load_matrix_f(&mut self, m: &[GLfloat; 16]) {
        compiled!(self, {
            let m = *m;
            move |c| c.load_matrix_f(&m)
        });
        self.edit_matrix(|t| t.load(m));
    }

    /// `glLoadMatrixd` (column-major; converted to single precision).
    pub fn load_matrix_d(&mut self, m: &[GLdouble; 16]) {
        compiled!(self, {
            let m = *m;
            move |c| c.load_matrix_d(&m)
        });
        let f = m.map(|v| v as f32);
        self.load_matrix_f(&f);
    }

    /// `glMultMatrixf`: current = current * m.
    pub fn mult_matrix_f(&mut self, m: &[GLfloat; 16]) {
        compiled!(self, {
            let m = *m;
            move |c| c.mult_matrix_f(&m)
        });
        self.edit_matrix(|t| t.mul_cols(m));
    }

    /// `glMultMatrixd`.
    pub fn mult_matrix_d(&mut self, m: &[GLdouble; 16]) {
        compiled!(self, {
            let m = *m;
            move |c| c.mult_matrix_d(&m)
        });
        let f = m.map(|v| v as f32);
        self.mult_matrix_f(&f);
    }

    /// `glLoadTransposeMatrixf` (row-major).
    pub fn load_transpose_matrix_f(&mut self, m: &[GLfloat; 16]) {
        compiled!(self, {
            let m = *m;
            move |c| c.load_transpose_matrix_f(&m)
        });
        self.load_matrix_f(&crate::math::transpose(m));
    }

    /// `glLoadTransposeMatrixd`.
    pub fn load_transpose_matrix_d(&mut self, m: &[GLdouble; 16]) {
        compiled!(self, {
            let m = *m;
            move |c| c.load_transpose_matrix_d(&m)
        });
        self.load_matrix_f(&crate::math::transpose(&m.map(|v| v as f32)));
    }

    /// `glMultTransposeMatrixf`.
    pub fn mult_transpose_matrix_f(&mut self, m: &[GLfloat; 16]) {
        compiled!(self, {
            let m = *m;
            move |c| c.mult_transpose_matrix_f(&m)
        });
        self.mult_matrix_f(&crate::math::transpose(m));
    }

    /// `glMultTransposeMatrixd`.
    pub fn mult_transpose_matrix_d(&mut self, m: &[GLdouble; 16]) {
        compiled!(self, {
            let m = *m;
            move |c| c.mult_transpose_matrix_d(&m)
        });
        self.mult_matrix_f(&crate::math::transpose(&m.map(|v| v as f32)));
    }

    /// `glRotatef`: `angle` degrees about the axis (x, y, z), normalised as GL requires.
    pub fn rotate_f(&mut self, angle: GLfloat, x: GLfloat, y: GLfloat, z: GLfloat) {
        compiled!(self, move |c| c.rotate_f(angle, x, y, z));
        self.edit_matrix(|m| m.rotate(angle, x, y, z));
    }

    /// `glRotated` (computed in single precision, as Mesa does).
    pub fn rotate_d(&mut self, angle: GLdouble, x: GLdouble, y: GLdouble, z: GLdouble) {
        compiled!(self, move |c| c.rotate_d(angle, x, y, z));
        self.rotate_f(angle as f32, x as f32, y as f32, z as f32);
    }

    /// `glTranslatef`.
    pub fn translate_f(&mut self, x: GLfloat, y: GLfloat, z: GLfloat) {
        compiled!(self, move |c| c.translate_f(x, y, z));
        self.edit_matrix(|m| m.translate(x, y, z));
    }

    /// `glTranslated`.
    pub fn translate_d(&mut self, x: GLdouble, y: GLdouble, z: GLdouble) {
        compiled!(self, move |c| c.translate_d(x, y, z));
        self.translate_f(x as f32, y as f32, z as f32);
    }

    /// `glScalef`.
    pub fn scale_f(&mut self, x: GLfloat, y: GLfloat, z: GLfloat) {
        compiled!(self, move |c| c.scale_f(x, y, z));
        self.edit_matrix(|m| m.scale(x, y, z));
    }

    /// `glScaled`.
    pub fn scale_d(&mut self, x: GLdouble, y: GLdouble, z: GLdouble) {
        compiled!(self, move |c| c.scale_d(x, y, z));
        self.scale_f(x as f32, y as f32, z as f32);
    }

    /// `glOrtho`: `GL_INVALID_VALUE` if left = right, bottom = top or near = far.
    pub fn ortho(
        &mut self,
        left: GLdouble,
        right: GLdouble,
        bottom: GLdouble,
        top: GLdouble,
        near: GLdouble,
        far: GLdouble,
    ) {
        compiled!(self, move |c| c.ortho(left, right, bottom, top, near, far));
        if left == right || bottom == top || near == far {
            if self.check_outside_begin_end() {
                self.record(GlError::InvalidValue);
            }
            return;
        }
        let f = |v: f64| v as f32;
        self.edit_matrix(|m| m.ortho(f(left), f(right), f(bottom), f(top), f(near), f(far)));
    }

    /// `glFrustum`: `GL_INVALID_VALUE` if near or far is not positive, or the volume is empty.
    pub fn frustum(
        &mut self,
        left: GLdouble,
        right: GLdouble,
        bottom: GLdouble,
        top: GLdouble,
        near: GLdouble,
        far: GLdouble,
    ) {
        compiled!(self, move |c| c
            .frustum(left, right, bottom, top, near, far));
        if !(near > 0.0) || !(far > 0.0) || near == far || left == right || bottom == top {
            if self.check_outside_begin_end() {
                self.record(GlError::InvalidValue);
            }
            return;
        }
        let f = |v: f64| v as f32;
        self.edit_matrix(|m| m.frustum(f(left), f(right), f(bottom), f(top), f(near), f(far)));
    }

    /// `gluPerspective` (SGI libGLU: computed in double, then `glMultMatrixd`). Degenerate
    /// arguments (near = far, a zero sine, a zero aspect) do nothing, as in GLU.
    pub fn glu_perspective(
        &mut self,
        fovy: GLdouble,
        aspect: GLdouble,
        near: GLdouble,
        far: GLdouble,
    ) {
        compiled!(self, move |c| c.glu_perspective(fovy, aspect, near, far));
        let radians = fovy / 2.0 * std::f64::consts::PI / 180.0;
        let delta_z = far - near;
        let sine = radians.sin();
        if delta_z == 0.0 || sine == 0.0 || aspect == 0.0 {
            return;
        }
        let cotangent = radians.cos() / sine;
        let mut m = [0.0f64; 16];
        m[0] = cotangent / aspect;
        m[5] = cotangent;
        m[10] = -(far + near) / delta_z;
        m[11] = -1.0;
        m[14] = -2.0 * near * far / delta_z;
        self.mult_matrix_d(&m);
    }

    /// `gluPickMatrix` (SGI libGLU: `glTranslatef` then `glScalef` in single precision):
    /// restricts drawing to a `width x height` region centred on window point `(x, y)` of
    /// `viewport`; a width or height that is not positive changes nothing, as in libGLU.
    pub fn glu_pick_matrix(
        &mut self,
        x: GLdouble,
        y: GLdouble,
        width: GLdouble,
        height: GLdouble,
        viewport: [GLint; 4],
    ) {
        if width <= 0.0 || height <= 0.0 {
            return;
        }
        let [vx, vy, vw, vh] = viewport.map(f64::from);
        self.translate_f(
            ((vw - 2.0 * (x - vx)) / width) as f32,
            ((vh - 2.0 * (y - vy)) / height) as f32,
            0.0,
        );
        self.scale_f((vw / width) as f32, (vh / height) as f32, 1.0);
    }

    /// `gluLookAt` (SGI libGLU: single-precision vectors, `glMultMatrixf`, then
    /// `glTranslated(-eye)`).
    #[allow(clippy::too_many_arguments)] // GLU's signature
    pub fn glu_look_at(
        &mut self,
        eye_x: GLdouble,
        eye_y: GLdouble,
        eye_z: GLdouble,
        center_x: GLdouble,
        center_y: GLdouble,
        center_z: GLdouble,
        up_x: GLdouble,
        up_y: GLdouble,
        up_z: GLdouble,
    ) {
        compiled!(self, move |c| c.glu_look_at(
            eye_x, eye_y, eye_z, center_x, center_y, center_z, up_x, up_y, up_z
        ));
        fn normalize(v: &mut [f32; 3]) {
            let r = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            if r == 0.0 {
                return;
            }
            for c in v.iter_mut() {
                *c /= r;
            }
        }
        fn cross(a: &[f32; 3], b: &[f32; 3]) -> [f32; 3] {
            [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ]
        }
        let mut forward = [
            (center_x - eye_x) as f32,
            (center_y - eye_y) as f32,
            (center_z - eye_z) as f32,
        ];
        let up = [up_x as f32, up_y as f32, up_z as f32];
        normalize(&mut forward);
        let mut side = cross(&forward, &up);
        normalize(&mut side);
        let up = cross(&side, &forward);
        let mut m = crate::math::IDENTITY;
        for i in 0..3 {
            m[i * 4] = side[i];
            m[i * 4 + 1] = up[i];
            m[i * 4 + 2] = -forward[i];
        }
        self.mult_matrix_f(&m);
        self.translate_d(-eye_x, -eye_y, -eye_z);
    }

    /// `gluOrtho2D`: `glOrtho(left, right, bottom, top, -1, 1)`.
    pub fn glu_ortho_2d(
        &mut self,
        left: GLdouble,
        right: GLdouble,
        bottom: GLdouble,
        top: GLdouble,
    ) {
        compiled!(self, move |c| c.glu_ortho_2d(left, right, bottom, top));
        self.ortho(left, right, bottom, top, -1.0, 1.0);
    }

    /// `glClipPlane`: the plane is transformed to eye space by the inverse of the current
    /// modelview matrix now (`p_eye = p * M^-1`).
    pub fn clip_plane(&mut self, plane: GLenum, equation: &[GLdouble; 4]) {
        compiled!(self, {
            let equation = *equation;
            move |c| c.clip_plane(plane, &equation)
        });
        if !self.check_outside_begin_end() {
            return;
        }
        let i = plane.wrapping_sub(gl::CLIP_PLANE0);
        if i >= MAX_CLIP_PLANES {
            return self.record(GlError::InvalidEnum);
        }
        let eq = equation.map(|v| v as f32);
        let inv = *self.transform.modelview.top_mut().inverse();
        self.transform.clip_planes[i as usize] = transform_plane(eq, &inv);
        self.bump(Group::ClipPlanes);
    }

    /// `glGetClipPlane`: the eye-space plane; `None` (and `GL_INVALID_ENUM`) for a bad plane.
    pub fn get_clip_plane(&mut self, plane: GLenum) -> Option<[GLdouble; 4]> {
        let i = plane.wrapping_sub(gl::CLIP_PLANE0);
        match self.transform.clip_planes.get(i as usize) {
            Some(p) => Some(p.map(f64::from)),
            None => {
                self.record(GlError::InvalidEnum);
                None
            }
        }
    }
}
