/* Value references of FWMAVPlant.fmu, generated from its variable table by fwmav. Do not edit. */
#ifndef FWMAVPLANT_VALUE_REFERENCES_H
#define FWMAVPLANT_VALUE_REFERENCES_H

#define FWMAVPLANT_GUID "{e1edb977-9081-5cf8-bd8c-c463d5474c03}"

/* Real input [deg]: Flapping amplitude (peak-to-peak) of wing 1 (front-left); negative reverses the stroke phase and the lift; clamped to [-90, 90]; starts at the hover trim */
#define FWMAVPLANT_VR_AMP_1 1u
/* Real input [deg]: Flapping amplitude (peak-to-peak) of wing 2 (rear-left); negative reverses the stroke phase and the lift; clamped to [-90, 90]; starts at the hover trim */
#define FWMAVPLANT_VR_AMP_2 2u
/* Real input [deg]: Flapping amplitude (peak-to-peak) of wing 3 (front-right); negative reverses the stroke phase and the lift; clamped to [-90, 90]; starts at the hover trim */
#define FWMAVPLANT_VR_AMP_3 3u
/* Real input [deg]: Flapping amplitude (peak-to-peak) of wing 4 (rear-right); negative reverses the stroke phase and the lift; clamped to [-90, 90]; starts at the hover trim */
#define FWMAVPLANT_VR_AMP_4 4u
/* Real input [m/s]: Wind velocity, world frame (NED) x component */
#define FWMAVPLANT_VR_WIND_X 5u
/* Real input [m/s]: Wind velocity, world frame (NED) y component */
#define FWMAVPLANT_VR_WIND_Y 6u
/* Real input [m/s]: Wind velocity, world frame (NED) z component */
#define FWMAVPLANT_VR_WIND_Z 7u
/* Real input [kg]: Extra payload mass at the centre of gravity; may change during a run */
#define FWMAVPLANT_VR_PAYLOAD 8u
/* Real output [m/s]: Body-frame velocity, x forward (FRD body axes) */
#define FWMAVPLANT_VR_V_BX 100u
/* Real output [m/s]: Body-frame velocity, y right */
#define FWMAVPLANT_VR_V_BY 101u
/* Real output [m/s]: Body-frame velocity, z down */
#define FWMAVPLANT_VR_V_BZ 102u
/* Real output [rad/s]: Body roll rate (about x forward) */
#define FWMAVPLANT_VR_W_BX 103u
/* Real output [rad/s]: Body pitch rate (about y right) */
#define FWMAVPLANT_VR_W_BY 104u
/* Real output [rad/s]: Body yaw rate (about z down) */
#define FWMAVPLANT_VR_W_BZ 105u
/* Real output [m]: Altitude above the world origin, positive up */
#define FWMAVPLANT_VR_ALTITUDE 106u
/* Real output [m]: World position north */
#define FWMAVPLANT_VR_X 107u
/* Real output [m]: World position east */
#define FWMAVPLANT_VR_Y 108u
/* Real output [rad]: Roll angle (ZYX Euler), positive = right wing down */
#define FWMAVPLANT_VR_ROLL 109u
/* Real output [rad]: Pitch angle (ZYX Euler), positive = nose up */
#define FWMAVPLANT_VR_PITCH 110u
/* Real output [rad]: Yaw angle (ZYX Euler), positive = nose right */
#define FWMAVPLANT_VR_YAW 111u
/* Enumeration parameter: The physics, or the identified model (on which mass, lift_scale, flap_frequency, actuator_time_constant and payload act through the lift-to-weight ratio at its amplitude inputs, and wind does not act) */
#define FWMAVPLANT_VR_MODEL 200u
#define FWMAVPLANT_MODEL_PHYSICS 0
#define FWMAVPLANT_MODEL_IDENTIFIED 1
/* String parameter: model = 1: path of an identified-plant JSON file (from `fwmav identify`); empty = the model shipped in resources/identified_model.json */
#define FWMAVPLANT_VR_MODEL_FILE 250u
/* Enumeration parameter: The force model of the physics (model = physics) */
#define FWMAVPLANT_VR_AERO 201u
#define FWMAVPLANT_AERO_INSTANTANEOUS 0
#define FWMAVPLANT_AERO_CYCLE_AVERAGED 1
/* Real parameter [kg]: Vehicle mass without payload */
#define FWMAVPLANT_VR_MASS 300u
/* Real parameter [kg.m2]: Roll moment of inertia (body x) */
#define FWMAVPLANT_VR_INERTIA_XX 301u
/* Real parameter [kg.m2]: Pitch moment of inertia (body y) */
#define FWMAVPLANT_VR_INERTIA_YY 302u
/* Real parameter [kg.m2]: Yaw moment of inertia (body z) */
#define FWMAVPLANT_VR_INERTIA_ZZ 303u
/* Real parameter [m/s2]: Gravitational acceleration */
#define FWMAVPLANT_VR_GRAVITY 304u
/* Real parameter [kg/m3]: Air density */
#define FWMAVPLANT_VR_AIR_DENSITY 305u
/* Real parameter [m]: Wing length R (root to tip) */
#define FWMAVPLANT_VR_WING_LENGTH 306u
/* Real parameter [m]: Mean wing chord (area S = R c) */
#define FWMAVPLANT_VR_WING_CHORD 307u
/* Real parameter: Non-dimensional first moment of wing area r1 */
#define FWMAVPLANT_VR_R1_HAT 308u
/* Real parameter: Non-dimensional second moment radius of wing area r2 */
#define FWMAVPLANT_VR_R2_HAT 309u
/* Real parameter [Hz]: Wingbeat frequency f */
#define FWMAVPLANT_VR_FLAP_FREQUENCY 310u
/* Real parameter: k in phi = (Phi/2) cos(k pi f t); 2 gives omega = 2 pi f */
#define FWMAVPLANT_VR_FLAP_OMEGA_FACTOR 311u
/* Real parameter [deg]: Mean angle of attack alpha_ma */
#define FWMAVPLANT_VR_ALPHA_MEAN 312u
/* Real parameter [deg]: Pitching oscillation amplitude alpha_0 */
#define FWMAVPLANT_VR_ALPHA_AMPLITUDE 313u
/* Real parameter [deg]: Pitching phase psi relative to flapping */
#define FWMAVPLANT_VR_ALPHA_PHASE 314u
/* Real parameter [deg]: Stroke-plane inclination (nose-down tilt), 0 = horizontal */
#define FWMAVPLANT_VR_STROKE_PLANE_INCLINATION 315u
/* Enumeration parameter: Lift and drag coefficient fit */
#define FWMAVPLANT_VR_AERO_COEFFICIENTS 316u
#define FWMAVPLANT_AERO_COEFFICIENTS_WANG_2004 0
#define FWMAVPLANT_AERO_COEFFICIENTS_DICKINSON_1999 1
#define FWMAVPLANT_AERO_COEFFICIENTS_ROBOBEE 2
/* Real parameter [m]: Body-x position of front wings' centre of pressure */
#define FWMAVPLANT_VR_COP_X_FRONT 317u
/* Real parameter [m]: Body-x position of rear wings' centre of pressure */
#define FWMAVPLANT_VR_COP_X_REAR 318u
/* Real parameter [m]: Lateral distance of each wing's centre of pressure */
#define FWMAVPLANT_VR_COP_Y 319u
/* Real parameter [m]: Body-z position of the wings' centre of pressure (negative = above CG) */
#define FWMAVPLANT_VR_COP_Z 320u
/* Real parameter [N.s/m]: Linear body drag coefficient along body x */
#define FWMAVPLANT_VR_BODY_DRAG_X 321u
/* Real parameter [N.s/m]: Linear body drag coefficient along body y */
#define FWMAVPLANT_VR_BODY_DRAG_Y 322u
/* Real parameter [N.s/m]: Linear body drag coefficient along body z */
#define FWMAVPLANT_VR_BODY_DRAG_Z 323u
/* Real parameter [N.m.s/rad]: Linear rotational drag about body x */
#define FWMAVPLANT_VR_ROT_DRAG_X 324u
/* Real parameter [N.m.s/rad]: Linear rotational drag about body y */
#define FWMAVPLANT_VR_ROT_DRAG_Y 325u
/* Real parameter [N.m.s/rad]: Linear rotational drag about body z */
#define FWMAVPLANT_VR_ROT_DRAG_Z 326u
/* Real parameter [s]: First-order actuator lag on each amplitude (0 = none) */
#define FWMAVPLANT_VR_ACTUATOR_TIME_CONSTANT 327u
/* Real parameter [m]: Initial altitude (positive up) */
#define FWMAVPLANT_VR_ALTITUDE_0 328u
/* Real parameter [m]: Initial north position */
#define FWMAVPLANT_VR_X_0 329u
/* Real parameter [m]: Initial east position */
#define FWMAVPLANT_VR_Y_0 330u
/* Real parameter [deg]: Initial heading */
#define FWMAVPLANT_VR_YAW_0 331u
/* Real parameter [deg]: Initial amplitude state of all four actuators */
#define FWMAVPLANT_VR_AMPLITUDE_0 332u
/* Boolean parameter: Ground contact: an inelastic ground at ground_altitude (off: free flight below it) */
#define FWMAVPLANT_VR_GROUND_CONTACT 333u
/* Real parameter [m]: Ground altitude when ground contact is on */
#define FWMAVPLANT_VR_GROUND_ALTITUDE 334u
/* Real parameter [s]: Largest internal step, instantaneous mode */
#define FWMAVPLANT_VR_H_MAX_INSTANTANEOUS 335u
/* Real parameter [s]: Largest internal step, cycle-averaged mode */
#define FWMAVPLANT_VR_H_MAX_CYCLE_AVERAGED 336u
/* Real parameter: Multiplier on the lift coefficient of the selected fit (1 = the fit) */
#define FWMAVPLANT_VR_LIFT_SCALE 337u

#endif /* FWMAVPLANT_VALUE_REFERENCES_H */
