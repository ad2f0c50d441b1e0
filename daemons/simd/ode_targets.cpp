// Joint servo targets over a control period: cubic Hermite segments (see ode_targets.h).
#include "ode_targets.h"

namespace {

// Hermite basis at s: position = h00 q0 + h10 T v0 + h01 q1 + h11 T v1
struct Basis {
    double h00, h10, h01, h11;
    explicit Basis(double s)
    {
        const double s2 = s * s, s3 = s2 * s;
        h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        h10 = s3 - 2.0 * s2 + s;
        h01 = -2.0 * s3 + 3.0 * s2;
        h11 = s3 - s2;
    }
};

} // namespace

void ode_targets_hold(OdeTargets *t, int n, double T, double last_step, const double *q)
{
    t->n = n;
    t->T = T;
    t->last_step = last_step;
    for (int i = 0; i < n; i++) {
        t->q0[i] = t->q1[i] = q[i];
        t->v0[i] = t->v1[i] = t->v_mean[i] = 0.0;
    }
    t->fresh = 0;
}

void ode_targets_set(OdeTargets *t, const double *q_des)
{
    const double e = t->last_step, s = 1.0 - e;
    const Basis b(s);
    for (int i = 0; i < t->n; i++) {
        const double v_mean = (q_des[i] - t->q1[i]) / t->T;
        const double v_end = v_mean + 0.5 * (v_mean - t->v_mean[i]);
        t->v_mean[i] = v_mean;
        t->q0[i] = t->q1[i];
        t->v0[i] = t->v1[i];
        t->q1[i] = q_des[i];
        if (!(e > 0.0 && e < 1.0)) {
            t->v1[i] = v_end;
            continue;
        }
        // mean slope over the last step [s, 1] = alpha + s^2 v1 (-h11(s) / e = s^2): solve it
        // for v_end
        const double q_s = b.h00 * t->q0[i] + b.h10 * t->T * t->v0[i] + b.h01 * t->q1[i];
        const double alpha = (t->q1[i] - q_s) / (e * t->T);
        t->v1[i] = (v_end - alpha) / (s * s);
    }
    t->fresh = 1;
}

void ode_targets_begin(OdeTargets *t)
{
    if (t->fresh)
        return;
    for (int i = 0; i < t->n; i++) {
        t->q0[i] = t->q1[i];
        t->v0[i] = t->v1[i] = t->v_mean[i] = 0.0;
    }
}

void ode_targets_at(const OdeTargets *t, double s, double *q)
{
    const Basis b(s);
    for (int i = 0; i < t->n; i++)
        q[i] = b.h00 * t->q0[i] + b.h10 * t->T * t->v0[i] + b.h01 * t->q1[i] + b.h11 * t->T * t->v1[i];
}

void ode_targets_end(OdeTargets *t)
{
    for (int i = 0; i < t->n; i++) {
        t->q0[i] = t->q1[i];
        t->v0[i] = t->v1[i];
    }
    t->fresh = 0;
}
