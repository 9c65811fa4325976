/* BouncingBall: a ball falls from height h under gravity g: der(h) = v, der(v) = -g.  The event indicator is h:
 * when it reaches 0 going down the ball bounces, v := -e*v (h := 0); a ball that leaves the ground slower than V_MIN
 * stays on it (h = v = 0, der(h) = der(v) = 0). */
#include "zoo.h"

#define V_MIN 0.1 /* m/s */

enum { H, V }; /* the states */

struct Model {
    double x[2], dx[2], g, e;
    bool resting;
};

static const Variable vars[] = {
    {1, "h", F64, 1, offsetof(Model, x[H]), FIXED},
    {2, "der(h)", F64, 1, offsetof(Model, dx[H]), CALCULATED},
    {3, "v", F64, 1, offsetof(Model, x[V]), FIXED},
    {4, "der(v)", F64, 1, offsetof(Model, dx[V]), CALCULATED},
    {5, "g", F64, 1, offsetof(Model, g), FIXED},
    {6, "e", F64, 1, offsetof(Model, e), TUNABLE, 0.5, 1},
};

static void start(Model *m) { *m = (Model){.x = {[H] = 1, [V] = 0}, .g = 9.81, .e = 0.7}; }

static void update(Model *m, double t, double t_in) {
    m->dx[H] = m->resting ? 0 : m->x[V];
    m->dx[V] = m->resting ? 0 : -m->g;
}

static void event(Model *m, double t, Events *ev) {
    if (m->resting || m->x[H] > 0 || m->x[V] >= 0) return;
    m->x[H] = 0;
    m->x[V] *= -m->e;
    if (m->x[V] < V_MIN) m->x[V] = 0, m->resting = true;
    ev->values_changed = true;
}

const ModelInfo model = {
    .size = sizeof(Model), .vars = vars, .nvars = sizeof vars / sizeof *vars,
    .nx = 2, .nz = 1, .x = offsetof(Model, x), .dx = offsetof(Model, dx), .z = offsetof(Model, x[H]),
    .cs_step = 1e-3, .start = start, .update = update, .event = event,
};
