/* fused.c: a diagram's symbolic blocks fused into one C file (diagrams.engine.native.source).
 *
 * Rendered by blocks.symbolic.ccode.render(): this head comment, up to and including the line
 * "end of template notes", is dropped; each placeholder @NAME@ is replaced verbatim.
 *
 * Arrays (all double): X the master's continuous state vector (NX), P every fused block's parameter
 * values (NP), S every signal of the diagram, scalar after scalar in the master's signal order (NS),
 * DX the derivatives (NX). A run evaluates a sequence of fused nodes, in feedthrough order, reading
 * and writing S; Python writes into S the signals of the Python blocks a run reads.
 *
 * Placeholders:
 *   @NX@, @NS@  sizes of X and S (at least 1 each, to keep the arrays legal C)
 *   @RUNS@  the run functions: void run<r>(double t, const double *X, const double *P, double *S, double *DX)
 *   @EVAL@  the statements of every run in order (the whole diagram), for the stepping loop; empty
 *           when the diagram is not wholly fused (the loop is then not used)
 * end of template notes */
#include <math.h>
#include <string.h>

#define NX @NX@
#define NS @NS@

@RUNS@

/* The whole diagram once: every signal into S and the derivatives into DX. */
static void eval_all(double t, const double *X, const double *P, double *S, double *DX)
{
@EVAL@
}

void fused_eval(double t, const double *X, const double *P, double *S, double *DX)
{
    eval_all(t, X, P, S, DX);
}

static int all_finite(const double *v)
{
    for (int i = 0; i < NX; ++i)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

/* One step of h from t (X updated in place): RK4 (stages at t + h/2 and t4) or Euler, k1 given. */
static void step(double t, double h, double t4, int rk4, double *X, const double *P, double *S, const double *k1)
{
    double k2[NX] = {0.0}, k3[NX] = {0.0}, k4[NX] = {0.0}, xs[NX] = {0.0};
    int i;
    if (!rk4) {
        for (i = 0; i < NX; ++i) X[i] = X[i] + h * k1[i];
        return;
    }
    const double hh = 0.5 * h, h6 = h / 6.0, ts = t + hh;
    for (i = 0; i < NX; ++i) xs[i] = X[i] + hh * k1[i];
    eval_all(ts, xs, P, S, k2);
    for (i = 0; i < NX; ++i) xs[i] = X[i] + hh * k2[i];
    eval_all(ts, xs, P, S, k3);
    for (i = 0; i < NX; ++i) xs[i] = X[i] + h * k3[i];
    eval_all(t4, xs, P, S, k4);
    for (i = 0; i < NX; ++i) X[i] = X[i] + h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
}

/* Master steps k_from .. k_to - 1 of dt from t0 (the time of point k is t0 + k dt, never summed):
 * the signals at each point k with k % every == 0 logged into log_t / log_s (row after row);
 * returns the number of rows written; *fail = k + 1 if the state became non-finite in step k
 * (the loop stops there), else -1. */
long fused_steps(double t0, double dt, long k_from, long k_to, long every, int rk4, double *X, const double *P,
                 double *S, double *log_t, double *log_s, long *fail)
{
    double k1[NX] = {0.0};
    long rows = 0, k;
    *fail = -1;
    for (k = k_from; k < k_to; ++k) {
        const double t = t0 + (double)k * dt;
        eval_all(t, X, P, S, k1);
        if (k % every == 0) {
            log_t[rows] = t;
            memcpy(log_s + rows * NS, S, NS * sizeof(double));
            ++rows;
        }
        step(t, dt, t0 + (double)(k + 1) * dt, rk4, X, P, S, k1);
        if (!all_finite(X)) {
            *fail = k + 1;
            return rows;
        }
    }
    return rows;
}

/* One step of h from t with the last stage at t4 (a run's shorter last step); 0 if X stays finite. */
int fused_step(double t, double h, double t4, int rk4, double *X, const double *P, double *S)
{
    double k1[NX] = {0.0};
    eval_all(t, X, P, S, k1);
    step(t, h, t4, rk4, X, P, S, k1);
    return all_finite(X) ? 0 : 1;
}
