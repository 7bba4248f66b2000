//! Straight tracks (constant beta, the paper's model) that stay superluminal over more than their
//! particle's CSDA range emit more light than the particle can: the scene build says so with the numbers
//! and names the physical alternative, and stays quiet where the tracks are short enough or slow down.

use cherenkov_physics::csda::{photons_to_threshold, range_cm};
use cherenkov_physics::{frank_tamm, Band, Particle, Substance};
use cherenkov_render::scene::RenderScene;
use std::path::Path;

/// A water box of +-1 m with one 2 MeV electron beam along +x from its centre, `extra` parameters.
fn build(extra: &str) -> RenderScene {
    let text = format!(
        "Film \"rgb\" \"integer xresolution\" [ 8 ] \"integer yresolution\" [ 8 ]
         Camera \"perspective\"
         WorldBegin
         LightSource \"cherenkov\" \"float energy\" [ 2 ] \"point3 from\" [ 0 0 0 ] \"point3 to\" [ 1 0 0 ]
             \"integer particles\" [ 4 ] {extra}
         AttributeBegin Material \"dielectric\" \"spectrum eta\" \"water\"
         Shape \"trianglemesh\" \"integer indices\" [ 0 1 2 0 2 3 4 6 5 4 7 6 0 4 5 0 5 1 3 2 6 3 6 7 0 3 7 0 7 4 1 5 6 1 6 2 ]
         \"point3 P\" [ -1 -1 -1  1 -1 -1  1 1 -1  -1 1 -1  -1 -1 1  1 -1 1  1 1 1  -1 1 1 ]
         AttributeEnd"
    );
    let desc = cherenkov_scene::parse_str(&text, "range.pbrt", Path::new(".")).unwrap();
    assert!(desc.warnings.is_empty(), "{:?}", desc.warnings);
    RenderScene::build(&desc).unwrap()
}

#[test]
fn a_straight_track_longer_than_the_range_warns_with_the_numbers() {
    let s = build("\"string transport\" \"straight\"");
    assert_eq!(s.warnings.len(), 1, "{:?}", s.warnings);
    let w = &s.warnings[0];
    eprintln!("{w}");
    let medium = Substance::named("water").unwrap();
    let e = Particle::ELECTRON;
    let band = Band::VISIBLE;
    let beta = e.beta_at(2.0);
    let range = range_cm(&medium.material, &e, 2.0);
    // 1 m of water per track (the beam leaves the box at x = 1).
    let emitted = frank_tamm::photons_per_cm(-1.0, beta, &medium.refractive_index, band) * 100.0;
    let possible = photons_to_threshold(&medium, &e, 2.0, band);
    for part in [
        // The location of "string transport", the parameter to change.
        "range.pbrt:5:40: ".to_string(),
        format!("keep beta {beta:.4} (2 MeV electron)"),
        "over 1.0000 m above threshold in water per track".to_string(),
        format!("CSDA range in water is {range:.4} cm"),
        format!("emits {emitted:.0} photons (360-830 nm)"),
        format!(
            "can emit {possible:.1} before it stops ({:.1}x)",
            emitted / possible
        ),
        "\"string transport\" \"randomwalk\" gives the physical result".to_string(),
    ] {
        assert!(w.contains(&part), "missing {part:?} in {w}");
    }
    // The numbers themselves: 2 MeV electrons stop within about 1 cm and emit about 230 photons.
    assert!((range - 0.98).abs() < 0.02 && (possible - 230.0).abs() < 5.0);
}

#[test]
fn short_or_slowing_tracks_do_not_warn() {
    // Half the CSDA range of straight track: less light than the particle can emit, no warning.
    let s = build("\"float maxlength\" [ 0.005 ]");
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    let s = build("\"string transport\" \"randomwalk\"");
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
}
