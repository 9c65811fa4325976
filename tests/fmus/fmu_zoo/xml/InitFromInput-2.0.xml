<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="InitFromInput" guid="{2d271e50-3f2b-4953-83f2-641ec49dc69b}"
  description="der(x) = -x, y = x; the start value of x is calculated from the input in Initialization Mode (x := u), after which y does not depend on u. CS: RK4, fixed internal step 1e-3 s"
  generationTool="formation-cosim tests/fmu_zoo (hand-written C)" variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="InitFromInput" canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <CoSimulation modelIdentifier="InitFromInput" canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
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
    <!-- index 2 --><ScalarVariable name="u" valueReference="1" description="Sets the start value of x in Initialization Mode" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <!-- index 3 --><ScalarVariable name="x" valueReference="2" description="Starts at u" causality="local" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <!-- index 4 --><ScalarVariable name="der(x)" valueReference="3" causality="local" variability="continuous" initial="calculated"><Real derivative="3"/></ScalarVariable>
    <!-- index 5 --><ScalarVariable name="y" valueReference="4" description="x: depends on u only through the initialization" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies="3"/>
    </Outputs>
    <Derivatives>
      <Unknown index="4" dependencies="3"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="3" dependencies="2"/>
      <Unknown index="4" dependencies="2"/>
      <Unknown index="5" dependencies="2"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
