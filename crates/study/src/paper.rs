//! The paper's numbers (M. Isobe, "Bifurcations of a driven granular system
//! under gravity"), each with where it is stated, for the report to set
//! beside ours. Nothing here is measured.

/// One number the paper states.
#[derive(Clone, Copy, Debug)]
pub struct Reference {
    /// Short key the report uses.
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

/// Every reference number.
pub const REFERENCES: &[Reference] = &[
    Reference {
        key: "lambda_cl",
        value: LAMBDA_CL,
        source: "Sec. III.B.2, IV.B",
        statement: "CP for Lambda <= 188.7; Lambda_CL ~ 188.7",
    },
    Reference {
        key: "lambda_lg",
        value: LAMBDA_LG,
        source: "Sec. III.D, IV.C",
        statement: "GTP for Lambda > 357.1; Lambda_LG ~ 357.1",
    },
    Reference {
        key: "cusp_cl",
        value: 200.0,
        source: "Sec. III.B.1, Fig. 1",
        statement: "cusps of A_max and mu around Lambda ~ 200",
    },
    Reference {
        key: "cusp_lg",
        value: 380.0,
        source: "Sec. III.B.1, Fig. 1",
        statement: "cusps of A_max and mu around Lambda ~ 380",
    },
    Reference {
        key: "a_at_lg",
        value: 0.48,
        source: "Sec. IV.C, Fig. 1",
        statement: "A ~ 0.48 at Lambda = 357.1 (a little more than half of A_CP = 0.901)",
    },
    Reference {
        key: "f_lfp",
        value: 20.0,
        source: "Sec. III.B.5, Fig. 5",
        statement: "f(H_fmax) as large as 20 in LFP; sharp rise around Lambda ~ 200",
    },
    Reference {
        key: "f_250",
        value: 19.0,
        source: "Sec. III.B.6, Fig. 6",
        statement: "fit at Lambda = 250: sigma_G = 0.048, x0/sigma_G = 1.7, beta = 0.85, p = 0.25, f ~ 19.0",
    },
    Reference {
        key: "sigma_g_250",
        value: 0.048,
        source: "Sec. III.B.6",
        statement: "sigma_G = 0.048 at Lambda = 250",
    },
    Reference {
        key: "x0_250",
        value: 1.7,
        source: "Sec. III.B.6",
        statement: "x0/sigma_G = 1.7 at Lambda = 250",
    },
    Reference {
        key: "beta_250",
        value: 0.85,
        source: "Sec. III.B.6",
        statement: "beta = 0.85 at Lambda = 250",
    },
    Reference {
        key: "p_250",
        value: 0.25,
        source: "Sec. III.B.6, Fig. 6",
        statement: "p = 0.25 at Lambda = 250",
    },
    Reference {
        key: "p_476",
        value: 0.49,
        source: "Fig. 6 caption",
        statement: "p = 0.49 at Lambda = 476.2 (x0/sigma_G = 1.7, beta = 0.85 held)",
    },
    Reference {
        key: "p_plateau",
        value: 0.5,
        source: "Sec. III.B.6, IV.C, Fig. 7",
        statement: "p finite at Lambda_CL, rising linearly in LFP, plateau p ~ 0.5 in GTP",
    },
    Reference {
        key: "a_hfmax_cp",
        value: 0.7,
        source: "Sec. III.C, Fig. 9",
        statement: "in CP, H_fmax < H_Amax and A(H_fmax) ~ 0.7 (the Alder point A_c)",
    },
    Reference {
        key: "sk_peak_k",
        value: std::f64::consts::TAU / 100.0,
        source: "Sec. III.G",
        statement: "S(k, omega) peak at k = 2 pi/(L_x/2) = 0.0628 at Lambda = 188.6",
    },
    Reference {
        key: "sk_peak_omega",
        value: 0.0065,
        source: "Sec. III.G",
        statement: "S(k, omega) peak at omega ~ 0.0065 at Lambda = 188.6",
    },
    Reference {
        key: "collision_rate",
        value: f64::NAN,
        source: "Sec. III.B.3, Fig. 3",
        statement: "collision rate decreases exponentially in LFP and GTP (Lambda > 188.7) with different exponents; deviates in CP and diverges as Lambda -> 0",
    },
    Reference {
        key: "f_250_400",
        value: 23.0,
        source: "Sec. IV.A, Fig. 16",
        statement: "f ~ 23.0 at Lambda = 250 for N_w = 400 (beta = 0.82, other parameters as N_w = 200)",
    },
    Reference {
        key: "run_length",
        value: 100_000.0,
        source: "Sec. III.A",
        statement: "100,000 collisions per particle after relaxation (N_w = 400: 30,000; N_w = 1000: 10,000)",
    },
    Reference {
        key: "svcf",
        value: f64::NAN,
        source: "Sec. III.D, IV.C, Fig. 10",
        statement: "C_vxvx(R) > 0 for all R in CP region (ii) (Lambda = 175.4); a negative minimum in LFP that deepens with Lambda; in GTP no negative minimum below L_x/2, C(L_x/2) < 0",
    },
];

/// The reference with `key`.
pub fn reference(key: &str) -> &'static Reference {
    REFERENCES
        .iter()
        .find(|r| r.key == key)
        .unwrap_or_else(|| panic!("no paper reference {key:?}"))
}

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
        assert_eq!(reference("f_250").value, 19.0);
    }
}
