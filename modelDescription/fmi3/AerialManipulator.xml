<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="AerialManipulator" instantiationToken="{a41326f8-ffa6-5cab-9bb1-8cc2fc71236b}" description="Quadrotor (NED/FRD) + 4-DOF arm with prescribed joint motion, coupled exactly through the mutable inertia parameters (Zheng et al., eqs. 1-8, 26); classic RK4 at dt_internal" author="aerial-manipulator-fmu project" version="0.1.0" generationTool="fmu-pack 0.1.0" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="AerialManipulator" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" needsCompletedIntegratorStep="true" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="AerialManipulator" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="N.s">
      <BaseUnit kg="1" m="1" s="-1"/>
    </Unit>
    <Unit name="N.m.s">
      <BaseUnit kg="1" m="2" s="-1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="s" unit="s"/>
    <Float64Type name="kg" unit="kg"/>
    <Float64Type name="kg.m2" unit="kg.m2"/>
    <Float64Type name="m" unit="m"/>
    <Float64Type name="m/s2" unit="m/s2"/>
    <Float64Type name="rad" unit="rad"/>
    <Float64Type name="m/s" unit="m/s"/>
    <Float64Type name="rad/s" unit="rad/s"/>
    <Float64Type name="N" unit="N"/>
    <Float64Type name="N.m" unit="N.m"/>
    <Float64Type name="rad/s2" unit="rad/s2"/>
    <Float64Type name="N.s" unit="N.s"/>
    <Float64Type name="N.m.s" unit="N.m.s"/>
    <Float64Type name="1/s" unit="1/s"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logStatusDiscard" description="Discarded calls"/>
    <Category name="logStatusError" description="Errors: illegal calls, bad arguments, model failures"/>
    <Category name="logStatusFatal" description="Fatal errors: the instance is unusable"/>
    <Category name="logCalls" description="Every FMI function call with its arguments"/>
    <Category name="logModel" description="Messages from the model"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="40.0" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="167" description="Simulation time" causality="independent" variability="continuous" declaredType="s"/>
    <Float64 name="m_b" valueReference="0" description="UAV mass m_b" causality="parameter" variability="fixed" initial="exact" declaredType="kg" min="1e-9" start="2.65"/>
    <Float64 name="J_b_xx" valueReference="1" description="UAV inertia J_b about O, body axes, element xx" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="0.0" start="0.05"/>
    <Float64 name="J_b_yy" valueReference="2" description="UAV inertia J_b about O, body axes, element yy" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="0.0" start="0.05"/>
    <Float64 name="J_b_zz" valueReference="3" description="UAV inertia J_b about O, body axes, element zz" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="0.0" start="0.05"/>
    <Float64 name="J_b_xy" valueReference="4" description="UAV inertia J_b about O, body axes, element xy" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" start="0.0"/>
    <Float64 name="J_b_xz" valueReference="5" description="UAV inertia J_b about O, body axes, element xz" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" start="0.0"/>
    <Float64 name="J_b_yz" valueReference="6" description="UAV inertia J_b about O, body axes, element yz" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" start="0.0"/>
    <Float64 name="wheelbase" valueReference="7" description="Wheelbase l (informational: thrust and torques are inputs)" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="0.0" start="0.55"/>
    <Float64 name="gravity" valueReference="8" description="Gravitational acceleration g (world gravity +g e3, NED)" causality="parameter" variability="fixed" initial="exact" declaredType="m/s2" start="9.81"/>
    <Float64 name="link1_mass" valueReference="9" description="Mass of link 1 (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg" min="1e-9" start="0.238"/>
    <Float64 name="link1_com_x" valueReference="10" description="COM of link 1, x in link frame 1 (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="-0.0068"/>
    <Float64 name="link1_com_y" valueReference="11" description="COM of link 1, y in link frame 1 (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0003"/>
    <Float64 name="link1_com_z" valueReference="12" description="COM of link 1, z in link frame 1 (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="-0.048799999999999996"/>
    <Float64 name="link1_I_xx" valueReference="13" description="Inertia matrix of link 1 about its COM, link-frame axes, element xx (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="0.0" start="0.00029019999999999995"/>
    <Float64 name="link1_I_yy" valueReference="14" description="Inertia matrix of link 1 about its COM, link-frame axes, element yy (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="0.0" start="0.00032419999999999997"/>
    <Float64 name="link1_I_zz" valueReference="15" description="Inertia matrix of link 1 about its COM, link-frame axes, element zz (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="0.0" start="0.0001413"/>
    <Float64 name="link1_I_xy" valueReference="16" description="Inertia matrix of link 1 about its COM, link-frame axes, element xy (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" start="3e-7"/>
    <Float64 name="link1_I_xz" valueReference="17" description="Inertia matrix of link 1 about its COM, link-frame axes, element xz (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" start="3.25e-5"/>
    <Float64 name="link1_I_yz" valueReference="18" description="Inertia matrix of link 1 about its COM, link-frame axes, element yz (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" start="2.1e-6"/>
    <Float64 name="link2_mass" valueReference="19" description="Mass of link 2 (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg" min="1e-9" start="0.123"/>
    <Float64 name="link2_com_x" valueReference="20" description="COM of link 2, x in link frame 2 (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.1071"/>
    <Float64 name="link2_com_y" valueReference="21" description="COM of link 2, y in link frame 2 (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="-0.0106"/>
    <Float64 name="link2_com_z" valueReference="22" description="COM of link 2, z in link frame 2 (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0005"/>
    <Float64 name="link2_I_xx" valueReference="23" description="Inertia matrix of link 2 about its COM, link-frame axes, element xx (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="0.0" start="0.00029019999999999995"/>
    <Float64 name="link2_I_yy" valueReference="24" description="Inertia matrix of link 2 about its COM, link-frame axes, element yy (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="0.0" start="0.00032419999999999997"/>
    <Float64 name="link2_I_zz" valueReference="25" description="Inertia matrix of link 2 about its COM, link-frame axes, element zz (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="0.0" start="0.0001413"/>
    <Float64 name="link2_I_xy" valueReference="26" description="Inertia matrix of link 2 about its COM, link-frame axes, element xy (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" start="3e-7"/>
    <Float64 name="link2_I_xz" valueReference="27" description="Inertia matrix of link 2 about its COM, link-frame axes, element xz (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" start="3.25e-5"/>
    <Float64 name="link2_I_yz" valueReference="28" description="Inertia matrix of link 2 about its COM, link-frame axes, element yz (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" start="2.1e-6"/>
    <Float64 name="link3_mass" valueReference="29" description="Mass of link 3 (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg" min="1e-9" start="0.118"/>
    <Float64 name="link3_com_x" valueReference="30" description="COM of link 3, x in link frame 3 (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0943"/>
    <Float64 name="link3_com_y" valueReference="31" description="COM of link 3, y in link frame 3 (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0"/>
    <Float64 name="link3_com_z" valueReference="32" description="COM of link 3, z in link frame 3 (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0005"/>
    <Float64 name="link3_I_xx" valueReference="33" description="Inertia matrix of link 3 about its COM, link-frame axes, element xx (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="0.0" start="0.00029019999999999995"/>
    <Float64 name="link3_I_yy" valueReference="34" description="Inertia matrix of link 3 about its COM, link-frame axes, element yy (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="0.0" start="0.00032419999999999997"/>
    <Float64 name="link3_I_zz" valueReference="35" description="Inertia matrix of link 3 about its COM, link-frame axes, element zz (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="0.0" start="0.0001413"/>
    <Float64 name="link3_I_xy" valueReference="36" description="Inertia matrix of link 3 about its COM, link-frame axes, element xy (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" start="3e-7"/>
    <Float64 name="link3_I_xz" valueReference="37" description="Inertia matrix of link 3 about its COM, link-frame axes, element xz (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" start="3.25e-5"/>
    <Float64 name="link3_I_yz" valueReference="38" description="Inertia matrix of link 3 about its COM, link-frame axes, element yz (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" start="2.1e-6"/>
    <Float64 name="link4_mass" valueReference="39" description="Mass of link 4 (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg" min="1e-9" start="0.224"/>
    <Float64 name="link4_com_x" valueReference="40" description="COM of link 4, x in link frame 4 (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0605"/>
    <Float64 name="link4_com_y" valueReference="41" description="COM of link 4, y in link frame 4 (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0060999999999999995"/>
    <Float64 name="link4_com_z" valueReference="42" description="COM of link 4, z in link frame 4 (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0"/>
    <Float64 name="link4_I_xx" valueReference="43" description="Inertia matrix of link 4 about its COM, link-frame axes, element xx (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="0.0" start="0.00029019999999999995"/>
    <Float64 name="link4_I_yy" valueReference="44" description="Inertia matrix of link 4 about its COM, link-frame axes, element yy (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="0.0" start="0.00032419999999999997"/>
    <Float64 name="link4_I_zz" valueReference="45" description="Inertia matrix of link 4 about its COM, link-frame axes, element zz (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="0.0" start="0.0001413"/>
    <Float64 name="link4_I_xy" valueReference="46" description="Inertia matrix of link 4 about its COM, link-frame axes, element xy (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" start="3e-7"/>
    <Float64 name="link4_I_xz" valueReference="47" description="Inertia matrix of link 4 about its COM, link-frame axes, element xz (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" start="3.25e-5"/>
    <Float64 name="link4_I_yz" valueReference="48" description="Inertia matrix of link 4 about its COM, link-frame axes, element yz (Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" start="2.1e-6"/>
    <Float64 name="dh1_alpha" valueReference="49" description="Modified DH alpha_{i-1} of row i = 1 (Table 2)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="0.0"/>
    <Float64 name="dh1_a" valueReference="50" description="Modified DH a_{i-1} of row i = 1 (Table 2)" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.012"/>
    <Float64 name="dh1_d" valueReference="51" description="Modified DH d_1 (Table 2)" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0935"/>
    <Float64 name="dh1_theta_offset" valueReference="52" description="Joint offset: theta_1 = q1 + offset (Table 2)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="0.0"/>
    <Float64 name="dh2_alpha" valueReference="53" description="Modified DH alpha_{i-1} of row i = 2 (Table 2)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="-1.5707963267948966"/>
    <Float64 name="dh2_a" valueReference="54" description="Modified DH a_{i-1} of row i = 2 (Table 2)" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0"/>
    <Float64 name="dh2_d" valueReference="55" description="Modified DH d_2 (Table 2)" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0"/>
    <Float64 name="dh2_theta_offset" valueReference="56" description="Joint offset: theta_2 = q2 + offset (Table 2)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="-1.3855"/>
    <Float64 name="dh3_alpha" valueReference="57" description="Modified DH alpha_{i-1} of row i = 3 (Table 2)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="0.0"/>
    <Float64 name="dh3_a" valueReference="58" description="Modified DH a_{i-1} of row i = 3 (Table 2)" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.13023"/>
    <Float64 name="dh3_d" valueReference="59" description="Modified DH d_3 (Table 2)" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0"/>
    <Float64 name="dh3_theta_offset" valueReference="60" description="Joint offset: theta_3 = q3 + offset (Table 2)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="1.3855"/>
    <Float64 name="dh4_alpha" valueReference="61" description="Modified DH alpha_{i-1} of row i = 4 (Table 2)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="0.0"/>
    <Float64 name="dh4_a" valueReference="62" description="Modified DH a_{i-1} of row i = 4 (Table 2)" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.124"/>
    <Float64 name="dh4_d" valueReference="63" description="Modified DH d_4 (Table 2)" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0"/>
    <Float64 name="dh4_theta_offset" valueReference="64" description="Joint offset: theta_4 = q4 + offset (Table 2)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="0.0"/>
    <Float64 name="dt_internal" valueReference="65" description="Fixed internal step of the classic RK4 integrator" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="1e-6" max="0.1" start="0.001"/>
    <Float64 name="x0" valueReference="66" description="Initial position of O, world north" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0"/>
    <Float64 name="y0" valueReference="67" description="Initial position of O, world east" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0"/>
    <Float64 name="z0" valueReference="68" description="Initial position of O, world down" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0"/>
    <Float64 name="vx0" valueReference="69" description="Initial velocity of O, world north" causality="parameter" variability="fixed" initial="exact" declaredType="m/s" start="0.0"/>
    <Float64 name="vy0" valueReference="70" description="Initial velocity of O, world east" causality="parameter" variability="fixed" initial="exact" declaredType="m/s" start="0.0"/>
    <Float64 name="vz0" valueReference="71" description="Initial velocity of O, world down" causality="parameter" variability="fixed" initial="exact" declaredType="m/s" start="0.0"/>
    <Float64 name="phi0" valueReference="72" description="Initial roll (ZYX Euler)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="0.0"/>
    <Float64 name="theta0" valueReference="73" description="Initial pitch (ZYX Euler)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="0.0"/>
    <Float64 name="psi0" valueReference="74" description="Initial yaw (ZYX Euler)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="0.0"/>
    <Float64 name="p0" valueReference="75" description="Initial body roll rate (FRD)" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s" start="0.0"/>
    <Float64 name="q0" valueReference="76" description="Initial body pitch rate (FRD)" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s" start="0.0"/>
    <Float64 name="r0" valueReference="77" description="Initial body yaw rate (FRD)" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s" start="0.0"/>
    <Int32 name="arm_source" valueReference="78" description="Joint motion source: 0 = eq. (26) trajectory, 1 = external inputs q*_in, qd*_in, qdd*_in" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0"/>
    <Int32 name="arm_start_mode" valueReference="79" description="Start of eq. (26) at arm_t0: 0 = paper (no impulse), 1 = momentum-consistent impulse, 2 = smooth blend over arm_blend_duration" causality="parameter" variability="fixed" initial="exact" min="0" max="2" start="0"/>
    <Float64 name="arm_t0" valueReference="80" description="Start time t0 of the eq. (26) motion" causality="parameter" variability="fixed" initial="exact" declaredType="s" start="10.0"/>
    <Float64 name="arm_blend_duration" valueReference="81" description="Duration of the quintic amplitude ramp (arm_start_mode = 2)" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="1e-6" start="2.0"/>
    <Float64 name="arm_q1_bias" valueReference="82" description="Eq. (26): constant part of q1 (also its value before arm_t0)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="0.0"/>
    <Float64 name="arm_q1_amplitude" valueReference="83" description="Eq. (26): amplitude of the sine of q1 (tunable until arm_t0)" causality="parameter" variability="tunable" initial="exact" declaredType="rad" start="0.6283185307179586"/>
    <Float64 name="arm_q1_omega" valueReference="84" description="Eq. (26): angular frequency of the sine of q1 (tunable until arm_t0)" causality="parameter" variability="tunable" initial="exact" declaredType="rad/s" start="0.20943951023931953"/>
    <Float64 name="arm_q2_bias" valueReference="85" description="Eq. (26): constant part of q2 (also its value before arm_t0)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="0.0"/>
    <Float64 name="arm_q2_amplitude" valueReference="86" description="Eq. (26): amplitude of the sine of q2 (tunable until arm_t0)" causality="parameter" variability="tunable" initial="exact" declaredType="rad" start="1.0471975511965976"/>
    <Float64 name="arm_q2_omega" valueReference="87" description="Eq. (26): angular frequency of the sine of q2 (tunable until arm_t0)" causality="parameter" variability="tunable" initial="exact" declaredType="rad/s" start="0.3141592653589793"/>
    <Float64 name="arm_q3_bias" valueReference="88" description="Eq. (26): constant part of q3 (also its value before arm_t0)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="-1.5707963267948966"/>
    <Float64 name="arm_q3_amplitude" valueReference="89" description="Eq. (26): amplitude of the sine of q3 (tunable until arm_t0)" causality="parameter" variability="tunable" initial="exact" declaredType="rad" start="0.0"/>
    <Float64 name="arm_q3_omega" valueReference="90" description="Eq. (26): angular frequency of the sine of q3 (tunable until arm_t0)" causality="parameter" variability="tunable" initial="exact" declaredType="rad/s" start="0.0"/>
    <Float64 name="arm_q4_bias" valueReference="91" description="Eq. (26): constant part of q4 (also its value before arm_t0)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="0.0"/>
    <Float64 name="arm_q4_amplitude" valueReference="92" description="Eq. (26): amplitude of the sine of q4 (tunable until arm_t0)" causality="parameter" variability="tunable" initial="exact" declaredType="rad" start="0.0"/>
    <Float64 name="arm_q4_omega" valueReference="93" description="Eq. (26): angular frequency of the sine of q4 (tunable until arm_t0)" causality="parameter" variability="tunable" initial="exact" declaredType="rad/s" start="0.0"/>
    <Float64 name="F" valueReference="94" description="Total rotor thrust along body -e3 (start: hover thrust m_UAM g)" causality="input" variability="continuous" declaredType="N" start="32.89293"/>
    <Float64 name="tau_x" valueReference="95" description="Rotor torque, body x (FRD)" causality="input" variability="continuous" declaredType="N.m" start="0.0"/>
    <Float64 name="tau_y" valueReference="96" description="Rotor torque, body y (FRD)" causality="input" variability="continuous" declaredType="N.m" start="0.0"/>
    <Float64 name="tau_z" valueReference="97" description="Rotor torque, body z (FRD)" causality="input" variability="continuous" declaredType="N.m" start="0.0"/>
    <Float64 name="q1_in" valueReference="98" description="Joint angle q1 at currentCommunicationPoint (arm_source = 1)" causality="input" variability="continuous" declaredType="rad" start="0.0"/>
    <Float64 name="qd1_in" valueReference="99" description="Joint rate of q1 at currentCommunicationPoint (arm_source = 1)" causality="input" variability="continuous" declaredType="rad/s" start="0.0"/>
    <Float64 name="qdd1_in" valueReference="100" description="Joint acceleration of q1, held over the step (arm_source = 1)" causality="input" variability="continuous" declaredType="rad/s2" start="0.0"/>
    <Float64 name="q2_in" valueReference="101" description="Joint angle q2 at currentCommunicationPoint (arm_source = 1)" causality="input" variability="continuous" declaredType="rad" start="0.0"/>
    <Float64 name="qd2_in" valueReference="102" description="Joint rate of q2 at currentCommunicationPoint (arm_source = 1)" causality="input" variability="continuous" declaredType="rad/s" start="0.0"/>
    <Float64 name="qdd2_in" valueReference="103" description="Joint acceleration of q2, held over the step (arm_source = 1)" causality="input" variability="continuous" declaredType="rad/s2" start="0.0"/>
    <Float64 name="q3_in" valueReference="104" description="Joint angle q3 at currentCommunicationPoint (arm_source = 1)" causality="input" variability="continuous" declaredType="rad" start="-1.5707963267948966"/>
    <Float64 name="qd3_in" valueReference="105" description="Joint rate of q3 at currentCommunicationPoint (arm_source = 1)" causality="input" variability="continuous" declaredType="rad/s" start="0.0"/>
    <Float64 name="qdd3_in" valueReference="106" description="Joint acceleration of q3, held over the step (arm_source = 1)" causality="input" variability="continuous" declaredType="rad/s2" start="0.0"/>
    <Float64 name="q4_in" valueReference="107" description="Joint angle q4 at currentCommunicationPoint (arm_source = 1)" causality="input" variability="continuous" declaredType="rad" start="0.0"/>
    <Float64 name="qd4_in" valueReference="108" description="Joint rate of q4 at currentCommunicationPoint (arm_source = 1)" causality="input" variability="continuous" declaredType="rad/s" start="0.0"/>
    <Float64 name="qdd4_in" valueReference="109" description="Joint acceleration of q4, held over the step (arm_source = 1)" causality="input" variability="continuous" declaredType="rad/s2" start="0.0"/>
    <Float64 name="x" valueReference="110" description="Position of O, world north (NED)" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="y" valueReference="111" description="Position of O, world east (NED)" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="z" valueReference="112" description="Position of O, world down (NED)" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="vx" valueReference="113" description="Velocity of O, world north (NED)" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <Float64 name="vy" valueReference="114" description="Velocity of O, world east (NED)" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <Float64 name="vz" valueReference="115" description="Velocity of O, world down (NED)" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <Float64 name="phi" valueReference="116" description="Roll (ZYX Euler)" causality="output" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="theta" valueReference="117" description="Pitch (ZYX Euler)" causality="output" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="psi" valueReference="118" description="Yaw (ZYX Euler)" causality="output" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="p" valueReference="119" description="Body roll rate (FRD)" causality="output" variability="continuous" initial="calculated" declaredType="rad/s"/>
    <Float64 name="q" valueReference="120" description="Body pitch rate (FRD)" causality="output" variability="continuous" initial="calculated" declaredType="rad/s"/>
    <Float64 name="r" valueReference="121" description="Body yaw rate (FRD)" causality="output" variability="continuous" initial="calculated" declaredType="rad/s"/>
    <Float64 name="q1" valueReference="122" description="Joint angle q1" causality="output" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="q2" valueReference="123" description="Joint angle q2" causality="output" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="q3" valueReference="124" description="Joint angle q3" causality="output" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="q4" valueReference="125" description="Joint angle q4" causality="output" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="F_cd_x" valueReference="126" description="Coupling force F_cd, world north (form 8)" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="F_cd_y" valueReference="127" description="Coupling force F_cd, world east (form 8)" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="F_cd_z" valueReference="128" description="Coupling force F_cd, world down (form 8)" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="tau_cd_x" valueReference="129" description="Coupling torque tau_cd, body x (form 8)" causality="output" variability="continuous" initial="calculated" declaredType="N.m"/>
    <Float64 name="tau_cd_y" valueReference="130" description="Coupling torque tau_cd, body y (form 8)" causality="output" variability="continuous" initial="calculated" declaredType="N.m"/>
    <Float64 name="tau_cd_z" valueReference="131" description="Coupling torque tau_cd, body z (form 8)" causality="output" variability="continuous" initial="calculated" declaredType="N.m"/>
    <Float64 name="r_oc_x" valueReference="132" description="O to system COM, body x (eq. 6)" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="r_oc_y" valueReference="133" description="O to system COM, body y (eq. 6)" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="r_oc_z" valueReference="134" description="O to system COM, body z (eq. 6)" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="momentum_x" valueReference="135" description="Total linear momentum, world north" causality="local" variability="continuous" initial="calculated" declaredType="N.s"/>
    <Float64 name="momentum_y" valueReference="136" description="Total linear momentum, world east" causality="local" variability="continuous" initial="calculated" declaredType="N.s"/>
    <Float64 name="momentum_z" valueReference="137" description="Total linear momentum, world down" causality="local" variability="continuous" initial="calculated" declaredType="N.s"/>
    <Float64 name="angular_momentum_x" valueReference="138" description="Total angular momentum about the world origin, north" causality="local" variability="continuous" initial="calculated" declaredType="N.m.s"/>
    <Float64 name="angular_momentum_y" valueReference="139" description="Total angular momentum about the world origin, east" causality="local" variability="continuous" initial="calculated" declaredType="N.m.s"/>
    <Float64 name="angular_momentum_z" valueReference="140" description="Total angular momentum about the world origin, down" causality="local" variability="continuous" initial="calculated" declaredType="N.m.s"/>
    <Float64 name="state_x" valueReference="141" description="ME state: position of O, world north (NED)" causality="local" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="der(state_x)" valueReference="142" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated" declaredType="m/s" derivative="141"/>
    <Float64 name="state_y" valueReference="143" description="ME state: position of O, world east (NED)" causality="local" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="der(state_y)" valueReference="144" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated" declaredType="m/s" derivative="143"/>
    <Float64 name="state_z" valueReference="145" description="ME state: position of O, world down (NED)" causality="local" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="der(state_z)" valueReference="146" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated" declaredType="m/s" derivative="145"/>
    <Float64 name="state_vx" valueReference="147" description="ME state: velocity of O, world north (NED)" causality="local" variability="continuous" initial="calculated" declaredType="m/s"/>
    <Float64 name="der(state_vx)" valueReference="148" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated" declaredType="m/s2" derivative="147"/>
    <Float64 name="state_vy" valueReference="149" description="ME state: velocity of O, world east (NED)" causality="local" variability="continuous" initial="calculated" declaredType="m/s"/>
    <Float64 name="der(state_vy)" valueReference="150" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated" declaredType="m/s2" derivative="149"/>
    <Float64 name="state_vz" valueReference="151" description="ME state: velocity of O, world down (NED)" causality="local" variability="continuous" initial="calculated" declaredType="m/s"/>
    <Float64 name="der(state_vz)" valueReference="152" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated" declaredType="m/s2" derivative="151"/>
    <Float64 name="state_qw" valueReference="153" description="ME state: quaternion world_from_body, scalar part" causality="local" variability="continuous" initial="calculated"/>
    <Float64 name="der(state_qw)" valueReference="154" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated" declaredType="1/s" derivative="153"/>
    <Float64 name="state_qx" valueReference="155" description="ME state: quaternion world_from_body, x part" causality="local" variability="continuous" initial="calculated"/>
    <Float64 name="der(state_qx)" valueReference="156" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated" declaredType="1/s" derivative="155"/>
    <Float64 name="state_qy" valueReference="157" description="ME state: quaternion world_from_body, y part" causality="local" variability="continuous" initial="calculated"/>
    <Float64 name="der(state_qy)" valueReference="158" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated" declaredType="1/s" derivative="157"/>
    <Float64 name="state_qz" valueReference="159" description="ME state: quaternion world_from_body, z part" causality="local" variability="continuous" initial="calculated"/>
    <Float64 name="der(state_qz)" valueReference="160" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated" declaredType="1/s" derivative="159"/>
    <Float64 name="state_p" valueReference="161" description="ME state: body roll rate (FRD)" causality="local" variability="continuous" initial="calculated" declaredType="rad/s"/>
    <Float64 name="der(state_p)" valueReference="162" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated" declaredType="rad/s2" derivative="161"/>
    <Float64 name="state_q" valueReference="163" description="ME state: body pitch rate (FRD)" causality="local" variability="continuous" initial="calculated" declaredType="rad/s"/>
    <Float64 name="der(state_q)" valueReference="164" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated" declaredType="rad/s2" derivative="163"/>
    <Float64 name="state_r" valueReference="165" description="ME state: body yaw rate (FRD)" causality="local" variability="continuous" initial="calculated" declaredType="rad/s"/>
    <Float64 name="der(state_r)" valueReference="166" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated" declaredType="rad/s2" derivative="165"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="110"/>
    <Output valueReference="111"/>
    <Output valueReference="112"/>
    <Output valueReference="113"/>
    <Output valueReference="114"/>
    <Output valueReference="115"/>
    <Output valueReference="116"/>
    <Output valueReference="117"/>
    <Output valueReference="118"/>
    <Output valueReference="119"/>
    <Output valueReference="120"/>
    <Output valueReference="121"/>
    <Output valueReference="122"/>
    <Output valueReference="123"/>
    <Output valueReference="124"/>
    <Output valueReference="125"/>
    <Output valueReference="126"/>
    <Output valueReference="127"/>
    <Output valueReference="128"/>
    <Output valueReference="129"/>
    <Output valueReference="130"/>
    <Output valueReference="131"/>
    <Output valueReference="132"/>
    <Output valueReference="133"/>
    <Output valueReference="134"/>
    <ContinuousStateDerivative valueReference="142"/>
    <ContinuousStateDerivative valueReference="144"/>
    <ContinuousStateDerivative valueReference="146"/>
    <ContinuousStateDerivative valueReference="148"/>
    <ContinuousStateDerivative valueReference="150"/>
    <ContinuousStateDerivative valueReference="152"/>
    <ContinuousStateDerivative valueReference="154"/>
    <ContinuousStateDerivative valueReference="156"/>
    <ContinuousStateDerivative valueReference="158"/>
    <ContinuousStateDerivative valueReference="160"/>
    <ContinuousStateDerivative valueReference="162"/>
    <ContinuousStateDerivative valueReference="164"/>
    <ContinuousStateDerivative valueReference="166"/>
    <InitialUnknown valueReference="110"/>
    <InitialUnknown valueReference="111"/>
    <InitialUnknown valueReference="112"/>
    <InitialUnknown valueReference="113"/>
    <InitialUnknown valueReference="114"/>
    <InitialUnknown valueReference="115"/>
    <InitialUnknown valueReference="116"/>
    <InitialUnknown valueReference="117"/>
    <InitialUnknown valueReference="118"/>
    <InitialUnknown valueReference="119"/>
    <InitialUnknown valueReference="120"/>
    <InitialUnknown valueReference="121"/>
    <InitialUnknown valueReference="122"/>
    <InitialUnknown valueReference="123"/>
    <InitialUnknown valueReference="124"/>
    <InitialUnknown valueReference="125"/>
    <InitialUnknown valueReference="126"/>
    <InitialUnknown valueReference="127"/>
    <InitialUnknown valueReference="128"/>
    <InitialUnknown valueReference="129"/>
    <InitialUnknown valueReference="130"/>
    <InitialUnknown valueReference="131"/>
    <InitialUnknown valueReference="132"/>
    <InitialUnknown valueReference="133"/>
    <InitialUnknown valueReference="134"/>
    <InitialUnknown valueReference="141"/>
    <InitialUnknown valueReference="142"/>
    <InitialUnknown valueReference="143"/>
    <InitialUnknown valueReference="144"/>
    <InitialUnknown valueReference="145"/>
    <InitialUnknown valueReference="146"/>
    <InitialUnknown valueReference="147"/>
    <InitialUnknown valueReference="148"/>
    <InitialUnknown valueReference="149"/>
    <InitialUnknown valueReference="150"/>
    <InitialUnknown valueReference="151"/>
    <InitialUnknown valueReference="152"/>
    <InitialUnknown valueReference="153"/>
    <InitialUnknown valueReference="154"/>
    <InitialUnknown valueReference="155"/>
    <InitialUnknown valueReference="156"/>
    <InitialUnknown valueReference="157"/>
    <InitialUnknown valueReference="158"/>
    <InitialUnknown valueReference="159"/>
    <InitialUnknown valueReference="160"/>
    <InitialUnknown valueReference="161"/>
    <InitialUnknown valueReference="162"/>
    <InitialUnknown valueReference="163"/>
    <InitialUnknown valueReference="164"/>
    <InitialUnknown valueReference="165"/>
    <InitialUnknown valueReference="166"/>
  </ModelStructure>
</fmiModelDescription>
