#include "ismpcd_input.h"

#include <math.h>
#include <string.h>

#include "ismpc_status_t.h"

int ismpcd_limits_for(const char *robot, ismpcd_limits_t *out)
{
    /* Beyond these the footstep generator only produces steps capped by the kinematic region
     * (7): NAO's d_ax / 2 = 0.05 m per step, HRP-4's 0.15 m. The limits keep commands within a
     * small factor of what the robot can do. */
    if (!strcmp(robot, "nao")) {
        out->vx_max = 0.2;
        out->vy_max = 0.1;
        out->omega_max = 0.6;
        return 0;
    }
    if (!strcmp(robot, "hrp4")) {
        out->vx_max = 0.4;
        out->vy_max = 0.2;
        out->omega_max = 0.5;
        return 0;
    }
    return -1;
}

static double clamp(double v, double lim, int *clamped)
{
    if (v > lim) {
        *clamped = 1;
        return lim;
    }
    if (v < -lim) {
        *clamped = 1;
        return -lim;
    }
    return v;
}

int ismpcd_check_command(const ismpc_gait_command_t *m, const ismpcd_limits_t *lim,
                         ismpcd_command_t *out)
{
    ismpcd_command_t c;
    int i, clamped = 0;
    if (!isfinite(m->vx) || !isfinite(m->vy) || !isfinite(m->omega))
        return ISMPC_STATUS_T_FAULT_CMD_NONFINITE;
    if (m->mode < ISMPC_GAIT_COMMAND_T_MODE_WALK || m->mode > ISMPC_GAIT_COMMAND_T_MODE_STEP_IN_PLACE)
        return ISMPC_STATUS_T_FAULT_CMD_BAD_MODE;
    if (m->num_segments < 0 || m->num_segments > ISMPCD_MAX_SEGMENTS - 1)
        return ISMPC_STATUS_T_FAULT_CMD_BAD_MODE;
    for (i = 0; i < m->num_segments; i++) {
        if (!isfinite(m->seg_start[i]) || !isfinite(m->seg_vx[i]) || !isfinite(m->seg_vy[i]) ||
            !isfinite(m->seg_omega[i]))
            return ISMPC_STATUS_T_FAULT_CMD_NONFINITE;
        if (!(m->seg_start[i] > (i == 0 ? 0.0 : m->seg_start[i - 1])))
            return ISMPC_STATUS_T_FAULT_CMD_BAD_MODE;
    }
    memset(&c, 0, sizeof c);
    c.mode = m->mode;
    c.seq = m->seq;
    c.n_seg = 1 + m->num_segments;
    c.seg[0].t = 0.0;
    c.seg[0].vx = m->vx;
    c.seg[0].vy = m->vy;
    c.seg[0].omega = m->omega;
    for (i = 0; i < m->num_segments; i++) {
        c.seg[i + 1].t = m->seg_start[i];
        c.seg[i + 1].vx = m->seg_vx[i];
        c.seg[i + 1].vy = m->seg_vy[i];
        c.seg[i + 1].omega = m->seg_omega[i];
    }
    /* stop and pause need no velocity: the gait brings the robot to a stop */
    if (c.mode == ISMPC_GAIT_COMMAND_T_MODE_STOP || c.mode == ISMPC_GAIT_COMMAND_T_MODE_PAUSE ||
        c.mode == ISMPC_GAIT_COMMAND_T_MODE_STEP_IN_PLACE) {
        c.n_seg = 1;
        c.seg[0].vx = c.seg[0].vy = c.seg[0].omega = 0.0;
    }
    for (i = 0; i < c.n_seg; i++) {
        c.seg[i].vx = clamp(c.seg[i].vx, lim->vx_max, &clamped);
        c.seg[i].vy = clamp(c.seg[i].vy, lim->vy_max, &clamped);
        c.seg[i].omega = clamp(c.seg[i].omega, lim->omega_max, &clamped);
    }
    *out = c;
    return clamped ? ISMPC_STATUS_T_FAULT_CMD_CLAMPED : ISMPC_STATUS_T_FAULT_NONE;
}

void ismpcd_bounds_for(const ismpc_params_t *p, ismpcd_bounds_t *out)
{
    /* sqrt(g h_c): the LIP's velocity scale (NAO 1.5 m/s, HRP-4 2.8 m/s); 1/omega = sqrt(h_c / g)
     * its time constant (0.15 s, 0.28 s). simd calls a robot fallen at |CoM - ZMP| > h_c; the
     * bounds below are several times beyond that, so that a walking, pushed or falling robot's
     * state always passes and only numbers no robot reports are dropped. */
    const double v_lip = sqrt(p->g * p->h_c), t_lip = sqrt(p->h_c / p->g);
    out->position_max = 1e4;                      /* a 10 km walk from the origin */
    out->reach = 4.0 * p->h_c + p->d_ax;          /* m: NAO 1.02, HRP-4 3.42 */
    out->com_speed_max = 10.0 * v_lip;            /* m/s: NAO 15, HRP-4 28 */
    out->force_max = 100.0 * p->mass * p->g;      /* N: NAO 5.2 kN, HRP-4 37 kN */
    out->joint_pos_max = 12.566370614359172;      /* 4 pi, two turns: any revolute or prismatic joint */
    out->joint_vel_max = 100.0;                   /* rad/s: several times a servo's limit */
    out->quat_norm_tol = 0.1;
    /* 10 LIP time constants, at least 100 periods: NAO 1.53 s, HRP-4 2.82 s; a robot left that
     * long without a plan has fallen, so its later states start again (a new epoch) */
    out->time_step_max_us = (int64_t)llround(1e6 * fmax(10.0 * t_lip, 100.0 * p->delta));
    out->epoch_states = 3;
}

static int finite_n(const double *v, int n)
{
    int i;
    for (i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

static int within(const double *v, int n, double bound)
{
    int i;
    for (i = 0; i < n; i++)
        if (!(fabs(v[i]) <= bound))
            return 0;
    return 1;
}

static int quat_ok(const double q[4], double tol)
{
    const double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    return fabs(n - 1.0) <= tol;
}

static int near_com(const ismpc_robot_state_t *m, const double p[3], double reach, int with_z)
{
    if (hypot(p[0] - m->com_pos[0], p[1] - m->com_pos[1]) > reach)
        return 0;
    return !with_z || fabs(m->com_pos[2] - p[2]) <= reach;
}

int ismpcd_check_state_fields(const ismpc_robot_state_t *m, const ismpcd_bounds_t *b)
{
    const int nj = m->num_joints;
    int want_l, want_r;
    if (nj < 0 || nj > 40)
        return ISMPC_STATUS_T_FAULT_STATE_IMPLAUSIBLE; /* before the joints are looked at */
    if (!finite_n(m->com_pos, 3) || !finite_n(m->com_vel, 3) || !finite_n(m->zmp, 3) ||
        !finite_n(m->lfoot_pos, 3) || !finite_n(m->rfoot_pos, 3) || !finite_n(m->lfoot_quat, 4) ||
        !finite_n(m->rfoot_quat, 4) || !finite_n(m->torso_quat, 4) || !finite_n(m->torso_pos, 3) ||
        !finite_n(m->foot_force[0], 3) || !finite_n(m->foot_force[1], 3) || !finite_n(m->q, nj) ||
        !finite_n(m->qd, nj))
        return ISMPC_STATUS_T_FAULT_STATE_NONFINITE;
    if (m->utime < 0)
        return ISMPC_STATUS_T_FAULT_STATE_IMPLAUSIBLE;
    switch (m->support) {
    case ISMPC_ROBOT_STATE_T_SUPPORT_NONE: want_l = 0, want_r = 0; break;
    case ISMPC_ROBOT_STATE_T_SUPPORT_DOUBLE: want_l = 1, want_r = 1; break;
    case ISMPC_ROBOT_STATE_T_SUPPORT_LEFT: want_l = 1, want_r = 0; break;
    case ISMPC_ROBOT_STATE_T_SUPPORT_RIGHT: want_l = 0, want_r = 1; break;
    default: return ISMPC_STATUS_T_FAULT_STATE_IMPLAUSIBLE;
    }
    /* the support is the set of soles in contact (both plants derive one from the other) */
    if ((m->contact[0] != 0) != want_l || (m->contact[1] != 0) != want_r)
        return ISMPC_STATUS_T_FAULT_STATE_IMPLAUSIBLE;
    if (!within(m->com_pos, 3, b->position_max) || !within(m->zmp, 3, b->position_max) ||
        !within(m->lfoot_pos, 3, b->position_max) || !within(m->rfoot_pos, 3, b->position_max) ||
        !within(m->torso_pos, 3, b->position_max))
        return ISMPC_STATUS_T_FAULT_STATE_IMPLAUSIBLE;
    if (!near_com(m, m->lfoot_pos, b->reach, 1) || !near_com(m, m->rfoot_pos, b->reach, 1) ||
        !near_com(m, m->zmp, b->reach, 0) || !near_com(m, m->torso_pos, b->reach, 1))
        return ISMPC_STATUS_T_FAULT_STATE_IMPLAUSIBLE;
    if (!within(m->com_vel, 3, b->com_speed_max) || !within(m->foot_force[0], 3, b->force_max) ||
        !within(m->foot_force[1], 3, b->force_max) || !within(m->q, nj, b->joint_pos_max) ||
        !within(m->qd, nj, b->joint_vel_max))
        return ISMPC_STATUS_T_FAULT_STATE_IMPLAUSIBLE;
    if (!quat_ok(m->lfoot_quat, b->quat_norm_tol) || !quat_ok(m->rfoot_quat, b->quat_norm_tol) ||
        !quat_ok(m->torso_quat, b->quat_norm_tol))
        return ISMPC_STATUS_T_FAULT_STATE_IMPLAUSIBLE;
    return ISMPC_STATUS_T_FAULT_NONE; /* the joint slots past num_joints are not looked at */
}

static void accept(ismpcd_state_track_t *tr, const ismpc_robot_state_t *m)
{
    tr->have = 1;
    tr->utime = m->utime;
    tr->seq = m->seq;
    tr->com[0] = m->com_pos[0];
    tr->com[1] = m->com_pos[1];
    tr->n_out = 0;
}

int ismpcd_check_state(ismpcd_state_track_t *tr, const ismpc_robot_state_t *m,
                       const ismpcd_bounds_t *b, int64_t period_us)
{
    int fault = ismpcd_check_state_fields(m, b), time_fault;
    tr->new_epoch = 0;
    if (fault != ISMPC_STATUS_T_FAULT_NONE)
        return fault;
    if (!tr->have) {
        accept(tr, m);
        return ISMPC_STATUS_T_FAULT_NONE;
    }
    /* both times are >= 0 (checked above), so their difference cannot overflow */
    if (m->seq == 0 && !(tr->seq == 0 && m->utime == tr->utime)) {
        accept(tr, m);
        tr->new_epoch = 1;
        return ISMPC_STATUS_T_FAULT_STATE_JUMP;
    }
    if (m->utime <= tr->utime)
        time_fault = ISMPC_STATUS_T_FAULT_STATE_BACKWARDS;
    else if (m->utime - tr->utime > b->time_step_max_us)
        time_fault = ISMPC_STATUS_T_FAULT_STATE_IMPLAUSIBLE;
    else
        time_fault = ISMPC_STATUS_T_FAULT_NONE;
    if (time_fault != ISMPC_STATUS_T_FAULT_NONE) {
        /* a run of such states, in order among themselves: the robot's clock restarted */
        if (tr->n_out > 0 && m->utime >= tr->out_utime && m->utime - tr->out_utime <= b->time_step_max_us)
            tr->n_out++;
        else
            tr->n_out = 1;
        tr->out_utime = m->utime;
        if (tr->n_out < b->epoch_states)
            return time_fault;
        accept(tr, m);
        tr->new_epoch = 1;
        return ISMPC_STATUS_T_FAULT_STATE_JUMP;
    }
    if (m->utime - tr->utime > period_us + period_us / 2 ||
        hypot(m->com_pos[0] - tr->com[0], m->com_pos[1] - tr->com[1]) > ISMPCD_COM_JUMP)
        fault = ISMPC_STATUS_T_FAULT_STATE_JUMP;
    accept(tr, m);
    return fault;
}

double ismpcd_quat_yaw(const double q[4])
{
    return atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
}
