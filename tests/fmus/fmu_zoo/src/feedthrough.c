/* Feedthrough: every output is its input, instantly (direct feedthrough), one pair per type and an array of 3;
 * y.const = k depends on no input (dependencies=""), y.sum on all of them (no dependencies attribute).
 * FMI 2.0: Real, Integer, Boolean, and the array as scalars u.vec[1..3]; FMI 3.0 (compiled with -DFMI3): Float64,
 * Float32, Int32, Boolean and the array variable u.vec (Dimension 3). */
#include "zoo.h"

struct Model {
    double u_real, y_real;
    float u_f32, y_f32;
    int32_t u_int, y_int;
    bool u_bool, y_bool;
    double u_vec[3], y_vec[3];
    double k, y_const, y_sum;
};

#define VAR(vr, name, type, field, access) {vr, name, type, 1, offsetof(Model, field), access}

static const Variable vars[] = {
#ifdef FMI3
    VAR(1, "u.float64", F64, u_real, INPUT), VAR(2, "y.float64", F64, y_real, CALCULATED),
    VAR(3, "u.float32", F32, u_f32, INPUT), VAR(4, "y.float32", F32, y_f32, CALCULATED),
    VAR(5, "u.int32", I32, u_int, DISCRETE_INPUT), VAR(6, "y.int32", I32, y_int, CALCULATED),
    VAR(7, "u.bool", BOOL, u_bool, DISCRETE_INPUT), VAR(8, "y.bool", BOOL, y_bool, CALCULATED),
    {9, "u.vec", F64, 3, offsetof(Model, u_vec), INPUT}, {10, "y.vec", F64, 3, offsetof(Model, y_vec), CALCULATED},
    VAR(11, "k", F64, k, TUNABLE), VAR(12, "y.const", F64, y_const, CALCULATED),
    VAR(13, "y.sum", F64, y_sum, CALCULATED),
#else
    VAR(1, "u.real", F64, u_real, INPUT), VAR(2, "y.real", F64, y_real, CALCULATED),
    VAR(3, "u.int", I32, u_int, DISCRETE_INPUT), VAR(4, "y.int", I32, y_int, CALCULATED),
    VAR(5, "u.bool", BOOL, u_bool, DISCRETE_INPUT), VAR(6, "y.bool", BOOL, y_bool, CALCULATED),
    VAR(7, "u.vec[1]", F64, u_vec[0], INPUT), VAR(8, "u.vec[2]", F64, u_vec[1], INPUT),
    VAR(9, "u.vec[3]", F64, u_vec[2], INPUT), VAR(10, "y.vec[1]", F64, y_vec[0], CALCULATED),
    VAR(11, "y.vec[2]", F64, y_vec[1], CALCULATED), VAR(12, "y.vec[3]", F64, y_vec[2], CALCULATED),
    VAR(13, "k", F64, k, TUNABLE), VAR(14, "y.const", F64, y_const, CALCULATED),
    VAR(15, "y.sum", F64, y_sum, CALCULATED),
#endif
};

static void start(Model *m) { *m = (Model){.k = 2}; }

/* u_f32 stays 0 in FMI 2.0, which has no Float32 */
static void update(Model *m, double t, double t_in) {
    m->y_real = m->u_real;
    m->y_f32 = m->u_f32;
    m->y_int = m->u_int;
    m->y_bool = m->u_bool;
    m->y_sum = m->u_real + m->u_f32 + m->u_int + m->u_bool;
    for (int i = 0; i < 3; i++) m->y_vec[i] = m->u_vec[i], m->y_sum += m->u_vec[i];
    m->y_const = m->k;
}

const ModelInfo model = {
    .size = sizeof(Model), .vars = vars, .nvars = sizeof vars / sizeof *vars,
    .cs_step = 1e-3, .start = start, .update = update,
};
