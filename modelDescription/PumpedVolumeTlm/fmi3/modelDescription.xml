<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="PumpedVolumeTlm" instantiationToken="{b71c77f5-42d1-af28-b8ce-012f820aa915}" description="Pump-fed compliant volume at the end of a TLM line: (V/E) p&apos; = Q - (p - c)/Zc, solved exactly" version="0.1.0" generationTool="relief_valve 0.1.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="PumpedVolumeTlm" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" canHandleVariableCommunicationStepSize="true" hasEventMode="false" mightReturnEarlyFromDoStep="false"/>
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
    <EnumerationType name="Cavitation" description="column separation at the vapour pressure (DVCM)">
      <Item name="off" value="0" description="the ideal liquid: pressure may fall without bound"/>
      <Item name="on" value="1" description="pressure floored at vapour_pressure - outlet_pressure (gauge), vapour cavities take up the flow"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Impacts, bypasses, releases and the steps that contain them"/>
    <Category name="logStatusWarning" description="Calls that return a warning"/>
    <Category name="logStatusError" description="Calls that return an error (on unless switched off)"/>
    <Category name="logStatusFatal" description="Calls that return a fatal error (on unless switched off)"/>
    <Category name="logAll" description="Every call into the FMU"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" tolerance="1e-10" stepSize="5e-4"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="simulation time" causality="independent" variability="continuous"/>
    <Float64 name="volume" valueReference="1" description="volume V (&gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="m3" start="5e-4"/>
    <Float64 name="bulk_modulus" valueReference="2" description="effective bulk modulus of fluid and walls E (&gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="Pa" start="2e9"/>
    <Float64 name="initial_pressure" valueReference="3" description="pressure at the start (gauge)" causality="parameter" variability="fixed" initial="exact" unit="Pa" start="0"/>
    <Float64 name="pump_flow" valueReference="4" description="pump flow Q into the volume" causality="input" variability="continuous" unit="m3/s" start="1e-4"/>
    <Float64 name="c" valueReference="6" description="wave variable of the line at this end" causality="input" variability="continuous" unit="Pa" start="0"/>
    <Float64 name="zc" valueReference="7" description="characteristic impedance of the line (&gt; 0)" causality="input" variability="continuous" unit="Pa.s/m3" start="3978873577.297383"/>
    <Float64 name="p" valueReference="11" description="mean port pressure over the last step" causality="output" variability="continuous" initial="calculated" unit="Pa"/>
    <Float64 name="q" valueReference="12" description="mean flow into the line over the last step, (p - c)/zc" causality="output" variability="continuous" initial="calculated" unit="m3/s"/>
    <Float64 name="pressure" valueReference="13" description="pressure of the volume now" causality="output" variability="continuous" initial="calculated" unit="Pa"/>
    <Float64 name="stored_volume" valueReference="20" description="fluid stored by compression (V/E)*p, less the vapour cavity" causality="output" variability="continuous" initial="calculated" unit="m3"/>
    <Float64 name="pumped" valueReference="21" description="volume the pump delivered so far" causality="output" variability="continuous" initial="calculated" unit="m3"/>
    <Enumeration name="cavitation" valueReference="30" description="column separation in the volume: off, or on (pressure floored at vapour_pressure - outlet_pressure, a vapour cavity taking up the flow)" causality="parameter" variability="fixed" initial="exact" declaredType="Cavitation" start="0"/>
    <Float64 name="vapour_pressure" valueReference="31" description="vapour pressure of the liquid, absolute (&gt;= 0, &lt; outlet_pressure)" causality="parameter" variability="fixed" initial="exact" unit="Pa" start="2339.2"/>
    <Float64 name="outlet_pressure" valueReference="32" description="absolute pressure that the gauge pressures count from (&gt; vapour_pressure)" causality="parameter" variability="fixed" initial="exact" unit="Pa" start="101325"/>
    <Float64 name="cavity_volume" valueReference="33" description="vapour cavity in the volume after the last step" causality="output" variability="continuous" initial="calculated" unit="m3"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="11" dependencies="6 7"/>
    <Output valueReference="12" dependencies="6 7"/>
    <Output valueReference="13" dependencies=""/>
    <Output valueReference="20" dependencies=""/>
    <Output valueReference="21" dependencies=""/>
    <Output valueReference="33" dependencies=""/>
    <InitialUnknown valueReference="11"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="13"/>
    <InitialUnknown valueReference="20"/>
    <InitialUnknown valueReference="21"/>
    <InitialUnknown valueReference="33"/>
  </ModelStructure>
</fmiModelDescription>
