//! pbrt's graphics state: the transforms, material, area light, media and `Attribute` defaults that
//! `AttributeBegin`/`TransformBegin`/`ObjectBegin` save and their ends restore.

use crate::description::{AreaLightDesc, Param, Transform};

/// Default parameters set by `Attribute "target" ...` (pbrt-v4).
#[derive(Clone, Debug, Default)]
pub(crate) struct Attributes {
    /// For shapes.
    pub shape: Vec<Param>,
    /// For lights and area lights.
    pub light: Vec<Param>,
    /// For materials.
    pub material: Vec<Param>,
    /// For media.
    pub medium: Vec<Param>,
    /// For textures.
    pub texture: Vec<Param>,
}

/// What opened a saved state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Block {
    /// `AttributeBegin`: everything is restored.
    Attribute,
    /// `TransformBegin`: only the transform is restored.
    Transform,
    /// `ObjectBegin`: everything is restored.
    Object,
}

/// pbrt's graphics state.
#[derive(Clone, Debug)]
pub(crate) struct State {
    /// CTM at the start and end time (only the start is used for geometry).
    pub ctm: [Transform; 2],
    /// Which of the two CTMs transform directives change (`ActiveTransform`).
    pub active: [bool; 2],
    /// `ReverseOrientation` is in effect.
    pub reverse_orientation: bool,
    /// Current material, index into the scene's materials.
    pub material: Option<u32>,
    /// Area light for the shapes that follow.
    pub area_light: Option<AreaLightDesc>,
    /// (inside, outside) medium names, when `MediumInterface` was given.
    pub media: Option<(String, String)>,
    /// `Attribute` defaults.
    pub attributes: Attributes,
}

impl Default for State {
    fn default() -> Self {
        State {
            ctm: [Transform::IDENTITY; 2],
            active: [true, true],
            reverse_orientation: false,
            material: None,
            area_light: None,
            media: None,
            attributes: Attributes::default(),
        }
    }
}
