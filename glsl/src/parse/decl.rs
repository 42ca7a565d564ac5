//! Declarations: qualifiers, type specifiers, structs, variables and functions.

use super::expr::basic_type;
use super::{PResult, Parser, Reported};
use crate::ast::{
    ArraySpec, Declaration, ExternalDecl, FullType, FunctionDef, FunctionProto, Ident,
    InitDeclarator, Param, ParamDir, Storage, StructDef, StructField, TypeKind, TypeSpec,
    VarDeclList,
};
use crate::diag::Span;
use crate::lex::{Keyword, TokenKind};
use crate::pp::{Punct, Symbol};

/// Qualifiers as written before a type.
#[derive(Default)]
struct Quals {
    storage: Option<(Storage, Span)>,
    invariant: Option<Span>,
    dir: Option<(ParamDir, Span)>,
    /// The first qualifier.
    first: Option<Span>,
}

/// What a declaration turned out to be.
pub(super) enum Declared {
    Decl(Declaration),
    Function(FunctionDef),
    Prototype(FunctionProto),
}

impl Parser<'_> {
    /// The translation unit: external declarations up to the end of the input.
    pub(super) fn translation_unit(&mut self) {
        while self.kind() != TokenKind::Eof {
            if self.eat_punct(Punct::Semicolon) {
                // A stray `;` at global scope: accepted, as by Mesa.
                continue;
            }
            match self.external_declaration() {
                Ok(Some(d)) => {
                    for p in std::mem::take(&mut self.hoisted) {
                        self.decls.push(ExternalDecl::Prototype(p));
                    }
                    self.decls.push(d);
                }
                Ok(None) => {}
                Err(Reported) => self.recover_global(),
            }
        }
    }

    fn external_declaration(&mut self) -> PResult<Option<ExternalDecl>> {
        if let TokenKind::Reserved(sym) = self.kind() {
            if self.name_of(sym) == "precision" {
                return Ok(Some(ExternalDecl::Declaration(self.precision_statement())));
            }
            if !self.is_precision_qualifier() {
                // Reported by the lexer.
                return Err(Reported);
            }
        }
        if let TokenKind::Ident(sym) = self.kind() {
            if !self.scopes.is_type(sym) && !matches!(self.nth(1).kind, TokenKind::Ident(_)) {
                return Err(self.unexpected("a declaration"));
            }
        }
        Ok(Some(match self.declaration(true)? {
            Declared::Decl(d) => ExternalDecl::Declaration(d),
            Declared::Function(f) => ExternalDecl::Function(f),
            Declared::Prototype(p) => ExternalDecl::Prototype(p),
        }))
    }

    /// `precision mediump float;` (the words are reserved in GLSL 1.20 and the lexer has
    /// reported that): skipped to its `;`.
    pub(super) fn precision_statement(&mut self) -> Declaration {
        let start = self.span();
        while !matches!(
            self.kind(),
            TokenKind::Eof | TokenKind::Punct(Punct::Semicolon | Punct::RBrace)
        ) {
            self.bump();
        }
        self.eat_punct(Punct::Semicolon);
        Declaration::Precision(self.since(start))
    }

    pub(super) fn is_precision_qualifier(&self) -> bool {
        matches!(self.kind(), TokenKind::Reserved(s) if matches!(self.name_of(s), "lowp" | "mediump" | "highp"))
    }

    /// Whether the current tokens start a declaration rather than an expression.
    pub(super) fn starts_declaration(&self) -> bool {
        use Keyword as K;
        match self.kind() {
            TokenKind::Keyword(
                K::Const
                | K::Attribute
                | K::Uniform
                | K::Varying
                | K::Centroid
                | K::Invariant
                | K::In
                | K::Out
                | K::Inout
                | K::Struct,
            ) => true,
            TokenKind::Keyword(k) if basic_type(k).is_some() => !self.is_constructor_after_type(),
            TokenKind::Ident(s) if self.scopes.is_type(s) => !self.is_constructor_after_type(),
            // `B x;` with an unknown `B`: a declaration, reported as an unknown type.
            TokenKind::Ident(_) => matches!(self.nth(1).kind, TokenKind::Ident(_)),
            TokenKind::Reserved(_) => self.is_precision_qualifier(),
            _ => false,
        }
    }

    /// With a type name at the current token: is it followed by `(` or `[ ... ] (`?
    fn is_constructor_after_type(&self) -> bool {
        match self.nth(1).kind {
            TokenKind::Punct(Punct::LParen) => true,
            TokenKind::Punct(Punct::LBracket) => {
                let mut depth = 0usize;
                let mut i = 1;
                loop {
                    match self.nth(i).kind {
                        TokenKind::Punct(Punct::LBracket) => depth += 1,
                        TokenKind::Punct(Punct::RBracket) => {
                            depth -= 1;
                            if depth == 0 {
                                return self.nth(i + 1).kind == TokenKind::Punct(Punct::LParen);
                            }
                        }
                        TokenKind::Eof => return false,
                        _ => {}
                    }
                    i += 1;
                }
            }
            _ => false,
        }
    }

    fn qualifiers(&mut self) -> PResult<Quals> {
        use Keyword as K;
        let mut q = Quals::default();
        loop {
            let t = self.tok();
            let storage = match t.kind {
                TokenKind::Keyword(K::Const) => Some(Storage::Const),
                TokenKind::Keyword(K::Attribute) => Some(Storage::Attribute),
                TokenKind::Keyword(K::Uniform) => Some(Storage::Uniform),
                TokenKind::Keyword(K::Varying) => Some(Storage::Varying),
                TokenKind::Keyword(K::Centroid) => {
                    if self.nth(1).kind != TokenKind::Keyword(K::Varying) {
                        let s = self.nth(1).span;
                        return Err(
                            self.error(s, "syntax error: `centroid` must be followed by `varying`")
                        );
                    }
                    self.bump();
                    Some(Storage::CentroidVarying)
                }
                TokenKind::Keyword(K::Invariant) => {
                    if q.invariant.is_some() {
                        self.error(t.span, "duplicate `invariant` qualifier");
                    } else if q.storage.is_some() {
                        self.error(
                            t.span,
                            "syntax error: `invariant` must come before the storage qualifier",
                        );
                    }
                    q.invariant = Some(t.span);
                    q.first.get_or_insert(t.span);
                    self.bump();
                    continue;
                }
                TokenKind::Keyword(k @ (K::In | K::Out | K::Inout)) => {
                    let dir = match k {
                        K::In => ParamDir::In,
                        K::Out => ParamDir::Out,
                        _ => ParamDir::InOut,
                    };
                    if q.dir.is_some() {
                        self.error(t.span, "multiple parameter qualifiers");
                    }
                    q.dir = Some((dir, t.span));
                    q.first.get_or_insert(t.span);
                    self.bump();
                    continue;
                }
                TokenKind::Reserved(_) if self.is_precision_qualifier() => {
                    // Reported by the lexer (reserved in GLSL 1.20).
                    self.bump();
                    continue;
                }
                _ => None,
            };
            let Some(s) = storage else {
                return Ok(q);
            };
            if q.storage.is_some() {
                self.error(t.span, "multiple storage qualifiers");
            } else if q.dir.is_some() {
                self.error(
                    t.span,
                    "syntax error: a storage qualifier must come before `in`, `out` or `inout`",
                );
            }
            q.storage = Some((s, t.span));
            q.first.get_or_insert(t.span);
            self.bump();
        }
    }

    /// Qualifiers and a type, where `in`/`out`/`inout` are not allowed.
    pub(super) fn full_type(&mut self, struct_def: Option<&str>) -> PResult<FullType> {
        let q = self.qualifiers()?;
        self.no_param_dir(&q);
        let spec = self.type_spec(struct_def)?;
        Ok(FullType {
            storage: q.storage.map(|s| s.0),
            invariant: q.invariant.is_some(),
            span: self.since(q.first.unwrap_or(spec.span)),
            spec,
        })
    }

    /// A type specifier: a basic type, a struct name or a struct definition, and in 1.20 an
    /// array size. `struct_def` says where a struct may be defined (an error otherwise).
    pub(super) fn type_spec(&mut self, struct_def: Option<&str>) -> PResult<TypeSpec> {
        let t = self.tok();
        let kind = match t.kind {
            TokenKind::Keyword(Keyword::Struct) => {
                let def = self.struct_definition()?;
                if let Some(place) = struct_def {
                    self.error(
                        def.span,
                        format!("struct definitions are not allowed {place}"),
                    );
                }
                TypeKind::Struct(Box::new(def))
            }
            TokenKind::Keyword(k) => match basic_type(k) {
                Some(kind) => {
                    self.bump();
                    kind
                }
                None => return Err(self.unexpected("a type")),
            },
            TokenKind::Ident(sym) if self.scopes.is_type(sym) => {
                self.bump();
                TypeKind::Named(self.ident(sym, t.span))
            }
            TokenKind::Ident(sym) => {
                let msg = format!("unknown type `{}`", self.name_of(sym));
                return Err(self.error(t.span, msg));
            }
            _ => return Err(self.unexpected("a type")),
        };
        let mut array = None;
        if self.is_punct(Punct::LBracket) {
            let open = self.bump().span;
            array = Some(self.array_size(open)?);
            let span = self.since(open);
            self.gate_120(span, "array types such as `float[3]`");
        }
        Ok(TypeSpec {
            kind,
            array,
            span: self.since(t.span),
        })
    }

    /// `struct [name] { members }`; the name is a type from here on.
    fn struct_definition(&mut self) -> PResult<StructDef> {
        let start = self.bump().span;
        let mut name = None;
        if let TokenKind::Ident(sym) = self.kind() {
            let t = self.bump();
            name = Some((sym, self.ident(sym, t.span)));
        }
        self.expect(Punct::LBrace, "to begin the struct members")?;
        let mut fields = Vec::new();
        let mut had_error = false;
        while !self.is_punct(Punct::RBrace) {
            if self.kind() == TokenKind::Eof {
                return Err(self.unexpected("`}` to close the struct"));
            }
            match self.struct_member() {
                Ok(Some(f)) => fields.push(f),
                Ok(None) => had_error = true,
                Err(Reported) => {
                    had_error = true;
                    self.recover_stmt();
                }
            }
        }
        let close = self.bump().span;
        if fields.is_empty() && !had_error {
            self.error(start.to(close), "a struct must have at least one member");
        }
        if let Some((sym, _)) = name {
            self.scopes.declare(sym, true);
        }
        Ok(StructDef {
            name: name.map(|n| n.1),
            fields,
            span: self.since(start),
        })
    }

    /// One member line: `type name[, name[N]]...;`.
    fn struct_member(&mut self) -> PResult<Option<StructField>> {
        let q = self.qualifiers()?;
        if let Some(s) = q.first {
            self.error(s, "struct members cannot have qualifiers");
        }
        // GLSL 1.10 allows struct definitions, named or not, inside structs (the 3Dlabs
        // conformance shaders in piglit's glslparsertest use them); GLSL 1.20 section 4.1.8 forbids
        // embedded definitions, and piglit's glsl-1.20 embedded-struct-01 checks that.
        let embedded = if self.version >= 120 {
            Some("inside a struct in GLSL 1.20 (embedded struct definitions)")
        } else {
            None
        };
        let ty = self.type_spec(embedded)?;
        let mut names = Vec::new();
        if self.is_punct(Punct::Semicolon) {
            let s = self.span();
            self.error(
                s,
                "syntax error: a struct member needs a name (anonymous members are not allowed)",
            );
            self.bump();
            return Ok(None);
        }
        loop {
            let (_, name) = self.declarator_name("a member name")?;
            let mut array = None;
            if self.is_punct(Punct::LBracket) {
                let open = self.bump().span;
                let a = self.array_size(open)?;
                if let ArraySpec::Unsized(s) = a {
                    self.error(s, "struct member arrays must have a size");
                }
                array = Some(a);
                self.no_second_array()?;
            }
            names.push((name, array));
            if self.eat_punct(Punct::Semicolon) {
                break;
            }
            if !self.eat_punct(Punct::Comma) {
                return Err(self.unexpected("`,` or `;` after a struct member"));
            }
        }
        Ok(Some(StructField { ty, names }))
    }

    /// The name in a declarator. Any identifier is accepted, including a struct name, which
    /// the new declaration then hides.
    fn declarator_name(&mut self, what: &str) -> PResult<(Symbol, Ident)> {
        match self.kind() {
            TokenKind::Ident(sym) => {
                let t = self.bump();
                Ok((sym, self.ident(sym, t.span)))
            }
            _ => Err(self.unexpected(what)),
        }
    }

    /// GLSL 1.10/1.20 have no arrays of arrays.
    fn no_second_array(&mut self) -> PResult<()> {
        if self.is_punct(Punct::LBracket) {
            let s = self.span();
            return Err(self.error(s, "arrays of arrays are not allowed in GLSL 1.10/1.20"));
        }
        Ok(())
    }

    /// A declaration at global scope or in a function body: variables, a struct, a
    /// function prototype or definition (the latter two only at global scope), or an
    /// `invariant` redeclaration.
    pub(super) fn declaration(&mut self, global: bool) -> PResult<Declared> {
        let start = self.span();
        if self.is_kw(Keyword::Invariant)
            && matches!(self.nth(1).kind, TokenKind::Ident(_))
            && matches!(
                self.nth(2).kind,
                TokenKind::Punct(Punct::Comma | Punct::Semicolon)
            )
        {
            return self.invariant_redeclaration();
        }
        let q = self.qualifiers()?;
        let spec = self.type_spec(None)?;
        let ty = FullType {
            storage: q.storage.map(|s| s.0),
            invariant: q.invariant.is_some(),
            span: self.since(q.first.unwrap_or(spec.span)),
            spec,
        };
        if self.eat_punct(Punct::Semicolon) {
            self.no_param_dir(&q);
            return Ok(Declared::Decl(Declaration::Vars(VarDeclList {
                ty,
                vars: Vec::new(),
                span: self.since(start),
            })));
        }
        let name = self.declarator_name("a name in the declaration")?;
        if self.is_punct(Punct::LParen) {
            return self.function(global, ty, name, &q, start);
        }
        self.no_param_dir(&q);
        let vars = self.init_declarators(name, &ty)?;
        Ok(Declared::Decl(Declaration::Vars(VarDeclList {
            ty,
            vars,
            span: self.since(start),
        })))
    }

    fn no_param_dir(&mut self, q: &Quals) {
        if let Some((_, s)) = q.dir {
            self.error(
                s,
                "`in`, `out` and `inout` are only allowed on function parameters in GLSL 1.10/1.20",
            );
        }
    }

    /// `invariant a, b;`
    fn invariant_redeclaration(&mut self) -> PResult<Declared> {
        let start = self.bump().span;
        let mut names = Vec::new();
        loop {
            names.push(self.declarator_name("a variable name after `invariant`")?.1);
            if self.eat_punct(Punct::Semicolon) {
                break;
            }
            if !self.eat_punct(Punct::Comma) {
                return Err(self.unexpected("`,` or `;`"));
            }
        }
        Ok(Declared::Decl(Declaration::Invariant(
            names,
            self.since(start),
        )))
    }

    /// The declarators after the type, from the first name through the `;`.
    fn init_declarators(
        &mut self,
        first: (Symbol, Ident),
        ty: &FullType,
    ) -> PResult<Vec<InitDeclarator>> {
        let mut vars = Vec::new();
        let (mut sym, mut name) = first;
        loop {
            let mut array = None;
            if self.is_punct(Punct::LBracket) {
                let open = self.bump().span;
                array = Some(self.array_size(open)?);
                self.no_second_array()?;
            }
            let mut init = None;
            if self.is_punct(Punct::Assign) {
                let eq = self.bump().span;
                if array.is_some() || ty.spec.array.is_some() {
                    self.gate_120(eq, "array initializers");
                }
                init = Some(self.assignment()?);
            }
            self.scopes.declare(sym, false);
            vars.push(InitDeclarator { name, array, init });
            if self.eat_punct(Punct::Semicolon) {
                return Ok(vars);
            }
            if !self.eat_punct(Punct::Comma) {
                return Err(self.unexpected("`,`, `=` or `;` in the declaration"));
            }
            (sym, name) = self.declarator_name("a name after `,`")?;
        }
    }

    /// A function prototype or definition after its name.
    fn function(
        &mut self,
        global: bool,
        ret: FullType,
        (sym, name): (Symbol, Ident),
        q: &Quals,
        start: Span,
    ) -> PResult<Declared> {
        if let Some((_, s)) = q.dir {
            self.error(
                s,
                "a function return type cannot have `in`, `out` or `inout`",
            );
        }
        self.scopes.declare(sym, false);
        self.bump();
        self.scopes.push();
        let params = self.params();
        let params = match params {
            Ok(p) => p,
            Err(r) => {
                self.scopes.pop();
                return Err(r);
            }
        };
        let proto = FunctionProto {
            ret,
            name,
            params,
            span: self.since(start),
        };
        if self.eat_punct(Punct::Semicolon) {
            self.scopes.pop();
            if !global {
                // GLSL 1.10 allows prototypes in function bodies (piglit's glslparsertest
                // local-function-03); 1.20 does not (local-function-01). The AST has no local
                // prototype, so it is hoisted in front of the enclosing function: that only
                // makes the name visible in a larger scope.
                if self.version >= 120 {
                    self.error(
                        proto.span,
                        "function prototypes are not allowed inside functions in GLSL 1.20",
                    );
                } else {
                    self.hoisted.push(proto.clone());
                }
            }
            return Ok(Declared::Prototype(proto));
        }
        if !global {
            self.error(
                proto.span,
                "function definitions are not allowed inside functions",
            );
        }
        if !self.is_punct(Punct::LBrace) {
            self.scopes.pop();
            return Err(self.unexpected("`;` or `{` after the function header"));
        }
        // Set before consuming `{` so that a `#pragma` right after it is caught.
        let was_in_function = std::mem::replace(&mut self.in_function, true);
        self.bump();
        let body = self.block_body(true);
        self.in_function = was_in_function;
        self.scopes.pop();
        let (body, end) = body?;
        Ok(Declared::Function(FunctionDef { proto, body, end }))
    }

    /// The parameter list after `(`, through `)`.
    fn params(&mut self) -> PResult<Vec<Param>> {
        let mut params = Vec::new();
        if self.eat_punct(Punct::RParen) {
            return Ok(params);
        }
        if self.is_kw(Keyword::Void) && self.nth(1).kind == TokenKind::Punct(Punct::RParen) {
            self.bump();
            self.bump();
            return Ok(params);
        }
        loop {
            params.push(self.param()?);
            if self.eat_punct(Punct::RParen) {
                return Ok(params);
            }
            if !self.eat_punct(Punct::Comma) {
                return Err(self.unexpected("`,` or `)` in the parameter list"));
            }
        }
    }

    fn param(&mut self) -> PResult<Param> {
        let start = self.span();
        let q = self.qualifiers()?;
        let mut is_const = false;
        if let Some((s, span)) = q.storage {
            if s == Storage::Const {
                is_const = true;
                if q.dir.is_some_and(|(_, d)| d.start < span.start) {
                    self.error(
                        span,
                        "syntax error: `const` must come before `in`, `out` or `inout`",
                    );
                }
            } else {
                self.error(
                    span,
                    "storage qualifiers other than `const` are not allowed on parameters",
                );
            }
        }
        if let Some(s) = q.invariant {
            self.error(s, "`invariant` is not allowed on parameters");
        }
        let ty = self.type_spec(Some("in parameter lists"))?;
        let mut name = None;
        let mut array = None;
        if let TokenKind::Ident(sym) = self.kind() {
            let t = self.bump();
            name = Some(self.ident(sym, t.span));
            self.scopes.declare(sym, false);
            if self.is_punct(Punct::LBracket) {
                let open = self.bump().span;
                let a = self.array_size(open)?;
                if let ArraySpec::Unsized(s) = a {
                    self.error(s, "array parameters must have a size");
                }
                array = Some(a);
                self.no_second_array()?;
            }
        }
        Ok(Param {
            dir: q.dir.map_or(ParamDir::In, |d| d.0),
            is_const,
            ty,
            name,
            array,
            span: self.since(start),
        })
    }
}
