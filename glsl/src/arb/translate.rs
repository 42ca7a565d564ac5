//! Parsing, checking and GLSL generation of ARB assembly programs in one pass: every
//! declaration becomes a GLSL declaration or an expression for its uses, every instruction
//! one statement (see the module docs of [`super`] for the mapping).

use std::collections::{HashMap, HashSet};
use std::fmt::Write;

use super::lex::{tokens, Tok, Token};
use super::{attrib_name, param_array_name, ArbError, Target, Translation};
use crate::uniform_state::limits::{
    MAX_CLIP_PLANES, MAX_LIGHTS, MAX_TEXTURE_COORDS, MAX_TEXTURE_IMAGE_UNITS, MAX_TEXTURE_UNITS,
};

/// Helper functions for the instructions whose GLSL is more than an expression.
const HELPERS: &str = "\
vec4 arb_lit(vec4 s) {
    float x = max(s.x, 0.0);
    float y = max(s.y, 0.0);
    float w = clamp(s.w, -127.99998, 127.99998);
    float p = y > 0.0 ? exp2(w * log2(y)) : (w == 0.0 ? 1.0 : 0.0);
    return vec4(1.0, x, x > 0.0 ? p : 0.0, 1.0);
}
vec4 arb_dst(vec4 a, vec4 b) {
    return vec4(1.0, a.y * b.y, a.z, b.w);
}
vec4 arb_exp(float s) {
    float f = floor(s);
    return vec4(exp2(f), s - f, exp2(s), 1.0);
}
vec4 arb_log(float s) {
    float a = abs(s);
    float e = floor(log2(a));
    return vec4(e, a / exp2(e), log2(a), 1.0);
}
vec4 arb_cmp(vec4 a, vec4 b, vec4 c) {
    return vec4(a.x < 0.0 ? b.x : c.x, a.y < 0.0 ? b.y : c.y,
                a.z < 0.0 ? b.z : c.z, a.w < 0.0 ? b.w : c.w);
}
vec4 arb_lrp(vec4 a, vec4 b, vec4 c) {
    return a * b + (vec4(1.0) - a) * c;
}
";

/// A program output, kept in a local `vec4` until the end of `main`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Out {
    Position,
    /// Colour: (back face, secondary).
    Color(bool, bool),
    FogCoord,
    PointSize,
    TexCoord(u32),
    FragColor,
    Depth,
}

impl Out {
    /// The GLSL statement storing local `v` into the output.
    fn store(self, v: &str) -> String {
        match self {
            Out::Position => format!("gl_Position = {v};"),
            Out::Color(false, false) => format!("gl_FrontColor = {v};"),
            Out::Color(false, true) => format!("gl_FrontSecondaryColor = {v};"),
            Out::Color(true, false) => format!("gl_BackColor = {v};"),
            Out::Color(true, true) => format!("gl_BackSecondaryColor = {v};"),
            Out::FogCoord => format!("gl_FogFragCoord = {v}.x;"),
            Out::PointSize => format!("gl_PointSize = {v}.x;"),
            Out::TexCoord(n) => format!("gl_TexCoord[{n}] = {v};"),
            Out::FragColor => format!("gl_FragColor = {v};"),
            Out::Depth => format!("gl_FragDepth = {v}.z;"),
        }
    }
}

/// What a declared name stands for.
#[derive(Clone, Debug)]
enum Sym {
    Temp(usize),
    Address(usize),
    /// A single parameter: its expression.
    Param(String),
    /// A parameter array: the local array's index and length.
    ParamArray(usize, u32),
    Attrib(String),
    Output(Out),
}

/// A parsed destination.
struct Dest {
    var: String,
    mask: String,
}

/// The texture target of a texture instruction.
#[derive(Clone, Copy, PartialEq, Eq)]
enum TexTarget {
    D1,
    D2,
    D3,
    Cube,
    Rect,
    Shadow1,
    Shadow2,
    ShadowRect,
}

impl TexTarget {
    fn sampler(self) -> &'static str {
        match self {
            TexTarget::D1 => "sampler1D",
            TexTarget::D2 => "sampler2D",
            TexTarget::D3 => "sampler3D",
            TexTarget::Cube => "samplerCube",
            TexTarget::Rect => "sampler2DRect",
            TexTarget::Shadow1 => "sampler1DShadow",
            TexTarget::Shadow2 => "sampler2DShadow",
            TexTarget::ShadowRect => "sampler2DRectShadow",
        }
    }
}

/// Translates a program string of `target` into GLSL, or the first error.
pub fn translate(target: Target, source: &str) -> Result<Translation, ArbError> {
    let header = target.header();
    if !source.starts_with(header) {
        return Err(ArbError {
            position: 0,
            message: format!("the program does not start with `{header}'"),
        });
    }
    let toks = tokens(&source[header.len()..], header.len());
    let mut p = Parser::new(target, toks);
    p.program()?;
    Ok(p.finish())
}

struct Parser {
    target: Target,
    toks: Vec<Token>,
    i: usize,
    syms: HashMap<String, Sym>,
    temps: usize,
    addresses: usize,
    /// Declared parameter arrays: their element expressions.
    arrays: Vec<Vec<String>>,
    /// Parameter slots used (declared or inline).
    parameters: u32,
    /// Distinct attribute expressions read.
    attribs: HashSet<String>,
    /// Outputs written.
    outputs: Vec<Out>,
    /// Highest `program.env` / `program.local` index + 1.
    env_len: u32,
    local_len: u32,
    /// Generic attributes read (n > 0).
    generic: Vec<u32>,
    /// Texture units sampled, with their target.
    samplers: Vec<(u32, TexTarget)>,
    body: String,
    instructions: u32,
    alu: u32,
    tex: u32,
    indirections: u32,
    /// Temporaries written since the current texture indirection began.
    written_since_tex: HashSet<String>,
    position_invariant: bool,
    fog: Option<&'static str>,
    precision_hint: bool,
    shadow_option: bool,
    pixel_center_integer: bool,
    /// `state.matrix.program[n]` is read.
    program_matrices: bool,
    /// How the vertex position was bound: `vertex.position` (false) or `vertex.attrib[0]`
    /// (true); the two alias, and a program may not bind both (ARB_vertex_program 2.14.3.1).
    position_binding: Option<bool>,
}

type R<T> = Result<T, ArbError>;

impl Parser {
    fn new(target: Target, toks: Vec<Token>) -> Self {
        Self {
            target,
            toks,
            i: 0,
            syms: HashMap::new(),
            temps: 0,
            addresses: 0,
            arrays: Vec::new(),
            parameters: 0,
            attribs: HashSet::new(),
            outputs: Vec::new(),
            env_len: 0,
            local_len: 0,
            generic: Vec::new(),
            samplers: Vec::new(),
            body: String::new(),
            instructions: 0,
            alu: 0,
            tex: 0,
            indirections: 0,
            written_since_tex: HashSet::new(),
            position_invariant: false,
            fog: None,
            precision_hint: false,
            shadow_option: false,
            pixel_center_integer: false,
            program_matrices: false,
            position_binding: None,
        }
    }

    // ---- token helpers ----

    fn peek(&self) -> &Tok {
        &self.toks[self.i.min(self.toks.len() - 1)].tok
    }

    fn pos(&self) -> usize {
        self.toks[self.i.min(self.toks.len() - 1)].pos
    }

    fn bump(&mut self) -> Tok {
        let t = self.peek().clone();
        if self.i < self.toks.len() - 1 {
            self.i += 1;
        }
        t
    }

    fn error<T>(&self, message: impl Into<String>) -> R<T> {
        Err(ArbError {
            position: self.pos(),
            message: message.into(),
        })
    }

    fn is_punct(&self, c: char) -> bool {
        *self.peek() == Tok::Punct(c)
    }

    fn eat(&mut self, c: char) -> bool {
        if self.is_punct(c) {
            self.bump();
            true
        } else {
            false
        }
    }

    fn expect(&mut self, c: char) -> R<()> {
        if self.eat(c) {
            Ok(())
        } else {
            let what = c.to_string().replace(':', "..");
            self.error(format!("expected `{what}'"))
        }
    }

    fn ident(&mut self) -> R<String> {
        match self.peek().clone() {
            Tok::Ident(s) => {
                self.bump();
                Ok(s)
            }
            _ => self.error("expected a name"),
        }
    }

    fn keyword(&mut self, k: &str) -> bool {
        if matches!(self.peek(), Tok::Ident(s) if s == k) {
            self.bump();
            true
        } else {
            false
        }
    }

    fn expect_keyword(&mut self, k: &str) -> R<()> {
        if self.keyword(k) {
            Ok(())
        } else {
            self.error(format!("expected `{k}'"))
        }
    }

    /// `.` followed by keyword `k`, consumed only if both match.
    fn member(&mut self, k: &str) -> bool {
        if self.is_punct('.')
            && matches!(&self.toks.get(self.i + 1).map(|t| &t.tok), Some(Tok::Ident(s)) if s == k)
        {
            self.i += 2;
            true
        } else {
            false
        }
    }

    /// `.` and a name.
    fn dot_ident(&mut self) -> R<String> {
        self.expect('.')?;
        self.ident()
    }

    fn integer(&mut self) -> R<u32> {
        match *self.peek() {
            Tok::Num(v, true) if v <= f64::from(u32::MAX) => {
                self.bump();
                Ok(v as u32)
            }
            _ => self.error("expected an integer"),
        }
    }

    /// `[n]`.
    fn index(&mut self) -> R<u32> {
        self.expect('[')?;
        let n = self.integer()?;
        self.expect(']')?;
        Ok(n)
    }

    /// An optional `[n]`, 0 when absent.
    fn opt_index(&mut self) -> R<u32> {
        if self.is_punct('[') {
            self.index()
        } else {
            Ok(0)
        }
    }

    fn check_index(&self, n: u32, max: u32, what: &str, at: usize) -> R<()> {
        if n >= max {
            return Err(ArbError {
                position: at,
                message: format!("{what} index {n} is out of range (the limit is {max})"),
            });
        }
        Ok(())
    }

    // ---- the program ----

    fn program(&mut self) -> R<()> {
        loop {
            match self.peek().clone() {
                Tok::End => return self.error("missing `END'"),
                Tok::Bad(c) => return self.error(format!("unexpected character `{c}'")),
                Tok::Ident(k) if k == "END" => {
                    self.bump();
                    return Ok(());
                }
                Tok::Ident(k) if k == "OPTION" => {
                    self.bump();
                    self.option()?;
                }
                Tok::Ident(k) => {
                    let at = self.pos();
                    self.bump();
                    self.statement(&k, at)?;
                }
                _ => return self.error("expected an instruction or a declaration"),
            }
            self.expect(';')?;
        }
    }

    fn option(&mut self) -> R<()> {
        if self.instructions > 0 || !self.syms.is_empty() {
            return self.error("OPTION must come before declarations and instructions");
        }
        let at = self.pos();
        let name = self.ident()?;
        let err = |message: &str| {
            Err(ArbError {
                position: at,
                message: message.to_string(),
            })
        };
        match (self.target, name.as_str()) {
            (Target::Vertex, "ARB_position_invariant") => self.position_invariant = true,
            (Target::Fragment, "ARB_fog_exp" | "ARB_fog_exp2" | "ARB_fog_linear") => {
                if self.fog.is_some() {
                    return err("two fog options");
                }
                self.fog = Some(match name.as_str() {
                    "ARB_fog_exp" => "exp",
                    "ARB_fog_exp2" => "exp2",
                    _ => "linear",
                });
            }
            (Target::Fragment, "ARB_precision_hint_fastest" | "ARB_precision_hint_nicest") => {
                if self.precision_hint {
                    return err("two precision hint options");
                }
                self.precision_hint = true;
            }
            (Target::Fragment, "ARB_fragment_program_shadow") => self.shadow_option = true,
            // ARB_fragment_coord_conventions' integer pixel centres (Mesa accepts the option
            // in fragment programs, and piglit's fp-arb-fragment-coord-conventions-integer
            // needs no more than ARB_fragment_program). The upper-left origin would need the
            // drawable's height, which the GLSL built-ins do not have: not supported.
            (Target::Fragment, "ARB_fragment_coord_pixel_center_integer") => {
                self.pixel_center_integer = true
            }
            _ => return err(&format!("unknown option `{name}'")),
        }
        Ok(())
    }

    fn declare(&mut self, name: String, at: usize, sym: Sym) -> R<()> {
        if is_reserved(&name) {
            return Err(ArbError {
                position: at,
                message: format!("`{name}' is a reserved word"),
            });
        }
        if self.syms.contains_key(&name) {
            return Err(ArbError {
                position: at,
                message: format!("`{name}' is already declared"),
            });
        }
        self.syms.insert(name, sym);
        Ok(())
    }

    fn statement(&mut self, k: &str, at: usize) -> R<()> {
        match k {
            "TEMP" | "ADDRESS" => loop {
                let at = self.pos();
                let name = self.ident()?;
                let sym = if k == "TEMP" {
                    let max = self.target.limits().temporaries as usize;
                    if self.temps == max {
                        return Err(ArbError {
                            position: at,
                            message: format!("more than {max} temporaries"),
                        });
                    }
                    self.temps += 1;
                    Sym::Temp(self.temps - 1)
                } else {
                    if self.target == Target::Fragment {
                        return Err(ArbError {
                            position: at,
                            message: "fragment programs have no address registers".into(),
                        });
                    }
                    let max = self.target.limits().address_registers as usize;
                    if self.addresses == max {
                        return Err(ArbError {
                            position: at,
                            message: format!("more than {max} address registers"),
                        });
                    }
                    self.addresses += 1;
                    Sym::Address(self.addresses - 1)
                };
                self.declare(name, at, sym)?;
                if !self.eat(',') {
                    return Ok(());
                }
            },
            "ALIAS" => {
                let at = self.pos();
                let name = self.ident()?;
                self.expect('=')?;
                let target_at = self.pos();
                let target = self.ident()?;
                let Some(sym) = self.syms.get(&target).cloned() else {
                    return Err(ArbError {
                        position: target_at,
                        message: format!("`{target}' is not declared"),
                    });
                };
                self.declare(name, at, sym)
            }
            "ATTRIB" => {
                let at = self.pos();
                let name = self.ident()?;
                self.expect('=')?;
                let e = self.attrib_binding()?;
                self.declare(name, at, Sym::Attrib(e))
            }
            "OUTPUT" => {
                let at = self.pos();
                let name = self.ident()?;
                self.expect('=')?;
                let o = self.output_binding()?;
                self.declare(name, at, Sym::Output(o))
            }
            "PARAM" => self.param(),
            _ => self.instruction(k, at),
        }
    }

    // ---- bindings ----

    /// `vertex.*` / `fragment.*`: the GLSL expression of the attribute.
    fn attrib_binding(&mut self) -> R<String> {
        let at = self.pos();
        let e = match self.target {
            Target::Vertex => {
                self.expect_keyword("vertex")?;
                let what = self.dot_ident()?;
                match what.as_str() {
                    "position" => {
                        self.bind_position(false, at)?;
                        "gl_Vertex".to_string()
                    }
                    "normal" => "vec4(gl_Normal, 1.0)".into(),
                    "color" => {
                        if self.member("secondary") {
                            "gl_SecondaryColor".into()
                        } else {
                            self.member("primary");
                            "gl_Color".into()
                        }
                    }
                    "fogcoord" => "vec4(gl_FogCoord, 0.0, 0.0, 1.0)".into(),
                    "texcoord" => {
                        let iat = self.pos();
                        let n = self.opt_index()?;
                        self.check_index(n, MAX_TEXTURE_COORDS, "texture coordinate", iat)?;
                        format!("gl_MultiTexCoord{n}")
                    }
                    "attrib" => {
                        let iat = self.pos();
                        let n = self.index()?;
                        self.check_index(
                            n,
                            crate::uniform_state::limits::MAX_VERTEX_ATTRIBS,
                            "vertex attribute",
                            iat,
                        )?;
                        if n == 0 {
                            self.bind_position(true, at)?;
                            "gl_Vertex".into()
                        } else {
                            if !self.generic.contains(&n) {
                                self.generic.push(n);
                            }
                            attrib_name(n)
                        }
                    }
                    "weight" | "matrixindex" => {
                        return Err(ArbError {
                            position: at,
                            message: format!(
                                "vertex.{what} needs ARB_vertex_blend, which is not supported"
                            ),
                        })
                    }
                    _ => {
                        return Err(ArbError {
                            position: at,
                            message: format!("unknown vertex attribute `{what}'"),
                        })
                    }
                }
            }
            Target::Fragment => {
                self.expect_keyword("fragment")?;
                let what = self.dot_ident()?;
                match what.as_str() {
                    "color" => {
                        if self.member("secondary") {
                            "gl_SecondaryColor".into()
                        } else {
                            self.member("primary");
                            "gl_Color".into()
                        }
                    }
                    "texcoord" => {
                        let iat = self.pos();
                        let n = self.opt_index()?;
                        self.check_index(n, MAX_TEXTURE_COORDS, "texture coordinate", iat)?;
                        format!("gl_TexCoord[{n}]")
                    }
                    "fogcoord" => "vec4(gl_FogFragCoord, 0.0, 0.0, 1.0)".into(),
                    "position" if self.pixel_center_integer => {
                        "(gl_FragCoord - vec4(0.5, 0.5, 0.0, 0.0))".into()
                    }
                    "position" => "gl_FragCoord".into(),
                    _ => {
                        return Err(ArbError {
                            position: at,
                            message: format!("unknown fragment attribute `{what}'"),
                        })
                    }
                }
            }
        };
        self.attribs.insert(e.clone());
        let max = self.target.limits().attribs as usize;
        if self.attribs.len() > max {
            return Err(ArbError {
                position: at,
                message: format!("more than {max} attributes"),
            });
        }
        Ok(e)
    }

    fn bind_position(&mut self, generic: bool, at: usize) -> R<()> {
        match self.position_binding {
            Some(g) if g != generic => Err(ArbError {
                position: at,
                message: "vertex.position and vertex.attrib[0] alias: a program binds one".into(),
            }),
            _ => {
                self.position_binding = Some(generic);
                Ok(())
            }
        }
    }

    /// `result.*`.
    fn output_binding(&mut self) -> R<Out> {
        self.expect_keyword("result")?;
        self.expect('.')?;
        let at = self.pos();
        let what = self.ident()?;
        let o = match (self.target, what.as_str()) {
            (Target::Vertex, "position") => {
                if self.position_invariant {
                    return Err(ArbError {
                        position: at,
                        message: "a position-invariant program cannot write result.position".into(),
                    });
                }
                Out::Position
            }
            (Target::Vertex, "color") => {
                let back = if self.member("back") {
                    true
                } else {
                    self.member("front");
                    false
                };
                let secondary = if self.member("secondary") {
                    true
                } else {
                    self.member("primary");
                    false
                };
                Out::Color(back, secondary)
            }
            (Target::Vertex, "fogcoord") => Out::FogCoord,
            (Target::Vertex, "pointsize") => Out::PointSize,
            (Target::Vertex, "texcoord") => {
                let iat = self.pos();
                let n = self.opt_index()?;
                self.check_index(n, MAX_TEXTURE_COORDS, "texture coordinate", iat)?;
                Out::TexCoord(n)
            }
            (Target::Fragment, "color") => {
                if self.is_punct('[') {
                    return self.error("result.color[n] needs ARB_draw_buffers");
                }
                Out::FragColor
            }
            (Target::Fragment, "depth") => Out::Depth,
            _ => {
                return Err(ArbError {
                    position: at,
                    message: format!("unknown result `{what}'"),
                })
            }
        };
        if !self.outputs.contains(&o) {
            self.outputs.push(o);
        }
        Ok(o)
    }

    /// `PARAM name = item;` or `PARAM name[N] = { items };`.
    fn param(&mut self) -> R<()> {
        let at = self.pos();
        let name = self.ident()?;
        if self.eat('[') {
            let size_at = self.pos();
            let size = if self.is_punct(']') {
                None
            } else {
                Some(self.integer()?)
            };
            self.expect(']')?;
            self.expect('=')?;
            self.expect('{')?;
            let mut items = Vec::new();
            loop {
                items.extend(self.param_item(true)?);
                if !self.eat(',') {
                    break;
                }
            }
            self.expect('}')?;
            let n = items.len() as u32;
            if let Some(size) = size {
                if size != n {
                    return Err(ArbError {
                        position: size_at,
                        message: format!(
                            "the array is declared with {size} elements but {n} are given"
                        ),
                    });
                }
            }
            if n == 0 {
                return Err(ArbError {
                    position: size_at,
                    message: "an empty parameter array".into(),
                });
            }
            self.use_params(n, at)?;
            self.arrays.push(items);
            let idx = self.arrays.len() - 1;
            self.declare(name, at, Sym::ParamArray(idx, n))
        } else {
            self.expect('=')?;
            let item_at = self.pos();
            let mut items = self.param_item(false)?;
            if items.len() != 1 {
                return Err(ArbError {
                    position: item_at,
                    message: "a binding of several parameters needs an array".into(),
                });
            }
            self.use_params(1, at)?;
            let e = items.remove(0);
            self.declare(name, at, Sym::Param(e))
        }
    }

    fn use_params(&mut self, n: u32, at: usize) -> R<()> {
        self.parameters += n;
        let max = self.target.limits().parameters;
        if self.parameters > max {
            return Err(ArbError {
                position: at,
                message: format!("more than {max} program parameters"),
            });
        }
        Ok(())
    }

    /// One item of a `PARAM` initializer: a constant, a state binding, or program
    /// parameters (ranges only in arrays). Returns the expressions of its elements.
    fn param_item(&mut self, array: bool) -> R<Vec<String>> {
        let at = self.pos();
        match self.peek().clone() {
            Tok::Punct('{') => Ok(vec![self.const_vector()?]),
            Tok::Num(..) | Tok::Punct('-') | Tok::Punct('+') => {
                let v = self.signed_float()?;
                Ok(vec![vec4_const([v; 4])])
            }
            Tok::Ident(k) if k == "state" => self.state_binding(),
            Tok::Ident(k) if k == "program" => self.program_params(array),
            _ => Err(ArbError {
                position: at,
                message: "expected a parameter binding".into(),
            }),
        }
    }

    fn signed_float(&mut self) -> R<f64> {
        let neg = if self.eat('-') {
            true
        } else {
            self.eat('+');
            false
        };
        match *self.peek() {
            Tok::Num(v, _) => {
                self.bump();
                Ok(if neg { -v } else { v })
            }
            _ => self.error("expected a number"),
        }
    }

    /// `{x[, y[, z[, w]]]}`, missing components (0, 0, 1).
    fn const_vector(&mut self) -> R<String> {
        self.expect('{')?;
        let mut v = [0.0, 0.0, 0.0, 1.0];
        let mut n = 0;
        loop {
            if n == 4 {
                return self.error("a constant vector has at most four components");
            }
            v[n] = self.signed_float()?;
            n += 1;
            if !self.eat(',') {
                break;
            }
        }
        self.expect('}')?;
        Ok(vec4_const(v))
    }

    /// `program.env[n]`, `program.local[n]`, or in arrays `[a..b]`.
    fn program_params(&mut self, array: bool) -> R<Vec<String>> {
        self.expect_keyword("program")?;
        self.expect('.')?;
        let at = self.pos();
        let kind = self.ident()?;
        let env = match kind.as_str() {
            "env" => true,
            "local" => false,
            _ => {
                return Err(ArbError {
                    position: at,
                    message: format!("unknown program parameter `{kind}'"),
                })
            }
        };
        self.expect('[')?;
        let iat = self.pos();
        let a = self.integer()?;
        let b = if array && self.eat(':') {
            self.integer()?
        } else {
            a
        };
        self.expect(']')?;
        let limits = self.target.limits();
        let max = if env {
            limits.env_parameters
        } else {
            limits.local_parameters
        };
        self.check_index(b, max, &format!("program.{kind}"), iat)?;
        if b < a {
            return Err(ArbError {
                position: iat,
                message: "a parameter range must not be empty".into(),
            });
        }
        let len = if env {
            &mut self.env_len
        } else {
            &mut self.local_len
        };
        *len = (*len).max(b + 1);
        let array_name = param_array_name(self.target, env);
        Ok((a..=b).map(|i| format!("{array_name}[{i}]")).collect())
    }

    /// `state.*`: the expressions of the parameters bound (four rows for a matrix).
    fn state_binding(&mut self) -> R<Vec<String>> {
        self.expect_keyword("state")?;
        self.expect('.')?;
        let at = self.pos();
        let what = self.ident()?;
        let face = |p: &mut Self| -> &'static str {
            if p.member("back") {
                "Back"
            } else {
                p.member("front");
                "Front"
            }
        };
        let one = |e: String| Ok(vec![e]);
        match what.as_str() {
            "material" => {
                let f = face(self);
                let mat = format!("gl_{f}Material");
                self.expect('.')?;
                let pat = self.pos();
                let prop = self.ident()?;
                match prop.as_str() {
                    "ambient" | "diffuse" | "specular" | "emission" => one(format!("{mat}.{prop}")),
                    "shininess" => one(format!("vec4({mat}.shininess, 0.0, 0.0, 1.0)")),
                    _ => Err(unknown(pat, "material property", &prop)),
                }
            }
            "light" => {
                let iat = self.pos();
                let n = self.index()?;
                self.check_index(n, MAX_LIGHTS, "light", iat)?;
                let l = format!("gl_LightSource[{n}]");
                self.expect('.')?;
                let pat = self.pos();
                let prop = self.ident()?;
                match prop.as_str() {
                    "ambient" | "diffuse" | "specular" | "position" => one(format!("{l}.{prop}")),
                    "attenuation" => one(format!(
                        "vec4({l}.constantAttenuation, {l}.linearAttenuation, \
                         {l}.quadraticAttenuation, {l}.spotExponent)"
                    )),
                    "spot" => {
                        self.expect('.')?;
                        self.expect_keyword("direction")?;
                        one(format!("vec4({l}.spotDirection, {l}.spotCosCutoff)"))
                    }
                    "half" => one(format!("vec4({l}.halfVector.xyz, 1.0)")),
                    _ => Err(unknown(pat, "light property", &prop)),
                }
            }
            "lightmodel" => {
                if self.member("ambient") {
                    return one("gl_LightModel.ambient".into());
                }
                let f = face(self);
                self.expect('.')?;
                self.expect_keyword("scenecolor")?;
                one(format!("gl_{f}LightModelProduct.sceneColor"))
            }
            "lightprod" => {
                let iat = self.pos();
                let n = self.index()?;
                self.check_index(n, MAX_LIGHTS, "light", iat)?;
                let f = face(self);
                self.expect('.')?;
                let pat = self.pos();
                let prop = self.ident()?;
                match prop.as_str() {
                    "ambient" | "diffuse" | "specular" => {
                        one(format!("gl_{f}LightProduct[{n}].{prop}"))
                    }
                    _ => Err(unknown(pat, "light product", &prop)),
                }
            }
            "texgen" => {
                let iat = self.pos();
                let n = self.opt_index()?;
                self.check_index(n, MAX_TEXTURE_COORDS, "texture coordinate", iat)?;
                self.expect('.')?;
                let pat = self.pos();
                let plane = self.ident()?;
                let plane = match plane.as_str() {
                    "eye" => "Eye",
                    "object" => "Object",
                    _ => return Err(unknown(pat, "texgen plane", &plane)),
                };
                self.expect('.')?;
                let cat = self.pos();
                let c = self.ident()?;
                if !matches!(c.as_str(), "s" | "t" | "r" | "q") {
                    return Err(unknown(cat, "texgen coordinate", &c));
                }
                one(format!("gl_{plane}Plane{}[{n}]", c.to_uppercase()))
            }
            "fog" => {
                self.expect('.')?;
                let pat = self.pos();
                let prop = self.ident()?;
                match prop.as_str() {
                    "color" => one("gl_Fog.color".into()),
                    "params" => {
                        one("vec4(gl_Fog.density, gl_Fog.start, gl_Fog.end, gl_Fog.scale)".into())
                    }
                    _ => Err(unknown(pat, "fog property", &prop)),
                }
            }
            "clip" => {
                let iat = self.pos();
                let n = self.index()?;
                self.check_index(n, MAX_CLIP_PLANES, "clip plane", iat)?;
                self.expect('.')?;
                self.expect_keyword("plane")?;
                one(format!("gl_ClipPlane[{n}]"))
            }
            "point" => {
                self.expect('.')?;
                let pat = self.pos();
                let prop = self.ident()?;
                match prop.as_str() {
                    "size" => one("vec4(gl_Point.size, gl_Point.sizeMin, gl_Point.sizeMax, \
                         gl_Point.fadeThresholdSize)"
                        .into()),
                    "attenuation" => one("vec4(gl_Point.distanceConstantAttenuation, \
                         gl_Point.distanceLinearAttenuation, \
                         gl_Point.distanceQuadraticAttenuation, 1.0)"
                        .into()),
                    _ => Err(unknown(pat, "point property", &prop)),
                }
            }
            "texenv" => {
                let iat = self.pos();
                let n = self.opt_index()?;
                self.check_index(n, MAX_TEXTURE_UNITS, "texture unit", iat)?;
                self.expect('.')?;
                self.expect_keyword("color")?;
                one(format!("gl_TextureEnvColor[{n}]"))
            }
            "depth" => {
                self.expect('.')?;
                self.expect_keyword("range")?;
                one("vec4(gl_DepthRange.near, gl_DepthRange.far, gl_DepthRange.diff, 1.0)".into())
            }
            "matrix" => self.matrix_binding(),
            _ => Err(unknown(at, "state", &what)),
        }
    }

    /// `state.matrix.<name>[.inverse|.transpose|.invtrans][.row[a[..b]]]`.
    fn matrix_binding(&mut self) -> R<Vec<String>> {
        self.expect('.')?;
        let at = self.pos();
        let name = self.ident()?;
        let (base, index) = match name.as_str() {
            "modelview" => {
                let iat = self.pos();
                if self.opt_index()? != 0 {
                    return Err(ArbError {
                        position: iat,
                        message: "modelview matrices other than 0 need ARB_vertex_blend".into(),
                    });
                }
                ("gl_ModelViewMatrix", None)
            }
            "projection" => ("gl_ProjectionMatrix", None),
            "mvp" => ("gl_ModelViewProjectionMatrix", None),
            "texture" => {
                let iat = self.pos();
                let n = self.opt_index()?;
                self.check_index(n, MAX_TEXTURE_COORDS, "texture matrix", iat)?;
                ("gl_TextureMatrix", Some(n))
            }
            "program" => {
                let iat = self.pos();
                let n = self.index()?;
                self.check_index(n, super::MAX_PROGRAM_MATRICES, "program matrix", iat)?;
                self.program_matrices = true;
                ("", Some(n))
            }
            "palette" => {
                return Err(ArbError {
                    position: at,
                    message: "state.matrix.palette needs ARB_matrix_palette, which is not \
                              supported"
                        .into(),
                })
            }
            _ => return Err(unknown(at, "matrix", &name)),
        };
        let suffix = if self.member("inverse") {
            "Inverse"
        } else if self.member("transpose") {
            "Transpose"
        } else if self.member("invtrans") {
            "InverseTranspose"
        } else {
            ""
        };
        let m = match index {
            // Program matrices: four entries per matrix (see `PROGRAM_MATRIX_ARRAY`).
            Some(n) if base.is_empty() => {
                let modifier = match suffix {
                    "" => 0,
                    "Inverse" => 1,
                    "Transpose" => 2,
                    _ => 3,
                };
                format!("{}[{}]", super::PROGRAM_MATRIX_ARRAY, n * 4 + modifier)
            }
            Some(n) => format!("{base}{suffix}[{n}]"),
            None => format!("{base}{suffix}"),
        };
        let (a, b) = if self.member("row") {
            self.expect('[')?;
            let iat = self.pos();
            let a = self.integer()?;
            let b = if self.eat(':') { self.integer()? } else { a };
            self.expect(']')?;
            if a > b || b > 3 {
                return Err(ArbError {
                    position: iat,
                    message: "matrix rows are 0 to 3".into(),
                });
            }
            (a, b)
        } else {
            (0, 3)
        };
        Ok((a..=b)
            .map(|r| format!("vec4({m}[0][{r}], {m}[1][{r}], {m}[2][{r}], {m}[3][{r}])"))
            .collect())
    }

    // ---- instructions ----

    fn instruction(&mut self, op: &str, at: usize) -> R<()> {
        let (base, sat) = match op.strip_suffix("_SAT") {
            Some(b) if self.target == Target::Fragment => (b, true),
            _ => (op, false),
        };
        let vp = self.target == Target::Vertex;
        // (vector sources, scalar sources) of each instruction; `None` for unknown names.
        let shape: Option<(usize, usize)> = match base {
            "ABS" | "FLR" | "FRC" | "LIT" | "MOV" => Some((1, 0)),
            "ADD" | "DP3" | "DP4" | "DPH" | "DST" | "MAX" | "MIN" | "MUL" | "SGE" | "SLT"
            | "SUB" | "XPD" => Some((2, 0)),
            "MAD" => Some((3, 0)),
            "EX2" | "LG2" | "RCP" | "RSQ" => Some((0, 1)),
            "POW" => Some((0, 2)),
            "EXP" | "LOG" | "ARL" if vp => Some((0, 1)),
            "CMP" | "LRP" if !vp => Some((3, 0)),
            "COS" | "SIN" | "SCS" if !vp => Some((0, 1)),
            _ => None,
        };
        if sat && base == "KIL" {
            return Err(ArbError {
                position: at,
                message: "KIL has no _SAT form".into(),
            });
        }
        self.count_instruction(at)?;
        match base {
            "SWZ" => return self.swz(sat),
            "KIL" if !vp => {
                let a = self.src_vector()?;
                self.note_tex_read(&a);
                let _ = writeln!(self.body, "    if (any(lessThan({a}, vec4(0.0)))) discard;");
                self.tex += 1;
                return Ok(());
            }
            "TEX" | "TXP" | "TXB" if !vp => return self.tex_instruction(base, sat),
            _ => {}
        }
        let Some((vectors, scalars)) = shape else {
            return Err(ArbError {
                position: at,
                message: format!("unknown instruction `{op}'"),
            });
        };
        self.alu += 1;
        let dest = self.dest(base == "ARL")?;
        let mut v = Vec::new();
        for _ in 0..vectors {
            self.expect(',')?;
            v.push(self.src_vector()?);
        }
        let mut s = Vec::new();
        for _ in 0..scalars {
            self.expect(',')?;
            s.push(self.src_scalar()?);
        }
        if base == "ARL" {
            let _ = writeln!(self.body, "    {} = int(floor({}));", dest.var, s[0]);
            return Ok(());
        }
        let e = match base {
            "ABS" => format!("abs({})", v[0]),
            "FLR" => format!("floor({})", v[0]),
            "FRC" => format!("fract({})", v[0]),
            "LIT" => format!("arb_lit({})", v[0]),
            "MOV" => v[0].clone(),
            "ADD" => format!("({} + {})", v[0], v[1]),
            "SUB" => format!("({} - {})", v[0], v[1]),
            "MUL" => format!("({} * {})", v[0], v[1]),
            "MAD" => format!("({} * {} + {})", v[0], v[1], v[2]),
            "DP3" => format!("vec4(dot(({}).xyz, ({}).xyz))", v[0], v[1]),
            "DP4" => format!("vec4(dot({}, {}))", v[0], v[1]),
            "DPH" => format!("vec4(dot(({}).xyz, ({b}).xyz) + ({b}).w)", v[0], b = v[1]),
            "DST" => format!("arb_dst({}, {})", v[0], v[1]),
            "MAX" => format!("max({}, {})", v[0], v[1]),
            "MIN" => format!("min({}, {})", v[0], v[1]),
            "SGE" => format!("vec4(greaterThanEqual({}, {}))", v[0], v[1]),
            "SLT" => format!("vec4(lessThan({}, {}))", v[0], v[1]),
            "XPD" => format!("vec4(cross(({}).xyz, ({}).xyz), 1.0)", v[0], v[1]),
            "CMP" => format!("arb_cmp({}, {}, {})", v[0], v[1], v[2]),
            "LRP" => format!("arb_lrp({}, {}, {})", v[0], v[1], v[2]),
            "EX2" => format!("vec4(exp2({}))", s[0]),
            "LG2" => format!("vec4(log2({}))", s[0]),
            "RCP" => format!("vec4(1.0 / {})", s[0]),
            "RSQ" => format!("vec4(inversesqrt(abs({})))", s[0]),
            "POW" => format!("vec4(pow({}, {}))", s[0], s[1]),
            "EXP" => format!("arb_exp({})", s[0]),
            "LOG" => format!("arb_log({})", s[0]),
            "COS" => format!("vec4(cos({}))", s[0]),
            "SIN" => format!("vec4(sin({}))", s[0]),
            "SCS" => format!("vec4(cos({a}), sin({a}), 0.0, 0.0)", a = s[0]),
            _ => unreachable!("every shape has a case"),
        };
        self.store(&dest, &e, sat);
        Ok(())
    }

    fn count_instruction(&mut self, at: usize) -> R<()> {
        self.instructions += 1;
        let max = self.target.limits().instructions;
        if self.instructions > max {
            return Err(ArbError {
                position: at,
                message: format!("more than {max} instructions"),
            });
        }
        Ok(())
    }

    fn store(&mut self, dest: &Dest, e: &str, sat: bool) {
        let e = if sat {
            format!("clamp({e}, 0.0, 1.0)")
        } else {
            e.to_string()
        };
        if dest.var.starts_with("t_") {
            self.written_since_tex.insert(dest.var.clone());
        }
        if dest.mask == "xyzw" {
            let _ = writeln!(self.body, "    {} = {e};", dest.var);
        } else {
            let _ = writeln!(
                self.body,
                "    {v}.{m} = ({e}).{m};",
                v = dest.var,
                m = dest.mask
            );
        }
    }

    /// A destination register with its write mask.
    fn dest(&mut self, address: bool) -> R<Dest> {
        let at = self.pos();
        let var = match self.peek().clone() {
            Tok::Ident(k) if k == "result" => {
                let o = self.output_binding()?;
                out_var(o)
            }
            Tok::Ident(name) => {
                self.bump();
                match self.syms.get(&name) {
                    Some(Sym::Temp(i)) if !address => format!("t_{i}"),
                    Some(Sym::Output(o)) if !address => out_var(*o),
                    Some(Sym::Address(i)) if address => format!("a_{i}"),
                    Some(_) => {
                        return Err(ArbError {
                            position: at,
                            message: format!("`{name}' cannot be written here"),
                        })
                    }
                    None => {
                        return Err(ArbError {
                            position: at,
                            message: format!("`{name}' is not declared"),
                        })
                    }
                }
            }
            _ => return self.error("expected a destination register"),
        };
        let mask = if self.eat('.') {
            let mat = self.pos();
            let m = self.ident()?;
            let Some(mask) = write_mask(&m, self.target, address) else {
                return Err(ArbError {
                    position: mat,
                    message: format!("invalid write mask `{m}'"),
                });
            };
            mask
        } else if address {
            return self.error("ARL writes the x component: expected `.x'");
        } else {
            "xyzw".to_string()
        };
        Ok(Dest { var, mask })
    }

    /// An optional sign.
    fn sign(&mut self) -> bool {
        if self.eat('-') {
            true
        } else {
            self.eat('+');
            false
        }
    }

    /// A source register without its swizzle: the `vec4` expression.
    fn src_register(&mut self) -> R<String> {
        let at = self.pos();
        match self.peek().clone() {
            Tok::Punct('{') => {
                let e = self.const_vector()?;
                self.use_params(1, at)?;
                Ok(e)
            }
            Tok::Num(v, _) => {
                self.bump();
                self.use_params(1, at)?;
                Ok(vec4_const([v; 4]))
            }
            Tok::Ident(k) if k == "vertex" || k == "fragment" => self.attrib_binding(),
            Tok::Ident(k) if k == "state" || k == "program" => {
                let mut items = self.param_item(false)?;
                if items.len() != 1 {
                    return Err(ArbError {
                        position: at,
                        message: "a matrix needs a row here".into(),
                    });
                }
                self.use_params(1, at)?;
                Ok(items.remove(0))
            }
            Tok::Ident(name) => {
                self.bump();
                match self.syms.get(&name).cloned() {
                    Some(Sym::Temp(i)) => Ok(format!("t_{i}")),
                    Some(Sym::Param(e)) | Some(Sym::Attrib(e)) => Ok(e),
                    Some(Sym::ParamArray(i, n)) => self.array_element(i, n),
                    Some(Sym::Output(_)) | Some(Sym::Address(_)) => Err(ArbError {
                        position: at,
                        message: format!("`{name}' cannot be read"),
                    }),
                    None => Err(ArbError {
                        position: at,
                        message: format!("`{name}' is not declared"),
                    }),
                }
            }
            _ => self.error("expected a source register"),
        }
    }

    /// `[n]` or (vertex programs) `[A0.x + n]` after a parameter array.
    fn array_element(&mut self, array: usize, len: u32) -> R<String> {
        self.expect('[')?;
        let at = self.pos();
        let e = match self.peek().clone() {
            Tok::Num(..) => {
                let n = self.integer()?;
                self.check_index(n, len, "array", at)?;
                format!("p_{array}[{n}]")
            }
            Tok::Ident(name) if self.target == Target::Vertex => {
                self.bump();
                let Some(Sym::Address(a)) = self.syms.get(&name).cloned() else {
                    return Err(ArbError {
                        position: at,
                        message: format!("`{name}' is not an address register"),
                    });
                };
                self.expect('.')?;
                self.expect_keyword("x")?;
                let sign = if self.eat('+') {
                    1
                } else if self.eat('-') {
                    -1
                } else {
                    0
                };
                let off_at = self.pos();
                let off = if sign == 0 {
                    0
                } else {
                    sign * i64::from(self.integer()?)
                };
                // The specifications allow -64 to 63; Mesa accepts any offset within its
                // parameter limit, and piglit's tests use such offsets (109).
                let max = i64::from(self.target.limits().parameters);
                if off <= -max || off >= max {
                    return Err(ArbError {
                        position: off_at,
                        message: format!(
                            "a relative offset must be within -{} to {}",
                            max - 1,
                            max - 1
                        ),
                    });
                }
                // Out-of-range relative reads are undefined in the specification; the clamp
                // keeps them inside the array.
                // GLSL 1.20 has no integer clamp: a conditional.
                let i = format!("(a_{a} + ({off}))");
                let last = len - 1;
                format!("p_{array}[{i} < 0 ? 0 : ({i} > {last} ? {last} : {i})]")
            }
            _ => return self.error("expected an array index"),
        };
        self.expect(']')?;
        Ok(e)
    }

    /// A vector source operand: sign, register, optional swizzle.
    fn src_vector(&mut self) -> R<String> {
        let neg = self.sign();
        let reg = self.src_register()?;
        let mut e = reg;
        if self.eat('.') {
            let at = self.pos();
            let s = self.ident()?;
            let Some(swz) = swizzle(&s, self.target) else {
                return Err(ArbError {
                    position: at,
                    message: format!("invalid swizzle `{s}'"),
                });
            };
            if swz != "xyzw" {
                e = format!("({e}).{swz}");
            }
        }
        Ok(if neg { format!("(-{e})") } else { e })
    }

    /// A scalar source operand: sign, register, one-component selector: a `float`.
    fn src_scalar(&mut self) -> R<String> {
        let neg = self.sign();
        let reg = self.src_register()?;
        self.expect('.')?;
        let at = self.pos();
        let s = self.ident()?;
        let c = match swizzle(&s, self.target) {
            Some(c) if s.len() == 1 => c,
            _ => {
                return Err(ArbError {
                    position: at,
                    message: format!("a scalar operand needs one component, not `{s}'"),
                })
            }
        };
        let e = format!("({reg}).{}", &c[..1]);
        Ok(if neg { format!("(-{e})") } else { e })
    }

    /// `SWZ dst, src, c, c, c, c;` with each `c` one of `[-+]0`, `[-+]1`, `[-+]x..w` (in
    /// fragment programs `r..a` too).
    fn swz(&mut self, sat: bool) -> R<()> {
        self.alu += 1;
        let dest = self.dest(false)?;
        self.expect(',')?;
        // The grammar's `srcReg`: the signs are the components' own.
        if self.is_punct('-') || self.is_punct('+') {
            return self.error("SWZ takes no sign on its source: sign the components");
        }
        let reg = self.src_register()?;
        let mut comps = Vec::new();
        for _ in 0..4 {
            self.expect(',')?;
            let cneg = self.sign();
            let at = self.pos();
            let c = match self.bump() {
                Tok::Num(0.0, true) => "0.0".to_string(),
                Tok::Num(1.0, true) => "1.0".to_string(),
                Tok::Ident(s) => match swizzle(&s, self.target) {
                    Some(c) if s.len() == 1 => format!("({reg}).{}", &c[..1]),
                    _ => {
                        return Err(ArbError {
                            position: at,
                            message: format!("invalid extended swizzle component `{s}'"),
                        })
                    }
                },
                _ => {
                    return Err(ArbError {
                        position: at,
                        message: "an extended swizzle component is 0, 1, x, y, z or w".into(),
                    })
                }
            };
            comps.push(if cneg { format!("-{c}") } else { c });
        }
        let e = format!("vec4({})", comps.join(", "));
        self.store(&dest, &e, sat);
        Ok(())
    }

    /// Notes that a texture instruction reads `e`; a temporary written since the last
    /// indirection starts a new one (`GL_PROGRAM_TEX_INDIRECTIONS_ARB`).
    fn note_tex_read(&mut self, e: &str) {
        if self.indirections == 0 {
            self.indirections = 1;
        }
        let reads_written = self.written_since_tex.iter().any(|t| {
            e.split(|c: char| !c.is_ascii_alphanumeric() && c != '_')
                .any(|w| w == t)
        });
        if reads_written {
            self.indirections += 1;
            self.written_since_tex.clear();
        }
    }

    /// `TEX`/`TXP`/`TXB dst, src, texture[n], target;`.
    fn tex_instruction(&mut self, op: &str, sat: bool) -> R<()> {
        self.tex += 1;
        let dest = self.dest(false)?;
        self.expect(',')?;
        let c = self.src_vector()?;
        self.note_tex_read(&c);
        self.expect(',')?;
        self.expect_keyword("texture")?;
        let uat = self.pos();
        let unit = self.opt_index()?;
        self.check_index(unit, MAX_TEXTURE_IMAGE_UNITS, "texture image unit", uat)?;
        self.expect(',')?;
        let tat = self.pos();
        let t = self.ident()?;
        let target = match t.as_str() {
            "1D" => TexTarget::D1,
            "2D" => TexTarget::D2,
            "3D" => TexTarget::D3,
            "CUBE" => TexTarget::Cube,
            "RECT" => TexTarget::Rect,
            "SHADOW1D" if self.shadow_option => TexTarget::Shadow1,
            "SHADOW2D" if self.shadow_option => TexTarget::Shadow2,
            "SHADOWRECT" if self.shadow_option => TexTarget::ShadowRect,
            _ => {
                return Err(ArbError {
                    position: tat,
                    message: format!("invalid texture target `{t}'"),
                })
            }
        };
        match self.samplers.iter().find(|(u, _)| *u == unit) {
            Some((_, other)) if *other != target => {
                return Err(ArbError {
                    position: tat,
                    message: format!("texture unit {unit} is used with two targets"),
                })
            }
            Some(_) => {}
            None => self.samplers.push((unit, target)),
        }
        let s = format!("_tessera_ff_tex{unit}");
        use TexTarget as T;
        let e = match (op, target) {
            ("TEX", T::D1) => format!("texture1D({s}, ({c}).x)"),
            ("TEX", T::D2) => format!("texture2D({s}, ({c}).xy)"),
            ("TEX", T::D3) => format!("texture3D({s}, ({c}).xyz)"),
            ("TEX" | "TXP", T::Cube) => format!("textureCube({s}, ({c}).xyz)"),
            ("TEX", T::Rect) => format!("texture2DRect({s}, ({c}).xy)"),
            ("TEX", T::Shadow1) => format!("shadow1D({s}, ({c}).xyz)"),
            ("TEX", T::Shadow2) => format!("shadow2D({s}, ({c}).xyz)"),
            ("TEX", T::ShadowRect) => format!("shadow2DRect({s}, ({c}).xyz)"),
            ("TXP", T::D1) => format!("texture1DProj({s}, {c})"),
            ("TXP", T::D2) => format!("texture2DProj({s}, {c})"),
            ("TXP", T::D3) => format!("texture3DProj({s}, {c})"),
            ("TXP", T::Rect) => format!("texture2DRectProj({s}, {c})"),
            ("TXP", T::Shadow1) => format!("shadow1DProj({s}, {c})"),
            ("TXP", T::Shadow2) => format!("shadow2DProj({s}, {c})"),
            ("TXP", T::ShadowRect) => format!("shadow2DRectProj({s}, {c})"),
            ("TXB", T::D1) => format!("texture1D({s}, ({c}).x, ({c}).w)"),
            ("TXB", T::D2) => format!("texture2D({s}, ({c}).xy, ({c}).w)"),
            ("TXB", T::D3) => format!("texture3D({s}, ({c}).xyz, ({c}).w)"),
            ("TXB", T::Cube) => format!("textureCube({s}, ({c}).xyz, ({c}).w)"),
            ("TXB", T::Shadow1) => format!("shadow1D({s}, ({c}).xyz, ({c}).w)"),
            ("TXB", T::Shadow2) => format!("shadow2D({s}, ({c}).xyz, ({c}).w)"),
            // Rectangle textures have no mipmaps: the bias changes nothing.
            ("TXB", T::Rect) => format!("texture2DRect({s}, ({c}).xy)"),
            ("TXB", T::ShadowRect) => format!("shadow2DRect({s}, ({c}).xyz)"),
            _ => unreachable!("TEX, TXP and TXB only"),
        };
        self.store(&dest, &e, sat);
        Ok(())
    }

    // ---- output ----

    fn finish(self) -> Translation {
        let mut g = String::from("#version 120\n");
        if self.env_len > 0 {
            let _ = writeln!(
                g,
                "uniform vec4 {}[{}];",
                param_array_name(self.target, true),
                self.env_len
            );
        }
        if self.local_len > 0 {
            let _ = writeln!(
                g,
                "uniform vec4 {}[{}];",
                param_array_name(self.target, false),
                self.local_len
            );
        }
        if self.program_matrices {
            let _ = writeln!(
                g,
                "uniform mat4 {}[{}];",
                super::PROGRAM_MATRIX_ARRAY,
                4 * super::MAX_PROGRAM_MATRICES
            );
        }
        for &n in &self.generic {
            let _ = writeln!(g, "attribute vec4 {};", attrib_name(n));
        }
        for &(unit, t) in &self.samplers {
            let _ = writeln!(g, "uniform {} _tessera_ff_tex{unit};", t.sampler());
        }
        g.push_str(HELPERS);
        g.push_str("void main() {\n");
        for i in 0..self.temps {
            let _ = writeln!(g, "    vec4 t_{i} = vec4(0.0);");
        }
        for i in 0..self.addresses {
            let _ = writeln!(g, "    int a_{i} = 0;");
        }
        for (i, items) in self.arrays.iter().enumerate() {
            let _ = writeln!(g, "    vec4 p_{i}[{}];", items.len());
            for (j, e) in items.iter().enumerate() {
                let _ = writeln!(g, "    p_{i}[{j}] = {e};");
            }
        }
        for &o in &self.outputs {
            let _ = writeln!(g, "    vec4 {} = vec4(0.0, 0.0, 0.0, 1.0);", out_var(o));
        }
        if self.position_invariant {
            g.push_str("    gl_Position = ftransform();\n");
        }
        g.push_str(&self.body);
        for &o in &self.outputs {
            let v = out_var(o);
            if o == Out::FragColor {
                if let Some(mode) = self.fog {
                    let f = match mode {
                        "linear" => "(gl_Fog.end - gl_FogFragCoord) * gl_Fog.scale",
                        "exp" => "exp(-gl_Fog.density * gl_FogFragCoord)",
                        _ => {
                            "exp(-(gl_Fog.density * gl_FogFragCoord) * \
                             (gl_Fog.density * gl_FogFragCoord))"
                        }
                    };
                    let _ = writeln!(
                        g,
                        "    {v}.rgb = mix(gl_Fog.color.rgb, {v}.rgb, clamp({f}, 0.0, 1.0));"
                    );
                }
            }
            let _ = writeln!(g, "    {}", o.store(&v));
        }
        g.push_str("}\n");
        let mut attrib_bindings: Vec<(String, u32)> =
            self.generic.iter().map(|&n| (attrib_name(n), n)).collect();
        attrib_bindings.sort_by_key(|b| b.1);
        Translation {
            target: self.target,
            glsl: g,
            instructions: self.instructions,
            alu_instructions: self.alu,
            tex_instructions: self.tex,
            tex_indirections: self.indirections,
            temporaries: self.temps as u32,
            parameters: self.parameters,
            attribs: self.attribs.len() as u32,
            address_registers: self.addresses as u32,
            attrib_bindings,
        }
    }
}

fn unknown(position: usize, what: &str, name: &str) -> ArbError {
    ArbError {
        position,
        message: format!("unknown {what} `{name}'"),
    }
}

fn out_var(o: Out) -> String {
    match o {
        Out::Position => "o_position".into(),
        Out::Color(b, s) => format!("o_color{}{}", u8::from(b), u8::from(s)),
        Out::FogCoord => "o_fogcoord".into(),
        Out::PointSize => "o_pointsize".into(),
        Out::TexCoord(n) => format!("o_texcoord{n}"),
        Out::FragColor => "o_color".into(),
        Out::Depth => "o_depth".into(),
    }
}

/// A `vec4` literal.
fn vec4_const(v: [f64; 4]) -> String {
    // A constant beyond f32's range is the largest float (GLSL has no infinite literal).
    let f = |x: f64| {
        format!(
            "{:?}",
            x.clamp(-f64::from(f32::MAX), f64::from(f32::MAX)) as f32
        )
    };
    format!("vec4({}, {}, {}, {})", f(v[0]), f(v[1]), f(v[2]), f(v[3]))
}

/// The component letters of a swizzle suffix (`xyzw`, and in fragment programs `rgba`):
/// one letter replicates, four select; `None` if invalid.
fn swizzle(s: &str, target: Target) -> Option<String> {
    let map = |c: char| match c {
        'x' | 'y' | 'z' | 'w' => Some(c),
        'r' if target == Target::Fragment => Some('x'),
        'g' if target == Target::Fragment => Some('y'),
        'b' if target == Target::Fragment => Some('z'),
        'a' if target == Target::Fragment => Some('w'),
        _ => None,
    };
    let comps: Option<String> = s.chars().map(map).collect();
    let comps = comps?;
    let xyzw = s.chars().all(|c| "xyzw".contains(c));
    let rgba = s.chars().all(|c| "rgba".contains(c));
    if !(xyzw || rgba) {
        return None;
    }
    match comps.len() {
        1 => Some(comps.repeat(4)),
        4 => Some(comps),
        _ => None,
    }
}

/// A write mask: components in order, each at most once; `None` if invalid.
fn write_mask(s: &str, target: Target, address: bool) -> Option<String> {
    if address {
        return (s == "x").then(|| "x".to_string());
    }
    let order = if s.chars().all(|c| "xyzw".contains(c)) {
        "xyzw"
    } else if target == Target::Fragment && s.chars().all(|c| "rgba".contains(c)) {
        "rgba"
    } else {
        return None;
    };
    let mut last = None;
    let mut out = String::new();
    for c in s.chars() {
        let i = order.find(c)?;
        if last.is_some_and(|l| i <= l) {
            return None;
        }
        last = Some(i);
        out.push("xyzw".as_bytes()[i] as char);
    }
    (!out.is_empty()).then_some(out)
}

/// Names a program cannot declare: the instruction and declaration keywords and the
/// binding roots.
fn is_reserved(name: &str) -> bool {
    const WORDS: &[&str] = &[
        "ABS", "ADD", "ARL", "CMP", "COS", "DP3", "DP4", "DPH", "DST", "EX2", "EXP", "FLR", "FRC",
        "KIL", "LG2", "LIT", "LOG", "LRP", "MAD", "MAX", "MIN", "MOV", "MUL", "POW", "RCP", "RSQ",
        "SCS", "SGE", "SIN", "SLT", "SUB", "SWZ", "TEX", "TXB", "TXP", "XPD", "ADDRESS", "ALIAS",
        "ATTRIB", "END", "OPTION", "OUTPUT", "PARAM", "TEMP", "fragment", "program", "result",
        "state", "vertex", "texture",
    ];
    WORDS.contains(&name)
        || name
            .strip_suffix("_SAT")
            .is_some_and(|b| WORDS.contains(&b))
}
