/* The FMI 3.0 API (Model Exchange and Co-Simulation in one binary) for a zoo model (zoo.h).
 * Compiled with -DMODEL_GUID="{...}" (the instantiationToken of modelDescription.xml).  Co-Simulation handles events
 * inside fmi3DoStep (hasEventMode="false": eventModeUsed must be false).  Every call is checked against the state
 * machine of the standard; an fmi3Error puts the instance into the error state, from which only getters,
 * fmi3SetFMUState, fmi3Reset and fmi3FreeInstance lead on.  Errors are always logged, debug messages (the events of
 * Model Exchange) only with logging on.  Structural parameters are set in Configuration Mode (from Instantiated; there
 * are no tunable ones, hence no Reconfiguration Mode); fmi3ExitConfigurationMode resizes the arrays (model.configure).
 * fmi3GetDirectionalDerivative and fmi3GetAdjointDerivative work from the model's Jacobian (model.jacobian), if any.
 * The standard's other functions (other types, clocks, ...) exist and fail, as nothing in the zoo uses them.
 * A model ends the simulation by setting ev->terminate in an event (zoo.h): fmi3UpdateDiscreteStates returns
 * terminateSimulation = true (Model Exchange); fmi3DoStep stops at that event and returns fmi3OK with
 * terminateSimulation = true and lastSuccessfulTime the time of the event, and earlyReturn = true if that is before
 * the end of the step and the importer allowed early return (earlyReturnAllowed: the standard lists the end of the
 * simulation signalled by terminateSimulation among the reasons for earlyReturn = true, which only an importer that
 * allows early return may get), else false (Co-Simulation); why is always logged (category logTerminate).  The
 * instance is then in the state ENDED (zoo.h). */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3Functions.h"
#include "zoo.h"

enum { ME = 1024, CS = 2048 };  /* added to a state mask: the function belongs to that interface only */

typedef struct {
    Sim s;
    fmi3InstanceEnvironment env;
    fmi3LogMessageCallback logger;
    bool cs, logging, early_return_allowed;
} Instance;

static void vlog(fmi3LogMessageCallback logger, fmi3InstanceEnvironment env, fmi3Status status, const char *category,
                 const char *fmt, va_list ap) {
    char msg[512];
    vsnprintf(msg, sizeof msg, fmt, ap);
    if (logger) logger(env, status, category, msg);
}

static void debug(Instance *c, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    if (c->logging) vlog(c->logger, c->env, fmi3OK, "logEvents", fmt, ap);
    va_end(ap);
}

/* the model has ended the simulation: logged always */
static void ended(Instance *c, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    vlog(c->logger, c->env, fmi3OK, "logTerminate", fmt, ap);
    va_end(ap);
    c->s.state = ENDED;
}

static fmi3Status fail(Instance *c, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    vlog(c->logger, c->env, fmi3Error, "logStatusError", fmt, ap);
    va_end(ap);
    c->s.state = FAILED;
    return fmi3Error;
}

static bool allowed(Instance *c, const char *function, int mask) {
    if (!c) return false;
    if ((mask & ME && c->cs) || (mask & CS && !c->cs))
        fail(c, "%s: not a function of %s", function, c->cs ? "Co-Simulation" : "Model Exchange");
    else if (!(mask & c->s.state))
        fail(c, "%s: illegal call in %s", function, zoo_state_name(c->s.state));
    else
        return true;
    return false;
}

#define BEGIN(mask)                       \
    Instance *inst = (Instance *)instance; \
    if (!allowed(inst, __func__, (mask))) return fmi3Error

#define GETTABLE (INIT | EVENT | CONT | STEP | ENDED | TERMINATED | FAILED)
#define SETTABLE (INSTANTIATED | CONFIG | INIT | EVENT | CONT | STEP)

/* ---------------------------------------------------------------------------------------------- common functions */
const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
    BEGIN(ANY);
    inst->logging = loggingOn;
    return fmi3OK;
}

static void refuse(fmi3LogMessageCallback logger, fmi3InstanceEnvironment env, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    vlog(logger, env, fmi3Error, "logStatusError", fmt, ap);
    va_end(ap);
}

static Instance *instantiate(const char *function, fmi3String name, fmi3String token, bool cs, bool loggingOn,
                             fmi3InstanceEnvironment env, fmi3LogMessageCallback logger) {
    if (!name || !*name) {
        refuse(logger, env, "%s: missing instance name", function);
        return NULL;
    }
    if (!token || strcmp(token, MODEL_GUID)) {
        refuse(logger, env, "%s: instantiationToken %s does not match %s", function, token ? token : "NULL",
               MODEL_GUID);
        return NULL;
    }
    if (!cs && model.cs_only) {
        refuse(logger, env, "%s: the FMU does not support Model Exchange", function);
        return NULL;
    }
    Instance *inst = calloc(1, sizeof(Instance));
    inst->env = env;
    inst->logger = logger;
    inst->cs = cs;
    inst->logging = loggingOn;
    inst->s.m = calloc(1, model.size);
    inst->s.state = INSTANTIATED;
    model.start(inst->s.m);
    return inst;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
    return instantiate(__func__, instanceName, instantiationToken, false, loggingOn, instanceEnvironment, logMessage);
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                         fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate) {
    if (eventModeUsed) {
        refuse(logMessage, instanceEnvironment, "%s: event mode is not supported (hasEventMode=\"false\")", __func__);
        return NULL;
    }
    Instance *inst =
        instantiate(__func__, instanceName, instantiationToken, true, loggingOn, instanceEnvironment, logMessage);
    if (inst) inst->early_return_allowed = earlyReturnAllowed;
    return inst;
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                               fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption) {
    refuse(logMessage, instanceEnvironment, "%s: Scheduled Execution is not supported", __func__);
    return NULL;
}

void fmi3FreeInstance(fmi3Instance instance) {
    Instance *inst = instance;
    if (!inst) return;
    free(inst->s.m);
    free(inst);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    BEGIN(INSTANTIATED);
    inst->s.time = inst->s.t_in = startTime;
    inst->s.state = INIT;
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    BEGIN(INIT);
    zoo_refresh(&inst->s);
    if (inst->cs) {  /* Co-Simulation handles the initial event here; Model Exchange in fmi3UpdateDiscreteStates */
        inst->s.state = STEP;
        zoo_event_iteration(&inst->s);
    } else {
        inst->s.state = EVENT;
    }
    return fmi3OK;
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
    BEGIN(ME | CONT);
    inst->s.state = EVENT;
    return fmi3OK;
}

fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance) {
    BEGIN(INSTANTIATED);
    if (!model.configure) return fail(inst, "%s: there are no structural parameters", __func__);
    inst->s.state = CONFIG;
    return fmi3OK;
}

fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance) {
    BEGIN(CONFIG);
    model.configure(inst->s.m);
    inst->s.state = INSTANTIATED;
    return fmi3OK;
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
    BEGIN(EVENT | CONT | STEP | ENDED);
    inst->s.state = TERMINATED;
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance instance) {
    BEGIN(ANY);
    inst->s = (Sim){.state = INSTANTIATED, .m = inst->s.m};
    model.start(inst->s.m);
    return fmi3OK;
}

/* ------------------------------------------------------------------------------------------- getters and setters */
static fmi3Status values_io(Instance *c, const char *function, const fmi3ValueReference vr[], size_t nvr, Type type,
                            void *values, size_t nValues, bool set) {
    char msg[256];
    return zoo_access(&c->s, vr, nvr, type, values, nValues, set, msg, sizeof msg) ? fmi3OK
                                                                                  : fail(c, "%s: %s", function, msg);
}

#define GETTER(T, type)                                                                                     \
    fmi3Status fmi3Get##T(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3##T values[], \
                          size_t nValues) {                                                                 \
        BEGIN(GETTABLE);                                                                                    \
        return values_io(inst, __func__, vr, nvr, type, values, nValues, false);                            \
    }                                                                                                       \
    fmi3Status fmi3Set##T(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,                 \
                          const fmi3##T values[], size_t nValues) {                                         \
        BEGIN(SETTABLE);                                                                                    \
        return values_io(inst, __func__, vr, nvr, type, (void *)values, nValues, true);                     \
    }

GETTER(Float64, F64)
GETTER(Float32, F32)
GETTER(Int32, I32)
GETTER(Boolean, BOOL)
GETTER(UInt64, U64)

/* types that no zoo model has */
#define NO_VARIABLES(function, mask, params)                                                                     \
    fmi3Status function params {                                                                                 \
        BEGIN(mask);                                                                                             \
        return nvr ? fail(inst, "%s: no variable of this type has value reference %u", __func__, vr[0]) : fmi3OK; \
    }
#define VRS fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr
#define NO_TYPE(T)                                                                   \
    NO_VARIABLES(fmi3Get##T, GETTABLE, (VRS, fmi3##T values[], size_t nValues))       \
    NO_VARIABLES(fmi3Set##T, SETTABLE, (VRS, const fmi3##T values[], size_t nValues))

NO_TYPE(Int8)
NO_TYPE(UInt8)
NO_TYPE(Int16)
NO_TYPE(UInt16)
NO_TYPE(UInt32)
NO_TYPE(Int64)
NO_TYPE(String)
NO_VARIABLES(fmi3GetBinary, GETTABLE, (VRS, size_t valueSizes[], fmi3Binary values[], size_t nValues))
NO_VARIABLES(fmi3SetBinary, SETTABLE, (VRS, const size_t valueSizes[], const fmi3Binary values[], size_t nValues))
NO_VARIABLES(fmi3GetClock, GETTABLE, (VRS, fmi3Clock values[]))
NO_VARIABLES(fmi3SetClock, SETTABLE, (VRS, const fmi3Clock values[]))

/* --------------------------------------------------------------------------------------------------- FMU states */
fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    BEGIN(ANY);
    if (!*FMUState) *FMUState = malloc(zoo_snapshot_size());
    zoo_save(&inst->s, *FMUState);
    return fmi3OK;
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState) {
    BEGIN(ANY);
    if (!FMUState || !zoo_load(&inst->s, FMUState, zoo_snapshot_size()))
        return fail(inst, "%s: invalid FMU state", __func__);
    return fmi3OK;
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    BEGIN(ANY);
    free(*FMUState);
    *FMUState = NULL;
    return fmi3OK;
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t *size) {
    BEGIN(ANY);
    *size = zoo_snapshot_size();
    return fmi3OK;
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte serializedState[],
                                 size_t size) {
    BEGIN(ANY);
    if (size != zoo_snapshot_size())
        return fail(inst, "%s: size %zu, expected %zu", __func__, size, zoo_snapshot_size());
    memcpy(serializedState, FMUState, size);
    return fmi3OK;
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[], size_t size,
                                   fmi3FMUState *FMUState) {
    BEGIN(ANY);
    if (!zoo_snapshot_valid(serializedState, size))
        return fail(inst, "%s: not a serialized state of this FMU (%zu bytes)", __func__, size);
    if (!*FMUState) *FMUState = malloc(size);
    memcpy(*FMUState, serializedState, size);
    return fmi3OK;
}

/* ------------------------------------------------------------------------------------------ partial derivatives */
/* from the model's Jacobian (model.jacobian; without one they fail), of scalar variables: directional J seed with
   nSeed = nKnowns and nSensitivity = nUnknowns, adjoint seed^T J with nSeed = nUnknowns and nSensitivity = nKnowns */
static fmi3Status derivatives(Instance *c, const char *function, const fmi3ValueReference unknowns[],
                              size_t nUnknowns, const fmi3ValueReference knowns[], size_t nKnowns,
                              const fmi3Float64 seed[], size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity,
                              bool adjoint) {
    char msg[256];
    size_t n_seed = adjoint ? nUnknowns : nKnowns, n_sensitivity = adjoint ? nKnowns : nUnknowns;
    if (model.jacobian && (nSeed != n_seed || nSensitivity != n_sensitivity))
        return fail(c, "%s: nSeed = %zu and nSensitivity = %zu, expected %zu and %zu (one per %s and per %s)",
                    function, nSeed, nSensitivity, n_seed, n_sensitivity, adjoint ? "unknown" : "known",
                    adjoint ? "known" : "unknown");
    return zoo_derivatives(&c->s, unknowns, nUnknowns, knowns, nKnowns, seed, sensitivity, adjoint, msg, sizeof msg)
               ? fmi3OK
               : fail(c, "%s: %s", function, msg);
}

#define DERIVATIVES_ARGS                                                                                           \
    (fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns, const fmi3ValueReference knowns[], \
     size_t nKnowns, const fmi3Float64 seed[], size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity)

fmi3Status fmi3GetDirectionalDerivative DERIVATIVES_ARGS {
    BEGIN(GETTABLE);
    return derivatives(inst, __func__, unknowns, nUnknowns, knowns, nKnowns, seed, nSeed, sensitivity, nSensitivity,
                       false);
}

fmi3Status fmi3GetAdjointDerivative DERIVATIVES_ARGS {
    BEGIN(GETTABLE);
    return derivatives(inst, __func__, unknowns, nUnknowns, knowns, nKnowns, seed, nSeed, sensitivity, nSensitivity,
                       true);
}

/* ------------------------------------------------------------------------------ what the zoo does not provide */
#define UNSUPPORTED(function, why, params)          \
    fmi3Status function params {                    \
        BEGIN(ANY);                                 \
        return fail(inst, "%s: %s", __func__, why); \
    }

#define NO_CLOCKS "there are no clocks"

UNSUPPORTED(fmi3GetNumberOfVariableDependencies, "use the ModelStructure of modelDescription.xml",
            (fmi3Instance instance, fmi3ValueReference valueReference, size_t *nDependencies))
UNSUPPORTED(fmi3GetVariableDependencies, "use the ModelStructure of modelDescription.xml",
            (fmi3Instance instance, fmi3ValueReference dependent, size_t elementIndicesOfDependent[],
             fmi3ValueReference independents[], size_t elementIndicesOfIndependents[],
             fmi3DependencyKind dependencyKinds[], size_t nDependencies))
UNSUPPORTED(fmi3GetIntervalDecimal, NO_CLOCKS, (VRS, fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[]))
UNSUPPORTED(fmi3GetIntervalFraction, NO_CLOCKS,
            (VRS, fmi3UInt64 counters[], fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[]))
UNSUPPORTED(fmi3GetShiftDecimal, NO_CLOCKS, (VRS, fmi3Float64 shifts[]))
UNSUPPORTED(fmi3GetShiftFraction, NO_CLOCKS, (VRS, fmi3UInt64 counters[], fmi3UInt64 resolutions[]))
UNSUPPORTED(fmi3SetIntervalDecimal, NO_CLOCKS, (VRS, const fmi3Float64 intervals[]))
UNSUPPORTED(fmi3SetIntervalFraction, NO_CLOCKS, (VRS, const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]))
UNSUPPORTED(fmi3SetShiftDecimal, NO_CLOCKS, (VRS, const fmi3Float64 shifts[]))
UNSUPPORTED(fmi3SetShiftFraction, NO_CLOCKS, (VRS, const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]))
UNSUPPORTED(fmi3EvaluateDiscreteStates, NO_CLOCKS, (fmi3Instance instance))
UNSUPPORTED(fmi3ActivateModelPartition, "Scheduled Execution is not supported",
            (fmi3Instance instance, fmi3ValueReference clockReference, fmi3Float64 activationTime))
UNSUPPORTED(fmi3EnterStepMode, "event mode is not supported (hasEventMode=\"false\")", (fmi3Instance instance))

/* ------------------------------------------------------------------------------------------------ Model Exchange */
fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation, fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime) {
    BEGIN(ME | EVENT);
    zoo_event(&inst->s);
    const Events *ev = &inst->s.ev;
    *discreteStatesNeedUpdate = ev->again;
    *nominalsOfContinuousStatesChanged = false;
    *terminateSimulation = ev->terminate;
    *valuesOfContinuousStatesChanged = ev->values_changed;
    *nextEventTimeDefined = ev->next_time_defined;
    *nextEventTime = ev->next_time;
    debug(inst, "event at t = %.17g%s", inst->s.time, ev->values_changed ? ": continuous states re-initialized" : "");
    if (ev->terminate)
        ended(inst, "%s: the model ends the simulation at t = %g (terminateSimulation)", __func__, inst->s.time);
    return fmi3OK;
}

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) {
    BEGIN(ME | EVENT);
    if (inst->s.ev.again)
        return fail(inst, "%s: the event iteration is not finished (discreteStatesNeedUpdate was true)", __func__);
    inst->s.state = CONT;
    return fmi3OK;
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation) {
    BEGIN(ME | CONT);
    bool terminate = false;
    *enterEventMode = model.completed && model.completed(inst->s.m, inst->s.time, &terminate);
    *terminateSimulation = terminate;
    if (terminate)
        ended(inst, "%s: the model ends the simulation at t = %g (terminateSimulation)", __func__, inst->s.time);
    return fmi3OK;
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) {
    BEGIN(ME | EVENT | CONT);
    inst->s.time = time;
    return fmi3OK;
}

/* copies n doubles to dst from src (after updating the model), if n is the expected number */
static fmi3Status copy(Instance *c, const char *function, double *dst, const double *src, size_t n, size_t expected) {
    if (n != expected) return fail(c, "%s: %zu elements passed, the model has %zu", function, n, expected);
    zoo_refresh(&c->s);
    memcpy(dst, src, n * sizeof(double));
    return fmi3OK;
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
    BEGIN(ME | EVENT | CONT);
    return copy(inst, __func__, STATES(inst->s.m), continuousStates, nContinuousStates, zoo_nx(inst->s.m));
}

#define ME_GETTABLE (ME | INIT | EVENT | CONT | ENDED | TERMINATED | FAILED)

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
                                             size_t nContinuousStates) {
    BEGIN(ME_GETTABLE);
    return copy(inst, __func__, derivatives, DERIVATIVES(inst->s.m), nContinuousStates, zoo_nx(inst->s.m));
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[], size_t nEventIndicators) {
    BEGIN(ME_GETTABLE);
    return copy(inst, __func__, eventIndicators, INDICATORS(inst->s.m), nEventIndicators, model.nz);
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[], size_t nContinuousStates) {
    BEGIN(ME_GETTABLE);
    return copy(inst, __func__, continuousStates, STATES(inst->s.m), nContinuousStates, zoo_nx(inst->s.m));
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[], size_t nContinuousStates) {
    BEGIN(ME_GETTABLE);
    size_t nx = zoo_nx(inst->s.m);
    double ones[nx + 1];
    for (size_t i = 0; i < nx; i++) ones[i] = 1;
    return copy(inst, __func__, nominals, ones, nContinuousStates, nx);
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nEventIndicators) {
    BEGIN(ME | ANY);
    *nEventIndicators = model.nz;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nContinuousStates) {
    BEGIN(ME | ANY);
    *nContinuousStates = zoo_nx(inst->s.m);
    return fmi3OK;
}

/* --------------------------------------------------------------------------------------------------- Co-Simulation */
fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                    size_t nValueReferences, const fmi3Int32 orders[], fmi3Float64 values[],
                                    size_t nValues) {
    BEGIN(CS | STEP | ENDED | TERMINATED | FAILED);
    if (nValues != nValueReferences)
        return fail(inst, "%s: %zu values for %zu scalar outputs", __func__, nValues, nValueReferences);
    zoo_update(inst->s.m, inst->s.time, inst->s.t_in);
    for (size_t i = 0; i < nValueReferences; i++) {
        int k = zoo_state_index(valueReferences[i]);
        if (orders[i] != 1 || k < 0)
            return fail(inst, "%s: no derivative of order %d for value reference %u", __func__, orders[i],
                        valueReferences[i]);
        values[i] = DERIVATIVES(inst->s.m)[k];
    }
    return fmi3OK;
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn,
                      fmi3Float64 *lastSuccessfulTime) {
    BEGIN(CS | STEP);
    double t = currentCommunicationPoint, h = communicationStepSize;
    char msg[256];
    *eventHandlingNeeded = *terminateSimulation = *earlyReturn = false;
    *lastSuccessfulTime = inst->s.time;
    if (fabs(t - inst->s.time) > TIME_EPS(t))
        return fail(inst, "%s: currentCommunicationPoint = %.17g, but the FMU is at t = %.17g", __func__, t,
                    inst->s.time);
    if (h < 0) return fail(inst, "%s: negative communicationStepSize %g", __func__, h);
    if (model.step_error && model.step_error(inst->s.m, t, h, msg, sizeof msg))
        return fail(inst, "%s %s", __func__, msg);
    zoo_integrate(&inst->s, t + h);
    *lastSuccessfulTime = inst->s.time;
    if (inst->s.ev.terminate) {
        bool early = inst->s.time < t + h - TIME_EPS(t + h);
        *terminateSimulation = true;
        *earlyReturn = early && inst->early_return_allowed;
        ended(inst, "%s: the model ends the simulation at t = %g, %s the step from t = %g to %g (terminateSimulation, "
              "lastSuccessfulTime %g%s)", __func__, inst->s.time, early ? "inside" : "at the end of", t, t + h,
              inst->s.time, *earlyReturn ? ", earlyReturn" : "");
    }
    return fmi3OK;
}
