/*
 * The ODE plant: the robot's URDF model (kin_model) as ODE rigid bodies on a ground plane,
 * joint position servos driven by the kinematic controller (kinctl) from the gait generator's
 * plan, the state measured from the simulated robot.
 *
 * Per control period T (one step()): n = ceil(T / dt) physics steps of h = T / n. The plan
 * answering state k gives, through one kinctl_step(), the joint targets q_des(t_{k+1}); the servo
 * targets follow a cubic from the end of the last period (position and velocity) to q_des
 * (ode_targets.h says why not a straight line). Without a fresh plan the targets hold still;
 * before the first one they are the standing posture (the world, the robot standing and the
 * contact parameters: ode_setup.cpp).
 *
 * Servos: ODE velocity motors, every physics step dParamVel = clamp(qd_ff + Kp (q_target - q),
 * +-velocity limit), dParamFMax = the URDF effort limit, q_target the target at the start of the
 * step and qd_ff its mean velocity over the step. The velocity motor is implicit (a constraint
 * ODE solves with the contacts), so a stiff servo costs no stability; Kp only sets how fast a
 * tracking error decays, by (1 - h Kp) per step: Kp = 200/s (servo_gain), a 5 ms time
 * constant, 0.2 of the deadbeat 1/h at h = 1 ms, well below the 2/h where the discrete loop
 * would go unstable. NAO's RHipYawPitch mimics
 * LHipYawPitch (one motor on the real robot): kinctl outputs the same target for both hinges,
 * and each hinge servos to it.
 *
 * Measured: the ZMP is sum p_i f_z,i / sum f_z,i over every contact point and every physics step
 * of the period (the period's average, force-weighted: the step-to-step ripple of a stiff contact
 * averages out, and it is the ZMP that acted over the period the state closes), the force on each
 * sole the period's mean, a sole in contact when its mean normal force exceeds 2 % of the
 * robot's weight, the support phase from the two contacts. At t = 0 (no step yet) the standing
 * start's static values: ZMP under the CoM, the weight shared equally. CoM and its velocity are
 * the mass-weighted sums over the ODE bodies at the end of the period.
 *
 * The references kinctl solves for are the plan's, through the robot-side stabilizer
 * (daemons/robotctl/stabilizer.h: DCM feedback, CoM integrator, foot force difference control) fed
 * with the measured CoM and the soles' contacts and forces, its gains from the robot's
 * configuration (models/<robot>/stabilizer.conf; models/README.md says why each has its value).
 *
 * A fall: a link other than the soles touches the ground, the torso frame drops below 50 % of
 * its standing height, or tilts more than 45 degrees from upright, or the state goes non-finite.
 *
 * Determinism: reset() rebuilds the ODE world from the model in the same order as create()
 * (dRandSetSeed(0) first: QuickStep reorders constraints randomly), so runs after a reset repeat
 * bit for bit; nothing in the physics depends on the wall clock (the step timer only measures).
 *
 * Allocation: step(), read_state() and apply_plan() allocate nothing of their own; ODE's
 * dWorldStep/dWorldQuickStep work in an arena the world keeps between steps (it grows when a step
 * needs more, i.e. on the first steps with the most contacts), and contact joints come from the
 * joint group's arena, emptied, not freed, every step.
 *
 * ODE is initialised once per process (dInitODE2, reference counted over the plants alive) and
 * closed with the last one; its message handler is replaced so that nothing prints (messages are
 * counted in simd_plant_physics_t.solver_messages).
 */
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <new>

#include <ode/ode.h>

#include "ismpc_clock.h"
#include "kin_model.h"
#include "kinctl.h"
#include "ode_plant.h"

namespace {

const double CONTACT_FRACTION = 0.02; // of the weight: a sole's contact threshold
const double FALL_HEIGHT_FRACTION = 0.5;
const double FALL_TILT = M_PI / 4.0;
const double TIME_EPS = 1e-9;

int ode_users = 0;            // plants alive: dInitODE2 with the first, dCloseODE after the last
long long ode_messages = 0;   // ODE's messages, counted instead of printed

void count_message(int, const char *, va_list)
{
    ode_messages++;
}

double now_s(const OdePlant *p)
{
    return (double)p->tick * p->opt.period;
}

void timer_add(OdePlant *p, double us)
{
    int bin = (int)us;
    if (bin < 0)
        bin = 0;
    if (bin >= ODE_PLANT_TIMER_BINS)
        bin = ODE_PLANT_TIMER_BINS - 1;
    p->timer_bins[bin]++;
    p->steps++;
    if (us > p->step_max_us)
        p->step_max_us = us;
}

double timer_quantile(const OdePlant *p, double f)
{
    const long long rank = (long long)std::ceil(f * (double)p->steps);
    long long seen = 0;
    for (int b = 0; b < ODE_PLANT_TIMER_BINS; b++) {
        seen += p->timer_bins[b];
        if (seen >= rank && seen > 0)
            return b + 0.5;
    }
    return 0.0;
}

void ode_destroy(void *self);

ismpc_status ode_create(const simd_plant_options_t *opt, void **out, char *err, size_t errlen)
{
    if (!opt || !out) {
        ode_plant_say(err, errlen, "ode plant: NULL options");
        return ISMPC_ERR_ARG;
    }
    ismpc_status st = ode_plant_check_options(opt, err, errlen);
    if (st != ISMPC_OK)
        return st;
    OdePlant *p = new (std::nothrow) OdePlant();
    if (!p) {
        ode_plant_say(err, errlen, "ode plant: out of memory");
        return ISMPC_ERR_MEMORY;
    }
    p->opt = *opt;
    if (ode_users++ == 0) {
        dSetMessageHandler(count_message);
        if (!dInitODE2(0)) {
            ode_users--;
            delete p;
            ode_plant_say(err, errlen, "ode plant: dInitODE2 failed");
            return ISMPC_ERR_MEMORY;
        }
    }
    if ((st = ode_plant_load(p, err, errlen)) != ISMPC_OK || (st = ode_plant_build_world(p, err, errlen)) != ISMPC_OK) {
        ode_destroy(p);
        return st;
    }
    *out = p;
    return ISMPC_OK;
}

void ode_destroy(void *self)
{
    OdePlant *p = static_cast<OdePlant *>(self);
    if (!p)
        return;
    ode_plant_destroy_world(p);
    kin_model_free(p->model);
    delete p;
    if (--ode_users == 0)
        dCloseODE();
}

ismpc_status ode_reset(void *self)
{
    OdePlant *p = static_cast<OdePlant *>(self);
    if (!p)
        return ISMPC_ERR_ARG;
    return ode_plant_build_world(p, nullptr, 0);
}

ismpc_status ode_apply_plan(void *self, const ismpc_plan_t *plan)
{
    OdePlant *p = static_cast<OdePlant *>(self);
    if (!p || !plan)
        return ISMPC_ERR_ARG;
    if (!ode_plant_finite(plan->com_pos, 3) || !ode_plant_finite(plan->com_vel, 3) ||
        !ode_plant_finite(plan->lfoot_pos, 3) || !ode_plant_finite(plan->rfoot_pos, 3) ||
        !ode_plant_finite(plan->lfoot_vel, 3) || !ode_plant_finite(plan->rfoot_vel, 3) ||
        !std::isfinite(plan->lfoot_yaw) || !std::isfinite(plan->rfoot_yaw) ||
        !std::isfinite(plan->lfoot_yaw_rate) || !std::isfinite(plan->rfoot_yaw_rate) ||
        !std::isfinite(plan->torso_yaw))
        return ISMPC_ERR_NUMERIC;
    kinctl_ref_t ref;
    switch (plan->support) {
    case ISMPC_ROBOT_STATE_T_SUPPORT_NONE:
    case ISMPC_ROBOT_STATE_T_SUPPORT_DOUBLE: ref.support = KINCTL_SUPPORT_DOUBLE; break;
    case ISMPC_ROBOT_STATE_T_SUPPORT_LEFT: ref.support = KINCTL_SUPPORT_LEFT; break;
    case ISMPC_ROBOT_STATE_T_SUPPORT_RIGHT: ref.support = KINCTL_SUPPORT_RIGHT; break;
    default: return ISMPC_ERR_ARG;
    }
    for (int a = 0; a < 3; a++) {
        ref.com[a] = plan->com_pos[a];
        ref.com_vel[a] = plan->com_vel[a];
        ref.foot_pos[0][a] = plan->lfoot_pos[a];
        ref.foot_pos[1][a] = plan->rfoot_pos[a];
        ref.foot_vel[0][a] = plan->lfoot_vel[a];
        ref.foot_vel[1][a] = plan->rfoot_vel[a];
    }
    ref.foot_yaw[0] = plan->lfoot_yaw;
    ref.foot_yaw[1] = plan->rfoot_yaw;
    // the stabilizer (stabilizer.h) on the measured CoM and the soles' contacts and forces
    stabilizer_plan_t sp;
    stabilizer_measured_t sm;
    const int next = plan->num_steps > 1 ? plan->step_foot[1] : ISMPC_PLAN_T_FOOT_NONE;
    for (int a = 0; a < 3; a++) {
        sp.com[a] = plan->com_pos[a];
        sp.com_vel[a] = plan->com_vel[a];
        sm.com[a] = sm.com_vel[a] = 0.0;
    }
    sp.zmp[0] = plan->zmp[0];
    sp.zmp[1] = plan->zmp[1];
    sp.standing = plan->gait_mode == ISMPC_PLAN_T_GAIT_STANDING;
    sp.next_foot = next == ISMPC_PLAN_T_FOOT_LEFT ? 0 : next == ISMPC_PLAN_T_FOOT_RIGHT ? 1 : -1;
    if (p->stab_cfg.dcm.gain > 0.0 || p->stab_cfg.com_int_gain > 0.0)
        ode_robot_com(&p->robot, sm.com, sm.com_vel);
    for (int k = 0; k < 2; k++) {
        sm.contact[k] = p->contact[k];
        sm.force_z[k] = p->foot_force[k][2];
    }
    stabilizer_update(&p->stab, &p->stab_cfg, &sp, &sm, &ref);
    ref.foot_yaw_rate[0] = plan->lfoot_yaw_rate;
    ref.foot_yaw_rate[1] = plan->rfoot_yaw_rate;
    ref.torso_yaw = plan->torso_yaw;
    double q_des[KIN_MAX_JOINTS];
    if (kinctl_step(p->kc, &ref, q_des, nullptr, &p->last_report) != KIN_OK)
        return ISMPC_ERR_NUMERIC;
    ode_targets_set(&p->targets, q_des);
    return ISMPC_OK;
}

void mark_fallen(OdePlant *p, double t, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
void mark_fallen(OdePlant *p, double t, const char *fmt, ...)
{
    char what[192];
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    p->fallen = 1;
    std::snprintf(p->why, sizeof p->why, "%s at t = %.3f s", what, t);
}

// The period's measurements, and the torso checks of a fall.
void measure(OdePlant *p)
{
    double fz;
    ode_contacts_period(&p->contacts, p->zmp, p->foot_force, &fz);
    for (int s = 0; s < 2; s++)
        p->contact[s] = p->foot_force[s][2] > CONTACT_FRACTION * p->weight;
    p->support = p->contact[0] && p->contact[1] ? ISMPC_ROBOT_STATE_T_SUPPORT_DOUBLE
                 : p->contact[0]                ? ISMPC_ROBOT_STATE_T_SUPPORT_LEFT
                 : p->contact[1]                ? ISMPC_ROBOT_STATE_T_SUPPORT_RIGHT
                                                : ISMPC_ROBOT_STATE_T_SUPPORT_NONE;
    ode_robot_read_joints(&p->robot);
}

void check_torso(OdePlant *p, double t)
{
    kin_pose_t link;
    ode_robot_link_pose(&p->robot, p->torso_body, &link);
    const kin_frame_t *f = kin_model_frame(p->model, p->frame_torso);
    double z = link.p[2], Rzz = 0.0;
    for (int j = 0; j < 3; j++) {
        z += link.R[6 + j] * f->pos[j];
        Rzz += link.R[6 + j] * f->R[3 * j + 2]; // world z of the torso frame's z axis
    }
    const double tilt = std::acos(Rzz > 1.0 ? 1.0 : Rzz < -1.0 ? -1.0 : Rzz);
    if (z < FALL_HEIGHT_FRACTION * p->torso_stand_height)
        mark_fallen(p, t, "torso at %.3f m, below %.0f %% of its standing height %.3f m", z,
                    100.0 * FALL_HEIGHT_FRACTION, p->torso_stand_height);
    else if (tilt > FALL_TILT)
        mark_fallen(p, t, "torso tilted %.1f deg from upright (> %.0f deg)", tilt * 180.0 / M_PI,
                    FALL_TILT * 180.0 / M_PI);
}

ismpc_status ode_step(void *self)
{
    OdePlant *p = static_cast<OdePlant *>(self);
    if (!p)
        return ISMPC_ERR_ARG;
    if (p->fallen)
        return ISMPC_OK;
    const int n = p->substeps, nj = p->robot.num_joints;
    const double t0 = now_s(p);
    ode_contacts_begin_period(&p->contacts);
    ode_targets_begin(&p->targets);
    p->pushed_last_step = 0;
    ode_targets_at(&p->targets, 0.0, p->q_next);
    for (int k = 0; k < n; k++) {
        const double t_mid = t0 + (k + 0.5) * p->h;
        // servo on the target now, feed-forward its mean velocity over the step
        for (int i = 0; i < nj; i++)
            p->q_now[i] = p->q_next[i];
        ode_targets_at(&p->targets, (double)(k + 1) / n, p->q_next);
        for (int i = 0; i < nj; i++)
            p->qd_ff[i] = (p->q_next[i] - p->q_now[i]) / p->h;
        ode_robot_read_joints(&p->robot);
        ode_robot_servo(&p->robot, p->q_now, p->qd_ff, p->opt.servo_gain);
        for (int j = 0; j < p->n_push; j++) {
            const Push *u = &p->push[j];
            if (u->t_start <= t_mid && t_mid < u->t_end) {
                dBodyAddForce(p->robot.body[u->body], u->force[0], u->force[1], u->force[2]);
                p->pushed_last_step = 1;
            }
        }
        ode_contacts_collide(&p->contacts, &p->robot, p->ground, &p->surface);
        const double w0 = ismpc_clock_mono_us();
        const int ok = p->opt.stepper == SIMD_STEPPER_QUICK ? dWorldQuickStep(p->world, p->h)
                                                             : dWorldStep(p->world, p->h);
        timer_add(p, ismpc_clock_mono_us() - w0);
        ode_contacts_collect(&p->contacts);
        if (!ok) {
            mark_fallen(p, t0 + (k + 1) * p->h, "the ODE step failed (out of memory)");
            return ISMPC_ERR_MEMORY;
        }
        if (!ode_robot_finite(&p->robot)) {
            mark_fallen(p, t0 + (k + 1) * p->h, "non-finite body state");
            return ISMPC_OK;
        }
        if (p->contacts.other_body >= 0) {
            mark_fallen(p, t0 + (k + 1) * p->h, "link %s touched the ground",
                        kin_model_body(p->model, p->contacts.other_body)->name);
            measure(p);
            return ISMPC_OK;
        }
    }
    ode_targets_end(&p->targets);
    p->tick++;
    measure(p);
    check_torso(p, now_s(p));
    const double t = now_s(p);
    int m = 0;
    for (int j = 0; j < p->n_push; j++) // finished pushes free their slots
        if (p->push[j].t_end > t + TIME_EPS)
            p->push[m++] = p->push[j];
    p->n_push = m;
    return ISMPC_OK;
}

ismpc_status ode_push(void *self, const char *body, const double force[3], double start,
                      double duration)
{
    OdePlant *p = static_cast<OdePlant *>(self);
    if (!p || !force)
        return ISMPC_ERR_ARG;
    if (!ode_plant_finite(force, 3) || !std::isfinite(start) || !std::isfinite(duration))
        return ISMPC_ERR_NUMERIC;
    if (!(duration > 0.0))
        return ISMPC_ERR_ARG;
    int b = p->torso_body;
    if (body && body[0] != '\0' && std::strcmp(body, "com") != 0) {
        const int f = kin_model_find_frame(p->model, body);
        b = f >= 0 ? kin_model_frame(p->model, f)->body : kin_model_find_body(p->model, body);
        if (b < 0)
            return ISMPC_ERR_ARG;
    }
    if (p->n_push >= SIMD_PLANT_MAX_PUSHES)
        return ISMPC_ERR_DIMS;
    const double t = now_s(p);
    Push *u = &p->push[p->n_push++];
    u->t_start = start > t ? start : t;
    u->t_end = u->t_start + duration;
    for (int a = 0; a < 3; a++)
        u->force[a] = force[a];
    u->body = b;
    return ISMPC_OK;
}

void frame_state(const OdePlant *p, const kin_pose_t *poses, int frame, double pos[3],
                 double quat[4])
{
    kin_pose_t f;
    kin_frame_pose(p->model, poses, frame, &f);
    for (int a = 0; a < 3; a++)
        pos[a] = f.p[a];
    kin_R_to_quat(f.R, quat);
}

void ode_read_state(const void *self, ismpc_robot_state_t *s)
{
    const OdePlant *p = static_cast<const OdePlant *>(self);
    const double t = now_s(p);
    kin_pose_t poses[KIN_MAX_BODIES];
    std::memset(s, 0, sizeof *s);
    ode_robot_com(&p->robot, s->com_pos, s->com_vel);
    for (int a = 0; a < 3; a++)
        s->zmp[a] = p->zmp[a];
    ode_robot_link_poses(&p->robot, poses);
    frame_state(p, poses, p->frame_sole[0], s->lfoot_pos, s->lfoot_quat);
    frame_state(p, poses, p->frame_sole[1], s->rfoot_pos, s->rfoot_quat);
    frame_state(p, poses, p->frame_torso, s->torso_pos, s->torso_quat);
    for (int f = 0; f < 2; f++) {
        s->contact[f] = p->contact[f];
        for (int a = 0; a < 3; a++)
            s->foot_force[f][a] = p->foot_force[f][a];
    }
    s->support = (int8_t)p->support;
    s->num_joints = p->robot.num_joints;
    for (int i = 0; i < p->robot.num_joints; i++) {
        s->q[i] = p->robot.q[i];
        s->qd[i] = p->robot.qd[i];
    }
    int pushed_now = 0;
    for (int j = 0; j < p->n_push; j++)
        if (p->push[j].t_start <= t + TIME_EPS && p->push[j].t_end > t + TIME_EPS)
            pushed_now = 1;
    s->flags = 0;
    if (p->fallen)
        s->flags |= ISMPC_ROBOT_STATE_T_FLAG_FALLEN;
    if (p->pushed_last_step || pushed_now)
        s->flags |= ISMPC_ROBOT_STATE_T_FLAG_PUSHED;
}

int ode_fallen(const void *self, char *why, size_t whylen)
{
    const OdePlant *p = static_cast<const OdePlant *>(self);
    if (!p->fallen)
        return 0;
    ode_plant_say(why, whylen, "%s", p->why);
    return 1;
}

} // namespace

extern "C" {

void simd_plant_ode_physics(const void *plant, simd_plant_physics_t *out)
{
    const OdePlant *p = static_cast<const OdePlant *>(plant);
    out->steps = p->steps;
    out->step_p50_us = timer_quantile(p, 0.5);
    out->step_p99_us = timer_quantile(p, 0.99);
    out->step_max_us = p->step_max_us;
    out->solver_messages = ode_messages;
}

const simd_plant_ops_t simd_plant_ode = {
    "ode",
    "URDF robot in ODE, joint servos on the kinematic controller's targets, ZMP from contact forces",
    ode_create,
    ode_destroy,
    ode_reset,
    ode_apply_plan,
    ode_step,
    ode_push,
    ode_read_state,
    ode_fallen,
};

} // extern "C"
