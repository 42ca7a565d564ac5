//! The attribute stacks (GL 2.1 section 6.1.14): `glPushAttrib`/`glPopAttrib` and
//! `glPushClientAttrib`/`glPopClientAttrib`.
//!
//! A push saves, for each group its mask names, one value of that group's type (`save`
//! below); a pop restores them (`restore`) and marks the uniform groups the restored state
//! feeds as changed (`Context::bump`), so derived built-in uniforms are repacked (the
//! fixed-function program key is recomputed from the state at every draw anyway). Each
//! attribute group is one struct with its own `save`/`restore` pair, so a group gains a field
//! by editing its struct alone.
//!
//! What each group saves (the attribute column of the GL 2.1 state tables 6.5-6.36, for the
//! state this engine has):
//! - `GL_CURRENT_BIT`: every current attribute (colour, secondary colour, normal, texture
//!   coordinates of all sets, fog coordinate, generic attributes), `GL_CURRENT_INDEX`, and
//!   the current raster position with its validity, distance, colours and texture
//!   coordinates, and the edge flag.
//! - `GL_POINT_BIT`: size, smooth and sprite enables, size range, fade threshold,
//!   attenuation, sprite origin, `GL_COORD_REPLACE` of every unit.
//! - `GL_LINE_BIT`: width, smooth and stipple enables, stipple pattern and repeat.
//! - `GL_POLYGON_BIT`: cull enable and face, front face, polygon modes, smooth and stipple
//!   enables, offset factor, units and the three offset enables.
//! - `GL_POLYGON_STIPPLE_BIT`: the stipple pattern.
//! - `GL_PIXEL_MODE_BIT`: `glPixelTransfer` state and `glPixelZoom` (the pixel maps are
//!   not in the group, as in Mesa; there is no read buffer state).
//! - `GL_ACCUM_BUFFER_BIT`: the accumulation clear value.
//! - `GL_LIST_BIT`: the list base.
//! - `GL_EVAL_BIT`: the map enables, `GL_AUTO_NORMAL` and both grids (not the maps).
//! - `GL_LIGHTING_BIT`: lighting enable, every light's parameters and enable, the light
//!   model, both materials, colour-material enable, face and mode, shade model, the vertex
//!   colour clamp.
//! - `GL_FOG_BIT`: all fog state including its enable, and `GL_COLOR_SUM`.
//! - `GL_DEPTH_BUFFER_BIT`: test enable, function, write mask, clear value.
//! - `GL_STENCIL_BUFFER_BIT`: test enable, both faces' function, reference, masks and
//!   operations, clear value.
//! - `GL_VIEWPORT_BIT`: viewport and depth range.
//! - `GL_TRANSFORM_BIT`: matrix mode, clip-plane equations and enables, `GL_NORMALIZE`,
//!   `GL_RESCALE_NORMAL`.
//! - `GL_ENABLE_BIT`: every capability of [`ENABLE_CAPS`] and each unit's texture-target and
//!   coordinate-generation enables, the vertex and fragment colour clamps.
//! - `GL_COLOR_BUFFER_BIT`: alpha test (enable, function, reference), blending (enable,
//!   factors, equations, colour), dither, logic op (enable, mode), index logic op, index
//!   and colour write masks, clear colour and index, the fragment and read colour clamps.
//!   Not yet: the draw buffer.
//! - `GL_HINT_BIT`: every hint.
//! - `GL_TEXTURE_BIT`: the active unit, each unit's bindings of all targets, target and
//!   coordinate-generation enables, environment, coordinate generation and LOD bias, and the
//!   sampler state of every bound object (the images are not state of the group).
//! - `GL_SCISSOR_BIT`: test enable and box.
//! - `GL_MULTISAMPLE_BIT`: `GL_MULTISAMPLE`, `GL_SAMPLE_ALPHA_TO_COVERAGE`,
//!   `GL_SAMPLE_ALPHA_TO_ONE`, `GL_SAMPLE_COVERAGE`, the sample coverage value and invert.
//! - client `GL_CLIENT_PIXEL_STORE_BIT`: pack and unpack pixel storage, and the pixel pack
//!   and unpack buffer bindings (their attribute group in `ARB_pixel_buffer_object`'s state
//!   table, and Mesa's).
//! - client `GL_CLIENT_VERTEX_ARRAY_BIT`: every array's enable, size, type, normalisation,
//!   stride and pointer (with its buffer), the index and edge-flag arrays, the client-active
//!   texture, and the array and element-array buffer bindings.
//!
//! Buffer and texture names restored by a pop that were deleted in between are restored as
//! 0 (and arrays that pointed into a deleted buffer as unset), as the deletion would have
//! done to bound state.

use crate::attribs::{ArraySource, Arrays, Current};
use crate::color_clamp::ClampMode;
use crate::color_ops::{ColorOps, LogicOp};
use crate::context::Context;
use crate::error::GlError;
use crate::fixed_state::fog::Fog;
use crate::fixed_state::lighting::Lighting;
use crate::fixed_state::raster::{
    BlendEquation, BlendFactor, CompareFunc, Face, FrontFace, HintMode, Hints, PointState,
    PolygonMode, ShadeModel, StencilFace,
};
use crate::fixed_state::Group;
use crate::gl::{self, GLbitfield, GLenum, GLuint};
use crate::lists::compiled;
use crate::matrix::MatrixMode;
use crate::pixel::raster_pos::RasterPos;
use crate::pixel::transfer::Transfer;
use crate::texture::env::FixedUnit;
use crate::texture::object::TexTarget;
use crate::texture::params::SamplerParams;
use crate::texture::PixelStore;
use tessera_glsl::uniform_state::limits::{MAX_CLIP_PLANES, MAX_LIGHTS};

/// `GL_MAX_ATTRIB_STACK_DEPTH`.
pub const MAX_ATTRIB_STACK_DEPTH: usize = 16;
/// `GL_MAX_CLIENT_ATTRIB_STACK_DEPTH`.
pub const MAX_CLIENT_ATTRIB_STACK_DEPTH: usize = 16;

/// The server capabilities `GL_ENABLE_BIT` saves (besides the per-unit texture enables).
pub const ENABLE_CAPS: &[GLenum] = &[
    gl::ALPHA_TEST,
    gl::BLEND,
    gl::COLOR_LOGIC_OP,
    gl::INDEX_LOGIC_OP,
    gl::COLOR_MATERIAL,
    gl::COLOR_SUM,
    gl::CULL_FACE,
    gl::DEPTH_TEST,
    gl::DITHER,
    gl::FOG,
    gl::LIGHTING,
    gl::LINE_SMOOTH,
    gl::LINE_STIPPLE,
    gl::MULTISAMPLE,
    gl::SAMPLE_ALPHA_TO_ONE,
    gl::SAMPLE_COVERAGE,
    gl::NORMALIZE,
    gl::POINT_SMOOTH,
    gl::POINT_SPRITE,
    gl::POLYGON_OFFSET_POINT,
    gl::POLYGON_OFFSET_LINE,
    gl::POLYGON_OFFSET_FILL,
    gl::POLYGON_SMOOTH,
    gl::POLYGON_STIPPLE,
    gl::RESCALE_NORMAL,
    gl::SAMPLE_ALPHA_TO_COVERAGE,
    gl::SCISSOR_TEST,
    gl::STENCIL_TEST,
    gl::VERTEX_PROGRAM_POINT_SIZE,
    gl::VERTEX_PROGRAM_TWO_SIDE,
    gl::VERTEX_PROGRAM_ARB,
    gl::FRAGMENT_PROGRAM_ARB,
    gl::AUTO_NORMAL,
    gl::MAP1_COLOR_4,
    gl::MAP1_INDEX,
    gl::MAP1_NORMAL,
    gl::MAP1_TEXTURE_COORD_1,
    gl::MAP1_TEXTURE_COORD_2,
    gl::MAP1_TEXTURE_COORD_3,
    gl::MAP1_TEXTURE_COORD_4,
    gl::MAP1_VERTEX_3,
    gl::MAP1_VERTEX_4,
    gl::MAP2_COLOR_4,
    gl::MAP2_INDEX,
    gl::MAP2_NORMAL,
    gl::MAP2_TEXTURE_COORD_1,
    gl::MAP2_TEXTURE_COORD_2,
    gl::MAP2_TEXTURE_COORD_3,
    gl::MAP2_TEXTURE_COORD_4,
    gl::MAP2_VERTEX_3,
    gl::MAP2_VERTEX_4,
];

/// Both stacks of a context.
#[derive(Debug, Default)]
pub(crate) struct AttribStacks {
    server: Vec<Vec<Saved>>,
    client: Vec<Vec<SavedClient>>,
}

/// One saved server attribute group.
#[derive(Debug)]
enum Saved {
    Current(Box<CurrentGroup>),
    Point(Box<PointGroup>),
    Line(LineGroup),
    Polygon(PolygonGroup),
    Lighting(Box<LightingGroup>),
    Fog(Box<FogGroup>),
    Depth(DepthGroup),
    Stencil(StencilGroup),
    Viewport(ViewportGroup),
    Transform(TransformGroup),
    Enable(Box<EnableGroup>),
    ColorBuffer(Box<ColorBufferGroup>),
    Hint(HintGroup),
    Texture(Box<TextureGroup>),
    Scissor(ScissorGroup),
    Multisample(MultisampleGroup),
    List(GLuint),
    PixelMode(Box<(Transfer, [f32; 2])>),
    PolygonStipple(Box<[u32; 32]>),
    Accum([f32; 4]),
    Eval(Box<crate::eval::EvalGroup>),
}

/// One saved client attribute group.
#[derive(Debug)]
enum SavedClient {
    /// The pixel store modes and the pack and unpack buffer bindings.
    PixelStore(PixelStore, [GLuint; 2]),
    VertexArray(Box<VertexArrayGroup>),
}

#[derive(Debug)]
struct CurrentGroup {
    current: Current,
    index: f32,
    raster: RasterPos,
}

impl CurrentGroup {
    fn save(c: &Context) -> Self {
        Self {
            current: c.current.clone(),
            index: c.color_ops.current_index,
            raster: c.pixel.raster.clone(),
        }
    }

    fn restore(self, c: &mut Context) {
        c.current = self.current;
        c.color_ops.current_index = self.index;
        c.pixel.raster = self.raster;
        // The tracked material follows the current colour (section 2.14.3).
        c.sync_color_material();
    }
}

#[derive(Debug)]
struct PointGroup {
    point: PointState,
    coord_replace: Vec<bool>,
}

impl PointGroup {
    fn save(c: &Context) -> Self {
        Self {
            point: c.raster.point,
            coord_replace: c.textures.fixed.iter().map(|u| u.coord_replace).collect(),
        }
    }

    fn restore(self, c: &mut Context) {
        c.raster.point = self.point;
        for (u, r) in c.textures.fixed.iter_mut().zip(self.coord_replace) {
            u.coord_replace = r;
        }
        c.bump(Group::Point);
        c.bump(Group::TexEnv);
    }
}

#[derive(Debug)]
struct LineGroup {
    width: f32,
    smooth: bool,
    stipple: bool,
    repeat: i32,
    pattern: u16,
}

impl LineGroup {
    fn save(c: &Context) -> Self {
        let r = &c.raster;
        Self {
            width: r.line_width,
            smooth: r.line_smooth,
            stipple: r.line_stipple,
            repeat: r.line_stipple_repeat,
            pattern: r.line_stipple_pattern,
        }
    }

    fn restore(self, c: &mut Context) {
        let r = &mut c.raster;
        r.line_width = self.width;
        r.line_smooth = self.smooth;
        r.line_stipple = self.stipple;
        r.line_stipple_repeat = self.repeat;
        r.line_stipple_pattern = self.pattern;
    }
}

#[derive(Debug)]
struct PolygonGroup {
    cull: bool,
    cull_face: Face,
    front_face: FrontFace,
    mode: [PolygonMode; 2],
    smooth: bool,
    stipple: bool,
    offset_factor: f32,
    offset_units: f32,
    offset_enable: [bool; 3],
}

impl PolygonGroup {
    fn save(c: &Context) -> Self {
        let r = &c.raster;
        Self {
            cull: r.cull,
            cull_face: r.cull_face,
            front_face: r.front_face,
            mode: r.polygon_mode,
            smooth: r.polygon_smooth,
            stipple: r.polygon_stipple,
            offset_factor: r.offset_factor,
            offset_units: r.offset_units,
            offset_enable: r.offset_enable,
        }
    }

    fn restore(self, c: &mut Context) {
        let r = &mut c.raster;
        r.cull = self.cull;
        r.cull_face = self.cull_face;
        r.front_face = self.front_face;
        r.polygon_mode = self.mode;
        r.polygon_smooth = self.smooth;
        r.polygon_stipple = self.stipple;
        r.offset_factor = self.offset_factor;
        r.offset_units = self.offset_units;
        r.offset_enable = self.offset_enable;
    }
}

#[derive(Debug)]
struct LightingGroup {
    /// All of it but `normalize` and `rescale_normal` (transform and enable groups).
    lighting: Lighting,
    shade_model: ShadeModel,
    clamp_vertex: ClampMode,
}

impl LightingGroup {
    fn save(c: &Context) -> Self {
        Self {
            lighting: c.lighting.clone(),
            shade_model: c.raster.shade_model,
            clamp_vertex: c.color_clamp.vertex,
        }
    }

    fn restore(self, c: &mut Context) {
        let (normalize, rescale) = (c.lighting.normalize, c.lighting.rescale_normal);
        c.lighting = self.lighting;
        c.lighting.normalize = normalize;
        c.lighting.rescale_normal = rescale;
        c.raster.shade_model = self.shade_model;
        c.color_clamp.vertex = self.clamp_vertex;
        c.bump(Group::Lights);
        c.bump(Group::Material);
        c.bump(Group::LightModel);
    }
}

#[derive(Debug)]
struct FogGroup {
    fog: Fog,
    /// `GL_COLOR_SUM` is fog state too (`EXT_secondary_color`).
    color_sum: bool,
}

impl FogGroup {
    fn save(c: &Context) -> Self {
        Self {
            fog: c.fog,
            color_sum: c.textures.color_sum,
        }
    }

    fn restore(self, c: &mut Context) {
        c.fog = self.fog;
        c.textures.color_sum = self.color_sum;
        c.bump(Group::Fog);
    }
}

#[derive(Debug)]
struct DepthGroup {
    test: bool,
    func: CompareFunc,
    mask: bool,
    clear: f64,
}

impl DepthGroup {
    fn save(c: &Context) -> Self {
        let r = &c.raster;
        Self {
            test: r.depth_test,
            func: r.depth_func,
            mask: r.depth_mask,
            clear: r.clear_depth,
        }
    }

    fn restore(self, c: &mut Context) {
        let r = &mut c.raster;
        r.depth_test = self.test;
        r.depth_func = self.func;
        r.depth_mask = self.mask;
        r.clear_depth = self.clear;
    }
}

#[derive(Debug)]
struct StencilGroup {
    test: bool,
    faces: [StencilFace; 2],
    clear: i32,
}

impl StencilGroup {
    fn save(c: &Context) -> Self {
        let r = &c.raster;
        Self {
            test: r.stencil_test,
            faces: r.stencil,
            clear: r.clear_stencil,
        }
    }

    fn restore(self, c: &mut Context) {
        let r = &mut c.raster;
        r.stencil_test = self.test;
        r.stencil = self.faces;
        r.clear_stencil = self.clear;
    }
}

#[derive(Debug)]
struct ViewportGroup {
    viewport: [i32; 4],
    depth_range: [f64; 2],
}

impl ViewportGroup {
    fn save(c: &Context) -> Self {
        Self {
            viewport: c.raster.viewport,
            depth_range: c.raster.depth_range,
        }
    }

    fn restore(self, c: &mut Context) {
        c.raster.viewport = self.viewport;
        c.raster.depth_range = self.depth_range;
        c.bump(Group::DepthRange);
    }
}

#[derive(Debug)]
struct TransformGroup {
    mode: MatrixMode,
    planes: [[f32; 4]; MAX_CLIP_PLANES as usize],
    enabled: [bool; MAX_CLIP_PLANES as usize],
    normalize: bool,
    rescale_normal: bool,
}

impl TransformGroup {
    fn save(c: &Context) -> Self {
        Self {
            mode: c.transform.mode,
            planes: c.transform.clip_planes,
            enabled: c.transform.clip_enabled,
            normalize: c.lighting.normalize,
            rescale_normal: c.lighting.rescale_normal,
        }
    }

    fn restore(self, c: &mut Context) {
        c.transform.mode = self.mode;
        c.transform.clip_planes = self.planes;
        c.transform.clip_enabled = self.enabled;
        c.lighting.normalize = self.normalize;
        c.lighting.rescale_normal = self.rescale_normal;
        c.bump(Group::ClipPlanes);
    }
}

#[derive(Debug)]
struct EnableGroup {
    caps: Vec<bool>,
    lights: [bool; MAX_LIGHTS as usize],
    clip_planes: [bool; MAX_CLIP_PLANES as usize],
    /// Per fixed-function unit: target enables, then S, T, R, Q generation.
    units: Vec<([bool; 5], [bool; 4])>,
    /// The vertex and fragment colour clamps.
    clamps: (ClampMode, ClampMode),
}

impl EnableGroup {
    fn save(c: &Context) -> Self {
        Self {
            caps: ENABLE_CAPS
                .iter()
                .map(|&cap| c.capability(cap).unwrap_or(false))
                .collect(),
            lights: std::array::from_fn(|i| c.lighting.lights[i].enabled),
            clip_planes: c.transform.clip_enabled,
            units: c
                .textures
                .fixed
                .iter()
                .map(|u| (u.enabled, u.texgen.map(|g| g.enabled)))
                .collect(),
            clamps: (c.color_clamp.vertex, c.color_clamp.fragment),
        }
    }

    fn restore(self, c: &mut Context) {
        for (&cap, on) in ENABLE_CAPS.iter().zip(self.caps) {
            // Every capability of the list is known to `write_capability`.
            let _ = c.write_capability(cap, on);
        }
        for (l, on) in c.lighting.lights.iter_mut().zip(self.lights) {
            l.enabled = on;
        }
        c.transform.clip_enabled = self.clip_planes;
        (c.color_clamp.vertex, c.color_clamp.fragment) = self.clamps;
        for (u, (targets, gens)) in c.textures.fixed.iter_mut().zip(self.units) {
            u.enabled = targets;
            for (g, on) in u.texgen.iter_mut().zip(gens) {
                g.enabled = on;
            }
        }
        c.bump(Group::Lights);
        c.bump(Group::ClipPlanes);
    }
}

#[derive(Debug)]
struct ColorBufferGroup {
    alpha_test: bool,
    alpha_func: CompareFunc,
    alpha_ref: f32,
    blend: bool,
    blend_src: [BlendFactor; 2],
    blend_dst: [BlendFactor; 2],
    blend_equation: [BlendEquation; 2],
    blend_color: [f32; 4],
    dither: bool,
    color_mask: [bool; 4],
    clear_color: [f32; 4],
    logic_op: bool,
    logic_op_mode: LogicOp,
    index_logic_op: bool,
    index_mask: u32,
    clear_index: f32,
    /// The fragment and read colour clamps.
    clamps: (ClampMode, ClampMode),
}

impl ColorBufferGroup {
    fn save(c: &Context) -> Self {
        let r = &c.raster;
        let o: &ColorOps = &c.color_ops;
        Self {
            alpha_test: r.alpha_test,
            alpha_func: r.alpha_func,
            alpha_ref: r.alpha_ref,
            blend: r.blend,
            blend_src: r.blend_src,
            blend_dst: r.blend_dst,
            blend_equation: r.blend_equation,
            blend_color: r.blend_color,
            dither: r.dither,
            color_mask: r.color_mask,
            clear_color: r.clear_color,
            logic_op: o.logic_op,
            logic_op_mode: o.logic_op_mode,
            index_logic_op: o.index_logic_op,
            index_mask: o.index_mask,
            clear_index: o.clear_index,
            clamps: (c.color_clamp.fragment, c.color_clamp.read),
        }
    }

    fn restore(self, c: &mut Context) {
        let r = &mut c.raster;
        r.alpha_test = self.alpha_test;
        r.alpha_func = self.alpha_func;
        r.alpha_ref = self.alpha_ref;
        r.blend = self.blend;
        r.blend_src = self.blend_src;
        r.blend_dst = self.blend_dst;
        r.blend_equation = self.blend_equation;
        r.blend_color = self.blend_color;
        r.dither = self.dither;
        r.color_mask = self.color_mask;
        r.clear_color = self.clear_color;
        let o = &mut c.color_ops;
        o.logic_op = self.logic_op;
        o.logic_op_mode = self.logic_op_mode;
        o.index_logic_op = self.index_logic_op;
        o.index_mask = self.index_mask;
        o.clear_index = self.clear_index;
        (c.color_clamp.fragment, c.color_clamp.read) = self.clamps;
    }
}

#[derive(Debug)]
struct HintGroup {
    hints: Hints,
    derivative: HintMode,
}

impl HintGroup {
    fn save(c: &Context) -> Self {
        Self {
            hints: c.hints,
            derivative: c.raster.derivative_hint,
        }
    }

    fn restore(self, c: &mut Context) {
        c.hints = self.hints;
        c.raster.derivative_hint = self.derivative;
    }
}

#[derive(Debug)]
struct TextureGroup {
    active: usize,
    bindings: Vec<[GLuint; 5]>,
    units: Vec<FixedUnit>,
    /// `(unit, target, name, sampler state)` of every bound object (default objects
    /// included), each once, with a unit it is bound on.
    objects: Vec<(usize, TexTarget, GLuint, SamplerParams)>,
}

impl TextureGroup {
    fn save(c: &Context) -> Self {
        let t = &c.textures;
        let bindings = t.bindings();
        let mut objects = Vec::new();
        for (unit, names) in bindings.iter().enumerate() {
            for target in TexTarget::ALL {
                let name = names[target.index()];
                if !objects
                    .iter()
                    .any(|&(_, tt, n, _)| n == name && tt == target)
                {
                    objects.push((unit, target, name, t.bound(unit, target).params));
                }
            }
        }
        Self {
            active: t.active_unit(),
            bindings,
            units: t.fixed.clone(),
            objects,
        }
    }

    fn restore(self, c: &mut Context) {
        let t = &mut c.textures;
        // The coordinate replacement of each unit belongs to the point group only: keep
        // its current value (the enables are in both the texture and the enable group).
        for (u, mut saved) in t.fixed.iter_mut().zip(self.units) {
            saved.coord_replace = u.coord_replace;
            *u = saved;
        }
        t.restore_bindings(self.bindings, self.active, &c.share);
        for (unit, target, name, params) in self.objects {
            // Objects deleted in between are gone; their units now bind the default.
            if t.bound_name(unit, target) == name {
                t.set_bound_params(unit, target, params, &c.share);
            }
        }
        c.bump(Group::TexEnv);
        c.bump(Group::TexGen);
    }
}

#[derive(Debug)]
struct ScissorGroup {
    test: bool,
    rect: [i32; 4],
}

impl ScissorGroup {
    fn save(c: &Context) -> Self {
        Self {
            test: c.raster.scissor_test,
            rect: c.raster.scissor,
        }
    }

    fn restore(self, c: &mut Context) {
        c.raster.scissor_test = self.test;
        c.raster.scissor = self.rect;
    }
}

#[derive(Debug)]
struct MultisampleGroup {
    multisample: bool,
    alpha_to_coverage: bool,
    alpha_to_one: bool,
    sample_coverage: bool,
    coverage_value: f32,
    coverage_invert: bool,
}

impl MultisampleGroup {
    fn save(c: &Context) -> Self {
        Self {
            multisample: c.raster.multisample,
            alpha_to_coverage: c.raster.alpha_to_coverage,
            alpha_to_one: c.raster.alpha_to_one,
            sample_coverage: c.raster.sample_coverage,
            coverage_value: c.raster.sample_coverage_value,
            coverage_invert: c.raster.sample_coverage_invert,
        }
    }

    fn restore(self, c: &mut Context) {
        c.raster.multisample = self.multisample;
        c.raster.alpha_to_coverage = self.alpha_to_coverage;
        c.raster.alpha_to_one = self.alpha_to_one;
        c.raster.sample_coverage = self.sample_coverage;
        c.raster.sample_coverage_value = self.coverage_value;
        c.raster.sample_coverage_invert = self.coverage_invert;
    }
}

#[derive(Debug)]
struct VertexArrayGroup {
    arrays: Arrays,
    array_buffer: GLuint,
    element_buffer: GLuint,
}

impl VertexArrayGroup {
    fn save(c: &Context) -> Self {
        Self {
            arrays: c.arrays.clone(),
            array_buffer: c.buffers.array,
            element_buffer: c.buffers.element,
        }
    }

    fn restore(self, c: &mut Context) {
        let live = |name: GLuint| name == 0 || c.is_buffer(name);
        let mut arrays = self.arrays;
        let a = &mut arrays;
        let all = [
            &mut a.vertex,
            &mut a.normal,
            &mut a.color,
            &mut a.secondary_color,
            &mut a.fog_coord,
            &mut a.index,
            &mut a.edge_flag,
        ]
        .into_iter()
        .chain(a.tex_coord.iter_mut())
        .chain(a.generic.iter_mut());
        for spec in all {
            if matches!(spec.source, ArraySource::Buffer { name, .. } if !live(name)) {
                spec.source = ArraySource::Unset;
            }
        }
        let array = if live(self.array_buffer) {
            self.array_buffer
        } else {
            0
        };
        let element = if live(self.element_buffer) {
            self.element_buffer
        } else {
            0
        };
        c.buffers.array = array;
        c.buffers.element = element;
        c.arrays = arrays;
    }
}

impl Context {
    /// `glPushAttrib`: saves the groups `mask` names (see the module documentation for
    /// what each saves). `GL_STACK_OVERFLOW` when [`MAX_ATTRIB_STACK_DEPTH`] entries are
    /// pushed already.
    pub fn push_attrib(&mut self, mask: GLbitfield) {
        compiled!(self, move |c| c.push_attrib(mask));
        if !self.check_outside_begin_end() {
            return;
        }
        if self.attrib_stacks.server.len() >= MAX_ATTRIB_STACK_DEPTH {
            return self.record(GlError::StackOverflow);
        }
        let has = |bit: GLbitfield| mask & bit != 0;
        let mut saved = Vec::new();
        if has(gl::CURRENT_BIT) {
            saved.push(Saved::Current(Box::new(CurrentGroup::save(self))));
        }
        if has(gl::POINT_BIT) {
            saved.push(Saved::Point(Box::new(PointGroup::save(self))));
        }
        if has(gl::LINE_BIT) {
            saved.push(Saved::Line(LineGroup::save(self)));
        }
        if has(gl::POLYGON_BIT) {
            saved.push(Saved::Polygon(PolygonGroup::save(self)));
        }
        if has(gl::LIGHTING_BIT) {
            saved.push(Saved::Lighting(Box::new(LightingGroup::save(self))));
        }
        if has(gl::FOG_BIT) {
            saved.push(Saved::Fog(Box::new(FogGroup::save(self))));
        }
        if has(gl::DEPTH_BUFFER_BIT) {
            saved.push(Saved::Depth(DepthGroup::save(self)));
        }
        if has(gl::STENCIL_BUFFER_BIT) {
            saved.push(Saved::Stencil(StencilGroup::save(self)));
        }
        if has(gl::VIEWPORT_BIT) {
            saved.push(Saved::Viewport(ViewportGroup::save(self)));
        }
        if has(gl::TRANSFORM_BIT) {
            saved.push(Saved::Transform(TransformGroup::save(self)));
        }
        if has(gl::ENABLE_BIT) {
            saved.push(Saved::Enable(Box::new(EnableGroup::save(self))));
        }
        if has(gl::COLOR_BUFFER_BIT) {
            saved.push(Saved::ColorBuffer(Box::new(ColorBufferGroup::save(self))));
        }
        if has(gl::HINT_BIT) {
            saved.push(Saved::Hint(HintGroup::save(self)));
        }
        if has(gl::TEXTURE_BIT) {
            saved.push(Saved::Texture(Box::new(TextureGroup::save(self))));
        }
        if has(gl::SCISSOR_BIT) {
            saved.push(Saved::Scissor(ScissorGroup::save(self)));
        }
        if has(gl::MULTISAMPLE_BIT) {
            saved.push(Saved::Multisample(MultisampleGroup::save(self)));
        }
        if has(gl::LIST_BIT) {
            saved.push(Saved::List(self.lists.base));
        }
        if has(gl::POLYGON_STIPPLE_BIT) {
            let pattern = self.raster.polygon_stipple_pattern;
            saved.push(Saved::PolygonStipple(Box::new(pattern)));
        }
        if has(gl::PIXEL_MODE_BIT) {
            let p = &self.pixel;
            saved.push(Saved::PixelMode(Box::new((p.transfer.clone(), p.zoom))));
        }
        if has(gl::ACCUM_BUFFER_BIT) {
            saved.push(Saved::Accum(self.pixel.accum.clear));
        }
        if has(gl::EVAL_BIT) {
            saved.push(Saved::Eval(Box::new(self.eval.group())));
        }
        self.attrib_stacks.server.push(saved);
    }

    /// `glPopAttrib`: restores the groups of the last push. `GL_STACK_UNDERFLOW` when the
    /// stack is empty.
    pub fn pop_attrib(&mut self) {
        compiled!(self, |c| c.pop_attrib());
        if !self.check_outside_begin_end() {
            return;
        }
        let Some(saved) = self.attrib_stacks.server.pop() else {
            return self.record(GlError::StackUnderflow);
        };
        for group in saved {
            match group {
                Saved::Current(g) => g.restore(self),
                Saved::Point(g) => g.restore(self),
                Saved::Line(g) => g.restore(self),
                Saved::Polygon(g) => g.restore(self),
                Saved::Lighting(g) => g.restore(self),
                Saved::Fog(g) => g.restore(self),
                Saved::Depth(g) => g.restore(self),
                Saved::Stencil(g) => g.restore(self),
                Saved::Viewport(g) => g.restore(self),
                Saved::Transform(g) => g.restore(self),
                Saved::Enable(g) => g.restore(self),
                Saved::ColorBuffer(g) => g.restore(self),
                Saved::Hint(g) => g.restore(self),
                Saved::Texture(g) => g.restore(self),
                Saved::Scissor(g) => g.restore(self),
                Saved::Multisample(g) => g.restore(self),
                Saved::List(base) => self.lists.base = base,
                Saved::PixelMode(g) => (self.pixel.transfer, self.pixel.zoom) = *g,
                Saved::Accum(clear) => self.pixel.accum.clear = clear,
                Saved::PolygonStipple(p) => self.raster.polygon_stipple_pattern = *p,
                Saved::Eval(g) => self.eval.restore_group(&g),
            }
        }
    }

    /// `glPushClientAttrib`: `GL_CLIENT_PIXEL_STORE_BIT`, `GL_CLIENT_VERTEX_ARRAY_BIT`.
    /// `GL_STACK_OVERFLOW` when [`MAX_CLIENT_ATTRIB_STACK_DEPTH`] entries are pushed
    /// already.
    pub fn push_client_attrib(&mut self, mask: GLbitfield) {
        if !self.check_outside_begin_end() {
            return;
        }
        if self.attrib_stacks.client.len() >= MAX_CLIENT_ATTRIB_STACK_DEPTH {
            return self.record(GlError::StackOverflow);
        }
        let mut saved = Vec::new();
        if mask & gl::CLIENT_PIXEL_STORE_BIT != 0 {
            let bindings = [self.buffers.pack, self.buffers.unpack];
            saved.push(SavedClient::PixelStore(self.pixel_store, bindings));
        }
        if mask & gl::CLIENT_VERTEX_ARRAY_BIT != 0 {
            saved.push(SavedClient::VertexArray(Box::new(VertexArrayGroup::save(
                self,
            ))));
        }
        self.attrib_stacks.client.push(saved);
    }

    /// `glPopClientAttrib`. `GL_STACK_UNDERFLOW` when the stack is empty.
    pub fn pop_client_attrib(&mut self) {
        if !self.check_outside_begin_end() {
            return;
        }
        let Some(saved) = self.attrib_stacks.client.pop() else {
            return self.record(GlError::StackUnderflow);
        };
        for group in saved {
            match group {
                SavedClient::PixelStore(p, [pack, unpack]) => {
                    self.pixel_store = p;
                    // A buffer deleted meanwhile is unbound, as for the array bindings.
                    let live = |c: &Context, name: GLuint| if c.is_buffer(name) { name } else { 0 };
                    self.buffers.pack = live(self, pack);
                    self.buffers.unpack = live(self, unpack);
                }
                SavedClient::VertexArray(g) => g.restore(self),
            }
        }
    }

    /// `GL_ATTRIB_STACK_DEPTH` and `GL_CLIENT_ATTRIB_STACK_DEPTH`.
    pub(crate) fn attrib_stack_depths(&self) -> (usize, usize) {
        (
            self.attrib_stacks.server.len(),
            self.attrib_stacks.client.len(),
        )
    }
}
