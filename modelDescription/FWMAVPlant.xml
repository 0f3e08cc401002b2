<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="FWMAVPlant" guid="{e1edb977-9081-5cf8-bd8c-c463d5474c03}" description="Four-wing flapping-wing micro air vehicle: quasi-steady blade-element aerodynamics on a 6-DOF rigid body" author="fwmav" version="0.1.0" generationTool="fwmav fmi2-export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="FWMAVPlant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="deg">
      <BaseUnit rad="1" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="fmu_plant.ModelKind" description="What simulates the vehicle">
      <Enumeration>
        <Item name="physics" value="0" description="the physics simulator"/>
        <Item name="identified" value="1" description="the identified Takagi-Sugeno fuzzy model"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="mav_physics.AeroMode" description="How the wingbeat enters the force model">
      <Enumeration>
        <Item name="instantaneous" value="0" description="instantaneous: the wingbeat resolved by internal sub-steps"/>
        <Item name="cycle_averaged" value="1" description="cycle-averaged: the exact wingbeat mean of the same forces"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="mav_physics.CoefficientSet" description="Quasi-steady lift and drag coefficient fits">
      <Enumeration>
        <Item name="wang_2004" value="0" description="Wang, Birch &amp; Dickinson (2004): C_L = 1.2 sin 2a"/>
        <Item name="dickinson_1999" value="1" description="Dickinson, Lehmann &amp; Sane (1999)"/>
        <Item name="robobee" value="2" description="RoboBee fit (Wood group): C_L = 1.8 sin 2a"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Model events: clamped inputs, mode changes, learned-parameter reports"/>
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi2Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal"/>
    <Category name="logCalls" description="Every FMI function call with its arguments"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="40.0" stepSize="0.01"/>
  <ModelVariables>
    <!-- Index 1 -->
    <ScalarVariable name="amp_1" valueReference="1" description="Flapping amplitude (peak-to-peak) of wing 1 (front-left); negative reverses the stroke phase and the lift; clamped to [-90, 90]; starts at the hover trim" causality="input" variability="continuous">
      <Real unit="deg" min="-90.0" max="90.0" start="59.93729853309441"/>
    </ScalarVariable>
    <!-- Index 2 -->
    <ScalarVariable name="amp_2" valueReference="2" description="Flapping amplitude (peak-to-peak) of wing 2 (rear-left); negative reverses the stroke phase and the lift; clamped to [-90, 90]; starts at the hover trim" causality="input" variability="continuous">
      <Real unit="deg" min="-90.0" max="90.0" start="59.93729853309441"/>
    </ScalarVariable>
    <!-- Index 3 -->
    <ScalarVariable name="amp_3" valueReference="3" description="Flapping amplitude (peak-to-peak) of wing 3 (front-right); negative reverses the stroke phase and the lift; clamped to [-90, 90]; starts at the hover trim" causality="input" variability="continuous">
      <Real unit="deg" min="-90.0" max="90.0" start="59.93729853309441"/>
    </ScalarVariable>
    <!-- Index 4 -->
    <ScalarVariable name="amp_4" valueReference="4" description="Flapping amplitude (peak-to-peak) of wing 4 (rear-right); negative reverses the stroke phase and the lift; clamped to [-90, 90]; starts at the hover trim" causality="input" variability="continuous">
      <Real unit="deg" min="-90.0" max="90.0" start="59.93729853309441"/>
    </ScalarVariable>
    <!-- Index 5 -->
    <ScalarVariable name="wind_x" valueReference="5" description="Wind velocity, world frame (NED) x component" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- Index 6 -->
    <ScalarVariable name="wind_y" valueReference="6" description="Wind velocity, world frame (NED) y component" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- Index 7 -->
    <ScalarVariable name="wind_z" valueReference="7" description="Wind velocity, world frame (NED) z component" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- Index 8 -->
    <ScalarVariable name="payload" valueReference="8" description="Extra payload mass at the centre of gravity; may change during a run" causality="input" variability="continuous">
      <Real unit="kg" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 9 -->
    <ScalarVariable name="v_bx" valueReference="100" description="Body-frame velocity, x forward (FRD body axes)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- Index 10 -->
    <ScalarVariable name="v_by" valueReference="101" description="Body-frame velocity, y right" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- Index 11 -->
    <ScalarVariable name="v_bz" valueReference="102" description="Body-frame velocity, z down" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- Index 12 -->
    <ScalarVariable name="w_bx" valueReference="103" description="Body roll rate (about x forward)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- Index 13 -->
    <ScalarVariable name="w_by" valueReference="104" description="Body pitch rate (about y right)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- Index 14 -->
    <ScalarVariable name="w_bz" valueReference="105" description="Body yaw rate (about z down)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- Index 15 -->
    <ScalarVariable name="altitude" valueReference="106" description="Altitude above the world origin, positive up" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 16 -->
    <ScalarVariable name="x" valueReference="107" description="World position north" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 17 -->
    <ScalarVariable name="y" valueReference="108" description="World position east" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 18 -->
    <ScalarVariable name="roll" valueReference="109" description="Roll angle (ZYX Euler), positive = right wing down" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- Index 19 -->
    <ScalarVariable name="pitch" valueReference="110" description="Pitch angle (ZYX Euler), positive = nose up" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- Index 20 -->
    <ScalarVariable name="yaw" valueReference="111" description="Yaw angle (ZYX Euler), positive = nose right" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- Index 21 -->
    <ScalarVariable name="model" valueReference="200" description="The physics, or the identified model (on which mass, lift_scale, flap_frequency, actuator_time_constant and payload act through the lift-to-weight ratio at its amplitude inputs, and wind does not act)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="fmu_plant.ModelKind" start="0"/>
    </ScalarVariable>
    <!-- Index 22 -->
    <ScalarVariable name="model_file" valueReference="250" description="model = 1: path of an identified-plant JSON file (from `fwmav identify`); empty = the model shipped in resources/identified_model.json" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <!-- Index 23 -->
    <ScalarVariable name="aero" valueReference="201" description="The force model of the physics (model = physics)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="mav_physics.AeroMode" start="1"/>
    </ScalarVariable>
    <!-- Index 24 -->
    <ScalarVariable name="mass" valueReference="300" description="Vehicle mass without payload" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.0001" max="10.0" start="0.04"/>
    </ScalarVariable>
    <!-- Index 25 -->
    <ScalarVariable name="inertia_xx" valueReference="301" description="Roll moment of inertia (body x)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="1e-9" max="1.0" start="3.82e-5"/>
    </ScalarVariable>
    <!-- Index 26 -->
    <ScalarVariable name="inertia_yy" valueReference="302" description="Pitch moment of inertia (body y)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="1e-9" max="1.0" start="5.05e-5"/>
    </ScalarVariable>
    <!-- Index 27 -->
    <ScalarVariable name="inertia_zz" valueReference="303" description="Yaw moment of inertia (body z)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="1e-9" max="1.0" start="8.69e-5"/>
    </ScalarVariable>
    <!-- Index 28 -->
    <ScalarVariable name="gravity" valueReference="304" description="Gravitational acceleration" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" max="30.0" start="9.80665"/>
    </ScalarVariable>
    <!-- Index 29 -->
    <ScalarVariable name="air_density" valueReference="305" description="Air density" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" min="0.0" max="5.0" start="1.225"/>
    </ScalarVariable>
    <!-- Index 30 -->
    <ScalarVariable name="wing_length" valueReference="306" description="Wing length R (root to tip)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" max="2.0" start="0.15"/>
    </ScalarVariable>
    <!-- Index 31 -->
    <ScalarVariable name="wing_chord" valueReference="307" description="Mean wing chord (area S = R c)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0001" max="1.0" start="0.05"/>
    </ScalarVariable>
    <!-- Index 32 -->
    <ScalarVariable name="r1_hat" valueReference="308" description="Non-dimensional first moment of wing area r1" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.05" max="1.0" start="0.49"/>
    </ScalarVariable>
    <!-- Index 33 -->
    <ScalarVariable name="r2_hat" valueReference="309" description="Non-dimensional second moment radius of wing area r2" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.05" max="1.0" start="0.55"/>
    </ScalarVariable>
    <!-- Index 34 -->
    <ScalarVariable name="flap_frequency" valueReference="310" description="Wingbeat frequency f" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.1" max="500.0" start="22.0"/>
    </ScalarVariable>
    <!-- Index 35 -->
    <ScalarVariable name="flap_omega_factor" valueReference="311" description="k in phi = (Phi/2) cos(k pi f t); 2 gives omega = 2 pi f" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.1" max="10.0" start="2.0"/>
    </ScalarVariable>
    <!-- Index 36 -->
    <ScalarVariable name="alpha_mean" valueReference="312" description="Mean angle of attack alpha_ma" causality="parameter" variability="fixed" initial="exact">
      <Real unit="deg" min="0.0" max="90.0" start="45.0"/>
    </ScalarVariable>
    <!-- Index 37 -->
    <ScalarVariable name="alpha_amplitude" valueReference="313" description="Pitching oscillation amplitude alpha_0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="deg" min="0.0" max="90.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 38 -->
    <ScalarVariable name="alpha_phase" valueReference="314" description="Pitching phase psi relative to flapping" causality="parameter" variability="fixed" initial="exact">
      <Real unit="deg" min="-360.0" max="360.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 39 -->
    <ScalarVariable name="stroke_plane_inclination" valueReference="315" description="Stroke-plane inclination (nose-down tilt), 0 = horizontal" causality="parameter" variability="fixed" initial="exact">
      <Real unit="deg" min="-90.0" max="90.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 40 -->
    <ScalarVariable name="aero_coefficients" valueReference="316" description="Lift and drag coefficient fit" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="mav_physics.CoefficientSet" start="0"/>
    </ScalarVariable>
    <!-- Index 41 -->
    <ScalarVariable name="cop_x_front" valueReference="317" description="Body-x position of front wings&apos; centre of pressure" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1.0" max="1.0" start="0.04"/>
    </ScalarVariable>
    <!-- Index 42 -->
    <ScalarVariable name="cop_x_rear" valueReference="318" description="Body-x position of rear wings&apos; centre of pressure" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1.0" max="1.0" start="-0.04"/>
    </ScalarVariable>
    <!-- Index 43 -->
    <ScalarVariable name="cop_y" valueReference="319" description="Lateral distance of each wing&apos;s centre of pressure" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" max="2.0" start="0.11"/>
    </ScalarVariable>
    <!-- Index 44 -->
    <ScalarVariable name="cop_z" valueReference="320" description="Body-z position of the wings&apos; centre of pressure (negative = above CG)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 45 -->
    <ScalarVariable name="body_drag_x" valueReference="321" description="Linear body drag coefficient along body x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0.0" max="10.0" start="0.0006"/>
    </ScalarVariable>
    <!-- Index 46 -->
    <ScalarVariable name="body_drag_y" valueReference="322" description="Linear body drag coefficient along body y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0.0" max="10.0" start="0.007"/>
    </ScalarVariable>
    <!-- Index 47 -->
    <ScalarVariable name="body_drag_z" valueReference="323" description="Linear body drag coefficient along body z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0.0" max="10.0" start="0.007"/>
    </ScalarVariable>
    <!-- Index 48 -->
    <ScalarVariable name="rot_drag_x" valueReference="324" description="Linear rotational drag about body x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" max="1.0" start="2e-7"/>
    </ScalarVariable>
    <!-- Index 49 -->
    <ScalarVariable name="rot_drag_y" valueReference="325" description="Linear rotational drag about body y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" max="1.0" start="2e-6"/>
    </ScalarVariable>
    <!-- Index 50 -->
    <ScalarVariable name="rot_drag_z" valueReference="326" description="Linear rotational drag about body z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" max="1.0" start="2e-6"/>
    </ScalarVariable>
    <!-- Index 51 -->
    <ScalarVariable name="actuator_time_constant" valueReference="327" description="First-order actuator lag on each amplitude (0 = none)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="10.0" start="0.05"/>
    </ScalarVariable>
    <!-- Index 52 -->
    <ScalarVariable name="altitude_0" valueReference="328" description="Initial altitude (positive up)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 53 -->
    <ScalarVariable name="x_0" valueReference="329" description="Initial north position" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 54 -->
    <ScalarVariable name="y_0" valueReference="330" description="Initial east position" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 55 -->
    <ScalarVariable name="yaw_0" valueReference="331" description="Initial heading" causality="parameter" variability="fixed" initial="exact">
      <Real unit="deg" min="-360.0" max="360.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 56 -->
    <ScalarVariable name="amplitude_0" valueReference="332" description="Initial amplitude state of all four actuators" causality="parameter" variability="fixed" initial="exact">
      <Real unit="deg" min="-90.0" max="90.0" start="59.93729853309441"/>
    </ScalarVariable>
    <!-- Index 57 -->
    <ScalarVariable name="ground_contact" valueReference="333" description="Ground contact: an inelastic ground at ground_altitude (off: free flight below it)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- Index 58 -->
    <ScalarVariable name="ground_altitude" valueReference="334" description="Ground altitude when ground contact is on" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 59 -->
    <ScalarVariable name="h_max_instantaneous" valueReference="335" description="Largest internal step, instantaneous mode" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-6" max="0.01" start="0.0005"/>
    </ScalarVariable>
    <!-- Index 60 -->
    <ScalarVariable name="h_max_cycle_averaged" valueReference="336" description="Largest internal step, cycle-averaged mode" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-6" max="0.1" start="0.0025"/>
    </ScalarVariable>
    <!-- Index 61 -->
    <ScalarVariable name="lift_scale" valueReference="337" description="Multiplier on the lift coefficient of the selected fit (1 = the fit)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.01" max="10.0" start="1.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
