/*
 * Foot force difference control (foot_force.h).
 */
#include <algorithm>
#include <cmath>

#include "foot_force.h"

namespace {

/* distance of (x, y) from the rectangle of half-size @p half centred at @p c with yaw @p yaw */
double rect_distance(double x, double y, const double c[3], double yaw, const double half[2])
{
    const double dx = x - c[0], dy = y - c[1];
    const double u = std::cos(yaw) * dx + std::sin(yaw) * dy;  /* in the sole's frame */
    const double v = -std::sin(yaw) * dx + std::cos(yaw) * dy;
    const double ou = std::max(std::fabs(u) - half[0], 0.0), ov = std::max(std::fabs(v) - half[1], 0.0);
    return std::hypot(ou, ov);
}

bool positive(double v)
{
    return std::isfinite(v) && v > 0.0;
}

}  // namespace

extern "C" {

int foot_force_check(const foot_force_config_t *cfg)
{
    if (!cfg || !positive(cfg->period))
        return -1;
    if (!positive(cfg->time_constant))
        return -2;
    if (!positive(cfg->stiffness))
        return -3;
    if (!positive(cfg->max_offset))
        return -4;
    if (!positive(cfg->zmp_half[0]) || !positive(cfg->zmp_half[1]))
        return -5;
    return 0;
}

double foot_force_left_share(const foot_force_config_t *cfg, const double zmp[2],
                             const double foot_pos[2][3], const double foot_yaw[2])
{
    const double dl = rect_distance(zmp[0], zmp[1], foot_pos[0], foot_yaw[0], cfg->zmp_half);
    const double dr = rect_distance(zmp[0], zmp[1], foot_pos[1], foot_yaw[1], cfg->zmp_half);
    if (!(dl + dr > 0.0))
        return 0.5; /* inside both regions (overlapping soles): share evenly */
    return dr / (dl + dr);
}

void foot_force_update(foot_force_t *ff, const foot_force_config_t *cfg,
                       const foot_force_input_t *in)
{
    const double rate = std::min(1.0, cfg->period / cfg->time_constant);
    if (!std::isfinite(in->force_z[0]) || !std::isfinite(in->force_z[1]))
        return;
    if (in->phase != FOOT_FORCE_STANDING && in->sole != 0 && in->sole != 1)
        return;
    ff->left_share = in->left_share;
    switch (in->phase) {
    case FOOT_FORCE_DOUBLE: {
        const int L = in->sole, other = 1 - in->sole;
        const double share = L == 0 ? in->left_share : 1.0 - in->left_share;
        const double e = in->force_z[L] - share * (in->force_z[0] + in->force_z[1]);
        ff->offset[L] = std::clamp(ff->offset[L] + 2.0 * rate * e / cfg->stiffness, 0.0, cfg->max_offset);
        ff->offset[other] -= rate * ff->offset[other];
        break;
    }
    case FOOT_FORCE_SINGLE:
        if (!in->swing_in_contact)
            ff->offset[in->sole] -= rate * ff->offset[in->sole];
        break;
    default:
        ff->offset[0] -= rate * ff->offset[0];
        ff->offset[1] -= rate * ff->offset[1];
        break;
    }
}

void foot_force_apply(const foot_force_t *ff, double foot_pos[2][3])
{
    foot_pos[0][2] += ff->offset[0];
    foot_pos[1][2] += ff->offset[1];
}

}  // extern "C"
