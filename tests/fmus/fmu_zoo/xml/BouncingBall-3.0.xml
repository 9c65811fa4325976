<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="BouncingBall" instantiationToken="{a32ab5d9-800b-4abe-9dfc-e332583a8084}"
  description="Ball bouncing on the ground (state event on h; rests when it leaves the ground slower than 0.1 m/s). CS: RK4, fixed internal step 1e-3 s, events located inside doStep"
  generationTool="formation-cosim tests/fmu_zoo (hand-written C)" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="BouncingBall" canGetAndSetFMUState="true" canSerializeFMUState="true"/>
  <CoSimulation modelIdentifier="BouncingBall" canHandleVariableCommunicationStepSize="true" fixedInternalStepSize="0.001"
    canGetAndSetFMUState="true" canSerializeFMUState="true"/>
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
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="h" valueReference="1" description="Height" causality="output" variability="continuous" initial="exact" unit="m" start="1"/>
    <Float64 name="der(h)" valueReference="2" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="1"/>
    <Float64 name="v" valueReference="3" description="Velocity" causality="output" variability="continuous" initial="exact" unit="m/s" start="0"/>
    <Float64 name="der(v)" valueReference="4" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="3"/>
    <Float64 name="g" valueReference="5" description="Gravity" causality="parameter" variability="fixed" unit="m/s2" start="9.81"/>
    <Float64 name="e" valueReference="6" description="Coefficient of restitution" causality="parameter" variability="tunable" start="0.7" min="0.5" max="1"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies="1"/>
    <Output valueReference="3" dependencies="3"/>
    <ContinuousStateDerivative valueReference="2" dependencies="3"/>
    <ContinuousStateDerivative valueReference="4" dependencies=""/>
    <InitialUnknown valueReference="2" dependencies="3"/>
    <InitialUnknown valueReference="4" dependencies="5"/>
    <EventIndicator valueReference="1" dependencies="1"/>
  </ModelStructure>
</fmiModelDescription>
