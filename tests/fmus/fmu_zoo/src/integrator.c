/* Integrator: der(x) = u.  In Co-Simulation the input is extrapolated over a step from the time t_in at which it was
 * set, with the first derivative du given by fmi2SetRealInputDerivatives: u(t) = u + du*(t - t_in); du stays until
 * set again.  (FMI 3.0 has no input derivatives: du stays 0.)
 * Compiled with -DFAILING it is the Failing model: Co-Simulation only, and doStep fails (after logging why) when the
 * step would go past the parameter t_fail.  NoOptional is this model with fmi2.c compiled with -DNO_OPTIONAL. */
#include <stdio.h>

#include "zoo.h"

struct Model {
    double x, der_x, u, du;
#ifdef FAILING
    double t_fail;
#endif
};

static const Variable vars[] = {
    {1, "u", F64, 1, offsetof(Model, u), INPUT},
    {2, "x", F64, 1, offsetof(Model, x), FIXED},
    {3, "der(x)", F64, 1, offsetof(Model, der_x), CALCULATED},
#ifdef FAILING
    {4, "t_fail", F64, 1, offsetof(Model, t_fail), FIXED},
#endif
};

static void start(Model *m) {
    *m = (Model){0};
#ifdef FAILING
    m->t_fail = 0.5;
#endif
}

static void update(Model *m, double t, double t_in) { m->der_x = m->u + m->du * (t - t_in); }

static bool set_input_derivative(Model *m, unsigned vr, double du) {
    if (vr != 1) return false;
    m->du = du;
    return true;
}

#ifdef FAILING
static bool step_error(const Model *m, double t, double h, char *msg, size_t size) {
    if (t + h <= m->t_fail + TIME_EPS(m->t_fail)) return false;
    snprintf(msg, size, "failed at t = %g: simulated solver failure (step from t = %g to %g)",
             t > m->t_fail ? t : m->t_fail, t, t + h);
    return true;
}
#endif

const ModelInfo model = {
    .size = sizeof(Model), .vars = vars, .nvars = sizeof vars / sizeof *vars,
    .nx = 1, .x = offsetof(Model, x), .dx = offsetof(Model, der_x),
    .cs_step = 1e-3, .start = start, .update = update, .set_input_derivative = set_input_derivative,
#ifdef FAILING
    .cs_only = true, .step_error = step_error,
#endif
};
