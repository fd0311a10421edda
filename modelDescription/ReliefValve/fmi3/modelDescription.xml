<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="ReliefValve" instantiationToken="{236c06f5-1a01-8a8c-f30d-e4c0922a700f}" description="Hybrid pressure relief valve (impacting, chattering) with the Nordmark-Piiroinen chatter bypass" version="0.1.0" generationTool="relief_valve 0.1.0" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="ReliefValve" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" needsCompletedIntegratorStep="false"/>
  <CoSimulation modelIdentifier="ReliefValve" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" canHandleVariableCommunicationStepSize="true" hasEventMode="true" mightReturnEarlyFromDoStep="true"/>
  <TypeDefinitions>
    <EnumerationType name="Mode" description="where the plug is">
      <Item name="flight" value="0" description="off the seat (and off the stop)"/>
      <Item name="stick" value="1" description="resting on the seat"/>
      <Item name="at_stop" value="2" description="resting against the lift stop"/>
    </EnumerationType>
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
    <Float64 name="time" valueReference="0" description="simulation time" causality="independent" variability="continuous"/>
    <Float64 name="kappa" valueReference="1" description="viscous damping kappa (&gt;= 0)" causality="parameter" variability="fixed" initial="exact" start="1.25"/>
    <Float64 name="beta" valueReference="2" description="system compliance to spring stiffness ratio beta (&gt; 0)" causality="parameter" variability="fixed" initial="exact" start="20"/>
    <Float64 name="delta" valueReference="3" description="spring precompression when closed delta (&gt; 0)" causality="parameter" variability="fixed" initial="exact" start="10"/>
    <Float64 name="r" valueReference="4" description="coefficient of restitution at the seat r (0 &lt; r &lt; 1)" causality="parameter" variability="fixed" initial="exact" start="0.8"/>
    <Float64 name="bypass_tolerance" valueReference="5" description="tolerance epsilon of the chatter bypass test (&gt; 0)" causality="parameter" variability="fixed" initial="exact" start="1e-6"/>
    <Float64 name="rtol" valueReference="6" description="relative tolerance of the internal solver (Co-Simulation)" causality="parameter" variability="fixed" initial="exact" start="1e-10"/>
    <Float64 name="atol" valueReference="7" description="absolute tolerance of the internal solver (Co-Simulation)" causality="parameter" variability="fixed" initial="exact" start="1e-12"/>
    <Float64 name="q" valueReference="8" description="pump flow rate q (&gt;= 0)" causality="input" variability="continuous" start="0.01"/>
    <Float64 name="lift" valueReference="9" description="plug displacement above the seat y1 (&gt;= 0)" causality="local" variability="continuous" initial="exact" start="0" nominal="0.01"/>
    <Float64 name="velocity" valueReference="10" description="plug velocity y2" causality="local" variability="continuous" initial="exact" start="0" nominal="0.1"/>
    <Float64 name="pressure" valueReference="11" description="system pressure y3 (&gt;= 0); follows delta unless set" causality="local" variability="continuous" initial="exact" start="10" nominal="10"/>
    <Float64 name="der(lift)" valueReference="12" description="lift rate" causality="local" variability="continuous" initial="calculated" derivative="9" nominal="0.1"/>
    <Float64 name="der(velocity)" valueReference="13" description="plug acceleration" causality="local" variability="continuous" initial="calculated" derivative="10" nominal="1"/>
    <Float64 name="der(pressure)" valueReference="14" description="pressure rate" causality="local" variability="continuous" initial="calculated" derivative="11" nominal="1"/>
    <Float64 name="valve_flow" valueReference="15" description="valve flow lift*sqrt(pressure)" causality="output" variability="continuous" initial="calculated" nominal="0.01"/>
    <Enumeration name="mode" valueReference="16" description="flight (off the seat) or stick (resting on the seat)" causality="output" variability="discrete" initial="calculated" declaredType="Mode"/>
    <Int32 name="impact_count" valueReference="17" description="number of ordinary impacts so far" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="bypass_count" valueReference="18" description="number of chatter bypasses so far" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="release_count" valueReference="19" description="number of releases from the seat so far" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="impact_indicator" valueReference="20" description="event indicator of impacts: lift over the last outgoing speed, crosses zero at an impact (flight; 1 in stick)" causality="local" variability="continuous" initial="calculated"/>
    <Float64 name="release_indicator" valueReference="21" description="event indicator of the release: the free acceleration, rises through zero at release (stick; -1 in flight)" causality="local" variability="continuous" initial="calculated"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="15" dependencies="9 11"/>
    <Output valueReference="16"/>
    <Output valueReference="17"/>
    <Output valueReference="18"/>
    <Output valueReference="19"/>
    <ContinuousStateDerivative valueReference="12" dependencies="10"/>
    <ContinuousStateDerivative valueReference="13" dependencies="9 10 11"/>
    <ContinuousStateDerivative valueReference="14" dependencies="8 9 11"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="13"/>
    <InitialUnknown valueReference="14"/>
    <InitialUnknown valueReference="15"/>
    <InitialUnknown valueReference="16"/>
    <InitialUnknown valueReference="17"/>
    <InitialUnknown valueReference="18"/>
    <InitialUnknown valueReference="19"/>
    <EventIndicator valueReference="20"/>
    <EventIndicator valueReference="21"/>
  </ModelStructure>
</fmiModelDescription>
