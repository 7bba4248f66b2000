//! The scene description: plain data, independent of how it will be rendered.
//!
//! This is the contract between the parser (which fills it from pbrt-v3 or pbrt-v4 files, mapping both
//! versions' names onto one vocabulary) and the renderer (which builds BVHs, materials and lights from
//! it). A test can build one by hand. All lengths are scene units; all transforms are object-to-world.

pub use crate::cherenkov_light::CherenkovLightDesc;
use std::path::PathBuf;
use std::sync::Arc;

/// Where something came from in the input: file, line and column (1-based).
#[derive(Clone, Debug, PartialEq, Eq, Hash, Default)]
pub struct Loc {
    /// Path of the file, as opened.
    pub file: Arc<str>,
    /// Line, 1-based.
    pub line: u32,
    /// Column, 1-based, in characters.
    pub col: u32,
}

impl std::fmt::Display for Loc {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.col)
    }
}

/// A non-fatal problem: something unknown or unsupported, with what is used instead.
#[derive(Clone, Debug, PartialEq)]
pub struct Warning {
    /// Where it was found.
    pub loc: Loc,
    /// What was found and what will be used instead.
    pub message: String,
}

/// A 4x4 affine transform, row-major, with its inverse (`m * p` maps object space to world space).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Row-major matrix.
    pub m: [[f64; 4]; 4],
    /// Its inverse.
    pub m_inv: [[f64; 4]; 4],
}

impl Transform {
    /// The identity.
    pub const IDENTITY: Transform = Transform {
        m: [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ],
        m_inv: [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ],
    };

    /// Applies the transform to a point.
    pub fn point(&self, p: [f64; 3]) -> [f64; 3] {
        let m = &self.m;
        let mut r = [0.0; 4];
        for (i, ri) in r.iter_mut().enumerate() {
            *ri = m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + m[i][3];
        }
        if r[3] != 1.0 && r[3] != 0.0 {
            [r[0] / r[3], r[1] / r[3], r[2] / r[3]]
        } else {
            [r[0], r[1], r[2]]
        }
    }

    /// Applies the transform to a direction (no translation).
    pub fn vector(&self, v: [f64; 3]) -> [f64; 3] {
        let m = &self.m;
        [
            m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
            m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
        ]
    }

    /// Applies the transform to a normal (inverse transpose).
    pub fn normal(&self, n: [f64; 3]) -> [f64; 3] {
        let mi = &self.m_inv;
        [
            mi[0][0] * n[0] + mi[1][0] * n[1] + mi[2][0] * n[2],
            mi[0][1] * n[0] + mi[1][1] * n[1] + mi[2][1] * n[2],
            mi[0][2] * n[0] + mi[1][2] * n[1] + mi[2][2] * n[2],
        ]
    }

    /// True if the transform flips handedness (negative determinant of the 3x3 part).
    pub fn swaps_handedness(&self) -> bool {
        let m = &self.m;
        let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
        det < 0.0
    }
}

impl Default for Transform {
    fn default() -> Self {
        Transform::IDENTITY
    }
}

/// A spectrum as the file gave it; the renderer turns it into a spectral function, knowing from where it
/// is used whether it is a reflectance (bounded), an illuminant or an unbounded quantity (eta, k).
#[derive(Clone, Debug, PartialEq)]
pub enum SpectrumDesc {
    /// A constant value at every wavelength (a `float` where a spectrum was expected).
    Constant(f32),
    /// Linear RGB in the scene's colour space (sRGB unless `ColorSpace` said otherwise).
    Rgb([f32; 3]),
    /// A blackbody of the given temperature in kelvin, normalised to a peak of 1 (pbrt-v4 semantics).
    Blackbody {
        /// Temperature in kelvin.
        kelvin: f32,
    },
    /// (wavelength nm, value) pairs, sorted by wavelength (inline or read from a .spd file).
    Sampled(Vec<(f32, f32)>),
    /// A named spectrum: pbrt-v4's (`metal-Cu-eta`, `stdillum-D65`, `glass-BK7`...) or ours
    /// (`water`, `heavy-water`, `glass-BK7`, `fused-silica`, `pmma`, `air`).
    Named(String),
}

/// A float parameter: a value or a reference to a float texture (index into [`Scene::textures`]).
#[derive(Clone, Debug, PartialEq)]
pub enum FloatTex {
    /// A constant.
    Value(f32),
    /// A float texture.
    Texture(u32),
}

/// A spectrum parameter: a value or a reference to a spectrum texture (index into [`Scene::textures`]).
#[derive(Clone, Debug, PartialEq)]
pub enum SpectrumTex {
    /// A constant spectrum.
    Value(SpectrumDesc),
    /// A spectrum texture.
    Texture(u32),
}

/// A triangle mesh in object space. Every mesh-like shape (`trianglemesh`, `plymesh`, `loopsubdiv` after
/// subdivision, `bilinearmesh` split into triangles, OBJ files) arrives as one of these.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// Three vertex indices per triangle.
    pub indices: Vec<u32>,
    /// Per-vertex shading normals, if given.
    pub normals: Option<Vec<[f32; 3]>>,
    /// Per-vertex texture coordinates, if given.
    pub uvs: Option<Vec<[f32; 2]>>,
}

/// The geometry of a shape, in object space.
#[derive(Clone, Debug, PartialEq)]
pub enum ShapeKind {
    /// Triangles (shared: instances and repeated shapes point at the same data).
    Mesh(Arc<Mesh>),
    /// pbrt's sphere: centred at the origin, cut to z in [zmin, zmax] and phi in [0, phimax degrees].
    Sphere {
        /// Radius.
        radius: f32,
        /// Lower z cut.
        zmin: f32,
        /// Upper z cut.
        zmax: f32,
        /// Sweep in degrees.
        phimax: f32,
    },
    /// pbrt's disk: in the plane z = height, facing +z.
    Disk {
        /// z of the plane.
        height: f32,
        /// Outer radius.
        radius: f32,
        /// Inner radius (an annulus when > 0).
        inner_radius: f32,
        /// Sweep in degrees.
        phimax: f32,
    },
    /// pbrt's cylinder: around the z axis, open at both ends.
    Cylinder {
        /// Radius.
        radius: f32,
        /// Lower z.
        zmin: f32,
        /// Upper z.
        zmax: f32,
        /// Sweep in degrees.
        phimax: f32,
    },
}

/// An area light attached to the shape that follows `AreaLightSource`.
#[derive(Clone, Debug, PartialEq)]
pub enum AreaLightDesc {
    /// pbrt's `diffuse` area light.
    Diffuse {
        /// Emitted radiance (`L`), an illuminant.
        l: SpectrumDesc,
        /// Emits from both faces.
        two_sided: bool,
        /// Multiplier (`scale`).
        scale: f32,
        /// Total power in watts (pbrt-v4 `power`); when set, it replaces the radiance scale.
        power: Option<f32>,
    },
    /// `AreaLightSource "cherenkov"`: particles leave the surface of the shape
    /// (docs/cherenkov-light.md, "Scene syntax").
    Cherenkov(CherenkovLightDesc),
}

/// One shape placed in the world (or in an object prototype, in object space).
#[derive(Clone, Debug, PartialEq)]
pub struct ShapeDesc {
    /// The geometry.
    pub kind: ShapeKind,
    /// Object-to-world (or object-to-prototype inside `ObjectBegin`).
    pub transform: Transform,
    /// `ReverseOrientation` was in effect: normals are flipped.
    pub reverse_orientation: bool,
    /// Index into [`Scene::materials`].
    pub material: u32,
    /// The area light, if any.
    pub area_light: Option<AreaLightDesc>,
    /// (inside, outside) media, indices into [`Scene::media`]; `None` = no medium.
    pub medium_interface: Option<(Option<u32>, Option<u32>)>,
    /// Alpha cut-out: a float value or texture (`alpha`); `None` = opaque.
    pub alpha: Option<FloatTex>,
    /// Where the `Shape` directive was.
    pub loc: Loc,
}

/// Microfacet roughness parameters shared by rough materials.
#[derive(Clone, Debug, PartialEq)]
pub struct Roughness {
    /// Roughness along u.
    pub u: FloatTex,
    /// Roughness along v.
    pub v: FloatTex,
    /// `remaproughness`: the values are perceptual and must be mapped to alpha.
    pub remap: bool,
}

/// A material in the common vocabulary of pbrt-v3 and pbrt-v4.
#[derive(Clone, Debug, PartialEq)]
pub enum MaterialKind {
    /// v3 `matte` (Kd; sigma ignored with a warning when non-zero), v4 `diffuse` (reflectance).
    Diffuse {
        /// Albedo.
        reflectance: SpectrumTex,
    },
    /// v3 `glass` (Kr, Kt assumed 1), v4 `dielectric`; `eta` may be dispersive.
    Dielectric {
        /// Index of refraction (a number, a named medium such as `water`, or a table).
        eta: SpectrumDesc,
        /// Microfacet roughness (0 = smooth).
        roughness: Roughness,
    },
    /// v4 `thindielectric`.
    ThinDielectric {
        /// Index of refraction.
        eta: SpectrumDesc,
    },
    /// v3 `metal`, v4 `conductor`: given by eta and k, or by a `reflectance` (v4).
    Conductor {
        /// Real part of the index.
        eta: SpectrumTex,
        /// Imaginary part (absorption).
        k: SpectrumTex,
        /// If set, an artist reflectance replaces eta/k (pbrt-v4 semantics).
        reflectance: Option<SpectrumTex>,
        /// Microfacet roughness.
        roughness: Roughness,
    },
    /// v3 `mirror`: a perfect specular reflector with reflectance `Kr`.
    Mirror {
        /// Reflectance.
        reflectance: SpectrumTex,
    },
    /// v4 `coateddiffuse`: a dielectric coating over a diffuse base.
    CoatedDiffuse {
        /// Base albedo.
        reflectance: SpectrumTex,
        /// Coating roughness.
        roughness: Roughness,
        /// Coating thickness.
        thickness: FloatTex,
        /// Coating index.
        eta: SpectrumDesc,
    },
    /// v3 `plastic`: diffuse Kd plus a glossy dielectric-Fresnel lobe Ks.
    Plastic {
        /// Diffuse reflectance.
        kd: SpectrumTex,
        /// Specular reflectance.
        ks: SpectrumTex,
        /// Isotropic roughness.
        roughness: FloatTex,
        /// `remaproughness`.
        remap: bool,
    },
    /// v3 `substrate`: Ashikhmin-Shirley FresnelBlend of Kd under a glossy Ks coat.
    Substrate {
        /// Diffuse reflectance.
        kd: SpectrumTex,
        /// Specular reflectance at normal incidence.
        ks: SpectrumTex,
        /// Roughness.
        roughness: Roughness,
    },
    /// v3 `uber`: diffuse, glossy, specular reflection and transmission, opacity.
    Uber {
        /// Diffuse.
        kd: SpectrumTex,
        /// Glossy.
        ks: SpectrumTex,
        /// Specular reflection.
        kr: SpectrumTex,
        /// Specular transmission.
        kt: SpectrumTex,
        /// Roughness of the glossy lobe.
        roughness: Roughness,
        /// Index of refraction.
        eta: SpectrumDesc,
        /// Opacity (1 = opaque).
        opacity: SpectrumTex,
    },
    /// v3 `translucent`.
    Translucent {
        /// Diffuse.
        kd: SpectrumTex,
        /// Glossy.
        ks: SpectrumTex,
        /// Fraction reflected.
        reflect: SpectrumTex,
        /// Fraction transmitted.
        transmit: SpectrumTex,
        /// Roughness.
        roughness: FloatTex,
        /// `remaproughness`.
        remap: bool,
    },
    /// v4 `diffusetransmission`.
    DiffuseTransmission {
        /// Diffuse reflectance.
        reflectance: SpectrumTex,
        /// Diffuse transmittance.
        transmittance: SpectrumTex,
        /// Multiplier on both.
        scale: f32,
    },
    /// v3/v4 `mix`: chooses between two materials by `amount` (the weight of the second).
    Mix {
        /// Indices into [`Scene::materials`].
        materials: [u32; 2],
        /// Weight of `materials[1]`.
        amount: FloatTex,
    },
    /// `interface` / `""` / `none`: no surface, only a boundary between media.
    Interface,
}

/// A material with the context it was declared in.
#[derive(Clone, Debug, PartialEq)]
pub struct MaterialDesc {
    /// The name given by `MakeNamedMaterial`, or empty.
    pub name: String,
    /// What it is.
    pub kind: MaterialKind,
    /// Bump map (`bumpmap` / v4 `displacement`), a float texture.
    pub bump: Option<FloatTex>,
    /// Where it was declared.
    pub loc: Loc,
}

/// How a texture maps surface points to texture coordinates.
#[derive(Clone, Debug, PartialEq)]
pub enum TextureMapping {
    /// (u, v) -> (su u + du, sv v + dv).
    Uv {
        /// Scale in u.
        su: f32,
        /// Scale in v.
        sv: f32,
        /// Offset in u.
        du: f32,
        /// Offset in v.
        dv: f32,
    },
}

/// Image wrap mode of an `imagemap`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WrapMode {
    /// Tile.
    Repeat,
    /// Zero outside [0, 1].
    Black,
    /// Clamp to the edge.
    Clamp,
}

/// The kinds of texture in the common vocabulary.
#[derive(Clone, Debug, PartialEq)]
pub enum TextureKind {
    /// `constant`.
    Constant(SpectrumTex),
    /// `imagemap` (PNG, EXR...).
    ImageMap {
        /// Resolved path of the image file.
        filename: PathBuf,
        /// Wrap mode.
        wrap: WrapMode,
        /// Multiplier.
        scale: f32,
        /// `invert`: 1 - value.
        invert: bool,
        /// The 8-bit values are sRGB-encoded (v3 `gamma`, v4 `encoding "sRGB"`); false for linear.
        srgb: bool,
    },
    /// `checkerboard` (2D).
    Checkerboard {
        /// First texture (even squares).
        tex1: SpectrumTex,
        /// Second texture.
        tex2: SpectrumTex,
    },
    /// `scale`: `tex * scale`.
    Scale {
        /// Texture.
        tex: SpectrumTex,
        /// Multiplier.
        scale: SpectrumTex,
    },
    /// `mix`: `(1 - amount) tex1 + amount tex2`.
    Mix {
        /// First.
        tex1: SpectrumTex,
        /// Second.
        tex2: SpectrumTex,
        /// Weight of the second.
        amount: FloatTex,
    },
}

/// Whether a texture was declared `"float"` or `"spectrum"`/`"color"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TextureValue {
    /// Scalar.
    Float,
    /// Spectral.
    Spectrum,
}

/// A named texture.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureDesc {
    /// Its name.
    pub name: String,
    /// Float or spectrum.
    pub value: TextureValue,
    /// What it computes.
    pub kind: TextureKind,
    /// Its (u, v) mapping.
    pub mapping: TextureMapping,
    /// Where it was declared.
    pub loc: Loc,
}

/// A light that is not attached to a shape.
#[derive(Clone, Debug, PartialEq)]
pub enum LightKind {
    /// `point`: intensity `I` at `from`.
    Point {
        /// Position (light space).
        from: [f32; 3],
        /// Intensity, an illuminant.
        intensity: SpectrumDesc,
        /// Multiplier.
        scale: f32,
        /// Total power (v4), replaces the intensity scale when set.
        power: Option<f32>,
    },
    /// `spot`.
    Spot {
        /// Position.
        from: [f32; 3],
        /// Point it aims at.
        to: [f32; 3],
        /// Total cone half-angle, degrees.
        cone_angle: f32,
        /// Width of the falloff band, degrees.
        cone_delta: f32,
        /// Intensity.
        intensity: SpectrumDesc,
        /// Multiplier.
        scale: f32,
        /// Total power (v4).
        power: Option<f32>,
    },
    /// `distant`: radiance `L` arriving from `from - to`.
    Distant {
        /// Start of the direction.
        from: [f32; 3],
        /// End of the direction.
        to: [f32; 3],
        /// Radiance.
        radiance: SpectrumDesc,
        /// Multiplier.
        scale: f32,
        /// Illuminance (v4), replaces the scale when set.
        illuminance: Option<f32>,
    },
    /// `infinite`: constant `L` or an environment image (equirectangular for v3 `mapname`; v4's
    /// equal-area images are flagged by `equal_area`).
    Infinite {
        /// Constant radiance when no image is given.
        radiance: Option<SpectrumDesc>,
        /// Resolved path of the environment image.
        filename: Option<PathBuf>,
        /// The image uses pbrt-v4's equal-area octahedral mapping.
        equal_area: bool,
        /// Multiplier.
        scale: f32,
        /// Illuminance (v4), replaces the scale when set.
        illuminance: Option<f32>,
    },
    /// `LightSource "cherenkov"` (docs/cherenkov-light.md, "Scene syntax"): a beam of particles.
    Cherenkov(CherenkovLightDesc),
}

/// A light with its transform.
#[derive(Clone, Debug, PartialEq)]
pub struct LightDesc {
    /// What it is.
    pub kind: LightKind,
    /// Light-to-world.
    pub transform: Transform,
    /// Where it was declared.
    pub loc: Loc,
}

/// A participating medium (`MakeNamedMedium`).
#[derive(Clone, Debug, PartialEq)]
pub struct MediumDesc {
    /// Its name.
    pub name: String,
    /// `homogeneous`, `uniformgrid`, ... as written.
    pub kind: String,
    /// Its parameters, read by the renderer's media.
    pub params: ParamList,
    /// Medium-to-world.
    pub transform: Transform,
    /// Where it was declared.
    pub loc: Loc,
}

/// Projection of the camera.
#[derive(Clone, Debug, PartialEq)]
pub enum CameraKind {
    /// `perspective`.
    Perspective {
        /// Field of view in degrees, across the shorter image axis (pbrt convention).
        fov: f32,
    },
    /// `orthographic`.
    Orthographic,
}

/// The camera.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraDesc {
    /// Projection.
    pub kind: CameraKind,
    /// Camera-to-world (pbrt's camera space: +z forward, +y up; the inverse of the CTM at `Camera`).
    pub transform: Transform,
    /// Thin-lens radius (0 = pinhole).
    pub lens_radius: f32,
    /// Focal distance.
    pub focal_distance: f32,
    /// `screenwindow` [xmin xmax ymin ymax], if given.
    pub screen_window: Option<[f32; 4]>,
    /// Where it was declared (default camera: empty location).
    pub loc: Loc,
}

/// The film.
#[derive(Clone, Debug, PartialEq)]
pub struct FilmDesc {
    /// Width in pixels.
    pub x_resolution: u32,
    /// Height in pixels.
    pub y_resolution: u32,
    /// `cropwindow` [x0 x1 y0 y1] in NDC.
    pub crop_window: [f32; 4],
    /// Output file name from the scene (the command line overrides it).
    pub filename: Option<String>,
    /// Time bins of a time-resolved render (`"integer timebins"`; docs/transient.md), `None` for a
    /// steady-state film.
    pub time: Option<FilmTime>,
    /// Where it was declared.
    pub loc: Loc,
}

/// The time bins a film asks for: `"float timestart"`, `"float timebin"`, `"integer timebins"`,
/// in ns (or, with `"string timeunit" "m"`, in metres of optical path length, converted to ns),
/// and `"bool timeunwarped"` (time at the visible point instead of at the sensor).
#[derive(Clone, Debug, PartialEq)]
pub struct FilmTime {
    /// Start of the first bin, ns.
    pub start_ns: f64,
    /// Width of a bin, ns.
    pub bin_ns: f64,
    /// Number of bins.
    pub bins: u32,
    /// Time at the first scene point the camera sees (mitransient's unwarped view).
    pub unwarped: bool,
}

/// Pixel reconstruction filter.
#[derive(Clone, Debug, PartialEq)]
pub enum FilterKind {
    /// Box.
    Box,
    /// Triangle (tent).
    Triangle,
    /// Gaussian with standard deviation `sigma` (v4) or falloff `alpha` (v3).
    Gaussian {
        /// Standard deviation (v4).
        sigma: f32,
        /// Falloff (v3): exp(-alpha x^2).
        alpha: f32,
    },
    /// Mitchell-Netravali.
    Mitchell {
        /// B.
        b: f32,
        /// C.
        c: f32,
    },
    /// Windowed sinc.
    Sinc {
        /// Cycles.
        tau: f32,
    },
}

/// The pixel filter.
#[derive(Clone, Debug, PartialEq)]
pub struct FilterDesc {
    /// Which filter.
    pub kind: FilterKind,
    /// Half-width in x and y, pixels.
    pub radius: [f32; 2],
}

/// The sampler (we use our own; this keeps what the file asked for).
#[derive(Clone, Debug, PartialEq)]
pub struct SamplerDesc {
    /// Name as written (`halton`, `sobol`, `zsobol`, `stratified`, `random`...).
    pub name: String,
    /// Samples per pixel (v4 `pixelsamples`; v3 stratified `xsamples * ysamples`).
    pub pixel_samples: u32,
    /// Seed, if given.
    pub seed: Option<u64>,
}

/// The integrator and its settings.
#[derive(Clone, Debug, PartialEq)]
pub struct IntegratorDesc {
    /// Name as written (`path`, `volpath`, `sppm`, `bdpt`, ...).
    pub name: String,
    /// `maxdepth` (pbrt default 5).
    pub max_depth: u32,
    /// All parameters, for integrator-specific settings (SPPM's `photonsperiteration`, ...).
    pub params: ParamList,
    /// Where it was declared.
    pub loc: Loc,
}

/// An object prototype (`ObjectBegin` ... `ObjectEnd`).
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectDesc {
    /// Its name.
    pub name: String,
    /// Shapes in prototype space.
    pub shapes: Vec<ShapeDesc>,
}

/// A placed copy of an object prototype.
#[derive(Clone, Debug, PartialEq)]
pub struct InstanceDesc {
    /// Index into [`Scene::objects`].
    pub object: u32,
    /// Prototype-to-world.
    pub transform: Transform,
    /// Where `ObjectInstance` was.
    pub loc: Loc,
}

/// Everything a scene file describes.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The camera.
    pub camera: CameraDesc,
    /// The film.
    pub film: FilmDesc,
    /// The sampler.
    pub sampler: SamplerDesc,
    /// The pixel filter.
    pub filter: FilterDesc,
    /// The integrator.
    pub integrator: IntegratorDesc,
    /// Shapes in the world (not in prototypes).
    pub shapes: Vec<ShapeDesc>,
    /// Materials, referenced by index.
    pub materials: Vec<MaterialDesc>,
    /// Textures, referenced by index.
    pub textures: Vec<TextureDesc>,
    /// Lights not attached to shapes.
    pub lights: Vec<LightDesc>,
    /// Participating media.
    pub media: Vec<MediumDesc>,
    /// Object prototypes.
    pub objects: Vec<ObjectDesc>,
    /// Instances of prototypes.
    pub instances: Vec<InstanceDesc>,
    /// The medium the camera sits in, index into `media`.
    pub camera_medium: Option<u32>,
    /// Non-fatal problems found while reading.
    pub warnings: Vec<Warning>,
}

/// A typed parameter value as written in the file.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamValue {
    /// `integer`.
    Int(Vec<i64>),
    /// `float`.
    Float(Vec<f64>),
    /// `bool`.
    Bool(Vec<bool>),
    /// `string`.
    String(Vec<String>),
    /// `point2` / `vector2`.
    Vec2(Vec<[f64; 2]>),
    /// `point`/`point3`, `vector`/`vector3`, `normal`/`normal3`.
    Vec3(Vec<[f64; 3]>),
    /// `rgb` / `color`, `spectrum`, `blackbody`.
    Spectrum(SpectrumDesc),
    /// `texture`: a texture name.
    Texture(String),
}

/// One parameter: `"type name" value`.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// The declared type as written (`float`, `point3`, `rgb`...).
    pub ty: String,
    /// The name.
    pub name: String,
    /// The value.
    pub value: ParamValue,
    /// Where the parameter's declaration string starts.
    pub loc: Loc,
}

/// A directive's parameter list, kept for the parts that read their own parameters (media, integrator
/// settings).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ParamList(pub Vec<Param>);

impl ParamList {
    /// The parameter called `name`, if present.
    pub fn get(&self, name: &str) -> Option<&Param> {
        self.0.iter().find(|p| p.name == name)
    }

    /// First float (or integer) value of `name`.
    pub fn float(&self, name: &str) -> Option<f64> {
        match &self.get(name)?.value {
            ParamValue::Float(v) => v.first().copied(),
            ParamValue::Int(v) => v.first().map(|&i| i as f64),
            _ => None,
        }
    }

    /// First integer value of `name`.
    pub fn int(&self, name: &str) -> Option<i64> {
        match &self.get(name)?.value {
            ParamValue::Int(v) => v.first().copied(),
            _ => None,
        }
    }

    /// First string value of `name`.
    pub fn string(&self, name: &str) -> Option<&str> {
        match &self.get(name)?.value {
            ParamValue::String(v) => v.first().map(|s| s.as_str()),
            _ => None,
        }
    }

    /// First bool value of `name`.
    pub fn bool(&self, name: &str) -> Option<bool> {
        match &self.get(name)?.value {
            ParamValue::Bool(v) => v.first().copied(),
            _ => None,
        }
    }

    /// First 3-vector value of `name`.
    pub fn vec3(&self, name: &str) -> Option<[f64; 3]> {
        match &self.get(name)?.value {
            ParamValue::Vec3(v) => v.first().copied(),
            _ => None,
        }
    }
}
