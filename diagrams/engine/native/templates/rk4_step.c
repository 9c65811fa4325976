/* One classical RK4 step of a mixed diagram whose stages need no Python (diagrams.engine.native.source):
 * the arithmetic of the generated Python rk4_step (diagrams.engine.codegen), in its order, so the
 * same bits. A = {X, P, S, DX, K1}: X holds x on entry and the step's end state on return, K1 the
 * derivatives at (t0 + k dt, x) from the major pass; S holds the sampled blocks' held outputs.
 * Inserted verbatim after ``stage`` (blocks.symbolic.ccode.render: this comment is dropped, no placeholder).
 * end of template notes */
void call_rk4_step(double t0, double dt, long k, double *const *A)
{
    double *X = A[0], *S = A[2];
    const double *P = A[1], *k1 = A[4];
    double k2[NX], k3[NX], k4[NX], xs[NX];
    const double hh = 0.5 * dt, h6 = dt / 6.0, ts = t0 + (double)k * dt + hh;
    int i;
    for (i = 0; i < NX; ++i) xs[i] = X[i] + hh * k1[i];
    stage(ts, xs, P, S, k2);
    for (i = 0; i < NX; ++i) xs[i] = X[i] + hh * k2[i];
    stage(ts, xs, P, S, k3);
    for (i = 0; i < NX; ++i) xs[i] = X[i] + dt * k3[i];
    stage(t0 + (double)(k + 1) * dt, xs, P, S, k4);
    for (i = 0; i < NX; ++i) X[i] = X[i] + h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
}
