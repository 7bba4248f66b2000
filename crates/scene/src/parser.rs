//! The directive loop: reads tokens, keeps pbrt's graphics state (transforms, materials, area lights,
//! media, attribute blocks, object prototypes) and hands each directive's parameters to the builder of
//! its kind. Both pbrt-v3 and pbrt-v4 directives are accepted.

use crate::args::{err_at, numbers, string_arg};
use crate::description::*;
use crate::error::SceneError;
use crate::lexer::{Lexer, TokKind, Token};
use crate::params::{parse_params, Params};
use crate::state::{Block, State};
use crate::{camera, lights, materials, shapes, textures, transform as xf};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Deepest allowed nesting of `Include`/`Import`.
const MAX_INCLUDE_DEPTH: usize = 64;

/// Deepest allowed nesting of attribute, transform and object blocks.
const MAX_BLOCK_DEPTH: usize = 10_000;

/// Which block of the file the parser is in: pbrt's options block (camera, film, sampler, ...)
/// before `WorldBegin`, the world block (shapes, lights, materials) after it, and the end of a
/// pbrt-v3 file after `WorldEnd`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Phase {
    Options,
    World,
    Ended,
}

/// Directives allowed only before `WorldBegin` (pbrt-v4's `VERIFY_OPTIONS`).
const OPTIONS_ONLY: &[&[u8]] = &[
    b"Camera",
    b"Film",
    b"Sampler",
    b"PixelFilter",
    b"Integrator",
    b"Accelerator",
    b"WorldBegin",
];

/// Directives allowed only after `WorldBegin` (pbrt-v4's `VERIFY_WORLD`).
const WORLD_ONLY: &[&[u8]] = &[
    b"Shape",
    b"Material",
    b"MakeNamedMaterial",
    b"NamedMaterial",
    b"Texture",
    b"LightSource",
    b"AreaLightSource",
    b"AttributeBegin",
    b"AttributeEnd",
    b"Attribute",
    b"TransformBegin",
    b"TransformEnd",
    b"ReverseOrientation",
    b"ObjectBegin",
    b"ObjectEnd",
    b"ObjectInstance",
    b"WorldEnd",
];

/// Every directive of the pbrt-v3 and pbrt-v4 languages that is read here.
const DIRECTIVES: &[&[u8]] = &[
    b"Identity",
    b"Translate",
    b"Scale",
    b"Rotate",
    b"LookAt",
    b"Transform",
    b"ConcatTransform",
    b"CoordinateSystem",
    b"CoordSysTransform",
    b"TransformTimes",
    b"ActiveTransform",
    b"ColorSpace",
    b"Option",
    b"MakeNamedMedium",
    b"MediumInterface",
    b"Include",
    b"Import",
];

/// Names and tables shared by the builders of materials, textures and shapes.
pub(crate) struct Tables {
    /// Named materials.
    pub named_materials: HashMap<String, u32>,
    /// Float textures by name.
    pub float_textures: HashMap<String, u32>,
    /// Spectrum textures by name.
    pub spectrum_textures: HashMap<String, u32>,
    /// Meshes read from files, shared by every shape that names the same file.
    pub mesh_cache: HashMap<PathBuf, Arc<Mesh>>,
}

/// Builds a [`Scene`] from directives.
pub(crate) struct Parser {
    pub scene: Scene,
    pub tables: Tables,
    state: State,
    stack: Vec<(Block, State, Loc)>,
    media: HashMap<String, u32>,
    named_coords: HashMap<String, [Transform; 2]>,
    objects: HashMap<String, u32>,
    current_object: Option<usize>,
    include_stack: Vec<PathBuf>,
    default_material: Option<u32>,
    camera_medium: Option<(String, Loc)>,
    /// Per material id, the medium inside it (`"string interior"`, docs/media.md).
    material_interior: HashMap<u32, u32>,
    seed_option: Option<u64>,
    warned_motion: bool,
    phase: Phase,
}

impl Parser {
    /// A parser with pbrt's defaults.
    pub fn new() -> Self {
        Parser {
            scene: Scene {
                camera: camera::default_camera(),
                film: camera::default_film(),
                sampler: camera::default_sampler(),
                filter: camera::default_filter(),
                integrator: camera::default_integrator(),
                shapes: Vec::new(),
                materials: Vec::new(),
                textures: Vec::new(),
                lights: Vec::new(),
                media: Vec::new(),
                objects: Vec::new(),
                instances: Vec::new(),
                camera_medium: None,
                warnings: Vec::new(),
            },
            tables: Tables {
                named_materials: HashMap::new(),
                float_textures: HashMap::new(),
                spectrum_textures: HashMap::new(),
                mesh_cache: HashMap::new(),
            },
            state: State::default(),
            stack: Vec::new(),
            media: HashMap::new(),
            named_coords: HashMap::new(),
            objects: HashMap::new(),
            current_object: None,
            include_stack: Vec::new(),
            default_material: None,
            camera_medium: None,
            material_interior: HashMap::new(),
            seed_option: None,
            warned_motion: false,
            phase: Phase::Options,
        }
    }

    fn warn(&mut self, loc: Loc, message: impl Into<String>) {
        self.scene.warnings.push(Warning {
            loc,
            message: message.into(),
        });
    }

    /// Parses one file's text; `path` (if any) is its location on disk, for include loops.
    pub fn run(
        &mut self,
        src: &[u8],
        file: Arc<str>,
        base: &Path,
        path: Option<PathBuf>,
    ) -> Result<(), SceneError> {
        if let Some(p) = &path {
            self.include_stack.push(p.clone());
        }
        let mut lx = Lexer::new(src, file);
        let r = self.directives(&mut lx, base);
        if path.is_some() {
            self.include_stack.pop();
        }
        r
    }

    fn directives(&mut self, lx: &mut Lexer, base: &Path) -> Result<(), SceneError> {
        while let Some(t) = lx.next()? {
            if t.kind != TokKind::Word {
                return Err(err_at(
                    lx,
                    Some(&t),
                    "a directive (Shape, Material, WorldBegin, ...)",
                ));
            }
            let loc = lx.loc(&t);
            self.directive(lx, base, &t, loc)?;
        }
        Ok(())
    }

    fn apply(&mut self, t: Option<Transform>, loc: Loc, what: &str) {
        match t {
            Some(t) => {
                for i in 0..2 {
                    if self.state.active[i] {
                        self.state.ctm[i] = xf::compose(&self.state.ctm[i], &t);
                    }
                }
            }
            None => self.warn(
                loc,
                format!("{what} is singular or degenerate; the directive is ignored"),
            ),
        }
    }

    fn set_ctm(&mut self, t: Option<Transform>, loc: Loc, what: &str) {
        match t {
            Some(t) => {
                for i in 0..2 {
                    if self.state.active[i] {
                        self.state.ctm[i] = t;
                    }
                }
            }
            None => self.warn(loc, format!("{what} is singular; the directive is ignored")),
        }
    }

    /// Refuses a directive that is unknown or does not belong in the current block, as pbrt-v4 does.
    fn check_block(&self, lx: &Lexer, t: &Token, loc: &Loc) -> Result<(), SceneError> {
        let name = String::from_utf8_lossy(t.text);
        let known = |set: &[&[u8]]| set.contains(&t.text);
        if !(known(OPTIONS_ONLY) || known(WORLD_ONLY) || known(DIRECTIVES)) {
            return Err(err_at(
                lx,
                Some(t),
                "a directive (Shape, Material, LightSource, WorldBegin, ...)",
            ));
        }
        let message = match self.phase {
            Phase::Ended => Some(format!(
                "expected the end of the input after WorldEnd (one world per file), found {name}"
            )),
            Phase::World if t.text == b"WorldBegin" => Some(
                "expected one WorldBegin per scene, found a second WorldBegin".to_string(),
            ),
            Phase::World if known(OPTIONS_ONLY) => Some(format!(
                "expected {name} before WorldBegin (options cannot be set inside the world block), found it after"
            )),
            Phase::Options if known(WORLD_ONLY) => Some(format!(
                "expected WorldBegin before {name} (scene description must be inside the world block), found {name} first"
            )),
            _ => None,
        };
        match message {
            Some(m) => Err(SceneError::new(loc.clone(), m)),
            None => Ok(()),
        }
    }

    /// Reads one directive: checks that it belongs in the current block, then reads it by group.
    fn directive(
        &mut self,
        lx: &mut Lexer,
        base: &Path,
        t: &Token,
        loc: Loc,
    ) -> Result<(), SceneError> {
        self.check_block(lx, t, &loc)?;
        match t.text {
            b"Camera" | b"Film" | b"Sampler" | b"PixelFilter" | b"Integrator" | b"Accelerator"
            | b"ColorSpace" | b"Option" | b"WorldBegin" | b"WorldEnd" => {
                self.options_directive(lx, base, t, loc)
            }
            b"Identity"
            | b"Translate"
            | b"Scale"
            | b"Rotate"
            | b"LookAt"
            | b"Transform"
            | b"ConcatTransform"
            | b"CoordinateSystem"
            | b"CoordSysTransform"
            | b"ReverseOrientation"
            | b"TransformTimes"
            | b"ActiveTransform" => self.transform_directive(lx, t, loc),
            b"AttributeBegin" | b"TransformBegin" | b"AttributeEnd" | b"TransformEnd"
            | b"Attribute" => self.block_directive(lx, base, t, loc),
            b"Material" | b"MakeNamedMaterial" | b"NamedMaterial" | b"Texture" => {
                self.material_directive(lx, base, t, loc)
            }
            b"LightSource" | b"AreaLightSource" => self.light_directive(lx, base, t, loc),
            b"Shape" => self.shape(lx, base, loc),
            b"MakeNamedMedium" | b"MediumInterface" => self.medium_directive(lx, base, t, loc),
            b"ObjectBegin" | b"ObjectEnd" | b"ObjectInstance" => self.object_directive(lx, t, loc),
            b"Include" | b"Import" => {
                let (name, nloc) = string_arg(lx, "a file name")?;
                self.include(&base.join(&name), nloc)
            }
            // `check_block` refused every other word.
            _ => Err(err_at(lx, Some(t), "a directive")),
        }
    }

    /// Reads a transform directive: the CTM, named coordinate systems, orientation, motion times.
    fn transform_directive(
        &mut self,
        lx: &mut Lexer,
        t: &Token,
        loc: Loc,
    ) -> Result<(), SceneError> {
        match t.text {
            b"Identity" => self.set_ctm(Some(Transform::IDENTITY), loc, "Identity"),
            b"Translate" => {
                let v = numbers::<3>(lx, "Translate dx dy dz")?;
                self.apply(Some(xf::translate(v)), loc, "Translate");
            }
            b"Scale" => {
                let v = numbers::<3>(lx, "Scale sx sy sz")?;
                self.apply(xf::scale(v), loc, "Scale");
            }
            b"Rotate" => {
                let v = numbers::<4>(lx, "Rotate angle x y z")?;
                self.apply(xf::rotate(v[0], [v[1], v[2], v[3]]), loc, "Rotate");
            }
            b"LookAt" => {
                let v = numbers::<9>(lx, "LookAt eye target up")?;
                let t = xf::look_at([v[0], v[1], v[2]], [v[3], v[4], v[5]], [v[6], v[7], v[8]]);
                self.apply(t, loc, "LookAt (up parallel to the view direction)");
            }
            b"Transform" => {
                let v = numbers::<16>(lx, "Transform matrix")?;
                self.set_ctm(xf::from_matrix(xf::from_pbrt_values(&v)), loc, "Transform");
            }
            b"ConcatTransform" => {
                let v = numbers::<16>(lx, "ConcatTransform matrix")?;
                self.apply(
                    xf::from_matrix(xf::from_pbrt_values(&v)),
                    loc,
                    "ConcatTransform",
                );
            }
            b"CoordinateSystem" => {
                let (name, _) = string_arg(lx, "a coordinate system name")?;
                self.named_coords.insert(name, self.state.ctm);
            }
            b"CoordSysTransform" => {
                let (name, nloc) = string_arg(lx, "a coordinate system name")?;
                match self.named_coords.get(&name) {
                    Some(c) => self.state.ctm = *c,
                    None => self.warn(
                        nloc,
                        format!("unknown coordinate system \"{name}\"; the directive is ignored"),
                    ),
                }
            }
            b"ReverseOrientation" => {
                self.state.reverse_orientation = !self.state.reverse_orientation
            }
            b"TransformTimes" => {
                numbers::<2>(lx, "TransformTimes start end")?;
            }
            b"ActiveTransform" => {
                let a = lx.next()?;
                self.state.active = match a.as_ref().map(|t| t.text) {
                    Some(b"StartTime") => [true, false],
                    Some(b"EndTime") => [false, true],
                    Some(b"All") => [true, true],
                    _ => return Err(err_at(lx, a.as_ref(), "StartTime, EndTime or All")),
                };
            }
            // `directive` sends only this group's words here.
            _ => return Err(err_at(lx, Some(t), "a directive")),
        }
        Ok(())
    }

    /// Reads an options directive (camera, film, sampler, integrator, ...) or `WorldBegin`/`WorldEnd`.
    fn options_directive(
        &mut self,
        lx: &mut Lexer,
        base: &Path,
        t: &Token,
        loc: Loc,
    ) -> Result<(), SceneError> {
        match t.text {
            b"Camera" => self.camera(lx, base, loc)?,
            b"Film" => {
                let (name, _) = string_arg(lx, "a film type")?;
                let mut p = parse_params(lx, base)?;
                self.scene.film = camera::film(&name, &mut p, loc, &mut self.scene.warnings)?;
                p.report_unused(&format!("Film \"{name}\""), &mut self.scene.warnings);
            }
            b"Sampler" => {
                let (name, _) = string_arg(lx, "a sampler type")?;
                let mut p = parse_params(lx, base)?;
                self.scene.sampler =
                    camera::sampler(&name, &mut p, &loc, &mut self.scene.warnings)?;
                p.report_unused(&format!("Sampler \"{name}\""), &mut self.scene.warnings);
            }
            b"PixelFilter" => {
                let (name, _) = string_arg(lx, "a filter type")?;
                let mut p = parse_params(lx, base)?;
                self.scene.filter = camera::filter(&name, &mut p, loc, &mut self.scene.warnings)?;
                p.report_unused(&format!("PixelFilter \"{name}\""), &mut self.scene.warnings);
            }
            b"Integrator" => {
                let (name, _) = string_arg(lx, "an integrator type")?;
                let p = parse_params(lx, base)?;
                self.scene.integrator =
                    camera::integrator(&name, p, loc, &mut self.scene.warnings)?;
            }
            b"Accelerator" => {
                string_arg(lx, "an accelerator type")?;
                parse_params(lx, base)?;
            }
            b"ColorSpace" => {
                let (name, nloc) = string_arg(lx, "a colour space name")?;
                if name != "srgb" {
                    self.warn(
                        nloc,
                        format!(
                            "colour space \"{name}\" is not supported; RGB values are read as sRGB instead"
                        ),
                    );
                }
            }
            b"Option" => {
                let p = parse_params(lx, base)?;
                for param in p.list {
                    match (param.name.as_str(), &param.value) {
                        ("seed", ParamValue::Int(v)) if !v.is_empty() => {
                            self.seed_option = Some(v[0] as u64)
                        }
                        _ => self.warn(
                            param.loc.clone(),
                            format!(
                                "Option \"{}\" has no effect here; it is ignored",
                                param.name
                            ),
                        ),
                    }
                }
            }
            b"WorldBegin" => {
                self.phase = Phase::World;
                self.state.ctm = [Transform::IDENTITY; 2];
                self.named_coords.insert("world".into(), self.state.ctm);
            }
            b"WorldEnd" => self.phase = Phase::Ended,
            // `directive` sends only this group's words here.
            _ => return Err(err_at(lx, Some(t), "a directive")),
        }
        Ok(())
    }

    /// Reads the begin or end of an attribute or transform block, or an `Attribute` default.
    fn block_directive(
        &mut self,
        lx: &mut Lexer,
        base: &Path,
        t: &Token,
        loc: Loc,
    ) -> Result<(), SceneError> {
        match t.text {
            b"AttributeBegin" => self.push(Block::Attribute, loc)?,
            b"TransformBegin" => self.push(Block::Transform, loc)?,
            b"AttributeEnd" => self.pop(Block::Attribute, loc)?,
            b"TransformEnd" => self.pop(Block::Transform, loc)?,
            b"Attribute" => {
                let (target, tloc) =
                    string_arg(lx, "an attribute target (shape, light, material, ...)")?;
                let p = parse_params(lx, base)?;
                let a = &mut self.state.attributes;
                let list = match target.as_str() {
                    "shape" => &mut a.shape,
                    "light" => &mut a.light,
                    "material" => &mut a.material,
                    "medium" => &mut a.medium,
                    "texture" => &mut a.texture,
                    _ => {
                        return Err(SceneError::new(
                            tloc,
                            format!(
                                "expected an attribute target (shape, light, material, medium or texture), \
                                 found \"{target}\""
                            ),
                        ))
                    }
                };
                for param in p.list {
                    list.retain(|q| q.name != param.name);
                    list.push(param);
                }
            }
            // `directive` sends only this group's words here.
            _ => return Err(err_at(lx, Some(t), "a directive")),
        }
        Ok(())
    }

    /// Reads a material or texture directive: anonymous and named materials, their use, textures.
    fn material_directive(
        &mut self,
        lx: &mut Lexer,
        base: &Path,
        t: &Token,
        loc: Loc,
    ) -> Result<(), SceneError> {
        match t.text {
            b"Material" => {
                let (ty, _) = string_arg(lx, "a material type")?;
                let mut p = parse_params(lx, base)?;
                p.add_defaults(&self.state.attributes.material);
                let idx = self.material(String::new(), &ty, &mut p, loc)?;
                self.state.material = Some(idx);
            }
            b"MakeNamedMaterial" => {
                let (name, _) = string_arg(lx, "a material name")?;
                let mut p = parse_params(lx, base)?;
                p.add_defaults(&self.state.attributes.material);
                let ty = p.string("type", &mut self.scene.warnings).unwrap_or_else(|| {
                    self.scene.warnings.push(Warning {
                        loc: loc.clone(),
                        message: format!("MakeNamedMaterial \"{name}\" has no \"string type\"; using diffuse"),
                    });
                    "diffuse".into()
                });
                if self.tables.named_materials.contains_key(&name) {
                    self.warn(
                        loc.clone(),
                        format!("named material \"{name}\" redefined; the new one is used"),
                    );
                }
                let idx = self.material(name.clone(), &ty, &mut p, loc)?;
                self.tables.named_materials.insert(name, idx);
            }
            b"NamedMaterial" => {
                let (name, nloc) = string_arg(lx, "a material name")?;
                match self.tables.named_materials.get(&name) {
                    Some(&i) => self.state.material = Some(i),
                    None => {
                        return Err(SceneError::new(
                            nloc,
                            format!("expected the name of a material defined by MakeNamedMaterial, found \"{name}\""),
                        ))
                    }
                }
            }
            b"Texture" => self.texture(lx, base, loc)?,
            // `directive` sends only this group's words here.
            _ => return Err(err_at(lx, Some(t), "a directive")),
        }
        Ok(())
    }

    /// Reads a `Texture`: its name, value type and class, and the texture they describe.
    fn texture(&mut self, lx: &mut Lexer, base: &Path, loc: Loc) -> Result<(), SceneError> {
        let (name, _) = string_arg(lx, "a texture name")?;
        let (value, vloc) = string_arg(lx, "a texture value type (float or spectrum)")?;
        let (class, _) = string_arg(lx, "a texture class (imagemap, constant, ...)")?;
        let mut p = parse_params(lx, base)?;
        p.add_defaults(&self.state.attributes.texture);
        let value = match value.as_str() {
            "float" => TextureValue::Float,
            "spectrum" | "color" | "rgb" => TextureValue::Spectrum,
            _ => {
                return Err(SceneError::new(
                    vloc,
                    format!(
                        "expected \"float\" or \"spectrum\" as the texture type, found \"{value}\""
                    ),
                ))
            }
        };
        let desc = textures::build(
            name.clone(),
            value,
            &class,
            &mut p,
            loc,
            base,
            &self.tables,
            &mut self.scene.warnings,
        );
        p.report_unused(
            &format!("Texture \"{name}\" (\"{class}\")"),
            &mut self.scene.warnings,
        );
        let idx = self.scene.textures.len() as u32;
        self.scene.textures.push(desc);
        match value {
            TextureValue::Float => self.tables.float_textures.insert(name, idx),
            TextureValue::Spectrum => self.tables.spectrum_textures.insert(name, idx),
        };
        Ok(())
    }

    /// Reads a light: a `LightSource`, or the `AreaLightSource` of the shapes that follow.
    fn light_directive(
        &mut self,
        lx: &mut Lexer,
        base: &Path,
        t: &Token,
        loc: Loc,
    ) -> Result<(), SceneError> {
        match t.text {
            b"LightSource" => {
                if self.current_object.is_some() {
                    return Err(SceneError::new(
                        loc,
                        "expected ObjectEnd before LightSource (lights cannot be part of an object), found LightSource inside ObjectBegin",
                    ));
                }
                let (ty, _) = string_arg(lx, "a light type")?;
                let mut p = parse_params(lx, base)?;
                p.add_defaults(&self.state.attributes.light);
                let what = format!("LightSource \"{ty}\"");
                if let Some(kind) =
                    lights::light(&ty, &mut p, loc.clone(), base, &mut self.scene.warnings)?
                {
                    self.scene.lights.push(LightDesc {
                        kind,
                        transform: self.state.ctm[0],
                        loc,
                    });
                }
                p.report_unused(&what, &mut self.scene.warnings);
            }
            b"AreaLightSource" => {
                let (ty, _) = string_arg(lx, "an area light type")?;
                let mut p = parse_params(lx, base)?;
                p.add_defaults(&self.state.attributes.light);
                self.state.area_light =
                    lights::area_light(&ty, &mut p, loc, &mut self.scene.warnings)?;
                p.report_unused(
                    &format!("AreaLightSource \"{ty}\""),
                    &mut self.scene.warnings,
                );
            }
            // `directive` sends only this group's words here.
            _ => return Err(err_at(lx, Some(t), "a directive")),
        }
        Ok(())
    }

    /// Reads a medium directive: a named medium, or the medium interface of what follows.
    fn medium_directive(
        &mut self,
        lx: &mut Lexer,
        base: &Path,
        t: &Token,
        loc: Loc,
    ) -> Result<(), SceneError> {
        match t.text {
            b"MakeNamedMedium" => {
                let (name, _) = string_arg(lx, "a medium name")?;
                let mut p = parse_params(lx, base)?;
                p.add_defaults(&self.state.attributes.medium);
                let kind = p.string("type", &mut self.scene.warnings).unwrap_or_else(|| {
                    self.scene.warnings.push(Warning {
                        loc: loc.clone(),
                        message: format!("MakeNamedMedium \"{name}\" has no \"string type\"; using homogeneous"),
                    });
                    "homogeneous".into()
                });
                let idx = self.scene.media.len() as u32;
                self.scene.media.push(MediumDesc {
                    name: name.clone(),
                    kind,
                    params: p.into_list(&mut self.scene.warnings),
                    transform: self.state.ctm[0],
                    loc,
                });
                self.media.insert(name, idx);
            }
            b"MediumInterface" => {
                let (inside, _) = string_arg(lx, "an inside medium name")?;
                let outside = match lx.peek()? {
                    Some(t) if t.kind == TokKind::Str => {
                        string_arg(lx, "an outside medium name")?.0
                    }
                    _ => inside.clone(),
                };
                self.state.media = Some((inside, outside));
            }
            // `directive` sends only this group's words here.
            _ => return Err(err_at(lx, Some(t), "a directive")),
        }
        Ok(())
    }

    /// Reads an object directive: the begin or end of an object prototype, or an instance of one.
    fn object_directive(&mut self, lx: &mut Lexer, t: &Token, loc: Loc) -> Result<(), SceneError> {
        match t.text {
            b"ObjectBegin" => {
                let (name, nloc) = string_arg(lx, "an object name")?;
                if self.current_object.is_some() {
                    return Err(SceneError::new(
                        nloc,
                        format!("expected ObjectEnd before a new ObjectBegin, found ObjectBegin \"{name}\""),
                    ));
                }
                self.push(Block::Object, loc)?;
                let idx = self.scene.objects.len();
                self.scene.objects.push(ObjectDesc {
                    name: name.clone(),
                    shapes: Vec::new(),
                });
                if self.objects.insert(name.clone(), idx as u32).is_some() {
                    self.warn(
                        nloc,
                        format!("object \"{name}\" redefined; the new one is used"),
                    );
                }
                self.current_object = Some(idx);
            }
            b"ObjectEnd" => {
                if self.current_object.is_none() {
                    return Err(SceneError::new(
                        loc,
                        "expected ObjectBegin before ObjectEnd, found ObjectEnd outside an object",
                    ));
                }
                self.pop(Block::Object, loc)?;
                self.current_object = None;
            }
            b"ObjectInstance" => {
                let (name, nloc) = string_arg(lx, "an object name")?;
                if self.current_object.is_some() {
                    return Err(SceneError::new(
                        nloc,
                        "expected ObjectEnd before ObjectInstance, found ObjectInstance inside ObjectBegin",
                    ));
                }
                match self.objects.get(&name) {
                    Some(&object) => self.scene.instances.push(InstanceDesc {
                        object,
                        transform: self.state.ctm[0],
                        loc,
                    }),
                    None => {
                        return Err(SceneError::new(
                            nloc,
                            format!("expected the name of an object defined by ObjectBegin, found \"{name}\""),
                        ))
                    }
                }
            }
            // `directive` sends only this group's words here.
            _ => return Err(err_at(lx, Some(t), "a directive")),
        }
        Ok(())
    }

    fn push(&mut self, block: Block, loc: Loc) -> Result<(), SceneError> {
        if self.stack.len() >= MAX_BLOCK_DEPTH {
            return Err(SceneError::new(
                loc,
                format!("expected at most {MAX_BLOCK_DEPTH} nested blocks, found more"),
            ));
        }
        self.stack.push((block, self.state.clone(), loc));
        Ok(())
    }

    fn pop(&mut self, want: Block, loc: Loc) -> Result<(), SceneError> {
        let end = |b: Block| match b {
            Block::Attribute => "AttributeEnd",
            Block::Transform => "TransformEnd",
            Block::Object => "ObjectEnd",
        };
        let begin = |b: Block| match b {
            Block::Attribute => "AttributeBegin",
            Block::Transform => "TransformBegin",
            Block::Object => "ObjectBegin",
        };
        match self.stack.pop() {
            None => Err(SceneError::new(
                loc,
                format!(
                    "expected a {} before this {}, found none open",
                    begin(want),
                    end(want)
                ),
            )),
            Some((got, _, open)) if got != want => Err(SceneError::new(
                loc,
                format!(
                    "expected {} (closing the {} of line {}), found {}",
                    end(got),
                    begin(got),
                    open.line,
                    end(want)
                ),
            )),
            Some((got, saved, _)) => {
                if got == Block::Transform {
                    self.state.ctm = saved.ctm;
                    self.state.active = saved.active;
                } else {
                    self.state = saved;
                }
                Ok(())
            }
        }
    }

    fn include(&mut self, path: &Path, loc: Loc) -> Result<(), SceneError> {
        if self.include_stack.len() >= MAX_INCLUDE_DEPTH {
            return Err(SceneError::new(
                loc,
                format!("expected at most {MAX_INCLUDE_DEPTH} nested includes, found more"),
            ));
        }
        let (canon, text) = read_scene_file(path).map_err(|m| SceneError::new(loc.clone(), m))?;
        if self.include_stack.contains(&canon) {
            return Err(SceneError::new(
                loc,
                format!(
                    "expected a file not already being read, found an include loop through {}",
                    path.display()
                ),
            ));
        }
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        self.run(&text, path.display().to_string().into(), &base, Some(canon))
    }

    fn camera(&mut self, lx: &mut Lexer, base: &Path, loc: Loc) -> Result<(), SceneError> {
        let (name, _) = string_arg(lx, "a camera type")?;
        let mut p = parse_params(lx, base)?;
        let world_from_camera = xf::inverse(&self.state.ctm[0]);
        self.named_coords.insert(
            "camera".into(),
            [world_from_camera, xf::inverse(&self.state.ctm[1])],
        );
        self.scene.camera = camera::camera(
            &name,
            &mut p,
            world_from_camera,
            loc.clone(),
            &mut self.scene.warnings,
        )?;
        if let Some((_, outside)) = &self.state.media {
            self.camera_medium = Some((outside.clone(), loc));
        }
        p.report_unused(&format!("Camera \"{name}\""), &mut self.scene.warnings);
        Ok(())
    }

    fn material(
        &mut self,
        name: String,
        ty: &str,
        p: &mut Params,
        loc: Loc,
    ) -> Result<u32, SceneError> {
        let interior = self.material_interior_medium(p, &loc)?;
        let desc = materials::build(name, ty, p, loc, &self.tables, &mut self.scene.warnings)?;
        p.report_unused(&format!("material \"{ty}\""), &mut self.scene.warnings);
        self.scene.materials.push(desc);
        let id = self.scene.materials.len() as u32 - 1;
        if let Some(m) = interior {
            self.material_interior.insert(id, m);
        }
        Ok(id)
    }

    /// A material's `"string interior"`: the medium its shapes enclose (a named medium, or `water`,
    /// made on first use as pure water in metres). A water interior also makes water's refractive
    /// index the default `eta`. docs/media.md, "Water".
    fn material_interior_medium(
        &mut self,
        p: &mut Params,
        loc: &Loc,
    ) -> Result<Option<u32>, SceneError> {
        let Some(name) = p.string("interior", &mut self.scene.warnings) else {
            return Ok(None);
        };
        let ploc = p.loc("interior").unwrap_or_else(|| loc.clone());
        let idx = match self.media.get(&name) {
            Some(&i) => i,
            None if name == "water" => {
                let i = self.scene.media.len() as u32;
                self.scene.media.push(MediumDesc {
                    name: name.clone(),
                    kind: "water".into(),
                    params: ParamList::default(),
                    transform: Transform::IDENTITY,
                    loc: ploc.clone(),
                });
                self.media.insert(name, i);
                i
            }
            None => {
                return Err(SceneError::new(
                    ploc,
                    format!(
                        "expected \"water\" or the name of a medium defined by MakeNamedMedium for \
                         \"interior\", found \"{name}\""
                    ),
                ))
            }
        };
        if self.scene.media[idx as usize].kind == "water" {
            p.add_defaults(&[Param {
                ty: "spectrum".into(),
                name: "eta".into(),
                value: ParamValue::Spectrum(SpectrumDesc::Named("water".into())),
                loc: ploc,
            }]);
        }
        Ok(Some(idx))
    }

    fn medium_index(&self, name: &str, loc: &Loc) -> Result<Option<u32>, SceneError> {
        if name.is_empty() {
            return Ok(None);
        }
        self.media.get(name).map(|&i| Some(i)).ok_or_else(|| {
            SceneError::new(
                loc.clone(),
                format!(
                    "expected the name of a medium defined by MakeNamedMedium, found \"{name}\""
                ),
            )
        })
    }

    fn shape(&mut self, lx: &mut Lexer, base: &Path, loc: Loc) -> Result<(), SceneError> {
        let (ty, _) = string_arg(lx, "a shape type")?;
        let mut p = parse_params(lx, base)?;
        p.add_defaults(&self.state.attributes.shape);
        let kinds = shapes::build(
            &ty,
            &mut p,
            &loc,
            base,
            &mut self.tables,
            &mut self.scene.warnings,
        )?;
        let alpha = shapes::alpha(&mut p, &self.tables, &mut self.scene.warnings);
        p.report_unused(&format!("Shape \"{ty}\""), &mut self.scene.warnings);
        if kinds.is_empty() {
            return Ok(());
        }
        if self.state.ctm[0] != self.state.ctm[1] && !self.warned_motion {
            self.warned_motion = true;
            self.warn(
                loc.clone(),
                "motion blur is not supported; shapes use the start-time transform",
            );
        }
        let material = match self.state.material {
            Some(m) => m,
            None => match self.default_material {
                Some(m) => m,
                None => {
                    let m = self.scene.materials.len() as u32;
                    self.scene.materials.push(materials::default_material());
                    self.default_material = Some(m);
                    m
                }
            },
        };
        let mut medium_interface = match &self.state.media {
            Some((i, o)) => Some((self.medium_index(i, &loc)?, self.medium_index(o, &loc)?)),
            None => None,
        };
        // A material with an interior medium bounds it, unless an explicit transition says otherwise.
        if let Some(&inside) = self.material_interior.get(&material) {
            match medium_interface {
                Some((i, o)) if i != o => {}
                Some((_, o)) => medium_interface = Some((Some(inside), o)),
                None => medium_interface = Some((Some(inside), None)),
            }
        }
        for kind in kinds {
            let s = ShapeDesc {
                kind,
                transform: self.state.ctm[0],
                reverse_orientation: self.state.reverse_orientation,
                material,
                area_light: self.state.area_light.clone(),
                medium_interface,
                alpha: alpha.clone(),
                loc: loc.clone(),
            };
            match self.current_object {
                Some(o) => self.scene.objects[o].shapes.push(s),
                None => self.scene.shapes.push(s),
            }
        }
        Ok(())
    }

    /// Closes the parse: unclosed blocks, the camera medium, the sampler seed.
    pub fn finish(mut self) -> Result<Scene, SceneError> {
        if let Some((_, _, loc)) = self.stack.last() {
            let loc = loc.clone();
            self.warn(
                loc,
                "this block is never closed (missing AttributeEnd/TransformEnd/ObjectEnd); the end of the input closes it instead",
            );
        }
        if let Some((name, loc)) = self.camera_medium.take() {
            self.scene.camera_medium = self.medium_index(&name, &loc)?;
        }
        if self.scene.sampler.seed.is_none() {
            self.scene.sampler.seed = self.seed_option;
        }
        Ok(self.scene)
    }
}

/// Reads a scene or included file: a regular file only (never a device or a pipe).
pub(crate) fn read_scene_file(path: &Path) -> Result<(PathBuf, Vec<u8>), String> {
    let meta = std::fs::metadata(path)
        .map_err(|e| format!("expected a readable file, found {} ({e})", path.display()))?;
    if !meta.is_file() {
        return Err(format!(
            "expected a regular file, found {} (not a file)",
            path.display()
        ));
    }
    let canon = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
    let text = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    Ok((canon, text))
}
