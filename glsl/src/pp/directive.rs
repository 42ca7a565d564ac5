//! The directives: conditionals, `#define`/`#undef`, `#error`, `#pragma`, `#extension`,
//! `#version` and `#line`.

use super::expand::{user_macro, MacroKind, Mode};
use super::{expr, Pp};
use super::{
    Cond, CondState, Context, PpKind, PpToken, PragmaKind, Punct, Symbol, KNOWN_EXTENSIONS,
};
use crate::diag::{Diagnostic, Span};

/// Versions of desktop GLSL after 1.20: valid, but not implemented.
const LATER_VERSIONS: &[u32] = &[130, 140, 150, 330, 400, 410, 420, 430, 440, 450, 460];

impl Pp<'_, '_> {
    fn error(&mut self, span: Span, msg: impl Into<String>) {
        self.diags.push(Diagnostic::error(span, msg));
    }

    fn warning(&mut self, span: Span, msg: impl Into<String>) {
        self.diags.push(Diagnostic::warning(span, msg));
    }

    fn name(&self, sym: Symbol) -> &str {
        self.interner.get(sym)
    }

    /// Reports tokens after the end of a directive.
    fn no_extra(&mut self, rest: &[PpToken], directive: &str) {
        if let Some(t) = rest.first() {
            let span = t.span.to(rest[rest.len() - 1].span);
            self.error(
                span,
                format!("extra tokens at end of #{directive} directive"),
            );
        }
    }

    /// Executes the directive introduced by `hash`.
    pub(super) fn directive(&mut self, hash: PpToken) {
        let toks = self.line_tokens();
        let first = !self.content_seen;
        self.content_seen = true;
        let Some(&name) = toks.first() else {
            return;
        };
        let span = hash.span.to(name.span);
        if name.kind != PpKind::Ident {
            if !self.skipping() {
                let msg = format!(
                    "invalid preprocessing directive `#{}`",
                    name.text(&self.interner)
                );
                self.error(span, msg);
            }
            return;
        }
        let rest = &toks[1..];
        let directive = self.name(name.sym).to_owned();
        match directive.as_str() {
            "if" => self.dir_if(span, rest),
            "ifdef" | "ifndef" => self.dir_ifdef(span, rest, directive == "ifdef"),
            "elif" => self.dir_elif(span, rest),
            "else" => self.dir_else(span, rest),
            "endif" => self.dir_endif(span, rest),
            _ if self.skipping() => {}
            "define" => self.dir_define(span, rest),
            "undef" => self.dir_undef(span, rest),
            "error" => {
                let text = join(rest, &self.interner);
                self.error(span, format!("#error {text}").trim_end().to_owned());
            }
            "pragma" => self.dir_pragma(span, rest),
            "extension" => self.dir_extension(span, rest),
            "version" => self.dir_version(span, rest, first),
            "line" => self.dir_line(span, rest),
            other => {
                let msg = format!("invalid preprocessing directive `#{other}`");
                self.error(span, msg);
            }
        }
    }

    fn push_cond(&mut self, span: Span, value: bool) {
        self.conds.push(Cond {
            state: if value {
                CondState::Taking
            } else {
                CondState::SkipToElse
            },
            had_else: false,
            span,
        });
    }

    fn push_skipped(&mut self, span: Span) {
        self.conds.push(Cond {
            state: CondState::SkipToEnd,
            had_else: false,
            span,
        });
    }

    /// Evaluates a condition line; errors count as false.
    fn condition(&mut self, span: Span, rest: &[PpToken], directive: &str) -> bool {
        if rest.is_empty() {
            self.error(span, format!("#{directive} with no expression"));
            return false;
        }
        let toks = self.expand_line(rest, Mode::Condition);
        if self.fatal {
            return false;
        }
        if toks.is_empty() {
            self.error(span, format!("#{directive} with no expression"));
            return false;
        }
        expr::evaluate(&toks, &self.interner, self.diags).is_some_and(|v| v != 0)
    }

    /// Macro-expands the tokens of a directive line.
    fn expand_line(&mut self, toks: &[PpToken], mode: Mode) -> Vec<PpToken> {
        let floor = self.contexts.len();
        self.contexts.push(Context {
            toks: toks.into(),
            pos: 0,
            macro_id: None,
            span: None,
            lead: 0,
            barrier: true,
        });
        let mut v = Vec::new();
        while let Some(t) = self.next_expanded(Some(floor), mode) {
            v.push(t);
        }
        while self.contexts.len() > floor {
            if let Some(c) = self.contexts.pop() {
                if let Some(m) = c.macro_id {
                    self.macros[m].disabled = false;
                }
            }
        }
        v
    }

    fn dir_if(&mut self, span: Span, rest: &[PpToken]) {
        if self.skipping() {
            self.push_skipped(span);
        } else {
            let v = self.condition(span, rest, "if");
            self.push_cond(span, v);
        }
    }

    fn dir_ifdef(&mut self, span: Span, rest: &[PpToken], want_defined: bool) {
        if self.skipping() {
            self.push_skipped(span);
            return;
        }
        let d = if want_defined { "ifdef" } else { "ifndef" };
        let defined = match rest.first() {
            Some(t) if t.kind == PpKind::Ident => {
                self.no_extra(&rest[1..], d);
                self.lookup(t.sym).is_some()
            }
            _ => {
                self.error(span, format!("#{d} without a macro name"));
                false
            }
        };
        self.push_cond(span, defined == want_defined);
    }

    fn dir_elif(&mut self, span: Span, rest: &[PpToken]) {
        let Some(c) = self.conds.last().copied() else {
            self.error(span, "#elif without #if");
            return;
        };
        if c.had_else {
            self.error(span, "#elif after #else");
            return;
        }
        let state = match c.state {
            CondState::Taking => CondState::SkipToEnd,
            CondState::SkipToEnd => CondState::SkipToEnd,
            CondState::SkipToElse => {
                // Evaluated only now that no earlier group was taken.
                if self.condition(span, rest, "elif") {
                    CondState::Taking
                } else {
                    CondState::SkipToElse
                }
            }
        };
        if let Some(top) = self.conds.last_mut() {
            top.state = state;
        }
    }

    fn dir_else(&mut self, span: Span, rest: &[PpToken]) {
        let Some(c) = self.conds.last().copied() else {
            self.error(span, "#else without #if");
            return;
        };
        if c.had_else {
            self.error(span, "#else after #else");
            return;
        }
        let outer_active =
            self.conds.len() < 2 || self.conds[self.conds.len() - 2].state == CondState::Taking;
        if outer_active {
            self.no_extra(rest, "else");
        }
        if let Some(top) = self.conds.last_mut() {
            top.had_else = true;
            top.state = match top.state {
                CondState::SkipToElse => CondState::Taking,
                _ => CondState::SkipToEnd,
            };
        }
    }

    fn dir_endif(&mut self, span: Span, rest: &[PpToken]) {
        if self.conds.pop().is_none() {
            self.error(span, "#endif without #if");
            return;
        }
        if !self.skipping() {
            self.no_extra(rest, "endif");
        }
    }

    /// Checks a name being defined; false if it must not be.
    fn check_macro_name(&mut self, t: PpToken, what: &str) -> bool {
        let name = self.name(t.sym).to_owned();
        if name == "defined" {
            self.error(t.span, "`defined` cannot be used as a macro name");
            return false;
        }
        if name.starts_with("GL_") {
            self.error(
                t.span,
                format!("macro names starting with `GL_` are reserved and cannot be {what}"),
            );
            return false;
        }
        if name.contains("__") {
            self.warning(
                t.span,
                "macro names containing `__` are reserved for use by the implementation",
            );
        }
        true
    }

    fn dir_define(&mut self, span: Span, rest: &[PpToken]) {
        let Some(&name) = rest.first() else {
            self.error(span, "#define without a macro name");
            return;
        };
        if name.kind != PpKind::Ident {
            let msg = format!(
                "#define followed by `{}`, not a macro name",
                name.text(&self.interner)
            );
            self.error(name.span, msg);
            return;
        }
        if !self.check_macro_name(name, "defined") {
            return;
        }
        let mut i = 1;
        let mut params: Option<Vec<Symbol>> = None;
        if rest
            .get(1)
            .is_some_and(|t| t.is(Punct::LParen) && !t.space_before())
        {
            let mut ps = Vec::new();
            i = 2;
            if rest.get(i).is_some_and(|t| t.is(Punct::RParen)) {
                i += 1;
            } else {
                loop {
                    match rest.get(i) {
                        Some(t) if t.kind == PpKind::Ident => {
                            if ps.contains(&t.sym) {
                                let msg =
                                    format!("duplicate macro parameter `{}`", self.name(t.sym));
                                self.error(t.span, msg);
                                return;
                            }
                            ps.push(t.sym);
                        }
                        Some(t) => {
                            let msg = format!(
                                "expected a parameter name, found `{}`",
                                t.text(&self.interner)
                            );
                            self.error(t.span, msg);
                            return;
                        }
                        None => {
                            self.error(name.span, "missing `)` in macro parameter list");
                            return;
                        }
                    }
                    i += 1;
                    match rest.get(i) {
                        Some(t) if t.is(Punct::Comma) => i += 1,
                        Some(t) if t.is(Punct::RParen) => {
                            i += 1;
                            break;
                        }
                        Some(t) => {
                            let msg = format!(
                                "expected `,` or `)` in macro parameter list, found `{}`",
                                t.text(&self.interner)
                            );
                            self.error(t.span, msg);
                            return;
                        }
                        None => {
                            self.error(name.span, "missing `)` in macro parameter list");
                            return;
                        }
                    }
                }
            }
            if ps.len() > usize::from(u16::MAX - 1) {
                self.error(name.span, "too many macro parameters");
                return;
            }
            params = Some(ps);
        }
        let body: Vec<PpToken> = rest[i..].to_vec();
        if let Some(t) = body.iter().find(|t| t.is(Punct::Hash)) {
            self.error(
                t.span,
                "`#` is not allowed in a macro replacement list (GLSL has no stringification)",
            );
            return;
        }
        let paste_at_end = body.first().is_some_and(|t| t.is(Punct::HashHash))
            || body.last().is_some_and(|t| t.is(Punct::HashHash));
        if paste_at_end {
            self.error(
                span,
                "`##` cannot appear at either end of a macro replacement list",
            );
            return;
        }
        let kind = if params.is_some() {
            MacroKind::Function
        } else {
            MacroKind::Object
        };
        let m = user_macro(kind, params.unwrap_or_default(), body, name.span);
        if let Some(old) = self.lookup(name.sym) {
            if self.macros[old].same_as(&m) {
                return;
            }
            let prev = self.macros[old].def_span;
            let mut d = Diagnostic::error(
                name.span,
                format!("redefinition of macro `{}`", self.name(name.sym)),
            );
            if let Some(p) = prev {
                d = d.with_note(Some(p), "previous definition is here");
            }
            self.diags.push(d);
        }
        self.set_macro(name.sym, m);
    }

    fn dir_undef(&mut self, span: Span, rest: &[PpToken]) {
        let Some(&name) = rest.first().filter(|t| t.kind == PpKind::Ident) else {
            self.error(span, "#undef without a macro name");
            return;
        };
        self.no_extra(&rest[1..], "undef");
        if !self.check_macro_name(name, "undefined") {
            return;
        }
        self.remove_macro(name.sym);
    }

    fn dir_pragma(&mut self, span: Span, rest: &[PpToken]) {
        let words: Vec<&str> = rest.iter().map(|t| t.text(&self.interner)).collect();
        let kind = match words.as_slice() {
            ["debug", "(", "on" | "off", ")"] => PragmaKind::Debug,
            ["optimize", "(", "on" | "off", ")"] => PragmaKind::Optimize,
            ["STDGL", "invariant", "(", "all", ")"] => PragmaKind::InvariantAll,
            // Unknown pragmas are ignored (GLSL 1.20 section 3.3).
            _ => return,
        };
        if kind == PragmaKind::InvariantAll && self.version < 120 {
            self.warning(
                span,
                "`#pragma STDGL invariant(all)` requires GLSL 1.20; ignored",
            );
        }
        self.out.push(PpToken {
            kind: PpKind::Pragma(kind),
            sym: Symbol::EMPTY,
            span,
            flags: 0,
        });
    }

    fn dir_extension(&mut self, span: Span, rest: &[PpToken]) {
        // No macro expansion on #extension lines (GLSL 1.10 section 3.3).
        let ok = rest.len() == 3
            && rest[0].kind == PpKind::Ident
            && rest[1].is(Punct::Colon)
            && rest[2].kind == PpKind::Ident;
        if !ok {
            let at = rest.get(3).map_or(span, |t| t.span);
            self.error(
                at,
                "syntax error in #extension directive: expected `#extension name : behavior`",
            );
            return;
        }
        if self
            .out
            .iter()
            .any(|t| !matches!(t.kind, PpKind::Pragma(_)))
        {
            self.error(
                span,
                "#extension directive is not allowed in the middle of a shader",
            );
            return;
        }
        let name = self.name(rest[0].sym).to_owned();
        let behavior = self.name(rest[2].sym).to_owned();
        let (name_span, behavior_span) = (rest[0].span, rest[2].span);
        if !matches!(behavior.as_str(), "require" | "enable" | "warn" | "disable") {
            self.error(
                behavior_span,
                format!("unknown extension behavior `{behavior}`"),
            );
            return;
        }
        if name == "all" {
            match behavior.as_str() {
                "require" | "enable" => {
                    self.error(behavior_span, format!("cannot {behavior} all extensions"))
                }
                "disable" => self.extensions.clear(),
                _ => {
                    for e in KNOWN_EXTENSIONS {
                        if !self.extensions.iter().any(|x| x == e) {
                            self.extensions.push((*e).to_owned());
                        }
                    }
                }
            }
            return;
        }
        if !KNOWN_EXTENSIONS.contains(&name.as_str()) {
            let msg = format!("extension `{name}` is not supported");
            if behavior == "require" {
                self.error(name_span, msg);
            } else {
                self.warning(name_span, msg);
            }
            return;
        }
        if behavior == "disable" {
            self.extensions.retain(|x| *x != name);
        } else if !self.extensions.contains(&name) {
            self.extensions.push(name);
        }
    }

    fn dir_version(&mut self, span: Span, rest: &[PpToken], first: bool) {
        if !first {
            self.error(span, "#version must occur before anything else in the shader, except comments and white space");
            return;
        }
        let Some(&num) = rest.first().filter(|t| t.kind == PpKind::Number) else {
            self.error(span, "#version requires a version number");
            return;
        };
        let text = self.name(num.sym).to_owned();
        let value = if text.bytes().all(|b| b.is_ascii_digit())
            && !(text.len() > 1 && text.starts_with('0'))
        {
            text.parse::<u32>().ok()
        } else {
            None
        };
        let profile = rest
            .get(1)
            .map(|t| (t.text(&self.interner).to_owned(), t.span));
        if rest.len() > 2 {
            let s = rest[2].span;
            self.error(s, "extra tokens at end of #version directive");
            return;
        }
        let Some(v) = value else {
            self.error(num.span, format!("invalid GLSL version `{text}`"));
            return;
        };
        let es = profile.as_ref().is_some_and(|(p, _)| p == "es");
        if v == 100 || (es && matches!(v, 300 | 310 | 320)) {
            let name = if v == 100 {
                "1.00".to_owned()
            } else {
                format!("{}.{:02}", v / 100, v % 100)
            };
            self.error(
                num.span,
                format!("GLSL ES {name} is not supported by desktop OpenGL"),
            );
            return;
        }
        if LATER_VERSIONS.contains(&v) {
            self.diags.push(Diagnostic::unsupported(
                num.span,
                format!(
                    "GLSL {}.{:02} is not supported (Tessera implements GLSL 1.10 and 1.20)",
                    v / 100,
                    v % 100
                ),
            ));
            return;
        }
        if v != 110 && v != 120 {
            self.error(num.span, format!("invalid GLSL version {v}"));
            return;
        }
        if let Some((p, s)) = profile {
            self.error(s, format!("#version {v} does not take a profile (`{p}`)"));
            return;
        }
        self.version = v;
        self.set_version_macro(v);
    }

    fn dir_line(&mut self, span: Span, rest: &[PpToken]) {
        let toks = self.expand_line(rest, Mode::Text);
        if self.fatal {
            return;
        }
        let num = |t: &PpToken, pp: &Self| -> Option<u32> {
            if t.kind != PpKind::Number {
                return None;
            }
            expr::parse_int(pp.name(t.sym)).and_then(|v| u32::try_from(v).ok())
        };
        let line = toks.first().and_then(|t| num(t, self));
        let source = toks.get(1).map(|t| num(t, self));
        match (line, source, toks.len()) {
            (Some(l), None, 1) => self.scan.set_line(l.wrapping_add(1), None),
            (Some(l), Some(Some(s)), 2) => self.scan.set_line(l.wrapping_add(1), Some(s)),
            _ => self.error(
                span,
                "#line expects a line number and an optional source-string number",
            ),
        }
    }
}

/// The tokens of a directive as text, spaced as written.
fn join(toks: &[PpToken], interner: &super::Interner) -> String {
    let mut s = String::new();
    for (i, t) in toks.iter().enumerate() {
        if i > 0 && t.space_before() {
            s.push(' ');
        }
        s.push_str(t.text(interner));
    }
    s
}
