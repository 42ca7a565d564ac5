//! Draw preparation: everything a draw call does before vertices are fetched and kernels run.
//! It selects the executable (the current program's, with its generated fixed-function
//! stage for the current state, or the fixed-function program for program 0), links it on
//! first use of a new fixed-function key, brings its uniform block up to date (user
//! uniforms copied to a variant, stale built-in state rewritten), and applies the draw-time
//! validation of GL 2.1 section 2.15.4.

use crate::context::Context;
use crate::derived::{state_view, StateView};
use crate::error::GlError;
use crate::fixed::{FixedKey, Missing};
use crate::objects::build_executable;
use crate::pack::Executable;
use crate::uniforms::sampler_conflict;

impl Context {
    /// Prepares the current program for a draw. Errors are also recorded: drawing inside
    /// `glBegin`/`glEnd`, a generated fixed-function stage that fails to build (a generator
    /// or front-end bug; for program 0 the log is kept, see [`Context::fixed_function_log`]),
    /// and two samplers of different types on one texture unit are `GL_INVALID_OPERATION`.
    pub fn prepare_draw(&mut self) -> Result<(), GlError> {
        let r = self.try_prepare_draw();
        if let Err(e) = r {
            self.record(e);
        }
        r
    }

    fn try_prepare_draw(&mut self) -> Result<(), GlError> {
        if self.immediate.is_some() {
            return Err(GlError::InvalidOperation);
        }
        if self.arb_active() {
            self.select_arb_executable()?;
            let Some(exe) = self.arb.current_executable_mut() else {
                return Err(GlError::InvalidOperation);
            };
            exe.pack(&mut state_view!(self));
            if sampler_conflict(exe).is_some() {
                return Err(GlError::InvalidOperation);
            }
            return Ok(());
        }
        let cur = self.objects.current;
        let key = match self
            .objects
            .programs
            .get(&cur)
            .and_then(|p| p.linked.as_ref())
        {
            Some(l) => self.fixed_key(l.missing),
            None => self.fixed_key(Missing {
                vertex: true,
                fragment: true,
            }),
        };
        let Context {
            objects,
            transform,
            lighting,
            fog,
            raster,
            textures,
            gens,
            fixed,
            ..
        } = self;
        let exe: &mut Executable = if cur == 0 {
            let entry = fixed.programs.entry(key.clone()).or_insert_with(|| {
                build_executable(
                    &[],
                    &key,
                    &[],
                    Missing {
                        vertex: true,
                        fragment: true,
                    },
                )
            });
            fixed.current = Some(key);
            entry.as_mut().map_err(|_| GlError::InvalidOperation)?
        } else {
            let linked = objects
                .programs
                .get_mut(&cur)
                .and_then(|p| p.linked.as_mut())
                .ok_or(GlError::InvalidOperation)?;
            linked.select(&key).map_err(|_| GlError::InvalidOperation)?
        };
        let mut view = StateView {
            transform,
            lighting,
            fog,
            raster,
            units: &textures.fixed,
            gens,
        };
        exe.pack(&mut view);
        if sampler_conflict(exe).is_some() {
            return Err(GlError::InvalidOperation);
        }
        Ok(())
    }

    /// The executable the last successful [`Context::prepare_draw`] selected for the current
    /// program (`None` before any, or after its program was deleted).
    pub fn current_executable(&self) -> Option<&Executable> {
        if self.arb_active() {
            return self.arb.current_executable();
        }
        let cur = self.objects.current;
        if cur == 0 {
            let key = self.fixed.current.as_ref()?;
            return self.fixed.programs.get(key)?.as_ref().ok();
        }
        Some(self.objects.programs.get(&cur)?.linked.as_ref()?.current())
    }

    /// [`Context::current_executable`], mutable.
    pub(crate) fn current_executable_mut(&mut self) -> Option<&mut Executable> {
        if self.arb_active() {
            return self.arb.current_executable_mut();
        }
        let cur = self.objects.current;
        if cur == 0 {
            let key = self.fixed.current.as_ref()?;
            return self.fixed.programs.get_mut(key)?.as_mut().ok();
        }
        Some(
            self.objects
                .programs
                .get_mut(&cur)?
                .linked
                .as_mut()?
                .current_mut(),
        )
    }

    /// The build log of program 0's fixed-function program for `key` if building it failed
    /// (a generator or front-end bug; applications never cause one); `None` if it was built
    /// or never needed.
    pub fn fixed_function_log(&self, key: &FixedKey) -> Option<&str> {
        match self.fixed.programs.get(key)? {
            Err(log) => Some(log),
            Ok(_) => None,
        }
    }
}

/// The pipeline choices of a draw that depend on both the program and GL state, as the
/// rasterizer needs them (GL 2.1 sections 2.15.5, 2.12, 3.4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrawConfig {
    /// Back-facing primitives take the back colours: two-sided lighting for a generated
    /// vertex stage, `GL_VERTEX_PROGRAM_TWO_SIDE` for an application's vertex shader.
    pub back_colors: bool,
    /// The point size comes from the vertex stage's `gl_PointSize` (a generated stage writes
    /// it when distance attenuation is on; an application's shader under
    /// `GL_VERTEX_PROGRAM_POINT_SIZE`); otherwise from `glPointSize`.
    pub shader_point_size: bool,
    /// The enabled user clip planes, in eye coordinates, tested against `gl_ClipVertex`.
    pub clip_planes:
        [Option<[f32; 4]>; tessera_glsl::uniform_state::limits::MAX_CLIP_PLANES as usize],
}

impl Context {
    /// Whether the current program's vertex stage is generated (program 0 without an
    /// enabled ARB vertex program, or a program without a vertex shader).
    pub fn vertex_stage_is_fixed_function(&self) -> bool {
        if self.arb_vertex_active() {
            return false;
        }
        let cur = self.objects.current;
        match self
            .objects
            .programs
            .get(&cur)
            .and_then(|p| p.linked.as_ref())
        {
            Some(l) => l.missing.vertex,
            None => true,
        }
    }

    /// The draw configuration for the current program and state.
    pub fn draw_config(&self) -> DrawConfig {
        let fixed = self.vertex_stage_is_fixed_function();
        let t = &self.transform;
        DrawConfig {
            back_colors: if fixed {
                self.lighting.enabled && self.lighting.two_side
            } else {
                self.raster.program_two_side
            },
            shader_point_size: if fixed {
                self.raster.point.attenuated()
            } else {
                self.raster.program_point_size
            },
            clip_planes: std::array::from_fn(|i| t.clip_enabled[i].then_some(t.clip_planes[i])),
        }
    }

    /// The texture sampler `sampler` of `stage` of `exe` reads: the object bound, for the
    /// sampler's dimensionality, to the texture unit its uniform holds. The caller treats an
    /// incomplete object ([`crate::texture::object::TextureObject::is_complete`]) as (0, 0, 0, 1).
    pub fn sampler_texture(
        &self,
        exe: &Executable,
        stage: tessera_glsl::Stage,
        sampler: u32,
    ) -> Option<&crate::texture::object::TextureObject> {
        self.sampler_binding(exe, stage, sampler).map(|(_, t)| t)
    }

    /// [`Context::sampler_texture`] with the texture unit it is bound to.
    pub(crate) fn sampler_binding(
        &self,
        exe: &Executable,
        stage: tessera_glsl::Stage,
        sampler: u32,
    ) -> Option<(usize, &crate::texture::object::TextureObject)> {
        use crate::texture::object::TexTarget;
        use tessera_glsl::ir::TexDim;
        let p = &exe.program;
        let module = match stage {
            tessera_glsl::Stage::Vertex => &p.vertex,
            tessera_glsl::Stage::Fragment => &p.fragment,
        };
        let s = module.samplers.get(sampler as usize)?;
        let e = p.uniforms.get(s.unit_entry as usize)?;
        let unit = exe
            .uniform_block()
            .get((e.offset + s.element * e.components) as usize)?
            .to_bits();
        let target = match s.dim {
            TexDim::D1 => TexTarget::D1,
            TexDim::D2 => TexTarget::D2,
            TexDim::D3 => TexTarget::D3,
            TexDim::Cube => TexTarget::Cube,
            TexDim::Rect => TexTarget::Rect,
        };
        Some((unit as usize, self.textures.bound(unit as usize, target)))
    }
}
