//! Program reports (`tessera check --report`, `tessera run --report`): what a linked program
//! uses and what the JIT makes of it.
//!
//! For each program (an [`Input`]: a set of `.vert`/`.frag` files, a `.shader_test`'s shader
//! sections, or a scene's `[program]`): the packed uniform block (user uniforms and the GL state fields the
//! program reads; the linker keeps only what is read, so this is the state a scene really
//! uses), the varyings that survive the link, the attributes, the built-in inputs and
//! outputs, the samplers, whether the early depth test applies (decided by
//! [`tessera_raster::early_fragment_tests`], the rasterizer's own function), and per precision
//! tier the CLIF instructions per fragment and per vertex, the prologue, the derived block and
//! the compile time.
//!
//! Shaders are compiled and linked as the engine does it (`tessera_glsl::compile` per shader
//! object, `tessera_glsl::link` with the program's `glBindAttribLocation` calls), and compiled
//! with a JIT of default options, the one a context makes for itself (`tessera run --report`
//! uses the run's JIT instead). A program missing a stage is refused: the engine generates the
//! fixed-function stage at draw time from GL state, which a report made without a context
//! cannot know. The same compile and link, with a fixed-function stand-in for a missing
//! stage ([`link_with_stand_in`]), is what front-end-only checks of piglit's files use.

use std::fmt::Write as _;

use serde::Serialize;
use tessera_glsl::ir::{
    Block, FragInput, FuncId, Module, Op, ScalarType, Stmt, TexDim, UniformSource,
};
use tessera_glsl::program::GlType;
use tessera_glsl::{fixed_function_stand_in, LinkOptions, Program, Stage};
use tessera_jit::{Jit, Precision};

use crate::exec::{shader_strings, ATTRIB_BINDINGS};
use crate::shader_test::{self, ShaderTest};

/// One shader object: its stage, where it came from, and its `glShaderSource` strings.
#[derive(Clone, Debug)]
pub struct ShaderSource {
    /// The stage.
    pub stage: Stage,
    /// The file (and section line) it came from, for error messages.
    pub origin: String,
    /// The source strings.
    pub strings: Vec<String>,
}

/// A program to report on.
#[derive(Clone, Debug)]
pub struct Input {
    /// How the report names it (file names).
    pub name: String,
    /// Its shader objects.
    pub shaders: Vec<ShaderSource>,
    /// `glBindAttribLocation` calls made before linking.
    pub bindings: Vec<(String, u32)>,
}

impl Input {
    /// The program of a parsed `.shader_test`, with the source strings and attribute bindings
    /// shader_runner uses (`tessera run` executes it the same way).
    pub fn from_shader_test(name: &str, test: &ShaderTest) -> Result<Input, String> {
        if test.shaders.is_empty() {
            return Err(format!("{name}: no shader sections"));
        }
        let mut shaders = Vec::new();
        for s in &test.shaders {
            let stage = match s.stage {
                shader_test::Stage::Vertex => Stage::Vertex,
                shader_test::Stage::Fragment => Stage::Fragment,
            };
            shaders.push(ShaderSource {
                stage,
                origin: format!("{name}:{}", s.line),
                strings: shader_strings(test, s).map_err(|e| format!("{name}: {e}"))?,
            });
        }
        Ok(Input {
            name: name.to_string(),
            shaders,
            bindings: ATTRIB_BINDINGS
                .iter()
                .map(|&(n, l)| (n.to_string(), l))
                .collect(),
        })
    }
}

/// One entry of the packed uniform block.
#[derive(Clone, Debug, Serialize)]
pub struct UniformRow {
    /// GL name (`gl_LightSource[0].diffuse`, `lights[].pos`).
    pub name: String,
    /// `user` (`glUniform*`) or `state` (the engine fills it from GL state).
    pub source: &'static str,
    /// Scalar type of its slots.
    pub ty: &'static str,
    /// Slots per element.
    pub components: u32,
    /// Array elements.
    pub array_len: u32,
    /// First word in the block.
    pub offset: u32,
    /// Words it occupies (`components * array_len`).
    pub words: u32,
}

/// One fragment input slot fed by a vertex output.
#[derive(Clone, Debug, Serialize)]
pub struct VaryingRow {
    /// Fragment input slot.
    pub frag_slot: u32,
    /// Its name (`normal.x`, `gl_Color.r`).
    pub name: String,
    /// The vertex output slot feeding it.
    pub vertex_slot: u32,
    /// That output's name (`normal.x`, `gl_FrontColor.r`).
    pub vertex_name: String,
    /// The output for back faces under two-sided colour, if different.
    pub back: Option<String>,
    /// A built-in colour (flat under `GL_FLAT`, clamped).
    pub color: bool,
}

/// An active attribute.
#[derive(Clone, Debug, Serialize)]
pub struct AttributeRow {
    /// GL name.
    pub name: String,
    /// GLSL type.
    pub ty: &'static str,
    /// Generic location, if it has one.
    pub location: Option<u32>,
    /// First vertex input slot.
    pub first_slot: u32,
}

/// A sampler a stage uses.
#[derive(Clone, Debug, Serialize)]
pub struct SamplerRow {
    /// `vertex` or `fragment`.
    pub stage: String,
    /// GL name.
    pub name: String,
    /// `1d`, `2d`, `3d`, `cube`, `rect`.
    pub dim: &'static str,
    /// Depth comparison.
    pub shadow: bool,
}

/// Built-in variables the program uses.
#[derive(Clone, Debug, Serialize)]
pub struct Builtins {
    /// Built-in outputs the vertex stage writes (`gl_Position`, `gl_FrontColor`, ...).
    pub vertex_outputs: Vec<String>,
    /// Intrinsic fragment inputs read (`gl_FragCoord`, `gl_FrontFacing`, `gl_PointCoord`).
    pub fragment_inputs: Vec<String>,
    /// Fragment outputs written (`gl_FragColor`, `gl_FragData[1]`, `gl_FragDepth`).
    pub fragment_outputs: Vec<String>,
}

/// Whether the stencil and depth tests run before shading.
#[derive(Clone, Debug, Serialize)]
pub struct DepthRow {
    /// The fragment stage can discard.
    pub discards: bool,
    /// It writes `gl_FragDepth`.
    pub writes_depth: bool,
    /// The tests run early (with the alpha test off, GL's default; `GL_ALPHA_TEST` makes
    /// them late for any program).
    pub early_depth: bool,
}

/// What the JIT generated for one tier.
#[derive(Clone, Debug, Serialize)]
pub struct TierRow {
    /// The tier.
    pub precision: &'static str,
    /// CLIF instructions of the fragment kernel (8 fragments) and its callees.
    pub fragment_insts: usize,
    /// `fragment_insts / 8`.
    pub insts_per_fragment: f64,
    /// CLIF instructions of the vertex kernel (8 vertices) and its callees.
    pub vertex_insts: usize,
    /// `vertex_insts / 8`.
    pub insts_per_vertex: f64,
    /// CLIF instructions of the per-draw prologues.
    pub prologue_insts: usize,
    /// Words of the derived block the prologues fill.
    pub derived_words: usize,
    /// Time to build and compile the kernels, in milliseconds.
    pub compile_ms: f64,
}

/// The report on one program.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// The program's files.
    pub program: String,
    /// Size of the uniform block in words.
    pub uniform_block_words: u32,
    /// Its entries, by offset.
    pub uniforms: Vec<UniformRow>,
    /// Active attributes.
    pub attributes: Vec<AttributeRow>,
    /// Fragment inputs fed by vertex outputs, per slot.
    pub varyings: Vec<VaryingRow>,
    /// User varyings the linked vertex stage still writes (the linker drops those no
    /// fragment input reads).
    pub vertex_varyings: Vec<String>,
    /// Built-ins.
    pub builtins: Builtins,
    /// Samplers.
    pub samplers: Vec<SamplerRow>,
    /// Early depth.
    pub depth: DepthRow,
    /// Per tier.
    pub tiers: Vec<TierRow>,
    /// Whether draws of this program can be culled before vertex shading
    /// (`tessera_glsl::affine`): the proved map, or why not.
    pub culling: String,
    /// Whether the `coarse_shading` knob shades this program coarsely
    /// (`tessera_glsl::coarse`, `tessera_engine::draw::coarse_pays`), on what condition,
    /// or why not.
    pub coarse_shading: String,
    /// What the `fast_math` knob changes in this program.
    pub fast_math: String,
    /// Which of this program's lookups the `fixed_filter` knob can take, on what condition.
    pub fixed_filter: String,
    /// When the `integer_color` knob applies to this program's draws.
    pub integer_color: String,
}

fn scalar_name(t: ScalarType) -> &'static str {
    match t {
        ScalarType::Float => "float",
        ScalarType::Int => "int",
        ScalarType::Bool => "bool",
    }
}

/// The GLSL spelling of a GL type.
fn glsl_type(t: GlType) -> &'static str {
    use GlType::*;
    match t {
        Float => "float",
        FloatVec2 => "vec2",
        FloatVec3 => "vec3",
        FloatVec4 => "vec4",
        Int => "int",
        IntVec2 => "ivec2",
        IntVec3 => "ivec3",
        IntVec4 => "ivec4",
        Bool => "bool",
        BoolVec2 => "bvec2",
        BoolVec3 => "bvec3",
        BoolVec4 => "bvec4",
        FloatMat2 => "mat2",
        FloatMat3 => "mat3",
        FloatMat4 => "mat4",
        FloatMat2x3 => "mat2x3",
        FloatMat2x4 => "mat2x4",
        FloatMat3x2 => "mat3x2",
        FloatMat3x4 => "mat3x4",
        FloatMat4x2 => "mat4x2",
        FloatMat4x3 => "mat4x3",
        Sampler1D => "sampler1D",
        Sampler2D => "sampler2D",
        Sampler3D => "sampler3D",
        SamplerCube => "samplerCube",
        Sampler1DShadow => "sampler1DShadow",
        Sampler2DShadow => "sampler2DShadow",
        Sampler2DRect => "sampler2DRect",
        Sampler2DRectShadow => "sampler2DRectShadow",
    }
}

fn dim_name(d: TexDim) -> &'static str {
    match d {
        TexDim::D1 => "1d",
        TexDim::D2 => "2d",
        TexDim::D3 => "3d",
        TexDim::Cube => "cube",
        TexDim::Rect => "rect",
    }
}

/// `gl_TexCoord[0].s` -> `gl_TexCoord[0]`: the variable of a flat slot name.
fn base_name(slot: &str) -> &str {
    match slot.rfind('.') {
        // A `.` inside brackets or before one belongs to a struct path, not a component.
        Some(i) if !slot[i..].contains(']') => &slot[..i],
        _ => slot,
    }
}

/// Names in `names` order with duplicates removed.
fn unique<'a>(names: impl Iterator<Item = &'a str>) -> Vec<String> {
    let mut v: Vec<String> = Vec::new();
    for n in names {
        if !v.iter().any(|x| x == n) {
            v.push(n.to_string());
        }
    }
    v
}

/// The intrinsic fragment inputs the statements of `block` read.
fn frag_inputs(module: &Module, block: &Block, f: FuncId, seen: &mut [bool; 3]) {
    for st in &block.0 {
        match st {
            Stmt::Inst(v) => {
                if let Op::FragInput(i) = &module.functions[f].inst(*v).op {
                    let k = match i {
                        FragInput::FragCoord(_) => 0,
                        FragInput::FrontFacing => 1,
                        FragInput::PointCoord(_) => 2,
                    };
                    seen[k] = true;
                }
            }
            Stmt::If { then_, else_, .. } => {
                frag_inputs(module, then_, f, seen);
                frag_inputs(module, else_, f, seen);
            }
            Stmt::Loop { body, continuing } => {
                frag_inputs(module, body, f, seen);
                frag_inputs(module, continuing, f, seen);
            }
            _ => {}
        }
    }
}

/// Compiles and links `input` as the engine would. Both stages are needed: the engine
/// generates a missing stage from GL state at draw time, which a report made without a
/// context cannot know.
pub fn link(input: &Input) -> Result<Program, String> {
    link_program(input, false)
}

/// [`link`], with [`tessera_glsl::fixed_function_stand_in`] for a missing stage, marked as generated: what
/// a front-end-only check of a `.shader_test` needs.
pub fn link_with_stand_in(input: &Input) -> Result<Program, String> {
    link_program(input, true)
}

fn link_program(input: &Input, stand_in: bool) -> Result<Program, String> {
    let mut compiled = Vec::new();
    for s in &input.shaders {
        let strs: Vec<&str> = s.strings.iter().map(String::as_str).collect();
        let shader = tessera_glsl::compile(s.stage, &strs);
        if !shader.ok {
            return Err(format!(
                "{}: {} shader failed to compile:\n{}",
                s.origin,
                s.stage,
                shader.info_log.trim_end()
            ));
        }
        compiled.push(shader);
    }
    let mut generated = None;
    for stage in [Stage::Vertex, Stage::Fragment] {
        if !input.shaders.iter().any(|s| s.stage == stage) {
            if !stand_in {
                return Err(format!(
                    "{}: no {} shader: the report needs both stages (the engine generates a \
                     fixed-function stage at draw time from GL state)",
                    input.name, stage
                ));
            }
            compiled.push(tessera_glsl::compile(
                stage,
                &[fixed_function_stand_in(stage)],
            ));
            generated = Some(stage);
        }
    }
    let refs: Vec<&tessera_glsl::Shader> = compiled.iter().collect();
    let options = LinkOptions {
        attrib_bindings: input.bindings.clone(),
        generated_stage: generated,
        ..LinkOptions::default()
    };
    tessera_glsl::link(&refs, &options)
        .map_err(|log| format!("{}: link failed:\n{}", input.name, log.trim_end()))
}

/// Compiles and links the shaders of a `.shader_test` as shader_runner passes them, with
/// [`tessera_glsl::fixed_function_stand_in`] for a missing stage: the front-end-only check of a test.
pub fn link_shader_test(name: &str, test: &ShaderTest) -> Result<Program, String> {
    link_with_stand_in(&Input::from_shader_test(name, test)?)
}

/// Links `input` and compiles it for each of `tiers` with `jit`.
pub fn build(input: &Input, tiers: &[Precision], jit: &Jit) -> Result<Report, String> {
    let p = link(input)?;
    let mut uniforms: Vec<UniformRow> = p
        .uniforms
        .iter()
        .map(|e| UniformRow {
            name: e.name.clone(),
            source: match e.source {
                UniformSource::User => "user",
                UniformSource::State(_) => "state",
            },
            ty: scalar_name(e.ty),
            components: e.components,
            array_len: e.array_len,
            offset: e.offset,
            words: e.components * e.array_len,
        })
        .collect();
    uniforms.sort_by_key(|u| u.offset);
    let attributes = p
        .attributes
        .iter()
        .map(|a| AttributeRow {
            name: a.name.clone(),
            ty: glsl_type(a.ty),
            location: a.location,
            first_slot: a.first_slot,
        })
        .collect();
    let out_name = |slot: u32| {
        p.vertex
            .outputs
            .get(slot as usize)
            .map_or_else(|| format!("slot {slot}"), |o| o.name.clone())
    };
    let varyings = p
        .varyings
        .iter()
        .map(|v| VaryingRow {
            frag_slot: v.frag_slot,
            name: p
                .fragment
                .inputs
                .get(v.frag_slot as usize)
                .map_or_else(|| format!("slot {}", v.frag_slot), |i| i.name.clone()),
            vertex_slot: v.front,
            vertex_name: out_name(v.front),
            back: v.back.map(out_name),
            color: v.is_color,
        })
        .collect();
    let vertex_varyings = unique(
        p.vertex
            .outputs
            .iter()
            .map(|o| base_name(&o.name))
            .filter(|n| !n.starts_with("gl_")),
    );
    let mut seen = [false; 3];
    for (f, func) in p.fragment.functions.entries() {
        frag_inputs(&p.fragment, &func.body, f, &mut seen);
    }
    let builtins = Builtins {
        vertex_outputs: unique(
            p.vertex
                .outputs
                .iter()
                .map(|o| base_name(&o.name))
                .filter(|n| n.starts_with("gl_")),
        ),
        fragment_inputs: ["gl_FragCoord", "gl_FrontFacing", "gl_PointCoord"]
            .iter()
            .zip(seen)
            .filter(|(_, s)| *s)
            .map(|(n, _)| n.to_string())
            .collect(),
        fragment_outputs: unique(p.fragment.outputs.iter().map(|o| base_name(&o.name))),
    };
    let samplers = [&p.vertex, &p.fragment]
        .iter()
        .flat_map(|m| {
            m.samplers.iter().map(|s| SamplerRow {
                stage: m.stage.to_string(),
                name: s.name.clone(),
                dim: dim_name(s.dim),
                shadow: s.shadow,
            })
        })
        .collect();
    let writes_depth = p.frag_depth_slot.is_some();
    let depth = DepthRow {
        discards: p.discards,
        writes_depth,
        early_depth: tessera_raster::early_fragment_tests(p.discards, writes_depth, false),
    };
    let mut rows = Vec::new();
    for &t in tiers {
        let c = jit
            .compile_with(&p, t)
            .map_err(|e| format!("{}: JIT ({t}): {e}", input.name))?;
        let s = c.stats();
        rows.push(TierRow {
            precision: t.name(),
            fragment_insts: s.fragment_insts,
            insts_per_fragment: s.fragment_insts as f64 / 8.0,
            vertex_insts: s.vertex_insts,
            insts_per_vertex: s.vertex_insts as f64 / 8.0,
            prologue_insts: s.prologue_insts,
            derived_words: s.derived_words,
            compile_ms: s.compile_time.as_secs_f64() * 1e3,
        });
    }
    let coarse_shading = coarse_shading(&p, &rows);
    Ok(Report {
        program: input.name.clone(),
        uniform_block_words: p.block_words,
        uniforms,
        attributes,
        varyings,
        vertex_varyings,
        builtins,
        samplers,
        depth,
        tiers: rows,
        culling: culling(&p),
        coarse_shading,
        fast_math: fast_math(&p),
        fixed_filter: fixed_filter(&p),
        integer_color: integer_color(&p),
    })
}

/// What [`Report::fast_math`] says about `p`: its transcendental operations, which the knob
/// computes with lower-degree fits, and its multiply-adds, which it contracts.
fn fast_math(p: &Program) -> String {
    use tessera_glsl::ir::{BinOp, Op, UnOp};
    let (mut transcendental, mut multiply_adds) = (0usize, 0usize);
    for m in [&p.vertex, &p.fragment] {
        for f in &m.functions {
            for inst in &f.insts {
                match &inst.op {
                    Op::Unary(
                        UnOp::Exp
                        | UnOp::Log
                        | UnOp::Exp2
                        | UnOp::Log2
                        | UnOp::Sin
                        | UnOp::Cos
                        | UnOp::Tan
                        | UnOp::Asin
                        | UnOp::Acos
                        | UnOp::Atan
                        | UnOp::InverseSqrt,
                        _,
                    )
                    | Op::Binary(BinOp::Pow | BinOp::Atan2, _, _) => transcendental += 1,
                    Op::Binary(BinOp::FAdd | BinOp::FSub, a, b)
                        if [a, b]
                            .iter()
                            .any(|&&v| matches!(f.inst(v).op, Op::Binary(BinOp::FMul, _, _))) =>
                    {
                        multiply_adds += 1
                    }
                    _ => {}
                }
            }
        }
    }
    match (transcendental, multiply_adds) {
        (0, 0) => "no (no transcendental operation or multiply-add)".into(),
        (t, m) => format!(
            "yes ({t} transcendental operations on lower-degree fits, up to {m} multiply-adds \
             contracted into fma)"
        ),
    }
}

/// What [`Report::fixed_filter`] says about `p`: the knob takes the lookups of 2D colour
/// samplers (`tessera_jit::sample`'s fixed-point path), decided per draw by the texture.
fn fixed_filter(p: &Program) -> String {
    use tessera_glsl::ir::TexDim;
    let names: Vec<&str> = [&p.vertex, &p.fragment]
        .iter()
        .flat_map(|m| &m.samplers)
        .filter(|s| s.dim == TexDim::D2 && !s.shadow)
        .map(|s| s.name.as_str())
        .collect();
    if names.is_empty() {
        return "no (no 2D colour texture lookups)".into();
    }
    format!(
        "yes for {} where the bound texture is complete, 8 bits per channel, at most 32768 \
         texels a side, wrapped with REPEAT, CLAMP_TO_EDGE or MIRRORED_REPEAT, and not \
         NEAREST for both filters",
        names.join(", ")
    )
}

/// What [`Report::integer_color`] says about `p`: the knob is decided per draw by the
/// framebuffer and the fragment state; the program only has to leave depth alone.
fn integer_color(p: &Program) -> String {
    if p.frag_depth_slot.is_some() {
        return "no (the program writes gl_FragDepth, which takes the per-lane path)".into();
    }
    "yes for draws into RGBA8 colour buffers with 24-bit or no depth, no stencil test, alpha \
     test, logic op or colour mask, blending off or on (every GL 2.0 equation and factor)"
        .into()
}

/// What [`Report::coarse_shading`] says about `p`, whose kernels are `rows`.
fn coarse_shading(p: &Program, rows: &[TierRow]) -> String {
    let e = match tessera_glsl::coarse::coarse_shading(p) {
        Ok(e) => e,
        Err(why) => return format!("no ({why})"),
    };
    // The draft tier's kernel is the one the knob meets by default.
    let insts = rows
        .iter()
        .find(|r| r.precision == Precision::Draft.name())
        .or(rows.last())
        .map_or(0, |r| r.fragment_insts);
    if !tessera_engine::draw::coarse_pays(insts, !p.fragment.samplers.is_empty()) {
        return format!(
            "no (a kernel of {:.1} CLIF instructions per fragment without texture lookups \
             saves no more than the coarse path costs; the engine needs {})",
            insts as f64 / 8.0,
            tessera_engine::draw::COARSE_MIN_FRAGMENT_INSTS / 8
        );
    }
    let names: Vec<String> = e
        .lod_samplers
        .iter()
        .filter_map(|&s| p.fragment.samplers.get(s as usize))
        .map(|s| s.name.clone())
        .collect();
    if names.is_empty() {
        "yes".to_string()
    } else {
        format!(
            "yes where the textures of {} (implicit-LOD lookups) have no mipmaps and equal \
             min and mag filters",
            names.join(", ")
        )
    }
}

/// What [`Report::culling`] says about `p`.
fn culling(p: &Program) -> String {
    let a = tessera_glsl::affine::vertex_affinity(p);
    match (&a.position, &a.clip_vertex) {
        (Err(why), _) => format!("no ({why})"),
        (Ok(m), clip) => {
            let name = p
                .attributes
                .get(m.attribute)
                .map_or("?", |a| a.name.as_str());
            let planes = match clip {
                None | Some(Ok(_)) => "",
                Some(Err(_)) => "; gl_ClipVertex is not affine, so user clip planes are not used",
            };
            format!("yes (gl_Position = M * {name} + c, M from uniforms{planes})")
        }
    }
}

fn list(v: &[String]) -> String {
    if v.is_empty() {
        "-".into()
    } else {
        v.join(", ")
    }
}

/// Consecutive varying slots of one variable fed from consecutive slots of one output, as
/// one line: `0-2  normal.xyz <- vertex 4-6 normal.xyz`.
fn varying_lines(rows: &[VaryingRow]) -> Vec<String> {
    let mut groups: Vec<Vec<&VaryingRow>> = Vec::new();
    for r in rows {
        let joins = groups.last().and_then(|g| g.last()).is_some_and(|l| {
            base_name(&l.name) == base_name(&r.name)
                && base_name(&l.vertex_name) == base_name(&r.vertex_name)
                && l.frag_slot + 1 == r.frag_slot
                && l.vertex_slot + 1 == r.vertex_slot
                && l.back.is_some() == r.back.is_some()
        });
        match groups.last_mut() {
            Some(g) if joins => g.push(r),
            _ => groups.push(vec![r]),
        }
    }
    let comps = |g: &[&VaryingRow], name: fn(&VaryingRow) -> &str| {
        let base = base_name(name(g[0]));
        let c: String = g
            .iter()
            .filter_map(|r| name(r).get(base.len() + 1..))
            .collect();
        if c.is_empty() {
            base.to_string()
        } else {
            format!("{base}.{c}")
        }
    };
    let span = |a: u32, b: u32| {
        if a == b {
            a.to_string()
        } else {
            format!("{a}-{b}")
        }
    };
    groups
        .iter()
        .map(|g| {
            let (first, last) = (g[0], g[g.len() - 1]);
            let mut s = format!(
                "{:<7} {} <- vertex {} {}",
                span(first.frag_slot, last.frag_slot),
                comps(g, |r| &r.name),
                span(first.vertex_slot, last.vertex_slot),
                comps(g, |r| &r.vertex_name)
            );
            if let Some(b) = &first.back {
                let _ = write!(s, " (back faces: {})", base_name(b));
            }
            s
        })
        .collect()
}

/// The report as text.
pub fn text(r: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "program {}", r.program);
    let _ = writeln!(
        s,
        "  uniform block: {} words, {} entries (word, words, source, name, type)",
        r.uniform_block_words,
        r.uniforms.len()
    );
    for u in &r.uniforms {
        let ty = match (u.components, u.array_len) {
            (1, 1) => u.ty.to_string(),
            (c, 1) => format!("{} x{c}", u.ty),
            (c, n) => format!("{} x{c} [{n}]", u.ty),
        };
        let _ = writeln!(
            s,
            "    {:>5} {:>4}  {:<5}  {:<40} {ty}",
            u.offset, u.words, u.source, u.name
        );
    }
    let attrs: Vec<String> = r
        .attributes
        .iter()
        .map(|a| match a.location {
            Some(l) => format!("{} ({}, location {l})", a.name, a.ty),
            None => format!("{} ({})", a.name, a.ty),
        })
        .collect();
    let _ = writeln!(s, "  attributes: {}", list(&attrs));
    let _ = writeln!(s, "  culling before vertex shading: {}", r.culling);
    let _ = writeln!(s, "  knobs:");
    let _ = writeln!(s, "    fast_math: {}", r.fast_math);
    let _ = writeln!(s, "    fixed_filter: {}", r.fixed_filter);
    let _ = writeln!(s, "    integer_color: {}", r.integer_color);
    let _ = writeln!(s, "    coarse_shading: {}", r.coarse_shading);
    let _ = writeln!(
        s,
        "  varyings: {} fragment input slots (fragment slots <- vertex output slots)",
        r.varyings.len()
    );
    for l in varying_lines(&r.varyings) {
        let _ = writeln!(s, "    {l}");
    }
    let _ = writeln!(
        s,
        "    user varyings the vertex kernel writes: {}",
        list(&r.vertex_varyings)
    );
    let b = &r.builtins;
    let _ = writeln!(
        s,
        "  built-ins: vertex writes {}; fragment reads {}; fragment writes {}",
        list(&b.vertex_outputs),
        list(&b.fragment_inputs),
        list(&b.fragment_outputs)
    );
    let samplers: Vec<String> = r
        .samplers
        .iter()
        .map(|x| {
            format!(
                "{} {} ({}{})",
                x.stage,
                x.name,
                x.dim,
                if x.shadow { ", shadow" } else { "" }
            )
        })
        .collect();
    let _ = writeln!(s, "  samplers: {}", list(&samplers));
    let d = &r.depth;
    let why = match (d.discards, d.writes_depth) {
        (false, false) => "neither discards nor writes gl_FragDepth".to_string(),
        (true, false) => "can discard".to_string(),
        (false, true) => "writes gl_FragDepth".to_string(),
        (true, true) => "can discard and writes gl_FragDepth".to_string(),
    };
    let _ = writeln!(
        s,
        "  early depth test: {} (the fragment stage {why}; GL_ALPHA_TEST would make it late)",
        if d.early_depth { "yes" } else { "no" }
    );
    let _ = write!(s, "  {:<26}", "JIT tier");
    for t in &r.tiers {
        let _ = write!(s, " {:>10}", t.precision);
    }
    s.push('\n');
    let mut row = |label: &str, f: &dyn Fn(&TierRow) -> String| {
        let _ = write!(s, "    {label:<24}");
        for t in &r.tiers {
            let _ = write!(s, " {:>10}", f(t));
        }
        s.push('\n');
    };
    row("CLIF insts / fragment", &|t| {
        format!("{:.1}", t.insts_per_fragment)
    });
    row("CLIF insts / vertex", &|t| {
        format!("{:.1}", t.insts_per_vertex)
    });
    row("prologue insts", &|t| t.prologue_insts.to_string());
    row("derived words", &|t| t.derived_words.to_string());
    row("compile ms", &|t| format!("{:.2}", t.compile_ms));
    s
}
