//! The online adaptation law of the adaptive fuzzy controller (algorithm 0).
//!
//! # Teaching signal
//! Altitude is second order in thrust, so the error itself has relative degree two and is a
//! poor gradient signal. The law teaches on the sliding error s = de/dt + f(e), with f the
//! closing-speed demand of [`crate::closing`] (slope k near the target): on s = 0 the error
//! decays as exp(-k t) near the target and follows the braking curve far from it, and s has
//! relative degree one in thrust, since ds/dt = z_ref'' + f'(e) de/dt - (b u - d) with u
//! the commanded acceleration, b > 0 the true lift gain over the one assumed by the lift
//! law (1 when the trim is right) and d what the lift law does not see (drag, payload,
//! trim error). Only the sign of b is needed.
//!
//! # Law (continuous time, integrated by forward Euler at the control step)
//! With u = sum_j wbar_j theta_j and the cost J = s^2 / 2, steepest descent through the
//! plant's known sign, dJ/dtheta = s ds/du du/dtheta and sgn(ds/du) = -sgn(b) = -1, gives
//!   theta_j' =  g_theta s wbar_j                                      - sigma (theta_j - theta_j0)
//!   c_ki'    =  g_c s sum_{j in ki} (theta_j - u) wbar_j (x_k - c_ki) / s_ki^2 / U  - sigma (c_ki - c_ki0)
//!   s_ki'    =  g_s s sum_{j in ki} (theta_j - u) wbar_j (x_k - c_ki)^2 / s_ki^3 / U - sigma (s_ki - s_ki0)
//! where j in ki runs over the five rules using set i of input k, U = `output_scale`
//! makes g_c and g_s independent of the output units, and sigma is the leakage.
//!
//! # Shared offset
//! On the `shared` plumbing the applied output is u + b, with the offset b of
//! [`crate::stages::LearnedOffset`] common to every rule (and available to every law):
//!   b' = g_b w s - sigma b,  projected onto [-offset_limit, offset_limit],
//! w fading it out near the edge of its zone. Its regressor is 1, so this is the same gradient
//! step as a consequent's and adds the same kind of term, b~^2 / (2 g_b), to V below. A trim
//! error (payload, lift gain, the identified model's offsets) is the same at every input, and
//! b corrects it everywhere at once where each consequent would learn it only where its rule
//! fires. With the loop closed an offset error db leaves s of about db / K (K the law's loop
//! gain, `output_scale` `rate_scale` here), so b corrects it at the rate g_b / K (1/s); the
//! same holds for a consequent with wbar_j = 1. The tuner keeps both below the closing gain
//! (time-scale separation), which the argument below assumes.
//!
//! # Stability argument
//! For the consequents (the linear-in-parameters part) this is L.-X. Wang's direct adaptive
//! fuzzy law on the sliding error. With the lift law inverted, ds/dt = -b u + f(t) with
//! b > 0. Assume an ideal theta* with |u*(x) - theta*^T wbar(x)| <= eps making
//! ds/dt = -k s. With V = s^2 / 2 + b |theta - theta*|^2 / (2 g_theta),
//!   V' = -k s^2 + b s eps_x - (b sigma / g_theta) (theta - theta*)^T (theta - theta0),
//! the adaptation term cancelling the cross term -b s (theta - theta*)^T wbar exactly.
//! The leakage term is <= (b sigma / 2 g_theta)(|theta* - theta0|^2 - |theta - theta*|^2),
//! so V' < 0 outside a ball whose size grows with eps and sigma |theta* - theta0|: s and the
//! parameter error are uniformly ultimately bounded, hence e is (s = 0 is a stable filter
//! of e). The projection (clamping theta to a box, centres to ordered positions in [-1, 1]
//! and widths to [width_min, width_max]) keeps the parameters bounded by construction and, being a
//! projection onto a convex set that contains theta*, never increases |theta - theta*|,
//! so it does not break the argument. The antecedent laws are the same gradient applied to
//! parameters that enter nonlinearly: the argument holds only locally (small g_c, g_s,
//! time-scale separation), which is why they are projected and leaked too, and why the
//! minimum width also keeps every firing strength from vanishing.
//!
//! Unmodelled dynamics (the actuator lag, the attitude coupling, sensor noise) are handled
//! by the usual robust modifications: the leakage (sigma-modification toward the initial
//! FCM rule base, so a long excitation-free hover cannot let the parameters drift), a dead
//! zone on |s| (noise alone does not teach), the learning zone below (a reference step does
//! not produce one huge update), and a freeze while the output is saturated in the direction the
//! update would push (the plant did not see the commanded input, so the gradient is wrong;
//! updates that move the output back into range are still allowed).
//!
//! Learning zone and supervisor: the argument above holds on a compact set of inputs where the
//! rule base is asked to approximate u*; here that is the box where neither scaled input is
//! clipped and the state is near the sliding surface, |s| < `teach_limit`. Outside it (large
//! errors, the vehicle climbing or descending as fast as it can, or a reference moving faster
//! than the vehicle can follow) the error reflects the plant's rate and acceleration limits
//! rather than a wrong rule, so the law is off, and, as in L.-X. Wang's supervisory scheme, a
//! controller known to bring the state back into the set takes over: the initial (FCM, PD-like)
//! rule base, which the fixed fuzzy controller shows to be stabilising. The hand-over is
//! blended over the outer [`ZONE_BLEND_START`]..1 of each scaled input,
//! u = beta u_learned + (1 - beta) u_initial, and the gradients carry the factor beta (it is
//! part of du/dtheta).
//! Without the supervisor a rule at the edge could learn the wrong sign (over-braking) and
//! then, with learning off out there, hold the vehicle on a runaway; without the zone a long
//! unreachable request (a reference below the floor, a payload too heavy to climb) drags the
//! rule base to its bounds, the fuzzy equivalent of integrator windup.
//! Beyond |s| = `teach_limit` the supervisor also gets the far-field term of
//! [`crate::fuzzy_controller::FuzzyConfig::far_gain`], a gain on the excess of |s| (zero while
//! the reference moves as fast as the zone is wide): far from the sliding surface the initial
//! surface alone would return at the loop gain K, exponentially, where the actuator could
//! return at full authority. It is zero wherever the learning weight is not, so the gradients
//! above never see it.
//!
//! The consequent projection box is the intersection of [-consequent_limit,
//! consequent_limit] with the acceleration the actuator can realise now, [lo, hi] (a
//! consequent beyond that can only ever command saturation), widened to contain the rule's
//! initial value: tilt shrinks [lo, hi] below the level-attitude range the initial surface
//! was clipped to, and a box that excluded theta0 would flatten the initial surface on the
//! first learning step and fight the leakage forever after.

use crate::fuzzy_controller::FuzzyConfig;
use crate::partition::MIN_SEPARATION;
use crate::rule_base::{Inference, RuleBase, SETS};

/// The sliding error `s` bounded to `limit`, with a continuous dead zone of `dead_zone`.
pub fn teaching_signal(s: f64, limit: f64, dead_zone: f64) -> f64 {
    let s = s.clamp(-limit, limit);
    if s.abs() <= dead_zone {
        0.0
    } else {
        s - dead_zone.copysign(s)
    }
}

/// True when the output is beyond `lo..hi` and s asks to push it further out.
pub fn frozen(u: f64, s: f64, lo: f64, hi: f64) -> bool {
    (u >= hi && s > 0.0) || (u <= lo && s < 0.0)
}

/// Where the hand-over from the learned rule base to the supervisor starts, in |scaled input|.
pub const ZONE_BLEND_START: f64 = 0.8;

/// 1 for |x| up to [`ZONE_BLEND_START`], falling linearly to 0 at |x| = 1: the weight of
/// learning at a position x within a zone of half-width 1.
pub fn zone_fade(x: f64) -> f64 {
    ((1.0 - x.abs()) / (1.0 - ZONE_BLEND_START)).clamp(0.0, 1.0)
}

/// Weight beta of the learned rule base at unclipped scaled inputs `raw` and sliding error
/// `s`: 1 well inside the learning zone, 0 at and beyond its edge.
pub fn learning_weight(raw: [f64; 2], s: f64, law: &FuzzyConfig) -> f64 {
    raw.iter().map(|&x| zone_fade(x)).product::<f64>() * zone_fade(s / law.teach_limit)
}

/// One Euler step of the law. `inf` is the learned rule base's inference, `beta` its weight
/// in the applied output; `lo..hi` the realisable acceleration.
#[allow(clippy::too_many_arguments)]
pub fn adapt(
    rb: &mut RuleBase,
    initial: &RuleBase,
    inf: &Inference,
    beta: f64,
    s: f64,
    dt: f64,
    (lo, hi): (f64, f64),
    law: &FuzzyConfig,
) {
    let s = beta * s;
    let inv_u = 1.0 / law.output_scale;
    // Antecedent gradients first, from the consequents the output was computed with.
    let mut gc = [[0.0; SETS]; 2];
    let mut gs = [[0.0; SETS]; 2];
    if law.rate_centre > 0.0 || law.rate_width > 0.0 {
        for a in 0..SETS {
            for b in 0..SETS {
                let j = a * SETS + b;
                let q = (rb.consequents[j] - inf.u) * inf.wbar[j] * inv_u;
                for (k, i) in [(0, a), (1, b)] {
                    let sig = rb.widths[k][i];
                    let d = inf.x[k] - rb.centres[k][i];
                    let d_sig2 = d / (sig * sig);
                    gc[k][i] += q * d_sig2;
                    gs[k][i] += q * d * d_sig2 / sig;
                }
            }
        }
    }
    let th_lo = (-law.consequent_limit).max(lo);
    let th_hi = law.consequent_limit.min(hi).max(th_lo);
    for ((th, th0), w) in rb
        .consequents
        .iter_mut()
        .zip(&initial.consequents)
        .zip(&inf.wbar)
    {
        *th += dt * (law.rate_consequent * s * w - law.leakage * (*th - th0));
        *th = th.clamp(th_lo.min(*th0), th_hi.max(*th0));
    }
    for k in 0..2 {
        for i in 0..SETS {
            let c = &mut rb.centres[k][i];
            *c +=
                dt * (law.rate_centre * s * gc[k][i] - law.leakage * (*c - initial.centres[k][i]));
            let w = &mut rb.widths[k][i];
            *w += dt * (law.rate_width * s * gs[k][i] - law.leakage * (*w - initial.widths[k][i]));
            *w = w.clamp(law.width_min, law.width_max);
        }
        order_centres(&mut rb.centres[k]);
    }
}

/// Projection of one input's centres onto the ordered set c_0 < c_1 < ... inside [-1, 1]
/// with gaps of at least MIN_SEPARATION (a convex set): the sets keep their meaning
/// (negative big ... positive big) and two of them never merge.
fn order_centres(c: &mut [f64; SETS]) {
    let sep = MIN_SEPARATION;
    // Each bound measured from its own end of [-1, 1], so that the outermost ones are -1 and
    // 1 exactly (1 - 4 sep + 4 sep rounds to one ulp above 1).
    let lo = |i: usize| -1.0 + sep * i as f64;
    let hi = |i: usize| 1.0 - sep * (SETS - 1 - i) as f64;
    for (i, ci) in c.iter_mut().enumerate() {
        *ci = ci.clamp(lo(i), hi(i));
    }
    for i in 1..SETS {
        c[i] = c[i].max(c[i - 1] + sep).min(hi(i));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centre_projection_lands_inside_minus_one_to_one_in_order() {
        let mut rng = fuzzy::SplitMix64::new(11);
        for _ in 0..10_000 {
            let mut c = [0.0; SETS];
            for ci in &mut c {
                *ci = 3.0 * (2.0 * rng.uniform() - 1.0);
            }
            order_centres(&mut c);
            assert!(c.iter().all(|v| (-1.0..=1.0).contains(v)), "{c:?}");
            assert!(
                c.windows(2)
                    .all(|w| w[1] - w[0] >= MIN_SEPARATION * (1.0 - 1e-9)),
                "{c:?}"
            );
        }
        // Pushed out at both ends, the outer centres sit at -1 and 1 exactly.
        let mut c = [-5.0, -5.0, 0.0, 5.0, 5.0];
        order_centres(&mut c);
        assert_eq!((c[0], c[SETS - 1]), (-1.0, 1.0));
    }
}
