<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ReliefValve" guid="{eb08a652-9011-3b2e-46de-39fd8ba7d9eb}" description="Hybrid pressure relief valve (impacting, chattering) with the Nordmark-Piiroinen chatter bypass" version="0.1.0" generationTool="relief_valve 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="2">
  <ModelExchange modelIdentifier="ReliefValve" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true" completedIntegratorStepNotNeeded="true"/>
  <CoSimulation modelIdentifier="ReliefValve" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true" canHandleVariableCommunicationStepSize="true"/>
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
  <DefaultExperiment startTime="0" stopTime="20" tolerance="1e-10" stepSize="1e-3"/>
  <ModelVariables>
    <ScalarVariable name="time" valueReference="0" description="simulation time" causality="independent" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="kappa" valueReference="1" description="viscous damping kappa (&gt;= 0)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.25"/>
    </ScalarVariable>
    <ScalarVariable name="beta" valueReference="2" description="system compliance to spring stiffness ratio beta (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real start="20"/>
    </ScalarVariable>
    <ScalarVariable name="delta" valueReference="3" description="spring precompression when closed delta (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real start="10"/>
    </ScalarVariable>
    <ScalarVariable name="r" valueReference="4" description="coefficient of restitution at the seat r (0 &lt; r &lt; 1)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.8"/>
    </ScalarVariable>
    <ScalarVariable name="bypass_tolerance" valueReference="5" description="tolerance epsilon of the chatter bypass test (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1e-6"/>
    </ScalarVariable>
    <ScalarVariable name="rtol" valueReference="6" description="relative tolerance of the internal solver (Co-Simulation)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1e-10"/>
    </ScalarVariable>
    <ScalarVariable name="atol" valueReference="7" description="absolute tolerance of the internal solver (Co-Simulation)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1e-12"/>
    </ScalarVariable>
    <ScalarVariable name="q" valueReference="8" description="pump flow rate q (&gt;= 0)" causality="input" variability="continuous">
      <Real start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="lift" valueReference="9" description="plug displacement above the seat y1 (&gt;= 0)" causality="local" variability="continuous" initial="exact">
      <Real start="0" nominal="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="velocity" valueReference="10" description="plug velocity y2" causality="local" variability="continuous" initial="exact">
      <Real start="0" nominal="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="pressure" valueReference="11" description="system pressure y3 (&gt;= 0); follows delta unless set" causality="local" variability="continuous" initial="exact">
      <Real start="10" nominal="10"/>
    </ScalarVariable>
    <ScalarVariable name="der(lift)" valueReference="12" description="lift rate" causality="local" variability="continuous" initial="calculated">
      <Real derivative="10" nominal="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="der(velocity)" valueReference="13" description="plug acceleration" causality="local" variability="continuous" initial="calculated">
      <Real derivative="11" nominal="1"/>
    </ScalarVariable>
    <ScalarVariable name="der(pressure)" valueReference="14" description="pressure rate" causality="local" variability="continuous" initial="calculated">
      <Real derivative="12" nominal="1"/>
    </ScalarVariable>
    <ScalarVariable name="valve_flow" valueReference="15" description="valve flow lift*sqrt(pressure)" causality="output" variability="continuous" initial="calculated">
      <Real nominal="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="16" description="flight (off the seat) or stick (resting on the seat)" causality="output" variability="discrete" initial="calculated">
      <Enumeration declaredType="Mode"/>
    </ScalarVariable>
    <ScalarVariable name="impact_count" valueReference="17" description="number of ordinary impacts so far" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="bypass_count" valueReference="18" description="number of chatter bypasses so far" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="release_count" valueReference="19" description="number of releases from the seat so far" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="impact_indicator" valueReference="20" description="event indicator of impacts: lift over the last outgoing speed, crosses zero at an impact (flight; 1 in stick)" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="release_indicator" valueReference="21" description="event indicator of the release: the free acceleration, rises through zero at release (stick; -1 in flight)" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="16" dependencies="10 12"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
    </Outputs>
    <Derivatives>
      <Unknown index="13" dependencies="11"/>
      <Unknown index="14" dependencies="10 11 12"/>
      <Unknown index="15" dependencies="9 10 12"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
