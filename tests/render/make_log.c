/*
 * Writes a small LCM log for the ismpc-render tests: the test biped (tests/render/biped.urdf)
 * walking forward at 0.2 m/s for a few seconds, a robot state and a plan every 10 ms.
 *
 * usage: make_log OUT.lcm --urdf biped.urdf [--without state|plan] [--prefix P] [--joints N]
 *                 [--duration S] [--posture FILE] [--lip]
 *   --without C    leave channel C out (a log missing what the renderer needs)
 *   --joints N     states claim N joints (a log of another robot)
 *   --lip          states as simd --plant lip writes them (daemons/simd/plant_lip.c): no joints,
 *                  the torso at the CoM (same height, upright)
 *   --posture F    any model (NAO, HRP-4): its posture file's joint values, the torso gliding
 *                  forward with the left sole on the ground, instead of the biped's gait
 * Exit: 0 written, 2 error.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/eventlog.h>

#include "ismpc_channels.h"
#include "ismpc_plan_t.h"
#include "ismpc_robot_state_t.h"
#include "kin_model.h"

#define PERIOD 0.01     /* s */
#define STEP_TIME 0.5   /* s per step */
#define STEP_LENGTH 0.1 /* m */
#define FOOT_Y 0.05     /* m */

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static int write_event(lcm_eventlog_t *log, const char *channel, int64_t utime, void *data,
                       int len)
{
    lcm_eventlog_event_t ev;
    static int64_t eventnum = 0;
    memset(&ev, 0, sizeof ev);
    ev.eventnum = eventnum++;
    ev.timestamp = utime;
    ev.channellen = (int32_t)strlen(channel);
    ev.channel = (char *)channel;
    ev.datalen = len;
    ev.data = data;
    return lcm_eventlog_write_event(log, &ev);
}

static int joint(const kin_model_t *m, const char *name)
{
    const int j = kin_model_find_joint(m, name);
    if (j < 0) {
        fprintf(stderr, "make_log: no joint %s in the model\n", name);
        exit(2);
    }
    return j;
}

/* The posture's joint values, and the torso frame's height and orientation that put the left
 * sole flat on the ground (z = 0) at the origin's height. */
static int still_pose(const kin_model_t *m, const char *posture, double *q, double *height,
                      double quat[4])
{
    kin_pose_t base, poses[KIN_MAX_BODIES], sole, torso;
    char err[512];
    const int fs = kin_model_find_frame(m, "l_sole"), ft = kin_model_find_frame(m, "torso");
    if (kin_posture_load(m, posture, q, err, sizeof err) != KIN_OK) {
        fprintf(stderr, "make_log: %s\n", err);
        return -1;
    }
    if (fs < 0 || ft < 0) {
        fprintf(stderr, "make_log: the model has no l_sole or torso frame\n");
        return -1;
    }
    memset(&base, 0, sizeof base);
    base.R[0] = base.R[4] = base.R[8] = 1;
    kin_fk(m, &base, q, poses);
    kin_frame_pose(m, poses, fs, &sole);
    kin_frame_pose(m, poses, ft, &torso);
    *height = torso.p[2] - sole.p[2];
    kin_R_to_quat(torso.R, quat);
    return 0;
}

int main(int argc, char **argv)
{
    const char *out = NULL, *urdf = NULL, *without = "", *prefix = ISMPC_CHANNEL_PREFIX_DEFAULT;
    const char *posture = NULL;
    double q0[KIN_MAX_JOINTS] = {0}, torso_height = 0, torso_quat0[4] = {1, 0, 0, 0};
    ismpc_channel_names_t ch;
    char err[512];
    double duration = 3.0;
    int joints = -1, lip = 0, i, k, n_ticks;
    kin_model_t *m = NULL;
    lcm_eventlog_t *log;
    unsigned char buf[8192];
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--urdf") && i + 1 < argc)
            urdf = argv[++i];
        else if (!strcmp(argv[i], "--without") && i + 1 < argc)
            without = argv[++i];
        else if (!strcmp(argv[i], "--prefix") && i + 1 < argc)
            prefix = argv[++i];
        else if (!strcmp(argv[i], "--joints") && i + 1 < argc)
            joints = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--posture") && i + 1 < argc)
            posture = argv[++i];
        else if (!strcmp(argv[i], "--duration") && i + 1 < argc)
            duration = atof(argv[++i]);
        else if (!strcmp(argv[i], "--lip"))
            lip = 1;
        else if (!out && argv[i][0] != '-')
            out = argv[i];
        else {
            fprintf(stderr, "usage: make_log OUT --urdf FILE [--without state|plan] [--prefix P] "
                            "[--joints N] [--duration S] [--posture FILE] [--lip]\n");
            return 2;
        }
    }
    if (!out || !urdf) {
        fprintf(stderr, "make_log: OUT and --urdf are required\n");
        return 2;
    }
    if (kin_model_load(urdf, &m, err, sizeof err) != KIN_OK) {
        fprintf(stderr, "make_log: %s\n", err);
        return 2;
    }
    if (posture && (still_pose(m, posture, q0, &torso_height, torso_quat0) != 0))
        return 2;
    ismpc_channel_names(&ch, prefix);
    log = lcm_eventlog_create(out, "w");
    if (!log) {
        fprintf(stderr, "make_log: %s: cannot create\n", out);
        return 2;
    }
    n_ticks = (int)floor(duration / PERIOD + 0.5) + 1;
    for (k = 0; k < n_ticks; k++) {
        const double t = k * PERIOD, phase = 2 * M_PI * t / (2 * STEP_TIME);
        const int64_t utime = (int64_t)k * (int64_t)(PERIOD * 1e6 + 0.5);
        const int step = (int)(t / STEP_TIME);
        ismpc_robot_state_t s;
        ismpc_plan_t p;
        int len, j;
        memset(&s, 0, sizeof s);
        s.utime = utime;
        s.seq = k;
        s.num_joints = joints >= 0 ? joints : kin_model_num_joints(m);
        s.torso_pos[0] = 0.2 * t;
        if (posture) {
            s.torso_pos[2] = torso_height;
            memcpy(s.torso_quat, torso_quat0, sizeof s.torso_quat);
            memcpy(s.q, q0, sizeof s.q);
        } else {
            s.torso_pos[2] = 0.34 + 0.005 * cos(2 * phase);
            s.torso_quat[0] = 1;
            s.q[joint(m, "l_hip")] = -0.35 + 0.25 * sin(phase);
            s.q[joint(m, "r_hip")] = -0.35 - 0.25 * sin(phase);
            s.q[joint(m, "l_knee")] = 0.7 + 0.3 * fmax(0, -cos(phase));
            s.q[joint(m, "r_knee")] = 0.7 + 0.3 * fmax(0, cos(phase));
            s.q[joint(m, "l_ankle")] = -0.35 - 0.25 * sin(phase);
            s.q[joint(m, "r_ankle")] = -0.35 + 0.25 * sin(phase);
            s.q[joint(m, "l_shoulder")] = -0.4 * sin(phase);
            s.q[joint(m, "r_shoulder")] = 0.4 * sin(phase);
        }
        s.com_pos[0] = 0.2 * t;
        s.com_pos[1] = 0.02 * sin(phase);
        s.com_pos[2] = 0.3;
        if (lip) {
            s.num_joints = 0;
            memset(s.q, 0, sizeof s.q);
            memcpy(s.torso_pos, s.com_pos, sizeof s.torso_pos);
            s.torso_quat[0] = 1;
            s.torso_quat[1] = s.torso_quat[2] = s.torso_quat[3] = 0;
        }
        s.zmp[0] = STEP_LENGTH * step;
        s.zmp[1] = (step % 2 ? -1 : 1) * 0.8 * FOOT_Y;
        s.support = ISMPC_ROBOT_STATE_T_SUPPORT_DOUBLE;
        if (strcmp(without, "state")) {
            len = ismpc_robot_state_t_encode(buf, 0, (int)sizeof buf, &s);
            if (len < 0 || write_event(log, ch.state, utime, buf, len) != 0)
                goto fail;
        }
        memset(&p, 0, sizeof p);
        p.utime = utime;
        p.seq = k;
        p.state_seq = k;
        p.state_utime = utime;
        p.gait_mode = ISMPC_PLAN_T_GAIT_WALKING;
        p.num_steps = 5;
        for (j = 0; j < p.num_steps; j++) {
            const int n = step + j;
            p.step_foot[j] = n % 2 ? ISMPC_PLAN_T_FOOT_RIGHT : ISMPC_PLAN_T_FOOT_LEFT;
            p.step_x[j] = STEP_LENGTH * n;
            p.step_y[j] = n % 2 ? -FOOT_Y : FOOT_Y;
            p.step_theta[j] = 0;
            p.step_t_land[j] = STEP_TIME * n;
        }
        p.com_pos[0] = s.com_pos[0];
        p.com_pos[2] = 0.3;
        p.feasibility_margin = NAN;
        if (strcmp(without, "plan")) {
            len = ismpc_plan_t_encode(buf, 0, (int)sizeof buf, &p);
            if (len < 0 || write_event(log, ch.plan, utime, buf, len) != 0)
                goto fail;
        }
    }
    lcm_eventlog_destroy(log);
    kin_model_free(m);
    return 0;
fail:
    fprintf(stderr, "make_log: %s: cannot write\n", out);
    lcm_eventlog_destroy(log);
    kin_model_free(m);
    return 2;
}
