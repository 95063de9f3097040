<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="rubsim" guid="{4a1150fc-86cc-8dc5-bf6f-69b20687fa10}" description="Counter-rotating dual rotor with inter-shaft rub (the PROPOSAL parameter set): Timoshenko FE, coupled bending-torsion, rub contact with Coulomb friction, Newmark-beta" author="rubsim" version="0.1.0" generationTool="rubsim 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="rubsim" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="um" factor="1000000.0"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
    </Unit>
    <Unit name="kg.m">
      <BaseUnit kg="1" m="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: illegal call sequences, invalid values, failed steps"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logCalls" description="FMI function calls"/>
    <Category name="logEvents" description="What the model does: building the model, stepping statistics"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="1.0" stepSize="0.0001"/>
  <ModelVariables>
    <ScalarVariable name="lpr_speed" valueReference="0" description="LPR speed Ω_L (signed, +z); held over a communication step, or ramped with its derivative" causality="input" variability="continuous">
      <Real start="586.4306286700946" unit="rad/s" displayUnit="rpm" min="-10471.975511965977" max="10471.975511965977"/>
    </ScalarVariable>
    <ScalarVariable name="hpr_speed" valueReference="1" description="HPR speed Ω_H (signed; negative counter-rotates); used only when hpr_speed_from_ratio is false" causality="input" variability="continuous">
      <Real start="-703.7167544041135" unit="rad/s" displayUnit="rpm" min="-10471.975511965977" max="10471.975511965977"/>
    </ScalarVariable>
    <ScalarVariable name="rotor_file" valueReference="10" description="Rotor configuration (TOML): a file name in the FMU&apos;s resources/ or an absolute path; its disks, rub sections and supports must be those of this FMU&apos;s variables" causality="parameter" variability="fixed" initial="exact">
      <String start="default.toml"/>
    </ScalarVariable>
    <ScalarVariable name="speed_ratio" valueReference="11" description="Ω_H / Ω_L when hpr_speed_from_ratio (rotor file: speed_ratio)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-1.2" min="-10.0" max="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="hpr_speed_from_ratio" valueReference="12" description="true: Ω_H = speed_ratio · Ω_L; false: Ω_H is the hpr_speed input" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="friction_coefficient" valueReference="13" description="Coulomb friction μ of the rub section (rotor file: rub.friction_coefficient)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.1" min="0.0" max="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="coating_modulus" valueReference="14" description="Elastic modulus of the HPR coating of the rub section (rotor file: rub.coating_youngs_modulus_pa)" causality="parameter" variability="fixed" initial="exact">
      <Real start="10000000000.0" unit="Pa" min="1000000.0" max="1200000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="clearance" valueReference="15" description="Radial clearance ΔR of the rub section; the seal follows it inside the HPR bore unless the rotor file fixes rub.seal_radius_m (rotor file: rub.clearance_m)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.00012" unit="m" min="1e-7" max="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="hysteresis_restitution" valueReference="25" description="Restitution c_e of the Lankarani–Nikravesh contact damping of the rub section; 1 is purely elastic contact (rotor file: rub.hysteresis_restitution)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.0" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="unbalance_D1" valueReference="16" description="Unbalance m·e of disk D1, on whichever rotor carries it (rotor file: disks[D1].unbalance_kg_m)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0001" unit="kg.m" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="unbalance_D2" valueReference="17" description="Unbalance m·e of disk D2, on whichever rotor carries it (rotor file: disks[D2].unbalance_kg_m)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.00015" unit="kg.m" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="unbalance_D3" valueReference="18" description="Unbalance m·e of disk D3, on whichever rotor carries it (rotor file: disks[D3].unbalance_kg_m)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.00015" unit="kg.m" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="unbalance_D4" valueReference="19" description="Unbalance m·e of disk D4, on whichever rotor carries it (rotor file: disks[D4].unbalance_kg_m)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0001" unit="kg.m" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="shaft_damping" valueReference="20" description="Stiffness-proportional Rayleigh damping β of the shafts (rotor file: damping.stiffness_proportional_s)" causality="parameter" variability="fixed" initial="exact">
      <Real start="9e-5" unit="s" min="0.0" max="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="time_step" valueReference="21" description="Largest internal Newmark step; fmi2DoStep takes equal substeps up to it (and shorter ones where Newton needs them)" causality="parameter" variability="fixed" initial="exact">
      <Real start="2e-5" unit="s" min="1e-7" max="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="newmark_gamma" valueReference="22" description="Newmark γ (rotor file: integrator.newmark_gamma)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.5" min="0.5" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="newmark_beta" valueReference="23" description="Newmark β (rotor file: integrator.newmark_beta)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.25" min="0.25" max="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="rub_window" valueReference="24" description="Window over which each rub section&apos;s state judges the rub type" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.05" unit="s" min="1e-5" max="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="reduced_order_model" valueReference="26" description="true: integrate the Craig–Bampton reduction (disk and rub nodes physical); false: the full model (rotor file: integrator.reduction)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="reduction_cutoff" valueReference="27" description="Highest fixed-interface mode the reduced-order model keeps (rotor file: integrator.reduction_cutoff_hz)" causality="parameter" variability="fixed" initial="exact">
      <Real start="2000.0" unit="Hz" min="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="D1_x" valueReference="100" description="Disk D1 (LPR in the packaged rotor): x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <ScalarVariable name="D1_y" valueReference="101" description="Disk D1 (LPR in the packaged rotor): y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <ScalarVariable name="D1_theta_z" valueReference="102" description="Disk D1 (LPR in the packaged rotor): twist θz relative to its rotor&apos;s drive" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="D2_x" valueReference="103" description="Disk D2 (HPR in the packaged rotor): x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <ScalarVariable name="D2_y" valueReference="104" description="Disk D2 (HPR in the packaged rotor): y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <ScalarVariable name="D2_theta_z" valueReference="105" description="Disk D2 (HPR in the packaged rotor): twist θz relative to its rotor&apos;s drive" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="D3_x" valueReference="106" description="Disk D3 (HPR in the packaged rotor): x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <ScalarVariable name="D3_y" valueReference="107" description="Disk D3 (HPR in the packaged rotor): y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <ScalarVariable name="D3_theta_z" valueReference="108" description="Disk D3 (HPR in the packaged rotor): twist θz relative to its rotor&apos;s drive" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="D4_x" valueReference="109" description="Disk D4 (LPR in the packaged rotor): x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <ScalarVariable name="D4_y" valueReference="110" description="Disk D4 (LPR in the packaged rotor): y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <ScalarVariable name="D4_theta_z" valueReference="111" description="Disk D4 (LPR in the packaged rotor): twist θz relative to its rotor&apos;s drive" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="rub_lpr_x" valueReference="112" description="Rub section rub, its LPR node: x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <ScalarVariable name="rub_lpr_y" valueReference="113" description="Rub section rub, its LPR node: y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <ScalarVariable name="rub_lpr_theta_z" valueReference="114" description="Rub section rub, its LPR node: twist θz" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="rub_hpr_x" valueReference="115" description="Rub section rub, its HPR node: x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <ScalarVariable name="rub_hpr_y" valueReference="116" description="Rub section rub, its HPR node: y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <ScalarVariable name="rub_hpr_theta_z" valueReference="117" description="Rub section rub, its HPR node: twist θz" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="rub_normal_force" valueReference="120" description="Normal force F_n of rub section rub" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="rub_friction_force" valueReference="121" description="Friction force μ F_n of rub section rub (signed along the slip)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="rub_lpr_torque" valueReference="122" description="Friction torque of rub section rub on the LPR about +z (of the sign opposite to the slip)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="rub_hpr_torque" valueReference="123" description="Friction torque of rub section rub on the HPR about +z (of the sign opposite to the slip)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="rub_penetration" valueReference="124" description="Penetration δ = r − ΔR of rub section rub (negative: open clearance)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <ScalarVariable name="rub_radial_displacement" valueReference="125" description="Relative radial displacement r of the nodes of rub section rub" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <ScalarVariable name="B1_force_x" valueReference="500000" description="Force of support B1 on its first node (the shaft&apos;s), along x" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="B1_force_y" valueReference="500001" description="Force of support B1 on its first node (the shaft&apos;s), along y" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="B4_force_x" valueReference="500002" description="Force of support B4 on its first node (the shaft&apos;s), along x" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="B4_force_y" valueReference="500003" description="Force of support B4 on its first node (the shaft&apos;s), along y" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="B2_force_x" valueReference="500004" description="Force of support B2 on its first node (the shaft&apos;s), along x" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="B2_force_y" valueReference="500005" description="Force of support B2 on its first node (the shaft&apos;s), along y" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="B3_force_x" valueReference="500006" description="Force of support B3 on its first node (the shaft&apos;s), along x" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="B3_force_y" valueReference="500007" description="Force of support B3 on its first node (the shaft&apos;s), along y" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="lpr_angle" valueReference="126" description="LPR rotation angle Θ_L = ∫Ω_L dt" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="hpr_angle" valueReference="127" description="HPR rotation angle Θ_H = ∫Ω_H dt" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="rub_state" valueReference="130" description="Rub type of rub section rub over the last rub_window: 0 none, 1 intermittent, 2 continuous" causality="output" variability="discrete" initial="calculated">
      <Integer min="0" max="2"/>
    </ScalarVariable>
    <ScalarVariable name="rub_contact" valueReference="131" description="The nodes of rub section rub are in contact now" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="newton_iterations" valueReference="132" description="Newton iterations of the last internal step (a diagnostic)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
