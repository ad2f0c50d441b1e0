/*
 * Feasibility of the stability constraint decided before solving (Sec. VII-B, exact for the
 * sampled QP): the set of right-hand sides for which a tick's QP is feasible, a zonotope.
 */
#include <math.h>

#include "ismpc_mpc_internal.h"

/*
 * The QP is feasible iff its stability right-hand side beq lies in K = {Aeq x : x meets the ZMP
 * (6) and kinematic (7) rows}. In the ZMP positions that set is a zonotope, computed in O(C + F^2)
 * per tick, so that an infeasible QP is known before the dual method spends its iterations on it:
 * - ZMP rows at sample i: u_i = A_i E_i + S_i p in the box [lb_i, ub_i] (its region's frame), with
 *   E_i = sum_{l<i} zdot_l (per axis), A_i the 2 x 2 ramp coefficients (delta R_i'), S_i p the
 *   free footsteps' part. The E_i are free otherwise: any u_i in its box, any footsteps.
 * - Stability rows (18)/(25): sum_l a_l zdot_l + T p = sum_i g_i E_i + T p, g_i = a_{i-1} - a_i
 *   (g_C = a_{C-1}), so beq = sum_i g_i A_i^{-1} (u_i - S_i p) + T p.
 * - Kinematic rows (7): v_f = K_f (p_f - p_{f-1}) in its box (p_{f-1} fixed for the first free
 *   footstep, in the bounds), so p_f = sum_{g<=f} K_g^{-1} v_g.
 * Hence beq = sum_i G_i u_i + sum_g N_g v_g with G_i = g_i A_i^{-1}, N_g = (sum_{f>=g} M_f) K_g^{-1}
 * and M = T - sum_i G_i S_i: the image of a product of boxes under a linear map, the zonotope
 * centre + sum_j [-1, 1] w_j with two generators per box (a box's half-widths along its axes).
 * Its boundary is the polygon of the generators sorted by angle; parallel generators of
 * consecutive samples (one region) are merged first, so the sort sees a few per region.
 */
#define ZONO_TOL 1e-9 /* relative: closer to the boundary than this is not decided */

static void zono_add(ismpc_mpc_t *w, double x, double y)
{
    double *g;
    int k;
    if (x == 0.0 && y == 0.0)
        return;
    if (y < 0.0 || (y == 0.0 && x < 0.0)) { /* [-1, 1] w = [-1, 1] (-w): angles in [0, pi) */
        x = -x;
        y = -y;
    }
    for (k = w->zono_n - 1; k >= 0 && k >= w->zono_n - 2; k--) {
        /* parallel (to rounding) to one of the last two (a sample adds two): one generator */
        g = w->zono + 3 * k;
        if (fabs(x * g[1] - y * g[0]) <= 1e-14 * (fabs(x) + fabs(y)) * (fabs(g[0]) + fabs(g[1]))
            && x * g[0] + y * g[1] > 0.0) {
            g[0] += x;
            g[1] += y;
            return;
        }
    }
    g = w->zono + 3 * w->zono_n++;
    g[0] = x;
    g[1] = y;
    g[2] = atan2(y, x);
}

/* 2 x 2 inverse; @return 0 if singular. */
static int inv2(const double a[4], double out[4])
{
    const double det = a[0] * a[3] - a[1] * a[2];
    if (!(fabs(det) > 0.0) || !isfinite(det))
        return 0;
    out[0] = a[3] / det;
    out[1] = -a[1] / det;
    out[2] = -a[2] / det;
    out[3] = a[0] / det;
    return 1;
}

static void zono_swap(double *g, int i, int j)
{
    int k;
    for (k = 0; k < 3; k++) {
        const double t = g[3 * i + k];
        g[3 * i + k] = g[3 * j + k];
        g[3 * j + k] = t;
    }
}

/* Heap sort of the generators by angle: O(n log n) in place (a rotating double-support region
 * gives every sample its own angle; qsort may allocate). */
static void zono_sort(double *g, int n)
{
    int end, root, child, i;
    for (i = n / 2 - 1; i >= 0; i--) {
        for (root = i; (child = 2 * root + 1) < n; root = child) {
            if (child + 1 < n && g[3 * (child + 1) + 2] > g[3 * child + 2])
                child++;
            if (g[3 * root + 2] >= g[3 * child + 2])
                break;
            zono_swap(g, root, child);
        }
    }
    for (end = n - 1; end > 0; end--) {
        zono_swap(g, 0, end);
        for (root = 0; (child = 2 * root + 1) < end; root = child) {
            if (child + 1 < end && g[3 * (child + 1) + 2] > g[3 * child + 2])
                child++;
            if (g[3 * root + 2] >= g[3 * child + 2])
                break;
            zono_swap(g, root, child);
        }
    }
}

/* Build the zonotope of the last build (IS-MPC, structured rows, before any softening). */
void ismpc_mpc_feasible_set(ismpc_mpc_t *w)
{
    const int C = w->C, F = w->n_free, nf = 2 * F;
    const ismpc_qps_row_t *eq = w->rows_eq;
    const double *a = w->profile + C; /* profile 1: the stability coefficients a_l */
    double *M = w->zono_fm;           /* [2 x nf], row-major: row 0 the x-row, row 1 the y-row */
    double ceq[4], cx = 0.0, cy = 0.0, scale = 0.0;
    int i, e, f, r;
    w->zono_ok = 0;
    w->zono_n = 0;
    if (w->p.controller != ISMPC_CONTROLLER_ISMPC || w->prob.dims.meq != 2 || C < 1
        || eq[0].len != C || eq[1].len != C || eq[0].profile != 1 || eq[1].profile != 1)
        return;
    ceq[0] = eq[0].c[0];
    ceq[1] = eq[0].c[1];
    ceq[2] = eq[1].c[0];
    ceq[3] = eq[1].c[1];
    for (e = 0; e < 2 * nf; e++)
        M[e] = 0.0;
    for (r = 0; r < 2; r++)
        for (e = eq[r].sp_begin; e < eq[r].sp_begin + eq[r].sp_count; e++)
            M[r * nf + w->sp_idx[e]] += w->sp_val[e];
    /* samples: G_i = g_i Ceq A_i^{-1}; centre += G_i mid_i; generators G_i e_k half_k; M -= G_i S_i */
    for (i = 1; i <= C; i++) {
        const ismpc_qps_row_t *rx = &w->rows_in[2 * (i - 1)], *ry = rx + 1;
        const double g = i < C ? a[i - 1] - a[i] : a[C - 1];
        const double A[4] = {rx->c[0], rx->c[1], ry->c[0], ry->c[1]};
        const double lbx = w->lb[2 * (i - 1)], ubx = w->ub[2 * (i - 1)];
        const double lby = w->lb[2 * (i - 1) + 1], uby = w->ub[2 * (i - 1) + 1];
        double Ai[4], G[4];
        int q;
        if (rx->len != i || ry->len != i || rx->profile != 0 || ry->profile != 0 || !inv2(A, Ai)
            || !isfinite(lbx + ubx + lby + uby))
            return;
        G[0] = g * (ceq[0] * Ai[0] + ceq[1] * Ai[2]);
        G[1] = g * (ceq[0] * Ai[1] + ceq[1] * Ai[3]);
        G[2] = g * (ceq[2] * Ai[0] + ceq[3] * Ai[2]);
        G[3] = g * (ceq[2] * Ai[1] + ceq[3] * Ai[3]);
        cx += G[0] * 0.5 * (lbx + ubx) + G[1] * 0.5 * (lby + uby);
        cy += G[2] * 0.5 * (lbx + ubx) + G[3] * 0.5 * (lby + uby);
        zono_add(w, G[0] * 0.5 * (ubx - lbx), G[2] * 0.5 * (ubx - lbx));
        zono_add(w, G[1] * 0.5 * (uby - lby), G[3] * 0.5 * (uby - lby));
        for (q = 0; q < 2; q++) {
            const ismpc_qps_row_t *row = q == 0 ? rx : ry;
            for (e = row->sp_begin; e < row->sp_begin + row->sp_count; e++) {
                M[w->sp_idx[e]] -= G[q] * w->sp_val[e];
                M[nf + w->sp_idx[e]] -= G[2 + q] * w->sp_val[e];
            }
        }
    }
    /* footsteps, last to first: N_g = (sum_{f>=g} M_f) K_g^{-1} */
    {
        double Ms[4] = {0.0, 0.0, 0.0, 0.0};
        for (f = F - 1; f >= 0; f--) {
            const ismpc_qps_row_t *kx = &w->rows_in[2 * C + 2 * f], *ky = kx + 1;
            const double lbx = w->lb[2 * C + 2 * f], ubx = w->ub[2 * C + 2 * f];
            const double lby = w->lb[2 * C + 2 * f + 1], uby = w->ub[2 * C + 2 * f + 1];
            double K[4] = {0.0, 0.0, 0.0, 0.0}, Ki[4], N[4];
            int q;
            for (q = 0; q < 2; q++) {
                const ismpc_qps_row_t *row = q == 0 ? kx : ky;
                if (row->len != 0)
                    return;
                for (e = row->sp_begin; e < row->sp_begin + row->sp_count; e++) {
                    const int idx = w->sp_idx[e];
                    if (idx == f)
                        K[2 * q] += w->sp_val[e];
                    else if (idx == F + f)
                        K[2 * q + 1] += w->sp_val[e];
                    else if (idx != f - 1 && idx != F + f - 1)
                        return; /* not the layout of (7) */
                }
            }
            if (!inv2(K, Ki) || !isfinite(lbx + ubx + lby + uby))
                return;
            Ms[0] += M[f];
            Ms[1] += M[F + f];
            Ms[2] += M[nf + f];
            Ms[3] += M[nf + F + f];
            N[0] = Ms[0] * Ki[0] + Ms[1] * Ki[2];
            N[1] = Ms[0] * Ki[1] + Ms[1] * Ki[3];
            N[2] = Ms[2] * Ki[0] + Ms[3] * Ki[2];
            N[3] = Ms[2] * Ki[1] + Ms[3] * Ki[3];
            cx += N[0] * 0.5 * (lbx + ubx) + N[1] * 0.5 * (lby + uby);
            cy += N[2] * 0.5 * (lbx + ubx) + N[3] * 0.5 * (lby + uby);
            zono_add(w, N[0] * 0.5 * (ubx - lbx), N[2] * 0.5 * (ubx - lbx));
            zono_add(w, N[1] * 0.5 * (uby - lby), N[3] * 0.5 * (uby - lby));
        }
    }
    zono_sort(w->zono, w->zono_n);
    for (i = 0; i < w->zono_n; i++)
        scale += fabs(w->zono[3 * i]) + fabs(w->zono[3 * i + 1]);
    w->zono_c[0] = cx;
    w->zono_c[1] = cy;
    w->zono_scale = scale + fabs(cx) + fabs(cy);
    w->zono_ok = isfinite(w->zono_scale);
}

/* Signed distance of q (beq minus the centre) from the boundary of the zonotope, > 0 inside: the
 * smallest over the edges of the polygon, walked counterclockwise from -sum w_j. */
static double zono_margin(const ismpc_mpc_t *w, const double beq[2])
{
    const int n = w->zono_n;
    const double *g = w->zono;
    double qx = beq[0] - w->zono_c[0], qy = beq[1] - w->zono_c[1];
    double px = 0.0, py = 0.0, best = INFINITY;
    int j, side;
    if (n == 0)
        return -hypot(qx, qy); /* a point */
    for (j = 0; j < n; j++) {
        px -= g[3 * j];
        py -= g[3 * j + 1];
    }
    for (side = 0; side < 2; side++) {
        const double sgn = side == 0 ? 1.0 : -1.0;
        for (j = 0; j < n; j++) {
            const double ex = 2.0 * sgn * g[3 * j], ey = 2.0 * sgn * g[3 * j + 1];
            const double d = (ex * (qy - py) - ey * (qx - px)) / hypot(ex, ey);
            if (d < best)
                best = d;
            px += ex;
            py += ey;
        }
    }
    if (n == 1) /* a segment: the distance across it is all there is */
        best = -fabs(best);
    return best;
}

/* @return 1 if the hard QP with right-hand side beq is certainly infeasible. */
int ismpc_mpc_certainly_infeasible(const ismpc_mpc_t *w, const double beq[2])
{
    return w->zono_ok && zono_margin(w, beq) < -ZONO_TOL * (w->zono_scale + fabs(beq[0]) + fabs(beq[1]));
}

ismpc_status ismpc_mpc_stability_margin(const ismpc_mpc_t *w, const double beq[2], double *margin)
{
    if (!w || !beq || !margin)
        return ISMPC_ERR_ARG;
    if (!w->built || !w->zono_ok)
        return ISMPC_ERR_UNSUPPORTED;
    *margin = zono_margin(w, beq);
    return ISMPC_OK;
}
