<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Stair" guid="{2e69cf6e-9de4-482e-b977-aa337258bc6b}"
  description="Integer counter, 1 at the start, incremented by time events at t = 1, 2, 3, ...; the simulation ends (terminateSimulation; CS: fmi2DoStep returns fmi2Discard, fmi2Terminated) at the time event t_stop if t_stop &gt; 0. CS: events handled inside doStep (internal step 1e-3 s, no continuous states)"
  generationTool="formation-cosim tests/fmu_zoo (hand-written C)" variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="Stair" canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <CoSimulation modelIdentifier="Stair" canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events (with logging on)"/>
    <Category name="logStatusError" description="Errors (always)"/>
    <Category name="logTerminate" description="The end of the simulation requested by the model (always)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.1"/>
  <ModelVariables>
    <!-- index 1 --><ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous"><Real unit="s"/></ScalarVariable>
    <!-- index 2 --><ScalarVariable name="counter" valueReference="1" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <!-- index 3 --><ScalarVariable name="t_stop" valueReference="2" description="The model ends the simulation at this time (0: never)" causality="parameter" variability="fixed" initial="exact"><Real unit="s" min="0" start="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
