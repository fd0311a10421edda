<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="ReliefValvePressure" instantiationToken="{9c7842a7-cf42-99ce-cd44-3d3cd3f3d557}" description="Direct spring-loaded relief valve driven by its inlet and back pressure (SI; Co-Simulation, inputs held over a step): valve flow, lift and mode out" version="0.1.0" generationTool="relief_valve 0.1.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="ReliefValvePressure" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" canHandleVariableCommunicationStepSize="true" hasEventMode="true" mightReturnEarlyFromDoStep="true"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1e3" offset="0"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1e3" offset="0"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="mm/s" factor="1e3" offset="0"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
      <DisplayUnit name="l" factor="1e3" offset="0"/>
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
      <DisplayUnit name="l/min" factor="6e4" offset="0"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="bar" factor="1e-5" offset="0"/>
    </Unit>
    <Unit name="Pa/s">
      <BaseUnit kg="1" m="-1" s="-3"/>
      <DisplayUnit name="bar/s" factor="1e-5" offset="0"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="Pa.s/m3">
      <BaseUnit kg="1" m="-4" s="-1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="Mode" description="where the plug is">
      <Item name="flight" value="0" description="off the seat (and off the stop)"/>
      <Item name="stick" value="1" description="resting on the seat"/>
      <Item name="at_stop" value="2" description="resting against the lift stop"/>
    </EnumerationType>
    <EnumerationType name="Switch" description="a feature of the valve, off or on">
      <Item name="off" value="0" description="the feature is absent (its value parameters are kept but unused)"/>
      <Item name="on" value="1" description="the feature is present, with its value parameters"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Impacts, bypasses, releases and the steps that contain them"/>
    <Category name="logStatusWarning" description="Calls that return a warning"/>
    <Category name="logStatusError" description="Calls that return an error (on unless switched off)"/>
    <Category name="logStatusFatal" description="Calls that return a fatal error (on unless switched off)"/>
    <Category name="logAll" description="Every call into the FMU"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="0.05" tolerance="1e-10" stepSize="1e-5"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="mass" valueReference="1" description="moving mass m: plug plus about a third of the spring (&gt; 0; illustrative)" causality="parameter" variability="fixed" initial="exact" unit="kg" start="0.05"/>
    <Float64 name="stiffness" valueReference="2" description="spring stiffness k (&gt; 0; illustrative)" causality="parameter" variability="fixed" initial="exact" unit="N/m" start="1e4"/>
    <Float64 name="damping" valueReference="3" description="viscous damping c (&gt;= 0; illustrative: gives kappa = 1.25)" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" start="28"/>
    <Float64 name="set_pressure" valueReference="4" description="set pressure p_set = k*x0/A (&gt; 0; illustrative)" causality="parameter" variability="fixed" initial="exact" unit="Pa" displayUnit="bar" start="5e5"/>
    <Float64 name="seat_diameter" valueReference="5" description="seat diameter D; the pressure acts on A = pi*D^2/4 (&gt; 0; illustrative)" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0.01"/>
    <Float64 name="discharge_coefficient" valueReference="6" description="discharge coefficient Cd of the annular curtain (0 &lt; Cd &lt;= 1; illustrative)" causality="parameter" variability="fixed" initial="exact" unit="1" start="0.7"/>
    <Float64 name="density" valueReference="7" description="fluid density rho (&gt; 0; water)" causality="parameter" variability="fixed" initial="exact" unit="kg/m3" start="1e3"/>
    <Float64 name="restitution" valueReference="8" description="coefficient of restitution r at the seat (0 &lt; r &lt; 1; model.md)" causality="parameter" variability="fixed" initial="exact" unit="1" start="0.8"/>
    <Float64 name="bypass_tolerance" valueReference="9" description="tolerance epsilon of the chatter bypass test, in the scaled variables (&gt; 0; model.md)" causality="parameter" variability="fixed" initial="exact" unit="1" start="1e-6"/>
    <Float64 name="rtol" valueReference="12" description="relative tolerance of the internal solver (Co-Simulation)" causality="parameter" variability="fixed" initial="exact" unit="1" start="1e-10"/>
    <Float64 name="atol" valueReference="13" description="absolute tolerance of the internal solver, in the scaled variables (Co-Simulation)" causality="parameter" variability="fixed" initial="exact" unit="1" start="1e-12"/>
    <Float64 name="kappa" valueReference="20" description="dimensionless damping c/sqrt(k*m)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="1"/>
    <Float64 name="delta" valueReference="21" description="dimensionless precompression x0/x_ref (10 by the convention x_ref = x0/10)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="1"/>
    <Float64 name="r" valueReference="23" description="restitution (unchanged by the scaling)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="1"/>
    <Float64 name="t_ref" valueReference="24" description="time scale sqrt(m/k)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="s" displayUnit="ms"/>
    <Float64 name="x_ref" valueReference="25" description="length scale x0/10" causality="calculatedParameter" variability="fixed" initial="calculated" unit="m" displayUnit="mm"/>
    <Float64 name="p_ref" valueReference="26" description="pressure scale k*x_ref/A" causality="calculatedParameter" variability="fixed" initial="calculated" unit="Pa" displayUnit="bar"/>
    <Float64 name="q_ref" valueReference="27" description="flow scale Cq*x_ref*sqrt(p_ref), Cq = Cd*pi*D*sqrt(2/rho)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="m3/s" displayUnit="l/min"/>
    <Float64 name="precompression" valueReference="28" description="spring precompression x0 = p_set*A/k" causality="calculatedParameter" variability="fixed" initial="calculated" unit="m" displayUnit="mm"/>
    <Enumeration name="lift_stop" valueReference="80" description="whether the plug has a lift stop at max_lift (off: the thesis valve, no stop)" causality="parameter" variability="fixed" initial="exact" declaredType="Switch" start="0"/>
    <Float64 name="max_lift" valueReference="81" description="lift stop x_max (&gt; 0), used with lift_stop = on; also the scale of y = x/max_lift in f and Cd" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0.01"/>
    <Float64 name="stop_restitution" valueReference="82" description="coefficient of restitution r_s at the lift stop (0 &lt; r_s &lt; 1)" causality="parameter" variability="fixed" initial="exact" unit="1" start="0.8"/>
    <Float64 name="area_coefficient_1" valueReference="83" description="a1 of the effective-area factor f = 1 + a1*y + a2*y^2 + a3*y^3 (needs lift_stop = on; f &gt; 0 on [0, max_lift])" causality="parameter" variability="fixed" initial="exact" unit="1" start="0"/>
    <Float64 name="area_coefficient_2" valueReference="84" description="a2 of the effective-area factor (needs lift_stop = on)" causality="parameter" variability="fixed" initial="exact" unit="1" start="0"/>
    <Float64 name="area_coefficient_3" valueReference="85" description="a3 of the effective-area factor (needs lift_stop = on)" causality="parameter" variability="fixed" initial="exact" unit="1" start="0"/>
    <Enumeration name="area_capped" valueReference="86" description="whether the effective-area factor is capped at area_cap (off: no cap)" causality="parameter" variability="fixed" initial="exact" declaredType="Switch" start="0"/>
    <Float64 name="area_cap" valueReference="87" description="cap f_max of the effective-area factor (&gt;= 1), used with area_capped = on" causality="parameter" variability="fixed" initial="exact" unit="1" start="2"/>
    <Float64 name="discharge_coefficient_1" valueReference="88" description="b1 of the discharge coefficient Cd = b0 + b1*y + b2*y^2, b0 = discharge_coefficient (needs lift_stop = on; Cd &gt; 0 on [0, max_lift])" causality="parameter" variability="fixed" initial="exact" unit="1" start="0"/>
    <Float64 name="discharge_coefficient_2" valueReference="89" description="b2 of the discharge coefficient (needs lift_stop = on)" causality="parameter" variability="fixed" initial="exact" unit="1" start="0"/>
    <Float64 name="y1_max" valueReference="90" description="scaled lift stop max_lift/x_ref (the stop with lift_stop = on)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="1"/>
    <Float64 name="inlet_pressure" valueReference="31" description="pressure at the valve inlet, held over each step" causality="input" variability="continuous" unit="Pa" displayUnit="bar" start="0"/>
    <Float64 name="back_pressure" valueReference="32" description="pressure at the valve outlet, held over each step" causality="input" variability="continuous" unit="Pa" displayUnit="bar" start="0"/>
    <Float64 name="valve_flow" valueReference="50" description="valve flow Qv = Cq*x*sqrt(p - p_back) (none backwards)" causality="output" variability="continuous" initial="calculated" unit="m3/s" displayUnit="l/min"/>
    <Float64 name="vented_volume" valueReference="55" description="volume vented since initialization, the integral of valve_flow" causality="output" variability="continuous" initial="calculated" unit="m3" displayUnit="l"/>
    <Float64 name="mean_flow" valueReference="56" description="mean of valve_flow over the last communication step (valve_flow before the first); at a TLM port with cavitation on, the mean flow out of the line: plus the vapour cavity&apos;s refilling, less its growth" causality="output" variability="continuous" initial="calculated" unit="m3/s" displayUnit="l/min"/>
    <Float64 name="lift" valueReference="40" description="plug lift x above the seat (&gt;= 0)" causality="output" variability="continuous" initial="exact" unit="m" displayUnit="mm" start="0" nominal="4e-6"/>
    <Float64 name="velocity" valueReference="41" description="plug velocity v" causality="output" variability="continuous" initial="exact" unit="m/s" displayUnit="mm/s" start="0" nominal="0.0176"/>
    <Enumeration name="mode" valueReference="51" description="flight (off the seat and the stop), stick (resting on the seat) or at_stop (resting against the lift stop)" causality="output" variability="discrete" initial="calculated" declaredType="Mode"/>
    <Int32 name="impact_count" valueReference="52" description="number of ordinary impacts so far" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="bypass_count" valueReference="53" description="number of chatter bypasses so far" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="release_count" valueReference="54" description="number of releases from the seat so far" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="last_impact_time" valueReference="58" description="time of the last ordinary impact (the one impact_count counts); the initialization time before the first" causality="output" variability="discrete" initial="calculated" unit="s" displayUnit="ms"/>
    <Float64 name="last_bypass_time" valueReference="59" description="time of the last chatter bypass (entering stick); the initialization time before the first" causality="output" variability="discrete" initial="calculated" unit="s" displayUnit="ms"/>
    <Float64 name="last_release_time" valueReference="62" description="time of the last release from the seat; the initialization time before the first" causality="output" variability="discrete" initial="calculated" unit="s" displayUnit="ms"/>
    <Int32 name="stop_impact_count" valueReference="91" description="number of ordinary impacts at the lift stop so far (impact_count counts the seat&apos;s)" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="stop_bypass_count" valueReference="92" description="number of chatter bypasses at the lift stop (entering at_stop) so far" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="stop_release_count" valueReference="93" description="number of releases from the lift stop so far" causality="output" variability="discrete" initial="calculated"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="50" dependencies="31 32 40"/>
    <Output valueReference="55" dependencies=""/>
    <Output valueReference="56" dependencies=""/>
    <Output valueReference="40"/>
    <Output valueReference="41"/>
    <Output valueReference="51"/>
    <Output valueReference="52"/>
    <Output valueReference="53"/>
    <Output valueReference="54"/>
    <Output valueReference="58" dependencies=""/>
    <Output valueReference="59" dependencies=""/>
    <Output valueReference="62" dependencies=""/>
    <Output valueReference="91"/>
    <Output valueReference="92"/>
    <Output valueReference="93"/>
    <InitialUnknown valueReference="20"/>
    <InitialUnknown valueReference="21"/>
    <InitialUnknown valueReference="23"/>
    <InitialUnknown valueReference="24"/>
    <InitialUnknown valueReference="25"/>
    <InitialUnknown valueReference="26"/>
    <InitialUnknown valueReference="27"/>
    <InitialUnknown valueReference="28"/>
    <InitialUnknown valueReference="90"/>
    <InitialUnknown valueReference="50"/>
    <InitialUnknown valueReference="55"/>
    <InitialUnknown valueReference="56"/>
    <InitialUnknown valueReference="51"/>
    <InitialUnknown valueReference="52"/>
    <InitialUnknown valueReference="53"/>
    <InitialUnknown valueReference="54"/>
    <InitialUnknown valueReference="58"/>
    <InitialUnknown valueReference="59"/>
    <InitialUnknown valueReference="62"/>
    <InitialUnknown valueReference="91"/>
    <InitialUnknown valueReference="92"/>
    <InitialUnknown valueReference="93"/>
  </ModelStructure>
</fmiModelDescription>
