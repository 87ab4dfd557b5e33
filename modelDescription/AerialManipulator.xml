<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="AerialManipulator" guid="{a41326f8-ffa6-5cab-9bb1-8cc2fc71236b}" description="Quadrotor (NED/FRD) + 4-DOF arm with prescribed joint motion, coupled exactly through the mutable inertia parameters (Zheng et al., eqs. 1-8, 26); classic RK4 at dt_internal" author="aerial-manipulator-fmu project" version="0.1.0" generationTool="fmu-pack 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="AerialManipulator" needsExecutionTool="false" completedIntegratorStepNotNeeded="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <CoSimulation modelIdentifier="AerialManipulator" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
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
    <ScalarVariable name="m_b" valueReference="0" description="UAV mass m_b" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="1e-9" start="2.65"/>
    </ScalarVariable>
    <ScalarVariable name="J_b_xx" valueReference="1" description="UAV inertia J_b about O, body axes, element xx" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="J_b_yy" valueReference="2" description="UAV inertia J_b about O, body axes, element yy" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="J_b_zz" valueReference="3" description="UAV inertia J_b about O, body axes, element zz" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="J_b_xy" valueReference="4" description="UAV inertia J_b about O, body axes, element xy" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="J_b_xz" valueReference="5" description="UAV inertia J_b about O, body axes, element xz" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="J_b_yz" valueReference="6" description="UAV inertia J_b about O, body axes, element yz" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="wheelbase" valueReference="7" description="Wheelbase l (informational: thrust and torques are inputs)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.55"/>
    </ScalarVariable>
    <ScalarVariable name="gravity" valueReference="8" description="Gravitational acceleration g (world gravity +g e3, NED)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="9.81"/>
    </ScalarVariable>
    <ScalarVariable name="link1_mass" valueReference="9" description="Mass of link 1 (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="1e-9" start="0.238"/>
    </ScalarVariable>
    <ScalarVariable name="link1_com_x" valueReference="10" description="COM of link 1, x in link frame 1 (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="-0.0068"/>
    </ScalarVariable>
    <ScalarVariable name="link1_com_y" valueReference="11" description="COM of link 1, y in link frame 1 (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0003"/>
    </ScalarVariable>
    <ScalarVariable name="link1_com_z" valueReference="12" description="COM of link 1, z in link frame 1 (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="-0.048799999999999996"/>
    </ScalarVariable>
    <ScalarVariable name="link1_I_xx" valueReference="13" description="Inertia matrix of link 1 about its COM, link-frame axes, element xx (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.0" start="0.00029019999999999995"/>
    </ScalarVariable>
    <ScalarVariable name="link1_I_yy" valueReference="14" description="Inertia matrix of link 1 about its COM, link-frame axes, element yy (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.0" start="0.00032419999999999997"/>
    </ScalarVariable>
    <ScalarVariable name="link1_I_zz" valueReference="15" description="Inertia matrix of link 1 about its COM, link-frame axes, element zz (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.0" start="0.0001413"/>
    </ScalarVariable>
    <ScalarVariable name="link1_I_xy" valueReference="16" description="Inertia matrix of link 1 about its COM, link-frame axes, element xy (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="3e-7"/>
    </ScalarVariable>
    <ScalarVariable name="link1_I_xz" valueReference="17" description="Inertia matrix of link 1 about its COM, link-frame axes, element xz (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="3.25e-5"/>
    </ScalarVariable>
    <ScalarVariable name="link1_I_yz" valueReference="18" description="Inertia matrix of link 1 about its COM, link-frame axes, element yz (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="2.1e-6"/>
    </ScalarVariable>
    <ScalarVariable name="link2_mass" valueReference="19" description="Mass of link 2 (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="1e-9" start="0.123"/>
    </ScalarVariable>
    <ScalarVariable name="link2_com_x" valueReference="20" description="COM of link 2, x in link frame 2 (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.1071"/>
    </ScalarVariable>
    <ScalarVariable name="link2_com_y" valueReference="21" description="COM of link 2, y in link frame 2 (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="-0.0106"/>
    </ScalarVariable>
    <ScalarVariable name="link2_com_z" valueReference="22" description="COM of link 2, z in link frame 2 (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0005"/>
    </ScalarVariable>
    <ScalarVariable name="link2_I_xx" valueReference="23" description="Inertia matrix of link 2 about its COM, link-frame axes, element xx (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.0" start="0.00029019999999999995"/>
    </ScalarVariable>
    <ScalarVariable name="link2_I_yy" valueReference="24" description="Inertia matrix of link 2 about its COM, link-frame axes, element yy (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.0" start="0.00032419999999999997"/>
    </ScalarVariable>
    <ScalarVariable name="link2_I_zz" valueReference="25" description="Inertia matrix of link 2 about its COM, link-frame axes, element zz (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.0" start="0.0001413"/>
    </ScalarVariable>
    <ScalarVariable name="link2_I_xy" valueReference="26" description="Inertia matrix of link 2 about its COM, link-frame axes, element xy (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="3e-7"/>
    </ScalarVariable>
    <ScalarVariable name="link2_I_xz" valueReference="27" description="Inertia matrix of link 2 about its COM, link-frame axes, element xz (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="3.25e-5"/>
    </ScalarVariable>
    <ScalarVariable name="link2_I_yz" valueReference="28" description="Inertia matrix of link 2 about its COM, link-frame axes, element yz (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="2.1e-6"/>
    </ScalarVariable>
    <ScalarVariable name="link3_mass" valueReference="29" description="Mass of link 3 (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="1e-9" start="0.118"/>
    </ScalarVariable>
    <ScalarVariable name="link3_com_x" valueReference="30" description="COM of link 3, x in link frame 3 (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0943"/>
    </ScalarVariable>
    <ScalarVariable name="link3_com_y" valueReference="31" description="COM of link 3, y in link frame 3 (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link3_com_z" valueReference="32" description="COM of link 3, z in link frame 3 (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0005"/>
    </ScalarVariable>
    <ScalarVariable name="link3_I_xx" valueReference="33" description="Inertia matrix of link 3 about its COM, link-frame axes, element xx (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.0" start="0.00029019999999999995"/>
    </ScalarVariable>
    <ScalarVariable name="link3_I_yy" valueReference="34" description="Inertia matrix of link 3 about its COM, link-frame axes, element yy (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.0" start="0.00032419999999999997"/>
    </ScalarVariable>
    <ScalarVariable name="link3_I_zz" valueReference="35" description="Inertia matrix of link 3 about its COM, link-frame axes, element zz (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.0" start="0.0001413"/>
    </ScalarVariable>
    <ScalarVariable name="link3_I_xy" valueReference="36" description="Inertia matrix of link 3 about its COM, link-frame axes, element xy (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="3e-7"/>
    </ScalarVariable>
    <ScalarVariable name="link3_I_xz" valueReference="37" description="Inertia matrix of link 3 about its COM, link-frame axes, element xz (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="3.25e-5"/>
    </ScalarVariable>
    <ScalarVariable name="link3_I_yz" valueReference="38" description="Inertia matrix of link 3 about its COM, link-frame axes, element yz (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="2.1e-6"/>
    </ScalarVariable>
    <ScalarVariable name="link4_mass" valueReference="39" description="Mass of link 4 (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="1e-9" start="0.224"/>
    </ScalarVariable>
    <ScalarVariable name="link4_com_x" valueReference="40" description="COM of link 4, x in link frame 4 (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0605"/>
    </ScalarVariable>
    <ScalarVariable name="link4_com_y" valueReference="41" description="COM of link 4, y in link frame 4 (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0060999999999999995"/>
    </ScalarVariable>
    <ScalarVariable name="link4_com_z" valueReference="42" description="COM of link 4, z in link frame 4 (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="link4_I_xx" valueReference="43" description="Inertia matrix of link 4 about its COM, link-frame axes, element xx (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.0" start="0.00029019999999999995"/>
    </ScalarVariable>
    <ScalarVariable name="link4_I_yy" valueReference="44" description="Inertia matrix of link 4 about its COM, link-frame axes, element yy (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.0" start="0.00032419999999999997"/>
    </ScalarVariable>
    <ScalarVariable name="link4_I_zz" valueReference="45" description="Inertia matrix of link 4 about its COM, link-frame axes, element zz (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.0" start="0.0001413"/>
    </ScalarVariable>
    <ScalarVariable name="link4_I_xy" valueReference="46" description="Inertia matrix of link 4 about its COM, link-frame axes, element xy (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="3e-7"/>
    </ScalarVariable>
    <ScalarVariable name="link4_I_xz" valueReference="47" description="Inertia matrix of link 4 about its COM, link-frame axes, element xz (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="3.25e-5"/>
    </ScalarVariable>
    <ScalarVariable name="link4_I_yz" valueReference="48" description="Inertia matrix of link 4 about its COM, link-frame axes, element yz (Table 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="2.1e-6"/>
    </ScalarVariable>
    <ScalarVariable name="dh1_alpha" valueReference="49" description="Modified DH alpha_{i-1} of row i = 1 (Table 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dh1_a" valueReference="50" description="Modified DH a_{i-1} of row i = 1 (Table 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.012"/>
    </ScalarVariable>
    <ScalarVariable name="dh1_d" valueReference="51" description="Modified DH d_1 (Table 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0935"/>
    </ScalarVariable>
    <ScalarVariable name="dh1_theta_offset" valueReference="52" description="Joint offset: theta_1 = q1 + offset (Table 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dh2_alpha" valueReference="53" description="Modified DH alpha_{i-1} of row i = 2 (Table 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="-1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="dh2_a" valueReference="54" description="Modified DH a_{i-1} of row i = 2 (Table 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dh2_d" valueReference="55" description="Modified DH d_2 (Table 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dh2_theta_offset" valueReference="56" description="Joint offset: theta_2 = q2 + offset (Table 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="-1.3855"/>
    </ScalarVariable>
    <ScalarVariable name="dh3_alpha" valueReference="57" description="Modified DH alpha_{i-1} of row i = 3 (Table 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dh3_a" valueReference="58" description="Modified DH a_{i-1} of row i = 3 (Table 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.13023"/>
    </ScalarVariable>
    <ScalarVariable name="dh3_d" valueReference="59" description="Modified DH d_3 (Table 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dh3_theta_offset" valueReference="60" description="Joint offset: theta_3 = q3 + offset (Table 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="1.3855"/>
    </ScalarVariable>
    <ScalarVariable name="dh4_alpha" valueReference="61" description="Modified DH alpha_{i-1} of row i = 4 (Table 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dh4_a" valueReference="62" description="Modified DH a_{i-1} of row i = 4 (Table 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.124"/>
    </ScalarVariable>
    <ScalarVariable name="dh4_d" valueReference="63" description="Modified DH d_4 (Table 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dh4_theta_offset" valueReference="64" description="Joint offset: theta_4 = q4 + offset (Table 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="dt_internal" valueReference="65" description="Fixed internal step of the classic RK4 integrator" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-6" max="0.1" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="x0" valueReference="66" description="Initial position of O, world north" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="y0" valueReference="67" description="Initial position of O, world east" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="z0" valueReference="68" description="Initial position of O, world down" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="vx0" valueReference="69" description="Initial velocity of O, world north" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="vy0" valueReference="70" description="Initial velocity of O, world east" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="vz0" valueReference="71" description="Initial velocity of O, world down" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="phi0" valueReference="72" description="Initial roll (ZYX Euler)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="theta0" valueReference="73" description="Initial pitch (ZYX Euler)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="psi0" valueReference="74" description="Initial yaw (ZYX Euler)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="p0" valueReference="75" description="Initial body roll rate (FRD)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q0" valueReference="76" description="Initial body pitch rate (FRD)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="r0" valueReference="77" description="Initial body yaw rate (FRD)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm_source" valueReference="78" description="Joint motion source: 0 = eq. (26) trajectory, 1 = external inputs q*_in, qd*_in, qdd*_in" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="arm_start_mode" valueReference="79" description="Start of eq. (26) at arm_t0: 0 = paper (no impulse), 1 = momentum-consistent impulse, 2 = smooth blend over arm_blend_duration" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="arm_t0" valueReference="80" description="Start time t0 of the eq. (26) motion" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm_blend_duration" valueReference="81" description="Duration of the quintic amplitude ramp (arm_start_mode = 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-6" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm_q1_bias" valueReference="82" description="Eq. (26): constant part of q1 (also its value before arm_t0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm_q1_amplitude" valueReference="83" description="Eq. (26): amplitude of the sine of q1 (tunable until arm_t0)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad" start="0.6283185307179586"/>
    </ScalarVariable>
    <ScalarVariable name="arm_q1_omega" valueReference="84" description="Eq. (26): angular frequency of the sine of q1 (tunable until arm_t0)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad/s" start="0.20943951023931953"/>
    </ScalarVariable>
    <ScalarVariable name="arm_q2_bias" valueReference="85" description="Eq. (26): constant part of q2 (also its value before arm_t0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm_q2_amplitude" valueReference="86" description="Eq. (26): amplitude of the sine of q2 (tunable until arm_t0)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad" start="1.0471975511965976"/>
    </ScalarVariable>
    <ScalarVariable name="arm_q2_omega" valueReference="87" description="Eq. (26): angular frequency of the sine of q2 (tunable until arm_t0)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad/s" start="0.3141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="arm_q3_bias" valueReference="88" description="Eq. (26): constant part of q3 (also its value before arm_t0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="-1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="arm_q3_amplitude" valueReference="89" description="Eq. (26): amplitude of the sine of q3 (tunable until arm_t0)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm_q3_omega" valueReference="90" description="Eq. (26): angular frequency of the sine of q3 (tunable until arm_t0)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm_q4_bias" valueReference="91" description="Eq. (26): constant part of q4 (also its value before arm_t0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm_q4_amplitude" valueReference="92" description="Eq. (26): amplitude of the sine of q4 (tunable until arm_t0)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="arm_q4_omega" valueReference="93" description="Eq. (26): angular frequency of the sine of q4 (tunable until arm_t0)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="F" valueReference="94" description="Total rotor thrust along body -e3 (start: hover thrust m_UAM g)" causality="input" variability="continuous">
      <Real unit="N" start="32.89293"/>
    </ScalarVariable>
    <ScalarVariable name="tau_x" valueReference="95" description="Rotor torque, body x (FRD)" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_y" valueReference="96" description="Rotor torque, body y (FRD)" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_z" valueReference="97" description="Rotor torque, body z (FRD)" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q1_in" valueReference="98" description="Joint angle q1 at currentCommunicationPoint (arm_source = 1)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd1_in" valueReference="99" description="Joint rate of q1 at currentCommunicationPoint (arm_source = 1)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qdd1_in" valueReference="100" description="Joint acceleration of q1, held over the step (arm_source = 1)" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q2_in" valueReference="101" description="Joint angle q2 at currentCommunicationPoint (arm_source = 1)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd2_in" valueReference="102" description="Joint rate of q2 at currentCommunicationPoint (arm_source = 1)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qdd2_in" valueReference="103" description="Joint acceleration of q2, held over the step (arm_source = 1)" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q3_in" valueReference="104" description="Joint angle q3 at currentCommunicationPoint (arm_source = 1)" causality="input" variability="continuous">
      <Real unit="rad" start="-1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="qd3_in" valueReference="105" description="Joint rate of q3 at currentCommunicationPoint (arm_source = 1)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qdd3_in" valueReference="106" description="Joint acceleration of q3, held over the step (arm_source = 1)" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q4_in" valueReference="107" description="Joint angle q4 at currentCommunicationPoint (arm_source = 1)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qd4_in" valueReference="108" description="Joint rate of q4 at currentCommunicationPoint (arm_source = 1)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="qdd4_in" valueReference="109" description="Joint acceleration of q4, held over the step (arm_source = 1)" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="x" valueReference="110" description="Position of O, world north (NED)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="111" description="Position of O, world east (NED)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="z" valueReference="112" description="Position of O, world down (NED)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="vx" valueReference="113" description="Velocity of O, world north (NED)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="vy" valueReference="114" description="Velocity of O, world east (NED)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="vz" valueReference="115" description="Velocity of O, world down (NED)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="phi" valueReference="116" description="Roll (ZYX Euler)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta" valueReference="117" description="Pitch (ZYX Euler)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="psi" valueReference="118" description="Yaw (ZYX Euler)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="p" valueReference="119" description="Body roll rate (FRD)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="q" valueReference="120" description="Body pitch rate (FRD)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="r" valueReference="121" description="Body yaw rate (FRD)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="q1" valueReference="122" description="Joint angle q1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q2" valueReference="123" description="Joint angle q2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q3" valueReference="124" description="Joint angle q3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q4" valueReference="125" description="Joint angle q4" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="F_cd_x" valueReference="126" description="Coupling force F_cd, world north (form 8)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="F_cd_y" valueReference="127" description="Coupling force F_cd, world east (form 8)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="F_cd_z" valueReference="128" description="Coupling force F_cd, world down (form 8)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="tau_cd_x" valueReference="129" description="Coupling torque tau_cd, body x (form 8)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_cd_y" valueReference="130" description="Coupling torque tau_cd, body y (form 8)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_cd_z" valueReference="131" description="Coupling torque tau_cd, body z (form 8)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="r_oc_x" valueReference="132" description="O to system COM, body x (eq. 6)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="r_oc_y" valueReference="133" description="O to system COM, body y (eq. 6)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="r_oc_z" valueReference="134" description="O to system COM, body z (eq. 6)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="momentum_x" valueReference="135" description="Total linear momentum, world north" causality="local" variability="continuous" initial="calculated">
      <Real unit="N.s"/>
    </ScalarVariable>
    <ScalarVariable name="momentum_y" valueReference="136" description="Total linear momentum, world east" causality="local" variability="continuous" initial="calculated">
      <Real unit="N.s"/>
    </ScalarVariable>
    <ScalarVariable name="momentum_z" valueReference="137" description="Total linear momentum, world down" causality="local" variability="continuous" initial="calculated">
      <Real unit="N.s"/>
    </ScalarVariable>
    <ScalarVariable name="angular_momentum_x" valueReference="138" description="Total angular momentum about the world origin, north" causality="local" variability="continuous" initial="calculated">
      <Real unit="N.m.s"/>
    </ScalarVariable>
    <ScalarVariable name="angular_momentum_y" valueReference="139" description="Total angular momentum about the world origin, east" causality="local" variability="continuous" initial="calculated">
      <Real unit="N.m.s"/>
    </ScalarVariable>
    <ScalarVariable name="angular_momentum_z" valueReference="140" description="Total angular momentum about the world origin, down" causality="local" variability="continuous" initial="calculated">
      <Real unit="N.m.s"/>
    </ScalarVariable>
    <ScalarVariable name="state_x" valueReference="141" description="ME state: position of O, world north (NED)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="der(state_x)" valueReference="142" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="142"/>
    </ScalarVariable>
    <ScalarVariable name="state_y" valueReference="143" description="ME state: position of O, world east (NED)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="der(state_y)" valueReference="144" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="144"/>
    </ScalarVariable>
    <ScalarVariable name="state_z" valueReference="145" description="ME state: position of O, world down (NED)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="der(state_z)" valueReference="146" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="146"/>
    </ScalarVariable>
    <ScalarVariable name="state_vx" valueReference="147" description="ME state: velocity of O, world north (NED)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="der(state_vx)" valueReference="148" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="148"/>
    </ScalarVariable>
    <ScalarVariable name="state_vy" valueReference="149" description="ME state: velocity of O, world east (NED)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="der(state_vy)" valueReference="150" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="150"/>
    </ScalarVariable>
    <ScalarVariable name="state_vz" valueReference="151" description="ME state: velocity of O, world down (NED)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="der(state_vz)" valueReference="152" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="152"/>
    </ScalarVariable>
    <ScalarVariable name="state_qw" valueReference="153" description="ME state: quaternion world_from_body, scalar part" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="der(state_qw)" valueReference="154" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="154"/>
    </ScalarVariable>
    <ScalarVariable name="state_qx" valueReference="155" description="ME state: quaternion world_from_body, x part" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="der(state_qx)" valueReference="156" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="156"/>
    </ScalarVariable>
    <ScalarVariable name="state_qy" valueReference="157" description="ME state: quaternion world_from_body, y part" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="der(state_qy)" valueReference="158" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="158"/>
    </ScalarVariable>
    <ScalarVariable name="state_qz" valueReference="159" description="ME state: quaternion world_from_body, z part" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="der(state_qz)" valueReference="160" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="160"/>
    </ScalarVariable>
    <ScalarVariable name="state_p" valueReference="161" description="ME state: body roll rate (FRD)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="der(state_p)" valueReference="162" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="162"/>
    </ScalarVariable>
    <ScalarVariable name="state_q" valueReference="163" description="ME state: body pitch rate (FRD)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="der(state_q)" valueReference="164" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="164"/>
    </ScalarVariable>
    <ScalarVariable name="state_r" valueReference="165" description="ME state: body yaw rate (FRD)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="der(state_r)" valueReference="166" description="Time derivative of the ME state" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="166"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120"/>
      <Unknown index="121"/>
      <Unknown index="122"/>
      <Unknown index="123"/>
      <Unknown index="124"/>
      <Unknown index="125"/>
      <Unknown index="126"/>
      <Unknown index="127"/>
      <Unknown index="128"/>
      <Unknown index="129"/>
      <Unknown index="130"/>
      <Unknown index="131"/>
      <Unknown index="132"/>
      <Unknown index="133"/>
      <Unknown index="134"/>
      <Unknown index="135"/>
    </Outputs>
    <Derivatives>
      <Unknown index="143"/>
      <Unknown index="145"/>
      <Unknown index="147"/>
      <Unknown index="149"/>
      <Unknown index="151"/>
      <Unknown index="153"/>
      <Unknown index="155"/>
      <Unknown index="157"/>
      <Unknown index="159"/>
      <Unknown index="161"/>
      <Unknown index="163"/>
      <Unknown index="165"/>
      <Unknown index="167"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120"/>
      <Unknown index="121"/>
      <Unknown index="122"/>
      <Unknown index="123"/>
      <Unknown index="124"/>
      <Unknown index="125"/>
      <Unknown index="126"/>
      <Unknown index="127"/>
      <Unknown index="128"/>
      <Unknown index="129"/>
      <Unknown index="130"/>
      <Unknown index="131"/>
      <Unknown index="132"/>
      <Unknown index="133"/>
      <Unknown index="134"/>
      <Unknown index="135"/>
      <Unknown index="142"/>
      <Unknown index="143"/>
      <Unknown index="144"/>
      <Unknown index="145"/>
      <Unknown index="146"/>
      <Unknown index="147"/>
      <Unknown index="148"/>
      <Unknown index="149"/>
      <Unknown index="150"/>
      <Unknown index="151"/>
      <Unknown index="152"/>
      <Unknown index="153"/>
      <Unknown index="154"/>
      <Unknown index="155"/>
      <Unknown index="156"/>
      <Unknown index="157"/>
      <Unknown index="158"/>
      <Unknown index="159"/>
      <Unknown index="160"/>
      <Unknown index="161"/>
      <Unknown index="162"/>
      <Unknown index="163"/>
      <Unknown index="164"/>
      <Unknown index="165"/>
      <Unknown index="166"/>
      <Unknown index="167"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
