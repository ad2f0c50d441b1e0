/*
 * The standard MPC (Sec. VII-A), the comparator of the IS-MPC: the CoM-jerk norms as the cost of
 * the ZMP velocities, no stability constraint. The jerk model is built once (init), the cost at
 * every tick from the state (dense path).
 */
#include "ismpc_mpc_internal.h"

/* Standard MPC: CoM velocity at t_{k+i} responds to ZMP velocity l < i through g_{i-1-l}. */
void ismpc_mpc_build_jerk_model(ismpc_mpc_t *w)
{
    const int C = w->C;
    const double eta2 = w->lip.eta * w->lip.eta;
    double v[3] = {w->lip.B[0], w->lip.B[1], w->lip.B[2]};
    int i, l, r;
    /* g_m = e2' A^m B, stored temporarily in jerk_free */
    for (i = 0; i < C; i++) {
        w->jerk_free[i] = v[1];
        ismpc_lip_step(&w->lip, v, 0.0, v);
    }
    for (i = 0; i < C; i++)
        for (l = 0; l < C; l++)
            w->jerk_M[i * C + l] = l < i ? eta2 * w->jerk_free[i - 1 - l] : (l == i ? -eta2 : 0.0);
    for (i = 0; i < C; i++)
        for (l = 0; l < C; l++) {
            double sum = 0.0;
            for (r = (i > l ? i : l); r < C; r++)
                sum += w->jerk_M[r * C + i] * w->jerk_M[r * C + l];
            w->jerk_MtM[i * C + l] = 2.0 * sum;
        }
}

/* The standard MPC's cost: CoM jerk norms (Sec. VII-A), H = 2 M'M per axis, f = 2 M' j0. */
void ismpc_mpc_standard_cost(ismpc_mpc_t *w, const ismpc_mpc_state_t *s)
{
    const int C = w->C, n = w->prob.dims.n;
    const double eta2 = w->lip.eta * w->lip.eta;
    int axis, i, l;
    for (axis = 0; axis < 2; axis++) {
        const double *st = axis == 0 ? s->x : s->y;
        double v[3] = {st[0], st[1], st[2]};
        for (i = 0; i < C; i++) {
            w->jerk_free[i] = eta2 * v[1];
            ismpc_lip_step(&w->lip, v, 0.0, v);
        }
        for (i = 0; i < C; i++) {
            double sum = 0.0;
            for (l = i; l < C; l++)
                sum += w->jerk_M[l * C + i] * w->jerk_free[l];
            w->f[axis * C + i] = 2.0 * sum;
            for (l = 0; l < C; l++)
                w->H[(size_t)(axis * C + i) * n + axis * C + l] = w->jerk_MtM[i * C + l];
        }
    }
}
