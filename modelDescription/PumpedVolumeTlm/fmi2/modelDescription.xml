<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="PumpedVolumeTlm" guid="{06a0de4c-062d-5909-b697-1edde3672a6a}" description="Pump-fed compliant volume at the end of a TLM line: (V/E) p&apos; = Q - (p - c)/Zc, solved exactly" version="0.1.0" generationTool="relief_valve 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="PumpedVolumeTlm" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false" canHandleVariableCommunicationStepSize="true"/>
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
    <SimpleType name="Cavitation" description="column separation at the vapour pressure (DVCM)">
      <Enumeration>
        <Item name="off" value="0" description="the ideal liquid: pressure may fall without bound"/>
        <Item name="on" value="1" description="pressure floored at vapour_pressure - outlet_pressure (gauge), vapour cavities take up the flow"/>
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
  <DefaultExperiment startTime="0" stopTime="1" tolerance="1e-10" stepSize="5e-4"/>
  <ModelVariables>
    <ScalarVariable name="time" valueReference="0" description="simulation time" causality="independent" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="volume" valueReference="1" description="volume V (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" start="5e-4"/>
    </ScalarVariable>
    <ScalarVariable name="bulk_modulus" valueReference="2" description="effective bulk modulus of fluid and walls E (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" start="2e9"/>
    </ScalarVariable>
    <ScalarVariable name="initial_pressure" valueReference="3" description="pressure at the start (gauge)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="pump_flow" valueReference="4" description="pump flow Q into the volume" causality="input" variability="continuous">
      <Real unit="m3/s" start="1e-4"/>
    </ScalarVariable>
    <ScalarVariable name="c" valueReference="6" description="wave variable of the line at this end" causality="input" variability="continuous">
      <Real unit="Pa" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="zc" valueReference="7" description="characteristic impedance of the line (&gt; 0)" causality="input" variability="continuous">
      <Real unit="Pa.s/m3" start="3978873577.297383"/>
    </ScalarVariable>
    <ScalarVariable name="p" valueReference="11" description="mean port pressure over the last step" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="q" valueReference="12" description="mean flow into the line over the last step, (p - c)/zc" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s"/>
    </ScalarVariable>
    <ScalarVariable name="pressure" valueReference="13" description="pressure of the volume now" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="stored_volume" valueReference="20" description="fluid stored by compression (V/E)*p, less the vapour cavity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3"/>
    </ScalarVariable>
    <ScalarVariable name="pumped" valueReference="21" description="volume the pump delivered so far" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3"/>
    </ScalarVariable>
    <ScalarVariable name="cavitation" valueReference="30" description="column separation in the volume: off, or on (pressure floored at vapour_pressure - outlet_pressure, a vapour cavity taking up the flow)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Cavitation" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="vapour_pressure" valueReference="31" description="vapour pressure of the liquid, absolute (&gt;= 0, &lt; outlet_pressure)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" start="2339.2"/>
    </ScalarVariable>
    <ScalarVariable name="outlet_pressure" valueReference="32" description="absolute pressure that the gauge pressures count from (&gt; vapour_pressure)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" start="101325"/>
    </ScalarVariable>
    <ScalarVariable name="cavity_volume" valueReference="33" description="vapour cavity in the volume after the last step" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="8" dependencies="6 7"/>
      <Unknown index="9" dependencies="6 7"/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="16" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="16"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
