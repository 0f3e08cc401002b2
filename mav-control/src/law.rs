//! The control laws and the plumbing they run on: enumerations declared once, with the
//! integer codes of the controller FMU's `law` and `plumbing` parameters, the names the
//! result files, the sweeps and the C library's JSON use, and labels for tables.

use crate::named::named_enum;

named_enum! {
    /// The altitude law (the rule base or gains and what they adapt), independent of the
    /// [`Plumbing`] around it.
    #[derive(Default)]
    pub enum Law: "law" {
        /// The project's adaptive fuzzy law: FCM-placed sets, gradient adaptation of centres,
        /// widths and consequents on the sliding error, a supervisor outside the learning zone.
        #[default]
        AdaptiveFuzzy = 0, "adaptive_fuzzy", "adaptive fuzzy";
        Pid = 1, "pid", "PID";
        /// The adaptive law's initial rule base with the adaptation off, tuned on its own.
        FixedFuzzy = 2, "fixed_fuzzy", "fixed fuzzy";
        /// Linear active disturbance rejection control: extended state observer and PD on its
        /// estimates (Gao's bandwidth parameterisation).
        Adrc = 3, "adrc", "ADRC";
        /// The paper's law as the paper states it: e and de/dt, sets re-placed in flight by
        /// FCM over a sliding window, consequents adapted from e.
        PaperFuzzy = 4, "paper_fuzzy", "paper fuzzy";
    }
}

named_enum! {
    /// The stages around a law that are not the law itself (see [`crate::stages`]).
    #[derive(Default)]
    pub enum Plumbing: "plumbing" {
        /// What the paper compared: e and a filtered de/dt in, a collective linear in degrees
        /// out, no learned offset.
        Plain = 0, "plain", "plain";
        /// Every stage on: climb-rate observer, braking-curve demand, lift-law inversion and a
        /// learned output offset with anti-windup.
        #[default]
        Shared = 1, "shared", "shared";
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_and_names_round_trip_and_unknown_ones_name_the_allowed_values() {
        for &law in Law::ALL {
            assert_eq!(Law::from_code(law.code()), Ok(law));
            assert_eq!(law.slug().parse::<Law>(), Ok(law));
            let json = serde_json::to_string(&law).unwrap();
            assert_eq!(json, format!("\"{}\"", law.slug()));
        }
        for &p in Plumbing::ALL {
            assert_eq!(Plumbing::from_code(p.code()), Ok(p));
        }
        let e = Law::from_code(7).unwrap_err().to_string();
        assert!(e.contains("law") && e.contains("4 = paper_fuzzy"), "{e}");
        let e = "pd".parse::<Plumbing>().unwrap_err().to_string();
        assert!(e.contains("\"pd\"") && e.contains("0 = plain"), "{e}");
        assert_eq!(Law::default(), Law::AdaptiveFuzzy);
        assert_eq!(Plumbing::default(), Plumbing::Shared);
    }
}
