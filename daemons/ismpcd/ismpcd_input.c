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

static int finite_n(const double *v, int n)
{
    int i;
    for (i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

int ismpcd_check_state(ismpcd_state_track_t *tr, const ismpc_robot_state_t *m, int64_t period_us)
{
    int fault = ISMPC_STATUS_T_FAULT_NONE;
    if (!finite_n(m->com_pos, 3) || !finite_n(m->com_vel, 3) || !finite_n(m->zmp, 3) ||
        !finite_n(m->lfoot_pos, 3) || !finite_n(m->rfoot_pos, 3) || !finite_n(m->lfoot_quat, 4) ||
        !finite_n(m->rfoot_quat, 4))
        return ISMPC_STATUS_T_FAULT_STATE_NONFINITE;
    if (tr->have) {
        if (m->utime <= tr->utime)
            return ISMPC_STATUS_T_FAULT_STATE_BACKWARDS;
        if (2 * (m->utime - tr->utime) > 3 * period_us ||
            hypot(m->com_pos[0] - tr->com[0], m->com_pos[1] - tr->com[1]) > ISMPCD_COM_JUMP)
            fault = ISMPC_STATUS_T_FAULT_STATE_JUMP;
    }
    tr->have = 1;
    tr->utime = m->utime;
    tr->seq = m->seq;
    tr->com[0] = m->com_pos[0];
    tr->com[1] = m->com_pos[1];
    return fault;
}

double ismpcd_quat_yaw(const double q[4])
{
    return atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
}
