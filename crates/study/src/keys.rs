//! The names of the scalars of a point that the study reads: one typed key
//! per summary.json / sweep.csv column, so that a misspelt name is a
//! compile error and this file is the study's single list of them.
//!
//! Most come from summary.json as the run crate and the observables write
//! it; the rest the study derives from a point's tables (points_data.rs),
//! under the names here.

use std::borrow::Cow;

/// One of the readings of the stored hole pattern (Sec. III.H); what each
/// reads is in points_data.rs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HoleReading {
    /// The paper's rule as written.
    Raw,
    /// The study's in-run cleaning (9 columns).
    W9,
    /// Counts averaged over 20 τ, a split ends the hole.
    T20s,
    /// Counts averaged over 48 τ, a split ends the hole.
    T48s,
    /// As T20s, runs narrower than 3 columns dropped.
    W3t20s,
}

impl HoleReading {
    /// Every reading, in the report's order.
    pub const ALL: [HoleReading; 5] = [Self::Raw, Self::W9, Self::T20s, Self::T48s, Self::W3t20s];

    /// The tag in the scalars' names and the report's columns.
    pub fn tag(self) -> &'static str {
        match self {
            Self::Raw => "raw",
            Self::W9 => "w9",
            Self::T20s => "t20s",
            Self::T48s => "t48s",
            Self::W3t20s => "w3t20s",
        }
    }
}

/// Where a key's value comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// summary.json of the run.
    Summary,
    /// Derived by the study from the run's tables or scene.
    Derived,
}

/// A scalar of a point (value and error).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Key {
    /// Disks.
    N,
    /// Disk-disk collisions per particle in production.
    CollisionsPerParticle,
    /// Production time (τ).
    SimTime,
    /// Wall time of the run (s).
    WallSeconds,
    /// Disk-disk collisions per wall second.
    CollisionsPerSecond,
    /// Disk-disk collisions per τ, whole system (Fig. 3).
    CollisionRate,
    /// Floor hits per τ.
    FloorHitRate,
    /// μ = K/U (Fig. 1).
    Mu,
    /// Relative energy ledger error.
    EnergyLedgerError,
    /// A_max, the largest packing fraction of the profile (Fig. 1).
    AMax,
    /// f(H_fmax), the flatness at its maximum (Fig. 5).
    FlatnessMax,
    /// f(H_Amax) (Fig. 4).
    FlatnessAtHAmax,
    /// H_fmax (Fig. 8).
    HFmax,
    /// H_Amax (Fig. 8).
    HAmax,
    /// A(H_fmax) (Fig. 9).
    PackingFractionAtHFmax,
    /// Mean j_x in the band (Fig. 13).
    CurrentXMean,
    /// The free two-component fit (Fig. 6): σ_G.
    FitSigmaG,
    /// Free fit: x0/σ_G.
    FitX0OverSigmaG,
    /// Free fit: β.
    FitBeta,
    /// Free fit: p.
    FitP,
    /// Free fit: its flatness.
    FitFlatness,
    /// p with the paper's shape held, maximum likelihood (Fig. 7).
    FitFixedP,
    /// Holes per sample (in-run reading).
    HolesCountMean,
    /// Fraction of hole columns (in-run reading).
    HolesFractionMean,
    /// Mean hole lifetime (in-run reading).
    HoleLifetimeMean,
    /// The hole threshold of a column (disks).
    HolesThreshold,
    /// The S(k, ω) peak's k (main reading of h).
    SkOmegaPeakK,
    /// The S(k, ω) peak's ω (main reading of h).
    SkOmegaPeakOmega,
    /// Roughness of h (main reading).
    SurfaceHeightRms,
    /// Λ = 1/g of the scene as run.
    Lambda,
    /// Wall time including relaxation (s).
    WallSecondsTotal,
    /// Wall time of production (s).
    ProductionWallSeconds,
    /// p at which the held shape has the measured f(H_fmax) (Fig. 7).
    PFromFlatness,
    /// Longest completed hole lifetime (in-run histogram).
    HoleLifetimeMax,
    /// C_vxvx(L_x/2)/C_vxvx(0), raw v_x (Fig. 10, the phase rule).
    VxCorrHalf,
    /// min over 0 < R <= L_x/2 of C/C(0), raw v_x.
    VxCorrMin,
    /// Where that minimum lies, over L_x/2.
    VxCorrArgminOverHalf,
    /// As [`Key::VxCorrHalf`], v_x less its layer's mean.
    VxCorrRelHalf,
    /// As [`Key::VxCorrMin`], v_x less its layer's mean.
    VxCorrRelMin,
    /// As [`Key::VxCorrArgminOverHalf`], v_x less its layer's mean.
    VxCorrRelArgminOverHalf,
    /// Fraction of hole columns in one reading of the pattern.
    HolesFraction(HoleReading),
    /// Holes per sample in one reading.
    HolesCount(HoleReading),
    /// Mean completed hole lifetime in one reading.
    HoleLifetimeMeanOf(HoleReading),
    /// Longest completed hole lifetime in one reading.
    HoleLifetimeMaxOf(HoleReading),
}

impl Key {
    /// Every key without a reading.
    pub const PLAIN: [Key; 40] = [
        Key::N,
        Key::CollisionsPerParticle,
        Key::SimTime,
        Key::WallSeconds,
        Key::CollisionsPerSecond,
        Key::CollisionRate,
        Key::FloorHitRate,
        Key::Mu,
        Key::EnergyLedgerError,
        Key::AMax,
        Key::FlatnessMax,
        Key::FlatnessAtHAmax,
        Key::HFmax,
        Key::HAmax,
        Key::PackingFractionAtHFmax,
        Key::CurrentXMean,
        Key::FitSigmaG,
        Key::FitX0OverSigmaG,
        Key::FitBeta,
        Key::FitP,
        Key::FitFlatness,
        Key::FitFixedP,
        Key::HolesCountMean,
        Key::HolesFractionMean,
        Key::HoleLifetimeMean,
        Key::HolesThreshold,
        Key::SkOmegaPeakK,
        Key::SkOmegaPeakOmega,
        Key::SurfaceHeightRms,
        Key::Lambda,
        Key::WallSecondsTotal,
        Key::ProductionWallSeconds,
        Key::PFromFlatness,
        Key::HoleLifetimeMax,
        Key::VxCorrHalf,
        Key::VxCorrMin,
        Key::VxCorrArgminOverHalf,
        Key::VxCorrRelHalf,
        Key::VxCorrRelMin,
        Key::VxCorrRelArgminOverHalf,
    ];

    /// Every key, those of each hole reading included.
    pub fn all() -> Vec<Key> {
        let mut out = Key::PLAIN.to_vec();
        for r in HoleReading::ALL {
            out.extend([
                Key::HolesFraction(r),
                Key::HolesCount(r),
                Key::HoleLifetimeMeanOf(r),
                Key::HoleLifetimeMaxOf(r),
            ]);
        }
        out
    }

    /// The name in summary.json and sweep.csv.
    pub fn name(self) -> Cow<'static, str> {
        let plain = match self {
            Key::N => "n",
            Key::CollisionsPerParticle => "collisions_per_particle",
            Key::SimTime => "sim_time",
            Key::WallSeconds => "wall_seconds",
            Key::CollisionsPerSecond => "collisions_per_second",
            Key::CollisionRate => "collision_rate",
            Key::FloorHitRate => "floor_hit_rate",
            Key::Mu => "mu",
            Key::EnergyLedgerError => "energy_ledger_error",
            Key::AMax => "a_max",
            Key::FlatnessMax => "flatness_max",
            Key::FlatnessAtHAmax => "flatness_at_h_amax",
            Key::HFmax => "h_fmax",
            Key::HAmax => "h_amax",
            Key::PackingFractionAtHFmax => "packing_fraction_at_h_fmax",
            Key::CurrentXMean => "current_x_mean",
            Key::FitSigmaG => "fit_sigma_g",
            Key::FitX0OverSigmaG => "fit_x0_over_sigma_g",
            Key::FitBeta => "fit_beta",
            Key::FitP => "fit_p",
            Key::FitFlatness => "fit_flatness",
            Key::FitFixedP => "fit_fixed_p",
            Key::HolesCountMean => "holes_count_mean",
            Key::HolesFractionMean => "holes_fraction_mean",
            Key::HoleLifetimeMean => "hole_lifetime_mean",
            Key::HolesThreshold => "holes_threshold",
            Key::SkOmegaPeakK => "sk_omega_peak_k",
            Key::SkOmegaPeakOmega => "sk_omega_peak_omega",
            Key::SurfaceHeightRms => "surface_height_rms",
            Key::Lambda => "lambda",
            Key::WallSecondsTotal => "wall_seconds_total",
            Key::ProductionWallSeconds => "production_wall_seconds",
            Key::PFromFlatness => "p_from_flatness",
            Key::HoleLifetimeMax => "hole_lifetime_max",
            Key::VxCorrHalf => "vx_corr_half",
            Key::VxCorrMin => "vx_corr_min",
            Key::VxCorrArgminOverHalf => "vx_corr_argmin_over_half",
            Key::VxCorrRelHalf => "vx_corr_rel_half",
            Key::VxCorrRelMin => "vx_corr_rel_min",
            Key::VxCorrRelArgminOverHalf => "vx_corr_rel_argmin_over_half",
            Key::HolesFraction(r) => return format!("holes_fraction_{}", r.tag()).into(),
            Key::HolesCount(r) => return format!("holes_count_{}", r.tag()).into(),
            Key::HoleLifetimeMeanOf(r) => {
                return format!("hole_lifetime_mean_{}", r.tag()).into();
            }
            Key::HoleLifetimeMaxOf(r) => return format!("hole_lifetime_max_{}", r.tag()).into(),
        };
        Cow::Borrowed(plain)
    }

    /// Where the value comes from.
    pub fn source(self) -> Source {
        match self {
            Key::Lambda
            | Key::WallSecondsTotal
            | Key::ProductionWallSeconds
            | Key::PFromFlatness
            | Key::HoleLifetimeMax
            | Key::VxCorrHalf
            | Key::VxCorrMin
            | Key::VxCorrArgminOverHalf
            | Key::VxCorrRelHalf
            | Key::VxCorrRelMin
            | Key::VxCorrRelArgminOverHalf
            | Key::HolesFraction(_)
            | Key::HolesCount(_)
            | Key::HoleLifetimeMeanOf(_)
            | Key::HoleLifetimeMaxOf(_) => Source::Derived,
            _ => Source::Summary,
        }
    }
}

/// A quantity measured per reading of h (`observables.surface.readings`),
/// whose readings are named by the run's scene, not here.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SurfaceQuantity {
    /// Roughness.
    HeightRms,
    /// The S(k, ω) peak's k.
    PeakK,
    /// The S(k, ω) peak's ω.
    PeakOmega,
}

impl SurfaceQuantity {
    /// The key of the main reading.
    pub fn main(self) -> Key {
        match self {
            Self::HeightRms => Key::SurfaceHeightRms,
            Self::PeakK => Key::SkOmegaPeakK,
            Self::PeakOmega => Key::SkOmegaPeakOmega,
        }
    }

    /// The name of reading `tag`'s value: `surface_<tag>_<quantity>`.
    pub fn of_reading(self, tag: &str) -> String {
        let q = match self {
            Self::HeightRms => "height_rms",
            Self::PeakK => "sk_omega_peak_k",
            Self::PeakOmega => "sk_omega_peak_omega",
        };
        format!("surface_{tag}_{q}")
    }

    /// The reading whose roughness `name` is (`surface_<tag>_height_rms`),
    /// to find the readings a point measured; never the main reading.
    pub fn reading_of(name: &str) -> Option<&str> {
        name.strip_prefix("surface_")?
            .strip_suffix("_height_rms")
            .filter(|t| *t != "height")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeSet;

    #[test]
    fn names_are_unique_and_readings_are_not_plain_names() {
        let names: Vec<String> = Key::all().iter().map(|k| k.name().into_owned()).collect();
        let set: BTreeSet<&String> = names.iter().collect();
        assert_eq!(set.len(), names.len());
        assert_eq!(
            SurfaceQuantity::reading_of(&SurfaceQuantity::HeightRms.of_reading("count")),
            Some("count")
        );
        assert_eq!(
            SurfaceQuantity::reading_of(Key::SurfaceHeightRms.name().as_ref()),
            None
        );
    }
}
