<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="FWMAVController" guid="{3b231e45-525c-5eb8-bf10-a789a3fe6189}" description="Altitude controller of the four-wing flapping MAV: FCM-based adaptive fuzzy, PID, fixed fuzzy, ADRC or the paper&apos;s fuzzy law, on plain or shared plumbing, with attitude hold and mixer" author="fwmav" version="0.1.0" generationTool="fwmav fmi2-export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="FWMAVController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1/m">
      <BaseUnit m="-1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
    </Unit>
    <Unit name="1/s3">
      <BaseUnit s="-3"/>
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
  <TypeDefinitions>
    <SimpleType name="mav_control.Law" description="The altitude laws">
      <Enumeration>
        <Item name="adaptive_fuzzy" value="0" description="adaptive fuzzy"/>
        <Item name="pid" value="1" description="PID"/>
        <Item name="fixed_fuzzy" value="2" description="fixed fuzzy"/>
        <Item name="adrc" value="3" description="ADRC"/>
        <Item name="paper_fuzzy" value="4" description="paper fuzzy"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="mav_control.Plumbing" description="The stages around a law">
      <Enumeration>
        <Item name="plain" value="0" description="plain"/>
        <Item name="shared" value="1" description="shared"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="mav_control.ReferenceChoice" description="The altitude reference: the input or a shape of the paper&apos;s six">
      <Enumeration>
        <Item name="input" value="0" description="the altitude_ref input"/>
        <Item name="constant" value="1" description="constant: ref_level"/>
        <Item name="sine" value="2" description="sine: ref_offset + ref_amplitude sin(2 pi ref_sine_frequency t)"/>
        <Item name="square" value="3" description="square: ref_offset + ref_amplitude, then - ref_amplitude, at ref_square_frequency"/>
        <Item name="step" value="4" description="10u(t-T): 0 m, then 10 m from T = ref_step_time"/>
        <Item name="staircase" value="5" description="5u(t)+5u(t-T): 5 m, then 10 m from T = ref_step_time"/>
        <Item name="crossing" value="6" description="-5u(t)+10u(t-T): -5 m, then 5 m from T = ref_step_time"/>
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
    <ScalarVariable name="error" valueReference="104" description="e = z_ref - z at the start of the step, what the law acted on" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 13 -->
    <ScalarVariable name="error_rate" valueReference="105" description="de/dt from the plumbing&apos;s measurement stage: a filtered derivative of the error (plain), the reference rate minus the observer&apos;s climb rate (shared)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- Index 14 -->
    <ScalarVariable name="reference_value" valueReference="106" description="The altitude reference at the end of the step (r(t + h)), the time the plant&apos;s altitude after the same step refers to; after initialization r(t_start), at fmi2SetupExperiment&apos;s startTime. With reference = input: the altitude_ref input the step held" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 15 -->
    <ScalarVariable name="law" valueReference="200" description="The altitude law; its gains are the parameters &lt;law&gt;.&lt;plumbing&gt;.*" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="mav_control.Law" start="0"/>
    </ScalarVariable>
    <!-- Index 16 -->
    <ScalarVariable name="plumbing" valueReference="202" description="The stages around the law (plain: e and a filtered de/dt in, a collective linear in degrees out; shared: climb-rate observer, braking-curve demand, lift-law inversion, learned offset)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="mav_control.Plumbing" start="1"/>
    </ScalarVariable>
    <!-- Index 17 -->
    <ScalarVariable name="coupling_delay" valueReference="203" description="The master applies a command one communication step after the step that computed it (Jacobi coupling, as FMPy&apos;s SSP simulation, libcosim and fwmav do); the observers model that delay" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- Index 18 -->
    <ScalarVariable name="reference" valueReference="201" description="The altitude reference the controller follows" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="mav_control.ReferenceChoice" start="0"/>
    </ScalarVariable>
    <!-- Index 19 -->
    <ScalarVariable name="ref_level" valueReference="300" description="Level of the constant reference" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="10.0"/>
    </ScalarVariable>
    <!-- Index 20 -->
    <ScalarVariable name="ref_amplitude" valueReference="301" description="Amplitude of the sine and square references" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="1.0"/>
    </ScalarVariable>
    <!-- Index 21 -->
    <ScalarVariable name="ref_sine_frequency" valueReference="302" description="Frequency of the sine reference" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.0" max="50.0" start="1.0"/>
    </ScalarVariable>
    <!-- Index 22 -->
    <ScalarVariable name="ref_square_frequency" valueReference="303" description="Frequency of the square reference" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.0" max="50.0" start="0.1"/>
    </ScalarVariable>
    <!-- Index 23 -->
    <ScalarVariable name="ref_offset" valueReference="304" description="Offset of the sine and square references" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 24 -->
    <ScalarVariable name="ref_step_time" valueReference="305" description="Step time T of the step, staircase and crossing references" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="20.0"/>
    </ScalarVariable>
    <!-- Index 25 -->
    <ScalarVariable name="hover_amplitude" valueReference="400" description="Hover-trim feedforward: the collective amplitude that holds the vehicle at rest" causality="parameter" variability="fixed" initial="exact">
      <Real unit="deg" min="0.0" max="90.0" start="59.93729853309441"/>
    </ScalarVariable>
    <!-- Index 26 -->
    <ScalarVariable name="amplitude_limit" valueReference="401" description="Actuator range [-limit, limit] of every output amplitude" causality="parameter" variability="fixed" initial="exact">
      <Real unit="deg" min="0.0" max="90.0" start="90.0"/>
    </ScalarVariable>
    <!-- Index 27 -->
    <ScalarVariable name="actuator_time_constant" valueReference="402" description="Wing-amplitude lag the observers assume (the plant&apos;s actuator_time_constant)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="10.0" start="0.05"/>
    </ScalarVariable>
    <!-- Index 28 -->
    <ScalarVariable name="adaptive_fuzzy.plain.rate_filter_tau" valueReference="1000" description="Filtered-derivative measurement: time constant of the error-rate filter (adaptive fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="10.0" start="0.21908523078606504"/>
    </ScalarVariable>
    <!-- Index 29 -->
    <ScalarVariable name="adaptive_fuzzy.plain.closing_gain" valueReference="1001" description="Closing gain lambda: slope of the closing-speed demand near the target (adaptive fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" max="1000.0" start="1.8791334871528083"/>
    </ScalarVariable>
    <!-- Index 30 -->
    <ScalarVariable name="adaptive_fuzzy.plain.rate_scale" valueReference="1002" description="Input scaling of the closing speeds lambda e_s and de/dt (adaptive fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s/m" min="0.0" max="1000.0" start="0.2629085487683875"/>
    </ScalarVariable>
    <!-- Index 31 -->
    <ScalarVariable name="adaptive_fuzzy.plain.output_scale" valueReference="1003" description="Slope of the initial surface per unit of scaled input (adaptive fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" max="10000.0" start="11.480876062518828"/>
    </ScalarVariable>
    <!-- Index 32 -->
    <ScalarVariable name="adaptive_fuzzy.plain.width_scale" valueReference="1004" description="Multiplier on the FCM-derived set widths (adaptive fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="100.0" start="1.0151144012355198"/>
    </ScalarVariable>
    <!-- Index 33 -->
    <ScalarVariable name="adaptive_fuzzy.plain.consequent_limit" valueReference="1005" description="Bound on every rule consequent (adaptive fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" max="10000.0" start="190.47673417096655"/>
    </ScalarVariable>
    <!-- Index 34 -->
    <ScalarVariable name="adaptive_fuzzy.plain.teach_limit" valueReference="1006" description="Half-width of the zone around the sliding surface where the rules act and learn (adaptive fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.0" max="100.0" start="3.8549348552125537"/>
    </ScalarVariable>
    <!-- Index 35 -->
    <ScalarVariable name="adaptive_fuzzy.plain.far_gain" valueReference="1007" description="Extra loop gain beyond the zone, as a multiple of output_scale * rate_scale (adaptive fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="1000.0" start="10.397251143930742"/>
    </ScalarVariable>
    <!-- Index 36 -->
    <ScalarVariable name="adaptive_fuzzy.plain.rate_consequent" valueReference="1008" description="Consequent learning rate on the sliding error (adaptive fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" max="1000000.0" start="0.005672014972560259"/>
    </ScalarVariable>
    <!-- Index 37 -->
    <ScalarVariable name="adaptive_fuzzy.plain.rate_centre" valueReference="1009" description="Set-centre learning rate (adaptive fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/m" min="0.0" max="1000.0" start="0.02098954820235527"/>
    </ScalarVariable>
    <!-- Index 38 -->
    <ScalarVariable name="adaptive_fuzzy.plain.rate_width" valueReference="1010" description="Set-width learning rate (adaptive fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/m" min="0.0" max="1000.0" start="0.3023368541535476"/>
    </ScalarVariable>
    <!-- Index 39 -->
    <ScalarVariable name="pid.plain.rate_filter_tau" valueReference="1100" description="Filtered-derivative measurement: time constant of the error-rate filter (PID on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="10.0" start="0.12494446794662142"/>
    </ScalarVariable>
    <!-- Index 40 -->
    <ScalarVariable name="pid.plain.kp" valueReference="1101" description="PID proportional gain, (m/s2) of command per m of error (PID on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" max="10000.0" start="13.123092305643157"/>
    </ScalarVariable>
    <!-- Index 41 -->
    <ScalarVariable name="pid.plain.ki" valueReference="1102" description="PID integral gain, (m/s2) per m.s of error (PID on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s3" min="0.0" max="100000.0" start="0.05000000000000001"/>
    </ScalarVariable>
    <!-- Index 42 -->
    <ScalarVariable name="pid.plain.kd" valueReference="1103" description="PID derivative gain, (m/s2) per m/s of error rate (PID on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" max="1000.0" start="2.902237000320359"/>
    </ScalarVariable>
    <!-- Index 43 -->
    <ScalarVariable name="pid.plain.integral_limit" valueReference="1104" description="PID anti-windup: bound on the integral term (PID on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" max="100.0" start="0.38767314122818747"/>
    </ScalarVariable>
    <!-- Index 44 -->
    <ScalarVariable name="fixed_fuzzy.plain.rate_filter_tau" valueReference="1200" description="Filtered-derivative measurement: time constant of the error-rate filter (fixed fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="10.0" start="0.10974820030662258"/>
    </ScalarVariable>
    <!-- Index 45 -->
    <ScalarVariable name="fixed_fuzzy.plain.closing_gain" valueReference="1201" description="Closing gain lambda: slope of the closing-speed demand near the target (fixed fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" max="1000.0" start="3.6710506162641185"/>
    </ScalarVariable>
    <!-- Index 46 -->
    <ScalarVariable name="fixed_fuzzy.plain.rate_scale" valueReference="1202" description="Input scaling of the closing speeds lambda e_s and de/dt (fixed fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s/m" min="0.0" max="1000.0" start="0.07515945531328377"/>
    </ScalarVariable>
    <!-- Index 47 -->
    <ScalarVariable name="fixed_fuzzy.plain.output_scale" valueReference="1203" description="Slope of the initial surface per unit of scaled input (fixed fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" max="10000.0" start="48.738451842000735"/>
    </ScalarVariable>
    <!-- Index 48 -->
    <ScalarVariable name="fixed_fuzzy.plain.width_scale" valueReference="1204" description="Multiplier on the FCM-derived set widths (fixed fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="100.0" start="2.478113100528037"/>
    </ScalarVariable>
    <!-- Index 49 -->
    <ScalarVariable name="fixed_fuzzy.plain.consequent_limit" valueReference="1205" description="Bound on every rule consequent (fixed fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" max="10000.0" start="45.21781124763012"/>
    </ScalarVariable>
    <!-- Index 50 -->
    <ScalarVariable name="fixed_fuzzy.plain.teach_limit" valueReference="1206" description="Half-width of the zone around the sliding surface where the rules act and learn (fixed fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.0" max="100.0" start="1.6097492531302775"/>
    </ScalarVariable>
    <!-- Index 51 -->
    <ScalarVariable name="fixed_fuzzy.plain.far_gain" valueReference="1207" description="Extra loop gain beyond the zone, as a multiple of output_scale * rate_scale (fixed fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="1000.0" start="1.7228038982247806"/>
    </ScalarVariable>
    <!-- Index 52 -->
    <ScalarVariable name="adrc.plain.controller_bandwidth" valueReference="1300" description="ADRC controller bandwidth w_c: both closed-loop poles at -w_c (ADRC on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" max="1000.0" start="6.024690173095578"/>
    </ScalarVariable>
    <!-- Index 53 -->
    <ScalarVariable name="adrc.plain.observer_bandwidth" valueReference="1301" description="ADRC extended state observer bandwidth w_o: all three observer poles at -w_o (ADRC on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" max="1000.0" start="10.533851144787628"/>
    </ScalarVariable>
    <!-- Index 54 -->
    <ScalarVariable name="adrc.plain.b0" valueReference="1302" description="ADRC assumed gain from the command to the vertical acceleration (ADRC on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="100.0" start="2.0661844853155835"/>
    </ScalarVariable>
    <!-- Index 55 -->
    <ScalarVariable name="paper_fuzzy.plain.rate_filter_tau" valueReference="1400" description="Filtered-derivative measurement: time constant of the error-rate filter (paper fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="10.0" start="0.11207244064009676"/>
    </ScalarVariable>
    <!-- Index 56 -->
    <ScalarVariable name="paper_fuzzy.plain.error_scale" valueReference="1401" description="Input scaling of the error (paper fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/m" min="0.0" max="1000.0" start="0.41100452986707325"/>
    </ScalarVariable>
    <!-- Index 57 -->
    <ScalarVariable name="paper_fuzzy.plain.rate_scale" valueReference="1402" description="Input scaling of the error rate (paper fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s/m" min="0.0" max="1000.0" start="0.06454749438876264"/>
    </ScalarVariable>
    <!-- Index 58 -->
    <ScalarVariable name="paper_fuzzy.plain.output_scale" valueReference="1403" description="Slope of the initial surface per unit of scaled input (paper fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" max="10000.0" start="37.2934913979863"/>
    </ScalarVariable>
    <!-- Index 59 -->
    <ScalarVariable name="paper_fuzzy.plain.width_scale" valueReference="1404" description="Multiplier on the FCM-derived set widths (paper fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="100.0" start="3.999999999999999"/>
    </ScalarVariable>
    <!-- Index 60 -->
    <ScalarVariable name="paper_fuzzy.plain.consequent_limit" valueReference="1405" description="Bound on every rule consequent (paper fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" max="10000.0" start="58.27358026577306"/>
    </ScalarVariable>
    <!-- Index 61 -->
    <ScalarVariable name="paper_fuzzy.plain.rate_consequent" valueReference="1406" description="Consequent learning rate on the error (paper fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s3" min="0.0" max="1000000.0" start="76.6028436101268"/>
    </ScalarVariable>
    <!-- Index 62 -->
    <ScalarVariable name="paper_fuzzy.plain.replacement" valueReference="1407" description="Fraction of the way the sets move to each new FCM placement (paper fuzzy on the plain plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="1.0" start="0.04692418742800265"/>
    </ScalarVariable>
    <!-- Index 63 -->
    <ScalarVariable name="adaptive_fuzzy.shared.observer_bandwidth" valueReference="1500" description="Observer measurement: bandwidth of the climb-rate extended state observer (adaptive fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" max="1000.0" start="7.095316145752168"/>
    </ScalarVariable>
    <!-- Index 64 -->
    <ScalarVariable name="adaptive_fuzzy.shared.braking_fraction" valueReference="1501" description="Braking-curve demand: fraction of the braking authority the curve plans with (adaptive fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="1.0" start="0.7691273575578079"/>
    </ScalarVariable>
    <!-- Index 65 -->
    <ScalarVariable name="adaptive_fuzzy.shared.offset_rate" valueReference="1502" description="Learned offset: learning rate on the sliding error (adaptive fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" max="1000000.0" start="2.788903461165817"/>
    </ScalarVariable>
    <!-- Index 66 -->
    <ScalarVariable name="adaptive_fuzzy.shared.offset_limit" valueReference="1503" description="Learned offset: bound on the offset (adaptive fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" max="50.0" start="1.611324309672592"/>
    </ScalarVariable>
    <!-- Index 67 -->
    <ScalarVariable name="adaptive_fuzzy.shared.offset_zone" valueReference="1504" description="Learned offset: learns only while the sliding error and the reference rate are below this (adaptive fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.0" max="100.0" start="4.999999999999998"/>
    </ScalarVariable>
    <!-- Index 68 -->
    <ScalarVariable name="adaptive_fuzzy.shared.closing_gain" valueReference="1505" description="Closing gain lambda: slope of the closing-speed demand near the target (adaptive fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" max="1000.0" start="7.108002999882794"/>
    </ScalarVariable>
    <!-- Index 69 -->
    <ScalarVariable name="adaptive_fuzzy.shared.rate_scale" valueReference="1506" description="Input scaling of the closing speeds lambda e_s and de/dt (adaptive fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s/m" min="0.0" max="1000.0" start="1.1799876922240484"/>
    </ScalarVariable>
    <!-- Index 70 -->
    <ScalarVariable name="adaptive_fuzzy.shared.output_scale" valueReference="1507" description="Slope of the initial surface per unit of scaled input (adaptive fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" max="10000.0" start="7.06231658592967"/>
    </ScalarVariable>
    <!-- Index 71 -->
    <ScalarVariable name="adaptive_fuzzy.shared.width_scale" valueReference="1508" description="Multiplier on the FCM-derived set widths (adaptive fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="100.0" start="1.5926386599342632"/>
    </ScalarVariable>
    <!-- Index 72 -->
    <ScalarVariable name="adaptive_fuzzy.shared.consequent_limit" valueReference="1509" description="Bound on every rule consequent (adaptive fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" max="10000.0" start="61.98177905939288"/>
    </ScalarVariable>
    <!-- Index 73 -->
    <ScalarVariable name="adaptive_fuzzy.shared.teach_limit" valueReference="1510" description="Half-width of the zone around the sliding surface where the rules act and learn (adaptive fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.0" max="100.0" start="2.0318211151820593"/>
    </ScalarVariable>
    <!-- Index 74 -->
    <ScalarVariable name="adaptive_fuzzy.shared.far_gain" valueReference="1511" description="Extra loop gain beyond the zone, as a multiple of output_scale * rate_scale (adaptive fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="1000.0" start="1.4902164405392582"/>
    </ScalarVariable>
    <!-- Index 75 -->
    <ScalarVariable name="adaptive_fuzzy.shared.rate_consequent" valueReference="1512" description="Consequent learning rate on the sliding error (adaptive fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" max="1000000.0" start="57.734256341569434"/>
    </ScalarVariable>
    <!-- Index 76 -->
    <ScalarVariable name="adaptive_fuzzy.shared.rate_centre" valueReference="1513" description="Set-centre learning rate (adaptive fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/m" min="0.0" max="1000.0" start="0.03157229566402248"/>
    </ScalarVariable>
    <!-- Index 77 -->
    <ScalarVariable name="adaptive_fuzzy.shared.rate_width" valueReference="1514" description="Set-width learning rate (adaptive fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/m" min="0.0" max="1000.0" start="1.573417490888461"/>
    </ScalarVariable>
    <!-- Index 78 -->
    <ScalarVariable name="pid.shared.observer_bandwidth" valueReference="1600" description="Observer measurement: bandwidth of the climb-rate extended state observer (PID on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" max="1000.0" start="10.75347225959015"/>
    </ScalarVariable>
    <!-- Index 79 -->
    <ScalarVariable name="pid.shared.braking_fraction" valueReference="1601" description="Braking-curve demand: fraction of the braking authority the curve plans with (PID on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <!-- Index 80 -->
    <ScalarVariable name="pid.shared.offset_rate" valueReference="1602" description="Learned offset: learning rate on the sliding error (PID on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" max="1000000.0" start="0.09501078059730382"/>
    </ScalarVariable>
    <!-- Index 81 -->
    <ScalarVariable name="pid.shared.offset_limit" valueReference="1603" description="Learned offset: bound on the offset (PID on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" max="50.0" start="0.7652101094500421"/>
    </ScalarVariable>
    <!-- Index 82 -->
    <ScalarVariable name="pid.shared.offset_zone" valueReference="1604" description="Learned offset: learns only while the sliding error and the reference rate are below this (PID on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.0" max="100.0" start="0.0656009748239155"/>
    </ScalarVariable>
    <!-- Index 83 -->
    <ScalarVariable name="pid.shared.kp" valueReference="1605" description="PID proportional gain, (m/s2) of command per m of error (PID on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" max="10000.0" start="68.73024408114446"/>
    </ScalarVariable>
    <!-- Index 84 -->
    <ScalarVariable name="pid.shared.ki" valueReference="1606" description="PID integral gain, (m/s2) per m.s of error (PID on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s3" min="0.0" max="100000.0" start="32.91399592853854"/>
    </ScalarVariable>
    <!-- Index 85 -->
    <ScalarVariable name="pid.shared.kd" valueReference="1607" description="PID derivative gain, (m/s2) per m/s of error rate (PID on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" max="1000.0" start="3.2850818421262775"/>
    </ScalarVariable>
    <!-- Index 86 -->
    <ScalarVariable name="pid.shared.integral_limit" valueReference="1608" description="PID anti-windup: bound on the integral term (PID on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" max="100.0" start="6.284539232710929"/>
    </ScalarVariable>
    <!-- Index 87 -->
    <ScalarVariable name="fixed_fuzzy.shared.observer_bandwidth" valueReference="1700" description="Observer measurement: bandwidth of the climb-rate extended state observer (fixed fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" max="1000.0" start="12.552503719209682"/>
    </ScalarVariable>
    <!-- Index 88 -->
    <ScalarVariable name="fixed_fuzzy.shared.braking_fraction" valueReference="1701" description="Braking-curve demand: fraction of the braking authority the curve plans with (fixed fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <!-- Index 89 -->
    <ScalarVariable name="fixed_fuzzy.shared.offset_rate" valueReference="1702" description="Learned offset: learning rate on the sliding error (fixed fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" max="1000000.0" start="1.5175115702387467"/>
    </ScalarVariable>
    <!-- Index 90 -->
    <ScalarVariable name="fixed_fuzzy.shared.offset_limit" valueReference="1703" description="Learned offset: bound on the offset (fixed fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" max="50.0" start="1.5754293587203851"/>
    </ScalarVariable>
    <!-- Index 91 -->
    <ScalarVariable name="fixed_fuzzy.shared.offset_zone" valueReference="1704" description="Learned offset: learns only while the sliding error and the reference rate are below this (fixed fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.0" max="100.0" start="1.2550055548410293"/>
    </ScalarVariable>
    <!-- Index 92 -->
    <ScalarVariable name="fixed_fuzzy.shared.closing_gain" valueReference="1705" description="Closing gain lambda: slope of the closing-speed demand near the target (fixed fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" max="1000.0" start="30.000000000000014"/>
    </ScalarVariable>
    <!-- Index 93 -->
    <ScalarVariable name="fixed_fuzzy.shared.rate_scale" valueReference="1706" description="Input scaling of the closing speeds lambda e_s and de/dt (fixed fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s/m" min="0.0" max="1000.0" start="0.5502245503656275"/>
    </ScalarVariable>
    <!-- Index 94 -->
    <ScalarVariable name="fixed_fuzzy.shared.output_scale" valueReference="1707" description="Slope of the initial surface per unit of scaled input (fixed fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" max="10000.0" start="5.494859059139197"/>
    </ScalarVariable>
    <!-- Index 95 -->
    <ScalarVariable name="fixed_fuzzy.shared.width_scale" valueReference="1708" description="Multiplier on the FCM-derived set widths (fixed fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="100.0" start="2.258423154221606"/>
    </ScalarVariable>
    <!-- Index 96 -->
    <ScalarVariable name="fixed_fuzzy.shared.consequent_limit" valueReference="1709" description="Bound on every rule consequent (fixed fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" max="10000.0" start="169.10945364925078"/>
    </ScalarVariable>
    <!-- Index 97 -->
    <ScalarVariable name="fixed_fuzzy.shared.teach_limit" valueReference="1710" description="Half-width of the zone around the sliding surface where the rules act and learn (fixed fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.0" max="100.0" start="1.706472543099608"/>
    </ScalarVariable>
    <!-- Index 98 -->
    <ScalarVariable name="fixed_fuzzy.shared.far_gain" valueReference="1711" description="Extra loop gain beyond the zone, as a multiple of output_scale * rate_scale (fixed fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="1000.0" start="3.1609375564613096"/>
    </ScalarVariable>
    <!-- Index 99 -->
    <ScalarVariable name="adrc.shared.observer_bandwidth" valueReference="1800" description="Observer measurement: bandwidth of the climb-rate extended state observer (ADRC on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" max="1000.0" start="3.947822054015608"/>
    </ScalarVariable>
    <!-- Index 100 -->
    <ScalarVariable name="adrc.shared.braking_fraction" valueReference="1801" description="Braking-curve demand: fraction of the braking authority the curve plans with (ADRC on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="1.0" start="0.9948974609375"/>
    </ScalarVariable>
    <!-- Index 101 -->
    <ScalarVariable name="adrc.shared.offset_rate" valueReference="1802" description="Learned offset: learning rate on the sliding error (ADRC on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" max="1000000.0" start="0.14972345786027086"/>
    </ScalarVariable>
    <!-- Index 102 -->
    <ScalarVariable name="adrc.shared.offset_limit" valueReference="1803" description="Learned offset: bound on the offset (ADRC on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" max="50.0" start="9.762884094930325"/>
    </ScalarVariable>
    <!-- Index 103 -->
    <ScalarVariable name="adrc.shared.offset_zone" valueReference="1804" description="Learned offset: learns only while the sliding error and the reference rate are below this (ADRC on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.0" max="100.0" start="0.09554764874852203"/>
    </ScalarVariable>
    <!-- Index 104 -->
    <ScalarVariable name="adrc.shared.controller_bandwidth" valueReference="1805" description="ADRC controller bandwidth w_c: both closed-loop poles at -w_c (ADRC on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" max="1000.0" start="10.130098641063723"/>
    </ScalarVariable>
    <!-- Index 105 -->
    <ScalarVariable name="paper_fuzzy.shared.observer_bandwidth" valueReference="1900" description="Observer measurement: bandwidth of the climb-rate extended state observer (paper fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" max="1000.0" start="21.708370362899707"/>
    </ScalarVariable>
    <!-- Index 106 -->
    <ScalarVariable name="paper_fuzzy.shared.braking_fraction" valueReference="1901" description="Braking-curve demand: fraction of the braking authority the curve plans with (paper fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="1.0" start="0.7173467917751339"/>
    </ScalarVariable>
    <!-- Index 107 -->
    <ScalarVariable name="paper_fuzzy.shared.offset_rate" valueReference="1902" description="Learned offset: learning rate on the sliding error (paper fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" max="1000000.0" start="2.1213844554225023"/>
    </ScalarVariable>
    <!-- Index 108 -->
    <ScalarVariable name="paper_fuzzy.shared.offset_limit" valueReference="1903" description="Learned offset: bound on the offset (paper fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" max="50.0" start="1.2646708575636165"/>
    </ScalarVariable>
    <!-- Index 109 -->
    <ScalarVariable name="paper_fuzzy.shared.offset_zone" valueReference="1904" description="Learned offset: learns only while the sliding error and the reference rate are below this (paper fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.0" max="100.0" start="4.999999999999998"/>
    </ScalarVariable>
    <!-- Index 110 -->
    <ScalarVariable name="paper_fuzzy.shared.error_scale" valueReference="1905" description="Input scaling of the error (paper fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/m" min="0.0" max="1000.0" start="1.2175864353447328"/>
    </ScalarVariable>
    <!-- Index 111 -->
    <ScalarVariable name="paper_fuzzy.shared.rate_scale" valueReference="1906" description="Input scaling of the error rate (paper fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s/m" min="0.0" max="1000.0" start="0.07340970815365296"/>
    </ScalarVariable>
    <!-- Index 112 -->
    <ScalarVariable name="paper_fuzzy.shared.output_scale" valueReference="1907" description="Slope of the initial surface per unit of scaled input (paper fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" max="10000.0" start="20.218486103094502"/>
    </ScalarVariable>
    <!-- Index 113 -->
    <ScalarVariable name="paper_fuzzy.shared.width_scale" valueReference="1908" description="Multiplier on the FCM-derived set widths (paper fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="100.0" start="3.0313453746906345"/>
    </ScalarVariable>
    <!-- Index 114 -->
    <ScalarVariable name="paper_fuzzy.shared.consequent_limit" valueReference="1909" description="Bound on every rule consequent (paper fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" max="10000.0" start="131.00887166971137"/>
    </ScalarVariable>
    <!-- Index 115 -->
    <ScalarVariable name="paper_fuzzy.shared.rate_consequent" valueReference="1910" description="Consequent learning rate on the error (paper fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s3" min="0.0" max="1000000.0" start="46.001032115243454"/>
    </ScalarVariable>
    <!-- Index 116 -->
    <ScalarVariable name="paper_fuzzy.shared.replacement" valueReference="1911" description="Fraction of the way the sets move to each new FCM placement (paper fuzzy on the shared plumbing)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="1.0" start="0.05071019793438038"/>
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
