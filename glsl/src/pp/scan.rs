//! The character level of the preprocessor: line splicing, comments, locations and
//! preprocessing tokens.
//!
//! The scanner reads the concatenation of all source strings. Locations follow the GL
//! convention: each string starts at line 1 of source `i`; `#line` changes both numbers
//! through [`Scanner::set_line`]. A backslash followed by a newline is removed before anything
//! else (so a `//` comment ending in `\` continues on the next line, as the GLSL and C
//! specifications and Mesa agree), and each comment counts as one space.

use super::{Interner, PpKind, PpToken, Punct, Symbol, FLAG_LINE_START, FLAG_SPACE};
use crate::diag::{Diagnostic, Diagnostics, Loc, Span};

/// One result of [`Scanner::next`].
pub(crate) enum Raw {
    /// A preprocessing token.
    Tok(PpToken),
    /// The end of a line (outside comments).
    Newline,
    /// The end of the input.
    Eof,
}

/// Splits the source text into preprocessing tokens and newlines.
pub(crate) struct Scanner<'a> {
    text: &'a [u8],
    pos: usize,
    /// Byte offsets at which source strings 1, 2, ... begin.
    starts: Vec<usize>,
    /// The next entry of `starts` not yet reached.
    next_start: usize,
    loc: Loc,
    /// Only white space and comments since the last newline.
    line_start: bool,
    scratch: Vec<u8>,
}

impl<'a> Scanner<'a> {
    /// A scanner over `text`, where source string `i + 1` begins at byte `starts[i]`.
    pub(crate) fn new(text: &'a [u8], starts: Vec<usize>) -> Self {
        let mut s = Scanner {
            text,
            pos: 0,
            starts,
            next_start: 0,
            loc: Loc {
                source: 0,
                line: 1,
                col: 1,
            },
            line_start: true,
            scratch: Vec::new(),
        };
        s.sync();
        s
    }

    /// Makes the next line line number `line` of source `source` (the `#line` directive).
    pub(crate) fn set_line(&mut self, line: u32, source: Option<u32>) {
        self.loc.line = line;
        if let Some(s) = source {
            self.loc.source = s;
        }
    }

    /// Enters a new source string when its first byte is reached.
    fn sync(&mut self) {
        while self.next_start < self.starts.len() && self.starts[self.next_start] <= self.pos {
            self.next_start += 1;
            self.loc = Loc {
                source: self.next_start as u32,
                line: 1,
                col: 1,
            };
        }
    }

    /// The length of the line splice (backslash-newline) at raw offset `at`, or 0.
    fn splice_len(&self, at: usize) -> usize {
        if self.text.get(at) != Some(&b'\\') {
            return 0;
        }
        match (self.text.get(at + 1), self.text.get(at + 2)) {
            (Some(b'\r'), Some(b'\n')) => 3,
            (Some(b'\n' | b'\r'), _) => 2,
            _ => 0,
        }
    }

    /// The current byte after removing line splices.
    fn peek(&mut self) -> Option<u8> {
        loop {
            let n = self.splice_len(self.pos);
            if n == 0 {
                return self.text.get(self.pos).copied();
            }
            self.pos += n;
            self.loc.line = self.loc.line.wrapping_add(1);
            self.loc.col = 1;
            self.sync();
        }
    }

    /// The byte `n` logical characters after the current one (splices skipped), without
    /// consuming anything. `peek` must have been called first.
    fn peek_at(&self, n: usize) -> Option<u8> {
        let mut at = self.pos;
        for _ in 0..n {
            at += 1;
            loop {
                let s = self.splice_len(at);
                if s == 0 {
                    break;
                }
                at += s;
            }
        }
        self.text.get(at).copied()
    }

    /// Consumes the current byte (as returned by `peek`).
    fn bump(&mut self) {
        let Some(&b) = self.text.get(self.pos) else {
            return;
        };
        self.pos += 1;
        match b {
            b'\n' => {
                self.loc.line = self.loc.line.wrapping_add(1);
                self.loc.col = 1;
            }
            b'\r' => {
                if self.text.get(self.pos) == Some(&b'\n') {
                    self.pos += 1;
                }
                self.loc.line = self.loc.line.wrapping_add(1);
                self.loc.col = 1;
            }
            // Columns count characters, not UTF-8 continuation bytes.
            _ if b & 0xC0 != 0x80 => self.loc.col = self.loc.col.wrapping_add(1),
            _ => {}
        }
        self.sync();
    }

    /// Consumes the current byte and records it in `scratch`.
    fn take(&mut self) {
        if let Some(b) = self.peek() {
            self.scratch.push(b);
        }
        self.bump();
    }

    /// The next token, newline or end of input.
    pub(crate) fn next(&mut self, interner: &mut Interner, diags: &mut Diagnostics) -> Raw {
        let mut space = false;
        loop {
            match self.peek() {
                None => return Raw::Eof,
                Some(b' ' | b'\t' | 0x0b | 0x0c) => {
                    self.bump();
                    space = true;
                }
                Some(b'\n' | b'\r') => {
                    self.bump();
                    self.line_start = true;
                    return Raw::Newline;
                }
                Some(b'/') if self.peek_at(1) == Some(b'/') => {
                    while !matches!(self.peek(), None | Some(b'\n' | b'\r')) {
                        self.bump();
                    }
                    space = true;
                }
                Some(b'/') if self.peek_at(1) == Some(b'*') => {
                    let start = self.loc;
                    self.bump();
                    self.bump();
                    loop {
                        match self.peek() {
                            None => {
                                diags.push(Diagnostic::error(
                                    Span {
                                        start,
                                        end: self.loc,
                                    },
                                    "unterminated comment",
                                ));
                                return Raw::Eof;
                            }
                            Some(b'*') if self.peek_at(1) == Some(b'/') => {
                                self.bump();
                                self.bump();
                                break;
                            }
                            Some(_) => self.bump(),
                        }
                    }
                    space = true;
                }
                Some(_) => break,
            }
        }
        let start = self.loc;
        let mut flags = 0;
        if space {
            flags |= FLAG_SPACE;
        }
        if self.line_start {
            flags |= FLAG_LINE_START;
        }
        self.line_start = false;
        let (kind, sym) = self.token(interner);
        Raw::Tok(PpToken {
            kind,
            sym,
            span: Span {
                start,
                end: self.loc,
            },
            flags,
        })
    }

    /// Scans one token starting at the current (non-space) byte.
    fn token(&mut self, interner: &mut Interner) -> (PpKind, Symbol) {
        self.scratch.clear();
        let Some(c) = self.peek() else {
            return (PpKind::Other, Symbol::EMPTY);
        };
        if c.is_ascii_alphabetic() || c == b'_' {
            while matches!(self.peek(), Some(b) if b.is_ascii_alphanumeric() || b == b'_') {
                self.take();
            }
            return (PpKind::Ident, self.intern_scratch(interner));
        }
        if c.is_ascii_digit() || (c == b'.' && self.peek_at(1).is_some_and(|b| b.is_ascii_digit()))
        {
            self.number();
            return (PpKind::Number, self.intern_scratch(interner));
        }
        if let Some(p) = self.punct() {
            return (PpKind::Punct(p), Symbol::EMPTY);
        }
        // Anything else is not part of the GLSL character set; a run of such characters is
        // one token so that `"abc"` or `@@@` gives one diagnostic, not one per character.
        loop {
            self.take();
            match self.peek() {
                Some(b) if is_other(b) && self.splice_len(self.pos) == 0 => {}
                _ => break,
            }
        }
        (PpKind::Other, self.intern_scratch(interner))
    }

    fn intern_scratch(&self, interner: &mut Interner) -> Symbol {
        interner.intern(&String::from_utf8_lossy(&self.scratch))
    }

    /// A numeric literal as GLSL spells it (`0x1F`, `017`, `1.5e-3`, `.5`, `2.`), followed by
    /// any letters, digits and underscores glued to it (suffixes, or garbage such as `0xg`
    /// that the lexer then reports as one invalid literal).
    fn number(&mut self) {
        let is_hex = self.peek() == Some(b'0')
            && matches!(self.peek_at(1), Some(b'x' | b'X'))
            && self.peek_at(2).is_some_and(|b| b.is_ascii_hexdigit());
        if is_hex {
            self.take();
            self.take();
        } else {
            while self.peek().is_some_and(|b| b.is_ascii_digit()) {
                self.take();
            }
            if self.peek() == Some(b'.') {
                self.take();
                while self.peek().is_some_and(|b| b.is_ascii_digit()) {
                    self.take();
                }
            }
            if matches!(self.peek(), Some(b'e' | b'E')) {
                let exp = match self.peek_at(1) {
                    Some(b'+' | b'-') => self.peek_at(2).is_some_and(|b| b.is_ascii_digit()),
                    Some(b) => b.is_ascii_digit(),
                    None => false,
                };
                if exp {
                    self.take();
                    if matches!(self.peek(), Some(b'+' | b'-')) {
                        self.take();
                    }
                }
            }
        }
        while matches!(self.peek(), Some(b) if b.is_ascii_alphanumeric() || b == b'_') {
            self.take();
        }
    }

    /// The longest punctuator at the current byte.
    fn punct(&mut self) -> Option<Punct> {
        let c0 = self.peek()?;
        let c1 = self.peek_at(1);
        let c2 = self.peek_at(2);
        let (p, len) = match (c0, c1, c2) {
            (b'<', Some(b'<'), Some(b'=')) => (Punct::ShlAssign, 3),
            (b'>', Some(b'>'), Some(b'=')) => (Punct::ShrAssign, 3),
            (b'<', Some(b'<'), _) => (Punct::Shl, 2),
            (b'>', Some(b'>'), _) => (Punct::Shr, 2),
            (b'<', Some(b'='), _) => (Punct::Le, 2),
            (b'>', Some(b'='), _) => (Punct::Ge, 2),
            (b'=', Some(b'='), _) => (Punct::EqEq, 2),
            (b'!', Some(b'='), _) => (Punct::Ne, 2),
            (b'&', Some(b'&'), _) => (Punct::AndAnd, 2),
            (b'|', Some(b'|'), _) => (Punct::OrOr, 2),
            (b'^', Some(b'^'), _) => (Punct::XorXor, 2),
            (b'+', Some(b'+'), _) => (Punct::Inc, 2),
            (b'-', Some(b'-'), _) => (Punct::Dec, 2),
            (b'+', Some(b'='), _) => (Punct::AddAssign, 2),
            (b'-', Some(b'='), _) => (Punct::SubAssign, 2),
            (b'*', Some(b'='), _) => (Punct::MulAssign, 2),
            (b'/', Some(b'='), _) => (Punct::DivAssign, 2),
            (b'%', Some(b'='), _) => (Punct::ModAssign, 2),
            (b'&', Some(b'='), _) => (Punct::AndAssign, 2),
            (b'|', Some(b'='), _) => (Punct::OrAssign, 2),
            (b'^', Some(b'='), _) => (Punct::XorAssign, 2),
            (b'#', Some(b'#'), _) => (Punct::HashHash, 2),
            (b'(', ..) => (Punct::LParen, 1),
            (b')', ..) => (Punct::RParen, 1),
            (b'[', ..) => (Punct::LBracket, 1),
            (b']', ..) => (Punct::RBracket, 1),
            (b'{', ..) => (Punct::LBrace, 1),
            (b'}', ..) => (Punct::RBrace, 1),
            (b'.', ..) => (Punct::Dot, 1),
            (b',', ..) => (Punct::Comma, 1),
            (b';', ..) => (Punct::Semicolon, 1),
            (b':', ..) => (Punct::Colon, 1),
            (b'?', ..) => (Punct::Question, 1),
            (b'+', ..) => (Punct::Plus, 1),
            (b'-', ..) => (Punct::Minus, 1),
            (b'*', ..) => (Punct::Star, 1),
            (b'/', ..) => (Punct::Slash, 1),
            (b'%', ..) => (Punct::Percent, 1),
            (b'<', ..) => (Punct::Lt, 1),
            (b'>', ..) => (Punct::Gt, 1),
            (b'=', ..) => (Punct::Assign, 1),
            (b'!', ..) => (Punct::Bang, 1),
            (b'~', ..) => (Punct::Tilde, 1),
            (b'&', ..) => (Punct::Amp, 1),
            (b'|', ..) => (Punct::Pipe, 1),
            (b'^', ..) => (Punct::Caret, 1),
            (b'#', ..) => (Punct::Hash, 1),
            _ => return None,
        };
        for _ in 0..len {
            self.peek();
            self.bump();
        }
        Some(p)
    }
}

/// Bytes outside the GLSL character set (and not white space).
fn is_other(b: u8) -> bool {
    !(b.is_ascii_alphanumeric() || b"_ \t\x0b\x0c\r\n()[]{}.,;:?+-*/%<>=!~&|^#".contains(&b))
}
