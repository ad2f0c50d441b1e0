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
 * Standing on footsteps a and b (the initial and the final double support): the rectangle
 * bounding both feet's ZMP regions, in b's orientation, centred between them (the paper's larger
 * initial region, Fig. 8). For staggered feet it reaches beyond the hull of the two d_z boxes; it
 * stays well inside the soles' support polygon for the staggers a stop leaves (a last step adapted
 * by a few cm). A rectangle inside the hull of the d_z boxes (a thin strip between staggered feet)
 * made closed-loop stops infeasible on the simulated robots (lib/README.md, Notes).
 */
static void standing_region(const ismpc_footplan_t *plan, int a, int b, ismpc_region_t *r)
{
    const ismpc_footstep_t *fa = &plan->step[a], *fb = &plan->step[b];
    const double c = cos(fb->theta), s = sin(fb->theta);
    const double dx = fb->x - fa->x, dy = fb->y - fa->y;
    r->j0 = a;
    r->j1 = b;
    r->w0 = 0.5;
    r->w1 = 0.5;
    r->theta = fb->theta;
    r->half_x = 0.5 * plan->d_zx + 0.5 * fabs(c * dx + s * dy);
    r->half_y = 0.5 * plan->d_zy + 0.5 * fabs(-s * dx + c * dy);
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
