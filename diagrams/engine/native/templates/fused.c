/* fused.c: a diagram's symbolic blocks fused into one C file (diagrams.engine.native.source).
 *
 * Rendered by blocks.symbolic.ccode.render(): this head comment, up to and including the line
 * "end of template notes", is dropped; each placeholder @NAME@ is replaced verbatim.
 *
 * Arrays (all double): X the master's continuous state vector (NX), XD the sampled blocks' discrete
 * states (NXD), P every fused block's parameter values, S every signal of the diagram, scalar after
 * scalar in the master's signal order (NS; a sampled block's outputs are written at its hits only,
 * so S holds them in between), DX the derivatives (NX). k is the master step of a communication
 * point (-1 elsewhere), major 1 at a communication point (sampled blocks have hits) and 0 in a stage. A run evaluates a sequence of fused nodes, in feedthrough order, reading
 * and writing S; Python writes into S the signals of the Python blocks a run reads.
 *
 * The pointers of a function never overlap (restrict): the compiler may keep S and X entries in
 * registers across blocks and share the sin/cos of one value between the blocks that compute it.
 *
 * Placeholders:
 *   @SUPPORT@  the C functions beyond math.h that the blocks' C calls (blocks.symbolic.ccode.c_support)
 *   @NX@, @NS@, @NXD@  sizes of X, S and XD (at least 1 each, to keep the arrays legal C)
 *   @RUNS@  the run functions: static void run<r>(double t, const double *restrict X, const double *restrict P,
 *           double *restrict S, double *restrict DX), and ``derivatives`` alike, each called from Python
 *           through void call_<name>(double t, double *const *A), A the addresses {X, P, S, DX}; where a
 *           solver stage needs no Python, ``stage`` (the nodes a stage evaluates, then the derivatives),
 *           call_stage and call_rk4_step (templates/rk4_step.c)
 *   @SOURCES@  the statements of the nodes whose outputs depend on t alone (no states, no inputs read,
 *           not sampled: references, sources), hoisted out of @EVAL@: eval_all skips them when t is the
 *           time they were last computed at in this run (RK4's second and third stages share t + h/2,
 *           its last stage's t is the next point's), so S still holds their values for that t
 *   @EVAL@  the statements of every other node in order (the whole diagram), for the stepping loop; empty
 *           when the diagram is not wholly fused (the loop is then not used)
 *   @UPDATES@  the sampled blocks' discrete updates, each at its hits
 * end of template notes */
#define _DEFAULT_SOURCE   /* M_PI, M_PI_2, ... (sympy prints constants as these macros) */
#define _USE_MATH_DEFINES
#include <math.h>
#include <string.h>

@SUPPORT@

#define NX @NX@
#define NS @NS@
#define NXD @NXD@

@RUNS@

/* The whole diagram once: every signal into S and the derivatives into DX. *t_sources: the time the
 * t-only nodes' outputs in S are for (NAN: none yet). */
static void eval_all(double t, const double *restrict X, const double *restrict XD, const double *restrict P,
                     double *restrict S, double *restrict DX, long k, int major, double *restrict t_sources)
{
    (void)XD; (void)k; (void)major;
    if (t != *t_sources) {
@SOURCES@
        *t_sources = t;
    }
@EVAL@
}

/* The discrete updates at point k (after its signals are logged). */
static void update_all(double t, long k, double *XD, const double *P, const double *S)
{
    (void)t; (void)k; (void)XD; (void)P; (void)S;
@UPDATES@
}

void fused_eval(double t, const double *X, const double *XD, const double *P, double *S, double *DX, long k,
                int major)
{
    double t_sources = NAN;
    eval_all(t, X, XD, P, S, DX, k, major, &t_sources);
}

static int all_finite(const double *v)
{
    for (int i = 0; i < NX; ++i)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

/* One step of h from t (X updated in place): RK4 (stages at t + h/2 and t4) or Euler, k1 given. */
static void step(double t, double h, double t4, int rk4, double *X, const double *XD, const double *P, double *S,
                 const double *k1, double *t_sources)
{
    double k2[NX] = {0.0}, k3[NX] = {0.0}, k4[NX] = {0.0}, xs[NX] = {0.0};
    int i;
    if (!rk4) {
        for (i = 0; i < NX; ++i) X[i] = X[i] + h * k1[i];
        return;
    }
    const double hh = 0.5 * h, h6 = h / 6.0, ts = t + hh;
    for (i = 0; i < NX; ++i) xs[i] = X[i] + hh * k1[i];
    eval_all(ts, xs, XD, P, S, k2, -1, 0, t_sources);
    for (i = 0; i < NX; ++i) xs[i] = X[i] + hh * k2[i];
    eval_all(ts, xs, XD, P, S, k3, -1, 0, t_sources);
    for (i = 0; i < NX; ++i) xs[i] = X[i] + h * k3[i];
    eval_all(t4, xs, XD, P, S, k4, -1, 0, t_sources);
    for (i = 0; i < NX; ++i) X[i] = X[i] + h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
}

/* The signals in S as row `row` of the log: signal j (n_log of them) is the log_size[j] values from
 * S + log_off[j], its rows one after the other from log_dst[j]. */
static void log_row(long row, const double *S, long n_log, const long *log_off, const long *log_size,
                    double *const *log_dst)
{
    for (long j = 0; j < n_log; ++j) {  /* a loop, not memcpy: signals are a few values, a call costs more */
        double *dst = log_dst[j] + row * log_size[j];
        const double *src = S + log_off[j];
        for (long i = 0; i < log_size[j]; ++i)
            dst[i] = src[i];
    }
}

/* Master steps k_from .. k_to - 1 of dt from t0 (the time of point k is t0 + k dt, never summed):
 * the signals at each point k with k % every == 0 logged as rows row0, row0 + 1, ... (times into
 * log_t, signals by log_row); returns the number of rows written; *fail = k + 1 if the state became
 * non-finite in step k (the loop stops there), else -1. */
long fused_steps(double t0, double dt, long k_from, long k_to, long every, int rk4, double *X, double *XD,
                 const double *P, double *S, double *log_t, long row0, long n_log, const long *log_off,
                 const long *log_size, double *const *log_dst, long *fail)
{
    double k1[NX] = {0.0}, t_sources = NAN;
    long rows = 0, k;
    *fail = -1;
    for (k = k_from; k < k_to; ++k) {
        const double t = t0 + (double)k * dt;
        eval_all(t, X, XD, P, S, k1, k, 1, &t_sources);
        if (k % every == 0) {
            log_t[row0 + rows] = t;
            log_row(row0 + rows, S, n_log, log_off, log_size, log_dst);
            ++rows;
        }
        update_all(t, k, XD, P, S);
        step(t, dt, t0 + (double)(k + 1) * dt, rk4, X, XD, P, S, k1, &t_sources);
        if (!all_finite(X)) {
            *fail = k + 1;
            return rows;
        }
    }
    return rows;
}

/* The signals in S as row `row` of the log (a point the loop above does not log). */
void fused_log(long row, const double *S, long n_log, const long *log_off, const long *log_size,
               double *const *log_dst)
{
    log_row(row, S, n_log, log_off, log_size, log_dst);
}

/* One step of h from point k at t with the last stage at t4 (a run's shorter last step), the
 * discrete updates at k first; 0 if X stays finite. */
int fused_step(double t, long k, double h, double t4, int rk4, double *X, double *XD, const double *P, double *S)
{
    double k1[NX] = {0.0}, t_sources = NAN;
    eval_all(t, X, XD, P, S, k1, k, 1, &t_sources);
    update_all(t, k, XD, P, S);
    step(t, h, t4, rk4, X, XD, P, S, k1, &t_sources);
    return all_finite(X) ? 0 : 1;
}
