/*
 * The ODE plant's set-up (see plant_ode.cpp for the plant itself): options, model and posture
 * files, the world, the robot built standing at the start, and the contact parameters.
 *
 * Contacts: each robot geom against the ground plane, 4 points at most (a box sole's corners),
 * mu = 0.7 with the friction pyramid (dContactApprox1), the normal a spring-damper through soft
 * ERP/CFM: ERP = h kp / (h kp + kd), CFM = 1 / (h kp + kd) per point, with kp set so that the
 * robot's weight on one sole (4 points) sinks it by 0.5 mm (kp = m g / (4 * 0.5 mm): 1.9e5 N/m
 * per point for the 38 kg HRP-4, 2.6e4 N/m for the 5.3 kg NAO) and kd critically damping that
 * vertical mode (kd = 2 sqrt(4 kp m) / 4 = sqrt(kp m): 2.7e3 and 3.7e2 N s/m). At h = 1 ms:
 * ERP = 0.065 for both robots (it depends on h only), CFM = 3.5e-4 (HRP-4) and 2.5e-3 (NAO)
 * m/N/s. The sole's roll stiffness on its corners, about 4 kp (w / 2)^2, is then more than ten
 * times the gravity torque m g h_c that tips the robot over it, and the contact's own frequency
 * sqrt(4 kp / m) = 140 rad/s keeps h omega = 0.14. Not stiffer: the light NAO's soles would
 * then slip in yaw at touchdown (models/README.md, Notes). No surface layer (the
 * spring is the model), no bounce. The robot starts with its double-support static sink
 * (0.25 mm) already in, so that it is at rest at t = 0.
 */
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "ode_plant.h"

namespace {

const double MU = 0.7;
const double SOLE_SINK = 0.5e-3;    // m, static sink of one sole under the robot's weight
const double DCM_FEEDBACK_MAX_OFFSET = 0.05; // m, bound of the DCM feedback's CoM offset (safety)
const double COM_INT_MAX = 0.05;             // m, bound of the CoM integrator per axis (safety)
const double FOOT_FORCE_MAX_OFFSET = 10.0 * SOLE_SINK; // m, bound of the soles' height offset:
                                                       // ten times what moves the whole weight
const double DAMPING_RATIO = 1.0;   // of the vertical contact mode in single support

} // namespace

void ode_plant_say(char *err, size_t errlen, const char *fmt, ...)
{
    if (!err || !errlen)
        return;
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}

void ode_plant_destroy_world(OdePlant *p)
{
    ode_contacts_free(&p->contacts);
    ode_robot_free(&p->robot);
    if (p->ground)
        dGeomDestroy(p->ground);
    p->ground = nullptr;
    if (p->world)
        dWorldDestroy(p->world);
    p->world = nullptr;
    if (p->kc)
        kinctl_destroy(p->kc);
    p->kc = nullptr;
}

// The measured quantities of the standing start (before any physics step).
static void static_measures(OdePlant *p)
{
    double com[3], vel[3];
    ode_robot_com(&p->robot, com, vel);
    p->zmp[0] = com[0];
    p->zmp[1] = com[1];
    p->zmp[2] = 0.0;
    for (int s = 0; s < 2; s++) {
        p->foot_force[s][0] = p->foot_force[s][1] = 0.0;
        p->foot_force[s][2] = 0.5 * p->weight;
        p->contact[s] = 1;
    }
    p->support = ISMPC_ROBOT_STATE_T_SUPPORT_DOUBLE;
}

// Build the world, the controller standing at the start and the robot in that posture: create()
// and reset() alike, so that both start from the same bits.
ismpc_status ode_plant_build_world(OdePlant *p, char *err, size_t errlen)
{
    const ismpc_gait_start_t *st = &p->opt.start;
    char why[512];
    ode_plant_destroy_world(p);
    dRandSetSeed(0);

    if (kinctl_create(&p->kc_cfg, &p->kc, why, sizeof why) != KIN_OK) {
        ode_plant_say(err, errlen, "ode plant: kinematic controller: %s", why);
        return ISMPC_ERR_PARAM;
    }
    const double foot_pos[2][3] = {{st->left[0], st->left[1], 0.0}, {st->right[0], st->right[1], 0.0}};
    const double foot_yaw[2] = {st->left[2], st->right[2]};
    const double com[3] = {st->com[0], st->com[1], p->opt.params.h_c};
    const double torso_yaw = st->right[2] + 0.5 * ismpc_angle_diff(st->left[2], st->right[2]);
    kinctl_report_t rep;
    std::memset(&rep, 0, sizeof rep);
    if (kinctl_stand(p->kc, foot_pos, foot_yaw, com, torso_yaw, &rep) != KIN_OK) {
        ode_plant_say(err, errlen, "ode plant: %s cannot stand with its CoM at (%g, %g, %g) m (h_c) on feet "
                         "at (%g, %g) and (%g, %g) m: CoM error %.4f m, feet %.4f / %.4f m "
                         "(wrong h_c for this model? see models/<robot>/gait.conf)",
            kin_model_name(p->model), com[0], com[1], com[2], foot_pos[0][0], foot_pos[0][1],
            foot_pos[1][0], foot_pos[1][1], rep.com_error, rep.foot_error[0], rep.foot_error[1]);
        return ISMPC_ERR_PARAM;
    }
    p->last_report = rep;
    kin_pose_t base, poses[KIN_MAX_BODIES], sole[2], torso;
    double q[KIN_MAX_JOINTS];
    kinctl_get_config(p->kc, &base, q);
    kin_fk(p->model, &base, q, poses);
    kin_frame_pose(p->model, poses, p->frame_sole[0], &sole[0]);
    kin_frame_pose(p->model, poses, p->frame_sole[1], &sole[1]);
    kin_frame_pose(p->model, poses, p->frame_torso, &torso);
    // soles on the ground (whatever small error the stand solve left), sunk by the static
    // double-support load: half a single-support sink
    const double lift[3] = {0.0, 0.0, -0.5 * (sole[0].p[2] + sole[1].p[2]) - 0.5 * SOLE_SINK};
    p->torso_stand_height = torso.p[2] + lift[2];

    p->world = dWorldCreate();
    p->ground = dCreatePlane(nullptr, 0.0, 0.0, 1.0, 0.0);
    if (!p->world || !p->ground) {
        ode_plant_say(err, errlen, "ode plant: cannot create the ODE world");
        return ISMPC_ERR_MEMORY;
    }
    dWorldSetGravity(p->world, 0.0, 0.0, -p->opt.params.g);
    dWorldSetContactSurfaceLayer(p->world, 0.0);
    dWorldSetAutoDisableFlag(p->world, 0);
    dWorldSetQuickStepNumIterations(p->world, p->opt.quick_iterations);
    if (ode_robot_build(&p->robot, p->world, p->model, &base, q, lift, why, sizeof why) != 0) {
        ode_plant_say(err, errlen, "ode plant: model %s: %s", p->model_path, why);
        return ISMPC_ERR_PARAM;
    }
    if (ode_contacts_init(&p->contacts, p->foot_body) != 0) {
        ode_plant_say(err, errlen, "ode plant: cannot create the contact joint group");
        return ISMPC_ERR_MEMORY;
    }
    ode_targets_hold(&p->targets, p->robot.num_joints, p->opt.period, 1.0 / p->substeps, q);
    p->tick = 0;
    stabilizer_reset(&p->stab);
    p->n_push = 0;
    p->pushed_last_step = 0;
    p->fallen = 0;
    p->why[0] = '\0';
    static_measures(p);
    return ISMPC_OK;
}

static int find_frame(OdePlant *p, const char *name, char *err, size_t errlen)
{
    const int f = kin_model_find_frame(p->model, name);
    if (f < 0)
        ode_plant_say(err, errlen, "ode plant: model %s has no frame (link) '%s'", p->model_path, name);
    return f;
}

// Contact stiffness and damping per point from the robot's mass (see the top of the file).
static void contact_surface(OdePlant *p)
{
    const double kp = p->weight / (4.0 * SOLE_SINK);
    const double kd = 2.0 * DAMPING_RATIO * std::sqrt(4.0 * kp * p->mass) / 4.0;
    p->surface.mu = MU;
    p->surface.erp = p->h * kp / (p->h * kp + kd);
    p->surface.cfm = 1.0 / (p->h * kp + kd);
    // the stabilizer (stabilizer.h) on the same contact: the foot force difference control's sole
    // stiffness is the weight over its sink; a sole's ZMP region is the gait generator's ZMP box
    stabilizer_config_t *sc = &p->stab_cfg;
    sc->period = p->opt.period;
    sc->omega = std::sqrt(p->opt.params.g / p->opt.params.h_c);
    sc->com_int_gain = p->opt.com_int_gain;
    sc->com_int_dcm = p->opt.com_int_dcm;
    sc->com_int_max = COM_INT_MAX;
    sc->force.period = p->opt.period;
    sc->force.time_constant = p->opt.foot_force_tc;
    sc->force.stiffness = p->weight / SOLE_SINK;
    sc->force.max_offset = FOOT_FORCE_MAX_OFFSET;
    sc->force.zmp_half[0] = 0.5 * p->opt.params.d_zx;
    sc->force.zmp_half[1] = 0.5 * p->opt.params.d_zy;
    // the DCM feedback's offset is bounded like the CoM integrator's
    sc->dcm.period = p->opt.period;
    sc->dcm.omega = sc->omega;
    sc->dcm.gain = p->opt.dcm_fb_gain;
    sc->dcm.max_shift = p->opt.dcm_fb_max;
    sc->dcm.max_offset = DCM_FEEDBACK_MAX_OFFSET;
    sc->dcm.filter_tc = p->opt.dcm_fb_filter;
}

ismpc_status ode_plant_check_options(const simd_plant_options_t *opt, char *err, size_t errlen)
{
    if (!(opt->period > 0.0) || !std::isfinite(opt->period)) {
        ode_plant_say(err, errlen, "ode plant: control period %g s: must be > 0", opt->period);
        return ISMPC_ERR_PARAM;
    }
    if (!(opt->dt > 0.0) || !(opt->dt <= opt->period * (1.0 + 1e-12))) {
        ode_plant_say(err, errlen, "ode plant: physics step %g s (--dt): must be in (0, period = %g s]",
            opt->dt, opt->period);
        return ISMPC_ERR_PARAM;
    }
    if (opt->stepper != SIMD_STEPPER_WORLD && opt->stepper != SIMD_STEPPER_QUICK) {
        ode_plant_say(err, errlen, "ode plant: unknown stepper %d", opt->stepper);
        return ISMPC_ERR_PARAM;
    }
    if (opt->quick_iterations < 1) {
        ode_plant_say(err, errlen, "ode plant: %d QuickStep iterations (--quick-iterations): must be >= 1",
            opt->quick_iterations);
        return ISMPC_ERR_PARAM;
    }
    if (!(opt->com_int_gain >= 0.0 && opt->com_int_gain <= 1.0)) {
        ode_plant_say(err, errlen, "ode plant: CoM integrator gain %g (stabilizer.conf com_integrator): must be in [0, 1]",
            opt->com_int_gain);
        return ISMPC_ERR_PARAM;
    }
    if (!(opt->com_int_dcm >= 0.0 && opt->com_int_dcm <= 1.0)) {
        ode_plant_say(err, errlen, "ode plant: CoM integrator DCM share %g (stabilizer.conf com_integrator_dcm): must be in [0, 1]",
            opt->com_int_dcm);
        return ISMPC_ERR_PARAM;
    }
    if (!(opt->foot_force_tc >= 0.0) || !std::isfinite(opt->foot_force_tc)) {
        ode_plant_say(err, errlen, "ode plant: foot force control time constant %g s (stabilizer.conf foot_force_tc): "
            "must be >= 0", opt->foot_force_tc);
        return ISMPC_ERR_PARAM;
    }
    if (!(opt->dcm_fb_gain == 0.0 || (opt->dcm_fb_gain > 1.0 && std::isfinite(opt->dcm_fb_gain)))) {
        ode_plant_say(err, errlen, "ode plant: DCM feedback gain %g (stabilizer.conf dcm_feedback): must be 0 (off) or > 1",
            opt->dcm_fb_gain);
        return ISMPC_ERR_PARAM;
    }
    if (opt->dcm_fb_gain > 0.0 && (!(opt->dcm_fb_max > 0.0) || !std::isfinite(opt->dcm_fb_max))) {
        ode_plant_say(err, errlen, "ode plant: DCM feedback bound %g m (stabilizer.conf dcm_feedback_max): must be > 0",
            opt->dcm_fb_max);
        return ISMPC_ERR_PARAM;
    }
    if (opt->dcm_fb_gain > 0.0 && (!(opt->dcm_fb_filter >= 0.0) || !std::isfinite(opt->dcm_fb_filter))) {
        ode_plant_say(err, errlen, "ode plant: DCM feedback filter %g s (stabilizer.conf dcm_feedback_filter): must be >= 0",
            opt->dcm_fb_filter);
        return ISMPC_ERR_PARAM;
    }
    if (!(opt->servo_gain > 0.0) || !std::isfinite(opt->servo_gain)) {
        ode_plant_say(err, errlen, "ode plant: servo gain %g 1/s (stabilizer.conf servo_gain): must be > 0", opt->servo_gain);
        return ISMPC_ERR_PARAM;
    }
    if (!(opt->params.h_c > 0.0) || !(opt->params.g > 0.0) || !std::isfinite(opt->params.h_c) ||
        !std::isfinite(opt->params.g)) {
        ode_plant_say(err, errlen, "ode plant: h_c = %g m, g = %g m/s^2: both must be > 0", opt->params.h_c,
            opt->params.g);
        return ISMPC_ERR_PARAM;
    }
    if (!ode_plant_finite(opt->start.left, 3) || !ode_plant_finite(opt->start.right, 3) ||
        !ode_plant_finite(opt->start.com, 2)) {
        ode_plant_say(err, errlen, "ode plant: start pose has NaN/inf");
        return ISMPC_ERR_PARAM;
    }
    return ISMPC_OK;
}

// Paths, model, frames, controller settings: everything create() sets once.
ismpc_status ode_plant_load(OdePlant *p, char *err, size_t errlen)
{
    const char *robot = p->opt.params.robot;
    char why[512], file[128];
    const char *path = p->opt.model_path;
    std::snprintf(file, sizeof file, "%s.urdf", robot);
    if (!path && !(path = simd_plant_model_file(robot, file, p->model_path, sizeof p->model_path))) {
        ode_plant_say(err, errlen, "ode plant: model path too long");
        return ISMPC_ERR_PARAM;
    }
    if (path != p->model_path)
        std::snprintf(p->model_path, sizeof p->model_path, "%s", path);
    path = p->opt.posture_path;
    if (!path && !(path = simd_plant_model_file(robot, "posture.conf", p->posture_path,
                                                sizeof p->posture_path))) {
        ode_plant_say(err, errlen, "ode plant: posture path too long");
        return ISMPC_ERR_PARAM;
    }
    if (path != p->posture_path)
        std::snprintf(p->posture_path, sizeof p->posture_path, "%s", path);
    p->opt.model_path = p->model_path;
    p->opt.posture_path = p->posture_path;

    kin_status ks = kin_model_load(p->model_path, &p->model, why, sizeof why);
    if (ks != KIN_OK) {
        ode_plant_say(err, errlen, "ode plant: model (--model): %s", why);
        return ks == KIN_ERR_MEMORY ? ISMPC_ERR_MEMORY : ISMPC_ERR_PARAM;
    }
    kinctl_default_config(&p->kc_cfg);
    p->kc_cfg.model = p->model;
    p->kc_cfg.lsole_frame = "l_sole";
    p->kc_cfg.rsole_frame = "r_sole";
    p->kc_cfg.torso_frame = "torso";
    p->kc_cfg.period = p->opt.period;
    if (kin_posture_load(p->model, p->posture_path, p->kc_cfg.posture, why, sizeof why) != KIN_OK) {
        ode_plant_say(err, errlen, "ode plant: posture (--posture): %s", why);
        return ISMPC_ERR_PARAM;
    }
    if ((p->frame_sole[0] = find_frame(p, "l_sole", err, errlen)) < 0 ||
        (p->frame_sole[1] = find_frame(p, "r_sole", err, errlen)) < 0 ||
        (p->frame_torso = find_frame(p, "torso", err, errlen)) < 0)
        return ISMPC_ERR_PARAM;
    for (int s = 0; s < 2; s++)
        p->foot_body[s] = kin_model_frame(p->model, p->frame_sole[s])->body;
    p->torso_body = kin_model_frame(p->model, p->frame_torso)->body;
    if (p->foot_body[0] == p->foot_body[1]) {
        ode_plant_say(err, errlen, "ode plant: model %s: l_sole and r_sole are on the same body", p->model_path);
        return ISMPC_ERR_PARAM;
    }
    p->mass = kin_model_total_mass(p->model);
    p->weight = p->mass * p->opt.params.g;
    p->substeps = (int)std::ceil(p->opt.period / p->opt.dt - 1e-9);
    if (p->substeps < 1)
        p->substeps = 1;
    p->h = p->opt.period / p->substeps;
    contact_surface(p);
    // the controllers' settings as derived from the options and the model
    if (stabilizer_check(&p->stab_cfg) != 0) {
        ode_plant_say(err, errlen, "ode plant: stabilizer: setting %d of stabilizer.h out of range "
            "(model mass %g kg, period %g s, h_c %g m)", -stabilizer_check(&p->stab_cfg), p->mass,
            p->opt.period, p->opt.params.h_c);
        return ISMPC_ERR_PARAM;
    }
    return ISMPC_OK;
}

