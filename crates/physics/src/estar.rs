//! NIST ESTAR stopping powers and CSDA ranges of electrons in liquid water (I = 75 eV), 0.1-10 MeV.
//!
//! The table (`data/estar_water.csv`) is transcribed from NIST's ESTAR database (Berger, Coursey, Zucker
//! and Chang, NIST Standard Reference Database 124, <https://physics.nist.gov/Star>), as supplied with the
//! project's physics reference. It serves as the measured reference the Bethe-formula stopping powers are
//! checked against, and may be used directly for water.

use std::sync::OnceLock;

/// One ESTAR row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EstarRow {
    /// Kinetic energy, MeV.
    pub kinetic_energy_mev: f64,
    /// Collision stopping power, MeV cm^2/g.
    pub collision_mev_cm2_g: f64,
    /// Radiative stopping power, MeV cm^2/g.
    pub radiative_mev_cm2_g: f64,
    /// Total stopping power, MeV cm^2/g.
    pub total_mev_cm2_g: f64,
    /// CSDA range, g/cm^2.
    pub csda_range_g_cm2: f64,
    /// Radiation yield (fraction of T radiated while slowing down).
    pub radiation_yield: f64,
    /// ESTAR's density-effect parameter delta.
    pub density_effect_delta: f64,
}

const CSV: &str = include_str!("../data/estar_water.csv");

/// Every row of the water table, in increasing energy.
pub fn water() -> &'static [EstarRow] {
    static ROWS: OnceLock<Vec<EstarRow>> = OnceLock::new();
    ROWS.get_or_init(|| parse(CSV))
}

fn parse(csv: &str) -> Vec<EstarRow> {
    csv.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("T_MeV") && !l.trim().is_empty())
        .filter_map(|l| {
            let v: Vec<f64> = l.split(',').filter_map(|x| x.trim().parse().ok()).collect();
            (v.len() == 7).then(|| EstarRow {
                kinetic_energy_mev: v[0],
                collision_mev_cm2_g: v[1],
                radiative_mev_cm2_g: v[2],
                total_mev_cm2_g: v[3],
                csda_range_g_cm2: v[4],
                radiation_yield: v[5],
                density_effect_delta: v[6],
            })
        })
        .collect()
}

/// A quantity of the water table at `kinetic_energy_mev`, interpolated log-log (linear in the last column
/// if it is zero), or `None` outside 0.1-10 MeV.
pub fn water_at(kinetic_energy_mev: f64, column: fn(&EstarRow) -> f64) -> Option<f64> {
    let rows = water();
    let (first, last) = (rows.first()?, rows.last()?);
    if !(first.kinetic_energy_mev..=last.kinetic_energy_mev).contains(&kinetic_energy_mev) {
        return None;
    }
    let i = rows
        .partition_point(|r| r.kinetic_energy_mev <= kinetic_energy_mev)
        .clamp(1, rows.len() - 1);
    let (a, b) = (&rows[i - 1], &rows[i]);
    let (ya, yb) = (column(a), column(b));
    let t = (kinetic_energy_mev.ln() - a.kinetic_energy_mev.ln())
        / (b.kinetic_energy_mev.ln() - a.kinetic_energy_mev.ln());
    Some(if ya > 0.0 && yb > 0.0 {
        (ya.ln() + t * (yb.ln() - ya.ln())).exp()
    } else {
        ya + t * (yb - ya)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_complete_and_sorted() {
        let rows = water();
        assert_eq!(rows.len(), 33);
        assert!(rows
            .windows(2)
            .all(|w| w[1].kinetic_energy_mev > w[0].kinetic_energy_mev));
        assert_eq!(water_at(1.0, |r| r.csda_range_g_cm2), Some(0.4367));
        assert_eq!(water_at(2.0, |r| r.csda_range_g_cm2), Some(0.9785));
        assert!(water_at(20.0, |r| r.total_mev_cm2_g).is_none());
    }
}
