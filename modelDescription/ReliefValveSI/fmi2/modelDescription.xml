<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ReliefValveSI" guid="{c81ee4a0-2446-3ce3-2f34-2243096bf68a}" description="Direct spring-loaded relief valve with its upstream volume, in SI units (pump flow in, pressure and valve flow out); the thesis model through the exact scaling x_ref = x0/10" version="0.1.0" generationTool="relief_valve 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="2">
  <ModelExchange modelIdentifier="ReliefValveSI" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true" completedIntegratorStepNotNeeded="true"/>
  <CoSimulation modelIdentifier="ReliefValveSI" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true" canHandleVariableCommunicationStepSize="true"/>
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
        <Item name="flight" value="0" description="off the seat (and off the stop)"/>
        <Item name="stick" value="1" description="resting on the seat"/>
        <Item name="at_stop" value="2" description="resting against the lift stop"/>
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
    <ScalarVariable name="bulk_modulus" valueReference="10" description="effective bulk modulus E of fluid and walls (&gt; 0; water)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="bar" start="2e9"/>
    </ScalarVariable>
    <ScalarVariable name="volume" valueReference="11" description="volume V upstream of the valve (&gt; 0; illustrative: gives beta = 20)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" displayUnit="l" start="3.9e-4"/>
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
    <ScalarVariable name="beta" valueReference="22" description="dimensionless compliance E*q_ref*t_ref/(V*p_ref)" causality="calculatedParameter" variability="fixed" initial="calculated">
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
    <ScalarVariable name="pump_flow" valueReference="30" description="pump flow Q into the volume (&gt;= 0; illustrative: 0.05 l/min, q = 0.01)" causality="input" variability="continuous">
      <Real unit="m3/s" displayUnit="l/min" start="8.333333333333333e-7"/>
    </ScalarVariable>
    <ScalarVariable name="lift" valueReference="40" description="plug lift x above the seat (&gt;= 0)" causality="output" variability="continuous" initial="exact">
      <Real unit="m" displayUnit="mm" start="0" nominal="4e-6"/>
    </ScalarVariable>
    <ScalarVariable name="velocity" valueReference="41" description="plug velocity v" causality="output" variability="continuous" initial="exact">
      <Real unit="m/s" displayUnit="mm/s" start="0" nominal="0.0176"/>
    </ScalarVariable>
    <ScalarVariable name="pressure" valueReference="42" description="pressure p in the volume (&gt;= 0); starts at set_pressure (release) unless set" causality="output" variability="continuous" initial="exact">
      <Real unit="Pa" displayUnit="bar" start="5e5" nominal="5e5"/>
    </ScalarVariable>
    <ScalarVariable name="der(lift)" valueReference="43" description="lift rate" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="25" nominal="0.0176"/>
    </ScalarVariable>
    <ScalarVariable name="der(velocity)" valueReference="44" description="plug acceleration" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="26" nominal="78.5"/>
    </ScalarVariable>
    <ScalarVariable name="der(pressure)" valueReference="45" description="pressure rate" causality="local" variability="continuous" initial="calculated">
      <Real unit="Pa/s" displayUnit="bar/s" derivative="27" nominal="2.2e7"/>
    </ScalarVariable>
    <ScalarVariable name="valve_flow" valueReference="50" description="valve flow Qv = Cq*x*sqrt(p)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s" displayUnit="l/min"/>
    </ScalarVariable>
    <ScalarVariable name="q" valueReference="29" description="pump flow in the scaled variables, Q/q_ref: the thesis&apos;s bifurcation parameter" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="51" description="flight (off the seat and the stop), stick (resting on the seat) or at_stop (resting against the lift stop)" causality="output" variability="discrete" initial="calculated">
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
    <ScalarVariable name="impact_indicator" valueReference="60" description="event indicator of impacts (as the thesis FMU&apos;s): lift over the last outgoing speed" causality="local" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="release_indicator" valueReference="61" description="event indicator of the release (as the thesis FMU&apos;s), scaled" causality="local" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="31" dependencies="25 27"/>
      <Unknown index="32" dependencies="24"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
    </Outputs>
    <Derivatives>
      <Unknown index="28" dependencies="26"/>
      <Unknown index="29" dependencies="25 26 27"/>
      <Unknown index="30" dependencies="24 25 27"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
