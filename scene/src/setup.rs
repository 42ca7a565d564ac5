//! Setting a scene's state on an engine context, the way a GLUT program of the tutorial does.

use std::time::{Duration, Instant};

use tessera_engine::gl::{self, GLenum, GLint, GLuint};
use tessera_engine::{Context, Pixels, Pointer};
use tessera_glsl::program::GlType;

use super::format::{
    Animated, Capability, ColorControl, CompareFunc, EnvMode, Face, Filter, LightMatrix,
    ShadeModel, UniformValue, Winding, Wrap,
};
use super::math::model_matrix;
use super::texture::{self, Rgba8};
use super::{Scene, SceneError, SceneErrorKind};
use crate::mesh::{self, Mesh};

/// A scene whose state is set on a context, ready to draw.
#[derive(Debug)]
pub struct Prepared {
    /// The program object (0 for fixed function).
    pub program: GLuint,
    /// Wall time of compiling the shaders and linking the program (0 for fixed function).
    pub build_time: Duration,
    /// The element buffer holding [`Prepared::indices`] (bound), for a scene set up with
    /// [`Scene::setup_in_buffers`].
    pub element_buffer: Option<GLuint>,
    /// The triangle indices (`GL_TRIANGLES`, `GL_UNSIGNED_INT`).
    pub indices: Vec<u32>,
    /// Number of vertices of the mesh.
    pub vertex_count: usize,
    /// Things worth telling the user that are not errors (uniforms the program does not have).
    pub warnings: Vec<String>,
    animated: Vec<(GLint, Animated)>,
}

impl Prepared {
    /// Number of triangles drawn per frame.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Sets the animated uniforms to their values at `frame` (`start + frame * per_frame`).
    /// The program must be current (it is after [`Scene::setup`]).
    pub fn set_frame(&self, ctx: &mut Context, frame: u64) {
        for &(loc, a) in &self.animated {
            ctx.uniform_1f(loc, (a.start + frame as f64 * a.per_frame) as f32);
        }
    }
}

fn capability(c: Capability) -> GLenum {
    match c {
        Capability::DepthTest => gl::DEPTH_TEST,
        Capability::CullFace => gl::CULL_FACE,
        Capability::Lighting => gl::LIGHTING,
        Capability::Normalize => gl::NORMALIZE,
        Capability::RescaleNormal => gl::RESCALE_NORMAL,
        Capability::ColorMaterial => gl::COLOR_MATERIAL,
        Capability::Blend => gl::BLEND,
        Capability::Dither => gl::DITHER,
        Capability::ColorSum => gl::COLOR_SUM,
        Capability::Fog => gl::FOG,
        Capability::VertexProgramTwoSide => gl::VERTEX_PROGRAM_TWO_SIDE,
    }
}

fn face(f: Face) -> GLenum {
    match f {
        Face::Front => gl::FRONT,
        Face::Back => gl::BACK,
        Face::FrontAndBack => gl::FRONT_AND_BACK,
    }
}

fn compare(f: CompareFunc) -> GLenum {
    match f {
        CompareFunc::Never => gl::NEVER,
        CompareFunc::Less => gl::LESS,
        CompareFunc::Equal => gl::EQUAL,
        CompareFunc::Lequal => gl::LEQUAL,
        CompareFunc::Greater => gl::GREATER,
        CompareFunc::Notequal => gl::NOTEQUAL,
        CompareFunc::Gequal => gl::GEQUAL,
        CompareFunc::Always => gl::ALWAYS,
    }
}

fn filter(f: Filter) -> GLenum {
    match f {
        Filter::Nearest => gl::NEAREST,
        Filter::Linear => gl::LINEAR,
        Filter::NearestMipmapNearest => gl::NEAREST_MIPMAP_NEAREST,
        Filter::LinearMipmapNearest => gl::LINEAR_MIPMAP_NEAREST,
        Filter::NearestMipmapLinear => gl::NEAREST_MIPMAP_LINEAR,
        Filter::LinearMipmapLinear => gl::LINEAR_MIPMAP_LINEAR,
    }
}

fn wrap(w: Wrap) -> GLenum {
    match w {
        Wrap::Repeat => gl::REPEAT,
        Wrap::Clamp => gl::CLAMP,
        Wrap::ClampToEdge => gl::CLAMP_TO_EDGE,
        Wrap::ClampToBorder => gl::CLAMP_TO_BORDER,
        Wrap::MirroredRepeat => gl::MIRRORED_REPEAT,
    }
}

fn env_mode(e: EnvMode) -> GLenum {
    match e {
        EnvMode::Modulate => gl::MODULATE,
        EnvMode::Replace => gl::REPLACE,
        EnvMode::Decal => gl::DECAL,
        EnvMode::Blend => gl::BLEND,
        EnvMode::Add => gl::ADD,
    }
}

impl Scene {
    /// Sets this scene up on `ctx` for a `width x height` viewport: mesh arrays, textures,
    /// program and uniforms, and all GL state, in the order of a GLUT program (see the module
    /// docs of [`crate`] and `docs/scenes.md`). Frame 0's animated uniform values are set.
    pub fn setup(
        &self,
        ctx: &mut Context,
        width: u32,
        height: u32,
    ) -> Result<Prepared, SceneError> {
        self.setup_with(ctx, width, height, false)
    }

    /// [`Scene::setup`] with the mesh in buffer objects: one `GL_ARRAY_BUFFER` per attribute
    /// and the indices in the bound `GL_ELEMENT_ARRAY_BUFFER` ([`Prepared::element_buffer`]),
    /// so draws read them with `Pointer::Offset(0)`, as an application that keeps a static
    /// mesh on the GL side does (and as culling before vertex shading requires).
    pub fn setup_in_buffers(
        &self,
        ctx: &mut Context,
        width: u32,
        height: u32,
    ) -> Result<Prepared, SceneError> {
        self.setup_with(ctx, width, height, true)
    }

    fn setup_with(
        &self,
        ctx: &mut Context,
        width: u32,
        height: u32,
        buffers: bool,
    ) -> Result<Prepared, SceneError> {
        // Clear any error a previous user of the context left, so failures below are ours.
        while ctx.get_error().is_some() {}
        let mesh = self.build_mesh()?;
        let images = self.texture_images()?;
        self.set_raster_state(ctx, width, height)?;
        self.set_transforms_and_lights(ctx, width, height)?;
        self.set_materials(ctx)?;
        self.upload_textures(ctx, &images)?;
        let element_buffer = if buffers {
            Some(self.set_buffer_arrays(ctx, &mesh)?)
        } else {
            self.set_arrays(ctx, &mesh)?;
            None
        };
        let (program, build_time) = self.build_program(ctx)?;
        let mut prepared = Prepared {
            program,
            build_time,
            element_buffer,
            indices: mesh.indices.clone(),
            vertex_count: mesh.vertex_count(),
            warnings: Vec::new(),
            animated: Vec::new(),
        };
        self.set_uniforms(ctx, &mut prepared)?;
        prepared.set_frame(ctx, 0);
        self.check(ctx, "glUniform1f (animated uniform)")?;
        Ok(prepared)
    }

    /// Returns the pending GL error, if any, as a [`SceneError`] blaming `call`.
    fn check(&self, ctx: &mut Context, call: &'static str) -> Result<(), SceneError> {
        match ctx.get_error() {
            None => Ok(()),
            Some(e) => Err(self.error(SceneErrorKind::Gl {
                call,
                error: format!("{e:?}"),
            })),
        }
    }

    fn texture_images(&self) -> Result<Vec<Rgba8>, SceneError> {
        self.file
            .texture
            .iter()
            .enumerate()
            .map(|(i, t)| {
                if let Some(c) = &t.image.checkerboard {
                    Ok(texture::checkerboard(c))
                } else if let Some(r) = &t.image.rings {
                    Ok(texture::rings(r))
                } else {
                    let rel = t.image.png.as_deref().unwrap_or_default();
                    let file = self.resolve(rel);
                    texture::load_png(&file).map_err(|message| {
                        self.error(SceneErrorKind::Referenced {
                            key: format!("texture[{i}].image.png"),
                            file: file.clone(),
                            message,
                        })
                    })
                }
            })
            .collect()
    }

    fn set_raster_state(
        &self,
        ctx: &mut Context,
        width: u32,
        height: u32,
    ) -> Result<(), SceneError> {
        let st = &self.file.state;
        // GL's initial dither state is on; a GLUT program that wants exact colours turns it
        // off, and Tessera does not dither anyway: the scene's list decides what is queried.
        ctx.disable(gl::DITHER);
        for &c in &st.enable {
            ctx.enable(capability(c));
        }
        for &c in &st.disable {
            ctx.disable(capability(c));
        }
        ctx.depth_func(compare(st.depth_func));
        ctx.cull_face(face(st.cull_face));
        ctx.front_face(match st.front_face {
            Winding::Ccw => gl::CCW,
            Winding::Cw => gl::CW,
        });
        ctx.shade_model(match st.shade_model {
            ShadeModel::Smooth => gl::SMOOTH,
            ShadeModel::Flat => gl::FLAT,
        });
        let c = self.file.clear_color;
        ctx.clear_color(c[0], c[1], c[2], c[3]);
        ctx.clear_depth(self.file.clear_depth);
        // `validate` bounds both sides by MAX_SIZE, far below i32::MAX.
        ctx.viewport(0, 0, width as i32, height as i32);
        self.check(ctx, "raster state (glEnable, glDepthFunc, glViewport, ...)")
    }

    fn set_transforms_and_lights(
        &self,
        ctx: &mut Context,
        width: u32,
        height: u32,
    ) -> Result<(), SceneError> {
        let cam = &self.file.camera;
        ctx.matrix_mode(gl::PROJECTION);
        ctx.load_identity();
        if let Some(p) = cam.perspective {
            ctx.glu_perspective(p.fovy, f64::from(width) / f64::from(height), p.near, p.far);
        } else if let Some(o) = cam.ortho {
            ctx.ortho(o.left, o.right, o.bottom, o.top, o.near, o.far);
        }
        ctx.matrix_mode(gl::MODELVIEW);
        ctx.load_identity();
        self.set_lights(ctx, LightMatrix::Identity)?;
        if let Some(l) = cam.look_at {
            ctx.glu_look_at(
                l.eye[0],
                l.eye[1],
                l.eye[2],
                l.center[0],
                l.center[1],
                l.center[2],
                l.up[0],
                l.up[1],
                l.up[2],
            );
        }
        self.set_lights(ctx, LightMatrix::View)?;
        // The model's calls are multiplied on as one exact f64 product (glMultMatrixd), as
        // the llvmpipe reference renderer does: its probes show that product to the bit,
        // where GL's own glRotatef would round after each call.
        if !self.file.model.transforms.is_empty() {
            ctx.mult_matrix_d(&model_matrix(&self.file.model.transforms));
        }
        self.set_lights(ctx, LightMatrix::Model)?;
        if let Some(t) = self.file.mesh.teapot {
            // glutSolidTeapot's own transform and its glEnable(GL_NORMALIZE).
            ctx.mult_matrix_d(&mesh::teapot_transform(t.size));
            ctx.enable(gl::NORMALIZE);
        }
        self.check(ctx, "transforms (gluPerspective, gluLookAt, glMultMatrixd)")
    }

    /// Specifies the lights whose `matrix` is `which`, under the current model-view.
    fn set_lights(&self, ctx: &mut Context, which: LightMatrix) -> Result<(), SceneError> {
        for l in self.file.light.iter().filter(|l| l.matrix == which) {
            let id = gl::LIGHT0 + l.index;
            for (pname, v) in [
                (gl::POSITION, l.position),
                (gl::AMBIENT, l.ambient),
                (gl::DIFFUSE, l.diffuse),
                (gl::SPECULAR, l.specular),
            ] {
                if let Some(v) = v {
                    ctx.light_fv(id, pname, &v);
                }
            }
            if let Some(d) = l.spot_direction {
                ctx.light_fv(id, gl::SPOT_DIRECTION, &d);
            }
            for (pname, v) in [
                (gl::SPOT_CUTOFF, l.spot_cutoff),
                (gl::SPOT_EXPONENT, l.spot_exponent),
                (gl::CONSTANT_ATTENUATION, l.constant_attenuation),
                (gl::LINEAR_ATTENUATION, l.linear_attenuation),
                (gl::QUADRATIC_ATTENUATION, l.quadratic_attenuation),
            ] {
                if let Some(v) = v {
                    ctx.light_f(id, pname, v);
                }
            }
            if l.enabled {
                ctx.enable(id);
            }
        }
        self.check(ctx, "glLight")
    }

    fn set_materials(&self, ctx: &mut Context) -> Result<(), SceneError> {
        let lm = &self.file.light_model;
        if let Some(a) = lm.ambient {
            ctx.light_model_fv(gl::LIGHT_MODEL_AMBIENT, &a);
        }
        if let Some(v) = lm.local_viewer {
            ctx.light_model_i(gl::LIGHT_MODEL_LOCAL_VIEWER, v as GLint);
        }
        if let Some(v) = lm.two_side {
            ctx.light_model_i(gl::LIGHT_MODEL_TWO_SIDE, v as GLint);
        }
        if let Some(c) = lm.color_control {
            let v = match c {
                ColorControl::SingleColor => gl::SINGLE_COLOR,
                ColorControl::SeparateSpecularColor => gl::SEPARATE_SPECULAR_COLOR,
            };
            ctx.light_model_i(gl::LIGHT_MODEL_COLOR_CONTROL, v as GLint);
        }
        self.check(ctx, "glLightModel")?;
        for m in &self.file.material {
            let f = face(m.face);
            for (pname, v) in [
                (gl::AMBIENT, m.ambient),
                (gl::DIFFUSE, m.diffuse),
                (gl::SPECULAR, m.specular),
                (gl::EMISSION, m.emission),
            ] {
                if let Some(v) = v {
                    ctx.material_fv(f, pname, &v);
                }
            }
            if let Some(s) = m.shininess {
                ctx.material_f(f, gl::SHININESS, s);
            }
        }
        let c = self.file.state.color;
        ctx.color_4f(c[0], c[1], c[2], c[3]);
        self.check(ctx, "glMaterial / glColor4f")
    }

    fn upload_textures(&self, ctx: &mut Context, images: &[Rgba8]) -> Result<(), SceneError> {
        ctx.pixel_store_i(gl::UNPACK_ALIGNMENT, 1);
        for (t, img) in self.file.texture.iter().zip(images) {
            ctx.active_texture(gl::TEXTURE0 + t.unit);
            let names = ctx.gen_textures(1);
            let Some(&name) = names.first() else {
                return self.check(ctx, "glGenTextures");
            };
            ctx.bind_texture(gl::TEXTURE_2D, name);
            // MAX_TEXTURE_SIZE bounds both sides far below i32::MAX.
            ctx.tex_image_2d(
                gl::TEXTURE_2D,
                0,
                gl::RGBA8 as GLint,
                img.width as i32,
                img.height as i32,
                0,
                gl::RGBA,
                gl::UNSIGNED_BYTE,
                Pixels::U8(&img.data),
            );
            self.check(ctx, "glTexImage2D")?;
            ctx.tex_parameter_i(
                gl::TEXTURE_2D,
                gl::TEXTURE_MIN_FILTER,
                filter(t.min_filter) as GLint,
            );
            ctx.tex_parameter_i(
                gl::TEXTURE_2D,
                gl::TEXTURE_MAG_FILTER,
                filter(t.mag_filter) as GLint,
            );
            ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_WRAP_S, wrap(t.wrap_s) as GLint);
            ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_WRAP_T, wrap(t.wrap_t) as GLint);
            if !matches!(t.min_filter, Filter::Nearest | Filter::Linear) {
                // A mipmapped filter needs the levels for the texture to be complete.
                ctx.generate_mipmap(gl::TEXTURE_2D);
            }
            ctx.tex_env_i(
                gl::TEXTURE_ENV,
                gl::TEXTURE_ENV_MODE,
                env_mode(t.env_mode) as GLint,
            );
            if t.enabled {
                ctx.enable(gl::TEXTURE_2D);
            }
            self.check(ctx, "glTexParameter / glTexEnv")?;
        }
        ctx.active_texture(gl::TEXTURE0);
        self.check(ctx, "glActiveTexture")
    }

    fn set_arrays(&self, ctx: &mut Context, mesh: &Mesh) -> Result<(), SceneError> {
        ctx.vertex_pointer(
            3,
            gl::FLOAT,
            0,
            Pointer::floats(mesh.positions.as_flattened()),
        );
        ctx.normal_pointer(gl::FLOAT, 0, Pointer::floats(mesh.normals.as_flattened()));
        ctx.client_active_texture(gl::TEXTURE0);
        ctx.tex_coord_pointer(
            2,
            gl::FLOAT,
            0,
            Pointer::floats(mesh.texcoords.as_flattened()),
        );
        ctx.color_pointer(4, gl::FLOAT, 0, Pointer::floats(mesh.colors.as_flattened()));
        ctx.enable_client_state(gl::VERTEX_ARRAY);
        ctx.enable_client_state(gl::NORMAL_ARRAY);
        ctx.enable_client_state(gl::TEXTURE_COORD_ARRAY);
        if self.file.state.color_array {
            ctx.enable_client_state(gl::COLOR_ARRAY);
        }
        self.check(ctx, "vertex arrays (glVertexPointer, ...)")
    }

    /// The mesh's arrays and indices in buffer objects; returns the element buffer (bound).
    fn set_buffer_arrays(&self, ctx: &mut Context, mesh: &Mesh) -> Result<GLuint, SceneError> {
        let names = ctx.gen_buffers(5);
        let upload = |ctx: &mut Context, target, name, bytes: &[u8]| {
            ctx.bind_buffer(target, name);
            ctx.buffer_data(target, bytes.len() as isize, Some(bytes), gl::STATIC_DRAW);
        };
        let floats = |v: &[f32]| v.iter().flat_map(|f| f.to_ne_bytes()).collect::<Vec<u8>>();
        let (Some(&p), Some(&n), Some(&t), Some(&c), Some(&e)) = (
            names.first(),
            names.get(1),
            names.get(2),
            names.get(3),
            names.get(4),
        ) else {
            return self.check(ctx, "glGenBuffers").map(|()| 0);
        };
        upload(
            ctx,
            gl::ARRAY_BUFFER,
            p,
            &floats(mesh.positions.as_flattened()),
        );
        ctx.vertex_pointer(3, gl::FLOAT, 0, Pointer::Offset(0));
        upload(
            ctx,
            gl::ARRAY_BUFFER,
            n,
            &floats(mesh.normals.as_flattened()),
        );
        ctx.normal_pointer(gl::FLOAT, 0, Pointer::Offset(0));
        upload(
            ctx,
            gl::ARRAY_BUFFER,
            t,
            &floats(mesh.texcoords.as_flattened()),
        );
        ctx.client_active_texture(gl::TEXTURE0);
        ctx.tex_coord_pointer(2, gl::FLOAT, 0, Pointer::Offset(0));
        upload(
            ctx,
            gl::ARRAY_BUFFER,
            c,
            &floats(mesh.colors.as_flattened()),
        );
        ctx.color_pointer(4, gl::FLOAT, 0, Pointer::Offset(0));
        ctx.bind_buffer(gl::ARRAY_BUFFER, 0);
        let indices: Vec<u8> = mesh.indices.iter().flat_map(|i| i.to_ne_bytes()).collect();
        upload(ctx, gl::ELEMENT_ARRAY_BUFFER, e, &indices);
        ctx.enable_client_state(gl::VERTEX_ARRAY);
        ctx.enable_client_state(gl::NORMAL_ARRAY);
        ctx.enable_client_state(gl::TEXTURE_COORD_ARRAY);
        if self.file.state.color_array {
            ctx.enable_client_state(gl::COLOR_ARRAY);
        }
        self.check(ctx, "buffer objects (glBufferData, glVertexPointer, ...)")?;
        Ok(e)
    }

    /// Compiles and links the program (timed), or selects fixed function.
    fn build_program(&self, ctx: &mut Context) -> Result<(GLuint, Duration), SceneError> {
        let Some(p) = &self.file.program else {
            ctx.use_program(0);
            return Ok((0, Duration::ZERO));
        };
        let mut sources = Vec::new();
        for (key, ty, file) in [
            ("program.vertex", gl::VERTEX_SHADER, &p.vertex),
            ("program.fragment", gl::FRAGMENT_SHADER, &p.fragment),
        ] {
            if let Some(rel) = file {
                let path = self.resolve(rel);
                let text = std::fs::read_to_string(&path).map_err(|e| {
                    self.error(SceneErrorKind::Referenced {
                        key: key.into(),
                        file: path.clone(),
                        message: e.to_string(),
                    })
                })?;
                sources.push((ty, path, text));
            }
        }
        let start = Instant::now();
        let program = ctx.create_program();
        for (ty, path, text) in &sources {
            let shader = ctx.create_shader(*ty);
            ctx.shader_source(shader, &[text]);
            ctx.compile_shader(shader);
            if ctx.get_shader_iv(shader, gl::COMPILE_STATUS) != Some(1) {
                let log = ctx.get_shader_info_log(shader);
                return Err(self.error(SceneErrorKind::Program {
                    what: path.display().to_string(),
                    log,
                }));
            }
            ctx.attach_shader(program, shader);
            ctx.delete_shader(shader);
        }
        ctx.link_program(program);
        if ctx.get_program_iv(program, gl::LINK_STATUS) != Some(1) {
            let files: Vec<String> = sources.iter().map(|s| s.1.display().to_string()).collect();
            return Err(self.error(SceneErrorKind::Program {
                what: format!("linking {}", files.join(" + ")),
                log: ctx.get_program_info_log(program),
            }));
        }
        let build_time = start.elapsed();
        ctx.use_program(program);
        self.check(
            ctx,
            "glCreateShader / glCompileShader / glLinkProgram / glUseProgram",
        )?;
        Ok((program, build_time))
    }

    fn set_uniforms(&self, ctx: &mut Context, prepared: &mut Prepared) -> Result<(), SceneError> {
        let program = prepared.program;
        if program == 0 {
            if let Some(name) = self.file.uniforms.keys().next() {
                return Err(self.error(SceneErrorKind::Invalid {
                    key: format!("uniforms.{name}"),
                    message: "the scene has no [program] to set it on".into(),
                }));
            }
            return Ok(());
        }
        let count = ctx
            .get_program_iv(program, gl::ACTIVE_UNIFORMS)
            .unwrap_or(0);
        let active: Vec<_> = (0..count.max(0) as GLuint)
            .filter_map(|i| ctx.get_active_uniform(program, i))
            .collect();
        for (name, value) in &self.file.uniforms {
            let key = format!("uniforms.{name}");
            let invalid = |message: String| {
                self.error(SceneErrorKind::Invalid {
                    key: key.clone(),
                    message,
                })
            };
            let Some(info) = active
                .iter()
                .find(|u| u.name == *name || u.name == format!("{name}[0]"))
            else {
                prepared.warnings.push(format!(
                    "{}: uniform `{name}` is not an active uniform of the program; not set",
                    self.path.display()
                ));
                continue;
            };
            let loc = ctx.get_uniform_location(program, name);
            let (values, animated) = match value {
                UniformValue::Number(x) => (vec![*x], None),
                UniformValue::List(l) => (l.clone(), None),
                UniformValue::Animated(a) => (vec![a.start], Some(*a)),
            };
            let ty = info.ty;
            if animated.is_some() && ty != GlType::Float as u32 {
                return Err(invalid("only `float` uniforms can be animated".to_string()));
            }
            set_typed_uniform(ctx, loc, ty, info.size, &values).map_err(invalid)?;
            self.check(ctx, "glUniform")?;
            if let Some(a) = animated {
                prepared.animated.push((loc, a));
            }
        }
        Ok(())
    }
}

/// Sets uniform `loc` of GL type `ty` (array size `size`) from `values`, checking the count and,
/// for integer types, that the values are integers.
fn set_typed_uniform(
    ctx: &mut Context,
    loc: GLint,
    ty: GLenum,
    size: GLint,
    values: &[f64],
) -> Result<(), String> {
    use GlType as T;
    let is = |t: T| ty == t as u32;
    let (per, int) = if is(T::Float) {
        (1, false)
    } else if is(T::FloatVec2) {
        (2, false)
    } else if is(T::FloatVec3) {
        (3, false)
    } else if is(T::FloatVec4) || is(T::FloatMat2) {
        (4, false)
    } else if is(T::FloatMat3) {
        (9, false)
    } else if is(T::FloatMat4) {
        (16, false)
    } else if is(T::Int) || is(T::Bool) || is_sampler(ty) {
        (1, true)
    } else if is(T::IntVec2) || is(T::BoolVec2) {
        (2, true)
    } else if is(T::IntVec3) || is(T::BoolVec3) {
        (3, true)
    } else if is(T::IntVec4) || is(T::BoolVec4) {
        (4, true)
    } else {
        return Err(format!(
            "uniforms of GL type 0x{ty:04X} (non-square matrices) cannot be set from a scene"
        ));
    };
    let n = values.len();
    let max = per * size.max(1) as usize;
    if !n.is_multiple_of(per) || n == 0 || n > max {
        return Err(format!(
            "has {n} values; the uniform takes {per} per element, at most {max}"
        ));
    }
    let elements = (n / per) as i32;
    if int {
        if values
            .iter()
            .any(|v| v.fract() != 0.0 || v.abs() > f64::from(i32::MAX))
        {
            return Err(
                "the uniform is an integer, bool or sampler: values must be integers".into(),
            );
        }
        let v: Vec<i32> = values.iter().map(|&x| x as i32).collect();
        match per {
            1 => ctx.uniform_1iv(loc, elements, &v),
            2 => ctx.uniform_2iv(loc, elements, &v),
            3 => ctx.uniform_3iv(loc, elements, &v),
            _ => ctx.uniform_4iv(loc, elements, &v),
        }
    } else {
        let v: Vec<f32> = values.iter().map(|&x| x as f32).collect();
        if is(T::FloatMat2) {
            ctx.uniform_matrix_2fv(loc, elements, false, &v);
        } else if is(T::FloatMat3) {
            ctx.uniform_matrix_3fv(loc, elements, false, &v);
        } else if is(T::FloatMat4) {
            ctx.uniform_matrix_4fv(loc, elements, false, &v);
        } else {
            match per {
                1 => ctx.uniform_1fv(loc, elements, &v),
                2 => ctx.uniform_2fv(loc, elements, &v),
                3 => ctx.uniform_3fv(loc, elements, &v),
                _ => ctx.uniform_4fv(loc, elements, &v),
            }
        }
    }
    Ok(())
}

fn is_sampler(ty: GLenum) -> bool {
    use GlType as T;
    [
        T::Sampler1D,
        T::Sampler2D,
        T::Sampler3D,
        T::SamplerCube,
        T::Sampler1DShadow,
        T::Sampler2DShadow,
        T::Sampler2DRect,
        T::Sampler2DRectShadow,
    ]
    .iter()
    .any(|&t| t as u32 == ty)
}
