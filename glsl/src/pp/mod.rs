//! The GLSL 1.10/1.20 preprocessor (GLSL 1.20 specification, section 3.3).
//!
//! It turns the `glShaderSource` strings into one stream of preprocessing tokens with
//! locations, and reports the `#version` and the `#extension` state. Macros follow the C
//! rules: an expansion is rescanned with the macro's own name disabled ("painted blue"
//! tokens are never expanded again), function-like arguments are macro-expanded before
//! substitution unless they are operands of `##`, and `defined` is evaluated in `#if`
//! before expansion. GLSL differences: there is no `#` (stringification) operator, no
//! `#include`, no character or string literals; `__FILE__` is the source-string number.
//! Where the GLSL specification is silent we follow Mesa's glcpp, which piglit tests against:
//! `##` is accepted in 1.10/1.20, undefined identifiers in `#if` are 0, macro names with `__`
//! only warn while `GL_` names are an error, and `#extension` must precede all declarations.
//!
//! Resource limits are explicit: the number of tokens produced by macro expansion is bounded
//! by [`MAX_EXPANDED_TOKENS`], the nesting of macro calls inside macro arguments by
//! [`MAX_ARGUMENT_NESTING`] and the nesting of `#if` expressions by [`MAX_EXPR_NESTING`];
//! exceeding one reports a [`Kind::Limit`](crate::diag::Kind::Limit) error and stops
//! preprocessing (the output is then truncated and flagged in [`Preprocessed::truncated`]).
//!
//! Non-goals: GLSL 1.30+ preprocessor features (`#version 130` and later are reported as
//! unsupported), GLSL ES, `#include`.

mod directive;
mod expand;
mod expr;
mod scan;

use std::collections::HashMap;
use std::fmt;
use std::hash::{BuildHasherDefault, Hasher};
use std::rc::Rc;

use crate::diag::{Diagnostics, Span};
use expand::Macro;
use scan::{Raw, Scanner};

/// The most tokens that macro expansion may produce for one shader. Real shaders stay far
/// below; expansion bombs (`#define a1 a0 a0`, `#define a2 a1 a1`, ...) hit it quickly.
pub const MAX_EXPANDED_TOKENS: usize = 1 << 20;

/// The deepest nesting of macro invocations inside macro arguments (`f(f(f(...)))`), each of
/// which is expanded recursively.
pub const MAX_ARGUMENT_NESTING: u32 = 64;

/// The deepest nesting of parentheses and unary operators in an `#if` expression.
pub const MAX_EXPR_NESTING: u32 = 256;

/// The extensions this implementation knows, with the value of their predefined macro.
///
/// `GL_AMD_shader_trinary_minmax` adds `min3`, `max3` and `mid3` to shaders that enable it,
/// `GL_ARB_shader_texture_lod` the `*Lod` lookups to fragment shaders and the `*GradARB` ones.
/// `GL_ARB_draw_buffers` is core in OpenGL 2.0 (`gl_FragData` always exists) and
/// `GL_ARB_texture_rectangle` is always enabled in desktop GLSL (as in Mesa, the
/// `sampler2DRect` types are keywords whether or not the extension is named). Extensions not
/// listed here are unknown: `require` is an error, `enable`/`warn`/`disable` a warning.
pub const KNOWN_EXTENSIONS: &[&str] = &[
    "GL_AMD_shader_trinary_minmax",
    "GL_ARB_draw_buffers",
    "GL_ARB_shader_texture_lod",
    "GL_ARB_texture_rectangle",
];

/// An interned string: identifiers, numbers and other token spellings.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Symbol(pub u32);

impl Symbol {
    /// The empty string (the spelling of punctuators, which have their own enum).
    pub const EMPTY: Symbol = Symbol(0);
}

/// A hasher for short strings (FxHash); the interner needs no protection against collisions
/// chosen by an adversary: a shader is at most a few megabytes.
#[derive(Default)]
struct FxHasher(u64);

impl Hasher for FxHasher {
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut w = [0u8; 8];
            w[..chunk.len()].copy_from_slice(chunk);
            self.0 = (self.0.rotate_left(5) ^ u64::from_le_bytes(w))
                .wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
        }
    }

    fn write_u8(&mut self, i: u8) {
        self.0 = (self.0.rotate_left(5) ^ u64::from(i)).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }

    fn finish(&self) -> u64 {
        // The multiply leaves the low bits (the bucket index) poorly mixed; fold the high
        // bits in (the murmur3 finaliser's first half).
        let z = (self.0 ^ (self.0 >> 33)).wrapping_mul(0xff51_afd7_ed55_8ccd);
        z ^ (z >> 33)
    }
}

/// The string table of one compile. Symbols `1..=lex::WORDS.len()` are the GLSL keywords
/// and reserved words in the order of [`crate::lex`]'s table, so that classifying an
/// identifier is an array index. The words live in one process-wide table built on first
/// use; each compile's own table holds only the other spellings, so creating one costs no
/// allocation.
#[derive(Clone, Debug, Default)]
pub struct Interner {
    map: HashMap<Rc<str>, Symbol, BuildHasherDefault<FxHasher>>,
    /// Spellings of symbols `words().len() + 1 ..`.
    names: Vec<Rc<str>>,
}

type FxMap<K, V> = HashMap<K, V, BuildHasherDefault<FxHasher>>;

/// Word -> symbol for the GLSL words (symbol 0 is the empty string).
fn words() -> &'static FxMap<&'static str, Symbol> {
    static WORDS: std::sync::OnceLock<FxMap<&'static str, Symbol>> = std::sync::OnceLock::new();
    WORDS.get_or_init(|| {
        let mut m = FxMap::default();
        m.insert("", Symbol(0));
        for (i, (w, _)) in crate::lex::WORDS.iter().enumerate() {
            m.insert(*w, Symbol(i as u32 + 1));
        }
        m
    })
}

/// The number of symbols with a fixed meaning: the empty string and the words.
fn fixed() -> u32 {
    crate::lex::WORDS.len() as u32 + 1
}

impl Interner {
    /// A table holding the empty string and the GLSL words.
    pub fn new() -> Self {
        Self::default()
    }

    /// The symbol of `s`, adding it if needed.
    pub fn intern(&mut self, s: &str) -> Symbol {
        if let Some(sym) = self.lookup(s) {
            return sym;
        }
        let sym = Symbol(fixed() + self.names.len() as u32);
        let rc: Rc<str> = Rc::from(s);
        self.names.push(rc.clone());
        self.map.insert(rc, sym);
        sym
    }

    /// The symbol of `s` if it was interned.
    pub fn lookup(&self, s: &str) -> Option<Symbol> {
        words().get(s).or_else(|| self.map.get(s)).copied()
    }

    /// The string of `sym` (empty for a symbol of another table).
    pub fn get(&self, sym: Symbol) -> &str {
        match sym.0.checked_sub(fixed()) {
            Some(i) => self.names.get(i as usize).map_or("", |s| s),
            None => match sym.0.checked_sub(1) {
                Some(i) => crate::lex::WORDS.get(i as usize).map_or("", |w| w.0),
                None => "",
            },
        }
    }

    /// The number of symbols.
    pub fn len(&self) -> usize {
        fixed() as usize + self.names.len()
    }

    /// Whether the table is empty (never: it always holds the words).
    pub fn is_empty(&self) -> bool {
        false
    }
}

/// Operators and punctuation, including the reserved GLSL operators and the preprocessor's
/// `#` and `##`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum Punct {
    LParen,
    RParen,
    LBracket,
    RBracket,
    LBrace,
    RBrace,
    Dot,
    Comma,
    Semicolon,
    Colon,
    Question,
    Plus,
    Minus,
    Star,
    Slash,
    Percent,
    Lt,
    Gt,
    Le,
    Ge,
    EqEq,
    Ne,
    AndAnd,
    OrOr,
    XorXor,
    Bang,
    Tilde,
    Amp,
    Pipe,
    Caret,
    Shl,
    Shr,
    Assign,
    AddAssign,
    SubAssign,
    MulAssign,
    DivAssign,
    ModAssign,
    ShlAssign,
    ShrAssign,
    AndAssign,
    OrAssign,
    XorAssign,
    Inc,
    Dec,
    Hash,
    HashHash,
}

impl Punct {
    /// The spelling.
    pub fn as_str(self) -> &'static str {
        use Punct::*;
        match self {
            LParen => "(",
            RParen => ")",
            LBracket => "[",
            RBracket => "]",
            LBrace => "{",
            RBrace => "}",
            Dot => ".",
            Comma => ",",
            Semicolon => ";",
            Colon => ":",
            Question => "?",
            Plus => "+",
            Minus => "-",
            Star => "*",
            Slash => "/",
            Percent => "%",
            Lt => "<",
            Gt => ">",
            Le => "<=",
            Ge => ">=",
            EqEq => "==",
            Ne => "!=",
            AndAnd => "&&",
            OrOr => "||",
            XorXor => "^^",
            Bang => "!",
            Tilde => "~",
            Amp => "&",
            Pipe => "|",
            Caret => "^",
            Shl => "<<",
            Shr => ">>",
            Assign => "=",
            AddAssign => "+=",
            SubAssign => "-=",
            MulAssign => "*=",
            DivAssign => "/=",
            ModAssign => "%=",
            ShlAssign => "<<=",
            ShrAssign => ">>=",
            AndAssign => "&=",
            OrAssign => "|=",
            XorAssign => "^=",
            Inc => "++",
            Dec => "--",
            Hash => "#",
            HashHash => "##",
        }
    }
}

impl fmt::Display for Punct {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The `#pragma`s that the GLSL specification restricts to outside function definitions;
/// they are passed to the parser, which checks where they are. Other pragmas are ignored.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PragmaKind {
    /// `#pragma debug(on|off)`
    Debug,
    /// `#pragma optimize(on|off)`
    Optimize,
    /// `#pragma STDGL invariant(all)`
    InvariantAll,
}

/// What a preprocessing token is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PpKind {
    /// An identifier or keyword; the spelling is the token's symbol.
    Ident,
    /// A numeric literal as written (validated by the lexer); the spelling is the symbol.
    Number,
    /// An operator or punctuator.
    Punct(Punct),
    /// Characters outside the GLSL character set; the spelling is the symbol.
    Other,
    /// A `#pragma` the parser must place (see [`PragmaKind`]).
    Pragma(PragmaKind),
    /// Internal to macro expansion (an empty argument next to `##`); never in the output.
    Placemarker,
}

/// The token was preceded by white space or a comment.
pub(crate) const FLAG_SPACE: u8 = 1;
/// The token is the first on its line (only for tokens read from the source).
pub(crate) const FLAG_LINE_START: u8 = 2;
/// The token names a macro that was disabled when it was read: never expand it.
pub(crate) const FLAG_NO_EXPAND: u8 = 4;
/// A `##` from a macro definition (not one that came in through an argument).
pub(crate) const FLAG_PASTE_OP: u8 = 8;
/// The flags an expansion's first token inherits from the invocation.
pub(crate) const FLAG_LEAD: u8 = FLAG_SPACE | FLAG_LINE_START;

/// A preprocessing token.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PpToken {
    /// What it is.
    pub kind: PpKind,
    /// Its spelling, for identifiers, numbers and other characters.
    pub sym: Symbol,
    /// Where it was written, or for a token produced by a macro body, the macro invocation.
    pub span: Span,
    pub(crate) flags: u8,
}

impl PpToken {
    fn is(&self, p: Punct) -> bool {
        self.kind == PpKind::Punct(p)
    }

    /// Whether white space preceded the token.
    pub fn space_before(&self) -> bool {
        self.flags & FLAG_SPACE != 0
    }

    /// The spelling of the token.
    pub fn text<'i>(&self, interner: &'i Interner) -> &'i str {
        match self.kind {
            PpKind::Punct(p) => p.as_str(),
            PpKind::Pragma(_) | PpKind::Placemarker => "",
            _ => interner.get(self.sym),
        }
    }
}

/// The result of preprocessing one shader.
#[derive(Clone, Debug)]
pub struct Preprocessed {
    /// The tokens after directives and macro expansion.
    pub tokens: Vec<PpToken>,
    /// The `#version` in effect: 110 or 120 (110 when absent or invalid).
    pub version: u32,
    /// Extensions enabled by `#extension` (`require`, `enable` or `warn`), in order.
    pub extensions: Vec<String>,
    /// The spellings of the tokens.
    pub interner: Interner,
    /// A resource limit stopped preprocessing: `tokens` is incomplete.
    pub truncated: bool,
}

impl Preprocessed {
    /// The output as text, for tests and tools (`cpp`-like): a token that began a source
    /// line begins an output line (a macro expansion takes the place of its invocation);
    /// tokens are separated by a space where the source had one or where they would
    /// otherwise run together.
    pub fn text(&self) -> String {
        let mut out = String::new();
        let mut prev: Option<&PpToken> = None;
        for t in &self.tokens {
            if matches!(t.kind, PpKind::Pragma(_)) {
                continue;
            }
            let s = t.text(&self.interner);
            if let Some(p) = prev {
                if t.flags & FLAG_LINE_START != 0 {
                    out.push('\n');
                } else if t.space_before() || glue(p.text(&self.interner), s) {
                    out.push(' ');
                }
            }
            out.push_str(s);
            prev = Some(t);
        }
        out
    }
}

/// Whether two spellings written without a space would lex as something else.
fn glue(a: &str, b: &str) -> bool {
    let (Some(x), Some(y)) = (a.chars().last(), b.chars().next()) else {
        return false;
    };
    let word = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '.';
    (word(x) && word(y))
        || (!word(x) && !word(y) && "<>=!&|^+-*/%#".contains(x) && "<>=&|^+-=#*/".contains(y))
}

/// Preprocesses the source strings of one shader (`glShaderSource` with `count` strings:
/// they are concatenated, but locations give each string its own number and line count).
pub fn preprocess(sources: &[&str], diags: &mut Diagnostics) -> Preprocessed {
    let total: usize = sources.iter().map(|s| s.len()).sum();
    let mut text = Vec::with_capacity(total);
    let mut starts = Vec::with_capacity(sources.len().saturating_sub(1));
    for (i, s) in sources.iter().enumerate() {
        if i > 0 {
            starts.push(text.len());
        }
        text.extend_from_slice(s.as_bytes());
    }
    let mut pp = Pp::new(Scanner::new(&text, starts), diags);
    pp.run();
    pp.finish()
}

/// Well-known symbols, interned once per compile.
struct Syms {
    defined: Symbol,
    line: Symbol,
    file: Symbol,
    version: Symbol,
    zero: Symbol,
    one: Symbol,
}

/// The state of an `#if` group.
#[derive(Clone, Copy, Debug, PartialEq)]
enum CondState {
    /// This group is being processed.
    Taking,
    /// No group of this `#if` has been taken yet: a later `#elif`/`#else` may be.
    SkipToElse,
    /// A group was taken already, or the whole `#if` is inside a skipped group.
    SkipToEnd,
}

#[derive(Clone, Copy, Debug)]
struct Cond {
    state: CondState,
    had_else: bool,
    span: Span,
}

/// A token list being read during macro expansion.
struct Context {
    toks: Rc<[PpToken]>,
    pos: usize,
    /// The macro whose expansion this is; it stays disabled while the context is live.
    macro_id: Option<usize>,
    /// For object-like macros: every token takes the invocation's location.
    span: Option<Span>,
    /// The white-space and line-start flags of the invocation, given to the first token.
    lead: u8,
    /// Reading stops here instead of popping (argument pre-expansion and `#if` lines).
    barrier: bool,
}

/// The preprocessor state.
pub(crate) struct Pp<'s, 'd> {
    scan: Scanner<'s>,
    interner: Interner,
    diags: &'d mut Diagnostics,
    syms: Syms,
    macros: Vec<Macro>,
    /// Symbol index -> index into `macros` of the current definition.
    macro_of: Vec<u32>,
    contexts: Vec<Context>,
    /// A directive `#` seen while looking ahead; it is processed at the next normal read.
    base_pending: Option<PpToken>,
    conds: Vec<Cond>,
    out: Vec<PpToken>,
    version: u32,
    extensions: Vec<String>,
    /// Anything (a token or a directive) has been seen: `#version` is too late now.
    content_seen: bool,
    /// Tokens budget used by macro expansion.
    expanded: usize,
    arg_depth: u32,
    /// A limit was hit; stop.
    fatal: bool,
}

impl<'s, 'd> Pp<'s, 'd> {
    fn new(scan: Scanner<'s>, diags: &'d mut Diagnostics) -> Self {
        let mut interner = Interner::new();
        let syms = Syms {
            defined: interner.intern("defined"),
            line: interner.intern("__LINE__"),
            file: interner.intern("__FILE__"),
            version: interner.intern("__VERSION__"),
            zero: interner.intern("0"),
            one: interner.intern("1"),
        };
        let mut pp = Pp {
            scan,
            interner,
            diags,
            syms,
            macros: Vec::new(),
            macro_of: Vec::new(),
            contexts: Vec::new(),
            base_pending: None,
            conds: Vec::new(),
            out: Vec::new(),
            version: 110,
            extensions: Vec::new(),
            content_seen: false,
            expanded: 0,
            arg_depth: 0,
            fatal: false,
        };
        pp.define_predefined();
        pp
    }

    /// Reads the whole input.
    fn run(&mut self) {
        while let Some(t) = self.next_expanded(None, expand::Mode::Text) {
            self.out.push(t);
        }
        if !self.fatal {
            for c in std::mem::take(&mut self.conds) {
                self.diags
                    .push(crate::diag::Diagnostic::error(c.span, "unterminated #if"));
            }
        }
    }

    fn finish(self) -> Preprocessed {
        Preprocessed {
            tokens: self.out,
            version: self.version,
            extensions: self.extensions,
            interner: self.interner,
            truncated: self.fatal,
        }
    }

    fn skipping(&self) -> bool {
        self.conds
            .last()
            .is_some_and(|c| c.state != CondState::Taking)
    }

    /// The next token of the source itself. In `guarded` mode (looking for a macro's `(` or
    /// collecting its arguments) a directive ends the read and is kept for later; otherwise
    /// directives are executed and skipped groups dropped.
    fn base_next(&mut self, guarded: bool) -> Option<PpToken> {
        loop {
            if self.fatal {
                return None;
            }
            let raw = match self.base_pending.take() {
                Some(t) => Raw::Tok(t),
                None => self.scan.next(&mut self.interner, self.diags),
            };
            match raw {
                Raw::Eof => return None,
                Raw::Newline => {}
                Raw::Tok(t) if t.is(Punct::Hash) && t.flags & FLAG_LINE_START != 0 => {
                    if guarded {
                        self.base_pending = Some(t);
                        return None;
                    }
                    self.directive(t);
                }
                Raw::Tok(t) => {
                    if !self.skipping() {
                        self.content_seen = true;
                        return Some(t);
                    }
                }
            }
        }
    }

    /// The rest of the current line, for a directive.
    fn line_tokens(&mut self) -> Vec<PpToken> {
        let mut v = Vec::new();
        loop {
            match self.scan.next(&mut self.interner, self.diags) {
                Raw::Tok(t) => v.push(t),
                Raw::Newline | Raw::Eof => return v,
            }
        }
    }
}
