<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Failing" instantiationToken="{ed61faa6-ad32-4aa6-a9b3-72066845adc3}"
  description="Co-Simulation only: the Integrator (RK4, fixed internal step 1e-3 s) whose doStep returns fmi3Error (after logging why) when the step would go past t_fail"
  generationTool="formation-cosim tests/fmu_zoo (hand-written C)" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="Failing" canHandleVariableCommunicationStepSize="true" fixedInternalStepSize="0.001"
    maxOutputDerivativeOrder="1" canGetAndSetFMUState="true" canSerializeFMUState="true"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events (with logging on)"/>
    <Category name="logStatusError" description="Errors (always)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="u" valueReference="1" causality="input" variability="continuous" start="0"/>
    <Float64 name="x" valueReference="2" causality="output" variability="continuous" initial="exact" start="0"/>
    <Float64 name="der(x)" valueReference="3" causality="local" variability="continuous" initial="calculated" derivative="2"/>
    <Float64 name="t_fail" valueReference="4" description="doStep fails past this time" causality="parameter" variability="fixed" unit="s" start="0.5"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies="2"/>
    <ContinuousStateDerivative valueReference="3" dependencies="1"/>
    <InitialUnknown valueReference="3" dependencies="1"/>
  </ModelStructure>
</fmiModelDescription>
