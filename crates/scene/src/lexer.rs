//! Tokenizer of the pbrt scene language: works on the file's bytes, yields slices of it with their line
//! and column, allocates nothing per token.

use crate::description::Loc;
use crate::error::SceneError;
use std::borrow::Cow;
use std::sync::Arc;

/// What a token is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum TokKind {
    /// A bare word: a directive name, `true`/`false`.
    Word,
    /// A quoted string (the text excludes the quotes; escapes are undone by [`Token::string`]).
    Str,
    /// Something that starts like a number.
    Num,
    /// `[`.
    Open,
    /// `]`.
    Close,
}

/// One token: a slice of the source with its position.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Token<'a> {
    /// Its kind.
    pub kind: TokKind,
    /// Its bytes (for strings, without the quotes).
    pub text: &'a [u8],
    /// 1-based line.
    pub line: u32,
    /// 1-based column in characters.
    pub col: u32,
    /// The string contains backslash escapes.
    escaped: bool,
}

impl<'a> Token<'a> {
    /// The value of a string token with escapes undone (lossy for invalid UTF-8).
    pub fn string(&self) -> Cow<'a, str> {
        if !self.escaped {
            return String::from_utf8_lossy(self.text);
        }
        let mut out = Vec::with_capacity(self.text.len());
        let mut it = self.text.iter();
        while let Some(&b) = it.next() {
            if b == b'\\' {
                match it.next() {
                    Some(b'n') => out.push(b'\n'),
                    Some(b't') => out.push(b'\t'),
                    Some(b'r') => out.push(b'\r'),
                    Some(b'b') => out.push(8),
                    Some(b'f') => out.push(12),
                    Some(&c) => out.push(c),
                    None => {}
                }
            } else {
                out.push(b);
            }
        }
        Cow::Owned(String::from_utf8_lossy(&out).into_owned())
    }

    /// The number this token holds, if it is one.
    pub fn number(&self) -> Option<f64> {
        if self.kind != TokKind::Num {
            return None;
        }
        let s = std::str::from_utf8(self.text).ok()?;
        s.parse::<f64>().ok().filter(|v| v.is_finite())
    }

    /// A short description for error messages: `"text"`, `[`, `end of file`...
    pub fn describe(&self) -> String {
        let t = String::from_utf8_lossy(&self.text[..self.text.len().min(40)]);
        let more = if self.text.len() > 40 { "..." } else { "" };
        match self.kind {
            TokKind::Str => format!("\"{t}{more}\""),
            TokKind::Open => "'['".into(),
            TokKind::Close => "']'".into(),
            _ => format!("'{t}{more}'"),
        }
    }
}

/// Splits a source into tokens.
pub(crate) struct Lexer<'a> {
    src: &'a [u8],
    pos: usize,
    line: u32,
    col: u32,
    /// The file name used in locations.
    pub file: Arc<str>,
    peeked: Option<Token<'a>>,
}

impl<'a> Lexer<'a> {
    /// A lexer over `src`, reporting locations in `file`.
    pub fn new(src: &'a [u8], file: Arc<str>) -> Self {
        let mut l = Lexer {
            src,
            pos: 0,
            line: 1,
            col: 1,
            file,
            peeked: None,
        };
        // A UTF-8 byte order mark is not part of the text.
        if src.starts_with(&[0xEF, 0xBB, 0xBF]) {
            l.pos = 3;
        }
        l
    }

    /// The location of a token.
    pub fn loc(&self, t: &Token) -> Loc {
        Loc {
            file: self.file.clone(),
            line: t.line,
            col: t.col,
        }
    }

    /// The location of the end of the input (for "found end of file").
    pub fn end_loc(&self) -> Loc {
        Loc {
            file: self.file.clone(),
            line: self.line,
            col: self.col,
        }
    }

    /// The next token without consuming it.
    pub fn peek(&mut self) -> Result<Option<Token<'a>>, SceneError> {
        if self.peeked.is_none() {
            self.peeked = self.scan()?;
        }
        Ok(self.peeked)
    }

    /// The next token.
    #[allow(clippy::should_implement_trait)]
    pub fn next(&mut self) -> Result<Option<Token<'a>>, SceneError> {
        if let Some(t) = self.peeked.take() {
            return Ok(Some(t));
        }
        self.scan()
    }

    #[inline]
    fn bump(&mut self, b: u8) {
        self.pos += 1;
        if b == b'\n' {
            self.line += 1;
            self.col = 1;
        } else if b & 0xC0 != 0x80 {
            self.col += 1;
        }
    }

    /// The error for a control byte where text is expected (NUL and the like: a binary file).
    fn not_text(&self, line: u32, col: u32, byte: u8) -> SceneError {
        SceneError::new(
            Loc {
                file: self.file.clone(),
                line,
                col,
            },
            format!("expected text, found the control byte 0x{byte:02x} (is this a binary file?)"),
        )
    }

    fn scan(&mut self) -> Result<Option<Token<'a>>, SceneError> {
        let src = self.src;
        // Skip white space and comments.
        loop {
            let Some(&b) = src.get(self.pos) else {
                return Ok(None);
            };
            match b {
                b' ' | b'\t' | b'\r' | 0x0B | 0x0C => {
                    self.pos += 1;
                    self.col += 1;
                }
                b'\n' => self.bump(b),
                b'#' => {
                    while let Some(&c) = src.get(self.pos) {
                        if c == b'\n' {
                            break;
                        }
                        self.bump(c);
                    }
                }
                _ => break,
            }
        }
        let (line, col) = (self.line, self.col);
        let start = self.pos;
        let b = src[start];
        let tok = |kind, text, escaped| Token {
            kind,
            text,
            line,
            col,
            escaped,
        };
        match b {
            b'[' => {
                self.bump(b);
                Ok(Some(tok(TokKind::Open, &src[start..start + 1], false)))
            }
            b']' => {
                self.bump(b);
                Ok(Some(tok(TokKind::Close, &src[start..start + 1], false)))
            }
            b'"' => {
                self.bump(b);
                let mut escaped = false;
                loop {
                    match src.get(self.pos) {
                        None | Some(b'\n') => {
                            return Err(SceneError::new(
                                Loc {
                                    file: self.file.clone(),
                                    line,
                                    col,
                                },
                                "expected a closing '\"' for this string, found the end of the line",
                            ));
                        }
                        Some(b'"') => break,
                        Some(0) => return Err(self.not_text(self.line, self.col, 0)),
                        Some(b'\\') => {
                            escaped = true;
                            self.bump(b'\\');
                            if let Some(&c) = src.get(self.pos) {
                                if c != b'\n' {
                                    self.bump(c);
                                }
                            }
                        }
                        Some(&c) => self.bump(c),
                    }
                }
                let text = &src[start + 1..self.pos];
                self.bump(b'"');
                Ok(Some(tok(TokKind::Str, text, escaped)))
            }
            _ => {
                // No newline inside a bare token: find its end, then advance the column once.
                let len = src[start..]
                    .iter()
                    .position(|&c| {
                        matches!(c, b' ' | b'\t' | b'\r' | b'\n' | b'"' | b'[' | b']' | b'#')
                    })
                    .unwrap_or(src.len() - start);
                let text = &src[start..start + len];
                if let Some(i) = text.iter().position(|&c| c < 0x20 || c == 0x7F) {
                    let at = col + text[..i].iter().filter(|&&c| c & 0xC0 != 0x80).count() as u32;
                    return Err(self.not_text(line, at, text[i]));
                }
                if std::str::from_utf8(text).is_err() {
                    return Err(SceneError::new(
                        Loc {
                            file: self.file.clone(),
                            line,
                            col,
                        },
                        "expected UTF-8 text, found bytes that are not UTF-8 (is this a binary file?)",
                    ));
                }
                self.pos += len;
                self.col += text.iter().filter(|&&c| c & 0xC0 != 0x80).count() as u32;
                let kind = if b.is_ascii_digit() || b == b'-' || b == b'+' || b == b'.' {
                    TokKind::Num
                } else {
                    TokKind::Word
                };
                Ok(Some(tok(kind, text, false)))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all(src: &str) -> Vec<(TokKind, String, u32, u32)> {
        let mut l = Lexer::new(src.as_bytes(), "t".into());
        let mut v = Vec::new();
        while let Some(t) = l.next().unwrap() {
            v.push((t.kind, t.string().into_owned(), t.line, t.col));
        }
        v
    }

    #[test]
    fn tokens_carry_line_and_column() {
        let v = all("Shape \"sphere\" # c\n  \"float radius\" [ 2.5 ]");
        assert_eq!(v[0], (TokKind::Word, "Shape".into(), 1, 1));
        assert_eq!(v[1], (TokKind::Str, "sphere".into(), 1, 7));
        assert_eq!(v[2], (TokKind::Str, "float radius".into(), 2, 3));
        assert_eq!(v[3].0, TokKind::Open);
        assert_eq!(v[4], (TokKind::Num, "2.5".into(), 2, 20));
        assert_eq!(v[5].0, TokKind::Close);
    }

    #[test]
    fn columns_count_characters_not_bytes() {
        let v = all("\"héé\" x");
        assert_eq!(v[1].3, 7);
    }

    #[test]
    fn escapes_are_undone() {
        let v = all(r#""a\"b\\c\n""#);
        assert_eq!(v[0].1, "a\"b\\c\n");
    }

    #[test]
    fn unterminated_string_is_an_error() {
        let mut l = Lexer::new(b"  \"abc\nx", "f.pbrt".into());
        let e = l.next().unwrap_err();
        assert_eq!(e.loc.line, 1);
        assert_eq!(e.loc.col, 3);
    }

    #[test]
    fn numbers_parse_with_exponents() {
        let mut l = Lexer::new(b"1.74846e-007 -0 +2 .5 1e999", "t".into());
        let vals: Vec<Option<f64>> = (0..5)
            .map(|_| l.next().unwrap().unwrap().number())
            .collect();
        assert_eq!(
            vals,
            vec![Some(1.74846e-7), Some(0.0), Some(2.0), Some(0.5), None]
        );
    }
}
