<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Tank" guid="{746f7a5c-b114-4914-4867-c34ee52abbbd}" description="Constant-pressure tank at the end of a TLM line: q = (p_tank - c)/Zc" version="0.1.0" generationTool="relief_valve 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Tank" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false" canHandleVariableCommunicationStepSize="true"/>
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
  <LogCategories>
    <Category name="logEvents" description="Impacts, bypasses, releases and the steps that contain them"/>
    <Category name="logStatusWarning" description="Calls that return a warning"/>
    <Category name="logStatusError" description="Calls that return an error (on unless switched off)"/>
    <Category name="logStatusFatal" description="Calls that return a fatal error (on unless switched off)"/>
    <Category name="logAll" description="Every call into the FMU"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="0.5" tolerance="1e-10" stepSize="5e-4"/>
  <ModelVariables>
    <ScalarVariable name="time" valueReference="0" description="simulation time" causality="independent" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="p_tank" valueReference="1" description="tank pressure (gauge)" causality="input" variability="continuous">
      <Real unit="Pa" start="5e5"/>
    </ScalarVariable>
    <ScalarVariable name="c" valueReference="2" description="wave variable of the line at this end" causality="input" variability="continuous">
      <Real unit="Pa" start="5e5"/>
    </ScalarVariable>
    <ScalarVariable name="zc" valueReference="3" description="characteristic impedance of the line (&gt; 0)" causality="input" variability="continuous">
      <Real unit="Pa.s/m3" start="3978873577.297383"/>
    </ScalarVariable>
    <ScalarVariable name="p" valueReference="4" description="port pressure (the tank pressure)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="q" valueReference="5" description="mean flow into the line over the last step, (p_tank - c)/zc" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s"/>
    </ScalarVariable>
    <ScalarVariable name="delivered" valueReference="6" description="volume delivered into the line so far" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies="2"/>
      <Unknown index="6" dependencies="2 3 4"/>
      <Unknown index="7" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
