/* Stair: time events only.  The discrete output counter starts at 1 and is incremented at t = 1, 2, 3, ...
 * (the next time event is announced as nextEventTime); no continuous states.
 * The fixed parameter t_stop > 0 ends the simulation (terminateSimulation) at the event where t >= t_stop, after the
 * counter was incremented as usual at that event; t_stop is announced as a time event too (when it is not a whole
 * second), so the simulation ends exactly there.  t_stop = 0 (the default): never. */
#include <math.h>

#include "zoo.h"

struct Model {
    int32_t counter;
    double t_stop;
};

static const Variable vars[] = {
    {1, "counter", I32, 1, offsetof(Model, counter), CALCULATED},
    {2, "t_stop", F64, 1, offsetof(Model, t_stop), FIXED, 0, INFINITY},
};

static void start(Model *m) { *m = (Model){.counter = 1, .t_stop = 0}; }

static void event(Model *m, double t, Events *ev) {
    while (t >= m->counter - TIME_EPS(t)) m->counter++;
    if (m->t_stop > 0 && t >= m->t_stop - TIME_EPS(m->t_stop)) {
        ev->terminate = true;  /* no further time event */
        return;
    }
    ev->next_time_defined = true;
    ev->next_time = m->t_stop > 0 && m->t_stop < m->counter ? m->t_stop : m->counter;
}

const ModelInfo model = {
    .size = sizeof(Model), .vars = vars, .nvars = sizeof vars / sizeof *vars,
    .cs_step = 1e-3, .start = start, .event = event,
};
