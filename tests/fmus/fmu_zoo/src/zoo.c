/* What the FMI 2.0 and 3.0 API layers share: variable access, event iteration, FMU state snapshots, and the
 * Co-Simulation solver (classical RK4 with the fixed internal step model.cs_step and event handling inside). */
#include <stdio.h>
#include <string.h>

#include "zoo.h"

static const size_t type_size[] = {sizeof(double), sizeof(float), sizeof(int32_t), sizeof(bool), sizeof(uint64_t)};

static const int settable_in[] = {
    [INPUT] = INSTANTIATED | INIT | EVENT | CONT | STEP,
    [DISCRETE_INPUT] = INSTANTIATED | INIT | EVENT | STEP,
    [FIXED] = INSTANTIATED | INIT,
    [TUNABLE] = INSTANTIATED | INIT | EVENT | STEP,
    [CALCULATED] = 0,
    [STRUCTURAL] = CONFIG,
};

static const char *const access_name[] = {
    [INPUT] = "an input",
    [DISCRETE_INPUT] = "a discrete input, set in Event Mode",
    [FIXED] = "a fixed parameter or has an exact start value",
    [TUNABLE] = "a tunable parameter",
    [CALCULATED] = "calculated",
    [STRUCTURAL] = "a structural parameter, set in Configuration Mode",
};

const char *zoo_state_name(int state) {
    static const char *const names[] = {"Instantiated", "Initialization Mode", "Event Mode", "Continuous-Time Mode",
                                        "Step Mode", "Terminated", "the error state", "Configuration Mode",
                                        "the state after terminateSimulation (call Terminate)"};
    for (int i = 0; i < 9; i++)
        if (state == 1 << i) return names[i];
    return "an unknown state";
}

const Variable *zoo_variable(unsigned vr) {
    for (size_t i = 0; i < model.nvars; i++)
        if (model.vars[i].vr == vr) return &model.vars[i];
    return NULL;
}

void zoo_update(Model *m, double t, double t_in) {
    if (model.update) model.update(m, t, t_in);
}

void zoo_refresh(Sim *s) {
    if (s->state == INIT && model.initialize) model.initialize(s->m);
    zoo_update(s->m, s->time, s->t_in);
}

static size_t structural(const Model *m, unsigned vr) {
    return *(const uint64_t *)FIELD(m, zoo_variable(vr)->offset);
}

size_t zoo_size(const Model *m, const Variable *v) {
    size_t n = v->n;
    for (int k = 0; k < 2 && v->dims[k]; k++) n *= structural(m, v->dims[k]);
    return n;
}

size_t zoo_nx(const Model *m) { return model.nx_vr ? structural(m, model.nx_vr) : model.nx; }

static double element(Type type, const char *p) {
    switch (type) {
        case F64: return *(const double *)p;
        case F32: return *(const float *)p;
        case I32: return *(const int32_t *)p;
        case U64: return *(const uint64_t *)p;
        default: return *(const bool *)p;
    }
}

static bool check_set(const Sim *s, const Variable *v, size_t n, const char *values, char *msg, size_t size) {
    if (!(settable_in[v->access] & s->state)) {
        snprintf(msg, size, "%s cannot be set in %s: it is %s", v->name, zoo_state_name(s->state),
                 access_name[v->access]);
        return false;
    }
    for (size_t k = 0; v->min < v->max && k < n; k++) {
        double value = element(v->type, values + k * type_size[v->type]);
        if (!(value >= v->min && value <= v->max)) {
            snprintf(msg, size, "%s = %g is outside its range [%g, %g]", v->name, value, v->min, v->max);
            return false;
        }
    }
    return true;
}

bool zoo_access(Sim *s, const unsigned vr[], size_t nvr, Type type, void *values, size_t nvalues, bool set,
                char *msg, size_t size) {
    char *p = values;
    size_t count = 0;
    if (!set) zoo_refresh(s);
    for (size_t i = 0; i < nvr; i++) {
        const Variable *v = zoo_variable(vr[i]);
        if (vr[i] == 0 && (type != F64 || set)) {
            snprintf(msg, size, "time (value reference 0) can only be read, as a float");
            return false;
        }
        if (vr[i] != 0 && (!v || v->type != type)) {
            snprintf(msg, size, "no variable of this type has value reference %u", vr[i]);
            return false;
        }
        size_t n = v ? zoo_size(s->m, v) : 1, bytes = n * type_size[type];
        if (count + n > nvalues) {
            count += n;
            break;
        }
        if (!v) {
            memcpy(p, &s->time, bytes);
        } else if (!set) {
            memcpy(p, FIELD(s->m, v->offset), bytes);
        } else {
            if (!check_set(s, v, n, p, msg, size)) return false;
            memcpy(FIELD(s->m, v->offset), p, bytes);
            if (v->access == INPUT || v->access == DISCRETE_INPUT) s->t_in = s->time;
        }
        p += bytes;
        count += n;
    }
    if (count != nvalues) {
        snprintf(msg, size, "%zu values passed, but the value references have %s elements", nvalues,
                 count < nvalues ? "fewer" : "more");
        return false;
    }
    return true;
}

int zoo_state_index(unsigned vr) {
    const Variable *v = zoo_variable(vr);
    if (!v || v->type != F64 || v->n != 1 || v->dims[0] || v->offset < model.x) return -1;
    size_t k = (v->offset - model.x) / sizeof(double);
    return k < model.nx && model.x + k * sizeof(double) == v->offset ? (int)k : -1;
}

void zoo_event(Sim *s) {
    s->ev.values_changed = false;
    s->ev.next_time_defined = false;
    s->ev.terminate = false;
    s->ev.again = false;
    if (model.event) model.event(s->m, s->time, &s->ev);
    zoo_update(s->m, s->time, s->t_in);
}

void zoo_event_iteration(Sim *s) {
    for (int k = 0; k < 100; k++) {
        zoo_event(s);
        if (!s->ev.again || s->ev.terminate) break;
    }
}

/* one RK4 step from (t, x0) over h; leaves the model at t + h, updated */
static void rk4(Model *m, double t, double h, double t_in, const double *x0) {
    static const double c[] = {0, 0.5, 0.5, 1}, w[] = {1, 2, 2, 1};
    size_t nx = zoo_nx(m);
    double *x = STATES(m), *dx = DERIVATIVES(m), sum[nx + 1];
    memset(sum, 0, sizeof sum);
    for (int k = 0; k < 4; k++) {
        for (size_t i = 0; i < nx; i++) x[i] = x0[i] + (k ? c[k] * h * dx[i] : 0);
        zoo_update(m, t + c[k] * h, t_in);
        for (size_t i = 0; i < nx; i++) sum[i] += w[k] * dx[i];
    }
    for (size_t i = 0; i < nx; i++) x[i] = x0[i] + h / 6 * sum[i];
    zoo_update(m, t + h, t_in);
}

/* an event indicator has changed its domain (z > 0 or z <= 0); one that starts on 0 (an event was just handled
   there) has not */
static bool crossed(double z0, double z1) { return (z0 > 0 && z1 <= 0) || (z0 < 0 && z1 > 0); }

/* After the RK4 step from (t, x0, z0) over h: if an event indicator changed its domain, locates the first such
   change (Illinois regula falsi on the indicator whose linear interpolation crosses first, re-taking the RK4 step
   from x0 with the trial sizes), leaves the model just past it and returns its offset from t; -1 if there is none */
static double locate(Model *m, double t, double h, double t_in, const double *x0, const double *z0) {
    const double *z = INDICATORS(m);
    int i = -1;
    double first = 2;
    for (size_t j = 0; j < model.nz; j++) {
        double fraction = z0[j] / (z0[j] - z[j]);
        if (crossed(z0[j], z[j]) && fraction < first) first = fraction, i = (int)j;
    }
    if (i < 0) return -1;
    double a = 0, za = z0[i], b = h, zb = z[i];
    for (int side = 0, k = 0; k < 100 && b - a > 1e-13 * (1 + fabs(t)); k++) {
        double s = a + (b - a) * za / (za - zb);
        if (!(s > a && s < b)) s = (a + b) / 2;
        rk4(m, t, s, t_in, x0);
        if (crossed(z0[i], z[i])) {
            b = s, zb = z[i];
            if (side < 0) za /= 2;
            side = -1;
        } else {
            a = s, za = z[i];
            if (side > 0) zb /= 2;
            side = 1;
        }
    }
    rk4(m, t, b, t_in, x0);
    return b;
}

void zoo_integrate(Sim *s, double t_end) {
    size_t nx = zoo_nx(s->m), nz = model.nz;
    double x0[nx + 1], z0[nz + 1];
    zoo_update(s->m, s->time, s->t_in);
    while (s->time < t_end && !s->ev.terminate) {
        double t = s->time, t1 = t_end;
        if (t_end - t > model.cs_step * (1 + 1e-9)) t1 = t + model.cs_step;
        bool time_event = s->ev.next_time_defined && s->ev.next_time <= t1 + TIME_EPS(t1);
        /* exactly at the time event, or at t_end if it is within TIME_EPS of it */
        if (time_event) t1 = fabs(s->ev.next_time - t_end) <= TIME_EPS(t_end) ? t_end : fmax(t, s->ev.next_time);
        memcpy(x0, STATES(s->m), nx * sizeof(double));
        memcpy(z0, INDICATORS(s->m), nz * sizeof(double));
        rk4(s->m, t, t1 - t, s->t_in, x0);
        double offset = locate(s->m, t, t1 - t, s->t_in, x0, z0);
        if (offset >= 0 && t + offset < t1) t1 = t + offset, time_event = false;
        s->time = t1;
        if (offset >= 0 || time_event) zoo_event_iteration(s);
        bool terminate = false;
        if (model.completed && !s->ev.terminate && model.completed(s->m, t1, &terminate)) zoo_event_iteration(s);
        if (terminate) s->ev.terminate = true;
    }
}

typedef struct {
    size_t size;
    int state;
    double time, t_in;
    Events ev;
} Header;

size_t zoo_snapshot_size(void) { return sizeof(Header) + model.size; }

void zoo_save(const Sim *s, void *snapshot) {
    Header h;
    memset(&h, 0, sizeof h);
    h.size = zoo_snapshot_size(), h.state = s->state, h.time = s->time, h.t_in = s->t_in, h.ev = s->ev;
    memcpy(snapshot, &h, sizeof h);
    memcpy((char *)snapshot + sizeof h, s->m, model.size);
}

bool zoo_snapshot_valid(const void *snapshot, size_t size) {
    Header h;
    if (size != zoo_snapshot_size()) return false;
    memcpy(&h, snapshot, sizeof h);
    return h.size == size;
}

bool zoo_load(Sim *s, const void *snapshot, size_t size) {
    Header h;
    if (!zoo_snapshot_valid(snapshot, size)) return false;
    memcpy(&h, snapshot, sizeof h);
    s->state = h.state, s->time = h.time, s->t_in = h.t_in, s->ev = h.ev;
#ifdef NO_RESTORE /* OscillatorNoRestore, wrong on purpose: the continuous states stay as they are */
    size_t nx = zoo_nx(s->m);
    double x[nx + 1];
    memcpy(x, STATES(s->m), nx * sizeof(double));
    memcpy(s->m, (const char *)snapshot + sizeof h, model.size);
    memcpy(STATES(s->m), x, nx * sizeof(double));
#else
    memcpy(s->m, (const char *)snapshot + sizeof h, model.size);
#endif
    return true;
}

bool zoo_derivatives(Sim *s, const unsigned unknown[], size_t nunknown, const unsigned known[], size_t nknown,
                     const double seed[], double sensitivity[], bool adjoint, char *msg, size_t size) {
    if (!model.jacobian) {
        snprintf(msg, size, "%s derivatives are not provided", adjoint ? "adjoint" : "directional");
        return false;
    }
    zoo_refresh(s);
    memset(sensitivity, 0, (adjoint ? nknown : nunknown) * sizeof(double));
    for (size_t i = 0; i < nunknown; i++) {
        for (size_t j = 0; j < nknown; j++) {
            double value;
            if (!model.jacobian(s->m, unknown[i], known[j], &value)) {
                const Variable *u = zoo_variable(unknown[i]), *k = zoo_variable(known[j]);
                snprintf(msg, size, "no partial derivative of %s (value reference %u) by %s (value reference %u): "
                         "the unknowns are derivatives and outputs, the knowns states and inputs",
                         u ? u->name : "?", unknown[i], k ? k->name : "?", known[j]);
                return false;
            }
            if (adjoint)
                sensitivity[j] += seed[i] * value;
            else
                sensitivity[i] += value * seed[j];
        }
    }
    return true;
}
