<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="FWMAVController" guid="{fe19d59f-bb9f-5992-8f9c-668adb1cbb0a}" description="Altitude controller of the four-wing flapping MAV: FCM-based adaptive fuzzy, PID or fixed fuzzy, with attitude hold and mixer" author="fwmav" version="0.1.0" generationTool="fwmav fmi2-export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="FWMAVController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="deg">
      <BaseUnit rad="1" factor="0.017453292519943295"/>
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
    <Unit name="s/m">
      <BaseUnit m="-1" s="1"/>
    </Unit>
  </UnitDefinitions>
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
    <ScalarVariable name="altitude_ref" valueReference="1" description="Altitude reference, used when reference = 0" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 2 -->
    <ScalarVariable name="altitude" valueReference="2" description="Measured altitude, positive up (connect the plant&apos;s altitude)" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 3 -->
    <ScalarVariable name="roll" valueReference="3" description="Measured roll, positive = right wing down" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- Index 4 -->
    <ScalarVariable name="pitch" valueReference="4" description="Measured pitch, positive = nose up" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- Index 5 -->
    <ScalarVariable name="w_bx" valueReference="5" description="Measured body rate about x (roll), FRD body frame" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- Index 6 -->
    <ScalarVariable name="w_by" valueReference="6" description="Measured body rate about y (pitch), FRD body frame" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- Index 7 -->
    <ScalarVariable name="w_bz" valueReference="7" description="Measured body rate about z (yaw), FRD body frame" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- Index 8 -->
    <ScalarVariable name="amp_1" valueReference="100" description="Flapping amplitude command of wing 1 (front-left)" causality="output" variability="continuous" initial="calculated">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- Index 9 -->
    <ScalarVariable name="amp_2" valueReference="101" description="Flapping amplitude command of wing 2 (rear-left)" causality="output" variability="continuous" initial="calculated">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- Index 10 -->
    <ScalarVariable name="amp_3" valueReference="102" description="Flapping amplitude command of wing 3 (front-right)" causality="output" variability="continuous" initial="calculated">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- Index 11 -->
    <ScalarVariable name="amp_4" valueReference="103" description="Flapping amplitude command of wing 4 (rear-right)" causality="output" variability="continuous" initial="calculated">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- Index 12 -->
    <ScalarVariable name="error" valueReference="104" description="e = z_ref - z" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 13 -->
    <ScalarVariable name="error_rate" valueReference="105" description="de/dt as the active law sees it: filtered derivative of the error (PID), reference rate minus the observer climb rate (fuzzy)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- Index 14 -->
    <ScalarVariable name="reference_value" valueReference="106" description="The altitude reference in use" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 15 -->
    <ScalarVariable name="algorithm" valueReference="200" description="0 = FCM-based adaptive fuzzy, 1 = PID, 2 = fixed fuzzy (adaptation off)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
    <!-- Index 16 -->
    <ScalarVariable name="reference" valueReference="201" description="0 = the altitude_ref input; 1 constant; 2 sine; 3 square; 4 10u(t-T); 5 5u(t)+5u(t-T); 6 -5u(t)+10u(t-T)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="6" start="0"/>
    </ScalarVariable>
    <!-- Index 17 -->
    <ScalarVariable name="ref_level" valueReference="300" description="Level of reference 1 (constant)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="10.0"/>
    </ScalarVariable>
    <!-- Index 18 -->
    <ScalarVariable name="ref_amplitude" valueReference="301" description="Amplitude of references 2 (sine) and 3 (square)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="1.0"/>
    </ScalarVariable>
    <!-- Index 19 -->
    <ScalarVariable name="ref_sine_frequency" valueReference="302" description="Frequency of reference 2 (sine)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" start="1.0"/>
    </ScalarVariable>
    <!-- Index 20 -->
    <ScalarVariable name="ref_square_frequency" valueReference="303" description="Frequency of reference 3 (square)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" start="0.1"/>
    </ScalarVariable>
    <!-- Index 21 -->
    <ScalarVariable name="ref_offset" valueReference="304" description="Offset of references 2 (sine) and 3 (square)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 22 -->
    <ScalarVariable name="ref_step_time" valueReference="305" description="Step time T of references 4-6" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="20.0"/>
    </ScalarVariable>
    <!-- Index 23 -->
    <ScalarVariable name="hover_amplitude" valueReference="400" description="Hover-trim feedforward: the collective amplitude that holds the default vehicle at rest" causality="parameter" variability="fixed" initial="exact">
      <Real unit="deg" start="59.93729853309441"/>
    </ScalarVariable>
    <!-- Index 24 -->
    <ScalarVariable name="amplitude_limit" valueReference="401" description="Actuator range [-limit, limit] of every output amplitude (at most 90)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="deg" start="90.0"/>
    </ScalarVariable>
    <!-- Index 25 -->
    <ScalarVariable name="actuator_time_constant" valueReference="402" description="Wing-amplitude lag the fuzzy law&apos;s climb-rate observer assumes (the plant&apos;s actuator_time_constant)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.05"/>
    </ScalarVariable>
    <!-- Index 26 -->
    <ScalarVariable name="pid_kp" valueReference="403" description="PID proportional gain, deg per m of error" causality="parameter" variability="fixed" initial="exact">
      <Real start="42.68788104514949"/>
    </ScalarVariable>
    <!-- Index 27 -->
    <ScalarVariable name="pid_ki" valueReference="404" description="PID integral gain, deg per m.s of error" causality="parameter" variability="fixed" initial="exact">
      <Real start="170.7223378632324"/>
    </ScalarVariable>
    <!-- Index 28 -->
    <ScalarVariable name="pid_kd" valueReference="405" description="PID derivative gain, deg per m/s of error rate" causality="parameter" variability="fixed" initial="exact">
      <Real start="14.478508945728725"/>
    </ScalarVariable>
    <!-- Index 29 -->
    <ScalarVariable name="pid_integral_limit" valueReference="406" description="PID anti-windup: bound on the integral term" causality="parameter" variability="fixed" initial="exact">
      <Real unit="deg" start="3.3634225953131516"/>
    </ScalarVariable>
    <!-- Index 30 -->
    <ScalarVariable name="pid_derivative_time_constant" valueReference="407" description="PID error-rate filter time constant" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.229964710181117"/>
    </ScalarVariable>
    <!-- Index 31 -->
    <ScalarVariable name="fuzzy_closing_gain" valueReference="408" description="Slope of the closing-speed demand f(e) near the target" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="3.0393049704211177"/>
    </ScalarVariable>
    <!-- Index 32 -->
    <ScalarVariable name="fuzzy_braking_fraction" valueReference="409" description="Fraction of the braking authority the demand f(e) plans with" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.999884033203125"/>
    </ScalarVariable>
    <!-- Index 33 -->
    <ScalarVariable name="fuzzy_rate_scale" valueReference="410" description="Fuzzy input scaling of the closing speeds f(e) and de/dt" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s/m" start="0.03468449862418342"/>
    </ScalarVariable>
    <!-- Index 34 -->
    <ScalarVariable name="fuzzy_output_scale" valueReference="411" description="Slope of the initial fuzzy surface per unit of scaled input" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="146.26356707722957"/>
    </ScalarVariable>
    <!-- Index 35 -->
    <ScalarVariable name="fuzzy_consequent_limit" valueReference="412" description="Bound on every rule consequent" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="299.99999999999994"/>
    </ScalarVariable>
    <!-- Index 36 -->
    <ScalarVariable name="fuzzy_width_scale" valueReference="413" description="Multiplier on the FCM-derived MF widths" causality="parameter" variability="fixed" initial="exact">
      <Real start="3.2103212874620004"/>
    </ScalarVariable>
    <!-- Index 37 -->
    <ScalarVariable name="fuzzy_derivative_time_constant" valueReference="414" description="Time constant of the reference-rate filter" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <!-- Index 38 -->
    <ScalarVariable name="fuzzy_observer_bandwidth" valueReference="415" description="Bandwidth of the climb-rate observer" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="13.61077730410844"/>
    </ScalarVariable>
    <!-- Index 39 -->
    <ScalarVariable name="fuzzy_rate_consequent" valueReference="416" description="Consequent learning rate, (m/s2) per (m/s) per s" causality="parameter" variability="fixed" initial="exact">
      <Real start="13.136079979284368"/>
    </ScalarVariable>
    <!-- Index 40 -->
    <ScalarVariable name="fuzzy_rate_centre" valueReference="417" description="MF centre learning rate" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.31527626575157797"/>
    </ScalarVariable>
    <!-- Index 41 -->
    <ScalarVariable name="fuzzy_rate_width" valueReference="418" description="MF width learning rate" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.24506871411722003"/>
    </ScalarVariable>
    <!-- Index 42 -->
    <ScalarVariable name="fuzzy_rate_bias" valueReference="419" description="Learning rate of the shared output offset, (m/s2) per (m/s) per s" causality="parameter" variability="fixed" initial="exact">
      <Real start="15.418632673210041"/>
    </ScalarVariable>
    <!-- Index 43 -->
    <ScalarVariable name="fuzzy_bias_limit" valueReference="420" description="Bound on the learned output offset" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="4.718800307545699"/>
    </ScalarVariable>
    <!-- Index 44 -->
    <ScalarVariable name="fuzzy_teach_limit" valueReference="421" description="Width of the zone around the sliding surface: the law learns only while the sliding error is below this, the far-field term acts beyond it, and a reference moving this fast turns both off" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="4.182033065000957"/>
    </ScalarVariable>
    <!-- Index 45 -->
    <ScalarVariable name="fuzzy_leakage" valueReference="422" description="Leakage of the learned parameters toward the initial rule base" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0.0001"/>
    </ScalarVariable>
    <!-- Index 46 -->
    <ScalarVariable name="fuzzy_far_gain" valueReference="423" description="Extra loop gain on the sliding error&apos;s excess over fuzzy_teach_limit, as a multiple of fuzzy_output_scale * fuzzy_rate_scale, faded out as the reference rate approaches fuzzy_teach_limit" causality="parameter" variability="fixed" initial="exact">
      <Real start="5.1611328125"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
