/* Oscillator: a damped spring-mass system driven by u, der(x) = v, der(v) = -k*x - c*v + u, with the outputs
 * y = x + d*u (direct feedthrough of u) and w = v; it provides directional (and, FMI 3.0, adjoint) derivatives from
 * its Jacobian.  It is the base of variants wrong on purpose: OscillatorHiddenDependency and OscillatorWrongDerivative
 * have this C and a wrong modelDescription.xml; compiled with -DNO_RESTORE (OscillatorNoRestore) SetFMUstate leaves
 * the continuous states as they are (zoo.c), with -DWRONG_DIRECTIONAL (OscillatorWrongDirectional) the Jacobian has
 * d der(v)/d x = +k instead of -k. */
#include "zoo.h"

enum { X, V }; /* the states */

struct Model {
    double x[2], dx[2], k, c, d, u, y, w;
};

static const Variable vars[] = {
    {1, "u", F64, 1, offsetof(Model, u), INPUT},
    {2, "x", F64, 1, offsetof(Model, x[X]), FIXED},
    {3, "der(x)", F64, 1, offsetof(Model, dx[X]), CALCULATED},
    {4, "v", F64, 1, offsetof(Model, x[V]), FIXED},
    {5, "der(v)", F64, 1, offsetof(Model, dx[V]), CALCULATED},
    {6, "k", F64, 1, offsetof(Model, k), FIXED},
    {7, "c", F64, 1, offsetof(Model, c), FIXED},
    {8, "d", F64, 1, offsetof(Model, d), FIXED},
    {9, "y", F64, 1, offsetof(Model, y), CALCULATED},
    {10, "w", F64, 1, offsetof(Model, w), CALCULATED},
};

static void start(Model *m) { *m = (Model){.x = {[X] = 1, [V] = 0}, .k = 4, .c = 0.5, .d = 1}; }

static void update(Model *m, double t, double t_in) {
    m->dx[X] = m->x[V];
    m->dx[V] = -m->k * m->x[X] - m->c * m->x[V] + m->u;
    m->y = m->x[X] + m->d * m->u;
    m->w = m->x[V];
}

/* the rows: der(x), der(v), y, w; the columns: x, v, u */
static const unsigned unknowns[] = {3, 5, 9, 10}, knowns[] = {2, 4, 1};

static int find(const unsigned *vrs, int n, unsigned vr) {
    for (int i = 0; i < n; i++)
        if (vrs[i] == vr) return i;
    return -1;
}

static bool jacobian(const Model *m, unsigned unknown_vr, unsigned known_vr, double *value) {
    int i = find(unknowns, 4, unknown_vr), j = find(knowns, 3, known_vr);
    if (i < 0 || j < 0) return false;
    const double J[4][3] = {
        {0, 1, 0},
#ifdef WRONG_DIRECTIONAL
        {+m->k, -m->c, 1}, /* wrong on purpose: d der(v)/d x is -k */
#else
        {-m->k, -m->c, 1},
#endif
        {1, 0, m->d},
        {0, 1, 0},
    };
    *value = J[i][j];
    return true;
}

const ModelInfo model = {
    .size = sizeof(Model), .vars = vars, .nvars = sizeof vars / sizeof *vars,
    .nx = 2, .x = offsetof(Model, x), .dx = offsetof(Model, dx),
    .cs_step = 1e-3, .start = start, .update = update, .jacobian = jacobian,
};
