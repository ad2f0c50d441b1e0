/**
 * @file ode_plant.h
 * @brief The ODE plant's instance, shared by its two halves: plant_ode.cpp (the simd_plant_ops_t
 *        functions: plans, steps, state, falls) and ode_setup.cpp (options, model, the world and
 *        the robot standing in it). C++, private to simd.
 */
#ifndef ODE_PLANT_H
#define ODE_PLANT_H

#include <cmath>
#include <cstddef>

#include <ode/ode.h>

#include "stabilizer.h"
#include "kin_model.h"
#include "kinctl.h"
#include "ode_contact.h"
#include "ode_robot.h"
#include "ode_targets.h"
#include "simd_plant.h"

#define ODE_PLANT_PATH_LEN 4096
#define ODE_PLANT_TIMER_BINS 50000 /* 1 us bins of the step timer; longer steps: the last one */

struct Push {
    double t_start, t_end; // s, robot time
    double force[3];       // N, world frame
    int body;
};

/** A plant: what create() sets once, the world reset() rebuilds, the running state. */
struct OdePlant {
    simd_plant_options_t opt;
    char model_path[ODE_PLANT_PATH_LEN], posture_path[ODE_PLANT_PATH_LEN];
    kin_model_t *model = nullptr;
    kinctl_config_t kc_cfg;
    kinctl_t *kc = nullptr;
    int frame_sole[2] = {-1, -1}, frame_torso = -1;
    int foot_body[2] = {-1, -1}, torso_body = -1;
    double mass = 0.0, weight = 0.0;
    int substeps = 1;
    double h = 0.0;
    OdeContactSurface surface;

    // the world (rebuilt by reset)
    dWorldID world = nullptr;
    dGeomID ground = nullptr;
    OdeRobot robot;
    OdeContacts contacts;

    long tick = 0;
    OdeTargets targets;
    double q_now[KIN_MAX_JOINTS], q_next[KIN_MAX_JOINTS], qd_ff[KIN_MAX_JOINTS];
    double torso_stand_height = 0.0;
    Push push[SIMD_PLANT_MAX_PUSHES];
    int n_push = 0, pushed_last_step = 0;
    int fallen = 0;
    char why[256];
    kinctl_report_t last_report;
    stabilizer_config_t stab_cfg;  // the robot-side stabilizer (ode_apply_plan), from opt's gains
    stabilizer_t stab;

    // measured over the last period
    double zmp[3], foot_force[2][3];
    int contact[2], support;

    // physics step times
    long long steps = 0;
    double step_max_us = 0.0;
    long long timer_bins[ODE_PLANT_TIMER_BINS];
};

/** Write a message into @p err (may be NULL). */
void ode_plant_say(char *err, size_t errlen, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

inline bool ode_plant_finite(const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!std::isfinite(v[i]))
            return false;
    return true;
}

/** Check the options create() gets, naming the option at fault. */
ismpc_status ode_plant_check_options(const simd_plant_options_t *opt, char *err, size_t errlen);

/** Everything create() sets once from p->opt: paths, model, posture, frames, contacts. */
ismpc_status ode_plant_load(OdePlant *p, char *err, size_t errlen);

/** (Re)build the world and the controller, the robot standing at p->opt.start at rest: create()
 *  and reset() alike, so that both start from the same bits. */
ismpc_status ode_plant_build_world(OdePlant *p, char *err, size_t errlen);

/** Destroy the world and the controller (the model stays). */
void ode_plant_destroy_world(OdePlant *p);

#endif
