//! Macro definitions and expansion.
//!
//! Expansion works on a stack of token lists ("contexts"), as in GCC's cpplib: expanding a
//! macro pushes its replacement, which is then rescanned with the macro disabled until the
//! context is exhausted and popped. An identifier read while its macro is disabled is
//! painted ([`FLAG_NO_EXPAND`]) and stays unexpandable for good. Arguments are pre-expanded
//! by pushing them as a context with a barrier, so that their expansion cannot read past
//! the argument but still sees which macros are disabled.

use std::rc::Rc;

use super::{
    Context, PpKind, PpToken, Punct, Symbol, FLAG_LEAD, FLAG_NO_EXPAND, FLAG_PASTE_OP, FLAG_SPACE,
    MAX_ARGUMENT_NESTING, MAX_EXPANDED_TOKENS,
};
use super::{Interner, Pp};
use crate::diag::{Diagnostic, Span};

/// The kinds of macro.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum MacroKind {
    Object,
    Function,
    /// `__LINE__`
    Line,
    /// `__FILE__`
    File,
}

/// A macro definition.
#[derive(Clone, Debug)]
pub(crate) struct Macro {
    pub(crate) kind: MacroKind,
    pub(crate) params: Vec<Symbol>,
    pub(crate) body: Rc<[PpToken]>,
    /// For each body token, the index of the parameter it names, or `u16::MAX`.
    pub(crate) param_at: Rc<[u16]>,
    /// The body contains a `##` operator.
    pub(crate) has_paste: bool,
    /// Where it was defined (`None` for predefined macros).
    pub(crate) def_span: Option<Span>,
    /// It is being expanded: its name is not replaced again.
    pub(crate) disabled: bool,
}

impl Macro {
    /// The same definition, as C and GLSL define redefinition: same kind, same parameter
    /// names, same replacement tokens with white space in the same places.
    pub(crate) fn same_as(&self, other: &Macro) -> bool {
        self.kind == other.kind
            && self.params == other.params
            && self.body.len() == other.body.len()
            && self
                .body
                .iter()
                .zip(other.body.iter())
                .enumerate()
                .all(|(i, (a, b))| {
                    a.kind == b.kind
                        && a.sym == b.sym
                        && (i == 0 || a.space_before() == b.space_before())
                })
    }
}

/// How `defined` is treated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Mode {
    /// Ordinary text: `defined` is an identifier.
    Text,
    /// An `#if`/`#elif` line: `defined X` becomes 0 or 1.
    Condition,
}

const NOT_PARAM: u16 = u16::MAX;
const NO_MACRO: u32 = u32::MAX;

impl Pp<'_, '_> {
    /// Defines `__LINE__`, `__FILE__`, `__VERSION__` and the extension macros.
    pub(super) fn define_predefined(&mut self) {
        let line = self.syms.line;
        let file = self.syms.file;
        self.set_macro(line, builtin(MacroKind::Line, Vec::new()));
        self.set_macro(file, builtin(MacroKind::File, Vec::new()));
        self.set_version_macro(110);
        let one = self.number_token(self.syms.one, Span::default());
        for ext in super::KNOWN_EXTENSIONS {
            let sym = self.interner.intern(ext);
            self.set_macro(sym, builtin(MacroKind::Object, vec![one]));
        }
    }

    /// (Re)defines `__VERSION__`.
    pub(super) fn set_version_macro(&mut self, version: u32) {
        let sym = self.interner.intern(&version.to_string());
        let tok = self.number_token(sym, Span::default());
        let v = self.syms.version;
        self.set_macro(v, builtin(MacroKind::Object, vec![tok]));
    }

    pub(super) fn number_token(&self, sym: Symbol, span: Span) -> PpToken {
        PpToken {
            kind: PpKind::Number,
            sym,
            span,
            flags: 0,
        }
    }

    /// The current definition of `sym`.
    pub(super) fn lookup(&self, sym: Symbol) -> Option<usize> {
        match self.macro_of.get(sym.0 as usize) {
            Some(&m) if m != NO_MACRO => Some(m as usize),
            _ => None,
        }
    }

    pub(super) fn set_macro(&mut self, sym: Symbol, m: Macro) {
        let i = sym.0 as usize;
        if self.macro_of.len() <= i {
            self.macro_of.resize(i + 1, NO_MACRO);
        }
        self.macro_of[i] = self.macros.len() as u32;
        self.macros.push(m);
    }

    pub(super) fn remove_macro(&mut self, sym: Symbol) {
        if let Some(slot) = self.macro_of.get_mut(sym.0 as usize) {
            *slot = NO_MACRO;
        }
    }

    /// Counts `n` more tokens of expansion; false (and a limit error) past the budget.
    fn charge(&mut self, n: usize, span: Span) -> bool {
        self.expanded = self.expanded.saturating_add(n);
        if self.expanded > MAX_EXPANDED_TOKENS && !self.fatal {
            self.diags.push(Diagnostic::limit(
                span,
                format!("macro expansion produces more than {MAX_EXPANDED_TOKENS} tokens"),
            ));
            self.fatal = true;
        }
        !self.fatal
    }

    fn push_context(
        &mut self,
        toks: Rc<[PpToken]>,
        macro_id: Option<usize>,
        span: Option<Span>,
        lead: u8,
    ) {
        if let Some(m) = macro_id {
            self.macros[m].disabled = true;
        }
        self.contexts.push(Context {
            toks,
            pos: 0,
            macro_id,
            span,
            lead,
            barrier: false,
        });
    }

    /// Puts one token back in front of the input.
    fn push_back(&mut self, t: PpToken) {
        let lead = t.flags & FLAG_LEAD;
        self.push_context(Rc::from([t]), None, None, lead);
    }

    fn pop_context(&mut self) {
        if let Some(c) = self.contexts.pop() {
            if let Some(m) = c.macro_id {
                self.macros[m].disabled = false;
            }
        }
    }

    /// The next token without macro expansion. `floor` is the index of a barrier context
    /// below which reading must not go; `guarded` is passed to [`Pp::base_next`].
    pub(super) fn next_raw(&mut self, floor: Option<usize>, guarded: bool) -> Option<PpToken> {
        loop {
            let depth = self.contexts.len();
            if let Some(top) = self.contexts.last_mut() {
                if let Some(&t) = top.toks.get(top.pos) {
                    let mut t = t;
                    if let Some(s) = top.span {
                        t.span = s;
                    }
                    if top.pos == 0 {
                        t.flags = (t.flags & !FLAG_LEAD) | top.lead;
                    }
                    top.pos += 1;
                    return Some(t);
                }
                if top.barrier && floor == Some(depth - 1) {
                    return None;
                }
                self.pop_context();
                continue;
            }
            if floor.is_some() {
                return None;
            }
            return self.base_next(guarded);
        }
    }

    /// The next fully macro-expanded token.
    pub(super) fn next_expanded(&mut self, floor: Option<usize>, mode: Mode) -> Option<PpToken> {
        loop {
            if self.fatal {
                return None;
            }
            let mut t = self.next_raw(floor, false)?;
            if t.kind != PpKind::Ident || t.flags & FLAG_NO_EXPAND != 0 {
                return Some(t);
            }
            if mode == Mode::Condition && t.sym == self.syms.defined {
                return Some(self.eval_defined(t, floor));
            }
            let Some(mid) = self.lookup(t.sym) else {
                return Some(t);
            };
            if self.macros[mid].disabled {
                t.flags |= FLAG_NO_EXPAND;
                return Some(t);
            }
            let lead = t.flags & FLAG_LEAD;
            match self.macros[mid].kind {
                MacroKind::Line | MacroKind::File => {
                    let n = if self.macros[mid].kind == MacroKind::Line {
                        t.span.start.line
                    } else {
                        t.span.start.source
                    };
                    let sym = self.interner.intern(&n.to_string());
                    let mut r = self.number_token(sym, t.span);
                    r.flags = t.flags & FLAG_LEAD;
                    return Some(r);
                }
                MacroKind::Object => {
                    let (body, has_paste) =
                        (self.macros[mid].body.clone(), self.macros[mid].has_paste);
                    if !self.charge(body.len(), t.span) {
                        return None;
                    }
                    if has_paste {
                        let spanned: Vec<PpToken> = body
                            .iter()
                            .map(|b| PpToken { span: t.span, ..*b })
                            .collect();
                        let pasted = self.apply_pastes(spanned);
                        self.push_context(pasted.into(), Some(mid), None, lead);
                    } else {
                        self.push_context(body, Some(mid), Some(t.span), lead);
                    }
                }
                MacroKind::Function => {
                    match self.next_raw(floor, true) {
                        Some(p) if p.is(Punct::LParen) => {}
                        other => {
                            if let Some(p) = other {
                                self.push_back(p);
                            }
                            return Some(t);
                        }
                    }
                    let Some((args, close)) = self.collect_args(t, floor) else {
                        continue;
                    };
                    let call = t.span.to(close);
                    if let Some(result) = self.substitute(mid, args, t, call, mode) {
                        if !self.charge(result.len(), call) {
                            return None;
                        }
                        self.push_context(result.into(), Some(mid), None, lead);
                    }
                }
            }
        }
    }

    /// `defined X` or `defined ( X )` in a condition: a 0 or 1 token.
    fn eval_defined(&mut self, kw: PpToken, floor: Option<usize>) -> PpToken {
        let mut value = None;
        match self.next_raw(floor, true) {
            Some(t) if t.kind == PpKind::Ident => value = Some(self.lookup(t.sym).is_some()),
            Some(t) if t.is(Punct::LParen) => {
                if let Some(id) = self
                    .next_raw(floor, true)
                    .filter(|t| t.kind == PpKind::Ident)
                {
                    if self
                        .next_raw(floor, true)
                        .is_some_and(|t| t.is(Punct::RParen))
                    {
                        value = Some(self.lookup(id.sym).is_some());
                    }
                }
            }
            _ => {}
        }
        let v = value.unwrap_or_else(|| {
            self.diags.push(Diagnostic::error(
                kw.span,
                "`defined` must be followed by a macro name",
            ));
            false
        });
        let sym = if v { self.syms.one } else { self.syms.zero };
        self.number_token(sym, kw.span)
    }

    /// Reads the arguments of a function-like macro call whose `(` was just read. Returns
    /// the arguments and the span of the closing parenthesis.
    fn collect_args(
        &mut self,
        name: PpToken,
        floor: Option<usize>,
    ) -> Option<(Vec<Vec<PpToken>>, Span)> {
        let mut args = vec![Vec::new()];
        let mut depth = 1u32;
        loop {
            let Some(t) = self.next_raw(floor, true) else {
                let msg = format!(
                    "unterminated argument list invoking macro `{}`",
                    self.interner.get(name.sym)
                );
                self.diags.push(Diagnostic::error(name.span, msg));
                return None;
            };
            match t.kind {
                PpKind::Punct(Punct::LParen) => depth += 1,
                PpKind::Punct(Punct::RParen) => {
                    depth -= 1;
                    if depth == 0 {
                        return Some((args, t.span));
                    }
                }
                PpKind::Punct(Punct::Comma) if depth == 1 => {
                    args.push(Vec::new());
                    continue;
                }
                _ => {}
            }
            if let Some(a) = args.last_mut() {
                a.push(t);
            }
        }
    }

    /// The replacement of a call of function-like macro `mid`, before rescanning.
    fn substitute(
        &mut self,
        mid: usize,
        mut args: Vec<Vec<PpToken>>,
        name: PpToken,
        call: Span,
        mode: Mode,
    ) -> Option<Vec<PpToken>> {
        let m = &self.macros[mid];
        let (body, param_at, nparams, has_paste) = (
            m.body.clone(),
            m.param_at.clone(),
            m.params.len(),
            m.has_paste,
        );
        if nparams == 0 && args.len() == 1 && args[0].is_empty() {
            args.clear();
        }
        if args.len() != nparams {
            let msg = format!(
                "macro `{}` takes {} argument{} but {} {} given",
                self.interner.get(name.sym),
                nparams,
                if nparams == 1 { "" } else { "s" },
                args.len(),
                if args.len() == 1 { "was" } else { "were" }
            );
            self.diags.push(Diagnostic::error(call, msg));
            return None;
        }
        let budget = MAX_EXPANDED_TOKENS.saturating_sub(self.expanded);
        let mut expanded: Vec<Option<Vec<PpToken>>> = vec![None; nparams];
        let mut out: Vec<PpToken> = Vec::with_capacity(body.len());
        for (i, bt) in body.iter().enumerate() {
            let p = param_at[i];
            if p == NOT_PARAM {
                let mut t = *bt;
                t.span = call;
                out.push(t);
                continue;
            }
            let p = p as usize;
            let pasted = (i > 0 && body[i - 1].flags & FLAG_PASTE_OP != 0)
                || body
                    .get(i + 1)
                    .is_some_and(|n| n.flags & FLAG_PASTE_OP != 0);
            let start = out.len();
            if pasted {
                if args[p].is_empty() {
                    out.push(PpToken {
                        kind: PpKind::Placemarker,
                        span: call,
                        ..*bt
                    });
                } else {
                    out.extend_from_slice(&args[p]);
                }
            } else {
                if expanded[p].is_none() {
                    let e = self.pre_expand(args[p].clone(), mode, call);
                    expanded[p] = Some(e);
                }
                if let Some(e) = &expanded[p] {
                    out.extend_from_slice(e);
                }
            }
            if let Some(first) = out.get_mut(start) {
                first.flags = (first.flags & !FLAG_SPACE) | (bt.flags & FLAG_SPACE);
            }
            if out.len() > budget {
                self.charge(out.len(), call);
                return None;
            }
            if self.fatal {
                return None;
            }
        }
        let out = if has_paste {
            self.apply_pastes(out)
        } else {
            out
        };
        Some(
            out.into_iter()
                .filter(|t| t.kind != PpKind::Placemarker)
                .collect(),
        )
    }

    /// Fully expands a macro argument in isolation.
    fn pre_expand(&mut self, arg: Vec<PpToken>, mode: Mode, call: Span) -> Vec<PpToken> {
        if arg.is_empty() {
            return arg;
        }
        if self.arg_depth >= MAX_ARGUMENT_NESTING {
            if !self.fatal {
                self.diags.push(Diagnostic::limit(
                    call,
                    format!("macro calls nested more than {MAX_ARGUMENT_NESTING} deep in macro arguments"),
                ));
                self.fatal = true;
            }
            return Vec::new();
        }
        self.arg_depth += 1;
        let floor = self.contexts.len();
        let lead = arg[0].flags & FLAG_LEAD;
        self.contexts.push(Context {
            toks: arg.into(),
            pos: 0,
            macro_id: None,
            span: None,
            lead,
            barrier: true,
        });
        let mut v = Vec::new();
        while let Some(t) = self.next_expanded(Some(floor), mode) {
            v.push(t);
        }
        while self.contexts.len() > floor {
            self.pop_context();
        }
        self.arg_depth -= 1;
        v
    }

    /// Performs the `##` operators of a replacement list.
    pub(super) fn apply_pastes(&mut self, toks: Vec<PpToken>) -> Vec<PpToken> {
        let mut out: Vec<PpToken> = Vec::with_capacity(toks.len());
        let mut it = toks.into_iter().peekable();
        while let Some(t) = it.next() {
            if t.flags & FLAG_PASTE_OP == 0 {
                out.push(t);
                continue;
            }
            let (Some(lhs), Some(rhs)) = (out.pop(), it.next()) else {
                continue;
            };
            match paste(&mut self.interner, lhs, rhs) {
                Some(p) => out.push(p),
                None => {
                    let msg = format!(
                        "pasting `{}` and `{}` does not give a valid preprocessing token",
                        lhs.text(&self.interner),
                        rhs.text(&self.interner)
                    );
                    self.diags.push(Diagnostic::error(lhs.span, msg));
                    out.push(lhs);
                    out.push(rhs);
                }
            }
        }
        out
    }
}

/// A predefined macro.
fn builtin(kind: MacroKind, body: Vec<PpToken>) -> Macro {
    let n = body.len();
    Macro {
        kind,
        params: Vec::new(),
        body: body.into(),
        param_at: vec![NOT_PARAM; n].into(),
        has_paste: false,
        def_span: None,
        disabled: false,
    }
}

/// Builds the body of a user macro: marks parameter references and `##` operators.
pub(crate) fn user_macro(
    kind: MacroKind,
    params: Vec<Symbol>,
    mut body: Vec<PpToken>,
    span: Span,
) -> Macro {
    let mut has_paste = false;
    let param_at: Vec<u16> = body
        .iter_mut()
        .map(|t| {
            if t.kind == PpKind::Punct(Punct::HashHash) {
                t.flags |= FLAG_PASTE_OP;
                has_paste = true;
            }
            if t.kind == PpKind::Ident {
                if let Some(i) = params.iter().position(|&p| p == t.sym) {
                    return i as u16;
                }
            }
            NOT_PARAM
        })
        .collect();
    Macro {
        kind,
        params,
        body: body.into(),
        param_at: param_at.into(),
        has_paste,
        def_span: Some(span),
        disabled: false,
    }
}

/// Pastes two tokens: their spellings, concatenated, must form exactly one token.
fn paste(interner: &mut Interner, lhs: PpToken, rhs: PpToken) -> Option<PpToken> {
    if rhs.kind == PpKind::Placemarker {
        return Some(lhs);
    }
    if lhs.kind == PpKind::Placemarker {
        return Some(PpToken {
            span: lhs.span,
            ..rhs
        });
    }
    let text = format!("{}{}", lhs.text(interner), rhs.text(interner));
    let mut diags = crate::diag::Diagnostics::default();
    let mut scan = super::scan::Scanner::new(text.as_bytes(), Vec::new());
    let super::scan::Raw::Tok(t) = scan.next(interner, &mut diags) else {
        return None;
    };
    let rest_empty = matches!(scan.next(interner, &mut diags), super::scan::Raw::Eof);
    if !rest_empty || t.flags & FLAG_SPACE != 0 || !diags.list.is_empty() || t.kind == PpKind::Other
    {
        return None;
    }
    Some(PpToken {
        kind: t.kind,
        sym: t.sym,
        span: lhs.span,
        flags: lhs.flags & FLAG_SPACE,
    })
}
