//! Arguments of directives that are not parameter lists: numbers (`Translate 1 2 3`, `Transform [...]`)
//! and quoted names.

use crate::description::Loc;
use crate::error::SceneError;
use crate::lexer::{Lexer, TokKind, Token};

pub(crate) fn err_at(lx: &Lexer, t: Option<&Token>, expected: &str) -> SceneError {
    match t {
        Some(t) => SceneError::new(
            lx.loc(t),
            format!("expected {expected}, found {}", t.describe()),
        ),
        None => SceneError::new(
            lx.end_loc(),
            format!("expected {expected}, found the end of the file"),
        ),
    }
}

/// Reads `N` numbers, optionally between brackets.
pub(crate) fn numbers<const N: usize>(lx: &mut Lexer, what: &str) -> Result<[f64; N], SceneError> {
    let bracket = matches!(lx.peek()?, Some(t) if t.kind == TokKind::Open);
    if bracket {
        lx.next()?;
    }
    let mut out = [0.0; N];
    for (i, o) in out.iter_mut().enumerate() {
        let t = lx.next()?;
        match t.as_ref().and_then(|t| t.number()) {
            Some(v) => *o = v,
            None => {
                return Err(err_at(
                    lx,
                    t.as_ref(),
                    &format!("{what} (number {} of {N})", i + 1),
                ));
            }
        }
    }
    if bracket {
        let t = lx.next()?;
        if !matches!(t, Some(t) if t.kind == TokKind::Close) {
            return Err(err_at(
                lx,
                t.as_ref(),
                &format!("']' after the {N} numbers of {what}"),
            ));
        }
    }
    Ok(out)
}

/// Reads one quoted string argument.
pub(crate) fn string_arg(lx: &mut Lexer, what: &str) -> Result<(String, Loc), SceneError> {
    let t = lx.next()?;
    match t {
        Some(t) if t.kind == TokKind::Str => Ok((t.string().into_owned(), lx.loc(&t))),
        _ => Err(err_at(lx, t.as_ref(), what)),
    }
}
