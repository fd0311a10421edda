<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ReliefValvePressure" guid="{737be97a-ce2a-b434-ad18-7aa6b7845cd2}" description="Direct spring-loaded relief valve driven by its inlet and back pressure (SI; Co-Simulation, inputs held over a step): valve flow, lift and mode out" version="0.1.0" generationTool="relief_valve 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="ReliefValvePressure" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false" canHandleVariableCommunicationStepSize="true"/>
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
    <SimpleType name="Mode" description="where the plug is">
      <Enumeration>
        <Item name="flight" value="0" description="off the seat"/>
        <Item name="stick" value="1" description="resting on the seat"/>
      </Enumeration>
    </SimpleType>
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
    <ScalarVariable name="time" valueReference="0" description="simulation time" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="mass" valueReference="1" description="moving mass m: plug plus about a third of the spring (&gt; 0; illustrative)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="stiffness" valueReference="2" description="spring stiffness k (&gt; 0; illustrative)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" start="1e4"/>
    </ScalarVariable>
    <ScalarVariable name="damping" valueReference="3" description="viscous damping c (&gt;= 0; illustrative: gives kappa = 1.25)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" start="28"/>
    </ScalarVariable>
    <ScalarVariable name="set_pressure" valueReference="4" description="set pressure p_set = k*x0/A (&gt; 0; illustrative)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="bar" start="5e5"/>
    </ScalarVariable>
    <ScalarVariable name="seat_diameter" valueReference="5" description="seat diameter D; the pressure acts on A = pi*D^2/4 (&gt; 0; illustrative)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="discharge_coefficient" valueReference="6" description="discharge coefficient Cd of the annular curtain (0 &lt; Cd &lt;= 1; illustrative)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.7"/>
    </ScalarVariable>
    <ScalarVariable name="density" valueReference="7" description="fluid density rho (&gt; 0; water)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" start="1e3"/>
    </ScalarVariable>
    <ScalarVariable name="restitution" valueReference="8" description="coefficient of restitution r at the seat (0 &lt; r &lt; 1; model.md)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.8"/>
    </ScalarVariable>
    <ScalarVariable name="bypass_tolerance" valueReference="9" description="tolerance epsilon of the chatter bypass test, in the scaled variables (&gt; 0; model.md)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="1e-6"/>
    </ScalarVariable>
    <ScalarVariable name="rtol" valueReference="12" description="relative tolerance of the internal solver (Co-Simulation)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="1e-10"/>
    </ScalarVariable>
    <ScalarVariable name="atol" valueReference="13" description="absolute tolerance of the internal solver, in the scaled variables (Co-Simulation)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="1e-12"/>
    </ScalarVariable>
    <ScalarVariable name="kappa" valueReference="20" description="dimensionless damping c/sqrt(k*m)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="delta" valueReference="21" description="dimensionless precompression x0/x_ref (10 by the convention x_ref = x0/10)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="r" valueReference="23" description="restitution (unchanged by the scaling)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="t_ref" valueReference="24" description="time scale sqrt(m/k)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="s" displayUnit="ms"/>
    </ScalarVariable>
    <ScalarVariable name="x_ref" valueReference="25" description="length scale x0/10" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="p_ref" valueReference="26" description="pressure scale k*x_ref/A" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="q_ref" valueReference="27" description="flow scale Cq*x_ref*sqrt(p_ref), Cq = Cd*pi*D*sqrt(2/rho)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m3/s" displayUnit="l/min"/>
    </ScalarVariable>
    <ScalarVariable name="precompression" valueReference="28" description="spring precompression x0 = p_set*A/k" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="inlet_pressure" valueReference="31" description="pressure at the valve inlet, held over each step" causality="input" variability="continuous">
      <Real unit="Pa" displayUnit="bar" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="back_pressure" valueReference="32" description="pressure at the valve outlet, held over each step" causality="input" variability="continuous">
      <Real unit="Pa" displayUnit="bar" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="valve_flow" valueReference="50" description="valve flow Qv = Cq*x*sqrt(p - p_back) (none backwards)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s" displayUnit="l/min"/>
    </ScalarVariable>
    <ScalarVariable name="vented_volume" valueReference="55" description="volume vented since initialization, the integral of valve_flow" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3" displayUnit="l"/>
    </ScalarVariable>
    <ScalarVariable name="mean_flow" valueReference="56" description="mean of valve_flow over the last communication step (valve_flow before the first); at a TLM port with cavitation on, the mean flow out of the line: plus the vapour cavity&apos;s refilling, less its growth" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s" displayUnit="l/min"/>
    </ScalarVariable>
    <ScalarVariable name="lift" valueReference="40" description="plug lift x above the seat (&gt;= 0)" causality="output" variability="continuous" initial="exact">
      <Real unit="m" displayUnit="mm" start="0" nominal="4e-6"/>
    </ScalarVariable>
    <ScalarVariable name="velocity" valueReference="41" description="plug velocity v" causality="output" variability="continuous" initial="exact">
      <Real unit="m/s" displayUnit="mm/s" start="0" nominal="0.0176"/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="51" description="flight (off the seat) or stick (resting on the seat)" causality="output" variability="discrete" initial="calculated">
      <Enumeration declaredType="Mode"/>
    </ScalarVariable>
    <ScalarVariable name="impact_count" valueReference="52" description="number of ordinary impacts so far" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="bypass_count" valueReference="53" description="number of chatter bypasses so far" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="release_count" valueReference="54" description="number of releases from the seat so far" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="last_impact_time" valueReference="58" description="time of the last ordinary impact (the one impact_count counts); the initialization time before the first" causality="output" variability="discrete" initial="calculated">
      <Real unit="s" displayUnit="ms"/>
    </ScalarVariable>
    <ScalarVariable name="last_bypass_time" valueReference="59" description="time of the last chatter bypass (entering stick); the initialization time before the first" causality="output" variability="discrete" initial="calculated">
      <Real unit="s" displayUnit="ms"/>
    </ScalarVariable>
    <ScalarVariable name="last_release_time" valueReference="62" description="time of the last release from the seat; the initialization time before the first" causality="output" variability="discrete" initial="calculated">
      <Real unit="s" displayUnit="ms"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="23" dependencies="21 22 26"/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
