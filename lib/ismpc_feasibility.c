#include "ismpc_feasibility.h"

#include <math.h>

#include "ismpc_lip.h"

static double center_of(const ismpc_footplan_t *plan, const ismpc_region_t *r, int axis)
{
    double cx, cy;
    ismpc_timeline_center(plan, r, &cx, &cy);
    return axis == 0 ? cx : cy;
}

/* eta * int_{t_i}^{t_i + delta} e^{-eta (tau - t_k)} z(tau) dtau for z linear from z0 to z1, with
 * lam_i = e^{-eta (t_i - t_k)}. */
static double interval_integral(double eta, double delta, double lam, double lam_i, double z0, double z1)
{
    const double ramp = (1.0 - lam) / eta - delta * lam; /* eta int_0^delta e^{-eta s} s ds */
    return lam_i * (z0 * (1.0 - lam) + (z1 - z0) / delta * ramp);
}

ismpc_status ismpc_feasibility_bounds(const ismpc_params_t *p, const ismpc_footplan_t *plan, long tick,
                                      int axis, double *xu_min, double *xu_max)
{
    double eta, delta, lam, mu, lo = 0.0, hi = 0.0, tail = 0.0, lam_i = 1.0, held = 0.0;
    double c_C = 0.0, c_P;
    int i, C, P;
    if (!p || !plan || !xu_min || !xu_max || axis < 0 || axis > 1)
        return ISMPC_ERR_ARG;
    if (p->tail == ISMPC_TAIL_PERIODIC)
        return ISMPC_ERR_UNSUPPORTED; /* (22): the tail repeats the planned ZMP, see the header */
    eta = ismpc_params_eta(p);
    delta = p->delta;
    lam = exp(-eta * delta);
    C = ismpc_params_control_ticks(p);
    P = p->tail == ISMPC_TAIL_ANTICIPATIVE ? ismpc_params_preview_ticks(p) : C;
    for (i = 0; i < P; i++) {
        ismpc_region_t r, rn;
        double c0, c1, h;
        ismpc_timeline_region(plan, tick + i, &r);
        if (fabs(sin(r.theta)) > 1e-12)
            return ISMPC_ERR_UNSUPPORTED;
        c0 = center_of(plan, &r, axis);
        /* the centre moves only in double support; elsewhere it is constant up to the next jump */
        c1 = c0;
        if (r.phase == ISMPC_PHASE_DS) {
            ismpc_timeline_region(plan, tick + i + 1, &rn);
            c1 = center_of(plan, &rn, axis);
        }
        h = axis == 0 ? r.half_x : r.half_y;
        if (i < C) {
            lo += interval_integral(eta, delta, lam, lam_i, c0 - h, c1 - h);
            hi += interval_integral(eta, delta, lam, lam_i, c0 + h, c1 + h);
        } else {
            tail += interval_integral(eta, delta, lam, lam_i, c0, c1);
        }
        lam_i *= lam;
    }
    mu = pow(lam, C); /* e^{-eta Tc} */
    {
        /* region at t_k + Tc: the last ZMP sample the QP constrains */
        ismpc_region_t r;
        ismpc_timeline_region(plan, tick + C, &r);
        if (fabs(sin(r.theta)) > 1e-12)
            return ISMPC_ERR_UNSUPPORTED;
        c_C = center_of(plan, &r, axis);
        held = axis == 0 ? r.half_x : r.half_y;
    }
    if (p->tail == ISMPC_TAIL_TRUNCATED) {
        /* (20): the ZMP stays at x_z(t_k + Tc), anywhere in its region: the point term
         * e^{-eta Tc} x_z(t_k + Tc) takes the bounds of that region (width d_z in all) */
        *xu_min = lo + mu * (c_C - held);
        *xu_max = hi + mu * (c_C + held);
        return ISMPC_OK;
    }
    {
        ismpc_region_t r;
        ismpc_timeline_region(plan, tick + P, &r);
        c_P = center_of(plan, &r, axis);
    }
    if (p->tail_residual == ISMPC_RESIDUAL_TRUNCATED) {
        /* residual: the tail stays at the centre reached at t_k + Tp */
        tail += lam_i * c_P;
    } else {
        /* residual periodic: the centre's motion over [Tc, Tp) repeated with period T' = Tp - Tc,
         * shifted by D = c(Tp) - c(Tc) each period: sum_n mu'^n (S0 + n D mu (1 - mu')) with
         * mu' = e^{-eta T'} and S0 the tail integral over [Tc, Tp) */
        const double mup = pow(lam, P - C);
        if (!(mup < 1.0))
            return ISMPC_ERR_UNSUPPORTED;
        tail = tail / (1.0 - mup) + (c_P - c_C) * mu * mup / (1.0 - mup);
    }
    if (p->tail_form == ISMPC_TAIL_FORM_VELOCITY) {
        /* (18) with the centre velocities: the tail is the centre offset by x_z(t_k + Tc) - c(Tc),
         * constant over the whole tail, so it adds e^{-eta Tc} (x_z(t_k + Tc) - c(Tc)) */
        *xu_min = lo + tail - mu * held;
        *xu_max = hi + tail + mu * held;
        return ISMPC_OK;
    }
    *xu_min = lo + tail; /* eq. (26) */
    *xu_max = hi + tail;
    return ISMPC_OK;
}

double ismpc_feasibility_width(double eta, double d_z, double Tc)
{
    return d_z * (1.0 - exp(-eta * Tc)); /* eq. (27) */
}

double ismpc_feasibility_min_preview(double eta, double d_z, double Tc, double v_max)
{
    double extra;
    if (!(v_max > 0.0))
        return Tc;
    extra = log(2.0 * v_max / (eta * d_z)) / eta; /* eq. (28) */
    return extra > 0.0 ? Tc + extra : Tc;
}

double ismpc_feasibility_max_center_speed(const ismpc_footplan_t *plan, int axis, double delta)
{
    double vmax = 0.0;
    int j;
    for (j = 2; j < plan->count - 1; j++) {
        const ismpc_footstep_t *a = &plan->step[j - 1], *b = &plan->step[j];
        const long ticks = b->ss_tick - b->land_tick;
        double v;
        if (ticks <= 0)
            continue;
        v = fabs(axis == 0 ? b->x - a->x : b->y - a->y) / ((double)ticks * delta);
        if (v > vmax)
            vmax = v;
    }
    return vmax;
}

ismpc_status ismpc_feasibility_sampled_interval(const ismpc_mpc_t *mpc, int axis, double zmp,
                                                double *xu_min, double *xu_max)
{
    const ismpc_qp_problem_t *qp = ismpc_mpc_last_qp(mpc);
    ismpc_mpc_stability_t st;
    ismpc_status s;
    int C, i, n;
    double lo, hi, delta;
    if (!mpc || !xu_min || !xu_max || axis < 0 || axis > 1)
        return ISMPC_ERR_ARG;
    s = ismpc_mpc_stability_row(mpc, axis, &st);
    if (s != ISMPC_OK)
        return s;
    C = ismpc_mpc_control_ticks(mpc);
    n = qp->dims.n;
    if (n != 2 * C || st.has_free_terms)
        return ISMPC_ERR_UNSUPPORTED;
    /* The row of sample 1 holds delta * cos(theta) at variable 0 (axis x) or C (axis y). */
    delta = qp->A[(size_t)axis * n + (size_t)axis * C];
    if (!(delta > 0.0))
        return ISMPC_ERR_UNSUPPORTED;
    /* sum_i a_i (z_{i+1} - z_i) / delta = -a_0 z_0 / delta + sum_{i=1..C} g_i z_i */
    lo = hi = -st.a[0] * zmp / delta;
    for (i = 1; i <= C; i++) {
        const double *row = qp->A + (size_t)(2 * (i - 1) + axis) * n;
        const double g = (i < C ? st.a[i - 1] - st.a[i] : st.a[C - 1]) / delta;
        double zlo, zhi;
        /* axis-aligned: the row is delta * sum of this axis' velocities only, i.e. z_i - z_0 */
        if (fabs(row[axis * C] - delta) > 1e-12 * delta || row[(1 - axis) * C] != 0.0)
            return ISMPC_ERR_UNSUPPORTED;
        zlo = zmp + qp->lb[2 * (i - 1) + axis];
        zhi = zmp + qp->ub[2 * (i - 1) + axis];
        lo += g > 0.0 ? g * zlo : g * zhi;
        hi += g > 0.0 ? g * zhi : g * zlo;
    }
    /* L = kappa (x_u - z0) + rho z0 - tail_const */
    *xu_min = zmp + (lo - st.rho * zmp + st.tail_const) / st.kappa;
    *xu_max = zmp + (hi - st.rho * zmp + st.tail_const) / st.kappa;
    return ISMPC_OK;
}
