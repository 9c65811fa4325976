<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="BouncingBall" guid="{74430f43-355a-4bc5-8737-7d7bc6486c15}"
  description="Ball bouncing on the ground (state event on h; rests when it leaves the ground slower than 0.1 m/s). CS: RK4, fixed internal step 1e-3 s, events located inside doStep"
  generationTool="formation-cosim tests/fmu_zoo (hand-written C)" variableNamingConvention="structured"
  numberOfEventIndicators="1">
  <ModelExchange modelIdentifier="BouncingBall" canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <CoSimulation modelIdentifier="BouncingBall" canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events (with logging on)"/>
    <Category name="logStatusError" description="Errors (always)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="3" stepSize="0.01"/>
  <ModelVariables>
    <!-- index 1 --><ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous"><Real unit="s"/></ScalarVariable>
    <!-- index 2 --><ScalarVariable name="h" valueReference="1" description="Height" causality="output" variability="continuous" initial="exact"><Real unit="m" start="1"/></ScalarVariable>
    <!-- index 3 --><ScalarVariable name="der(h)" valueReference="2" causality="local" variability="continuous" initial="calculated"><Real unit="m/s" derivative="2"/></ScalarVariable>
    <!-- index 4 --><ScalarVariable name="v" valueReference="3" description="Velocity" causality="output" variability="continuous" initial="exact"><Real unit="m/s" start="0"/></ScalarVariable>
    <!-- index 5 --><ScalarVariable name="der(v)" valueReference="4" causality="local" variability="continuous" initial="calculated"><Real unit="m/s2" derivative="4"/></ScalarVariable>
    <!-- index 6 --><ScalarVariable name="g" valueReference="5" description="Gravity" causality="parameter" variability="fixed" initial="exact"><Real unit="m/s2" start="9.81"/></ScalarVariable>
    <!-- index 7 --><ScalarVariable name="e" valueReference="6" description="Coefficient of restitution" causality="parameter" variability="tunable" initial="exact"><Real start="0.7" min="0.5" max="1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="2"/>
      <Unknown index="4" dependencies="4"/>
    </Outputs>
    <Derivatives>
      <Unknown index="3" dependencies="4"/>
      <Unknown index="5" dependencies=""/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="3" dependencies="4"/>
      <Unknown index="5" dependencies="6"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
