/* InitFromInput: der(x) = -x, y = x, where the start value of the state x is calculated from the input u in
 * Initialization Mode (initial="calculated"): x := u, with whatever u is set to between enterInitializationMode and
 * exitInitializationMode (zoo_refresh calls initialize on every get in Initialization Mode and on leaving it, and
 * never after).  y does not depend on u afterwards, only through the initialization. */
#include "zoo.h"

struct Model {
    double x, der_x, u, y;
};

static const Variable vars[] = {
    {1, "u", F64, 1, offsetof(Model, u), INPUT},
    {2, "x", F64, 1, offsetof(Model, x), CALCULATED},
    {3, "der(x)", F64, 1, offsetof(Model, der_x), CALCULATED},
    {4, "y", F64, 1, offsetof(Model, y), CALCULATED},
};

static void start(Model *m) { *m = (Model){0}; }

static void initialize(Model *m) { m->x = m->u; }

static void update(Model *m, double t, double t_in) {
    m->der_x = -m->x;
    m->y = m->x;
}

const ModelInfo model = {
    .size = sizeof(Model), .vars = vars, .nvars = sizeof vars / sizeof *vars,
    .nx = 1, .x = offsetof(Model, x), .dx = offsetof(Model, der_x),
    .cs_step = 1e-3, .start = start, .update = update, .initialize = initialize,
};
