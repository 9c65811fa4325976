<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Steps" guid="{c4107fbe-2d10-4c42-9c82-d9b3026077e5}"
  description="der(x) = 1; every event (initial, time events at t = 1, 2, 3, ..., step events) takes n_passes passes of the event iteration (newDiscreteStatesNeeded); events and passes count them. ME: CompletedIntegratorStep asks for an event at every every-th step (every &gt; 0) and ends the simulation at the first step at or after t_end (t_end &gt; 0). CS: the same inside doStep (internal RK4 step 1e-3 s)"
  generationTool="formation-cosim tests/fmu_zoo (hand-written C)" variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="Steps" canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <CoSimulation modelIdentifier="Steps" canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events (with logging on)"/>
    <Category name="logStatusError" description="Errors (always)"/>
    <Category name="logTerminate" description="The end of the simulation requested by the model (always)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="3" stepSize="0.01"/>
  <ModelVariables>
    <!-- index 1 --><ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous"><Real unit="s"/></ScalarVariable>
    <!-- index 2 --><ScalarVariable name="x" valueReference="1" causality="output" variability="continuous" initial="exact"><Real unit="s" start="0"/></ScalarVariable>
    <!-- index 3 --><ScalarVariable name="der(x)" valueReference="2" causality="local" variability="continuous" initial="calculated"><Real derivative="2"/></ScalarVariable>
    <!-- index 4 --><ScalarVariable name="events" valueReference="3" description="Events so far, the initial one included" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <!-- index 5 --><ScalarVariable name="passes" valueReference="4" description="Passes of the event iteration so far" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <!-- index 6 --><ScalarVariable name="pass" valueReference="5" description="Passes of the last event" causality="local" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <!-- index 7 --><ScalarVariable name="steps" valueReference="6" description="Accepted integrator steps so far" causality="local" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <!-- index 8 --><ScalarVariable name="n_passes" valueReference="7" description="Passes of the event iteration at each event" causality="parameter" variability="fixed" initial="exact"><Integer start="3" min="1" max="2000"/></ScalarVariable>
    <!-- index 9 --><ScalarVariable name="every" valueReference="8" description="A step event at every every-th integrator step (0: none)" causality="parameter" variability="fixed" initial="exact"><Integer start="0" min="0"/></ScalarVariable>
    <!-- index 10 --><ScalarVariable name="t_end" valueReference="9" description="The first integrator step at or after t_end ends the simulation (0: never)" causality="parameter" variability="fixed" initial="exact"><Real unit="s" start="0" min="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="2"/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
    </Outputs>
    <Derivatives>
      <Unknown index="3" dependencies=""/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies="8"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
