<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Feedthrough" instantiationToken="{8be0b412-1a32-4250-a1db-6dd1da39d144}"
  description="Outputs equal their inputs instantly (direct feedthrough) for Float64, Float32, Int32, Boolean and a Float64 array of 3; y.const = k depends on no input, y.sum on all. CS: internal step 1e-3 s, no continuous states"
  generationTool="formation-cosim tests/fmu_zoo (hand-written C)" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="Feedthrough" canGetAndSetFMUState="true" canSerializeFMUState="true"/>
  <CoSimulation modelIdentifier="Feedthrough" canHandleVariableCommunicationStepSize="true" fixedInternalStepSize="0.001"
    canGetAndSetFMUState="true" canSerializeFMUState="true"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events (with logging on)"/>
    <Category name="logStatusError" description="Errors (always)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="u.float64" valueReference="1" causality="input" variability="continuous" start="0"/>
    <Float64 name="y.float64" valueReference="2" causality="output" variability="continuous" initial="calculated"/>
    <Float32 name="u.float32" valueReference="3" causality="input" variability="continuous" start="0"/>
    <Float32 name="y.float32" valueReference="4" causality="output" variability="continuous" initial="calculated"/>
    <Int32 name="u.int32" valueReference="5" causality="input" variability="discrete" start="0"/>
    <Int32 name="y.int32" valueReference="6" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="u.bool" valueReference="7" causality="input" variability="discrete" start="false"/>
    <Boolean name="y.bool" valueReference="8" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="u.vec" valueReference="9" causality="input" variability="continuous" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="y.vec" valueReference="10" causality="output" variability="continuous" initial="calculated">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="k" valueReference="11" causality="parameter" variability="tunable" start="2"/>
    <Float64 name="y.const" valueReference="12" description="k: depends on no input" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="y.sum" valueReference="13" description="Sum of all inputs: no dependencies attribute" causality="output" variability="continuous" initial="calculated"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies="1"/>
    <Output valueReference="4" dependencies="3"/>
    <Output valueReference="6" dependencies="5"/>
    <Output valueReference="8" dependencies="7"/>
    <Output valueReference="10" dependencies="9"/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13"/>
    <InitialUnknown valueReference="2" dependencies="1"/>
    <InitialUnknown valueReference="4" dependencies="3"/>
    <InitialUnknown valueReference="6" dependencies="5"/>
    <InitialUnknown valueReference="8" dependencies="7"/>
    <InitialUnknown valueReference="10" dependencies="9"/>
    <InitialUnknown valueReference="12" dependencies="11"/>
    <InitialUnknown valueReference="13"/>
  </ModelStructure>
</fmiModelDescription>
