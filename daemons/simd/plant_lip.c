/*
 * The LIP plant: the linear inverted pendulum of the MPC's model, eq. (4), per horizontal axis,
 * with kinematic feet.
 *
 * The plan gives the MPC's applied input for the period: zmp_vel (m/s) and zmp, the ZMP at the
 * END of the period, so the commanded ZMP is linear from zmp - zmp_vel * T to zmp over it. With
 * no lag the actual ZMP is the commanded one and the CoM is evolved exactly with
 * ismpc_lip_evolve() (cut only where a push starts or ends): the plant is the MPC's model to
 * rounding. With a lag tau the actual ZMP obeys dz/dt = (z_cmd - z) / tau, solved exactly over
 * each substep, and the CoM is evolved exactly over each substep with the ZMP linear over it.
 *
 * A fall is |CoM - ZMP| (horizontal) > h_c, the pendulum leaning past 45 degrees, or anything
 * non-finite: the plant then stops where it is.
 */
#include "simd_plant.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* s, times closer than this count as the same instant (push edges against tick boundaries) */
#define TIME_EPS 1e-9

typedef struct {
    double t_start, t_end; /* s, robot time */
    double force[2];       /* N, world frame, on the CoM */
} lip_push_t;

typedef struct {
    simd_plant_options_t opt;
    double eta;      /* 1/s, sqrt(g / h_c) */
    int substeps;    /* per period, with a ZMP lag */
    long tick;       /* k: robot time k * period */

    /* pendulum, per axis x, y */
    double com[2], com_vel[2]; /* m, m/s */
    double zmp[2];             /* m, actual ZMP */

    /* reference for the next step: commanded ZMP zmp_cmd0 + zmp_cmd_vel * t over [0, T], ending
     * at zmp_cmd_end (the plan's zmp, kept as given rather than recomputed) */
    double zmp_cmd0[2], zmp_cmd_vel[2], zmp_cmd_end[2];
    double ref_lfoot[4], ref_rfoot[4]; /* x, y, z m, yaw rad */
    double ref_torso_yaw;
    int ref_support;

    /* kinematic feet and torso as applied */
    double lfoot[4], rfoot[4];
    double torso_yaw;
    int support;

    lip_push_t push[SIMD_PLANT_MAX_PUSHES];
    int n_push;
    int pushed_last_step;

    int fallen;
    char why[160];
} lip_plant_t;

static double now_s(const lip_plant_t *p)
{
    return (double)p->tick * p->opt.period;
}

static void quat_from_yaw(double yaw, double q[4])
{
    q[0] = cos(0.5 * yaw);
    q[1] = 0.0;
    q[2] = 0.0;
    q[3] = sin(0.5 * yaw);
}

static int all_finite(const double *v, int n)
{
    int i;
    for (i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

static ismpc_status lip_reset(void *self)
{
    lip_plant_t *p = (lip_plant_t *)self;
    const ismpc_gait_start_t *st = &p->opt.start;
    int i;
    if (!p)
        return ISMPC_ERR_ARG;
    p->tick = 0;
    for (i = 0; i < 2; i++) {
        p->com[i] = st->com[i];
        p->com_vel[i] = 0.0;
        p->zmp[i] = st->com[i]; /* at rest: the ZMP under the CoM */
        p->zmp_cmd0[i] = st->com[i];
        p->zmp_cmd_vel[i] = 0.0;
        p->zmp_cmd_end[i] = st->com[i];
    }
    p->lfoot[0] = st->left[0];
    p->lfoot[1] = st->left[1];
    p->lfoot[2] = 0.0;
    p->lfoot[3] = st->left[2];
    p->rfoot[0] = st->right[0];
    p->rfoot[1] = st->right[1];
    p->rfoot[2] = 0.0;
    p->rfoot[3] = st->right[2];
    p->torso_yaw = st->right[2] + 0.5 * ismpc_angle_diff(st->left[2], st->right[2]);
    p->support = ISMPC_ROBOT_STATE_T_SUPPORT_DOUBLE;
    memcpy(p->ref_lfoot, p->lfoot, sizeof p->lfoot);
    memcpy(p->ref_rfoot, p->rfoot, sizeof p->rfoot);
    p->ref_torso_yaw = p->torso_yaw;
    p->ref_support = p->support;
    p->n_push = 0;
    p->pushed_last_step = 0;
    p->fallen = 0;
    p->why[0] = '\0';
    return ISMPC_OK;
}

static ismpc_status lip_create(const simd_plant_options_t *opt, void **out, char *err, size_t errlen)
{
    lip_plant_t *p;
    const ismpc_gait_start_t *st;
    if (!opt || !out) {
        if (err && errlen)
            snprintf(err, errlen, "lip plant: NULL options");
        return ISMPC_ERR_ARG;
    }
    st = &opt->start;
    if (!(opt->period > 0.0) || !isfinite(opt->period)) {
        if (err && errlen)
            snprintf(err, errlen, "lip plant: control period %g s: must be > 0", opt->period);
        return ISMPC_ERR_PARAM;
    }
    if (!(opt->dt > 0.0) || !(opt->dt <= opt->period * (1.0 + 1e-12))) {
        if (err && errlen)
            snprintf(err, errlen, "lip plant: physics step %g s: must be in (0, period = %g s]",
                     opt->dt, opt->period);
        return ISMPC_ERR_PARAM;
    }
    if (!(opt->zmp_lag >= 0.0) || !isfinite(opt->zmp_lag)) {
        if (err && errlen)
            snprintf(err, errlen, "lip plant: ZMP lag %g s: must be >= 0", opt->zmp_lag);
        return ISMPC_ERR_PARAM;
    }
    if (!(opt->params.h_c > 0.0) || !(opt->params.g > 0.0) || !(opt->params.mass > 0.0) ||
        !isfinite(opt->params.h_c) || !isfinite(opt->params.g) || !isfinite(opt->params.mass)) {
        if (err && errlen)
            snprintf(err, errlen, "lip plant: h_c = %g m, g = %g m/s^2, mass = %g kg: all must be > 0",
                     opt->params.h_c, opt->params.g, opt->params.mass);
        return ISMPC_ERR_PARAM;
    }
    if (!all_finite(st->left, 3) || !all_finite(st->right, 3) || !all_finite(st->com, 2)) {
        if (err && errlen)
            snprintf(err, errlen, "lip plant: start pose has NaN/inf");
        return ISMPC_ERR_PARAM;
    }
    p = (lip_plant_t *)calloc(1, sizeof *p);
    if (!p) {
        if (err && errlen)
            snprintf(err, errlen, "lip plant: out of memory");
        return ISMPC_ERR_MEMORY;
    }
    p->opt = *opt;
    p->opt.model_path = NULL; /* not used, and not ours to keep */
    p->eta = ismpc_params_eta(&opt->params);
    p->substeps = (int)ceil(opt->period / opt->dt - 1e-9);
    if (p->substeps < 1)
        p->substeps = 1;
    lip_reset(p);
    *out = p;
    return ISMPC_OK;
}

static void lip_destroy(void *self)
{
    free(self);
}

static ismpc_status lip_apply_plan(void *self, const ismpc_plan_t *plan)
{
    lip_plant_t *p = (lip_plant_t *)self;
    const double T = p ? p->opt.period : 0.0;
    int i;
    if (!p || !plan)
        return ISMPC_ERR_ARG;
    if (!all_finite(plan->zmp, 2) || !all_finite(plan->zmp_vel, 2) || !all_finite(plan->lfoot_pos, 3) ||
        !all_finite(plan->rfoot_pos, 3) || !isfinite(plan->lfoot_yaw) || !isfinite(plan->rfoot_yaw) ||
        !isfinite(plan->torso_yaw))
        return ISMPC_ERR_NUMERIC;
    if (plan->support < ISMPC_ROBOT_STATE_T_SUPPORT_NONE || plan->support > ISMPC_ROBOT_STATE_T_SUPPORT_RIGHT)
        return ISMPC_ERR_ARG;
    for (i = 0; i < 2; i++) {
        p->zmp_cmd_vel[i] = plan->zmp_vel[i];
        p->zmp_cmd0[i] = plan->zmp[i] - plan->zmp_vel[i] * T;
        p->zmp_cmd_end[i] = plan->zmp[i];
    }
    for (i = 0; i < 3; i++) {
        p->ref_lfoot[i] = plan->lfoot_pos[i];
        p->ref_rfoot[i] = plan->rfoot_pos[i];
    }
    p->ref_lfoot[3] = plan->lfoot_yaw;
    p->ref_rfoot[3] = plan->rfoot_yaw;
    p->ref_torso_yaw = plan->torso_yaw;
    p->ref_support = plan->support;
    return ISMPC_OK;
}

/* Push acceleration (m/s^2) over the interval [a, b] of the current period (s from t_k), which no
 * push edge cuts; marks the step as pushed if one acts. */
static void push_accel(lip_plant_t *p, double a, double b, double acc[2])
{
    const double mid = now_s(p) + 0.5 * (a + b);
    int i;
    acc[0] = acc[1] = 0.0;
    for (i = 0; i < p->n_push; i++) {
        if (p->push[i].t_start <= mid && mid < p->push[i].t_end) {
            acc[0] += p->push[i].force[0] / p->opt.params.mass;
            acc[1] += p->push[i].force[1] / p->opt.params.mass;
            p->pushed_last_step = 1;
        }
    }
}

/* The first push edge in (a, b) of the current period (s from t_k), else b. */
static double next_edge(const lip_plant_t *p, double a, double b)
{
    const double t0 = now_s(p);
    double next = b;
    int i;
    for (i = 0; i < p->n_push; i++) {
        const double e[2] = {p->push[i].t_start - t0, p->push[i].t_end - t0};
        int j;
        for (j = 0; j < 2; j++)
            if (e[j] > a + TIME_EPS && e[j] < next - TIME_EPS)
                next = e[j];
    }
    return next;
}

static void check_fall(lip_plant_t *p, double t)
{
    const double dx = p->com[0] - p->zmp[0], dy = p->com[1] - p->zmp[1];
    const double dist = sqrt(dx * dx + dy * dy);
    if (!all_finite(p->com, 2) || !all_finite(p->com_vel, 2) || !all_finite(p->zmp, 2)) {
        p->fallen = 1;
        snprintf(p->why, sizeof p->why, "non-finite CoM or ZMP at t = %.4f s", t);
    } else if (dist > p->opt.params.h_c) {
        p->fallen = 1;
        snprintf(p->why, sizeof p->why, "|CoM - ZMP| = %.4f m > h_c = %.4f m at t = %.4f s", dist,
                 p->opt.params.h_c, t);
    }
}

/* Evolve over [a, b] of the current period (s from t_k), the actual ZMP starting at zmp_a and
 * moving at zmp_vel, cut at push edges; exact on each piece. @return 0 if the robot fell. */
static int evolve(lip_plant_t *p, double a, double b, const double zmp_a[2], const double zmp_vel[2])
{
    double t = a;
    int i;
    for (i = 0; i < 2; i++)
        p->zmp[i] = zmp_a[i];
    while (t < b - TIME_EPS) {
        const double t_next = next_edge(p, t, b);
        double acc[2];
        push_accel(p, t, t_next, acc);
        for (i = 0; i < 2; i++) {
            double s[3];
            s[0] = p->com[i];
            s[1] = p->com_vel[i];
            s[2] = p->zmp[i];
            ismpc_lip_evolve(p->eta, s, zmp_vel[i], acc[i], t_next - t, s, NULL);
            p->com[i] = s[0];
            p->com_vel[i] = s[1];
            p->zmp[i] = s[2];
        }
        t = t_next;
        check_fall(p, now_s(p) + t);
        if (p->fallen)
            return 0;
    }
    return 1;
}

static ismpc_status lip_step(void *self)
{
    lip_plant_t *p = (lip_plant_t *)self;
    const double T = p ? p->opt.period : 0.0;
    int i, ok = 1;
    if (!p)
        return ISMPC_ERR_ARG;
    if (p->fallen)
        return ISMPC_OK;
    p->pushed_last_step = 0;
    if (p->opt.zmp_lag <= 0.0) {
        ok = evolve(p, 0.0, T, p->zmp_cmd0, p->zmp_cmd_vel);
        if (ok)
            for (i = 0; i < 2; i++)
                p->zmp[i] = p->zmp_cmd_end[i]; /* the same to rounding; exactly the command */
    } else {
        /* dz/dt = (z_cmd - z) / tau with z_cmd = c + v t over the substep:
         * z(h) = c + v (h - tau) + (z(0) - c + v tau) e^{-h / tau} */
        const double tau = p->opt.zmp_lag, h = T / p->substeps, decay = exp(-h / tau);
        int k;
        for (k = 0; k < p->substeps && ok; k++) {
            const double a = k * h, b = (k + 1 == p->substeps) ? T : (k + 1) * h;
            double z0[2], zv[2], z1[2];
            for (i = 0; i < 2; i++) {
                const double c = p->zmp_cmd0[i] + p->zmp_cmd_vel[i] * a, v = p->zmp_cmd_vel[i];
                z0[i] = p->zmp[i];
                z1[i] = c + v * ((b - a) - tau) + (z0[i] - c + v * tau) * decay;
                zv[i] = (z1[i] - z0[i]) / (b - a);
            }
            ok = evolve(p, a, b, z0, zv);
            if (ok)
                for (i = 0; i < 2; i++)
                    p->zmp[i] = z1[i];
        }
    }
    if (!ok)
        return ISMPC_OK; /* fallen: stay where the fall was seen */
    p->tick++;
    /* kinematic feet reach their references; hold the reference from now on */
    memcpy(p->lfoot, p->ref_lfoot, sizeof p->lfoot);
    memcpy(p->rfoot, p->ref_rfoot, sizeof p->rfoot);
    p->torso_yaw = p->ref_torso_yaw;
    p->support = p->ref_support;
    for (i = 0; i < 2; i++) {
        p->zmp_cmd0[i] = p->zmp_cmd_end[i];
        p->zmp_cmd_vel[i] = 0.0;
    }
    /* finished pushes free their slots */
    {
        const double t = now_s(p);
        int j, n = 0;
        for (j = 0; j < p->n_push; j++)
            if (p->push[j].t_end > t + TIME_EPS)
                p->push[n++] = p->push[j];
        p->n_push = n;
    }
    return ISMPC_OK;
}

static ismpc_status lip_push(void *self, const char *body, const double force[3], double start,
                             double duration)
{
    lip_plant_t *p = (lip_plant_t *)self;
    lip_push_t *q;
    double t;
    if (!p || !force)
        return ISMPC_ERR_ARG;
    if (!all_finite(force, 3) || !isfinite(start) || !isfinite(duration))
        return ISMPC_ERR_NUMERIC;
    if (!(duration > 0.0))
        return ISMPC_ERR_ARG;
    if (body && body[0] != '\0' && strcmp(body, "com") != 0 && strcmp(body, "torso") != 0)
        return ISMPC_ERR_ARG;
    if (p->n_push >= SIMD_PLANT_MAX_PUSHES)
        return ISMPC_ERR_DIMS;
    t = now_s(p);
    q = &p->push[p->n_push++];
    q->t_start = start > t ? start : t;
    q->t_end = q->t_start + duration;
    q->force[0] = force[0];
    q->force[1] = force[1];
    return ISMPC_OK;
}

static void lip_read_state(const void *self, ismpc_robot_state_t *s)
{
    const lip_plant_t *p = (const lip_plant_t *)self;
    const double m = p->opt.params.mass, t = now_s(p);
    double share[2] = {0.0, 0.0};
    int i, pushed_now = 0;
    memset(s, 0, sizeof *s);
    for (i = 0; i < 2; i++) {
        s->com_pos[i] = p->com[i];
        s->com_vel[i] = p->com_vel[i];
        s->zmp[i] = p->zmp[i];
        s->torso_pos[i] = p->com[i];
    }
    s->com_pos[2] = p->opt.params.h_c;
    s->torso_pos[2] = p->opt.params.h_c;
    for (i = 0; i < 3; i++) {
        s->lfoot_pos[i] = p->lfoot[i];
        s->rfoot_pos[i] = p->rfoot[i];
    }
    quat_from_yaw(p->lfoot[3], s->lfoot_quat);
    quat_from_yaw(p->rfoot[3], s->rfoot_quat);
    quat_from_yaw(p->torso_yaw, s->torso_quat);
    s->support = (int8_t)p->support;
    switch (p->support) {
    case ISMPC_ROBOT_STATE_T_SUPPORT_DOUBLE: share[0] = share[1] = 0.5; break;
    case ISMPC_ROBOT_STATE_T_SUPPORT_LEFT: share[0] = 1.0; break;
    case ISMPC_ROBOT_STATE_T_SUPPORT_RIGHT: share[1] = 1.0; break;
    default: break;
    }
    /* ground reaction on the pendulum: m eta^2 (c - z) horizontally, m g vertically, shared
     * equally between the feet in double support */
    for (i = 0; i < 2; i++) {
        s->contact[i] = share[i] > 0.0;
        s->foot_force[i][0] = share[i] * m * p->eta * p->eta * (p->com[0] - p->zmp[0]);
        s->foot_force[i][1] = share[i] * m * p->eta * p->eta * (p->com[1] - p->zmp[1]);
        s->foot_force[i][2] = share[i] * m * p->opt.params.g;
    }
    s->num_joints = 0;
    for (i = 0; i < p->n_push; i++)
        if (p->push[i].t_start <= t + TIME_EPS && p->push[i].t_end > t + TIME_EPS)
            pushed_now = 1;
    s->flags = 0;
    if (p->fallen)
        s->flags |= ISMPC_ROBOT_STATE_T_FLAG_FALLEN;
    if (p->pushed_last_step || pushed_now)
        s->flags |= ISMPC_ROBOT_STATE_T_FLAG_PUSHED;
}

static int lip_fallen(const void *self, char *why, size_t whylen)
{
    const lip_plant_t *p = (const lip_plant_t *)self;
    if (!p->fallen)
        return 0;
    if (why && whylen)
        snprintf(why, whylen, "%s", p->why);
    return 1;
}

const simd_plant_ops_t simd_plant_lip = {
    "lip",
    "linear inverted pendulum of the MPC's model, kinematic feet (--zmp-lag: lagging ZMP)",
    lip_create,
    lip_destroy,
    lip_reset,
    lip_apply_plan,
    lip_step,
    lip_push,
    lip_read_state,
    lip_fallen,
};
