#include "ismpc_params.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ismpc_internal.h"

/* Field table: one row per key of the scenario format. */
typedef enum { FIELD_DOUBLE, FIELD_INT, FIELD_ENUM } field_kind;

typedef struct {
    const char *key;
    field_kind kind;
    size_t offset;
    const char *const *words; /* FIELD_ENUM: NULL-terminated, index = enum value */
} field_t;

static const char *const controller_words[] = {"ismpc", "standard", NULL};
static const char *const tail_words[] = {"truncated", "periodic", "anticipative", NULL};
static const char *const form_words[] = {"position", "velocity", NULL};
static const char *const residual_words[] = {"truncated", "periodic", NULL};
static const char *const fallback_words[] = {"none", "soft", NULL};
static const char *const pullback_words[] = {"none", "prediction", NULL};
static const char *const solver_words[] = {"structured", "dense", NULL};

#define DBL(name) {#name, FIELD_DOUBLE, offsetof(ismpc_params_t, name), NULL}
static const field_t fields[] = {
    {"controller", FIELD_ENUM, offsetof(ismpc_params_t, controller), controller_words},
    {"tail", FIELD_ENUM, offsetof(ismpc_params_t, tail), tail_words},
    {"tail_form", FIELD_ENUM, offsetof(ismpc_params_t, tail_form), form_words},
    {"tail_residual", FIELD_ENUM, offsetof(ismpc_params_t, tail_residual), residual_words},
    DBL(delta), DBL(Tc), DBL(Tp), DBL(beta), DBL(h_c), DBL(g), DBL(mass),
    DBL(d_zx), DBL(d_zy), DBL(d_ax), DBL(d_ay), DBL(ell), DBL(theta_max),
    DBL(Ts_bar), DBL(Ls_bar), DBL(v_bar), DBL(alpha), DBL(ss_fraction), DBL(T_ss_min), DBL(T_ds), DBL(T_init_ds),
    {"max_footsteps", FIELD_INT, offsetof(ismpc_params_t, max_footsteps), NULL},
    {"qp_max_iterations", FIELD_INT, offsetof(ismpc_params_t, qp_max_iterations), NULL},
    {"fallback", FIELD_ENUM, offsetof(ismpc_params_t, fallback), fallback_words},
    DBL(fallback_weight),
    {"pullback", FIELD_ENUM, offsetof(ismpc_params_t, pullback), pullback_words},
    DBL(pullback_max),
    {"qp_solver", FIELD_ENUM, offsetof(ismpc_params_t, qp_solver), solver_words},
    DBL(swing_height),
    DBL(zmp_center_weight),
};
#undef DBL

static void common_defaults(ismpc_params_t *p)
{
    memset(p, 0, sizeof *p);
    p->controller = ISMPC_CONTROLLER_ISMPC;
    p->tail = ISMPC_TAIL_ANTICIPATIVE;
    p->tail_form = ISMPC_TAIL_FORM_POSITION;
    p->tail_residual = ISMPC_RESIDUAL_TRUNCATED;
    p->delta = 0.01;
    p->g = 9.81;
    p->beta = 1e4;
    p->theta_max = ISMPC_PI / 8.0;
    p->alpha = 0.1;
    p->v_bar = 0.15;
    p->ss_fraction = 0.6;
    p->T_ss_min = 0.0; /* the paper's split alone */
    p->T_ds = 0.1;
    p->T_init_ds = 1.0;
    p->max_footsteps = 16;
    p->qp_max_iterations = 2000;
    p->fallback = ISMPC_FALLBACK_NONE;
    p->fallback_weight = 1e6;
    p->pullback = ISMPC_PULLBACK_NONE;
    p->pullback_max = 0.002;
    p->qp_solver = ISMPC_QP_SOLVER_STRUCTURED;
    p->swing_height = 0.04; /* = ISMPC_SWING_DEFAULT_APEX_HEIGHT */
    p->zmp_center_weight = 0.0; /* no ZMP-centring term: the paper's costs */
}

ismpc_status ismpc_params_preset(ismpc_params_t *p, const char *name)
{
    if (!p || !name)
        return ISMPC_ERR_ARG;
    if (strcmp(name, "hrp4") == 0) {
        /* Sec. VIII, the V-REP simulations, at delta = 0.01 s. Sec. IX's experiments keep these
         * values at 200 Hz but reduce d_z to 0.01 m for safety; this preset keeps the
         * simulations' d_z = 0.04 m. */
        common_defaults(p);
        p->Tc = 1.6;
        p->Tp = 3.2;
        p->h_c = 0.78;
        p->mass = 38.055; /* sum of the published link masses (models/README.md) */
        p->d_zx = p->d_zy = 0.04;
        p->d_ax = 0.3;
        p->d_ay = 0.07;
        p->ell = 0.18;
        p->Ts_bar = 0.8;
        p->Ls_bar = 0.12;
    } else if (strcmp(name, "nao") == 0) {
        /* Sec. IX. The paper gives no single/double-support split for NAO: ss_fraction 0.6
         * (the 60/40 of Sec. VIII's HRP-4, from common_defaults) is our assumption. */
        common_defaults(p);
        p->Tc = 1.0;
        p->Tp = 2.0;
        p->h_c = 0.23;
        p->mass = 5.305; /* NAO H25 V5, published (models/README.md) */
        p->d_zx = p->d_zy = 0.03;
        p->d_ax = 0.1;
        p->d_ay = 0.05;
        p->ell = 0.1;
        p->Ts_bar = 0.5;
        p->Ls_bar = 0.075;
        p->swing_height = 0.02;
    } else {
        return ISMPC_ERR_PARAM;
    }
    snprintf(p->robot, sizeof p->robot, "%s", name);
    return ISMPC_OK;
}

static int parse_double(const char *s, double *out)
{
    char *end;
    errno = 0;
    *out = strtod(s, &end);
    if (end == s || errno == ERANGE)
        return 0;
    while (*end == ' ' || *end == '\t')
        end++;
    return *end == '\0' && !isnan(*out);
}

ismpc_status ismpc_params_set(ismpc_params_t *p, const char *key, const char *value, char *err,
                              size_t errlen)
{
    size_t i;
    if (!p || !key || !value)
        return ISMPC_ERR_ARG;
    if (strcmp(key, "robot") == 0) {
        ismpc_internal_msg(err, errlen, "key 'robot' selects a preset and cannot be set as a field");
        return ISMPC_ERR_PARSE;
    }
    for (i = 0; i < sizeof fields / sizeof fields[0]; i++) {
        const field_t *f = &fields[i];
        char *base = (char *)p + f->offset;
        if (strcmp(key, f->key) != 0)
            continue;
        if (f->kind == FIELD_DOUBLE) {
            double v;
            if (!parse_double(value, &v)) {
                ismpc_internal_msg(err, errlen, "key '%s': '%s' is not a number", key, value);
                return ISMPC_ERR_PARSE;
            }
            memcpy(base, &v, sizeof v);
        } else if (f->kind == FIELD_INT) {
            double v;
            int iv;
            if (!parse_double(value, &v) || v != floor(v) || fabs(v) > 1e9) {
                ismpc_internal_msg(err, errlen, "key '%s': '%s' is not an integer", key, value);
                return ISMPC_ERR_PARSE;
            }
            iv = (int)v;
            memcpy(base, &iv, sizeof iv);
        } else {
            int w;
            for (w = 0; f->words[w]; w++)
                if (strcmp(value, f->words[w]) == 0)
                    break;
            if (!f->words[w]) {
                char list[128] = "";
                int k;
                for (k = 0; f->words[k]; k++) {
                    strncat(list, k ? " | " : "", sizeof list - strlen(list) - 1);
                    strncat(list, f->words[k], sizeof list - strlen(list) - 1);
                }
                ismpc_internal_msg(err, errlen, "key '%s': '%s' is not one of %s", key, value, list);
                return ISMPC_ERR_PARSE;
            }
            /* enums are stored as int-sized C enums */
            memcpy(base, &w, sizeof w);
        }
        return ISMPC_OK;
    }
    ismpc_internal_msg(err, errlen, "unknown key '%s'", key);
    return ISMPC_ERR_PARSE;
}

long ismpc_params_ticks(double seconds, double delta)
{
    return lround(seconds / delta);
}

/* Is x a multiple of delta to within a relative 1e-9? */
static int is_multiple(double x, double delta)
{
    double n = x / delta;
    return fabs(n - floor(n + 0.5)) < 1e-6;
}

double ismpc_params_eta(const ismpc_params_t *p)
{
    return sqrt(p->g / p->h_c);
}

int ismpc_params_control_ticks(const ismpc_params_t *p)
{
    return (int)ismpc_params_ticks(p->Tc, p->delta);
}

int ismpc_params_preview_ticks(const ismpc_params_t *p)
{
    return (int)ismpc_params_ticks(p->Tp, p->delta);
}

/* Range check helper: lo < v (or <=) and v < hi; names the field on failure. */
static int check_range(const char *name, double v, double lo, int lo_open, double hi, int hi_open,
                       char *err, size_t errlen)
{
    int ok = isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    if (!ok) {
        ismpc_internal_msg(err, errlen, "%s = %g is out of range: must be in %c%g, %g%c", name, v,
                lo_open ? '(' : '[', lo, hi, hi_open ? ')' : ']');
    }
    return ok;
}

ismpc_status ismpc_params_validate(const ismpc_params_t *p, char *err, size_t errlen)
{
    const double big = 1e6;
    if (!p)
        return ISMPC_ERR_ARG;
#define RANGE(field, lo, lo_open, hi, hi_open)                                                    \
    do {                                                                                          \
        if (!check_range(#field, p->field, lo, lo_open, hi, hi_open, err, errlen))                \
            return ISMPC_ERR_PARAM;                                                               \
    } while (0)
    if ((unsigned)p->controller > ISMPC_CONTROLLER_STANDARD || (unsigned)p->tail > ISMPC_TAIL_ANTICIPATIVE ||
        (unsigned)p->tail_form > ISMPC_TAIL_FORM_VELOCITY ||
        (unsigned)p->tail_residual > ISMPC_RESIDUAL_PERIODIC ||
        (unsigned)p->fallback > ISMPC_FALLBACK_SOFT || (unsigned)p->pullback > ISMPC_PULLBACK_PREDICTION ||
        (unsigned)p->qp_solver > ISMPC_QP_SOLVER_DENSE) {
        ismpc_internal_msg(err, errlen, "controller, tail, tail_form, tail_residual, fallback, pullback or qp_solver "
                                        "holds an unknown value");
        return ISMPC_ERR_PARAM;
    }
    RANGE(delta, 0.0, 1, 1.0, 0);
    RANGE(Tc, 0.0, 1, 100.0, 0);
    RANGE(Tp, 0.0, 1, 200.0, 0);
    if (!is_multiple(p->Tc, p->delta)) {
        ismpc_internal_msg(err, errlen, "Tc = %g is not a multiple of delta = %g", p->Tc, p->delta);
        return ISMPC_ERR_PARAM;
    }
    if (!is_multiple(p->Tp, p->delta)) {
        ismpc_internal_msg(err, errlen, "Tp = %g is not a multiple of delta = %g", p->Tp, p->delta);
        return ISMPC_ERR_PARAM;
    }
    if (p->Tc > p->Tp + 0.5 * p->delta) {
        ismpc_internal_msg(err, errlen, "Tc = %g exceeds Tp = %g (the control horizon lies within the preview)",
                p->Tc, p->Tp);
        return ISMPC_ERR_PARAM;
    }
    if (p->tail == ISMPC_TAIL_ANTICIPATIVE && p->tail_residual == ISMPC_RESIDUAL_PERIODIC &&
        ismpc_params_preview_ticks(p) == ismpc_params_control_ticks(p)) {
        ismpc_internal_msg(err, errlen, "tail_residual = periodic needs Tp > Tc (got Tp = Tc = %g)", p->Tc);
        return ISMPC_ERR_PARAM;
    }
    if (isnan(p->beta) || !(p->beta > 0.0)) {
        ismpc_internal_msg(err, errlen, "beta = %g is out of range: must be > 0 (or inf for fixed footsteps)",
                p->beta);
        return ISMPC_ERR_PARAM;
    }
    RANGE(h_c, 0.0, 1, 10.0, 0);
    RANGE(g, 0.0, 1, 100.0, 0);
    RANGE(mass, 0.0, 1, 1e4, 0);
    RANGE(d_zx, 0.0, 1, 1.0, 0);
    RANGE(d_zy, 0.0, 1, 1.0, 0);
    RANGE(d_ax, 0.0, 1, 5.0, 0);
    RANGE(d_ay, 0.0, 1, 5.0, 0);
    RANGE(ell, 0.0, 1, 5.0, 0);
    RANGE(theta_max, 0.0, 1, ISMPC_PI, 1);
    RANGE(Ts_bar, 0.0, 1, big, 0);
    RANGE(Ls_bar, 0.0, 1, big, 0);
    RANGE(v_bar, 0.0, 1, big, 0);
    RANGE(alpha, 0.0, 1, big, 0);
    RANGE(ss_fraction, 0.0, 1, 1.0, 1);
    RANGE(T_ss_min, 0.0, 0, 100.0, 0);
    RANGE(T_ds, 0.0, 0, 100.0, 0);
    RANGE(T_init_ds, 0.0, 1, 100.0, 0);
    RANGE(fallback_weight, 0.0, 1, 1e12, 0);
    RANGE(swing_height, 0.0, 1, 1.0, 0);
    RANGE(pullback_max, 0.0, 0, 1.0, 0);
    RANGE(zmp_center_weight, 0.0, 0, 1e12, 0);
    if (p->max_footsteps < 1 || p->max_footsteps > 64) {
        ismpc_internal_msg(err, errlen, "max_footsteps = %d is out of range: must be in [1, 64]",
                p->max_footsteps);
        return ISMPC_ERR_PARAM;
    }
    if (p->qp_max_iterations < 1) {
        ismpc_internal_msg(err, errlen, "qp_max_iterations = %d is out of range: must be >= 1",
                p->qp_max_iterations);
        return ISMPC_ERR_PARAM;
    }
#undef RANGE
    return ISMPC_OK;
}
