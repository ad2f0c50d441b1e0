#include "stabilizer.h"

#include <algorithm>
#include <cmath>

namespace {

bool positive(double x)
{
    return std::isfinite(x) && x > 0.0;
}

bool in_unit(double x)
{
    return std::isfinite(x) && x >= 0.0 && x <= 1.0;
}

} // namespace

extern "C" int stabilizer_check(const stabilizer_config_t *cfg)
{
    if (!positive(cfg->period))
        return -1;
    if (!positive(cfg->omega))
        return -2;
    if (!in_unit(cfg->com_int_gain))
        return -3;
    if (!in_unit(cfg->com_int_dcm))
        return -4;
    if (!positive(cfg->com_int_max))
        return -5;
    if (cfg->dcm.gain != 0.0 && dcm_feedback_check(&cfg->dcm) != 0)
        return -6;
    if (cfg->force.time_constant != 0.0 && foot_force_check(&cfg->force) != 0)
        return -7;
    return 0;
}

extern "C" void stabilizer_reset(stabilizer_t *st)
{
    *st = stabilizer_t{};
    st->force.left_share = 0.5;
}

extern "C" void stabilizer_update(stabilizer_t *st, const stabilizer_config_t *cfg,
                                  const stabilizer_plan_t *plan, const stabilizer_measured_t *meas,
                                  kinctl_ref_t *ref)
{
    double lead[2] = {0.0, 0.0}, lead_vel[2] = {0.0, 0.0};
    if (cfg->dcm.gain > 0.0) {
        // 1. DCM feedback: the measured DCM's error against the previous plan's reference for
        // t_k shifts the ZMP, through an offset of the CoM reference along the LIP
        double err[2] = {0.0, 0.0};
        const double omega = cfg->dcm.omega;
        for (int a = 0; a < 2; a++) {
            if (st->dcm_ref_valid)
                err[a] = meas->com[a] + meas->com_vel[a] / omega - st->dcm_ref_prev[a];
            st->dcm_ref_prev[a] = plan->com[a] + plan->com_vel[a] / omega;
        }
        if (st->dcm_ref_valid)
            dcm_feedback_update(&st->dcm, &cfg->dcm, err, !plan->standing);
        st->dcm_ref_valid = 1;
        for (int a = 0; a < 2; a++) {
            lead[a] = st->dcm.offset[a];
            lead_vel[a] = st->dcm.offset_vel[a];
        }
    }
    if (cfg->com_int_gain > 0.0) {
        // 2. CoM integrator on c + K v / omega (K = 1: the DCM); the reference it holds the robot
        // to includes the DCM feedback's offset
        const double tv = cfg->com_int_dcm / cfg->omega;
        for (int a = 0; a < 2; a++) {
            if (st->com_int_valid)
                st->com_int[a] = std::clamp(st->com_int[a] + cfg->com_int_gain *
                                                                 (st->com_ref_prev[a] - meas->com[a] +
                                                                  tv * (st->com_vel_prev[a] - meas->com_vel[a])),
                                            -cfg->com_int_max, cfg->com_int_max);
            st->com_ref_prev[a] = plan->com[a] + lead[a];
            st->com_vel_prev[a] = plan->com_vel[a] + lead_vel[a];
            lead[a] += st->com_int[a];
        }
        st->com_int_valid = 1;
    }
    for (int a = 0; a < 2; a++) {
        ref->com[a] = plan->com[a] + lead[a];
        ref->com_vel[a] = plan->com_vel[a] + lead_vel[a];
    }
    if (cfg->force.time_constant > 0.0) {
        // 3. foot force difference control: the sole the plan's ZMP is leaving is unloaded while
        // both are down, so that its lift-off moves no load
        foot_force_input_t in;
        if (ref->support != KINCTL_SUPPORT_DOUBLE) {
            in.phase = FOOT_FORCE_SINGLE;
            in.sole = ref->support == KINCTL_SUPPORT_LEFT ? 1 : 0; // the swing sole
        } else if (plan->standing || plan->next_foot < 0) {
            in.phase = FOOT_FORCE_STANDING;
            in.sole = -1;
        } else {
            in.phase = FOOT_FORCE_DOUBLE; // the next footstep's foot is the one that lifts
            in.sole = plan->next_foot;
        }
        in.swing_in_contact = in.phase == FOOT_FORCE_SINGLE && meas->contact[in.sole];
        in.left_share = foot_force_left_share(&cfg->force, plan->zmp, ref->foot_pos, ref->foot_yaw);
        in.force_z[0] = meas->force_z[0];
        in.force_z[1] = meas->force_z[1];
        foot_force_update(&st->force, &cfg->force, &in);
        foot_force_apply(&st->force, ref->foot_pos);
    }
}
