/* StateSpace (FMI 3.0 only): the linear system der(x) = A x + B u, y = C x + D u, with m inputs, n states and r outputs
 * given by structural parameters (1 to MAX each, set in Configuration Mode).  The arrays are row-major; leaving
 * Configuration Mode resizes them, keeping the elements (i, j) that both sizes have and making the new ones 0.  The
 * states start at x0 (initial="calculated").  The default is a lightly damped oscillator: A = [0 1; -1 -0.1],
 * B = [0; 1], C = [1 0], D = 0, x0 = [1; 0]. */
#include <string.h>

#include "zoo.h"

#define MAX 5

enum { M, N, R };  /* the structural parameters: numbers of inputs, states and outputs */

struct Model {
    uint64_t size[3], layout[3];  /* m, n, r; and those the arrays are stored for (they differ in Configuration Mode) */
    double A[MAX * MAX], B[MAX * MAX], C[MAX * MAX], D[MAX * MAX], x0[MAX], u[MAX], y[MAX], x[MAX], dx[MAX];
};

#define SIZE(vr, name, k) {vr, name, U64, 1, offsetof(Model, size[k]), STRUCTURAL, 1, MAX}
#define ARRAY(vr, name, field, access, ...) {vr, name, F64, 1, offsetof(Model, field), access, .dims = {__VA_ARGS__}}

static const Variable vars[] = {
    SIZE(1, "m", M), SIZE(2, "n", N), SIZE(3, "r", R),
    ARRAY(4, "A", A, FIXED, 2, 2), ARRAY(5, "B", B, FIXED, 2, 1), ARRAY(6, "C", C, FIXED, 3, 2),
    ARRAY(7, "D", D, FIXED, 3, 1), ARRAY(8, "x0", x0, FIXED, 2), ARRAY(9, "u", u, INPUT, 1),
    ARRAY(10, "y", y, CALCULATED, 3), ARRAY(11, "x", x, CALCULATED, 2), ARRAY(12, "der(x)", dx, CALCULATED, 2),
};

static void start(Model *m) {
    *m = (Model){.size = {1, 2, 1}, .layout = {1, 2, 1}, .A = {0, 1, -1, -0.1}, .B = {0, 1}, .C = {1, 0},
                 .x0 = {1, 0}};
}

static void initialize(Model *m) { memcpy(m->x, m->x0, sizeof m->x); }

/* out = P p + Q q, for P rows x np and Q rows x nq */
static void affine(double *out, size_t rows, const double *P, const double *p, size_t np, const double *Q,
                   const double *q, size_t nq) {
    for (size_t i = 0; i < rows; i++) {
        out[i] = 0;
        for (size_t j = 0; j < np; j++) out[i] += P[i * np + j] * p[j];
        for (size_t j = 0; j < nq; j++) out[i] += Q[i * nq + j] * q[j];
    }
}

static void update(Model *m, double t, double t_in) {
    const uint64_t *s = m->size;
    affine(m->dx, s[N], m->A, m->x, s[N], m->B, m->u, s[M]);
    affine(m->y, s[R], m->C, m->x, s[N], m->D, m->u, s[M]);
}

/* the row-major matrix a from rows0 x cols0 to rows x cols: the common elements kept, the new ones 0 */
static void resize(double *a, size_t rows0, size_t cols0, size_t rows, size_t cols) {
    double b[MAX * MAX] = {0};
    for (size_t i = 0; i < rows && i < rows0; i++)
        for (size_t j = 0; j < cols && j < cols0; j++) b[i * cols + j] = a[i * cols0 + j];
    memcpy(a, b, rows * cols * sizeof *a);
}

static void configure(Model *m) {
    const uint64_t *s = m->size, *l = m->layout;
    resize(m->A, l[N], l[N], s[N], s[N]);
    resize(m->B, l[N], l[M], s[N], s[M]);
    resize(m->C, l[R], l[N], s[R], s[N]);
    resize(m->D, l[R], l[M], s[R], s[M]);
    resize(m->x0, l[N], 1, s[N], 1);
    resize(m->u, l[M], 1, s[M], 1);
    memcpy(m->layout, m->size, sizeof m->layout);
}

const ModelInfo model = {
    .size = sizeof(Model), .vars = vars, .nvars = sizeof vars / sizeof *vars,
    .nx = MAX, .nx_vr = 2, .x = offsetof(Model, x), .dx = offsetof(Model, dx),
    .cs_step = 1e-3, .start = start, .update = update, .initialize = initialize, .configure = configure,
};
