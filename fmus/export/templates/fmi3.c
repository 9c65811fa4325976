/* fmi3.c: the FMI 3.0 API of the generated model (sources/fmi3.c of the FMU).
 *
 * Rendered by fmus.export.c_source.render(): this head comment, up to and including the line
 * "end of template notes", is dropped; each placeholder @NAME@ (an @, capital letters, digits or
 * underscores, an @) is replaced verbatim by the value given for NAME. A placeholder without a value,
 * or a value without a placeholder, is an error. Nothing else is interpreted: braces, percent signs
 * and backslashes are C, as written.
 *
 * Placeholders:
 *   @RUNTIME@  the text of runtime.c (rendered), which ends with a newline
 * end of template notes */
/* FMI 3.0 wrapper of the generated model; see the runtime above. */
#include "fmi3Functions.h"

#define API_FIELDS fmi3LogMessageCallback logger; fmi3InstanceEnvironment environment;
#define ERROR_STATUS fmi3Error

@RUNTIME@
static void api_log(Instance *c, int status, const char *category, const char *message) {
    if (c != NULL && c->logger != NULL) c->logger(c->environment, (fmi3Status)status, category, message);
}

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
    size_t i;
    INSTANCE_OR_ERROR(instance);
    for (i = 0; i < nCategories; i++)
        if (categories[i] == NULL || strcmp(categories[i], "logStatusError") != 0) {
            rt_error(c, "model '%s': unknown log category '%s'", MODEL_NAME, categories[i] ? categories[i] : "");
            return fmi3Error;
        }
    c->logging_on = loggingOn;
    return fmi3OK;
}

static fmi3Instance instantiate(fmi3String instanceName, fmi3String token, int is_cs, const char *problem,
                                fmi3Boolean loggingOn, fmi3InstanceEnvironment environment,
                                fmi3LogMessageCallback logMessage) {
    Instance *c;
    char message[512];
    if (token == NULL || strcmp(token, MODEL_TOKEN) != 0)
        problem = "the instantiationToken does not match the one this binary was built with";
    if (problem != NULL) {
        if (logMessage != NULL) {
            snprintf(message, sizeof message, "model '%s': %s", MODEL_NAME, problem);
            logMessage(environment, fmi3Error, "logStatusError", message);
        }
        return NULL;
    }
    c = rt_new(instanceName, is_cs, loggingOn);
    if (c == NULL) return NULL;
    c->logger = logMessage;
    c->environment = environment;
    return c;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
    (void)resourcePath; (void)visible;
    return instantiate(instanceName, instantiationToken, 0,
                       MODEL_HAS_ME ? NULL : "this FMU does not support Model Exchange", loggingOn,
                       instanceEnvironment, logMessage);
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                         fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate) {
    const char *problem = NULL;
    (void)resourcePath; (void)visible; (void)earlyReturnAllowed; (void)requiredIntermediateVariables;
    (void)nRequiredIntermediateVariables; (void)intermediateUpdate;
    if (!MODEL_HAS_CS) problem = "this FMU does not support Co-Simulation";
    else if (eventModeUsed) problem = "event mode is not supported in Co-Simulation (hasEventMode=false)";
    return instantiate(instanceName, instantiationToken, 1, problem, loggingOn, instanceEnvironment, logMessage);
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible,
                                               fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage,
                                               fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption) {
    (void)resourcePath; (void)visible; (void)clockUpdate; (void)lockPreemption; (void)unlockPreemption;
    return instantiate(instanceName, instantiationToken, 0, "this FMU does not support Scheduled Execution",
                       loggingOn, instanceEnvironment, logMessage);
}

void fmi3FreeInstance(fmi3Instance instance) { rt_free((Instance *)instance); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    INSTANCE_OR_ERROR(instance);
    (void)toleranceDefined; (void)tolerance; (void)stopTimeDefined; (void)stopTime;
    REQUIRE("fmi3EnterInitializationMode", IN(PH_INSTANTIATED));
    c->s.v[VR_TIME] = startTime;
    c->phase = PH_INIT;
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    INSTANCE_OR_ERROR(instance);
    REQUIRE("fmi3ExitInitializationMode", IN(PH_INIT));
    return (fmi3Status)rt_exit_initialization(c);
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
    INSTANCE_OR_ERROR(instance);
    REQUIRE("fmi3EnterEventMode", IN(PH_EVENT) | IN(PH_CONT));
    c->phase = PH_EVENT;
    return fmi3OK;
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
    INSTANCE_OR_ERROR(instance);
    REQUIRE("fmi3Terminate", IN(PH_EVENT) | IN(PH_CONT) | IN(PH_STEP));
    c->phase = PH_TERMINATED;
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance instance) {
    INSTANCE_OR_ERROR(instance);
    rt_reset(c);
    return fmi3OK;
}

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Float64 values[], size_t nValues) {
    INSTANCE_OR_ERROR(instance);
    if (nValues != nValueReferences)
        return (fmi3Status)rt_error(c, "model '%s': nValues (%u) != nValueReferences (%u) for scalar variables",
                                    MODEL_NAME, (unsigned)nValues, (unsigned)nValueReferences);
    return (fmi3Status)rt_get_real(c, valueReferences, nValueReferences, values);
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Float64 values[], size_t nValues) {
    INSTANCE_OR_ERROR(instance);
    REQUIRE("fmi3SetFloat64", ALIVE);
    if (nValues != nValueReferences)
        return (fmi3Status)rt_error(c, "model '%s': nValues (%u) != nValueReferences (%u) for scalar variables",
                                    MODEL_NAME, (unsigned)nValues, (unsigned)nValueReferences);
    return (fmi3Status)rt_set_real(c, valueReferences, nValueReferences, values);
}

#define NO_VARIABLES(kind, ctype, qualifier) \
fmi3Status fmi3Get##kind(fmi3Instance instance, const fmi3ValueReference valueReferences[], \
                         size_t nValueReferences, ctype values[], size_t nValues) { \
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)values; (void)nValues; \
    return (fmi3Status)rt_no_variables(c, #kind, nValueReferences); \
} \
fmi3Status fmi3Set##kind(fmi3Instance instance, const fmi3ValueReference valueReferences[], \
                         size_t nValueReferences, qualifier ctype values[], size_t nValues) { \
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)values; (void)nValues; \
    return (fmi3Status)rt_no_variables(c, #kind, nValueReferences); \
}
NO_VARIABLES(Float32, fmi3Float32, const)
NO_VARIABLES(Int8, fmi3Int8, const)
NO_VARIABLES(UInt8, fmi3UInt8, const)
NO_VARIABLES(Int16, fmi3Int16, const)
NO_VARIABLES(UInt16, fmi3UInt16, const)
NO_VARIABLES(Int32, fmi3Int32, const)
NO_VARIABLES(UInt32, fmi3UInt32, const)
NO_VARIABLES(Int64, fmi3Int64, const)
NO_VARIABLES(UInt64, fmi3UInt64, const)
NO_VARIABLES(Boolean, fmi3Boolean, const)
NO_VARIABLES(String, fmi3String, const)

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, size_t valueSizes[], fmi3Binary values[], size_t nValues) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)valueSizes; (void)values; (void)nValues;
    return (fmi3Status)rt_no_variables(c, "Binary", nValueReferences);
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, const size_t valueSizes[], const fmi3Binary values[],
                         size_t nValues) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)valueSizes; (void)values; (void)nValues;
    return (fmi3Status)rt_no_variables(c, "Binary", nValueReferences);
}

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, fmi3Clock values[]) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)values;
    return (fmi3Status)rt_no_variables(c, "Clock", nValueReferences);
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, const fmi3Clock values[]) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)values;
    return (fmi3Status)rt_no_variables(c, "Clock", nValueReferences);
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference valueReference,
                                               size_t *nDependencies) {
    INSTANCE_OR_ERROR(instance); (void)valueReference; (void)nDependencies;
    return (fmi3Status)rt_unsupported(c, "fmi3GetNumberOfVariableDependencies (see ModelStructure)");
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[], fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[], fmi3DependencyKind dependencyKinds[],
                                       size_t nDependencies) {
    INSTANCE_OR_ERROR(instance); (void)dependent; (void)elementIndicesOfDependent; (void)independents;
    (void)elementIndicesOfIndependents; (void)dependencyKinds; (void)nDependencies;
    return (fmi3Status)rt_unsupported(c, "fmi3GetVariableDependencies (see ModelStructure)");
}

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    INSTANCE_OR_ERROR(instance);
    return (fmi3Status)rt_get_state(c, FMUState);
}
fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState) {
    INSTANCE_OR_ERROR(instance);
    return (fmi3Status)rt_set_state(c, FMUState);
}
fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    INSTANCE_OR_ERROR(instance); (void)c;
    return (fmi3Status)rt_free_state(FMUState);
}
fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t *size) {
    INSTANCE_OR_ERROR(instance); (void)c; (void)FMUState;
    *size = SERIAL_SIZE;
    return fmi3OK;
}
fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte serializedState[],
                                 size_t size) {
    INSTANCE_OR_ERROR(instance);
    return (fmi3Status)rt_serialize(c, FMUState, serializedState, size);
}
fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[], size_t size,
                                   fmi3FMUState *FMUState) {
    INSTANCE_OR_ERROR(instance);
    return (fmi3Status)rt_deserialize(c, serializedState, size, FMUState);
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[],
                                        size_t nUnknowns, const fmi3ValueReference knowns[], size_t nKnowns,
                                        const fmi3Float64 seed[], size_t nSeed, fmi3Float64 sensitivity[],
                                        size_t nSensitivity) {
    INSTANCE_OR_ERROR(instance);
    if (nSeed != nKnowns || nSensitivity != nUnknowns)
        return (fmi3Status)rt_error(c, "model '%s': directional derivative needs nSeed == nKnowns and "
                                       "nSensitivity == nUnknowns", MODEL_NAME);
    return (fmi3Status)rt_derivative(c, unknowns, nUnknowns, knowns, nKnowns, seed, sensitivity, 0);
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                    const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                    size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
    INSTANCE_OR_ERROR(instance);
    if (nSeed != nUnknowns || nSensitivity != nKnowns)
        return (fmi3Status)rt_error(c, "model '%s': adjoint derivative needs nSeed == nUnknowns and "
                                       "nSensitivity == nKnowns", MODEL_NAME);
    return (fmi3Status)rt_derivative(c, unknowns, nUnknowns, knowns, nKnowns, seed, sensitivity, 1);
}

fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance) {
    INSTANCE_OR_ERROR(instance);
    return (fmi3Status)rt_unsupported(c, "fmi3EnterConfigurationMode (no structural parameters)");
}
fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance) {
    INSTANCE_OR_ERROR(instance);
    return (fmi3Status)rt_unsupported(c, "fmi3ExitConfigurationMode (no structural parameters)");
}

fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, fmi3Float64 intervals[],
                                  fmi3IntervalQualifier qualifiers[]) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)intervals; (void)qualifiers;
    return (fmi3Status)rt_no_variables(c, "Clock", nValueReferences);
}
fmi3Status fmi3GetIntervalFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                   size_t nValueReferences, fmi3UInt64 counters[], fmi3UInt64 resolutions[],
                                   fmi3IntervalQualifier qualifiers[]) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)counters; (void)resolutions; (void)qualifiers;
    return (fmi3Status)rt_no_variables(c, "Clock", nValueReferences);
}
fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, fmi3Float64 shifts[]) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)shifts;
    return (fmi3Status)rt_no_variables(c, "Clock", nValueReferences);
}
fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, fmi3UInt64 counters[], fmi3UInt64 resolutions[]) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)counters; (void)resolutions;
    return (fmi3Status)rt_no_variables(c, "Clock", nValueReferences);
}
fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, const fmi3Float64 intervals[]) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)intervals;
    return (fmi3Status)rt_no_variables(c, "Clock", nValueReferences);
}
fmi3Status fmi3SetIntervalFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                   size_t nValueReferences, const fmi3UInt64 counters[],
                                   const fmi3UInt64 resolutions[]) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)counters; (void)resolutions;
    return (fmi3Status)rt_no_variables(c, "Clock", nValueReferences);
}
fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, const fmi3Float64 shifts[]) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)shifts;
    return (fmi3Status)rt_no_variables(c, "Clock", nValueReferences);
}
fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, const fmi3UInt64 counters[],
                                const fmi3UInt64 resolutions[]) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)counters; (void)resolutions;
    return (fmi3Status)rt_no_variables(c, "Clock", nValueReferences);
}

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance) {
    INSTANCE_OR_ERROR(instance);
    return (fmi3Status)rt_unsupported(c, "fmi3EvaluateDiscreteStates (providesEvaluateDiscreteStates=false)");
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation,
                                    fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime) {
    int status, defined = 0;
    double next = 0.0;
    INSTANCE_OR_ERROR(instance);
    REQUIRE("fmi3UpdateDiscreteStates", IN(PH_EVENT));
    status = rt_event_update(c, &defined, &next);
    if (discreteStatesNeedUpdate) *discreteStatesNeedUpdate = fmi3False;
    if (terminateSimulation) *terminateSimulation = fmi3False;
    if (nominalsOfContinuousStatesChanged) *nominalsOfContinuousStatesChanged = fmi3False;
    if (valuesOfContinuousStatesChanged) *valuesOfContinuousStatesChanged = fmi3False;
    if (nextEventTimeDefined) *nextEventTimeDefined = defined ? fmi3True : fmi3False;
    if (nextEventTime) *nextEventTime = next;
    return (fmi3Status)status;
}

/* ---- Model Exchange ---- */
fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) {
    INSTANCE_OR_ERROR(instance);
    REQUIRE("fmi3EnterContinuousTimeMode", IN(PH_EVENT));
    c->phase = PH_CONT;
    return fmi3OK;
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation) {
    INSTANCE_OR_ERROR(instance); (void)noSetFMUStatePriorToCurrentPoint;
    REQUIRE("fmi3CompletedIntegratorStep", IN(PH_CONT));
    *enterEventMode = fmi3False;
    *terminateSimulation = fmi3False;
    return fmi3OK;
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) {
    INSTANCE_OR_ERROR(instance);
    REQUIRE("fmi3SetTime", IN(PH_EVENT) | IN(PH_CONT));
    c->s.v[VR_TIME] = time;
    return fmi3OK;
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
    INSTANCE_OR_ERROR(instance);
    REQUIRE("fmi3SetContinuousStates", IN(PH_EVENT) | IN(PH_CONT));
    return (fmi3Status)rt_set_states(c, continuousStates, nContinuousStates);
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
                                             size_t nContinuousStates) {
    INSTANCE_OR_ERROR(instance);
    return (fmi3Status)rt_get_derivatives(c, derivatives, nContinuousStates);
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[], size_t nEventIndicators) {
    INSTANCE_OR_ERROR(instance); (void)eventIndicators;
    if (nEventIndicators != 0)
        return (fmi3Status)rt_error(c, "model '%s': the model has no event indicators", MODEL_NAME);
    return fmi3OK;
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
    INSTANCE_OR_ERROR(instance);
    return (fmi3Status)rt_get_states(c, continuousStates, nContinuousStates);
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[],
                                             size_t nContinuousStates) {
    INSTANCE_OR_ERROR(instance);
    return (fmi3Status)rt_get_nominals(c, nominals, nContinuousStates);
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nEventIndicators) {
    INSTANCE_OR_ERROR(instance); (void)c;
    *nEventIndicators = 0;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nContinuousStates) {
    INSTANCE_OR_ERROR(instance); (void)c;
    *nContinuousStates = NX;
    return fmi3OK;
}

/* ---- Co-Simulation ---- */
fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
    INSTANCE_OR_ERROR(instance);
    return (fmi3Status)rt_unsupported(c, "fmi3EnterStepMode (hasEventMode=false)");
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                    size_t nValueReferences, const fmi3Int32 orders[], fmi3Float64 values[],
                                    size_t nValues) {
    INSTANCE_OR_ERROR(instance); (void)valueReferences; (void)nValueReferences; (void)orders; (void)values;
    (void)nValues;
    return (fmi3Status)rt_unsupported(c, "fmi3GetOutputDerivatives (maxOutputDerivativeOrder=0)");
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn,
                      fmi3Float64 *lastSuccessfulTime) {
    int status;
    INSTANCE_OR_ERROR(instance); (void)noSetFMUStatePriorToCurrentPoint;
    REQUIRE("fmi3DoStep", IN(PH_STEP));
#if MODEL_HAS_CS
    status = rt_do_step(c, currentCommunicationPoint, communicationStepSize);
#else
    (void)currentCommunicationPoint; (void)communicationStepSize;
    status = rt_unsupported(c, "fmi3DoStep");
#endif
    if (eventHandlingNeeded) *eventHandlingNeeded = fmi3False;
    if (terminateSimulation) *terminateSimulation = fmi3False;
    if (earlyReturn) *earlyReturn = fmi3False;
    if (lastSuccessfulTime) *lastSuccessfulTime = c->s.v[VR_TIME];
    return (fmi3Status)status;
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime) {
    INSTANCE_OR_ERROR(instance); (void)clockReference; (void)activationTime;
    return (fmi3Status)rt_unsupported(c, "fmi3ActivateModelPartition");
}
