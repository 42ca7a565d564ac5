//! Diagnostics: source locations, spans, and messages rendered as an info log in Mesa's style
//! (`0:12(5): error: message`), so that people who read Mesa logs recognise ours.
//!
//! Diagnostics are data: every stage pushes [`Diagnostic`] values into a [`Diagnostics`] sink
//! and the caller renders the whole log once. An error that only says "Tessera cannot do this
//! yet" has its own kind ([`Kind::Unsupported`]) and is never confused with a user error.

use std::fmt;

/// A position as GL reports it: source-string number, line (both as adjusted by `#line`), and
/// 1-based column.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Loc {
    /// Source-string number (index into the `glShaderSource` strings, or as set by `#line`).
    pub source: u32,
    /// Line number, 1-based.
    pub line: u32,
    /// Column, 1-based.
    pub col: u32,
}

/// A range of source text, from `start` up to (not including) `end`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Span {
    /// First character.
    pub start: Loc,
    /// One past the last character.
    pub end: Loc,
}

impl Span {
    /// A span from the start of `self` to the end of `other`.
    pub fn to(self, other: Span) -> Span {
        Span {
            start: self.start,
            end: other.end,
        }
    }
}

/// How bad a diagnostic is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Severity {
    /// The shader is still accepted.
    Warning,
    /// Compilation or linking fails.
    Error,
}

/// What kind of problem a diagnostic reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// The shader breaks a rule of the GLSL specification.
    User,
    /// The shader is valid but uses something Tessera does not implement yet.
    Unsupported,
    /// A resource limit of Tessera was hit (nesting depth, inlining budget, size).
    Limit,
}

/// One message, with where it applies and optional notes.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    /// Error or warning.
    pub severity: Severity,
    /// User error, unsupported feature, or limit.
    pub kind: Kind,
    /// The message, lower-case, without a trailing full stop (Mesa's style).
    pub message: String,
    /// Where; `None` for link-time messages that have no place in a source.
    pub span: Option<Span>,
    /// Further lines (`note: ...`), such as where a conflicting declaration was.
    pub notes: Vec<(Option<Span>, String)>,
}

impl Diagnostic {
    /// A user error at `span`.
    pub fn error(span: Span, message: impl Into<String>) -> Self {
        Self {
            severity: Severity::Error,
            kind: Kind::User,
            message: message.into(),
            span: Some(span),
            notes: Vec::new(),
        }
    }

    /// A warning at `span`.
    pub fn warning(span: Span, message: impl Into<String>) -> Self {
        Self {
            severity: Severity::Warning,
            ..Self::error(span, message)
        }
    }

    /// An "unsupported" error at `span`.
    pub fn unsupported(span: Span, message: impl Into<String>) -> Self {
        Self {
            kind: Kind::Unsupported,
            ..Self::error(span, message)
        }
    }

    /// A limit error at `span`.
    pub fn limit(span: Span, message: impl Into<String>) -> Self {
        Self {
            kind: Kind::Limit,
            ..Self::error(span, message)
        }
    }

    /// An error without a location (link errors).
    pub fn link_error(message: impl Into<String>) -> Self {
        Self {
            severity: Severity::Error,
            kind: Kind::User,
            message: message.into(),
            span: None,
            notes: Vec::new(),
        }
    }

    /// Adds a note.
    pub fn with_note(mut self, span: Option<Span>, note: impl Into<String>) -> Self {
        self.notes.push((span, note.into()));
        self
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let sev = match (self.severity, self.kind) {
            (Severity::Warning, _) => "warning",
            (Severity::Error, Kind::Unsupported) => "error: unsupported",
            (Severity::Error, _) => "error",
        };
        match self.span {
            Some(s) => write!(
                f,
                "{}:{}({}): {}: {}",
                s.start.source, s.start.line, s.start.col, sev, self.message
            )?,
            None => write!(f, "{}: {}", sev, self.message)?,
        }
        for (span, note) in &self.notes {
            f.write_str("\n")?;
            match span {
                Some(s) => write!(
                    f,
                    "{}:{}({}): note: {}",
                    s.start.source, s.start.line, s.start.col, note
                )?,
                None => write!(f, "note: {note}")?,
            }
        }
        Ok(())
    }
}

/// A collection of diagnostics from one compile or link.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Diagnostics {
    /// In the order they were reported.
    pub list: Vec<Diagnostic>,
}

impl Diagnostics {
    /// Adds a diagnostic.
    pub fn push(&mut self, d: Diagnostic) {
        self.list.push(d);
    }

    /// Whether any error was reported.
    pub fn has_errors(&self) -> bool {
        self.list.iter().any(|d| d.severity == Severity::Error)
    }

    /// The info log: one line per diagnostic (plus notes), sorted by position, as Mesa
    /// prints it.
    pub fn render(&self) -> String {
        let mut v: Vec<&Diagnostic> = self.list.iter().collect();
        // Stable: diagnostics at the same place keep their order.
        v.sort_by_key(|d| d.span.map(|s| s.start));
        let mut out = String::new();
        for d in v {
            out.push_str(&d.to_string());
            out.push('\n');
        }
        out
    }
}
