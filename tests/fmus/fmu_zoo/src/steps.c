/* Steps: events that need more of the importer than one pass.  der(x) = 1.  Every event (the initial one, the time
 * events at t = 1, 2, 3, ..., the step events) takes n_passes passes of the event iteration: each pass but the last
 * sets newDiscreteStatesNeeded (FMI 3.0 discreteStatesNeedUpdate); the outputs count the events and the passes, so
 * an importer that stops after one pass gets passes = events instead of n_passes * events (and leaving Event Mode
 * early is refused).  The local steps counts the accepted integrator steps (ME: CompletedIntegratorStep; CS: the
 * internal RK4 steps); every > 0 asks for an event at every every-th one (enterEventMode), and t_end > 0 ends the
 * simulation (terminateSimulation) at the first one at or after t_end. */
#include <math.h>

#include "zoo.h"

struct Model {
    double x, der_x, t_end;
    int32_t events, passes, pass, steps, n_passes, every;
    bool busy;  /* inside an event iteration (more passes to come) */
};

static const Variable vars[] = {
    {1, "x", F64, 1, offsetof(Model, x), FIXED},
    {2, "der(x)", F64, 1, offsetof(Model, der_x), CALCULATED},
    {3, "events", I32, 1, offsetof(Model, events), CALCULATED},
    {4, "passes", I32, 1, offsetof(Model, passes), CALCULATED},
    {5, "pass", I32, 1, offsetof(Model, pass), CALCULATED},
    {6, "steps", I32, 1, offsetof(Model, steps), CALCULATED},
    {7, "n_passes", I32, 1, offsetof(Model, n_passes), FIXED, 1, 2000},
    {8, "every", I32, 1, offsetof(Model, every), FIXED, 0, 1e9},
    {9, "t_end", F64, 1, offsetof(Model, t_end), FIXED, 0, INFINITY},
};

static void start(Model *m) { *m = (Model){.n_passes = 3}; }

static void update(Model *m, double t, double t_in) { m->der_x = 1; }

static void event(Model *m, double t, Events *ev) {
    if (!m->busy) m->events++, m->pass = 0;
    m->pass++;
    m->passes++;
    m->busy = ev->again = m->pass < m->n_passes;
    ev->next_time_defined = true;
    ev->next_time = floor(t + TIME_EPS(t)) + 1;
}

static bool completed(Model *m, double t, bool *terminate) {
    m->steps++;
    *terminate = m->t_end > 0 && t >= m->t_end - TIME_EPS(m->t_end);
    return m->every > 0 && m->steps % m->every == 0;
}

const ModelInfo model = {
    .size = sizeof(Model), .vars = vars, .nvars = sizeof vars / sizeof *vars,
    .nx = 1, .x = offsetof(Model, x), .dx = offsetof(Model, der_x),
    .cs_step = 1e-3, .start = start, .update = update, .event = event, .completed = completed,
};
