/* Value references of FWMAVController.fmu, generated from its variable table by fwmav. Do not edit. */
#ifndef FWMAVCONTROLLER_VALUE_REFERENCES_H
#define FWMAVCONTROLLER_VALUE_REFERENCES_H

#define FWMAVCONTROLLER_GUID "{fe19d59f-bb9f-5992-8f9c-668adb1cbb0a}"

/* Real input [m]: Altitude reference, used when reference = 0 */
#define FWMAVCONTROLLER_VR_ALTITUDE_REF 1u
/* Real input [m]: Measured altitude, positive up (connect the plant's altitude) */
#define FWMAVCONTROLLER_VR_ALTITUDE 2u
/* Real input [rad]: Measured roll, positive = right wing down */
#define FWMAVCONTROLLER_VR_ROLL 3u
/* Real input [rad]: Measured pitch, positive = nose up */
#define FWMAVCONTROLLER_VR_PITCH 4u
/* Real input [rad/s]: Measured body rate about x (roll), FRD body frame */
#define FWMAVCONTROLLER_VR_W_BX 5u
/* Real input [rad/s]: Measured body rate about y (pitch), FRD body frame */
#define FWMAVCONTROLLER_VR_W_BY 6u
/* Real input [rad/s]: Measured body rate about z (yaw), FRD body frame */
#define FWMAVCONTROLLER_VR_W_BZ 7u
/* Real output [deg]: Flapping amplitude command of wing 1 (front-left) */
#define FWMAVCONTROLLER_VR_AMP_1 100u
/* Real output [deg]: Flapping amplitude command of wing 2 (rear-left) */
#define FWMAVCONTROLLER_VR_AMP_2 101u
/* Real output [deg]: Flapping amplitude command of wing 3 (front-right) */
#define FWMAVCONTROLLER_VR_AMP_3 102u
/* Real output [deg]: Flapping amplitude command of wing 4 (rear-right) */
#define FWMAVCONTROLLER_VR_AMP_4 103u
/* Real output [m]: e = z_ref - z */
#define FWMAVCONTROLLER_VR_ERROR 104u
/* Real output [m/s]: de/dt as the active law sees it: filtered derivative of the error (PID), reference rate minus the observer climb rate (fuzzy) */
#define FWMAVCONTROLLER_VR_ERROR_RATE 105u
/* Real output [m]: The altitude reference in use */
#define FWMAVCONTROLLER_VR_REFERENCE_VALUE 106u
/* Integer parameter: 0 = FCM-based adaptive fuzzy, 1 = PID, 2 = fixed fuzzy (adaptation off) */
#define FWMAVCONTROLLER_VR_ALGORITHM 200u
/* Integer parameter: 0 = the altitude_ref input; 1 constant; 2 sine; 3 square; 4 10u(t-T); 5 5u(t)+5u(t-T); 6 -5u(t)+10u(t-T) */
#define FWMAVCONTROLLER_VR_REFERENCE 201u
/* Real parameter [m]: Level of reference 1 (constant) */
#define FWMAVCONTROLLER_VR_REF_LEVEL 300u
/* Real parameter [m]: Amplitude of references 2 (sine) and 3 (square) */
#define FWMAVCONTROLLER_VR_REF_AMPLITUDE 301u
/* Real parameter [Hz]: Frequency of reference 2 (sine) */
#define FWMAVCONTROLLER_VR_REF_SINE_FREQUENCY 302u
/* Real parameter [Hz]: Frequency of reference 3 (square) */
#define FWMAVCONTROLLER_VR_REF_SQUARE_FREQUENCY 303u
/* Real parameter [m]: Offset of references 2 (sine) and 3 (square) */
#define FWMAVCONTROLLER_VR_REF_OFFSET 304u
/* Real parameter [s]: Step time T of references 4-6 */
#define FWMAVCONTROLLER_VR_REF_STEP_TIME 305u
/* Real parameter [deg]: Hover-trim feedforward: the collective amplitude that holds the default vehicle at rest */
#define FWMAVCONTROLLER_VR_HOVER_AMPLITUDE 400u
/* Real parameter [deg]: Actuator range [-limit, limit] of every output amplitude (at most 90) */
#define FWMAVCONTROLLER_VR_AMPLITUDE_LIMIT 401u
/* Real parameter [s]: Wing-amplitude lag the fuzzy law's climb-rate observer assumes (the plant's actuator_time_constant) */
#define FWMAVCONTROLLER_VR_ACTUATOR_TIME_CONSTANT 402u
/* Real parameter: PID proportional gain, deg per m of error */
#define FWMAVCONTROLLER_VR_PID_KP 403u
/* Real parameter: PID integral gain, deg per m.s of error */
#define FWMAVCONTROLLER_VR_PID_KI 404u
/* Real parameter: PID derivative gain, deg per m/s of error rate */
#define FWMAVCONTROLLER_VR_PID_KD 405u
/* Real parameter [deg]: PID anti-windup: bound on the integral term */
#define FWMAVCONTROLLER_VR_PID_INTEGRAL_LIMIT 406u
/* Real parameter [s]: PID error-rate filter time constant */
#define FWMAVCONTROLLER_VR_PID_DERIVATIVE_TIME_CONSTANT 407u
/* Real parameter [1/s]: Slope of the closing-speed demand f(e) near the target */
#define FWMAVCONTROLLER_VR_FUZZY_CLOSING_GAIN 408u
/* Real parameter: Fraction of the braking authority the demand f(e) plans with */
#define FWMAVCONTROLLER_VR_FUZZY_BRAKING_FRACTION 409u
/* Real parameter [s/m]: Fuzzy input scaling of the closing speeds f(e) and de/dt */
#define FWMAVCONTROLLER_VR_FUZZY_RATE_SCALE 410u
/* Real parameter [m/s2]: Slope of the initial fuzzy surface per unit of scaled input */
#define FWMAVCONTROLLER_VR_FUZZY_OUTPUT_SCALE 411u
/* Real parameter [m/s2]: Bound on every rule consequent */
#define FWMAVCONTROLLER_VR_FUZZY_CONSEQUENT_LIMIT 412u
/* Real parameter: Multiplier on the FCM-derived MF widths */
#define FWMAVCONTROLLER_VR_FUZZY_WIDTH_SCALE 413u
/* Real parameter [s]: Time constant of the reference-rate filter */
#define FWMAVCONTROLLER_VR_FUZZY_DERIVATIVE_TIME_CONSTANT 414u
/* Real parameter [1/s]: Bandwidth of the climb-rate observer */
#define FWMAVCONTROLLER_VR_FUZZY_OBSERVER_BANDWIDTH 415u
/* Real parameter: Consequent learning rate, (m/s2) per (m/s) per s */
#define FWMAVCONTROLLER_VR_FUZZY_RATE_CONSEQUENT 416u
/* Real parameter: MF centre learning rate */
#define FWMAVCONTROLLER_VR_FUZZY_RATE_CENTRE 417u
/* Real parameter: MF width learning rate */
#define FWMAVCONTROLLER_VR_FUZZY_RATE_WIDTH 418u
/* Real parameter: Learning rate of the shared output offset, (m/s2) per (m/s) per s */
#define FWMAVCONTROLLER_VR_FUZZY_RATE_BIAS 419u
/* Real parameter [m/s2]: Bound on the learned output offset */
#define FWMAVCONTROLLER_VR_FUZZY_BIAS_LIMIT 420u
/* Real parameter [m/s]: Width of the zone around the sliding surface: the law learns only while the sliding error is below this, the far-field term acts beyond it, and a reference moving this fast turns both off */
#define FWMAVCONTROLLER_VR_FUZZY_TEACH_LIMIT 421u
/* Real parameter [1/s]: Leakage of the learned parameters toward the initial rule base */
#define FWMAVCONTROLLER_VR_FUZZY_LEAKAGE 422u
/* Real parameter: Extra loop gain on the sliding error's excess over fuzzy_teach_limit, as a multiple of fuzzy_output_scale * fuzzy_rate_scale, faded out as the reference rate approaches fuzzy_teach_limit */
#define FWMAVCONTROLLER_VR_FUZZY_FAR_GAIN 423u

#endif /* FWMAVCONTROLLER_VALUE_REFERENCES_H */
