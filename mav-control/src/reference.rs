//! Altitude reference signals: the paper's six test references, and the training-only
//! shapes the tuner uses (ramps, chirps, steps of other sizes).

use crate::named::named_enum;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

named_enum! {
    /// Which reference a controller follows: an external signal, or one of the shapes of the
    /// paper's six test references (the controller FMU's `reference` parameter; its other
    /// `ref_*` parameters set levels, amplitudes, frequencies and the step time).
    pub enum ReferenceChoice: "reference" {
        /// A value set from outside at every step (the FMU's `altitude_ref` input).
        Input = 0, "input", "the altitude_ref input";
        Constant = 1, "constant", "constant: ref_level";
        Sine = 2, "sine", "sine: ref_offset + ref_amplitude sin(2 pi ref_sine_frequency t)";
        Square = 3, "square",
            "square: ref_offset + ref_amplitude, then - ref_amplitude, at ref_square_frequency";
        /// The paper's 10u(t-20).
        Step = 4, "step", "10u(t-T): 0 m, then 10 m from T = ref_step_time";
        /// The paper's 5u(t)+5u(t-20).
        Staircase = 5, "staircase", "5u(t)+5u(t-T): 5 m, then 10 m from T = ref_step_time";
        /// The paper's -5u(t)+10u(t-20).
        Crossing = 6, "crossing", "-5u(t)+10u(t-T): -5 m, then 5 m from T = ref_step_time";
    }
}

impl ReferenceChoice {
    /// The paper's reference of this shape (Table 2 order, 0-based), None for the input.
    pub fn paper_index(self) -> Option<usize> {
        (self != ReferenceChoice::Input).then(|| self.code() as usize - 1)
    }
}

/// An altitude reference z_ref(t), m. Time starts at 0 at the beginning of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Reference {
    Constant {
        level: f64,
    },
    /// offset + amplitude sin(2 pi frequency t).
    Sine {
        amplitude: f64,
        frequency: f64,
        offset: f64,
    },
    /// offset + amplitude sgn(sin(2 pi frequency t)), starting high at t = 0.
    Square {
        amplitude: f64,
        frequency: f64,
        offset: f64,
    },
    /// `before` until `time`, then `after` (the paper's a u(t) + b u(t - 20) is
    /// before = a, after = a + b, time = 20).
    Step {
        time: f64,
        before: f64,
        after: f64,
    },
    /// `start` until `t0`, then a straight line to `end` at `t1`, then `end`.
    Ramp {
        t0: f64,
        t1: f64,
        start: f64,
        end: f64,
    },
    /// offset + amplitude sin(phase), frequency sweeping linearly from f0 to f1 over `duration`
    /// and staying at f1 afterwards.
    Chirp {
        amplitude: f64,
        f0: f64,
        f1: f64,
        duration: f64,
        offset: f64,
    },
    /// A value set from outside (an FMU input); `value(t)` returns the last one set.
    External {
        value: f64,
    },
}

impl Default for Reference {
    fn default() -> Self {
        Reference::External { value: 0.0 }
    }
}

/// Names of [`Reference::paper`] in order.
pub const PAPER_REFERENCE_NAMES: [&str; 6] = [
    "constant 10 m",
    "sine 1 m, 1 Hz",
    "square 1 m, 0.1 Hz",
    "10u(t-20)",
    "5u(t)+5u(t-20)",
    "-5u(t)+10u(t-20)",
];

impl Reference {
    /// The paper's six test references, index 0..6 in the order of its Table 2. None for
    /// another index. They are used only for evaluation, never for tuning.
    pub fn paper(index: usize) -> Option<Reference> {
        Some(match index {
            0 => Reference::Constant { level: 10.0 },
            1 => Reference::Sine {
                amplitude: 1.0,
                frequency: 1.0,
                offset: 0.0,
            },
            2 => Reference::Square {
                amplitude: 1.0,
                frequency: 0.1,
                offset: 0.0,
            },
            3 => Reference::Step {
                time: 20.0,
                before: 0.0,
                after: 10.0,
            },
            4 => Reference::Step {
                time: 20.0,
                before: 5.0,
                after: 10.0,
            },
            5 => Reference::Step {
                time: 20.0,
                before: -5.0,
                after: 5.0,
            },
            _ => return None,
        })
    }

    pub fn value(&self, t: f64) -> f64 {
        match *self {
            Reference::Constant { level } => level,
            Reference::Sine {
                amplitude,
                frequency,
                offset,
            } => offset + amplitude * (2.0 * PI * frequency * t).sin(),
            Reference::Square {
                amplitude,
                frequency,
                offset,
            } => {
                // Phase from the fractional part rather than the sign of a sine, so the
                // edges fall exactly on multiples of half a period.
                let phase = (frequency * t).rem_euclid(1.0);
                offset + if phase < 0.5 { amplitude } else { -amplitude }
            }
            Reference::Step {
                time,
                before,
                after,
            } => {
                if t < time {
                    before
                } else {
                    after
                }
            }
            Reference::Ramp { t0, t1, start, end } => {
                if t <= t0 {
                    start
                } else if t >= t1 {
                    end
                } else {
                    start + (end - start) * (t - t0) / (t1 - t0)
                }
            }
            Reference::Chirp {
                amplitude,
                f0,
                f1,
                duration,
                offset,
            } => {
                let tc = t.min(duration);
                let k = if duration > 0.0 {
                    (f1 - f0) / duration
                } else {
                    0.0
                };
                let phase = 2.0 * PI * (f0 * tc + 0.5 * k * tc * tc + f1 * (t - tc));
                offset + amplitude * phase.sin()
            }
            Reference::External { value } => value,
        }
    }

    /// Sets the value of an external reference; no effect on the other kinds.
    pub fn set_external(&mut self, v: f64) {
        if let Reference::External { value } = self {
            *value = v;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_choice_but_the_input_is_the_shape_of_its_paper_reference() {
        assert_eq!(ReferenceChoice::Input.paper_index(), None);
        for &choice in &ReferenceChoice::ALL[1..] {
            let paper = Reference::paper(choice.paper_index().unwrap()).unwrap();
            let steps = |before, after| matches!(paper, Reference::Step { before: b, after: a, .. } if (b, a) == (before, after));
            let same = match choice {
                ReferenceChoice::Input => false,
                ReferenceChoice::Constant => matches!(paper, Reference::Constant { .. }),
                ReferenceChoice::Sine => matches!(paper, Reference::Sine { .. }),
                ReferenceChoice::Square => matches!(paper, Reference::Square { .. }),
                ReferenceChoice::Step => steps(0.0, 10.0),
                ReferenceChoice::Staircase => steps(5.0, 10.0),
                ReferenceChoice::Crossing => steps(-5.0, 5.0),
            };
            assert!(same, "{choice}: {paper:?}");
            assert_eq!(ReferenceChoice::from_slug(choice.slug()), Ok(choice));
            let json = serde_json::to_string(&choice).unwrap();
            assert_eq!(
                json,
                format!("\"{}\"", choice.slug()),
                "serde and slug agree"
            );
        }
        assert_eq!(ReferenceChoice::ALL.len(), PAPER_REFERENCE_NAMES.len() + 1);
    }
}
