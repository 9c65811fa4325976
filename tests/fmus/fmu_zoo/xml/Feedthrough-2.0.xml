<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Feedthrough" guid="{e8b695d8-103e-49cb-8035-cd9623eabcbb}"
  description="Outputs equal their inputs instantly (direct feedthrough) for Real, Integer, Boolean and an array of 3; y.const = k depends on no input, y.sum on all. CS: internal step 1e-3 s, no continuous states"
  generationTool="formation-cosim tests/fmu_zoo (hand-written C)" variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="Feedthrough" canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <CoSimulation modelIdentifier="Feedthrough" canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events (with logging on)"/>
    <Category name="logStatusError" description="Errors (always)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.1"/>
  <ModelVariables>
    <!-- index 1 --><ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous"><Real unit="s"/></ScalarVariable>
    <!-- index 2 --><ScalarVariable name="u.real" valueReference="1" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <!-- index 3 --><ScalarVariable name="y.real" valueReference="2" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <!-- index 4 --><ScalarVariable name="u.int" valueReference="3" causality="input" variability="discrete"><Integer start="0"/></ScalarVariable>
    <!-- index 5 --><ScalarVariable name="y.int" valueReference="4" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <!-- index 6 --><ScalarVariable name="u.bool" valueReference="5" causality="input" variability="discrete"><Boolean start="false"/></ScalarVariable>
    <!-- index 7 --><ScalarVariable name="y.bool" valueReference="6" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- index 8 --><ScalarVariable name="u.vec[1]" valueReference="7" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <!-- index 9 --><ScalarVariable name="u.vec[2]" valueReference="8" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <!-- index 10 --><ScalarVariable name="u.vec[3]" valueReference="9" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <!-- index 11 --><ScalarVariable name="y.vec[1]" valueReference="10" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <!-- index 12 --><ScalarVariable name="y.vec[2]" valueReference="11" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <!-- index 13 --><ScalarVariable name="y.vec[3]" valueReference="12" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <!-- index 14 --><ScalarVariable name="k" valueReference="13" causality="parameter" variability="tunable" initial="exact"><Real start="2"/></ScalarVariable>
    <!-- index 15 --><ScalarVariable name="y.const" valueReference="14" description="k: depends on no input" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <!-- index 16 --><ScalarVariable name="y.sum" valueReference="15" description="Sum of all inputs: no dependencies attribute" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies="2"/>
      <Unknown index="5" dependencies="4"/>
      <Unknown index="7" dependencies="6"/>
      <Unknown index="11" dependencies="8"/>
      <Unknown index="12" dependencies="9"/>
      <Unknown index="13" dependencies="10"/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3" dependencies="2"/>
      <Unknown index="5" dependencies="4"/>
      <Unknown index="7" dependencies="6"/>
      <Unknown index="11" dependencies="8"/>
      <Unknown index="12" dependencies="9"/>
      <Unknown index="13" dependencies="10"/>
      <Unknown index="15" dependencies="14"/>
      <Unknown index="16"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
