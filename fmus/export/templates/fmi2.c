/* fmi2.c: the FMI 2.0 API of the generated model (sources/fmi2.c of the FMU).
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
/* FMI 2.0 wrapper of the generated model; see the runtime above. */
#include "fmi2Functions.h"

#define API_FIELDS fmi2CallbackLogger logger; fmi2ComponentEnvironment environment;
#define ERROR_STATUS fmi2Error

@RUNTIME@
static void api_log(Instance *c, int status, const char *category, const char *message) {
    if (c != NULL && c->logger != NULL)
        c->logger(c->environment, c->name, (fmi2Status)status, category, "%s", message);
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    size_t i;
    INSTANCE_OR_ERROR(comp);
    for (i = 0; i < nCategories; i++)
        if (categories[i] == NULL || strcmp(categories[i], "logStatusError") != 0) {
            rt_error(c, "model '%s': unknown log category '%s'", MODEL_NAME, categories[i] ? categories[i] : "");
            return fmi2Error;
        }
    c->logging_on = loggingOn;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    Instance *c;
    const char *problem = NULL;
    (void)fmuResourceLocation; (void)visible;
    if (fmuGUID == NULL || strcmp(fmuGUID, MODEL_TOKEN) != 0)
        problem = "the GUID does not match the one this binary was built with";
    if (fmuType == fmi2ModelExchange && !MODEL_HAS_ME) problem = "this FMU does not support Model Exchange";
    if (fmuType == fmi2CoSimulation && !MODEL_HAS_CS) problem = "this FMU does not support Co-Simulation";
    if (problem != NULL) {
        if (functions != NULL && functions->logger != NULL)
            functions->logger(functions->componentEnvironment, instanceName, fmi2Error, "logStatusError",
                              "model '%s': %s", MODEL_NAME, problem);
        return NULL;
    }
    c = rt_new(instanceName, fmuType == fmi2CoSimulation, loggingOn);
    if (c == NULL) return NULL;
    if (functions != NULL) {
        c->logger = functions->logger;
        c->environment = functions->componentEnvironment;
    }
    return c;
}

void fmi2FreeInstance(fmi2Component comp) { rt_free((Instance *)comp); }

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    INSTANCE_OR_ERROR(comp);
    (void)toleranceDefined; (void)tolerance; (void)stopTimeDefined; (void)stopTime;
    REQUIRE("fmi2SetupExperiment", IN(PH_INSTANTIATED));
    c->s.v[VR_TIME] = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp) {
    INSTANCE_OR_ERROR(comp);
    REQUIRE("fmi2EnterInitializationMode", IN(PH_INSTANTIATED));
    c->phase = PH_INIT;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp) {
    INSTANCE_OR_ERROR(comp);
    REQUIRE("fmi2ExitInitializationMode", IN(PH_INIT));
    return (fmi2Status)rt_exit_initialization(c);
}

fmi2Status fmi2Terminate(fmi2Component comp) {
    INSTANCE_OR_ERROR(comp);
    REQUIRE("fmi2Terminate", IN(PH_EVENT) | IN(PH_CONT) | IN(PH_STEP));
    c->phase = PH_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component comp) {
    INSTANCE_OR_ERROR(comp);
    rt_reset(c);
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    INSTANCE_OR_ERROR(comp);
    return (fmi2Status)rt_get_real(c, vr, nvr, value);
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    INSTANCE_OR_ERROR(comp);
    REQUIRE("fmi2SetReal", ALIVE);
    return (fmi2Status)rt_set_real(c, vr, nvr, value);
}

fmi2Status fmi2GetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    INSTANCE_OR_ERROR(comp); (void)vr; (void)value;
    return (fmi2Status)rt_no_variables(c, "Integer", nvr);
}
fmi2Status fmi2GetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    INSTANCE_OR_ERROR(comp); (void)vr; (void)value;
    return (fmi2Status)rt_no_variables(c, "Boolean", nvr);
}
fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    INSTANCE_OR_ERROR(comp); (void)vr; (void)value;
    return (fmi2Status)rt_no_variables(c, "String", nvr);
}
fmi2Status fmi2SetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[]) {
    INSTANCE_OR_ERROR(comp); (void)vr; (void)value;
    return (fmi2Status)rt_no_variables(c, "Integer", nvr);
}
fmi2Status fmi2SetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[]) {
    INSTANCE_OR_ERROR(comp); (void)vr; (void)value;
    return (fmi2Status)rt_no_variables(c, "Boolean", nvr);
}
fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
    INSTANCE_OR_ERROR(comp); (void)vr; (void)value;
    return (fmi2Status)rt_no_variables(c, "String", nvr);
}

fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *state) {
    INSTANCE_OR_ERROR(comp);
    return (fmi2Status)rt_get_state(c, state);
}
fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate state) {
    INSTANCE_OR_ERROR(comp);
    return (fmi2Status)rt_set_state(c, state);
}
fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *state) {
    INSTANCE_OR_ERROR(comp); (void)c;
    return (fmi2Status)rt_free_state(state);
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component comp, fmi2FMUstate state, size_t *size) {
    INSTANCE_OR_ERROR(comp); (void)c; (void)state;
    *size = SERIAL_SIZE;
    return fmi2OK;
}
fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate state, fmi2Byte bytes[], size_t size) {
    INSTANCE_OR_ERROR(comp);
    return (fmi2Status)rt_serialize(c, state, (unsigned char *)bytes, size);
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte bytes[], size_t size, fmi2FMUstate *state) {
    INSTANCE_OR_ERROR(comp);
    return (fmi2Status)rt_deserialize(c, (const unsigned char *)bytes, size, state);
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component comp, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[]) {
    INSTANCE_OR_ERROR(comp);
    return (fmi2Status)rt_derivative(c, vUnknown_ref, nUnknown, vKnown_ref, nKnown, dvKnown, dvUnknown, 0);
}

/* ---- Model Exchange ---- */
fmi2Status fmi2EnterEventMode(fmi2Component comp) {
    INSTANCE_OR_ERROR(comp);
    REQUIRE("fmi2EnterEventMode", IN(PH_EVENT) | IN(PH_CONT));
    c->phase = PH_EVENT;
    return fmi2OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component comp, fmi2EventInfo *info) {
    int status, defined = 0;
    double next = 0.0;
    INSTANCE_OR_ERROR(comp);
    REQUIRE("fmi2NewDiscreteStates", IN(PH_EVENT));
    status = rt_event_update(c, &defined, &next);
    info->newDiscreteStatesNeeded = fmi2False;
    info->terminateSimulation = fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = fmi2False;
    info->nextEventTimeDefined = defined ? fmi2True : fmi2False;
    info->nextEventTime = next;
    return (fmi2Status)status;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component comp) {
    INSTANCE_OR_ERROR(comp);
    REQUIRE("fmi2EnterContinuousTimeMode", IN(PH_EVENT));
    c->phase = PH_CONT;
    return fmi2OK;
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component comp, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation) {
    INSTANCE_OR_ERROR(comp); (void)noSetFMUStatePriorToCurrentPoint;
    REQUIRE("fmi2CompletedIntegratorStep", IN(PH_CONT));
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component comp, fmi2Real time) {
    INSTANCE_OR_ERROR(comp);
    REQUIRE("fmi2SetTime", IN(PH_EVENT) | IN(PH_CONT));
    c->s.v[VR_TIME] = time;
    return fmi2OK;
}

fmi2Status fmi2SetContinuousStates(fmi2Component comp, const fmi2Real x[], size_t nx) {
    INSTANCE_OR_ERROR(comp);
    REQUIRE("fmi2SetContinuousStates", IN(PH_EVENT) | IN(PH_CONT));
    return (fmi2Status)rt_set_states(c, x, nx);
}

fmi2Status fmi2GetDerivatives(fmi2Component comp, fmi2Real derivatives[], size_t nx) {
    INSTANCE_OR_ERROR(comp);
    return (fmi2Status)rt_get_derivatives(c, derivatives, nx);
}

fmi2Status fmi2GetEventIndicators(fmi2Component comp, fmi2Real eventIndicators[], size_t ni) {
    INSTANCE_OR_ERROR(comp); (void)eventIndicators;
    if (ni != 0) return (fmi2Status)rt_error(c, "model '%s': the model has no event indicators", MODEL_NAME);
    return fmi2OK;
}

fmi2Status fmi2GetContinuousStates(fmi2Component comp, fmi2Real x[], size_t nx) {
    INSTANCE_OR_ERROR(comp);
    return (fmi2Status)rt_get_states(c, x, nx);
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component comp, fmi2Real x_nominal[], size_t nx) {
    INSTANCE_OR_ERROR(comp);
    return (fmi2Status)rt_get_nominals(c, x_nominal, nx);
}

/* ---- Co-Simulation ---- */
fmi2Status fmi2SetRealInputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    INSTANCE_OR_ERROR(comp); (void)vr; (void)nvr; (void)order; (void)value;
    return (fmi2Status)rt_unsupported(c, "fmi2SetRealInputDerivatives (canInterpolateInputs=false)");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[]) {
    INSTANCE_OR_ERROR(comp); (void)vr; (void)nvr; (void)order; (void)value;
    return (fmi2Status)rt_unsupported(c, "fmi2GetRealOutputDerivatives (maxOutputDerivativeOrder=0)");
}

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    INSTANCE_OR_ERROR(comp); (void)noSetFMUStatePriorToCurrentPoint;
    REQUIRE("fmi2DoStep", IN(PH_STEP));
#if MODEL_HAS_CS
    return (fmi2Status)rt_do_step(c, currentCommunicationPoint, communicationStepSize);
#else
    (void)currentCommunicationPoint; (void)communicationStepSize;
    return (fmi2Status)rt_unsupported(c, "fmi2DoStep");
#endif
}

fmi2Status fmi2CancelStep(fmi2Component comp) {
    INSTANCE_OR_ERROR(comp);
    return (fmi2Status)rt_unsupported(c, "fmi2CancelStep (doStep never returns fmi2Pending)");
}

fmi2Status fmi2GetStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Status *value) {
    INSTANCE_OR_ERROR(comp); (void)c;
    if (s != fmi2DoStepStatus) return fmi2Discard;
    *value = fmi2OK;
    return fmi2OK;
}

fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Real *value) {
    INSTANCE_OR_ERROR(comp);
    if (s != fmi2LastSuccessfulTime) return fmi2Discard;
    *value = c->s.v[VR_TIME];
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Integer *value) {
    INSTANCE_OR_ERROR(comp); (void)c; (void)s; (void)value;
    return fmi2Discard;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Boolean *value) {
    INSTANCE_OR_ERROR(comp); (void)c;
    if (s != fmi2Terminated) return fmi2Discard;
    *value = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component comp, const fmi2StatusKind s, fmi2String *value) {
    INSTANCE_OR_ERROR(comp); (void)c; (void)s; (void)value;
    return fmi2Discard;
}
