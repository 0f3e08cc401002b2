/* Value references of FWMAVController.fmu, generated from its variable table by fwmav. Do not edit. */
#ifndef FWMAVCONTROLLER_VALUE_REFERENCES_H
#define FWMAVCONTROLLER_VALUE_REFERENCES_H

#define FWMAVCONTROLLER_GUID "{3b231e45-525c-5eb8-bf10-a789a3fe6189}"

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
/* Real output [m]: e = z_ref - z at the start of the step, what the law acted on */
#define FWMAVCONTROLLER_VR_ERROR 104u
/* Real output [m/s]: de/dt from the plumbing's measurement stage: a filtered derivative of the error (plain), the reference rate minus the observer's climb rate (shared) */
#define FWMAVCONTROLLER_VR_ERROR_RATE 105u
/* Real output [m]: The altitude reference at the end of the step (r(t + h)), the time the plant's altitude after the same step refers to; after initialization r(t_start), at fmi2SetupExperiment's startTime. With reference = input: the altitude_ref input the step held */
#define FWMAVCONTROLLER_VR_REFERENCE_VALUE 106u
/* Enumeration parameter: The altitude law; its gains are the parameters <law>.<plumbing>.* */
#define FWMAVCONTROLLER_VR_LAW 200u
#define FWMAVCONTROLLER_LAW_ADAPTIVE_FUZZY 0
#define FWMAVCONTROLLER_LAW_PID 1
#define FWMAVCONTROLLER_LAW_FIXED_FUZZY 2
#define FWMAVCONTROLLER_LAW_ADRC 3
#define FWMAVCONTROLLER_LAW_PAPER_FUZZY 4
/* Enumeration parameter: The stages around the law (plain: e and a filtered de/dt in, a collective linear in degrees out; shared: climb-rate observer, braking-curve demand, lift-law inversion, learned offset) */
#define FWMAVCONTROLLER_VR_PLUMBING 202u
#define FWMAVCONTROLLER_PLUMBING_PLAIN 0
#define FWMAVCONTROLLER_PLUMBING_SHARED 1
/* Boolean parameter: The master applies a command one communication step after the step that computed it (Jacobi coupling, as FMPy's SSP simulation, libcosim and fwmav do); the observers model that delay */
#define FWMAVCONTROLLER_VR_COUPLING_DELAY 203u
/* Enumeration parameter: The altitude reference the controller follows */
#define FWMAVCONTROLLER_VR_REFERENCE 201u
#define FWMAVCONTROLLER_REFERENCE_INPUT 0
#define FWMAVCONTROLLER_REFERENCE_CONSTANT 1
#define FWMAVCONTROLLER_REFERENCE_SINE 2
#define FWMAVCONTROLLER_REFERENCE_SQUARE 3
#define FWMAVCONTROLLER_REFERENCE_STEP 4
#define FWMAVCONTROLLER_REFERENCE_STAIRCASE 5
#define FWMAVCONTROLLER_REFERENCE_CROSSING 6
/* Real parameter [m]: Level of the constant reference */
#define FWMAVCONTROLLER_VR_REF_LEVEL 300u
/* Real parameter [m]: Amplitude of the sine and square references */
#define FWMAVCONTROLLER_VR_REF_AMPLITUDE 301u
/* Real parameter [Hz]: Frequency of the sine reference */
#define FWMAVCONTROLLER_VR_REF_SINE_FREQUENCY 302u
/* Real parameter [Hz]: Frequency of the square reference */
#define FWMAVCONTROLLER_VR_REF_SQUARE_FREQUENCY 303u
/* Real parameter [m]: Offset of the sine and square references */
#define FWMAVCONTROLLER_VR_REF_OFFSET 304u
/* Real parameter [s]: Step time T of the step, staircase and crossing references */
#define FWMAVCONTROLLER_VR_REF_STEP_TIME 305u
/* Real parameter [deg]: Hover-trim feedforward: the collective amplitude that holds the vehicle at rest */
#define FWMAVCONTROLLER_VR_HOVER_AMPLITUDE 400u
/* Real parameter [deg]: Actuator range [-limit, limit] of every output amplitude */
#define FWMAVCONTROLLER_VR_AMPLITUDE_LIMIT 401u
/* Real parameter [s]: Wing-amplitude lag the observers assume (the plant's actuator_time_constant) */
#define FWMAVCONTROLLER_VR_ACTUATOR_TIME_CONSTANT 402u
/* Real parameter [s]: Filtered-derivative measurement: time constant of the error-rate filter (adaptive fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_PLAIN_RATE_FILTER_TAU 1000u
/* Real parameter [1/s]: Closing gain lambda: slope of the closing-speed demand near the target (adaptive fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_PLAIN_CLOSING_GAIN 1001u
/* Real parameter [s/m]: Input scaling of the closing speeds lambda e_s and de/dt (adaptive fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_PLAIN_RATE_SCALE 1002u
/* Real parameter [m/s2]: Slope of the initial surface per unit of scaled input (adaptive fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_PLAIN_OUTPUT_SCALE 1003u
/* Real parameter: Multiplier on the FCM-derived set widths (adaptive fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_PLAIN_WIDTH_SCALE 1004u
/* Real parameter [m/s2]: Bound on every rule consequent (adaptive fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_PLAIN_CONSEQUENT_LIMIT 1005u
/* Real parameter [m/s]: Half-width of the zone around the sliding surface where the rules act and learn (adaptive fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_PLAIN_TEACH_LIMIT 1006u
/* Real parameter: Extra loop gain beyond the zone, as a multiple of output_scale * rate_scale (adaptive fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_PLAIN_FAR_GAIN 1007u
/* Real parameter [1/s2]: Consequent learning rate on the sliding error (adaptive fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_PLAIN_RATE_CONSEQUENT 1008u
/* Real parameter [1/m]: Set-centre learning rate (adaptive fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_PLAIN_RATE_CENTRE 1009u
/* Real parameter [1/m]: Set-width learning rate (adaptive fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_PLAIN_RATE_WIDTH 1010u
/* Real parameter [s]: Filtered-derivative measurement: time constant of the error-rate filter (PID on the plain plumbing) */
#define FWMAVCONTROLLER_VR_PID_PLAIN_RATE_FILTER_TAU 1100u
/* Real parameter [1/s2]: PID proportional gain, (m/s2) of command per m of error (PID on the plain plumbing) */
#define FWMAVCONTROLLER_VR_PID_PLAIN_KP 1101u
/* Real parameter [1/s3]: PID integral gain, (m/s2) per m.s of error (PID on the plain plumbing) */
#define FWMAVCONTROLLER_VR_PID_PLAIN_KI 1102u
/* Real parameter [1/s]: PID derivative gain, (m/s2) per m/s of error rate (PID on the plain plumbing) */
#define FWMAVCONTROLLER_VR_PID_PLAIN_KD 1103u
/* Real parameter [m/s2]: PID anti-windup: bound on the integral term (PID on the plain plumbing) */
#define FWMAVCONTROLLER_VR_PID_PLAIN_INTEGRAL_LIMIT 1104u
/* Real parameter [s]: Filtered-derivative measurement: time constant of the error-rate filter (fixed fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_FIXED_FUZZY_PLAIN_RATE_FILTER_TAU 1200u
/* Real parameter [1/s]: Closing gain lambda: slope of the closing-speed demand near the target (fixed fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_FIXED_FUZZY_PLAIN_CLOSING_GAIN 1201u
/* Real parameter [s/m]: Input scaling of the closing speeds lambda e_s and de/dt (fixed fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_FIXED_FUZZY_PLAIN_RATE_SCALE 1202u
/* Real parameter [m/s2]: Slope of the initial surface per unit of scaled input (fixed fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_FIXED_FUZZY_PLAIN_OUTPUT_SCALE 1203u
/* Real parameter: Multiplier on the FCM-derived set widths (fixed fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_FIXED_FUZZY_PLAIN_WIDTH_SCALE 1204u
/* Real parameter [m/s2]: Bound on every rule consequent (fixed fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_FIXED_FUZZY_PLAIN_CONSEQUENT_LIMIT 1205u
/* Real parameter [m/s]: Half-width of the zone around the sliding surface where the rules act and learn (fixed fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_FIXED_FUZZY_PLAIN_TEACH_LIMIT 1206u
/* Real parameter: Extra loop gain beyond the zone, as a multiple of output_scale * rate_scale (fixed fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_FIXED_FUZZY_PLAIN_FAR_GAIN 1207u
/* Real parameter [rad/s]: ADRC controller bandwidth w_c: both closed-loop poles at -w_c (ADRC on the plain plumbing) */
#define FWMAVCONTROLLER_VR_ADRC_PLAIN_CONTROLLER_BANDWIDTH 1300u
/* Real parameter [rad/s]: ADRC extended state observer bandwidth w_o: all three observer poles at -w_o (ADRC on the plain plumbing) */
#define FWMAVCONTROLLER_VR_ADRC_PLAIN_OBSERVER_BANDWIDTH 1301u
/* Real parameter: ADRC assumed gain from the command to the vertical acceleration (ADRC on the plain plumbing) */
#define FWMAVCONTROLLER_VR_ADRC_PLAIN_B0 1302u
/* Real parameter [s]: Filtered-derivative measurement: time constant of the error-rate filter (paper fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_PAPER_FUZZY_PLAIN_RATE_FILTER_TAU 1400u
/* Real parameter [1/m]: Input scaling of the error (paper fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_PAPER_FUZZY_PLAIN_ERROR_SCALE 1401u
/* Real parameter [s/m]: Input scaling of the error rate (paper fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_PAPER_FUZZY_PLAIN_RATE_SCALE 1402u
/* Real parameter [m/s2]: Slope of the initial surface per unit of scaled input (paper fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_PAPER_FUZZY_PLAIN_OUTPUT_SCALE 1403u
/* Real parameter: Multiplier on the FCM-derived set widths (paper fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_PAPER_FUZZY_PLAIN_WIDTH_SCALE 1404u
/* Real parameter [m/s2]: Bound on every rule consequent (paper fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_PAPER_FUZZY_PLAIN_CONSEQUENT_LIMIT 1405u
/* Real parameter [1/s3]: Consequent learning rate on the error (paper fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_PAPER_FUZZY_PLAIN_RATE_CONSEQUENT 1406u
/* Real parameter: Fraction of the way the sets move to each new FCM placement (paper fuzzy on the plain plumbing) */
#define FWMAVCONTROLLER_VR_PAPER_FUZZY_PLAIN_REPLACEMENT 1407u
/* Real parameter [rad/s]: Observer measurement: bandwidth of the climb-rate extended state observer (adaptive fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_SHARED_OBSERVER_BANDWIDTH 1500u
/* Real parameter: Braking-curve demand: fraction of the braking authority the curve plans with (adaptive fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_SHARED_BRAKING_FRACTION 1501u
/* Real parameter [1/s2]: Learned offset: learning rate on the sliding error (adaptive fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_SHARED_OFFSET_RATE 1502u
/* Real parameter [m/s2]: Learned offset: bound on the offset (adaptive fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_SHARED_OFFSET_LIMIT 1503u
/* Real parameter [m/s]: Learned offset: learns only while the sliding error and the reference rate are below this (adaptive fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_SHARED_OFFSET_ZONE 1504u
/* Real parameter [1/s]: Closing gain lambda: slope of the closing-speed demand near the target (adaptive fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_SHARED_CLOSING_GAIN 1505u
/* Real parameter [s/m]: Input scaling of the closing speeds lambda e_s and de/dt (adaptive fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_SHARED_RATE_SCALE 1506u
/* Real parameter [m/s2]: Slope of the initial surface per unit of scaled input (adaptive fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_SHARED_OUTPUT_SCALE 1507u
/* Real parameter: Multiplier on the FCM-derived set widths (adaptive fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_SHARED_WIDTH_SCALE 1508u
/* Real parameter [m/s2]: Bound on every rule consequent (adaptive fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_SHARED_CONSEQUENT_LIMIT 1509u
/* Real parameter [m/s]: Half-width of the zone around the sliding surface where the rules act and learn (adaptive fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_SHARED_TEACH_LIMIT 1510u
/* Real parameter: Extra loop gain beyond the zone, as a multiple of output_scale * rate_scale (adaptive fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_SHARED_FAR_GAIN 1511u
/* Real parameter [1/s2]: Consequent learning rate on the sliding error (adaptive fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_SHARED_RATE_CONSEQUENT 1512u
/* Real parameter [1/m]: Set-centre learning rate (adaptive fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_SHARED_RATE_CENTRE 1513u
/* Real parameter [1/m]: Set-width learning rate (adaptive fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_ADAPTIVE_FUZZY_SHARED_RATE_WIDTH 1514u
/* Real parameter [rad/s]: Observer measurement: bandwidth of the climb-rate extended state observer (PID on the shared plumbing) */
#define FWMAVCONTROLLER_VR_PID_SHARED_OBSERVER_BANDWIDTH 1600u
/* Real parameter: Braking-curve demand: fraction of the braking authority the curve plans with (PID on the shared plumbing) */
#define FWMAVCONTROLLER_VR_PID_SHARED_BRAKING_FRACTION 1601u
/* Real parameter [1/s2]: Learned offset: learning rate on the sliding error (PID on the shared plumbing) */
#define FWMAVCONTROLLER_VR_PID_SHARED_OFFSET_RATE 1602u
/* Real parameter [m/s2]: Learned offset: bound on the offset (PID on the shared plumbing) */
#define FWMAVCONTROLLER_VR_PID_SHARED_OFFSET_LIMIT 1603u
/* Real parameter [m/s]: Learned offset: learns only while the sliding error and the reference rate are below this (PID on the shared plumbing) */
#define FWMAVCONTROLLER_VR_PID_SHARED_OFFSET_ZONE 1604u
/* Real parameter [1/s2]: PID proportional gain, (m/s2) of command per m of error (PID on the shared plumbing) */
#define FWMAVCONTROLLER_VR_PID_SHARED_KP 1605u
/* Real parameter [1/s3]: PID integral gain, (m/s2) per m.s of error (PID on the shared plumbing) */
#define FWMAVCONTROLLER_VR_PID_SHARED_KI 1606u
/* Real parameter [1/s]: PID derivative gain, (m/s2) per m/s of error rate (PID on the shared plumbing) */
#define FWMAVCONTROLLER_VR_PID_SHARED_KD 1607u
/* Real parameter [m/s2]: PID anti-windup: bound on the integral term (PID on the shared plumbing) */
#define FWMAVCONTROLLER_VR_PID_SHARED_INTEGRAL_LIMIT 1608u
/* Real parameter [rad/s]: Observer measurement: bandwidth of the climb-rate extended state observer (fixed fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_FIXED_FUZZY_SHARED_OBSERVER_BANDWIDTH 1700u
/* Real parameter: Braking-curve demand: fraction of the braking authority the curve plans with (fixed fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_FIXED_FUZZY_SHARED_BRAKING_FRACTION 1701u
/* Real parameter [1/s2]: Learned offset: learning rate on the sliding error (fixed fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_FIXED_FUZZY_SHARED_OFFSET_RATE 1702u
/* Real parameter [m/s2]: Learned offset: bound on the offset (fixed fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_FIXED_FUZZY_SHARED_OFFSET_LIMIT 1703u
/* Real parameter [m/s]: Learned offset: learns only while the sliding error and the reference rate are below this (fixed fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_FIXED_FUZZY_SHARED_OFFSET_ZONE 1704u
/* Real parameter [1/s]: Closing gain lambda: slope of the closing-speed demand near the target (fixed fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_FIXED_FUZZY_SHARED_CLOSING_GAIN 1705u
/* Real parameter [s/m]: Input scaling of the closing speeds lambda e_s and de/dt (fixed fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_FIXED_FUZZY_SHARED_RATE_SCALE 1706u
/* Real parameter [m/s2]: Slope of the initial surface per unit of scaled input (fixed fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_FIXED_FUZZY_SHARED_OUTPUT_SCALE 1707u
/* Real parameter: Multiplier on the FCM-derived set widths (fixed fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_FIXED_FUZZY_SHARED_WIDTH_SCALE 1708u
/* Real parameter [m/s2]: Bound on every rule consequent (fixed fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_FIXED_FUZZY_SHARED_CONSEQUENT_LIMIT 1709u
/* Real parameter [m/s]: Half-width of the zone around the sliding surface where the rules act and learn (fixed fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_FIXED_FUZZY_SHARED_TEACH_LIMIT 1710u
/* Real parameter: Extra loop gain beyond the zone, as a multiple of output_scale * rate_scale (fixed fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_FIXED_FUZZY_SHARED_FAR_GAIN 1711u
/* Real parameter [rad/s]: Observer measurement: bandwidth of the climb-rate extended state observer (ADRC on the shared plumbing) */
#define FWMAVCONTROLLER_VR_ADRC_SHARED_OBSERVER_BANDWIDTH 1800u
/* Real parameter: Braking-curve demand: fraction of the braking authority the curve plans with (ADRC on the shared plumbing) */
#define FWMAVCONTROLLER_VR_ADRC_SHARED_BRAKING_FRACTION 1801u
/* Real parameter [1/s2]: Learned offset: learning rate on the sliding error (ADRC on the shared plumbing) */
#define FWMAVCONTROLLER_VR_ADRC_SHARED_OFFSET_RATE 1802u
/* Real parameter [m/s2]: Learned offset: bound on the offset (ADRC on the shared plumbing) */
#define FWMAVCONTROLLER_VR_ADRC_SHARED_OFFSET_LIMIT 1803u
/* Real parameter [m/s]: Learned offset: learns only while the sliding error and the reference rate are below this (ADRC on the shared plumbing) */
#define FWMAVCONTROLLER_VR_ADRC_SHARED_OFFSET_ZONE 1804u
/* Real parameter [rad/s]: ADRC controller bandwidth w_c: both closed-loop poles at -w_c (ADRC on the shared plumbing) */
#define FWMAVCONTROLLER_VR_ADRC_SHARED_CONTROLLER_BANDWIDTH 1805u
/* Real parameter [rad/s]: Observer measurement: bandwidth of the climb-rate extended state observer (paper fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_PAPER_FUZZY_SHARED_OBSERVER_BANDWIDTH 1900u
/* Real parameter: Braking-curve demand: fraction of the braking authority the curve plans with (paper fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_PAPER_FUZZY_SHARED_BRAKING_FRACTION 1901u
/* Real parameter [1/s2]: Learned offset: learning rate on the sliding error (paper fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_PAPER_FUZZY_SHARED_OFFSET_RATE 1902u
/* Real parameter [m/s2]: Learned offset: bound on the offset (paper fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_PAPER_FUZZY_SHARED_OFFSET_LIMIT 1903u
/* Real parameter [m/s]: Learned offset: learns only while the sliding error and the reference rate are below this (paper fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_PAPER_FUZZY_SHARED_OFFSET_ZONE 1904u
/* Real parameter [1/m]: Input scaling of the error (paper fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_PAPER_FUZZY_SHARED_ERROR_SCALE 1905u
/* Real parameter [s/m]: Input scaling of the error rate (paper fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_PAPER_FUZZY_SHARED_RATE_SCALE 1906u
/* Real parameter [m/s2]: Slope of the initial surface per unit of scaled input (paper fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_PAPER_FUZZY_SHARED_OUTPUT_SCALE 1907u
/* Real parameter: Multiplier on the FCM-derived set widths (paper fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_PAPER_FUZZY_SHARED_WIDTH_SCALE 1908u
/* Real parameter [m/s2]: Bound on every rule consequent (paper fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_PAPER_FUZZY_SHARED_CONSEQUENT_LIMIT 1909u
/* Real parameter [1/s3]: Consequent learning rate on the error (paper fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_PAPER_FUZZY_SHARED_RATE_CONSEQUENT 1910u
/* Real parameter: Fraction of the way the sets move to each new FCM placement (paper fuzzy on the shared plumbing) */
#define FWMAVCONTROLLER_VR_PAPER_FUZZY_SHARED_REPLACEMENT 1911u

#endif /* FWMAVCONTROLLER_VALUE_REFERENCES_H */
