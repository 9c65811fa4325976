<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="InitFromInput" instantiationToken="{67f7f2c5-a1e6-4d93-be07-80cea0fa02c0}"
  description="der(x) = -x, y = x; the start value of x is calculated from the input in Initialization Mode (x := u), after which y does not depend on u. CS: RK4, fixed internal step 1e-3 s"
  generationTool="formation-cosim tests/fmu_zoo (hand-written C)" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="InitFromInput" canGetAndSetFMUState="true" canSerializeFMUState="true"/>
  <CoSimulation modelIdentifier="InitFromInput" canHandleVariableCommunicationStepSize="true" fixedInternalStepSize="0.001"
    canGetAndSetFMUState="true" canSerializeFMUState="true"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events (with logging on)"/>
    <Category name="logStatusError" description="Errors (always)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="u" valueReference="1" description="Sets the start value of x in Initialization Mode" causality="input" variability="continuous" start="0"/>
    <Float64 name="x" valueReference="2" description="Starts at u" causality="local" variability="continuous" initial="calculated"/>
    <Float64 name="der(x)" valueReference="3" causality="local" variability="continuous" initial="calculated" derivative="2"/>
    <Float64 name="y" valueReference="4" description="x: depends on u only through the initialization" causality="output" variability="continuous" initial="calculated"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="4" dependencies="2"/>
    <ContinuousStateDerivative valueReference="3" dependencies="2"/>
    <InitialUnknown valueReference="2" dependencies="1"/>
    <InitialUnknown valueReference="3" dependencies="1"/>
    <InitialUnknown valueReference="4" dependencies="1"/>
  </ModelStructure>
</fmiModelDescription>
