//! The current raster position (GL 2.1 section 2.13): `glRasterPos*` transforms its point as
//! a vertex, `glWindowPos*` sets it in window coordinates.
//!
//! `glRasterPos` runs the vertex stage the next draw would use on one vertex, on the
//! reference interpreter: the current program's vertex shaders, or the generated
//! fixed-function stage (lighting, texture matrices and coordinate generation included),
//! generated with every texture coordinate set and the fog coordinate written because the
//! raster position keeps them whatever is enabled. Either is linked with a fragment stage
//! of its own that reads every built-in varying, since the linker drops vertex outputs no
//! fragment input reads and the raster position keeps them all. Then the point is clip-tested against the
//! view volume and the enabled client clip planes, divided and mapped by the viewport and
//! depth range, like any vertex.

use std::sync::Arc;

use tessera_glsl::interp::{self, Env, Limits, Scalar};
use tessera_glsl::Stage;
use tessera_jit::sample::{SamplerTable, SamplerUse};

use crate::attribs::{imm, ImmediatePrimitive, PrimitiveMode};
use crate::context::Context;
use crate::derived::{state_view, StateView};
use crate::error::GlError;
use crate::fetch::VertexInputs;
use crate::fixed::{FixedKey, Missing};
use crate::fixed_state::fog::FogSource;
use crate::gl::{GLdouble, GLfloat, GLint, GLshort};
use crate::lists::compiled;
use crate::math::transform_plane;
use crate::objects::build_executable;
use crate::pack::Executable;
use tessera_glsl::uniform_state::limits::MAX_TEXTURE_COORDS;

const TEX_SETS: usize = MAX_TEXTURE_COORDS as usize;

/// The current raster position and its associated data (table 6.5).
#[derive(Clone, Debug, PartialEq)]
pub struct RasterPos {
    /// Window x, y, z and the clip w (`GL_CURRENT_RASTER_POSITION`), initially (0, 0, 0, 1).
    pub window: [f32; 4],
    /// `GL_CURRENT_RASTER_POSITION_VALID`, initially true.
    pub valid: bool,
    /// `GL_CURRENT_RASTER_DISTANCE`, initially 0.
    pub distance: f32,
    /// `GL_CURRENT_RASTER_COLOR`, clamped, initially (1, 1, 1, 1).
    pub color: [f32; 4],
    /// `GL_CURRENT_RASTER_SECONDARY_COLOR`, clamped, initially (0, 0, 0, 1).
    pub secondary: [f32; 4],
    /// `GL_CURRENT_RASTER_TEXTURE_COORDS` per set, initially (0, 0, 0, 1).
    pub tex_coords: [[f32; 4]; TEX_SETS],
}

impl Default for RasterPos {
    fn default() -> Self {
        Self {
            window: [0.0, 0.0, 0.0, 1.0],
            valid: true,
            distance: 0.0,
            color: [1.0; 4],
            secondary: [0.0, 0.0, 0.0, 1.0],
            tex_coords: [[0.0, 0.0, 0.0, 1.0]; TEX_SETS],
        }
    }
}

fn clamp4(c: [f32; 4]) -> [f32; 4] {
    c.map(|v| v.clamp(0.0, 1.0))
}

fn scalar(s: &Scalar<f64>) -> f32 {
    match *s {
        Scalar::Float(x) => x as f32,
        Scalar::Int(i) => i as f32,
        Scalar::Bool(b) => f32::from(u8::from(b)),
    }
}

/// The first output slot named `prefix` + component, and its 4 components.
fn slots4(
    outputs: &[tessera_glsl::ir::OutputSlot],
    values: &[f32],
    prefix: &str,
) -> Option<[f32; 4]> {
    let at = outputs.iter().position(|o| {
        o.name
            .strip_prefix(prefix)
            .is_some_and(|r| r.starts_with('.'))
    })?;
    let v = values.get(at..at + 4)?;
    Some([v[0], v[1], v[2], v[3]])
}

/// The executable that transforms the raster position under an application's vertex
/// shader, and what it was built from.
#[derive(Clone, Debug)]
pub struct ShaderRasterPos {
    /// The program object.
    program: u32,
    /// Its linked primary program (a new link makes a new one).
    primary: usize,
    /// Its uniform generation when the values were copied.
    uniform_gen: u64,
    /// The program's vertex shaders with [`raster_pos_fragment`].
    exe: Executable,
}

/// The fragment shader the raster position's vertex stage is linked with: it
/// reads every output the raster position keeps, so that the link keeps them all (the linker
/// drops vertex outputs no fragment input reads). It is never run.
fn raster_pos_fragment() -> String {
    let tex: String = (0..TEX_SETS)
        .map(|u| format!(" + gl_TexCoord[{u}]"))
        .collect();
    format!(
        "void main() {{ gl_FragColor = gl_Color + gl_SecondaryColor + vec4(gl_FogFragCoord){tex}; }}"
    )
}

impl Context {
    /// `glRasterPos4f`: the raster position of object point (x, y, z, w); inside
    /// `glBegin`/`glEnd` `GL_INVALID_OPERATION`. A point outside the view volume or an
    /// enabled clip plane makes the position invalid (its other data are then kept).
    pub fn raster_pos_4f(&mut self, x: GLfloat, y: GLfloat, z: GLfloat, w: GLfloat) {
        compiled!(self, move |c| c.raster_pos_4f(x, y, z, w));
        let r = self.try_raster_pos([x, y, z, w]);
        super::record_result(self, r);
    }

    /// `glRasterPos2f` (z = 0, w = 1).
    pub fn raster_pos_2f(&mut self, x: GLfloat, y: GLfloat) {
        self.raster_pos_4f(x, y, 0.0, 1.0);
    }

    /// `glRasterPos3f` (w = 1).
    pub fn raster_pos_3f(&mut self, x: GLfloat, y: GLfloat, z: GLfloat) {
        self.raster_pos_4f(x, y, z, 1.0);
    }

    /// `glRasterPos2d`.
    pub fn raster_pos_2d(&mut self, x: GLdouble, y: GLdouble) {
        self.raster_pos_4f(x as f32, y as f32, 0.0, 1.0);
    }

    /// `glRasterPos3d`.
    pub fn raster_pos_3d(&mut self, x: GLdouble, y: GLdouble, z: GLdouble) {
        self.raster_pos_4f(x as f32, y as f32, z as f32, 1.0);
    }

    /// `glRasterPos4d`.
    pub fn raster_pos_4d(&mut self, x: GLdouble, y: GLdouble, z: GLdouble, w: GLdouble) {
        self.raster_pos_4f(x as f32, y as f32, z as f32, w as f32);
    }

    /// `glRasterPos2i`.
    pub fn raster_pos_2i(&mut self, x: GLint, y: GLint) {
        self.raster_pos_4f(x as f32, y as f32, 0.0, 1.0);
    }

    /// `glRasterPos3i`.
    pub fn raster_pos_3i(&mut self, x: GLint, y: GLint, z: GLint) {
        self.raster_pos_4f(x as f32, y as f32, z as f32, 1.0);
    }

    /// `glRasterPos4i`.
    pub fn raster_pos_4i(&mut self, x: GLint, y: GLint, z: GLint, w: GLint) {
        self.raster_pos_4f(x as f32, y as f32, z as f32, w as f32);
    }

    /// `glRasterPos2s`.
    pub fn raster_pos_2s(&mut self, x: GLshort, y: GLshort) {
        self.raster_pos_4f(x.into(), y.into(), 0.0, 1.0);
    }

    /// `glRasterPos3s`.
    pub fn raster_pos_3s(&mut self, x: GLshort, y: GLshort, z: GLshort) {
        self.raster_pos_4f(x.into(), y.into(), z.into(), 1.0);
    }

    /// `glRasterPos4s`.
    pub fn raster_pos_4s(&mut self, x: GLshort, y: GLshort, z: GLshort, w: GLshort) {
        self.raster_pos_4f(x.into(), y.into(), z.into(), w.into());
    }

    /// `glRasterPos2fv`.
    pub fn raster_pos_2fv(&mut self, v: &[GLfloat; 2]) {
        self.raster_pos_2f(v[0], v[1]);
    }

    /// `glRasterPos3fv`.
    pub fn raster_pos_3fv(&mut self, v: &[GLfloat; 3]) {
        self.raster_pos_3f(v[0], v[1], v[2]);
    }

    /// `glRasterPos4fv`.
    pub fn raster_pos_4fv(&mut self, v: &[GLfloat; 4]) {
        self.raster_pos_4f(v[0], v[1], v[2], v[3]);
    }

    /// `glRasterPos2dv`.
    pub fn raster_pos_2dv(&mut self, v: &[GLdouble; 2]) {
        self.raster_pos_2d(v[0], v[1]);
    }

    /// `glRasterPos3dv`.
    pub fn raster_pos_3dv(&mut self, v: &[GLdouble; 3]) {
        self.raster_pos_3d(v[0], v[1], v[2]);
    }

    /// `glRasterPos4dv`.
    pub fn raster_pos_4dv(&mut self, v: &[GLdouble; 4]) {
        self.raster_pos_4d(v[0], v[1], v[2], v[3]);
    }

    /// `glRasterPos2iv`.
    pub fn raster_pos_2iv(&mut self, v: &[GLint; 2]) {
        self.raster_pos_2i(v[0], v[1]);
    }

    /// `glRasterPos3iv`.
    pub fn raster_pos_3iv(&mut self, v: &[GLint; 3]) {
        self.raster_pos_3i(v[0], v[1], v[2]);
    }

    /// `glRasterPos4iv`.
    pub fn raster_pos_4iv(&mut self, v: &[GLint; 4]) {
        self.raster_pos_4i(v[0], v[1], v[2], v[3]);
    }

    /// `glRasterPos2sv`.
    pub fn raster_pos_2sv(&mut self, v: &[GLshort; 2]) {
        self.raster_pos_2s(v[0], v[1]);
    }

    /// `glRasterPos3sv`.
    pub fn raster_pos_3sv(&mut self, v: &[GLshort; 3]) {
        self.raster_pos_3s(v[0], v[1], v[2]);
    }

    /// `glRasterPos4sv`.
    pub fn raster_pos_4sv(&mut self, v: &[GLshort; 4]) {
        self.raster_pos_4s(v[0], v[1], v[2], v[3]);
    }

    /// `glWindowPos3f`: the raster position at window (x, y) and depth
    /// `n + clamp(z, 0, 1) * (f - n)`, always valid, with w = 1, the current colours
    /// (clamped) and texture coordinates, and the distance the current fog coordinate under
    /// `GL_FOG_COORD_SRC` = `GL_FOG_COORD`, else 0 (section 2.13). No transformation or
    /// lighting applies. Inside `glBegin`/`glEnd` `GL_INVALID_OPERATION`.
    pub fn window_pos_3f(&mut self, x: GLfloat, y: GLfloat, z: GLfloat) {
        compiled!(self, move |c| c.window_pos_3f(x, y, z));
        if !self.check_outside_begin_end() {
            return;
        }
        let [n, f] = self.raster.depth_range;
        let zw = n + f64::from(z.clamp(0.0, 1.0)) * (f - n);
        let c = &self.current;
        self.pixel.raster = RasterPos {
            window: [x, y, zw as f32, 1.0],
            valid: true,
            distance: if self.fog.source == FogSource::FogCoord {
                c.fog_coord
            } else {
                0.0
            },
            color: clamp4(c.color),
            secondary: clamp4(c.secondary_color),
            tex_coords: std::array::from_fn(|u| c.tex_coord[u]),
        };
    }

    /// `glWindowPos2f` (z = 0).
    pub fn window_pos_2f(&mut self, x: GLfloat, y: GLfloat) {
        self.window_pos_3f(x, y, 0.0);
    }

    /// `glWindowPos2d`.
    pub fn window_pos_2d(&mut self, x: GLdouble, y: GLdouble) {
        self.window_pos_3f(x as f32, y as f32, 0.0);
    }

    /// `glWindowPos3d`.
    pub fn window_pos_3d(&mut self, x: GLdouble, y: GLdouble, z: GLdouble) {
        self.window_pos_3f(x as f32, y as f32, z as f32);
    }

    /// `glWindowPos2i`.
    pub fn window_pos_2i(&mut self, x: GLint, y: GLint) {
        self.window_pos_3f(x as f32, y as f32, 0.0);
    }

    /// `glWindowPos3i`.
    pub fn window_pos_3i(&mut self, x: GLint, y: GLint, z: GLint) {
        self.window_pos_3f(x as f32, y as f32, z as f32);
    }

    /// `glWindowPos2s`.
    pub fn window_pos_2s(&mut self, x: GLshort, y: GLshort) {
        self.window_pos_3f(x.into(), y.into(), 0.0);
    }

    /// `glWindowPos3s`.
    pub fn window_pos_3s(&mut self, x: GLshort, y: GLshort, z: GLshort) {
        self.window_pos_3f(x.into(), y.into(), z.into());
    }

    /// `glWindowPos2fv`.
    pub fn window_pos_2fv(&mut self, v: &[GLfloat; 2]) {
        self.window_pos_2f(v[0], v[1]);
    }

    /// `glWindowPos3fv`.
    pub fn window_pos_3fv(&mut self, v: &[GLfloat; 3]) {
        self.window_pos_3f(v[0], v[1], v[2]);
    }

    /// `glWindowPos2dv`.
    pub fn window_pos_2dv(&mut self, v: &[GLdouble; 2]) {
        self.window_pos_2d(v[0], v[1]);
    }

    /// `glWindowPos3dv`.
    pub fn window_pos_3dv(&mut self, v: &[GLdouble; 3]) {
        self.window_pos_3d(v[0], v[1], v[2]);
    }

    /// `glWindowPos2iv`.
    pub fn window_pos_2iv(&mut self, v: &[GLint; 2]) {
        self.window_pos_2i(v[0], v[1]);
    }

    /// `glWindowPos3iv`.
    pub fn window_pos_3iv(&mut self, v: &[GLint; 3]) {
        self.window_pos_3i(v[0], v[1], v[2]);
    }

    /// `glWindowPos2sv`.
    pub fn window_pos_2sv(&mut self, v: &[GLshort; 2]) {
        self.window_pos_2s(v[0], v[1]);
    }

    /// `glWindowPos3sv`.
    pub fn window_pos_3sv(&mut self, v: &[GLshort; 3]) {
        self.window_pos_3s(v[0], v[1], v[2]);
    }

    /// Whether the raster position uses the current program's vertex shader.
    fn raster_pos_uses_shader(&self) -> bool {
        let cur = self.objects.current;
        cur != 0
            && self
                .objects
                .programs
                .get(&cur)
                .and_then(|p| p.linked.as_ref())
                .is_some_and(|l| !l.missing.vertex)
    }

    /// The fixed-function program key of the raster position: the generated vertex stage
    /// writing every texture coordinate set and the fog coordinate, linked with
    /// [`raster_pos_fragment`] (no generated fragment stage).
    fn raster_pos_key(&self) -> FixedKey {
        FixedKey {
            vertex: Some(self.fixed_vertex_key(true)),
            fragment: None,
        }
    }

    /// Builds (on first use) and packs for the current state the fixed-function program
    /// that transforms the raster position when no vertex shader is in use.
    pub(crate) fn prepare_fixed_raster_pos(&mut self) -> Result<(), GlError> {
        let key = self.raster_pos_key();
        let Context {
            transform,
            lighting,
            fog,
            raster,
            textures,
            gens,
            fixed,
            ..
        } = self;
        let exe = fixed
            .programs
            .entry(key.clone())
            .or_insert_with(|| {
                let fragment = tessera_glsl::compile(Stage::Fragment, &[&raster_pos_fragment()]);
                build_executable(
                    &[Arc::new(fragment)],
                    &key,
                    &[],
                    Missing {
                        vertex: true,
                        fragment: false,
                    },
                )
            })
            .as_mut()
            .map_err(|_| GlError::InvalidOperation)?;
        let mut view = StateView {
            transform,
            lighting,
            fog,
            raster,
            units: &textures.fixed,
            gens,
        };
        exe.pack(&mut view);
        Ok(())
    }

    /// Builds (when the program, its link or its uniform values changed) and packs the
    /// executable of the current program's vertex shaders linked with
    /// [`raster_pos_fragment`], kept in [`super::PixelState::shader_raster_pos`].
    fn prepare_shader_raster_pos(&mut self) -> Result<(), GlError> {
        let cur = self.objects.current;
        let linked = self
            .objects
            .programs
            .get(&cur)
            .and_then(|p| p.linked.as_ref())
            .ok_or(GlError::InvalidOperation)?;
        let primary = Arc::as_ptr(&linked.primary.program) as usize;
        let fresh = self.pixel.shader_raster_pos.as_ref().is_some_and(|c| {
            c.program == cur && c.primary == primary && c.uniform_gen == linked.uniform_gen
        });
        if !fresh {
            let fragment = tessera_glsl::compile(Stage::Fragment, &[&raster_pos_fragment()]);
            let exe = linked
                .with_fragment(Arc::new(fragment))
                .map_err(|_| GlError::InvalidOperation)?;
            self.pixel.shader_raster_pos = Some(ShaderRasterPos {
                program: cur,
                primary,
                uniform_gen: linked.uniform_gen,
                exe,
            });
        }
        if let Some(c) = self.pixel.shader_raster_pos.as_mut() {
            c.exe.pack(&mut state_view!(self));
        }
        Ok(())
    }

    /// Packs the built-in state into the executable [`Context::prepare_arb_raster_pos`] made.
    fn pack_arb_raster_pos(&mut self) {
        if let Some(exe) = self.arb.raster_pos_executable_mut() {
            exe.pack(&mut state_view!(self));
        }
    }

    /// The program [`Context::prepare_fixed_raster_pos`] prepared.
    pub(crate) fn fixed_raster_pos_executable(&self) -> Option<&Executable> {
        self.fixed
            .programs
            .get(&self.raster_pos_key())
            .and_then(|e| e.as_ref().ok())
    }

    fn try_raster_pos(&mut self, obj: [f32; 4]) -> Result<(), GlError> {
        if self.in_begin_end() {
            return Err(GlError::InvalidOperation);
        }
        let shader = self.raster_pos_uses_shader();
        let exe = if self.arb_vertex_active() {
            self.prepare_arb_raster_pos(raster_pos_fragment)?;
            self.pack_arb_raster_pos();
            self.arb_raster_pos_executable()
        } else if shader {
            self.prepare_shader_raster_pos()?;
            self.pixel.shader_raster_pos.as_ref().map(|c| &c.exe)
        } else {
            self.prepare_fixed_raster_pos()?;
            self.fixed_raster_pos_executable()
        }
        .ok_or(GlError::InvalidOperation)?;
        let program = &exe.program;
        let mut prim = ImmediatePrimitive {
            mode: PrimitiveMode::Points,
            data: Vec::new(),
            width: imm::STRIDE,
            tail: Vec::new(),
            edge_flags: Vec::new(),
        };
        self.current.push_vertex(&mut prim.data, obj, imm::STRIDE);
        let mut inputs = VertexInputs::default();
        self.fetch_immediate(program, &prim, &mut inputs)?;
        let n_in = program.vertex.inputs.len();
        let vertex_inputs = inputs.data.as_slice().get(..n_in).unwrap_or(&[]);
        // The vertex stage's samplers, bound as a draw binds them.
        let uses: Vec<SamplerUse> = program
            .vertex
            .samplers
            .iter()
            .map(|s| SamplerUse {
                stage: tessera_glsl::Stage::Vertex,
                name: s.name.clone(),
                unit_entry: s.unit_entry,
                element: s.element,
                dim: s.dim,
                shadow: s.shadow,
            })
            .collect();
        let mut bound = self.bound_samplers(exe).into_iter();
        let table = SamplerTable::new(&uses, |_| bound.next().flatten());
        let sampler = table.for_stage(0);
        let words: Vec<u32> = exe.uniform_block().iter().map(|f| f.to_bits()).collect();
        let env = Env {
            uniforms: &words,
            sampler: &sampler,
            limits: Limits::default(),
        };
        let outs: Vec<f32> = match interp::run_vertex::<f64>(&program.vertex, &env, vertex_inputs) {
            Ok(o) => o.iter().map(scalar).collect(),
            // A vertex shader that does not finish leaves no position: GL has no error for
            // that, and the raster position is then outside every view volume.
            Err(_) => {
                self.pixel.raster.valid = false;
                return Ok(());
            }
        };
        let outputs = &program.vertex.outputs;
        let p = program.position_slot as usize;
        let clip = match outs.get(p..p + 4) {
            Some(c) => [c[0], c[1], c[2], c[3]],
            None => return Err(GlError::InvalidOperation),
        };
        let clip_vertex = program
            .clip_vertex_slot
            .and_then(|s| outs.get(s as usize..s as usize + 4))
            .map(|c| [c[0], c[1], c[2], c[3]]);
        let colour = slots4(outputs, &outs, "gl_FrontColor");
        let secondary = slots4(outputs, &outs, "gl_FrontSecondaryColor");
        let tex: [Option<[f32; 4]>; TEX_SETS] =
            std::array::from_fn(|u| slots4(outputs, &outs, &format!("gl_TexCoord[{u}]")));
        let fog_frag = outputs
            .iter()
            .position(|o| o.name == "gl_FogFragCoord" || o.name.starts_with("gl_FogFragCoord."))
            .and_then(|s| outs.get(s).copied());

        let w = clip[3];
        let inside = (0..3).all(|k| -w <= clip[k] && clip[k] <= w);
        let planes_pass = (0..self.transform.clip_enabled.len()).all(|i| {
            if !self.transform.clip_enabled[i] {
                return true;
            }
            let plane = self.transform.clip_planes[i];
            let (pl, v) = match clip_vertex {
                Some(cv) => (plane, cv),
                // As the draw path: the eye-space plane carried to clip space.
                None => {
                    let inv = *self.transform.projection.top().clone().inverse();
                    (transform_plane(plane, &inv), clip)
                }
            };
            (0..4)
                .map(|k| f64::from(pl[k]) * f64::from(v[k]))
                .sum::<f64>()
                >= 0.0
        });
        if !inside || !planes_pass {
            self.pixel.raster.valid = false;
            return Ok(());
        }
        let vp = self.raster.viewport;
        let [n, f] = self.raster.depth_range;
        let (x, y, z) = (
            f64::from(clip[0]) / f64::from(w),
            f64::from(clip[1]) / f64::from(w),
            f64::from(clip[2]) / f64::from(w),
        );
        let window = [
            (f64::from(vp[0]) + (x + 1.0) * f64::from(vp[2]) / 2.0) as f32,
            (f64::from(vp[1]) + (y + 1.0) * f64::from(vp[3]) / 2.0) as f32,
            ((f - n) / 2.0 * z + (n + f) / 2.0) as f32,
            w,
        ];
        let c = &self.current;
        let distance = if shader {
            fog_frag.unwrap_or(0.0)
        } else if self.fog.source == FogSource::FogCoord {
            c.fog_coord
        } else {
            // The eye-space distance (section 2.13), from the modelview matrix alone.
            let m = self.transform.modelview.top().cols();
            let eye = |r: usize| -> f64 {
                (0..4)
                    .map(|k| f64::from(m[4 * k + r]) * f64::from(obj[k]))
                    .sum()
            };
            (eye(0).powi(2) + eye(1).powi(2) + eye(2).powi(2)).sqrt() as f32
        };
        self.pixel.raster = RasterPos {
            window,
            valid: true,
            distance,
            // An output the shader does not write is undefined in GL; the current value
            // is kept here.
            color: clamp4(colour.unwrap_or(c.color)),
            secondary: clamp4(secondary.unwrap_or(c.secondary_color)),
            tex_coords: std::array::from_fn(|u| tex[u].unwrap_or(c.tex_coord[u])),
        };
        Ok(())
    }
}
