#include "ismpc_timeline.h"

#include <math.h>

#include "ismpc_internal.h"

double ismpc_angle_diff(double a, double b)
{
    double d = fmod(a - b, 2.0 * ISMPC_PI);
    if (d > ISMPC_PI)
        d -= 2.0 * ISMPC_PI;
    else if (d <= -ISMPC_PI)
        d += 2.0 * ISMPC_PI;
    return d;
}

ismpc_status ismpc_footplan_build(ismpc_footplan_t *plan, const ismpc_footstep_input_t *in, int count,
                                  double delta, double T_ds, double T_init_ds, double d_zx, double d_zy,
                                  char *err, size_t errlen)
{
    int j;
    double c, s, rel_y;
    if (!plan || !in || !(delta > 0.0))
        return ISMPC_ERR_ARG;
    if (count < 2 || count > ISMPC_MAX_FOOTSTEPS) {
        ismpc_internal_msg(err, errlen, "%d footsteps given: need 2 initial feet and at most %d in all", count,
                ISMPC_MAX_FOOTSTEPS);
        return ISMPC_ERR_PARAM;
    }
    if (!(T_ds >= 0.0) || !(T_init_ds > 0.0) || !(d_zx > 0.0) || !(d_zy > 0.0)) {
        ismpc_internal_msg(err, errlen, "T_ds must be >= 0, T_init_ds, d_zx and d_zy > 0");
        return ISMPC_ERR_PARAM;
    }
    for (j = 0; j < count; j++) {
        if (!isfinite(in[j].x) || !isfinite(in[j].y) || !isfinite(in[j].theta) || !isfinite(in[j].t)) {
            ismpc_internal_msg(err, errlen, "footstep %d: values must be finite", j + 1);
            return ISMPC_ERR_PARAM;
        }
    }
    if (in[0].t != 0.0 || in[1].t != 0.0) {
        ismpc_internal_msg(err, errlen, "footsteps 1 and 2 are the initial feet and must have t = 0");
        return ISMPC_ERR_PARAM;
    }
    plan->count = count;
    plan->d_zx = d_zx;
    plan->d_zy = d_zy;
    plan->start_standing = 1;
    plan->end_standing = 1;
    for (j = 0; j < count; j++) {
        ismpc_footstep_t *f = &plan->step[j];
        f->x = in[j].x;
        f->y = in[j].y;
        f->theta = in[j].theta;
        f->land_tick = lround(in[j].t / delta);
        f->ss_tick = f->land_tick + lround(T_ds / delta);
    }
    plan->step[0].ss_tick = 0;
    plan->step[1].ss_tick = lround(T_init_ds / delta);
    if (plan->step[1].ss_tick < 1) {
        ismpc_internal_msg(err, errlen, "T_init_ds = %g is shorter than one tick (%g s)", T_init_ds, delta);
        return ISMPC_ERR_PARAM;
    }
    for (j = 2; j < count; j++) {
        const ismpc_footstep_t *prev = &plan->step[j - 1];
        if (plan->step[j].land_tick <= prev->ss_tick) {
            ismpc_internal_msg(err, errlen,
                    "footstep %d lands at t = %g s, before single support on footstep %d starts "
                    "(t = %g s): every footstep needs a single support of at least one tick",
                    j + 1, in[j].t, j, prev->ss_tick * delta);
            return ISMPC_ERR_PARAM;
        }
    }
    /* Side of footstep 1 from its position in footstep 0's frame; then alternate. */
    c = cos(in[0].theta);
    s = sin(in[0].theta);
    rel_y = -s * (in[1].x - in[0].x) + c * (in[1].y - in[0].y);
    if (fabs(rel_y) < 1e-9) {
        ismpc_internal_msg(err, errlen, "the initial feet (footsteps 1 and 2) must be side by side, not at the "
                             "same lateral position");
        return ISMPC_ERR_PARAM;
    }
    plan->step[1].foot = rel_y > 0.0 ? ISMPC_FOOT_LEFT : ISMPC_FOOT_RIGHT;
    for (j = 0; j < count; j++) {
        int same = ((j - 1) % 2) == 0;
        plan->step[j].foot = same ? plan->step[1].foot
                                  : (plan->step[1].foot == ISMPC_FOOT_LEFT ? ISMPC_FOOT_RIGHT
                                                                           : ISMPC_FOOT_LEFT);
    }
    return ISMPC_OK;
}

/*
 * Largest (D + L) W over L, W >= 0 with L |cos psi_k| + W |sin psi_k| <= hx and
 * L |sin psi_k| + W |cos psi_k| <= hy for both feet k: the rectangle of half sizes (L, W) at angle
 * psi_k to foot k's axes fits inside that foot's region. The optimum is at a vertex of this
 * polygon or where an edge touches a level curve of (D + L) W; at most 6 lines, so every
 * candidate is tried.
 */
static void inner_rectangle(double D, const double cpsi[2], const double spsi[2], double hx, double hy,
                            double *L, double *W)
{
    double al[6], be[6], e[6], best = -1.0;
    int n = 0, k, i, j;
    al[n] = 1.0; be[n] = 0.0; e[n] = 0.0; n++;  /* -L <= 0, as L >= 0 below */
    al[n] = 0.0; be[n] = 1.0; e[n] = 0.0; n++;  /* -W <= 0 */
    for (k = 0; k < 2; k++) {
        al[n] = fabs(cpsi[k]); be[n] = fabs(spsi[k]); e[n] = hx; n++;
        al[n] = fabs(spsi[k]); be[n] = fabs(cpsi[k]); e[n] = hy; n++;
    }
    *L = 0.0;
    *W = 0.0;
    for (i = 0; i < n; i++) {
        for (j = i; j < n; j++) {
            double l, w, f;
            int q, ok = 1;
            if (i == j) {
                /* stationary point of (D + L)(e - al L) / be on a constraint edge */
                if (i < 2 || !(al[i] > 0.0) || !(be[i] > 0.0))
                    continue;
                l = (e[i] - al[i] * D) / (2.0 * al[i]);
                w = (e[i] - al[i] * l) / be[i];
            } else {
                /* vertex: the two lines (L = 0 and W = 0 are lines 0 and 1) */
                const double a1 = al[i], b1 = be[i], e1 = i < 2 ? 0.0 : e[i];
                const double a2 = al[j], b2 = be[j], e2 = j < 2 ? 0.0 : e[j];
                const double det = a1 * b2 - a2 * b1;
                if (fabs(det) < 1e-15)
                    continue;
                l = (e1 * b2 - e2 * b1) / det;
                w = (a1 * e2 - a2 * e1) / det;
            }
            if (l < -1e-15 || w < -1e-15)
                continue;
            l = l < 0.0 ? 0.0 : l;
            w = w < 0.0 ? 0.0 : w;
            for (q = 2; q < n && ok; q++)
                ok = al[q] * l + be[q] * w <= e[q] * (1.0 + 1e-12);
            if (!ok)
                continue;
            f = (D + l) * w;
            if (f > best) {
                best = f;
                *L = l;
                *W = w;
            }
        }
    }
}

/*
 * Standing on footsteps a and b (the initial and the final double support): a rectangle inside
 * the support polygon, the convex hull of both feet's regions, centred between them.
 * - Feet side by side (same orientation, b beside a in b's frame) or one straight ahead of the
 *   other: the hull is itself a rectangle, in b's orientation: d_z/2 plus half the offset.
 * - Otherwise (staggered or rotated feet): a rectangle along the segment between the centres,
 *   the segment swept by the largest rectangle of that orientation that fits inside both feet's
 *   regions (the Minkowski sum segment + inner rectangle lies in the hull, because the inner one
 *   placed at either centre lies in that foot's region). It reaches both centres, so the ZMP can
 *   travel from one foot to the other inside it.
 */
static void standing_region(const ismpc_footplan_t *plan, int a, int b, ismpc_region_t *r)
{
    const ismpc_footstep_t *fa = &plan->step[a], *fb = &plan->step[b];
    const double c = cos(fb->theta), s = sin(fb->theta);
    const double dx = fb->x - fa->x, dy = fb->y - fa->y;
    const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
    const double hx = 0.5 * plan->d_zx, hy = 0.5 * plan->d_zy;
    const int aligned = fabs(ismpc_angle_diff(fa->theta, fb->theta)) < 1e-12;
    r->j0 = a;
    r->j1 = b;
    r->w0 = 0.5;
    r->w1 = 0.5;
    if (aligned && (fabs(lx) < 1e-12 || fabs(ly) < 1e-12)) {
        r->theta = fb->theta;
        r->half_x = hx + 0.5 * fabs(lx);
        r->half_y = hy + 0.5 * fabs(ly);
    } else {
        const double phi = atan2(dy, dx); /* 0 for coincident centres: any direction fits */
        const double cpsi[2] = {cos(phi - fa->theta), cos(phi - fb->theta)};
        const double spsi[2] = {sin(phi - fa->theta), sin(phi - fb->theta)};
        const double D = 0.5 * hypot(dx, dy);
        double L, W;
        inner_rectangle(D, cpsi, spsi, hx, hy, &L, &W);
        r->theta = phi;
        r->half_x = D + L;
        r->half_y = W;
    }
}

void ismpc_timeline_region(const ismpc_footplan_t *plan, long tick, ismpc_region_t *r)
{
    const int last = plan->count - 1;
    int lo, hi, j;
    if (tick < 0)
        tick = 0;
    r->half_x = 0.5 * plan->d_zx;
    r->half_y = 0.5 * plan->d_zy;
    if (plan->start_standing && (tick < plan->step[1].ss_tick || (plan->count == 2 && plan->end_standing))) {
        standing_region(plan, 0, 1, r);
        r->phase = ISMPC_PHASE_INITIAL_DS;
        r->support = -1;
        return;
    }
    /* j = last footstep that has touched down at tick (index >= 1 after an initial double
     * support, >= 0 otherwise) */
    lo = plan->start_standing ? 1 : 0;
    hi = last;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (plan->step[mid].land_tick <= tick)
            lo = mid;
        else
            hi = mid - 1;
    }
    j = lo;
    /* footsteps that touched down after another one: all but the first one or two */
    if (j >= (plan->start_standing ? 2 : 1) && j == last && plan->end_standing) {
        standing_region(plan, j - 1, j, r);
        r->phase = ISMPC_PHASE_FINAL_DS;
        r->support = j;
        return;
    }
    if (j >= (plan->start_standing ? 2 : 1) && tick < plan->step[j].ss_tick) {
        /* moving constraint (Fig. 6): roto-translation from footstep j-1 to j */
        const ismpc_footstep_t *f0 = &plan->step[j - 1], *f1 = &plan->step[j];
        const double sfrac = (double)(tick - f1->land_tick) / (double)(f1->ss_tick - f1->land_tick);
        r->j0 = j - 1;
        r->j1 = j;
        r->w0 = 1.0 - sfrac;
        r->w1 = sfrac;
        r->theta = f0->theta + sfrac * ismpc_angle_diff(f1->theta, f0->theta);
        r->phase = ISMPC_PHASE_DS;
        r->support = j;
        return;
    }
    r->j0 = j;
    r->j1 = j;
    r->w0 = 1.0;
    r->w1 = 0.0;
    r->theta = plan->step[j].theta;
    r->phase = ISMPC_PHASE_SS;
    r->support = j;
}

void ismpc_timeline_center(const ismpc_footplan_t *plan, const ismpc_region_t *r, double *cx,
                           double *cy)
{
    const ismpc_footstep_t *a = &plan->step[r->j0], *b = &plan->step[r->j1];
    *cx = r->w0 * a->x + r->w1 * b->x;
    *cy = r->w0 * a->y + r->w1 * b->y;
}

void ismpc_timeline_bbox(const ismpc_footplan_t *plan, const ismpc_region_t *r, double *lo_x,
                         double *hi_x, double *lo_y, double *hi_y)
{
    double cx, cy;
    const double c = fabs(cos(r->theta)), s = fabs(sin(r->theta));
    const double ex = c * r->half_x + s * r->half_y, ey = s * r->half_x + c * r->half_y;
    ismpc_timeline_center(plan, r, &cx, &cy);
    *lo_x = cx - ex;
    *hi_x = cx + ex;
    *lo_y = cy - ey;
    *hi_y = cy + ey;
}

double ismpc_timeline_violation(const ismpc_footplan_t *plan, long tick, double zx, double zy)
{
    ismpc_region_t r;
    double cx, cy, c, s, lx, ly, vx, vy;
    ismpc_timeline_region(plan, tick, &r);
    ismpc_timeline_center(plan, &r, &cx, &cy);
    c = cos(r.theta);
    s = sin(r.theta);
    lx = c * (zx - cx) + s * (zy - cy);
    ly = -s * (zx - cx) + c * (zy - cy);
    vx = fabs(lx) - r.half_x;
    vy = fabs(ly) - r.half_y;
    if (vx < 0.0)
        vx = 0.0;
    if (vy < 0.0)
        vy = 0.0;
    return vx > vy ? vx : vy;
}

int ismpc_timeline_support_code(const ismpc_footplan_t *plan, const ismpc_region_t *r)
{
    if (r->phase != ISMPC_PHASE_SS)
        return 0;
    return plan->step[r->support].foot == ISMPC_FOOT_LEFT ? 1 : 2;
}
