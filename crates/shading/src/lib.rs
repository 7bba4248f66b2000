//! Spectra and colour, textures, materials and BSDFs.
