<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="OscillatorNoRestore" instantiationToken="{563a11d6-3d78-4e3c-9dd5-dc716dcbdc52}"
  description="Damped oscillator der(x) = v, der(v) = -k*x - c*v + u; outputs y = x + d*u (direct feedthrough) and w = v; provides directional and adjoint derivatives. CS: RK4, fixed internal step 1e-3 s; the input is held over a step"
  generationTool="formation-cosim tests/fmu_zoo (hand-written C)" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="OscillatorNoRestore" canGetAndSetFMUState="true" canSerializeFMUState="true"
    providesDirectionalDerivatives="true" providesAdjointDerivatives="true"/>
  <CoSimulation modelIdentifier="OscillatorNoRestore" canHandleVariableCommunicationStepSize="true" fixedInternalStepSize="0.001"
    canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true"
    providesAdjointDerivatives="true"/>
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
    <Float64 name="u" valueReference="1" description="Force" causality="input" variability="continuous" start="0"/>
    <Float64 name="x" valueReference="2" description="Position" causality="local" variability="continuous" initial="exact" start="1"/>
    <Float64 name="der(x)" valueReference="3" causality="local" variability="continuous" initial="calculated" derivative="2"/>
    <Float64 name="v" valueReference="4" description="Velocity" causality="local" variability="continuous" initial="exact" start="0"/>
    <Float64 name="der(v)" valueReference="5" causality="local" variability="continuous" initial="calculated" derivative="4"/>
    <Float64 name="k" valueReference="6" description="Stiffness" causality="parameter" variability="fixed" start="4"/>
    <Float64 name="c" valueReference="7" description="Damping" causality="parameter" variability="fixed" start="0.5"/>
    <Float64 name="d" valueReference="8" description="Feedthrough of u into y" causality="parameter" variability="fixed" start="1"/>
    <Float64 name="y" valueReference="9" description="x + d*u" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="w" valueReference="10" description="v" causality="output" variability="continuous" initial="calculated"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="9" dependencies="1 2"/>
    <Output valueReference="10" dependencies="4"/>
    <ContinuousStateDerivative valueReference="3" dependencies="4"/>
    <ContinuousStateDerivative valueReference="5" dependencies="1 2 4"/>
    <InitialUnknown valueReference="3" dependencies="4"/>
    <InitialUnknown valueReference="5" dependencies="1 2 4 6 7"/>
    <InitialUnknown valueReference="9" dependencies="1 2 8"/>
    <InitialUnknown valueReference="10" dependencies="4"/>
  </ModelStructure>
</fmiModelDescription>
