/* The FMI 2.0 API (Model Exchange and Co-Simulation in one binary) for a zoo model (zoo.h).
 * Compiled with -DMODEL_GUID="{...}" (the guid of modelDescription.xml); with -DNO_OPTIONAL the binary does not export
 * the FMU state functions, fmi2GetDirectionalDerivative, fmi2SetRealInputDerivatives and fmi2GetRealOutputDerivatives.
 * fmi2GetDirectionalDerivative gives J dvKnown from the model's Jacobian (model.jacobian), or fails if there is none.
 * Every call is checked against the state machine of the standard; an fmi2Error puts the instance into the error
 * state, from which only getters, fmi2SetFMUstate, fmi2Reset and fmi2FreeInstance lead on.  Errors are always
 * logged, debug messages (the events of Model Exchange) only with logging on.
 * A model ends the simulation by setting ev->terminate in an event (zoo.h): fmi2NewDiscreteStates returns
 * terminateSimulation = fmi2True (Model Exchange), fmi2DoStep stops at that event and returns fmi2Discard, after which
 * fmi2GetBooleanStatus(fmi2Terminated) is fmi2True and fmi2GetRealStatus(fmi2LastSuccessfulTime) the time of the event
 * (Co-Simulation); why is always logged (category logTerminate).  The instance is then in the state ENDED (zoo.h). */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "fmi2Functions.h"
#include "zoo.h"

enum { ME = 1024, CS = 2048 };  /* added to a state mask: the function belongs to that interface only */

typedef struct {
    Sim s;
    fmi2CallbackFunctions cb;
    char *name;
    bool cs, logging;
} Instance;

static void vlog(const fmi2CallbackFunctions *cb, const char *name, fmi2Status status, const char *category,
                 const char *fmt, va_list ap) {
    char msg[512];
    vsnprintf(msg, sizeof msg, fmt, ap);
    if (cb->logger) cb->logger(cb->componentEnvironment, name, status, category, msg);
}

static void debug(Instance *c, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    if (c->logging) vlog(&c->cb, c->name, fmi2OK, "logEvents", fmt, ap);
    va_end(ap);
}

/* the model has ended the simulation: logged always (with the status the function returns) */
static void ended(Instance *c, fmi2Status status, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    vlog(&c->cb, c->name, status, "logTerminate", fmt, ap);
    va_end(ap);
    c->s.state = ENDED;
}

static fmi2Status fail(Instance *c, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    vlog(&c->cb, c->name, fmi2Error, "logStatusError", fmt, ap);
    va_end(ap);
    c->s.state = FAILED;
    return fmi2Error;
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

#define BEGIN(mask)                \
    Instance *inst = (Instance *)c; \
    if (!allowed(inst, __func__, (mask))) return fmi2Error

#define GETTABLE (INIT | EVENT | CONT | STEP | ENDED | TERMINATED | FAILED)
#define SETTABLE (INSTANTIATED | INIT | EVENT | CONT | STEP)

static fmi2Status values_io(Instance *c, const char *function, const fmi2ValueReference vr[], size_t nvr, Type type,
                            void *values, bool set) {
    char msg[256];
    return zoo_access(&c->s, vr, nvr, type, values, nvr, set, msg, sizeof msg) ? fmi2OK
                                                                                : fail(c, "%s: %s", function, msg);
}

/* ---------------------------------------------------------------------------------------------- common functions */
const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }

const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    BEGIN(ANY);
    inst->logging = loggingOn;
    return fmi2OK;
}

static void refuse(const fmi2CallbackFunctions *cb, fmi2String name, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    vlog(cb, name ? name : "?", fmi2Error, "logStatusError", fmt, ap);
    va_end(ap);
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    if (!functions || !functions->allocateMemory || !functions->freeMemory) return NULL;
    if (!instanceName || !*instanceName) {
        refuse(functions, instanceName, "fmi2Instantiate: missing instance name");
        return NULL;
    }
    if (!fmuGUID || strcmp(fmuGUID, MODEL_GUID)) {
        refuse(functions, instanceName, "fmi2Instantiate: GUID %s does not match %s", fmuGUID ? fmuGUID : "NULL",
               MODEL_GUID);
        return NULL;
    }
    if (fmuType != fmi2CoSimulation && (fmuType != fmi2ModelExchange || model.cs_only)) {
        refuse(functions, instanceName, "fmi2Instantiate: interface type %d is not supported", (int)fmuType);
        return NULL;
    }
    Instance *inst = functions->allocateMemory(1, sizeof(Instance));
    inst->cb = *functions;
    inst->name = functions->allocateMemory(strlen(instanceName) + 1, 1);
    strcpy(inst->name, instanceName);
    inst->cs = fmuType == fmi2CoSimulation;
    inst->logging = loggingOn;
    inst->s.m = functions->allocateMemory(1, model.size);
    inst->s.state = INSTANTIATED;
    model.start(inst->s.m);
    return inst;
}

void fmi2FreeInstance(fmi2Component c) {
    Instance *inst = c;
    if (!inst) return;
    inst->cb.freeMemory(inst->s.m);
    inst->cb.freeMemory(inst->name);
    inst->cb.freeMemory(inst);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    BEGIN(INSTANTIATED);
    inst->s.time = inst->s.t_in = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    BEGIN(INSTANTIATED);
    inst->s.state = INIT;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    BEGIN(INIT);
    zoo_refresh(&inst->s);
    if (inst->cs) {  /* Co-Simulation handles the initial event here; Model Exchange in fmi2NewDiscreteStates */
        inst->s.state = STEP;
        zoo_event_iteration(&inst->s);
    } else {
        inst->s.state = EVENT;
    }
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c) {
    BEGIN(EVENT | CONT | STEP | ENDED);
    inst->s.state = TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
    BEGIN(ANY);
    inst->s = (Sim){.state = INSTANTIATED, .m = inst->s.m};
    model.start(inst->s.m);
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    BEGIN(GETTABLE);
    return values_io(inst, __func__, vr, nvr, F64, value, false);
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    BEGIN(GETTABLE);
    return values_io(inst, __func__, vr, nvr, I32, value, false);
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    BEGIN(GETTABLE);
    bool b[nvr + 1];
    fmi2Status status = values_io(inst, __func__, vr, nvr, BOOL, b, false);
    for (size_t i = 0; status == fmi2OK && i < nvr; i++) value[i] = b[i];
    return status;
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    BEGIN(GETTABLE);
    return nvr ? fail(inst, "%s: no String variable has value reference %u", __func__, vr[0]) : fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    BEGIN(SETTABLE);
    return values_io(inst, __func__, vr, nvr, F64, (void *)value, true);
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
    BEGIN(SETTABLE);
    return values_io(inst, __func__, vr, nvr, I32, (void *)value, true);
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
    BEGIN(SETTABLE);
    bool b[nvr + 1];
    for (size_t i = 0; i < nvr; i++) b[i] = value[i] != fmi2False;
    return values_io(inst, __func__, vr, nvr, BOOL, b, true);
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
    BEGIN(SETTABLE);
    return nvr ? fail(inst, "%s: no String variable has value reference %u", __func__, vr[0]) : fmi2OK;
}

#ifndef NO_OPTIONAL
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    BEGIN(ANY);
    if (!*FMUstate) *FMUstate = inst->cb.allocateMemory(1, zoo_snapshot_size());
    zoo_save(&inst->s, *FMUstate);
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    BEGIN(ANY);
    if (!FMUstate || !zoo_load(&inst->s, FMUstate, zoo_snapshot_size()))
        return fail(inst, "%s: invalid FMU state", __func__);
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    BEGIN(ANY);
    inst->cb.freeMemory(*FMUstate);
    *FMUstate = NULL;
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size) {
    BEGIN(ANY);
    *size = zoo_snapshot_size();
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[], size_t size) {
    BEGIN(ANY);
    if (size != zoo_snapshot_size())
        return fail(inst, "%s: size %zu, expected %zu", __func__, size, zoo_snapshot_size());
    memcpy(serializedState, FMUstate, size);
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *FMUstate) {
    BEGIN(ANY);
    if (!zoo_snapshot_valid(serializedState, size))
        return fail(inst, "%s: not a serialized state of this FMU (%zu bytes)", __func__, size);
    if (!*FMUstate) *FMUstate = inst->cb.allocateMemory(1, size);
    memcpy(*FMUstate, serializedState, size);
    return fmi2OK;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                        const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[]) {
    BEGIN(GETTABLE);
    char msg[256];
    return zoo_derivatives(&inst->s, vUnknown_ref, nUnknown, vKnown_ref, nKnown, dvKnown, dvUnknown, false, msg,
                           sizeof msg) ? fmi2OK : fail(inst, "%s: %s", __func__, msg);
}
#endif

/* ------------------------------------------------------------------------------------------------ Model Exchange */
fmi2Status fmi2EnterEventMode(fmi2Component c) {
    BEGIN(ME | CONT);
    inst->s.state = EVENT;
    return fmi2OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *eventInfo) {
    BEGIN(ME | EVENT);
    zoo_event(&inst->s);
    const Events *ev = &inst->s.ev;
    *eventInfo = (fmi2EventInfo){
        .newDiscreteStatesNeeded = ev->again,
        .terminateSimulation = ev->terminate,
        .nominalsOfContinuousStatesChanged = fmi2False,
        .valuesOfContinuousStatesChanged = ev->values_changed,
        .nextEventTimeDefined = ev->next_time_defined,
        .nextEventTime = ev->next_time,
    };
    debug(inst, "event at t = %.17g%s", inst->s.time, ev->values_changed ? ": continuous states re-initialized" : "");
    if (ev->terminate)
        ended(inst, fmi2OK, "%s: the model ends the simulation at t = %g (terminateSimulation)", __func__,
              inst->s.time);
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
    BEGIN(ME | EVENT);
    if (inst->s.ev.again)
        return fail(inst, "%s: the event iteration is not finished (newDiscreteStatesNeeded was fmi2True)", __func__);
    inst->s.state = CONT;
    return fmi2OK;
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation) {
    BEGIN(ME | CONT);
    bool terminate = false;
    *enterEventMode = model.completed && model.completed(inst->s.m, inst->s.time, &terminate);
    *terminateSimulation = terminate;
    if (terminate)
        ended(inst, fmi2OK, "%s: the model ends the simulation at t = %g (terminateSimulation)", __func__,
              inst->s.time);
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) {
    BEGIN(ME | EVENT | CONT);
    inst->s.time = time;
    return fmi2OK;
}

/* copies n doubles to dst from src (after updating the model), if n is the expected number */
static fmi2Status copy(Instance *c, const char *function, double *dst, const double *src, size_t n, size_t expected) {
    if (n != expected) return fail(c, "%s: %zu elements passed, the model has %zu", function, n, expected);
    zoo_refresh(&c->s);
    memcpy(dst, src, n * sizeof(double));
    return fmi2OK;
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    BEGIN(ME | EVENT | CONT);
    return copy(inst, __func__, STATES(inst->s.m), x, nx, model.nx);
}

#define ME_GETTABLE (ME | INIT | EVENT | CONT | ENDED | TERMINATED | FAILED)

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx) {
    BEGIN(ME_GETTABLE);
    return copy(inst, __func__, derivatives, DERIVATIVES(inst->s.m), nx, model.nx);
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni) {
    BEGIN(ME_GETTABLE);
    return copy(inst, __func__, eventIndicators, INDICATORS(inst->s.m), ni, model.nz);
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    BEGIN(ME_GETTABLE);
    return copy(inst, __func__, x, STATES(inst->s.m), nx, model.nx);
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx) {
    BEGIN(ME_GETTABLE);
    double ones[model.nx + 1];
    for (size_t i = 0; i < model.nx; i++) ones[i] = 1;
    return copy(inst, __func__, x_nominal, ones, nx, model.nx);
}

/* --------------------------------------------------------------------------------------------------- Co-Simulation */
#ifndef NO_OPTIONAL
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    BEGIN(CS | INSTANTIATED | INIT | STEP);
    for (size_t i = 0; i < nvr; i++) {
        if (order[i] != 1) return fail(inst, "%s: order %d given, only order 1 is supported", __func__, order[i]);
        if (!model.set_input_derivative || !model.set_input_derivative(inst->s.m, vr[i], value[i]))
            return fail(inst, "%s: value reference %u is not an input that can be interpolated", __func__, vr[i]);
    }
    inst->s.t_in = inst->s.time;
    return fmi2OK;
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[]) {
    BEGIN(CS | STEP | ENDED | TERMINATED | FAILED);
    zoo_update(inst->s.m, inst->s.time, inst->s.t_in);
    for (size_t i = 0; i < nvr; i++) {
        int k = zoo_state_index(vr[i]);
        if (order[i] != 1 || k < 0)
            return fail(inst, "%s: no derivative of order %d for value reference %u", __func__, order[i], vr[i]);
        value[i] = DERIVATIVES(inst->s.m)[k];
    }
    return fmi2OK;
}
#endif

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    BEGIN(CS | STEP);
    double t = currentCommunicationPoint, h = communicationStepSize;
    char msg[256];
    if (fabs(t - inst->s.time) > TIME_EPS(t))
        return fail(inst, "%s: currentCommunicationPoint = %.17g, but the FMU is at t = %.17g", __func__, t,
                    inst->s.time);
    if (h < 0) return fail(inst, "%s: negative communicationStepSize %g", __func__, h);
    if (model.step_error && model.step_error(inst->s.m, t, h, msg, sizeof msg))
        return fail(inst, "%s %s", __func__, msg);
    zoo_integrate(&inst->s, t + h);
    if (inst->s.ev.terminate) {
        ended(inst, fmi2Discard, "%s: the model ends the simulation at t = %g, in the step from t = %g to %g "
              "(fmi2Discard; fmi2Terminated is true, fmi2LastSuccessfulTime %g)", __func__, inst->s.time, t, t + h,
              inst->s.time);
        return fmi2Discard;
    }
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component c) {
    BEGIN(CS | STEP);
    return fail(inst, "%s: fmi2DoStep never returns fmi2Pending", __func__);
}

/* fmi2DoStep is synchronous: only the last successful time and the termination flag are available (after fmi2Discard,
   whether the model ended the simulation, and when) */
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    BEGIN(CS | STEP | ENDED | TERMINATED | FAILED);
    return fmi2Discard;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    BEGIN(CS | STEP | ENDED | TERMINATED | FAILED);
    if (s != fmi2LastSuccessfulTime) return fmi2Discard;
    *value = inst->s.time;
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
    BEGIN(CS | STEP | ENDED | TERMINATED | FAILED);
    return fmi2Discard;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    BEGIN(CS | STEP | ENDED | TERMINATED | FAILED);
    if (s != fmi2Terminated) return fmi2Discard;
    *value = inst->s.ev.terminate;
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    BEGIN(CS | STEP | ENDED | TERMINATED | FAILED);
    return fmi2Discard;
}
