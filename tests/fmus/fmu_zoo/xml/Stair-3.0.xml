<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Stair" instantiationToken="{b84e774b-68a6-4f22-8831-95a0aee245cd}"
  description="Int32 counter, 1 at the start, incremented by time events at t = 1, 2, 3, ...; the simulation ends (terminateSimulation) at the time event t_stop if t_stop &gt; 0. CS: events handled inside doStep (internal step 1e-3 s, no continuous states); fmi3DoStep returns early only where the simulation ends inside a step, if early return is allowed"
  generationTool="formation-cosim tests/fmu_zoo (hand-written C)" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="Stair" canGetAndSetFMUState="true" canSerializeFMUState="true"/>
  <CoSimulation modelIdentifier="Stair" canHandleVariableCommunicationStepSize="true" fixedInternalStepSize="0.001"
    mightReturnEarlyFromDoStep="true" canGetAndSetFMUState="true" canSerializeFMUState="true"/>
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
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" unit="s"/>
    <Int32 name="counter" valueReference="1" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="t_stop" valueReference="2" description="The model ends the simulation at this time (0: never)" causality="parameter" variability="fixed" unit="s" min="0" start="0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies=""/>
    <InitialUnknown valueReference="1" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
