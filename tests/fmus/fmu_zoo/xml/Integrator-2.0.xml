<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Integrator" guid="{2dfabca7-1930-40c9-b229-4281cd1e51e5}"
  description="Integrator der(x) = u. CS: RK4, fixed internal step 1e-3 s; the input is extrapolated with its derivative (fmi2SetRealInputDerivatives, order 1)"
  generationTool="formation-cosim tests/fmu_zoo (hand-written C)" variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="Integrator" canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <CoSimulation modelIdentifier="Integrator" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true"
    maxOutputDerivativeOrder="1" canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events (with logging on)"/>
    <Category name="logStatusError" description="Errors (always)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.01"/>
  <ModelVariables>
    <!-- index 1 --><ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous"><Real unit="s"/></ScalarVariable>
    <!-- index 2 --><ScalarVariable name="u" valueReference="1" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <!-- index 3 --><ScalarVariable name="x" valueReference="2" causality="output" variability="continuous" initial="exact"><Real start="0"/></ScalarVariable>
    <!-- index 4 --><ScalarVariable name="der(x)" valueReference="3" causality="local" variability="continuous" initial="calculated"><Real derivative="3"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies="3"/>
    </Outputs>
    <Derivatives>
      <Unknown index="4" dependencies="2"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="4" dependencies="2"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
