//! Tokens of the ARB assembly languages: identifiers, numbers and punctuation, each with the
//! byte offset it starts at (the `GL_PROGRAM_ERROR_POSITION_ARB` of an error at it). `#`
//! starts a comment to the end of the line. A character no token starts with becomes a
//! [`Tok::Bad`], an error only if the parser reaches it (text after `END` is ignored).

/// One token.
#[derive(Clone, Debug, PartialEq)]
pub enum Tok {
    /// A name or keyword (`MOV`, `state`, `xyzw`, `2D`).
    Ident(String),
    /// A number: its value, and whether it was written without `.` or an exponent.
    Num(f64, bool),
    /// A punctuation mark: one of `, ; . [ ] { } = + -`, or `..` as `':'`.
    Punct(char),
    /// A character that starts no token.
    Bad(char),
    /// The end of the text.
    End,
}

/// A token and its byte offset.
#[derive(Clone, Debug, PartialEq)]
pub struct Token {
    /// The token.
    pub tok: Tok,
    /// Byte offset of its first character.
    pub pos: usize,
}

/// Splits `src` (the text after the `!!ARB..1.0` header, which starts at byte `base`).
pub fn tokens(src: &str, base: usize) -> Vec<Token> {
    let b = src.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        let pos = base + i;
        if c.is_ascii_whitespace() {
            i += 1;
        } else if c == b'#' {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if c.is_ascii_digit() && starts_target(&b[i..]) {
            // `1D`, `2D`, `3D`: texture targets, not numbers.
            out.push(Token {
                tok: Tok::Ident(src[i..i + 2].to_string()),
                pos,
            });
            i += 2;
        } else if c.is_ascii_digit() || (c == b'.' && b.get(i + 1).is_some_and(u8::is_ascii_digit))
        {
            let start = i;
            let mut integer = true;
            while i < b.len() && b[i].is_ascii_digit() {
                i += 1;
            }
            if i < b.len() && b[i] == b'.' && b.get(i + 1) != Some(&b'.') {
                integer = false;
                i += 1;
                while i < b.len() && b[i].is_ascii_digit() {
                    i += 1;
                }
            }
            if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                let mut j = i + 1;
                if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
                    j += 1;
                }
                if j < b.len() && b[j].is_ascii_digit() {
                    integer = false;
                    i = j;
                    while i < b.len() && b[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            // Digits with an optional fraction and exponent always parse.
            let value = src[start..i].parse::<f64>().unwrap_or(0.0);
            out.push(Token {
                tok: Tok::Num(value, integer),
                pos,
            });
        } else if c.is_ascii_alphabetic() || c == b'_' || c == b'$' {
            let start = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_' || b[i] == b'$') {
                i += 1;
            }
            out.push(Token {
                tok: Tok::Ident(src[start..i].to_string()),
                pos,
            });
        } else if c == b'.' && b.get(i + 1) == Some(&b'.') {
            out.push(Token {
                tok: Tok::Punct(':'),
                pos,
            });
            i += 2;
        } else if b",;.[]{}=+-".contains(&c) {
            out.push(Token {
                tok: Tok::Punct(c as char),
                pos,
            });
            i += 1;
        } else {
            let ch = src[i..].chars().next().unwrap_or('?');
            out.push(Token {
                tok: Tok::Bad(ch),
                pos,
            });
            i += ch.len_utf8();
        }
    }
    out.push(Token {
        tok: Tok::End,
        pos: base + b.len(),
    });
    out
}

/// `1D`, `2D` or `3D` not followed by more of a name.
fn starts_target(b: &[u8]) -> bool {
    matches!(b, [b'1'..=b'3', b'D', ..])
        && !b
            .get(2)
            .is_some_and(|c| c.is_ascii_alphanumeric() || *c == b'_')
}
