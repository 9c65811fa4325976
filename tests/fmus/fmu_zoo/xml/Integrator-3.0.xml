<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Integrator" instantiationToken="{9567d2fd-5102-4943-a2be-58fc5db7813c}"
  description="Integrator der(x) = u. CS: RK4, fixed internal step 1e-3 s; the input is held over a step (FMI 3.0 has no input derivatives)"
  generationTool="formation-cosim tests/fmu_zoo (hand-written C)" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="Integrator" canGetAndSetFMUState="true" canSerializeFMUState="true"/>
  <CoSimulation modelIdentifier="Integrator" canHandleVariableCommunicationStepSize="true" fixedInternalStepSize="0.001"
    maxOutputDerivativeOrder="1" canGetAndSetFMUState="true" canSerializeFMUState="true"/>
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
    <Float64 name="u" valueReference="1" causality="input" variability="continuous" start="0"/>
    <Float64 name="x" valueReference="2" causality="output" variability="continuous" initial="exact" start="0"/>
    <Float64 name="der(x)" valueReference="3" causality="local" variability="continuous" initial="calculated" derivative="2"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies="2"/>
    <ContinuousStateDerivative valueReference="3" dependencies="1"/>
    <InitialUnknown valueReference="3" dependencies="1"/>
  </ModelStructure>
</fmiModelDescription>
