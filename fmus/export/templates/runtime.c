/* runtime.c: the runtime shared by the FMI 2.0 and 3.0 wrappers (fmi2.c, fmi3.c),
 * pasted into each of them at @RUNTIME@.
 *
 * Rendered by fmus.export.c_source.render(): this head comment, up to and including the line
 * "end of template notes", is dropped; each placeholder @NAME@ (an @, capital letters, digits or
 * underscores, an @) is replaced verbatim by the value given for NAME. A placeholder without a value,
 * or a value without a placeholder, is an error. Nothing else is interpreted: braces, percent signs
 * and backslashes are C, as written.
 *
 * No placeholders: this file is copied as it is.
 * end of template notes */
/* ---------------------------------------------------------------------------
 * Runtime shared by the FMI 2.0 and 3.0 wrappers: the instance, value access
 * with range checks, the clock's hits, the RK4 Co-Simulation step, FMU states
 * and derivatives. Status codes 0..4 are OK, Warning, Discard, Error, Fatal in
 * both versions.
 *
 * The clock (HAS_CLOCK): hits t_k = OFFSET + k * SAMPLE_TIME, k from an integer
 * counter (never accumulated); t is on hit k within HIT_EPS. Committing hit k:
 * h := H(t_k, x, xd, u, p) and xd := F(t_k, x, xd, u, p) from the pre-hit values,
 * k := k + 1. A hit "pending" at the current time (t0 after initialization if t0
 * is a hit; the end of a doStep that lands on a hit) is committed at the start of
 * the next doStep (Co-Simulation) or in the event iteration (Model Exchange),
 * with the inputs as then set; until then the held values, outputs and
 * derivatives read are those after the hit's refresh of h from the current
 * inputs (xd is not committed), as the master logs them at a hit.
 * ------------------------------------------------------------------------- */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "model.h"

#define ST_OK 0
#define ST_ERROR 3

enum { PH_INSTANTIATED, PH_INIT, PH_EVENT, PH_CONT, PH_STEP, PH_TERMINATED };
static const char *const phase_names[] = {
    "the Instantiated state", "Initialization Mode", "Event Mode", "Continuous-Time Mode", "Step Mode",
    "the Terminated state"};
#define IN(ph) (1u << (ph))
#define ALIVE (IN(PH_INSTANTIATED) | IN(PH_INIT) | IN(PH_EVENT) | IN(PH_CONT) | IN(PH_STEP))

typedef struct {            /* everything that defines the FMU state */
    double v[N_VR];         /* all variables, indexed by value reference */
    int params_checked;     /* constraints checked since the last parameter change */
    int pending;            /* hit number `hit` is at the current time and not committed yet */
    long long hit;          /* the number k of the next hit not committed */
} Snapshot;

#define HIT_EPS (1e-9 * SAMPLE_TIME)

#define SNAPSHOT_MAGIC 0x53554d46u  /* "FMUS" */
#define SERIAL_SIZE (2 * sizeof(unsigned) + sizeof(Snapshot))

typedef struct {
    Snapshot s;
    int phase;
    int is_cs;
    int logging_on;
    char *name;
    API_FIELDS                       /* version-specific callbacks */
    double jac[ARRAY_SIZE(JAC_ROWS * JAC_COLS)];
    double k1[ARRAY_SIZE(NX)], k2[ARRAY_SIZE(NX)], k3[ARRAY_SIZE(NX)], k4[ARRAY_SIZE(NX)], xt[ARRAY_SIZE(NX)];
    double xd_next[ARRAY_SIZE(NXD)], h_next[ARRAY_SIZE(NH)];
} Instance;

static void api_log(Instance *c, int status, const char *category, const char *message);

static int rt_error(Instance *c, const char *format, ...) {
    char buffer[1024];
    va_list args;
    va_start(args, format);
    vsnprintf(buffer, sizeof buffer, format, args);
    va_end(args);
    api_log(c, ST_ERROR, "logStatusError", buffer);
    return ST_ERROR;
}

static int rt_allowed(Instance *c, const char *function, unsigned phases) {
    if (phases & IN(c->phase)) return 1;
    rt_error(c, "model '%s': %s must not be called in %s", MODEL_NAME, function, phase_names[c->phase]);
    return 0;
}

static Instance *rt_new(const char *name, int is_cs, int logging_on) {
    Instance *c = (Instance *)calloc(1, sizeof(Instance));
    if (c == NULL) return NULL;
    if (name == NULL) name = MODEL_NAME;
    c->name = (char *)malloc(strlen(name) + 1);
    if (c->name == NULL) { free(c); return NULL; }
    strcpy(c->name, name);
    memcpy(c->s.v, model_start, sizeof c->s.v);
    c->s.params_checked = 0;
    c->s.pending = 0;
    c->s.hit = 0;
    c->phase = PH_INSTANTIATED;
    c->is_cs = is_cs;
    c->logging_on = logging_on;
    return c;
}

static void rt_free(Instance *c) {
    if (c == NULL) return;
    free(c->name);
    free(c);
}

static void rt_reset(Instance *c) {
    memcpy(c->s.v, model_start, sizeof c->s.v);
    c->s.params_checked = 0;
    c->s.pending = 0;
    c->s.hit = 0;
    c->phase = PH_INSTANTIATED;
}

static int rt_check_parameters(Instance *c) {
    char message[1024];
    if (c->s.params_checked) return ST_OK;
    if (model_check_constraints(c->s.v + VR_P, message, sizeof message)) return rt_error(c, "%s", message);
    c->s.params_checked = 1;
    return ST_OK;
}

#if HAS_CLOCK
static double rt_hit_time(long long k) { return OFFSET + (double)k * SAMPLE_TIME; }

/* the number of the first hit at or after t (within HIT_EPS) */
static long long rt_first_hit(double t) {
    double k = ceil((t - OFFSET) / SAMPLE_TIME - 1e-9);
    return k > 0.0 ? (long long)k : 0;
}

/* commit the next hit: h := H, xd := F from the pre-hit values, at its time t_k */
static void rt_commit(Instance *c) {
    double *v = c->s.v;
    model_hit(rt_hit_time(c->s.hit), v + VR_X, v + VR_XD, v + VR_U, v + VR_P, c->xd_next, c->h_next);
    if (NXD > 0) memcpy(v + VR_XD, c->xd_next, NXD * sizeof(double));
    if (NH > 0) memcpy(v + VR_H, c->h_next, NH * sizeof(double));
    c->s.hit++;
    c->s.pending = 0;
}

/* commit every hit up to t (the pending one, normally) */
static void rt_commit_due(Instance *c, double t) {
    while (rt_hit_time(c->s.hit) <= t + HIT_EPS) rt_commit(c);
    c->s.pending = 0;
}

static void rt_mark_pending(Instance *c) {
    c->s.pending = fabs(c->s.v[VR_TIME] - rt_hit_time(c->s.hit)) <= HIT_EPS;
}
#endif

/* while a hit is pending: the held values refreshed from the current inputs (H reads no h), xd kept */
static void rt_refresh(Instance *c) {
#if HAS_CLOCK
    double *v = c->s.v;
    if (c->s.pending)
        model_hit(rt_hit_time(c->s.hit), v + VR_X, v + VR_XD, v + VR_U, v + VR_P, c->xd_next, v + VR_H);
#else
    (void)c;
#endif
}

static void rt_update(Instance *c) {
    double *v = c->s.v;
    rt_refresh(c);
    model_derivatives(v[VR_TIME], v + VR_X, v + VR_H, v + VR_U, v + VR_P, v + VR_DX);
    model_outputs(v[VR_TIME], v + VR_X, v + VR_H, v + VR_U, v + VR_P, v + VR_Y);
}

static int rt_get_real(Instance *c, const unsigned *vr, size_t n, double *value) {
    size_t i;
    int need_update = 0;
    for (i = 0; i < n; i++) {
        if (vr[i] >= N_VR) return rt_error(c, "model '%s': unknown value reference %u", MODEL_NAME, vr[i]);
        if (vr[i] >= VR_DX && vr[i] < VR_U) need_update = 1;
        if (vr[i] >= VR_Y && vr[i] < VR_P) need_update = 1;
        if (vr[i] >= VR_H && vr[i] < VR_H + NH) need_update = 1;
    }
    if (need_update) {
        if (rt_check_parameters(c) != ST_OK) return ST_ERROR;
        rt_update(c);
    }
    for (i = 0; i < n; i++) value[i] = c->s.v[vr[i]];
    return ST_OK;
}

static int rt_set_real(Instance *c, const unsigned *vr, size_t n, const double *value) {
    size_t i;
    for (i = 0; i < n; i++) {
        unsigned r = vr[i];
        double x = value[i];
        int positive = 0, tunable;
        if (r >= N_VR) return rt_error(c, "model '%s': unknown value reference %u", MODEL_NAME, r);
#if MODEL_HAS_CS
        positive = (r == VR_STEP);
#endif
        tunable = positive || (r >= VR_P && r < VR_X0);
        if (r >= VR_X && r < VR_DX) {
            if (c->phase != PH_INSTANTIATED && c->phase != PH_INIT)
                return rt_error(c, "model '%s': the start value of state '%s' can only be set before the end of "
                                   "initialization (then use SetContinuousStates)", MODEL_NAME, model_names[r]);
        } else if (r >= VR_U && r < VR_Y) {
            /* inputs can be set at any time */
        } else if (r >= VR_X0 && r < VR_XD) {
            int k = (int)(r - VR_X0);
            if (c->phase != PH_INSTANTIATED && c->phase != PH_INIT)
                return rt_error(c, "model '%s': the fixed parameter '%s' can only be set before the end of "
                                   "initialization", MODEL_NAME, model_names[r]);
            if (!isfinite(x))
                return rt_error(c, "model '%s': parameter '%s' = %g is not finite", MODEL_NAME, model_names[r], x);
            c->s.v[k < NX ? VR_X + k : VR_XD + (k - NX)] = x;  /* the start parameter sets its state */
        } else if (r >= VR_XD && r < VR_H + NH) {
            if (c->phase != PH_INSTANTIATED && c->phase != PH_INIT)
                return rt_error(c, "model '%s': the start value of '%s' can only be set before the end of "
                                   "initialization", MODEL_NAME, model_names[r]);
        } else if (tunable) {
            if (c->phase == PH_CONT)
                return rt_error(c, "model '%s': tunable parameter '%s' can only be changed in Event Mode, "
                                   "not in Continuous-Time Mode", MODEL_NAME, model_names[r]);
            if (!(x >= model_min[r] && x <= model_max[r]) || (positive && !(x > 0.0)))
                return rt_error(c, "model '%s': parameter '%s' = %.17g%s is outside its range [%g, %g]%s",
                                MODEL_NAME, model_names[r], x, model_units[r], model_min[r], model_max[r],
                                model_units[r]);
            c->s.params_checked = 0;
        } else {
            return rt_error(c, "model '%s': variable '%s' (value reference %u) cannot be set", MODEL_NAME,
                            model_names[r], r);
        }
        c->s.v[r] = x;
    }
    return ST_OK;
}

#if MODEL_HAS_CS
static int rt_states_finite(Instance *c) {
    int i;
    for (i = 0; i < NX; i++)
        if (!isfinite(c->s.v[VR_X + i]))
            return rt_error(c, "model '%s': state '%s' is not finite (%g) at t = %.17g", MODEL_NAME,
                            model_names[VR_X + i], c->s.v[VR_X + i], c->s.v[VR_TIME]);
    return ST_OK;
}

/* Classical RK4 from t0 over span with inputs and held values constant: ceil(span/rk4_step) equal substeps
   that end exactly at t0 + span. */
static void rt_integrate(Instance *c, double t0, double span) {
    double *v = c->s.v, *x = v + VR_X;
    const double *h = v + VR_H, *u = v + VR_U, *p = v + VR_P;
    double dt, ts;
    long n, k;
    int i;
    if (NX == 0 || !(span > 0.0)) return;
    n = (long)ceil(span / v[VR_STEP] - 1e-9);
    if (n < 1) n = 1;
    dt = span / (double)n;
    for (k = 0; k < n; k++) {
        ts = t0 + (double)k * dt;
        model_derivatives(ts, x, h, u, p, c->k1);
        for (i = 0; i < NX; i++) c->xt[i] = x[i] + 0.5 * dt * c->k1[i];
        model_derivatives(ts + 0.5 * dt, c->xt, h, u, p, c->k2);
        for (i = 0; i < NX; i++) c->xt[i] = x[i] + 0.5 * dt * c->k2[i];
        model_derivatives(ts + 0.5 * dt, c->xt, h, u, p, c->k3);
        for (i = 0; i < NX; i++) c->xt[i] = x[i] + dt * c->k3[i];
        model_derivatives(ts + dt, c->xt, h, u, p, c->k4);
        for (i = 0; i < NX; i++) x[i] += dt / 6.0 * (c->k1[i] + 2.0 * c->k2[i] + 2.0 * c->k3[i] + c->k4[i]);
    }
}

/* One communication step: the pending hit committed with the inputs as now set, RK4 to each hit strictly
   inside (t, t + H) where the hit is committed with the held inputs, RK4 to t + H; a hit there is pending. */
static int rt_do_step(Instance *c, double t, double H) {
    double *v = c->s.v;
    double end = t + H;
#if HAS_CLOCK
    double cur = t, tk;
#endif
    if (!(H >= 0.0) || !isfinite(H))
        return rt_error(c, "model '%s': communication step size %g must be finite and >= 0", MODEL_NAME, H);
    if (rt_check_parameters(c) != ST_OK) return ST_ERROR;
    v[VR_TIME] = t;
#if HAS_CLOCK
    rt_commit_due(c, t);
    if (H == 0.0) return ST_OK;
    for (tk = rt_hit_time(c->s.hit); tk < end - HIT_EPS; tk = rt_hit_time(c->s.hit)) {
        rt_integrate(c, cur, tk - cur);
        cur = tk;
        v[VR_TIME] = tk;
        rt_commit(c);
    }
    rt_integrate(c, cur, end - cur);
    v[VR_TIME] = end;
    rt_mark_pending(c);
#else
    if (H == 0.0) return ST_OK;
    rt_integrate(c, t, H);
    v[VR_TIME] = end;
#endif
    return rt_states_finite(c);
}
#endif

static int rt_row(unsigned r) {
    if (r >= VR_DX && r < VR_U) return (int)(r - VR_DX);
    if (r >= VR_Y && r < VR_P) return NX + (int)(r - VR_Y);
    return -1;
}

static int rt_col(unsigned r) {
    if (r >= VR_X && r < VR_DX) return (int)(r - VR_X);
    if (r >= VR_U && r < VR_Y) return NX + (int)(r - VR_U);
    return -1;
}

/* sensitivity = J seed (forward) or J^T seed (adjoint), J from the exact Jacobian */
static int rt_derivative(Instance *c, const unsigned *unknowns, size_t n_unknowns, const unsigned *knowns,
                         size_t n_knowns, const double *seed, double *sensitivity, int adjoint) {
    const double *v = c->s.v;
    size_t i, j;
    for (i = 0; i < n_unknowns; i++)
        if (unknowns[i] >= N_VR || rt_row(unknowns[i]) < 0)
            return rt_error(c, "model '%s': unknown %u of a directional derivative is not a state derivative "
                               "or an output", MODEL_NAME, unknowns[i]);
    for (j = 0; j < n_knowns; j++)
        if (knowns[j] >= N_VR || rt_col(knowns[j]) < 0)
            return rt_error(c, "model '%s': known %u of a directional derivative is not a state or an input",
                            MODEL_NAME, knowns[j]);
    if (rt_check_parameters(c) != ST_OK) return ST_ERROR;
    rt_refresh(c);
    model_jacobian(v[VR_TIME], v + VR_X, v + VR_H, v + VR_U, v + VR_P, c->jac);
    if (!adjoint) {
        for (i = 0; i < n_unknowns; i++) {
            double sum = 0.0;
            int row = rt_row(unknowns[i]);
            for (j = 0; j < n_knowns; j++) sum += c->jac[row * JAC_COLS + rt_col(knowns[j])] * seed[j];
            sensitivity[i] = sum;
        }
    } else {
        for (j = 0; j < n_knowns; j++) {
            double sum = 0.0;
            int col = rt_col(knowns[j]);
            for (i = 0; i < n_unknowns; i++) sum += seed[i] * c->jac[rt_row(unknowns[i]) * JAC_COLS + col];
            sensitivity[j] = sum;
        }
    }
    return ST_OK;
}

static int rt_get_state(Instance *c, void **state) {
    Snapshot *s = (Snapshot *)*state;
    if (s == NULL) {
        s = (Snapshot *)malloc(sizeof(Snapshot));
        if (s == NULL) return rt_error(c, "model '%s': out of memory for an FMU state", MODEL_NAME);
    }
    *s = c->s;
    *state = s;
    return ST_OK;
}

static int rt_set_state(Instance *c, const void *state) {
    if (state == NULL) return rt_error(c, "model '%s': FMU state is NULL", MODEL_NAME);
    c->s = *(const Snapshot *)state;
    return ST_OK;
}

static int rt_free_state(void **state) {
    if (state != NULL && *state != NULL) {
        free(*state);
        *state = NULL;
    }
    return ST_OK;
}

static int rt_serialize(Instance *c, const void *state, unsigned char *bytes, size_t size) {
    unsigned header[2];
    if (state == NULL) return rt_error(c, "model '%s': FMU state is NULL", MODEL_NAME);
    if (size != SERIAL_SIZE)
        return rt_error(c, "model '%s': serialized FMU state needs %u bytes, got %u", MODEL_NAME,
                        (unsigned)SERIAL_SIZE, (unsigned)size);
    header[0] = SNAPSHOT_MAGIC;
    header[1] = N_VR;
    memcpy(bytes, header, sizeof header);
    memcpy(bytes + sizeof header, state, sizeof(Snapshot));
    return ST_OK;
}

static int rt_deserialize(Instance *c, const unsigned char *bytes, size_t size, void **state) {
    unsigned header[2];
    if (size != SERIAL_SIZE)
        return rt_error(c, "model '%s': serialized FMU state has %u bytes, expected %u", MODEL_NAME,
                        (unsigned)size, (unsigned)SERIAL_SIZE);
    memcpy(header, bytes, sizeof header);
    if (header[0] != SNAPSHOT_MAGIC || header[1] != N_VR)
        return rt_error(c, "model '%s': serialized FMU state does not belong to this model", MODEL_NAME);
    if (*state == NULL) {
        *state = malloc(sizeof(Snapshot));
        if (*state == NULL) return rt_error(c, "model '%s': out of memory for an FMU state", MODEL_NAME);
    }
    memcpy(*state, bytes + sizeof header, sizeof(Snapshot));
    return ST_OK;
}

static int rt_set_states(Instance *c, const double *x, size_t n) {
    if (n != NX) return rt_error(c, "model '%s': %u continuous states given, the model has %d", MODEL_NAME,
                                 (unsigned)n, NX);
    if (NX > 0) memcpy(c->s.v + VR_X, x, NX * sizeof(double));
    return ST_OK;
}

static int rt_get_states(Instance *c, double *x, size_t n) {
    if (n != NX) return rt_error(c, "model '%s': %u continuous states requested, the model has %d", MODEL_NAME,
                                 (unsigned)n, NX);
    if (NX > 0) memcpy(x, c->s.v + VR_X, NX * sizeof(double));
    return ST_OK;
}

static int rt_get_derivatives(Instance *c, double *dx, size_t n) {
    if (n != NX) return rt_error(c, "model '%s': %u derivatives requested, the model has %d", MODEL_NAME,
                                 (unsigned)n, NX);
    if (rt_check_parameters(c) != ST_OK) return ST_ERROR;
    rt_update(c);
    if (NX > 0) memcpy(dx, c->s.v + VR_DX, NX * sizeof(double));
    return ST_OK;
}

static int rt_get_nominals(Instance *c, double *nominals, size_t n) {
    size_t i;
    if (n != NX) return rt_error(c, "model '%s': %u nominals requested, the model has %d", MODEL_NAME,
                                 (unsigned)n, NX);
    for (i = 0; i < n; i++) nominals[i] = 1.0;
    return ST_OK;
}

static int rt_exit_initialization(Instance *c) {
    if (rt_check_parameters(c) != ST_OK) return ST_ERROR;
#if HAS_CLOCK
    c->s.hit = rt_first_hit(c->s.v[VR_TIME]);
    rt_mark_pending(c);
#endif
    c->phase = c->is_cs ? PH_STEP : PH_EVENT;
    return ST_OK;
}

/* Model Exchange, one pass of the event iteration: the hit at the current time committed (once: the
   counter moves on), the next hit announced as a time event. */
static int rt_event_update(Instance *c, int *next_time_defined, double *next_time) {
    if (rt_check_parameters(c) != ST_OK) return ST_ERROR;
#if HAS_CLOCK
    rt_commit_due(c, c->s.v[VR_TIME]);
    *next_time_defined = 1;
    *next_time = rt_hit_time(c->s.hit);
#else
    *next_time_defined = 0;
    *next_time = 0.0;
#endif
    return ST_OK;
}

static int rt_no_variables(Instance *c, const char *type, size_t n) {
    if (n == 0) return ST_OK;
    return rt_error(c, "model '%s': the model has no variables of type %s", MODEL_NAME, type);
}

static int rt_unsupported(Instance *c, const char *function) {
    return rt_error(c, "model '%s': %s is not supported by this FMU", MODEL_NAME, function);
}

#define INSTANCE_OR_ERROR(comp) \
    Instance *c = (Instance *)(comp); \
    if (c == NULL) return ERROR_STATUS
#define REQUIRE(function, phases) \
    if (!rt_allowed(c, function, phases)) return ERROR_STATUS
