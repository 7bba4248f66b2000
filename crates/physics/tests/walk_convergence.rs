//! The random walk converges in its step limits: halving every step limit changes the angular
//! distribution of the Cherenkov photons of 2 MeV electrons in water (relative to the primary's initial
//! direction) and their rms deflection by less than 2 %, and no photon leaves along an undeflected first
//! step. docs/validation.md ("Random-walk convergence") has the full table.

mod common;

use common::walk_angles::{measure, noise_total_variation, total_variation};

#[test]
fn halving_the_step_limits_changes_the_photon_angles_by_less_than_two_percent() {
    let tracks = 8000;
    let default = measure(2.0, 1.0, tracks, 1);
    let halved = measure(2.0, 0.5, tracks, 2);
    let change = total_variation(&default, &halved);
    let noise = noise_total_variation(&default, &halved);
    eprintln!(
        "steps per track {:.1} -> {:.1}; photon angles change by {:.2} % (noise alone {:.2} %); \
         rms deflection {:.4} -> {:.4} rad (+- {:.4})",
        default.steps,
        halved.steps,
        100.0 * change,
        100.0 * noise,
        default.rms_deflection_rad,
        halved.rms_deflection_rad,
        halved.rms_deflection_se_rad
    );
    // Twice the steps, and enough tracks that noise alone stays well below the 2 % being tested.
    assert!(halved.steps > 1.8 * default.steps && default.steps > 15.0);
    assert!(noise < 0.006, "noise {noise}");
    assert!(change < 0.02, "the photon angles changed by {change}");
    // The rms deflection at threshold (near the isotropic 1.69 rad by then): within 2 %, with a
    // standard error of the ratio (about 0.65 % with 8000 tracks each) a third of that.
    let rms = halved.rms_deflection_rad / default.rms_deflection_rad - 1.0;
    let rms_se = (default.rms_deflection_se_rad.powi(2) + halved.rms_deflection_se_rad.powi(2))
        .sqrt()
        / default.rms_deflection_rad;
    assert!(rms_se < 0.007, "{rms_se}");
    assert!(rms.abs() < 0.02, "rms deflection changed by {rms}");
    // Every step is deflected before it emits: 20 % energy-loss steps sent ~28 % of the photons along
    // the initial direction.
    assert_eq!(default.undeflected, 0.0);
    assert_eq!(halved.undeflected, 0.0);
}

#[test]
fn coarse_steps_are_what_the_test_would_catch() {
    // The same measure sees the difference between very coarse steps and the default: it is not blind.
    let tracks = 2000;
    let coarse = measure(2.0, 8.0, tracks, 3);
    let default = measure(2.0, 1.0, tracks, 4);
    let change = total_variation(&coarse, &default);
    eprintln!(
        "steps per track {:.1} vs {:.1}: photon angles differ by {:.2} % (noise alone {:.2} %)",
        coarse.steps,
        default.steps,
        100.0 * change,
        100.0 * noise_total_variation(&coarse, &default)
    );
    assert!(change > 0.02, "{change}");
}
