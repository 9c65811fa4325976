<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Oscillator" guid="{9047a057-7542-488c-ae5b-ea6daa9696cf}"
  description="Damped oscillator der(x) = v, der(v) = -k*x - c*v + u; outputs y = x + d*u (direct feedthrough) and w = v; provides directional derivatives. CS: RK4, fixed internal step 1e-3 s; the input is held over a step"
  generationTool="formation-cosim tests/fmu_zoo (hand-written C)" variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="Oscillator" canGetAndSetFMUstate="true" canSerializeFMUstate="true"
    providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="Oscillator" canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events (with logging on)"/>
    <Category name="logStatusError" description="Errors (always)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.01"/>
  <ModelVariables>
    <!-- index 1 --><ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous"><Real unit="s"/></ScalarVariable>
    <!-- index 2 --><ScalarVariable name="u" valueReference="1" description="Force" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <!-- index 3 --><ScalarVariable name="x" valueReference="2" description="Position" causality="local" variability="continuous" initial="exact"><Real start="1"/></ScalarVariable>
    <!-- index 4 --><ScalarVariable name="der(x)" valueReference="3" causality="local" variability="continuous" initial="calculated"><Real derivative="3"/></ScalarVariable>
    <!-- index 5 --><ScalarVariable name="v" valueReference="4" description="Velocity" causality="local" variability="continuous" initial="exact"><Real start="0"/></ScalarVariable>
    <!-- index 6 --><ScalarVariable name="der(v)" valueReference="5" causality="local" variability="continuous" initial="calculated"><Real derivative="5"/></ScalarVariable>
    <!-- index 7 --><ScalarVariable name="k" valueReference="6" description="Stiffness" causality="parameter" variability="fixed" initial="exact"><Real start="4"/></ScalarVariable>
    <!-- index 8 --><ScalarVariable name="c" valueReference="7" description="Damping" causality="parameter" variability="fixed" initial="exact"><Real start="0.5"/></ScalarVariable>
    <!-- index 9 --><ScalarVariable name="d" valueReference="8" description="Feedthrough of u into y" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <!-- index 10 --><ScalarVariable name="y" valueReference="9" description="x + d*u" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <!-- index 11 --><ScalarVariable name="w" valueReference="10" description="v" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="10" dependencies="2 3"/>
      <Unknown index="11" dependencies="5"/>
    </Outputs>
    <Derivatives>
      <Unknown index="4" dependencies="5"/>
      <Unknown index="6" dependencies="2 3 5"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="4" dependencies="5"/>
      <Unknown index="6" dependencies="2 3 5 7 8"/>
      <Unknown index="10" dependencies="2 3 9"/>
      <Unknown index="11" dependencies="5"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
