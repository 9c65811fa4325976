/* The interface between a model's equations (one C file per model) and the FMI API layers fmi2.c and fmi3.c,
 * which implement the standard's functions, its state machine, and the Co-Simulation solver of zoo.c.
 *
 * A model defines `struct Model` (its variables, continuous states as one array of doubles) and the constant
 * `const ModelInfo model`: the variable table and the equations.  Value reference 0 is time, handled by the API.
 * FMI 3.0 arrays may be sized by structural parameters (UInt64, set in Configuration Mode); the arrays of a model then
 * have static buffers for the largest sizes and are stored row-major, contiguously for the current sizes. */
#ifndef ZOO_H
#define ZOO_H

#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

typedef enum { F64, F32, I32, BOOL, U64 } Type;  /* stored as double, float, int32_t, bool, uint64_t */

typedef enum {
    INPUT,      /* causality input: settable in every mode before Terminated */
    DISCRETE_INPUT, /* input of variability discrete: not in Continuous-Time Mode (FMI 2.0 and 3.0) */
    FIXED,      /* fixed parameter, or initial="exact" (a state): settable before exitInitializationMode */
    TUNABLE,    /* tunable parameter: also settable in Event Mode (ME) and Step Mode (CS) */
    CALCULATED, /* outputs, derivatives, locals: never settable */
    STRUCTURAL  /* structural parameter (FMI 3.0): settable in Configuration Mode only */
} Access;

typedef struct {
    unsigned vr;
    const char *name;  /* as in modelDescription.xml */
    Type type;
    size_t n;          /* number of elements (1 for a scalar), multiplied by the values of dims */
    size_t offset;     /* offsetof(Model, field) */
    Access access;
    double min, max;   /* enforced when set, if min < max */
    unsigned dims[2];  /* FMI 3.0: value references of the structural parameters sizing the array (0: none) */
} Variable;

typedef struct {
    bool values_changed;     /* an event re-initialized the continuous states */
    bool next_time_defined;  /* a time event is scheduled at next_time */
    double next_time;
    bool terminate;          /* the model ends the simulation at this event (terminateSimulation) */
    bool again;              /* the event iteration needs another pass (newDiscreteStatesNeeded) */
} Events;

typedef struct Model Model;

typedef struct {
    size_t size;                 /* sizeof(Model) */
    const Variable *vars;
    size_t nvars;
    size_t nx, nz;               /* continuous states (at most, with nx_vr), event indicators */
    unsigned nx_vr;              /* the structural parameter that is the number of continuous states (0: nx) */
    size_t x, dx, z;             /* offsets of the arrays of nx states, nx derivatives and nz event indicators */
    double cs_step;              /* fixed internal step of the Co-Simulation solver (RK4) */
    bool cs_only;                /* Model Exchange is not offered */
    void (*start)(Model *m);     /* all variables to their start values */
    /* derivatives and other calculated variables from time t, states, inputs and parameters;
       t_in is the time at which the inputs were set (for input interpolation in Co-Simulation) */
    void (*update)(Model *m, double t, double t_in);
    /* optional (NULL: none) */
    /* event iteration at t (called in event mode), with the flags of ev cleared; ev->terminate ends the simulation */
    void (*event)(Model *m, double t, Events *ev);
    bool (*set_input_derivative)(Model *m, unsigned vr, double du);  /* false: vr has no input derivative */
    /* true: doStep(t, h) fails, with the reason in msg */
    bool (*step_error)(const Model *m, double t, double h, char *msg, size_t size);
    void (*initialize)(Model *m);  /* the calculated start values (of states), in Initialization Mode */
    void (*configure)(Model *m);   /* FMI 3.0, leaving Configuration Mode: resize the arrays to the structural
                                      parameters (NULL: there are none) */
    /* after an accepted integrator step at t (ME: CompletedIntegratorStep; CS: each internal step): true asks for an
       event (enterEventMode); *terminate ends the simulation (terminateSimulation) */
    bool (*completed)(Model *m, double t, bool *terminate);
    /* the partial derivative d unknown / d known (the Jacobian's element) into *value, for unknown_vr among the
       derivatives and outputs and known_vr among the states and inputs; false: not such a pair.  NULL: directional
       and adjoint derivatives are not provided (providesDirectionalDerivative(s)="false") */
    bool (*jacobian)(const Model *m, unsigned unknown_vr, unsigned known_vr, double *value);
} ModelInfo;

extern const ModelInfo model;

/* the states of the FMI state machines (FMI 2.0 and 3.0 alike).  ENDED: the FMU has ended the simulation (Model
   Exchange: terminateSimulation from the event iteration; Co-Simulation: FMI 2.0 fmi2DoStep returned fmi2Discard with
   fmi2Terminated true, the state stepFailed of FMI 2.0; FMI 3.0 terminateSimulation from fmi3DoStep): the importer
   must call Terminate; only it, the getters (and status queries), FMU states, Reset and FreeInstance are allowed */
enum { INSTANTIATED = 1, INIT = 2, EVENT = 4, CONT = 8, STEP = 16, TERMINATED = 32, FAILED = 64, CONFIG = 128,
       ENDED = 256, ANY = 511 };

/* an instance, apart from what is specific to an FMI version; everything here but m is saved by an FMU state */
typedef struct {
    int state;
    double time;
    double t_in;  /* time at which the inputs were last set */
    Events ev;
    Model *m;
} Sim;

/* time events are due within this tolerance */
#define TIME_EPS(t) (1e-10 * (1.0 + fabs(t)))

#define FIELD(m, offset) ((void *)((char *)(m) + (offset)))
#define STATES(m) ((double *)FIELD(m, model.x))
#define DERIVATIVES(m) ((double *)FIELD(m, model.dx))
#define INDICATORS(m) ((double *)FIELD(m, model.z))

/* zoo.c */
const char *zoo_state_name(int state);
const Variable *zoo_variable(unsigned vr);
void zoo_update(Model *m, double t, double t_in);
/* the calculated variables at the instance's time, in Initialization Mode after the calculated start values */
void zoo_refresh(Sim *s);
/* the number of elements of v, and of continuous states, for the current values of the structural parameters */
size_t zoo_size(const Model *m, const Variable *v);
size_t zoo_nx(const Model *m);
/* get (set = false) or set the variables vr[0..nvr) of one type, with values an array of nvalues elements in the
   type's storage; checks types, counts, the state machine and min/max; false with a message in msg on failure */
bool zoo_access(Sim *s, const unsigned vr[], size_t nvr, Type type, void *values, size_t nvalues, bool set,
                char *msg, size_t size);
/* the index of the continuous state that is variable vr, or -1 */
int zoo_state_index(unsigned vr);
/* one pass of the event iteration at the current time (s->ev.again: another one is needed) */
void zoo_event(Sim *s);
/* the whole event iteration (passes until none is needed, at most 100), as Co-Simulation does it internally */
void zoo_event_iteration(Sim *s);
/* Co-Simulation: integrate from s->time to t_end with RK4 steps of at most model.cs_step, stepping exactly onto time
   events (onto t_end for one within TIME_EPS of it) and locating state events (sign changes of the event indicators)
   inside a step, then handling them; stops early, at the event, if one ends the simulation (s->ev.terminate, which
   may also have been set by the initial event: then it does not move) */
void zoo_integrate(Sim *s, double t_end);
/* FMU states: a snapshot of the instance (Sim but m, then the Model) */
size_t zoo_snapshot_size(void);
void zoo_save(const Sim *s, void *snapshot);
bool zoo_snapshot_valid(const void *snapshot, size_t size);
bool zoo_load(Sim *s, const void *snapshot, size_t size);
/* directional (adjoint = false: sensitivity = J seed, over nunknown unknowns) or adjoint (adjoint = true:
   sensitivity = seed^T J, over nknown knowns) derivatives from model.jacobian, J the Jacobian of the unknowns by the
   knowns (value references); false with a message in msg if the model gives none or a pair has no element */
bool zoo_derivatives(Sim *s, const unsigned unknown[], size_t nunknown, const unsigned known[], size_t nknown,
                     const double seed[], double sensitivity[], bool adjoint, char *msg, size_t size);

#endif
