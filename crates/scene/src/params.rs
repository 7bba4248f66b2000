//! Parameter lists: parsing `"type name" value` pairs with their locations, and reading them back with
//! type checks, defaults and a record of which were used (to warn about the rest).

use crate::description::{Loc, Param, ParamList, ParamValue, SpectrumDesc, Warning};
use crate::error::SceneError;
use crate::lexer::{Lexer, TokKind, Token};
use crate::spectra;
use std::path::Path;

/// The values between brackets (or the single value) of one parameter, before type checking.
enum Raw {
    Nums(Vec<f64>),
    Strs(Vec<String>),
    Bools(Vec<bool>),
}

/// A directive's parameters while the directive reads them.
#[derive(Debug, Default)]
pub(crate) struct Params {
    /// The parameters as written.
    pub list: Vec<Param>,
    used: Vec<bool>,
    /// pbrt-v3 `blackbody [T scale]` scale factor, per parameter (1 otherwise).
    bb_scale: Vec<f32>,
}

fn err(lx: &Lexer, t: Option<&Token>, expected: &str) -> SceneError {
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

fn read_value(lx: &mut Lexer) -> Result<Raw, SceneError> {
    let first = lx.next()?;
    let one = |t: &Token, lx: &Lexer| -> Result<Raw, SceneError> {
        match t.kind {
            TokKind::Num => t
                .number()
                .map(|v| Raw::Nums(vec![v]))
                .ok_or_else(|| err(lx, Some(t), "a finite number")),
            TokKind::Str => Ok(Raw::Strs(vec![t.string().into_owned()])),
            TokKind::Word if t.text == b"true" => Ok(Raw::Bools(vec![true])),
            TokKind::Word if t.text == b"false" => Ok(Raw::Bools(vec![false])),
            _ => Err(err(lx, Some(t), "a parameter value")),
        }
    };
    let Some(first) = first else {
        return Err(err(lx, None, "a parameter value"));
    };
    if first.kind != TokKind::Open {
        return one(&first, lx);
    }
    // Values are added to the list in place: a mesh has millions of them.
    let mut raw: Option<Raw> = None;
    loop {
        let t = lx.next()?;
        let Some(t) = t else {
            return Err(err(lx, None, "']' closing the value list"));
        };
        match (&mut raw, t.kind) {
            (_, TokKind::Close) => return Ok(raw.unwrap_or(Raw::Nums(Vec::new()))),
            (Some(Raw::Nums(a)), TokKind::Num) => match t.number() {
                Some(v) => a.push(v),
                None => return Err(err(lx, Some(&t), "a finite number")),
            },
            (Some(Raw::Strs(a)), TokKind::Str) => a.push(t.string().into_owned()),
            (Some(Raw::Bools(a)), TokKind::Word) if t.text == b"true" || t.text == b"false" => {
                a.push(t.text == b"true")
            }
            (None, _) => {
                raw = Some(one(&t, lx).map_err(|e| {
                    if t.kind == TokKind::Num {
                        e
                    } else {
                        err(lx, Some(&t), "a number, a string or ']'")
                    }
                })?)
            }
            (Some(Raw::Nums(_)), _) => return Err(err(lx, Some(&t), "a number")),
            (Some(Raw::Strs(_)), _) => return Err(err(lx, Some(&t), "a string")),
            (Some(Raw::Bools(_)), _) => return Err(err(lx, Some(&t), "true or false")),
        }
    }
}

/// The parameter types of the pbrt language.
const TYPES: &str =
    "integer, float, bool, string, point2, point3, vector2, vector3, normal3, rgb, spectrum, \
                     blackbody or texture";

fn typed(
    ty: &str,
    raw: Raw,
    loc: &Loc,
    base: &Path,
    bb_scale: &mut f32,
) -> Result<ParamValue, SceneError> {
    let bad = |what: &str, found: &str| {
        SceneError::new(
            loc.clone(),
            format!("expected {what} for a \"{ty}\" parameter, found {found}"),
        )
    };
    let describe = |r: &Raw| match r {
        Raw::Nums(v) => format!("{} number(s)", v.len()),
        Raw::Strs(v) => format!("{} string(s)", v.len()),
        Raw::Bools(v) => format!("{} bool(s)", v.len()),
    };
    let nums = |r: Raw, what: &str| match r {
        Raw::Nums(v) => Ok(v),
        other => Err(bad(what, &describe(&other))),
    };
    let tuples = |v: Vec<f64>, n: usize, what: &str| {
        if !v.len().is_multiple_of(n) {
            Err(bad(what, &format!("{} numbers", v.len())))
        } else {
            Ok(v)
        }
    };
    Ok(match ty {
        "integer" => {
            let v = nums(raw, "integers")?;
            let mut out = Vec::with_capacity(v.len());
            for x in v {
                if x.fract() != 0.0 || x.abs() > 9.0e15 {
                    return Err(bad("integers", &format!("{x}")));
                }
                out.push(x as i64);
            }
            ParamValue::Int(out)
        }
        "float" => ParamValue::Float(nums(raw, "numbers")?),
        "bool" => match raw {
            Raw::Bools(b) => ParamValue::Bool(b),
            Raw::Strs(s) => {
                let mut out = Vec::with_capacity(s.len());
                for x in &s {
                    match x.as_str() {
                        "true" => out.push(true),
                        "false" => out.push(false),
                        _ => return Err(bad("true or false", &format!("\"{x}\""))),
                    }
                }
                ParamValue::Bool(out)
            }
            other => return Err(bad("true or false", &describe(&other))),
        },
        "string" => match raw {
            Raw::Strs(s) => ParamValue::String(s),
            other => return Err(bad("strings", &describe(&other))),
        },
        "texture" => match raw {
            Raw::Strs(mut s) if s.len() == 1 => ParamValue::Texture(s.remove(0)),
            other => return Err(bad("one texture name", &describe(&other))),
        },
        "point2" | "vector2" => {
            let v = tuples(nums(raw, "(x, y) pairs")?, 2, "(x, y) pairs")?;
            ParamValue::Vec2(v.chunks_exact(2).map(|c| [c[0], c[1]]).collect())
        }
        "point" | "point3" | "vector" | "vector3" | "normal" | "normal3" => {
            let v = tuples(nums(raw, "(x, y, z) triples")?, 3, "(x, y, z) triples")?;
            ParamValue::Vec3(v.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect())
        }
        "rgb" | "color" => {
            let v = nums(raw, "three numbers (r g b)")?;
            if v.len() != 3 {
                return Err(bad(
                    "three numbers (r g b)",
                    &format!("{} numbers", v.len()),
                ));
            }
            ParamValue::Spectrum(SpectrumDesc::Rgb([v[0] as f32, v[1] as f32, v[2] as f32]))
        }
        "blackbody" => {
            let v = nums(raw, "a temperature in kelvin")?;
            match v.as_slice() {
                [t] => ParamValue::Spectrum(SpectrumDesc::Blackbody { kelvin: *t as f32 }),
                [t, s] => {
                    *bb_scale = *s as f32;
                    ParamValue::Spectrum(SpectrumDesc::Blackbody { kelvin: *t as f32 })
                }
                _ => {
                    return Err(bad(
                        "a temperature (v4) or temperature and scale (v3)",
                        &format!("{} numbers", v.len()),
                    ))
                }
            }
        }
        "spectrum" => match raw {
            Raw::Nums(v) => {
                let v: Vec<f32> = v.iter().map(|&x| x as f32).collect();
                let p = spectra::pairs(&v).map_err(|m| SceneError::new(loc.clone(), m))?;
                ParamValue::Spectrum(SpectrumDesc::Sampled(p))
            }
            Raw::Strs(s) if s.len() == 1 => {
                let name = &s[0];
                if spectra::is_named_spectrum(name) {
                    ParamValue::Spectrum(SpectrumDesc::Named(name.clone()))
                } else {
                    let path = base.join(name);
                    if !path.is_file() {
                        return Err(bad(
                            "a named spectrum or an .spd file",
                            &format!(
                                "\"{name}\" (neither a known name nor a file at {})",
                                path.display()
                            ),
                        ));
                    }
                    let text = std::fs::read_to_string(&path).map_err(|e| {
                        SceneError::new(loc.clone(), format!("cannot read {}: {e}", path.display()))
                    })?;
                    let p = spectra::parse_spd(&text).map_err(|m| {
                        SceneError::new(loc.clone(), format!("in {}: {m}", path.display()))
                    })?;
                    ParamValue::Spectrum(SpectrumDesc::Sampled(p))
                }
            }
            other => {
                return Err(bad(
                    "(wavelength, value) pairs or one name",
                    &describe(&other),
                ))
            }
        },
        _ => {
            return Err(SceneError::new(
                loc.clone(),
                format!("expected a parameter type ({TYPES}), found \"{ty}\""),
            ))
        }
    })
}

/// Reads the parameter list that follows a directive's own arguments.
pub(crate) fn parse_params(lx: &mut Lexer, base: &Path) -> Result<Params, SceneError> {
    let mut p = Params::default();
    while let Some(t) = lx.peek()? {
        if t.kind != TokKind::Str {
            break;
        }
        lx.next()?;
        let decl = t.string();
        let mut words = decl.split_whitespace();
        let loc = lx.loc(&t);
        let (Some(ty), Some(name), None) = (words.next(), words.next(), words.next()) else {
            return Err(err(lx, Some(&t), "a parameter declaration \"type name\""));
        };
        let (ty, name) = (ty.to_string(), name.to_string());
        let raw = read_value(lx)?;
        let mut scale = 1.0;
        let value = typed(&ty, raw, &loc, base, &mut scale)?;
        p.list.push(Param {
            ty,
            name,
            value,
            loc,
        });
        p.used.push(false);
        p.bb_scale.push(scale);
    }
    Ok(p)
}

impl Params {
    /// Appends `defaults` (from `Attribute`) that the list does not set itself.
    pub fn add_defaults(&mut self, defaults: &[Param]) {
        for d in defaults {
            if !self.list.iter().any(|p| p.name == d.name) {
                self.list.push(d.clone());
                // Defaults apply to many directives; only a directive's own parameters are reported unused.
                self.used.push(true);
                self.bb_scale.push(1.0);
            }
        }
    }

    fn index(&self, name: &str) -> Option<usize> {
        self.list.iter().position(|p| p.name == name)
    }

    /// The parameter called `name`, without marking it used.
    pub fn peek(&self, name: &str) -> Option<&Param> {
        self.index(name).map(|i| &self.list[i])
    }

    /// Where parameter `name` was written.
    pub fn loc(&self, name: &str) -> Option<Loc> {
        self.peek(name).map(|p| p.loc.clone())
    }

    /// Marks `name` used and returns its index.
    fn take(&mut self, name: &str) -> Option<usize> {
        let i = self.index(name)?;
        self.used[i] = true;
        Some(i)
    }

    fn wrong(&self, i: usize, expected: &str, w: &mut Vec<Warning>) {
        let p = &self.list[i];
        w.push(Warning {
            loc: p.loc.clone(),
            message: format!(
                "parameter \"{} {}\" has the wrong type (expected {expected}); using the default instead",
                p.ty, p.name
            ),
        });
    }

    /// All numbers of a `float` (or `integer`) parameter.
    pub fn floats(&mut self, name: &str, w: &mut Vec<Warning>) -> Option<Vec<f64>> {
        let i = self.take(name)?;
        match &self.list[i].value {
            ParamValue::Float(v) => Some(v.clone()),
            ParamValue::Int(v) => Some(v.iter().map(|&x| x as f64).collect()),
            _ => {
                self.wrong(i, "float", w);
                None
            }
        }
    }

    /// The first number of a `float` parameter.
    pub fn float(&mut self, name: &str, w: &mut Vec<Warning>) -> Option<f64> {
        let i = self.take(name)?;
        match &self.list[i].value {
            ParamValue::Float(v) if !v.is_empty() => Some(v[0]),
            ParamValue::Int(v) if !v.is_empty() => Some(v[0] as f64),
            _ => {
                self.wrong(i, "float", w);
                None
            }
        }
    }

    /// The first value of integer parameter `name` (or `default` when absent), which must lie in
    /// `lo..=hi`: outside it is an error at the parameter.
    pub fn int_in(
        &mut self,
        name: &str,
        default: i64,
        lo: i64,
        hi: i64,
        w: &mut Vec<Warning>,
    ) -> Result<i64, SceneError> {
        match self.int(name, w) {
            None => Ok(default),
            Some(v) if (lo..=hi).contains(&v) => Ok(v),
            Some(v) => Err(SceneError::new(
                self.loc(name).unwrap_or_default(),
                format!("expected \"{name}\" in {lo}..={hi}, found {v}"),
            )),
        }
    }

    /// The first value of float parameter `name` (or `default` when absent), which must satisfy
    /// `ok`, described by `expected` ("positive", "in (0, 180)"): otherwise an error at the parameter.
    pub fn float_where(
        &mut self,
        name: &str,
        default: f64,
        expected: &str,
        ok: impl Fn(f64) -> bool,
        w: &mut Vec<Warning>,
    ) -> Result<f64, SceneError> {
        match self.float(name, w) {
            None => Ok(default),
            Some(v) if ok(v) => Ok(v),
            Some(v) => Err(SceneError::new(
                self.loc(name).unwrap_or_default(),
                format!("expected \"{name}\" {expected}, found {v}"),
            )),
        }
    }

    /// `float(name)` as f32, or `default`.
    pub fn f32_or(&mut self, name: &str, default: f32, w: &mut Vec<Warning>) -> f32 {
        self.float(name, w).map_or(default, |v| v as f32)
    }

    /// All values of an `integer` parameter.
    pub fn ints(&mut self, name: &str, w: &mut Vec<Warning>) -> Option<Vec<i64>> {
        let i = self.take(name)?;
        match &self.list[i].value {
            ParamValue::Int(v) => Some(v.clone()),
            _ => {
                self.wrong(i, "integer", w);
                None
            }
        }
    }

    /// The first value of an `integer` parameter.
    pub fn int(&mut self, name: &str, w: &mut Vec<Warning>) -> Option<i64> {
        let i = self.take(name)?;
        match &self.list[i].value {
            ParamValue::Int(v) if !v.is_empty() => Some(v[0]),
            _ => {
                self.wrong(i, "integer", w);
                None
            }
        }
    }

    /// The first value of a `bool` parameter.
    pub fn bool(&mut self, name: &str, w: &mut Vec<Warning>) -> Option<bool> {
        let i = self.take(name)?;
        match &self.list[i].value {
            ParamValue::Bool(v) if !v.is_empty() => Some(v[0]),
            _ => {
                self.wrong(i, "bool", w);
                None
            }
        }
    }

    /// All values of a `string` parameter.
    pub fn strings(&mut self, name: &str, w: &mut Vec<Warning>) -> Option<Vec<String>> {
        let i = self.take(name)?;
        match &self.list[i].value {
            ParamValue::String(v) => Some(v.clone()),
            _ => {
                self.wrong(i, "string", w);
                None
            }
        }
    }

    /// The first value of a `string` parameter.
    pub fn string(&mut self, name: &str, w: &mut Vec<Warning>) -> Option<String> {
        self.strings(name, w).and_then(|v| v.into_iter().next())
    }

    /// The values of a `point3`/`vector3`/`normal3` parameter.
    pub fn vec3s(&mut self, name: &str, w: &mut Vec<Warning>) -> Option<Vec<[f64; 3]>> {
        let i = self.take(name)?;
        match &self.list[i].value {
            ParamValue::Vec3(v) => Some(v.clone()),
            _ => {
                self.wrong(i, "point3, vector3 or normal3", w);
                None
            }
        }
    }

    /// The first value of a 3-vector parameter.
    pub fn vec3(&mut self, name: &str, w: &mut Vec<Warning>) -> Option<[f64; 3]> {
        self.vec3s(name, w).and_then(|v| v.first().copied())
    }

    /// The values of a `point2` parameter, or of a `float` list read as pairs (pbrt-v3 `"float uv"`).
    pub fn vec2s(&mut self, name: &str, w: &mut Vec<Warning>) -> Option<Vec<[f64; 2]>> {
        let i = self.take(name)?;
        match &self.list[i].value {
            ParamValue::Vec2(v) => Some(v.clone()),
            ParamValue::Float(v) if v.len().is_multiple_of(2) => {
                Some(v.chunks_exact(2).map(|c| [c[0], c[1]]).collect())
            }
            _ => {
                self.wrong(i, "point2 (or float pairs)", w);
                None
            }
        }
    }

    /// A spectrum parameter (a bare float is a constant spectrum) and its pbrt-v3 blackbody scale.
    pub fn spectrum(&mut self, name: &str, w: &mut Vec<Warning>) -> Option<(SpectrumDesc, f32)> {
        let i = self.take(name)?;
        match &self.list[i].value {
            ParamValue::Spectrum(s) => Some((s.clone(), self.bb_scale[i])),
            ParamValue::Float(v) if !v.is_empty() => {
                Some((SpectrumDesc::Constant(v[0] as f32), 1.0))
            }
            _ => {
                self.wrong(i, "rgb, spectrum, blackbody or float", w);
                None
            }
        }
    }

    /// The texture name if parameter `name` is of type `texture` (then marked used).
    pub fn texture(&mut self, name: &str) -> Option<(String, Loc)> {
        let i = self.index(name)?;
        match &self.list[i].value {
            ParamValue::Texture(t) => {
                self.used[i] = true;
                Some((t.clone(), self.list[i].loc.clone()))
            }
            _ => None,
        }
    }

    /// Marks `names` read: parameters that do not change the picture (quality settings of pbrt).
    pub fn ignore(&mut self, names: &[&str]) {
        for n in names {
            self.take(n);
        }
    }

    /// Marks every parameter read (the directive was replaced by a default and warned about once).
    pub fn ignore_all(&mut self) {
        self.used.iter_mut().for_each(|u| *u = true);
    }

    /// Warns about every parameter no one read, naming the directive `what`.
    pub fn report_unused(&self, what: &str, w: &mut Vec<Warning>) {
        for (p, used) in self.list.iter().zip(&self.used) {
            if !used {
                w.push(Warning {
                    loc: p.loc.clone(),
                    message: format!(
                        "unknown or unused parameter \"{} {}\" of {what}; it is ignored",
                        p.ty, p.name
                    ),
                });
            }
        }
    }

    /// The whole list, for parts that read their own parameters (all count as used). A pbrt-v3
    /// blackbody scale has no place in a raw list, so one other than 1 warns.
    pub fn into_list(self, w: &mut Vec<Warning>) -> ParamList {
        for (p, &k) in self.list.iter().zip(&self.bb_scale) {
            if k != 1.0 {
                w.push(Warning {
                    loc: p.loc.clone(),
                    message: format!(
                        "the blackbody scale {k} of \"{}\" cannot apply here; 1 is used instead",
                        p.name
                    ),
                });
            }
        }
        ParamList(self.list)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(src: &str) -> Result<Params, SceneError> {
        let mut lx = Lexer::new(src.as_bytes(), "t.pbrt".into());
        parse_params(&mut lx, Path::new("."))
    }

    fn one(src: &str) -> ParamValue {
        parse(src).unwrap().list.remove(0).value
    }

    #[test]
    fn every_parameter_type() {
        assert_eq!(one("\"integer n\" [ 1 2 ]"), ParamValue::Int(vec![1, 2]));
        assert_eq!(one("\"float f\" 2.5"), ParamValue::Float(vec![2.5]));
        assert_eq!(one("\"bool b\" \"true\""), ParamValue::Bool(vec![true]));
        assert_eq!(one("\"bool b\" false"), ParamValue::Bool(vec![false]));
        assert_eq!(
            one("\"string s\" [ \"a\" \"b\" ]"),
            ParamValue::String(vec!["a".into(), "b".into()])
        );
        assert_eq!(
            one("\"texture t\" \"wood\""),
            ParamValue::Texture("wood".into())
        );
        for ty in ["point2", "vector2"] {
            assert_eq!(
                one(&format!("\"{ty} p\" [1 2 3 4]")),
                ParamValue::Vec2(vec![[1.0, 2.0], [3.0, 4.0]])
            );
        }
        for ty in ["point", "point3", "vector", "vector3", "normal", "normal3"] {
            assert_eq!(
                one(&format!("\"{ty} p\" [1 2 3]")),
                ParamValue::Vec3(vec![[1.0, 2.0, 3.0]])
            );
        }
        for ty in ["rgb", "color"] {
            assert_eq!(
                one(&format!("\"{ty} c\" [0.1 0.2 0.3]")),
                ParamValue::Spectrum(SpectrumDesc::Rgb([0.1, 0.2, 0.3]))
            );
        }
        assert_eq!(
            one("\"blackbody L\" [ 6500 ]"),
            ParamValue::Spectrum(SpectrumDesc::Blackbody { kelvin: 6500.0 })
        );
        assert_eq!(
            one("\"spectrum eta\" [ 500 1.4 400 1.5 ]"),
            ParamValue::Spectrum(SpectrumDesc::Sampled(vec![(400.0, 1.5), (500.0, 1.4)]))
        );
        assert_eq!(
            one("\"spectrum eta\" \"water\""),
            ParamValue::Spectrum(SpectrumDesc::Named("water".into()))
        );
    }

    #[test]
    fn v3_blackbody_keeps_its_scale() {
        let mut p = parse("\"blackbody L\" [ 3000 2.5 ]").unwrap();
        let (s, k) = p.spectrum("L", &mut Vec::new()).unwrap();
        assert_eq!(s, SpectrumDesc::Blackbody { kelvin: 3000.0 });
        assert_eq!(k, 2.5);
    }

    #[test]
    fn float_where_spectrum_expected_is_constant() {
        let mut p = parse("\"float eta\" 1.33").unwrap();
        assert_eq!(
            p.spectrum("eta", &mut Vec::new()).unwrap().0,
            SpectrumDesc::Constant(1.33)
        );
    }

    #[test]
    fn malformed_values_are_located_errors() {
        let cases = [
            ("\"integer n\" [ 1.5 ]", 1, 1, "integers"),
            ("\"point3 P\" [ 1 2 ]", 1, 1, "triples"),
            ("\"rgb c\" [ 1 2 ]", 1, 1, "three numbers"),
            ("\"bool b\" \"maybe\"", 1, 1, "true or false"),
            ("\"quaternion q\" [ 1 ]", 1, 1, "parameter type"),
            ("\"float\" [ 1 ]", 1, 1, "declaration"),
            ("\"float f\" [ 1 \"x\" ]", 1, 15, "a number"),
            ("\"float f\" [ 1 2", 1, 16, "']'"),
            ("\"spectrum s\" \"unobtainium\"", 1, 1, "named spectrum"),
            ("\"spectrum s\" [ 400 ]", 1, 1, "pairs"),
            ("\"blackbody s\" [ 1 2 3 ]", 1, 1, "temperature"),
        ];
        for (src, line, col, what) in cases {
            let e = parse(src).unwrap_err();
            assert_eq!((e.loc.line, e.loc.col), (line, col), "{src}: {e}");
            assert!(e.message.contains(what), "{src}: {e}");
            assert!(e.message.contains("found"), "{src}: {e}");
        }
    }

    #[test]
    fn unused_and_mistyped_parameters_warn() {
        let mut p = parse("\"float radius\" 2 \"rgb zmin\" [1 1 1] \"float bogus\" 1").unwrap();
        let mut w = Vec::new();
        assert_eq!(p.float("radius", &mut w), Some(2.0));
        assert_eq!(p.float("zmin", &mut w), None);
        p.report_unused("Shape \"sphere\"", &mut w);
        assert_eq!(w.len(), 2);
        assert!(w[0].message.contains("wrong type"));
        assert!(w[1].message.contains("bogus"));
    }
}
