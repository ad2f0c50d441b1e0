// DCM feedback (dcm_feedback.h says what and why).
#include "dcm_feedback.h"

#include <algorithm>
#include <cmath>

namespace {

bool positive(double v)
{
    return v > 0.0 && std::isfinite(v);
}

} // namespace

extern "C" int dcm_feedback_check(const dcm_feedback_config_t *cfg)
{
    if (!positive(cfg->period))
        return -1;
    if (!positive(cfg->omega))
        return -2;
    if (!positive(cfg->gain))
        return -3;
    if (!positive(cfg->max_shift))
        return -4;
    if (!positive(cfg->max_offset))
        return -5;
    if (!(cfg->filter_tc >= 0.0) || !std::isfinite(cfg->filter_tc))
        return -6;
    return 0;
}

extern "C" void dcm_feedback_update(dcm_feedback_t *df, const dcm_feedback_config_t *cfg,
                                    const double dcm_error[2], int active)
{
    if (!std::isfinite(dcm_error[0]) || !std::isfinite(dcm_error[1]))
        return;
    const double T = cfg->period, w2 = cfg->omega * cfg->omega, f = T / (T + cfg->filter_tc);
    for (int a = 0; a < 2; a++) {
        const double e = active ? dcm_error[a] : df->offset[a] + df->offset_vel[a] / cfg->omega;
        df->error[a] += f * (e - df->error[a]);
        const double shift = std::clamp(cfg->gain * df->error[a], -cfg->max_shift, cfg->max_shift);
        df->shift[a] = shift;
        df->offset_vel[a] += T * w2 * (df->offset[a] - shift);
        df->offset[a] += T * df->offset_vel[a];
        if (std::fabs(df->offset[a]) > cfg->max_offset) {
            df->offset[a] = std::clamp(df->offset[a], -cfg->max_offset, cfg->max_offset);
            df->offset_vel[a] = 0.0;
        }
    }
}
