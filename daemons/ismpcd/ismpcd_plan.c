#include "ismpcd_plan.h"

#include <math.h>
#include <string.h>

#include "ismpc_robot_state_t.h"

static int8_t qp_code(int status)
{
    switch (status) {
    case ISMPC_QP_SOLVED:
        return ISMPC_PLAN_T_QP_SOLVED;
    case ISMPC_QP_INFEASIBLE:
        return ISMPC_PLAN_T_QP_INFEASIBLE;
    case ISMPC_QP_ITERATION_LIMIT:
        return ISMPC_PLAN_T_QP_ITERATION_LIMIT;
    default:
        return ISMPC_PLAN_T_QP_BAD_INPUT;
    }
}

static int8_t foot_code(int foot)
{
    return foot == ISMPC_FOOT_LEFT ? ISMPC_PLAN_T_FOOT_LEFT
                                   : foot == ISMPC_FOOT_RIGHT ? ISMPC_PLAN_T_FOOT_RIGHT
                                                              : ISMPC_PLAN_T_FOOT_NONE;
}

/* A foot at rest on the ground. */
static void foot_down(double pos[3], double vel[3], double *yaw, double *yaw_rate, double x,
                      double y, double theta)
{
    pos[0] = x;
    pos[1] = y;
    pos[2] = 0.0;
    vel[0] = vel[1] = vel[2] = 0.0;
    *yaw = atan2(sin(theta), cos(theta));
    *yaw_rate = 0.0;
}

static void set_foot(ismpc_plan_t *m, int foot, const double pos[3], const double vel[3], double yaw,
                     double yaw_rate)
{
    double *p = foot == ISMPC_FOOT_LEFT ? m->lfoot_pos : m->rfoot_pos;
    double *v = foot == ISMPC_FOOT_LEFT ? m->lfoot_vel : m->rfoot_vel;
    memcpy(p, pos, 3 * sizeof(double));
    memcpy(v, vel, 3 * sizeof(double));
    if (foot == ISMPC_FOOT_LEFT) {
        m->lfoot_yaw = yaw;
        m->lfoot_yaw_rate = yaw_rate;
    } else {
        m->rfoot_yaw = yaw;
        m->rfoot_yaw_rate = yaw_rate;
    }
}

/* The quintic from (p0, v0, a0) now to (pf, 0, 0) in T, at dt <= T: position, velocity,
 * acceleration. With an unchanged target it is the planned minimum-jerk swing itself (the same
 * boundary conditions); a moved target changes only the jerk, never the position or the velocity
 * of the reference from one tick to the next. */
static void quintic_to(double p0, double v0, double a0, double pf, double T, double dt, double *p,
                       double *v, double *a)
{
    const double d = pf - p0, T2 = T * T, T3 = T2 * T;
    const double c3 = (20.0 * d - 12.0 * v0 * T - 3.0 * a0 * T2) / (2.0 * T3);
    const double c4 = (-30.0 * d + 16.0 * v0 * T + 3.0 * a0 * T2) / (2.0 * T3 * T);
    const double c5 = (12.0 * d - 6.0 * v0 * T - a0 * T2) / (2.0 * T3 * T2);
    const double t = dt, t2 = t * t, t3 = t2 * t;
    *p = p0 + v0 * t + 0.5 * a0 * t2 + c3 * t3 + c4 * t3 * t + c5 * t3 * t2;
    *v = v0 + a0 * t + 3.0 * c3 * t2 + 4.0 * c4 * t3 + 5.0 * c5 * t3 * t;
    *a = a0 + 6.0 * c3 * t + 12.0 * c4 * t2 + 20.0 * c5 * t3;
}

/* Swing reference at t_{k+1} retargeted smoothly (see ismpcd_swing_filter_t): the horizontal
 * position and yaw continue from the reference published for t_k towards the current landing
 * footstep; the height keeps its planned profile. */
static void smooth_swing(ismpcd_swing_filter_t *f, const ismpcd_tick_t *t, ismpc_swing_plan_ref_t *sw)
{
    const double delta = t->p->delta;
    const long lift = lround(sw->step.t_lift / delta), land = lround(sw->step.t_land / delta);
    const double target[3] = {sw->step.land.x, sw->step.land.y, sw->step.land.yaw};
    double p[3], v[3], a[3];
    int i;
    if (f->active && f->foot == sw->swing_foot && f->t_lift_tick == lift && f->tick == t->tick &&
        land > t->tick + 1) {
        const double T = (double)(land - t->tick) * delta;
        for (i = 0; i < 3; i++) {
            double pf = target[i];
            if (i == 2) /* the yaw target nearest to the unwrapped yaw */
                pf = f->pos[2] + atan2(sin(pf - f->pos[2]), cos(pf - f->pos[2]));
            quintic_to(f->pos[i], f->vel[i], f->acc[i], pf, T, delta, &p[i], &v[i], &a[i]);
        }
    } else {
        p[0] = sw->swing.pos[0];
        p[1] = sw->swing.pos[1];
        p[2] = sw->swing.yaw;
        if (f->active && f->foot == sw->swing_foot && f->t_lift_tick == lift)
            p[2] = f->pos[2] + atan2(sin(p[2] - f->pos[2]), cos(p[2] - f->pos[2]));
        v[0] = sw->swing.vel[0];
        v[1] = sw->swing.vel[1];
        v[2] = sw->swing.yaw_rate;
        a[0] = sw->swing.acc[0];
        a[1] = sw->swing.acc[1];
        a[2] = sw->swing.yaw_acc;
    }
    f->active = 1;
    f->foot = sw->swing_foot;
    f->t_lift_tick = lift;
    f->tick = t->tick + 1;
    for (i = 0; i < 3; i++) {
        f->pos[i] = p[i];
        f->vel[i] = v[i];
        f->acc[i] = a[i];
    }
    sw->swing.pos[0] = p[0];
    sw->swing.pos[1] = p[1];
    sw->swing.vel[0] = v[0];
    sw->swing.vel[1] = v[1];
    sw->swing.yaw = atan2(sin(p[2]), cos(p[2]));
    sw->swing.yaw_rate = v[2];
}

void ismpcd_fill_plan(const ismpcd_tick_t *t, ismpc_plan_t *m)
{
    const ismpc_footplan_t *fp = ismpc_gait_plan(t->gait);
    const ismpc_gait_output_t *out = t->out;
    const double delta = t->p->delta;
    ismpc_swing_plan_ref_t sw;
    ismpc_swing_settings_t swing_settings = ismpc_swing_settings_default();
    int j, n;

    m->gait_mode = (int8_t)out->mode;
    m->stopping = out->stopping ? 1 : 0;
    m->qp_status = qp_code(out->mpc.qp.status);
    m->fallback = out->mpc.fallback ? 1 : 0;
    m->qp_iterations = out->mpc.qp.iterations;
    m->feasibility_margin = NAN; /* not computed by the daemon yet */
    m->pullback_dcm = out->mpc.pulled_back ? out->mpc.pullback_dcm : 0.0;
    if (t->solved) {
        m->com_pos[0] = t->next->x[0];
        m->com_pos[1] = t->next->y[0];
        m->com_pos[2] = t->p->h_c;
        m->com_vel[0] = t->next->x[1];
        m->com_vel[1] = t->next->y[1];
        m->com_vel[2] = 0.0;
        m->com_acc[0] = t->com_acc[0];
        m->com_acc[1] = t->com_acc[1];
        m->com_acc[2] = 0.0;
        m->zmp[0] = t->next->x[2];
        m->zmp[1] = t->next->y[2];
        m->zmp[2] = 0.0;
        m->zmp_vel[0] = out->mpc.zmp_velocity[0];
        m->zmp_vel[1] = out->mpc.zmp_velocity[1];
        m->zmp_vel[2] = 0.0;
    } else {
        m->zmp_vel[0] = m->zmp_vel[1] = m->zmp_vel[2] = 0.0;
    }

    /* feet at t_{k+1}, like the CoM reference */
    swing_settings.apex_height = t->p->swing_height;
    if (ismpc_swing_from_plan(fp, t->tick + 1, delta, &swing_settings, &sw) != ISMPC_OK)
        sw = out->swing;
    if (sw.swing_foot && t->swing)
        smooth_swing(t->swing, t, &sw);
    else if (t->swing)
        t->swing->active = 0;
    if (sw.swing_foot) {
        const double zero[3] = {0.0, 0.0, 0.0};
        double pos[3];
        pos[0] = sw.stance_pose.x;
        pos[1] = sw.stance_pose.y;
        pos[2] = 0.0;
        set_foot(m, sw.stance_foot, pos, zero, atan2(sin(sw.stance_pose.yaw), cos(sw.stance_pose.yaw)),
                 0.0);
        set_foot(m, sw.swing_foot, sw.swing.pos, sw.swing.vel, sw.swing.yaw, sw.swing.yaw_rate);
        m->support = sw.stance_foot == ISMPC_FOOT_LEFT ? ISMPC_ROBOT_STATE_T_SUPPORT_LEFT
                                                       : ISMPC_ROBOT_STATE_T_SUPPORT_RIGHT;
        m->swing_foot = foot_code(sw.swing_foot);
    } else {
        /* both feet down at t_{k+1}: for each foot its last footstep down by then (a footstep
         * landing at t_{k+1} counts, so the landing foot does not jump back for a tick) */
        int side;
        for (side = ISMPC_FOOT_LEFT; side <= ISMPC_FOOT_RIGHT; side++) {
            int last = -1;
            for (j = 0; j < fp->count; j++)
                if (fp->step[j].foot == side && fp->step[j].land_tick <= t->tick + 1)
                    last = j;
            if (last >= 0) {
                double pos[3], vel[3], yaw, rate;
                foot_down(pos, vel, &yaw, &rate, fp->step[last].x, fp->step[last].y,
                          fp->step[last].theta);
                set_foot(m, side, pos, vel, yaw, rate);
            }
        }
        m->support = ISMPC_ROBOT_STATE_T_SUPPORT_DOUBLE;
        m->swing_foot = ISMPC_PLAN_T_FOOT_NONE;
    }
    m->torso_yaw = atan2(sin(m->lfoot_yaw) + sin(m->rfoot_yaw), cos(m->lfoot_yaw) + cos(m->rfoot_yaw));

    /* the support foot and the footsteps ahead */
    n = fp->count - 1;
    if (n > 16)
        n = 16;
    if (n < 0)
        n = 0;
    m->num_steps = n;
    for (j = 0; j < 16; j++) {
        if (j < n) {
            const ismpc_footstep_t *f = &fp->step[j + 1];
            m->step_foot[j] = foot_code(f->foot);
            m->step_x[j] = f->x;
            m->step_y[j] = f->y;
            m->step_theta[j] = f->theta;
            m->step_t_land[j] = t->t0 + (double)f->land_tick * delta;
            m->step_t_ss[j] = t->t0 + (double)f->ss_tick * delta;
        } else {
            m->step_foot[j] = ISMPC_PLAN_T_FOOT_NONE;
            m->step_x[j] = m->step_y[j] = m->step_theta[j] = 0.0;
            m->step_t_land[j] = m->step_t_ss[j] = 0.0;
        }
    }
}

static int all_finite(const double *v, int n)
{
    int i;
    for (i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

int ismpcd_plan_finite(const ismpc_plan_t *p)
{
    const int n = p->num_steps;
    const double scalars[] = {p->qp_us, p->tick_us, p->pullback_dcm, p->lfoot_yaw, p->lfoot_yaw_rate,
                              p->rfoot_yaw, p->rfoot_yaw_rate, p->torso_yaw};
    if (n < 0 || n > 16)
        return 0;
    return all_finite(scalars, (int)(sizeof scalars / sizeof scalars[0])) &&
           all_finite(p->com_pos, 3) && all_finite(p->com_vel, 3) && all_finite(p->com_acc, 3) &&
           all_finite(p->zmp, 3) && all_finite(p->zmp_vel, 3) && all_finite(p->lfoot_pos, 3) &&
           all_finite(p->lfoot_vel, 3) && all_finite(p->rfoot_pos, 3) && all_finite(p->rfoot_vel, 3) &&
           all_finite(p->step_x, n) && all_finite(p->step_y, n) && all_finite(p->step_theta, n) &&
           all_finite(p->step_t_land, n) && all_finite(p->step_t_ss, n);
}
