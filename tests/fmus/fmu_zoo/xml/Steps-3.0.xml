<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Steps" instantiationToken="{4483b2ce-7238-48d6-bde8-8468281910f9}"
  description="der(x) = 1; every event (initial, time events at t = 1, 2, 3, ..., step events) takes n_passes passes of the event iteration (discreteStatesNeedUpdate); events and passes count them. ME: fmi3CompletedIntegratorStep asks for an event at every every-th step (every &gt; 0) and ends the simulation at the first step at or after t_end (t_end &gt; 0). CS: the same inside doStep (internal RK4 step 1e-3 s)"
  generationTool="formation-cosim tests/fmu_zoo (hand-written C)" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="Steps" needsCompletedIntegratorStep="true" canGetAndSetFMUState="true"
    canSerializeFMUState="true"/>
  <CoSimulation modelIdentifier="Steps" canHandleVariableCommunicationStepSize="true" fixedInternalStepSize="0.001"
    mightReturnEarlyFromDoStep="true" canGetAndSetFMUState="true" canSerializeFMUState="true"/>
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
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="x" valueReference="1" causality="output" variability="continuous" initial="exact" unit="s" start="0"/>
    <Float64 name="der(x)" valueReference="2" causality="local" variability="continuous" initial="calculated" derivative="1"/>
    <Int32 name="events" valueReference="3" description="Events so far, the initial one included" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="passes" valueReference="4" description="Passes of the event iteration so far" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="pass" valueReference="5" description="Passes of the last event" causality="local" variability="discrete" initial="calculated"/>
    <Int32 name="steps" valueReference="6" description="Accepted integrator steps so far" causality="local" variability="discrete" initial="calculated"/>
    <Int32 name="n_passes" valueReference="7" description="Passes of the event iteration at each event" causality="parameter" variability="fixed" start="3" min="1" max="2000"/>
    <Int32 name="every" valueReference="8" description="A step event at every every-th integrator step (0: none)" causality="parameter" variability="fixed" start="0" min="0"/>
    <Float64 name="t_end" valueReference="9" description="The first integrator step at or after t_end ends the simulation (0: never)" causality="parameter" variability="fixed" unit="s" start="0" min="0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies="1"/>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <ContinuousStateDerivative valueReference="2" dependencies=""/>
    <InitialUnknown valueReference="2" dependencies=""/>
    <InitialUnknown valueReference="3" dependencies=""/>
    <InitialUnknown valueReference="4" dependencies="7"/>
  </ModelStructure>
</fmiModelDescription>
