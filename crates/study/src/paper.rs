//! The paper's numbers (M. Isobe, "Bifurcations of a driven granular system
//! under gravity"), each with where it is stated, for the report and the
//! figures to set beside ours: its statements, the Lambdas at which it
//! shows single runs ([`lambda`]), and the tolerances with which ours are
//! compared. Nothing here is measured.

/// One number the paper states.
#[derive(Clone, Copy, Debug)]
pub struct Reference {
    /// Short name, unique among [`REFERENCES`].
    pub key: &'static str,
    /// The value (NaN where the statement is qualitative).
    pub value: f64,
    /// Where: section / figure.
    pub source: &'static str,
    /// The statement, in the paper's words where short.
    pub statement: &'static str,
}

/// Lambda_CL, the CP-LFP transition (Sec. III.B.2, IV.B).
pub const LAMBDA_CL: f64 = 188.7;
/// Lambda_LG, the LFP-GTP transition (Sec. III.D, IV.C).
pub const LAMBDA_LG: f64 = 357.1;

/// The shape the paper holds while it fits p (Sec. III.C, Fig. 7):
/// x0/sigma_G = 1.7 and beta = 0.85, its values at Lambda = 250.
pub const HELD_X0_OVER_SIGMA_G: f64 = 1.7;
/// See [`HELD_X0_OVER_SIGMA_G`].
pub const HELD_BETA: f64 = 0.85;

/// Λ_CL as the paper states it.
pub const TRANSITION_CL: Reference = Reference {
    key: "lambda_cl",
    value: LAMBDA_CL,
    source: "Sec. III.B.2, IV.B",
    statement: "CP for Lambda <= 188.7; Lambda_CL ~ 188.7",
};

/// Λ_LG as the paper states it.
pub const TRANSITION_LG: Reference = Reference {
    key: "lambda_lg",
    value: LAMBDA_LG,
    source: "Sec. III.D, IV.C",
    statement: "GTP for Lambda > 357.1; Lambda_LG ~ 357.1",
};

/// The first cusp of A_max and μ.
pub const CUSP_CL: Reference = Reference {
    key: "cusp_cl",
    value: 200.0,
    source: "Sec. III.B.1, Fig. 1",
    statement: "cusps of A_max and mu around Lambda ~ 200",
};

/// The second cusp of A_max and μ.
pub const CUSP_LG: Reference = Reference {
    key: "cusp_lg",
    value: 380.0,
    source: "Sec. III.B.1, Fig. 1",
    statement: "cusps of A_max and mu around Lambda ~ 380",
};

/// A_max at Λ_LG.
pub const A_AT_LG: Reference = Reference {
    key: "a_at_lg",
    value: 0.48,
    source: "Sec. IV.C, Fig. 1",
    statement: "A ~ 0.48 at Lambda = 357.1 (a little more than half of A_CP = 0.901)",
};

/// f(H_fmax) in LFP.
pub const F_LFP: Reference = Reference {
    key: "f_lfp",
    value: 20.0,
    source: "Sec. III.B.5, Fig. 5",
    statement: "f(H_fmax) as large as 20 in LFP; sharp rise around Lambda ~ 200",
};

/// The fit at Λ = 250.
pub const F_250: Reference = Reference {
    key: "f_250",
    value: 19.0,
    source: "Sec. III.B.6, Fig. 6",
    statement: "fit at Lambda = 250: sigma_G = 0.048, x0/sigma_G = 1.7, beta = 0.85, p = 0.25, f ~ 19.0",
};

/// σ_G of the fit at Λ = 250.
pub const SIGMA_G_250: Reference = Reference {
    key: "sigma_g_250",
    value: 0.048,
    source: "Sec. III.B.6",
    statement: "sigma_G = 0.048 at Lambda = 250",
};

/// x0/σ_G of the fit at Λ = 250.
pub const X0_250: Reference = Reference {
    key: "x0_250",
    value: 1.7,
    source: "Sec. III.B.6",
    statement: "x0/sigma_G = 1.7 at Lambda = 250",
};

/// β of the fit at Λ = 250.
pub const BETA_250: Reference = Reference {
    key: "beta_250",
    value: 0.85,
    source: "Sec. III.B.6",
    statement: "beta = 0.85 at Lambda = 250",
};

/// p of the fit at Λ = 250.
pub const P_250: Reference = Reference {
    key: "p_250",
    value: 0.25,
    source: "Sec. III.B.6, Fig. 6",
    statement: "p = 0.25 at Lambda = 250",
};

/// p at Λ = 476.2, shape held.
pub const P_476: Reference = Reference {
    key: "p_476",
    value: 0.49,
    source: "Fig. 6 caption",
    statement: "p = 0.49 at Lambda = 476.2 (x0/sigma_G = 1.7, beta = 0.85 held)",
};

/// The plateau of p in GTP.
pub const P_PLATEAU: Reference = Reference {
    key: "p_plateau",
    value: 0.5,
    source: "Sec. III.B.6, IV.C, Fig. 7",
    statement: "p finite at Lambda_CL, rising linearly in LFP, plateau p ~ 0.5 in GTP",
};

/// A(H_fmax) in CP.
pub const A_HFMAX_CP: Reference = Reference {
    key: "a_hfmax_cp",
    value: 0.7,
    source: "Sec. III.C, Fig. 9",
    statement: "in CP, H_fmax < H_Amax and A(H_fmax) ~ 0.7 (the Alder point A_c)",
};

/// The S(k, ω) peak's k.
pub const SK_PEAK_K: Reference = Reference {
    key: "sk_peak_k",
    value: std::f64::consts::TAU / 100.0,
    source: "Sec. III.G",
    statement: "S(k, omega) peak at k = 2 pi/(L_x/2) = 0.0628 at Lambda = 188.6",
};

/// The S(k, ω) peak's ω.
pub const SK_PEAK_OMEGA: Reference = Reference {
    key: "sk_peak_omega",
    value: 0.0065,
    source: "Sec. III.G",
    statement: "S(k, omega) peak at omega ~ 0.0065 at Lambda = 188.6",
};

/// The collision rate's shape (qualitative).
pub const COLLISION_RATE: Reference = Reference {
    key: "collision_rate",
    value: f64::NAN,
    source: "Sec. III.B.3, Fig. 3",
    statement: "collision rate decreases exponentially in LFP and GTP (Lambda > 188.7) with different exponents; deviates in CP and diverges as Lambda -> 0",
};

/// f at Λ = 250 for N_w = 400.
pub const F_250_400: Reference = Reference {
    key: "f_250_400",
    value: 23.0,
    source: "Sec. IV.A, Fig. 16",
    statement: "f ~ 23.0 at Lambda = 250 for N_w = 400 (beta = 0.82, other parameters as N_w = 200)",
};

/// The paper's run length (collisions per particle).
pub const RUN_LENGTH: Reference = Reference {
    key: "run_length",
    value: 100_000.0,
    source: "Sec. III.A",
    statement: "100,000 collisions per particle after relaxation (N_w = 400: 30,000; N_w = 1000: 10,000)",
};

/// The velocity correlation's shape (qualitative).
pub const SVCF: Reference = Reference {
    key: "svcf",
    value: f64::NAN,
    source: "Sec. III.D, IV.C, Fig. 10",
    statement: "C_vxvx(R) > 0 for all R in CP region (ii) (Lambda = 175.4); a negative minimum in LFP that deepens with Lambda; in GTP no negative minimum below L_x/2, C(L_x/2) < 0",
};

/// The v_x PDFs' shape (qualitative).
pub const PDF_SHAPE: Reference = Reference {
    key: "pdf_shape",
    value: f64::NAN,
    source: "Sec. III.B.4, Fig. 4",
    statement: "at 250 and 666.7 the PDFs deviate from a Gaussian, with more or less exponential tails; at 250 a narrow central part (the dense layer) and a wide tail (the holes); the centres are close to Gaussian",
};

/// H_fmax against H_Amax (qualitative).
pub const HEIGHTS: Reference = Reference {
    key: "heights",
    value: f64::NAN,
    source: "Sec. III.C, Fig. 8",
    statement: "H_fmax ≈ H_Amax in LFP and GTP; H_fmax < H_Amax in CP",
};

/// The displacement fields (qualitative).
pub const DISPLACEMENTS: Reference = Reference {
    key: "displacements",
    value: f64::NAN,
    source: "Sec. III.E",
    statement: "at Λ = 25 domains of collective motion in one direction, with feedback between 200 τ and 400 τ; at 175.4 smaller domains and convection; in LFP vortex-like convection at the hole; in GTP disks from the broken layer reach across the periodic boundary",
};

/// The particle current in CP (qualitative).
pub const CURRENT: Reference = Reference {
    key: "current",
    value: f64::NAN,
    source: "Sec. III.F",
    statement: "in CP the current in the packed region keeps one sign over short times and fluctuates around zero over long times; the feedback time grows towards Λ_CL",
};

/// The fluidized holes' lifetimes (qualitative).
pub const HOLES: Reference = Reference {
    key: "holes",
    value: f64::NAN,
    source: "Sec. III.H, IV.B, IV.C",
    statement: "near Λ_CL (188.7 < Λ < 204.1) holes live shorter than the run; for 204.1 < Λ < 357.1 they persist; in GTP the holes are destabilised by fast small clusters and the longest hole lifetime drops sharply",
};

/// The Lambdas at which the paper shows single runs; the report and the
/// figures read our points there (at_lambda matches to 0.05 %).
pub mod lambda {
    /// Deep CP, the bed's collective motion (Figs. 11, 13, 14; Sec. III.E-G).
    pub const BED: f64 = 25.0;
    /// CP, the middle panel of Fig. 14.
    pub const CP_SURFACE: f64 = 100.0;
    /// CP region (ii) (Figs. 10, 12a, 13; Sec. III.D-F).
    pub const CP_II: f64 = 175.4;
    /// CP near Λ_CL (Figs. 2a, 4; Sec. III.B.4).
    pub const CP: f64 = 181.8;
    /// The paper's S(k, ω) peak (Sec. III.G).
    pub const SK_PAPER: f64 = 188.6;
    /// Our point for the paper's S(k, ω) at [`SK_PAPER`]: the grid's Λ_CL.
    pub const SURFACE: f64 = 188.7;
    /// LFP, the paper's fits (Figs. 2b, 4, 5, 6, 16; Sec. III.B.6).
    pub const LFP: f64 = 250.0;
    /// GTP, the second fit of Fig. 6 (caption).
    pub const P_GTP: f64 = 476.2;
    /// GTP (Figs. 2c, 4, 10).
    pub const GTP: f64 = 666.7;
    /// The curves of Fig. 10 (Sec. III.D).
    pub const CORRELATION: [f64; 6] = [CP_II, 200.0, LFP, 333.3, 400.0, GTP];
    /// Those of them the report quotes.
    pub const CORRELATION_QUOTED: [f64; 5] = [CP_II, LFP, 333.3, 400.0, GTP];
    /// The hole patterns of Fig. 15 (Sec. III.H).
    pub const HOLES: [f64; 3] = [200.0, LFP, 454.5];
    /// The points of the hole patterns of Fig. 17 (N_w = 400, Sec. IV.A).
    pub const SIZE_HOLES: [f64; 6] = [200.0, LFP, 333.3, 454.5, 588.2, 833.3];
    /// The times (τ) of the panels of Fig. 11 (Sec. III.E).
    pub const BED_TIMES: [f64; 4] = [100.0, 200.0, 300.0, 400.0];
    /// The panels of Fig. 12: Λ and the time (τ) of each (Sec. III.E).
    pub const DISPLACEMENTS: [(f64, f64); 3] = [(CP_II, 150.0), (LFP, 50.0), (400.0, 50.0)];
}

/// N_w of the paper's size study with numbers (Sec. IV.A, Fig. 16).
pub const SIZE_WIDTH: f64 = 400.0;
/// β for N_w = 400 as the text gives it (Sec. IV.A).
pub const BETA_400_TEXT: f64 = 0.82;
/// β for N_w = 400 as the caption of Fig. 16 gives it.
pub const BETA_400_CAPTION: f64 = 0.80;

/// How close ours must be to a number the paper gives to 2-3 digits and no
/// error, when not within 2σ: 10 % relative.
pub const PRECISION: f64 = 0.1;
/// The same for the S(k, ω) peak's ω, read off a coarse frequency grid.
pub const OMEGA_PRECISION: f64 = 0.25;
/// The plateau p ≈ 0.5 in GTP, taken as ±0.1 (Sec. III.B.6, Fig. 7).
pub const PLATEAU_BAND: f64 = 0.1;
/// "Different exponents" of the collision rate in LFP and GTP (Fig. 3):
/// their ratio differs from 1 by more than this.
pub const EXPONENTS_DIFFER: f64 = 0.2;
/// The hole fraction at Λ_LG, "about half of the system" (Sec. IV.C).
pub const HOLE_FRACTION_AT_LG: f64 = 0.5;

/// Every reference number.
pub const REFERENCES: &[Reference] = &[
    TRANSITION_CL,
    TRANSITION_LG,
    CUSP_CL,
    CUSP_LG,
    A_AT_LG,
    F_LFP,
    F_250,
    SIGMA_G_250,
    X0_250,
    BETA_250,
    P_250,
    P_476,
    P_PLATEAU,
    A_HFMAX_CP,
    SK_PEAK_K,
    SK_PEAK_OMEGA,
    COLLISION_RATE,
    F_250_400,
    RUN_LENGTH,
    SVCF,
    PDF_SHAPE,
    HEIGHTS,
    DISPLACEMENTS,
    CURRENT,
    HOLES,
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_unique() {
        for (i, a) in REFERENCES.iter().enumerate() {
            assert!(
                REFERENCES[i + 1..].iter().all(|b| b.key != a.key),
                "{}",
                a.key
            );
        }
        assert_eq!(F_250.value, 19.0);
    }
}
