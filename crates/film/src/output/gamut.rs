//! Colour gamuts of the output: the film holds linear sRGB (Rec. 709 primaries, D65), unclamped, so a
//! colour outside the sRGB gamut (a Cherenkov spectrum is one: its violet lies beyond the sRGB blue
//! primary) keeps its negative components, and a linear 3x3 map takes it exactly to a wider gamut.
//!
//! The maps are built from the gamuts' published chromaticities (primaries and white point), not typed
//! in: RGB -> XYZ from the primaries scaled to the white, then XYZ -> RGB of the target, with a Bradford
//! adaptation where the white points differ (ACEScg's is ACES's D60-like white). docs/architecture.md,
//! "Units and colour", says where this sits; the PNG mapping of out-of-gamut colour is
//! [`crate::output::png_file::into_gamut`].

/// An RGB colour space of the EXR output.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Gamut {
    /// Linear sRGB / Rec. 709 primaries, D65 (the film's own space).
    #[default]
    Srgb,
    /// Linear Rec. 2020 (ITU-R BT.2020) primaries, D65.
    Rec2020,
    /// ACEScg: ACES AP1 primaries, the ACES white point (Academy S-2014-004).
    AcesCg,
}

/// Chromaticities (x, y) of red, green, blue and white.
type Primaries = [[f64; 2]; 4];

const D65: [f64; 2] = [0.3127, 0.3290];
const SRGB: Primaries = [[0.64, 0.33], [0.30, 0.60], [0.15, 0.06], D65];
const REC2020: Primaries = [[0.708, 0.292], [0.170, 0.797], [0.131, 0.046], D65];
const ACES_AP1: Primaries = [
    [0.713, 0.293],
    [0.165, 0.830],
    [0.128, 0.044],
    [0.32168, 0.33767],
];

/// The Bradford cone-response matrix (Lam 1985), for white-point adaptation.
const BRADFORD: [[f64; 3]; 3] = [
    [0.8951, 0.2664, -0.1614],
    [-0.7502, 1.7135, 0.0367],
    [0.0389, -0.0685, 1.0296],
];

type M3 = [[f64; 3]; 3];

fn mul(a: &M3, b: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

fn apply(m: &M3, v: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| (0..3).map(|k| m[i][k] * v[k]).sum())
}

fn inverse(m: &M3) -> M3 {
    let c = |i: usize, j: usize| {
        let (r0, r1) = ((i + 1) % 3, (i + 2) % 3);
        let (c0, c1) = ((j + 1) % 3, (j + 2) % 3);
        m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0]
    };
    let det: f64 = (0..3).map(|j| m[0][j] * c(0, j)).sum();
    // Adjugate (transpose of cofactors) over the determinant.
    std::array::from_fn(|i| std::array::from_fn(|j| c(j, i) / det))
}

fn xyz_of(xy: [f64; 2]) -> [f64; 3] {
    [xy[0] / xy[1], 1.0, (1.0 - xy[0] - xy[1]) / xy[1]]
}

/// RGB -> XYZ of a gamut: columns are the primaries' XYZ, scaled so that RGB (1, 1, 1) is the white
/// with Y = 1.
fn rgb_to_xyz(p: &Primaries) -> M3 {
    let cols = [xyz_of(p[0]), xyz_of(p[1]), xyz_of(p[2])];
    let m: M3 = std::array::from_fn(|i| std::array::from_fn(|j| cols[j][i]));
    let s = apply(&inverse(&m), xyz_of(p[3]));
    std::array::from_fn(|i| std::array::from_fn(|j| m[i][j] * s[j]))
}

/// Bradford adaptation of XYZ from white `from` to white `to`.
fn adapt(from: [f64; 2], to: [f64; 2]) -> M3 {
    let (a, b) = (apply(&BRADFORD, xyz_of(from)), apply(&BRADFORD, xyz_of(to)));
    let scale: M3 =
        std::array::from_fn(|i| std::array::from_fn(|j| if i == j { b[i] / a[i] } else { 0.0 }));
    mul(&inverse(&BRADFORD), &mul(&scale, &BRADFORD))
}

impl Gamut {
    /// Parses `srgb`, `rec2020` or `acescg` (case ignored).
    pub fn parse(name: &str) -> Result<Gamut, String> {
        match name.to_ascii_lowercase().as_str() {
            "srgb" | "rec709" => Ok(Gamut::Srgb),
            "rec2020" | "bt2020" => Ok(Gamut::Rec2020),
            "acescg" => Ok(Gamut::AcesCg),
            other => Err(format!(
                "unknown gamut '{other}' (expected srgb, rec2020 or acescg)"
            )),
        }
    }

    /// The name written into the EXR header.
    pub fn name(self) -> &'static str {
        match self {
            Gamut::Srgb => "linear sRGB (Rec. 709, D65)",
            Gamut::Rec2020 => "linear Rec. 2020 (D65)",
            Gamut::AcesCg => "ACEScg (AP1, ACES white)",
        }
    }

    fn primaries(self) -> &'static Primaries {
        match self {
            Gamut::Srgb => &SRGB,
            Gamut::Rec2020 => &REC2020,
            Gamut::AcesCg => &ACES_AP1,
        }
    }

    /// Primaries and white point (x, y) of red, green, blue, white: what the EXR `chromaticities`
    /// attribute holds.
    pub fn chromaticities(self) -> [[f32; 2]; 4] {
        self.primaries().map(|c| [c[0] as f32, c[1] as f32])
    }

    /// The linear map from the film's linear sRGB to this gamut (the identity for sRGB).
    pub fn from_linear_srgb(self) -> [[f32; 3]; 3] {
        let m = self.matrix();
        std::array::from_fn(|i| std::array::from_fn(|j| m[i][j] as f32))
    }

    fn matrix(self) -> M3 {
        if self == Gamut::Srgb {
            return std::array::from_fn(|i| std::array::from_fn(|j| f64::from(i == j)));
        }
        let p = self.primaries();
        let to_xyz = mul(&adapt(SRGB[3], p[3]), &rgb_to_xyz(&SRGB));
        mul(&inverse(&rgb_to_xyz(p)), &to_xyz)
    }

    /// `rgb` (linear sRGB) in this gamut.
    #[inline]
    pub fn convert(self, rgb: [f32; 3]) -> [f32; 3] {
        if self == Gamut::Srgb {
            return rgb;
        }
        let m = self.from_linear_srgb();
        std::array::from_fn(|i| m[i][0] * rgb[0] + m[i][1] * rgb[1] + m[i][2] * rgb[2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: [f32; 3], b: [f32; 3], tol: f32) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
    }

    #[test]
    fn srgb_to_rec2020_is_the_published_matrix() {
        // ITU-R BT.2087-0, Table 2 (Rec. 709 -> Rec. 2020, linear): rows of the matrix.
        let m = Gamut::Rec2020.from_linear_srgb();
        let bt2087 = [
            [0.6274, 0.3293, 0.0433],
            [0.0691, 0.9195, 0.0114],
            [0.0164, 0.0880, 0.8956],
        ];
        for (row, want) in m.iter().zip(bt2087) {
            assert!(close(*row, want, 2e-4), "{row:?} vs {want:?}");
        }
    }

    #[test]
    fn srgb_to_acescg_matches_the_aces_conversion() {
        // The sRGB (D65) -> ACEScg matrix with Bradford adaptation, as OpenColorIO's ACES configs
        // and the ACES documentation give it.
        let m = Gamut::AcesCg.from_linear_srgb();
        let aces = [
            [0.6131, 0.3395, 0.0474],
            [0.0702, 0.9164, 0.0134],
            [0.0206, 0.1096, 0.8698],
        ];
        for (row, want) in m.iter().zip(aces) {
            assert!(close(*row, want, 1e-3), "{row:?} vs {want:?}");
        }
    }

    #[test]
    fn white_stays_white_and_srgb_is_the_identity() {
        for g in [Gamut::Srgb, Gamut::Rec2020, Gamut::AcesCg] {
            assert!(close(g.convert([1.0; 3]), [1.0; 3], 1e-4), "{g:?}");
        }
        assert_eq!(Gamut::Srgb.convert([0.2, -0.1, 3.0]), [0.2, -0.1, 3.0]);
    }

    #[test]
    fn a_colour_outside_srgb_is_inside_rec2020() {
        // Rec. 2020's own blue-violet primary, expressed in linear sRGB, has a negative component;
        // mapped to Rec. 2020 it is the pure primary.
        let m = Gamut::Rec2020.matrix();
        let primary = apply(&inverse(&m), [0.0, 0.0, 1.0]).map(|v| v as f32);
        assert!(primary.iter().any(|&v| v < 0.0), "{primary:?}");
        assert!(close(
            Gamut::Rec2020.convert(primary),
            [0.0, 0.0, 1.0],
            1e-5
        ));
    }

    #[test]
    fn names_parse() {
        assert_eq!(Gamut::parse("Rec2020"), Ok(Gamut::Rec2020));
        assert_eq!(Gamut::parse("acescg"), Ok(Gamut::AcesCg));
        assert!(Gamut::parse("p3").unwrap_err().contains("rec2020"));
    }
}
