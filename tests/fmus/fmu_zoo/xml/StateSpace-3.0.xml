<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="StateSpace" instantiationToken="{b07c3d69-2e35-4583-9166-11e078ef4ba8}"
  description="Linear system der(x) = A x + B u, y = C x + D u with m inputs, n states and r outputs (structural parameters, 1 to 5, set in Configuration Mode); by default a lightly damped oscillator. CS: RK4, fixed internal step 1e-3 s; the input is held over a step"
  generationTool="formation-cosim tests/fmu_zoo (hand-written C)" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="StateSpace" canGetAndSetFMUState="true" canSerializeFMUState="true"/>
  <CoSimulation modelIdentifier="StateSpace" canHandleVariableCommunicationStepSize="true" fixedInternalStepSize="0.001"
    canGetAndSetFMUState="true" canSerializeFMUState="true"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events (with logging on)"/>
    <Category name="logStatusError" description="Errors (always)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" unit="s"/>
    <UInt64 name="m" valueReference="1" description="Number of inputs" causality="structuralParameter" variability="fixed" start="1" min="1" max="5"/>
    <UInt64 name="n" valueReference="2" description="Number of states" causality="structuralParameter" variability="fixed" start="2" min="1" max="5"/>
    <UInt64 name="r" valueReference="3" description="Number of outputs" causality="structuralParameter" variability="fixed" start="1" min="1" max="5"/>
    <Float64 name="A" valueReference="4" description="System matrix (n x n)" causality="parameter" variability="fixed" start="0 1 -1 -0.1">
      <Dimension valueReference="2"/>
      <Dimension valueReference="2"/>
    </Float64>
    <Float64 name="B" valueReference="5" description="Input matrix (n x m)" causality="parameter" variability="fixed" start="0 1">
      <Dimension valueReference="2"/>
      <Dimension valueReference="1"/>
    </Float64>
    <Float64 name="C" valueReference="6" description="Output matrix (r x n)" causality="parameter" variability="fixed" start="1 0">
      <Dimension valueReference="3"/>
      <Dimension valueReference="2"/>
    </Float64>
    <Float64 name="D" valueReference="7" description="Feedthrough matrix (r x m)" causality="parameter" variability="fixed" start="0">
      <Dimension valueReference="3"/>
      <Dimension valueReference="1"/>
    </Float64>
    <Float64 name="x0" valueReference="8" description="Initial states" causality="parameter" variability="fixed" start="1 0">
      <Dimension valueReference="2"/>
    </Float64>
    <Float64 name="u" valueReference="9" causality="input" variability="continuous" start="0">
      <Dimension valueReference="1"/>
    </Float64>
    <Float64 name="y" valueReference="10" causality="output" variability="continuous" initial="calculated">
      <Dimension valueReference="3"/>
    </Float64>
    <Float64 name="x" valueReference="11" description="States (start x0)" causality="local" variability="continuous" initial="calculated">
      <Dimension valueReference="2"/>
    </Float64>
    <Float64 name="der(x)" valueReference="12" causality="local" variability="continuous" initial="calculated" derivative="11">
      <Dimension valueReference="2"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="10" dependencies="9 11"/>
    <ContinuousStateDerivative valueReference="12" dependencies="9 11"/>
    <InitialUnknown valueReference="10" dependencies="6 7 8 9"/>
    <InitialUnknown valueReference="11" dependencies="8"/>
    <InitialUnknown valueReference="12" dependencies="4 5 8 9"/>
  </ModelStructure>
</fmiModelDescription>
