#include "ismpc_swing.h"

#include <math.h>

ismpc_swing_settings_t ismpc_swing_settings_default(void)
{
    ismpc_swing_settings_t s;
    s.apex_height = ISMPC_SWING_DEFAULT_APEX_HEIGHT;
    return s;
}

static int settings_ok(const ismpc_swing_settings_t *s)
{
    return isfinite(s->apex_height) && s->apex_height > 0.0;
}

static int pose_finite(const ismpc_swing_pose_t *p)
{
    return isfinite(p->x) && isfinite(p->y) && isfinite(p->yaw);
}

static int step_ok(const ismpc_swing_step_t *st)
{
    return pose_finite(&st->lift) && pose_finite(&st->land) && isfinite(st->t_lift) &&
           isfinite(st->t_land) && st->t_land > st->t_lift && isfinite(st->t_land - st->t_lift);
}

/* Wrap to (-pi, pi]. */
static double wrap_angle(double a)
{
    return ismpc_angle_diff(a, 0.0);
}

/* The foot at rest on the ground at pose p. */
static void rest(const ismpc_swing_pose_t *p, double progress, ismpc_swing_ref_t *ref)
{
    int i;
    ref->pos[0] = p->x;
    ref->pos[1] = p->y;
    ref->pos[2] = 0.0;
    for (i = 0; i < 3; i++) {
        ref->vel[i] = 0.0;
        ref->acc[i] = 0.0;
    }
    ref->yaw = wrap_angle(p->yaw);
    ref->yaw_rate = 0.0;
    ref->yaw_acc = 0.0;
    ref->progress = progress;
}

static void eval_valid(double apex, const ismpc_swing_step_t *st, double t, ismpc_swing_ref_t *ref)
{
    const double T = st->t_land - st->t_lift;
    const double dx = st->land.x - st->lift.x, dy = st->land.y - st->lift.y;
    const double dyaw = ismpc_angle_diff(st->land.yaw, st->lift.yaw);
    double tau, u, s, ds, dds, z, dz, ddz;
    if (t <= st->t_lift) {
        rest(&st->lift, 0.0, ref);
        return;
    }
    if (t >= st->t_land) {
        rest(&st->land, 1.0, ref);
        return;
    }
    tau = (t - st->t_lift) / T;
    u = tau * (1.0 - tau);
    /* s = 10 tau^3 - 15 tau^4 + 6 tau^5; s' = 30 u^2; s'' = 60 u (1 - 2 tau) (d/dtau) */
    s = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
    ds = 30.0 * u * u / T;
    dds = 60.0 * u * (1.0 - 2.0 * tau) / (T * T);
    /* z = 64 h u^3; z' = 192 h u^2 (1 - 2 tau); z'' = 384 h u (1 - 5 u) (d/dtau) */
    z = 64.0 * apex * u * u * u;
    dz = 192.0 * apex * u * u * (1.0 - 2.0 * tau) / T;
    ddz = 384.0 * apex * u * (1.0 - 5.0 * u) / (T * T);
    ref->pos[0] = st->lift.x + s * dx;
    ref->pos[1] = st->lift.y + s * dy;
    ref->pos[2] = z;
    ref->vel[0] = ds * dx;
    ref->vel[1] = ds * dy;
    ref->vel[2] = dz;
    ref->acc[0] = dds * dx;
    ref->acc[1] = dds * dy;
    ref->acc[2] = ddz;
    ref->yaw = wrap_angle(st->lift.yaw + s * dyaw);
    ref->yaw_rate = ds * dyaw;
    ref->yaw_acc = dds * dyaw;
    ref->progress = tau;
}

ismpc_status ismpc_swing_eval(const ismpc_swing_settings_t *settings, const ismpc_swing_step_t *step,
                              double t, ismpc_swing_ref_t *ref)
{
    const ismpc_swing_settings_t def = ismpc_swing_settings_default();
    if (!settings)
        settings = &def;
    if (!step || !ref || !isfinite(t) || !step_ok(step))
        return ISMPC_ERR_ARG;
    if (!settings_ok(settings))
        return ISMPC_ERR_PARAM;
    eval_valid(settings->apex_height, step, t, ref);
    return ISMPC_OK;
}

static ismpc_swing_pose_t footstep_pose(const ismpc_footstep_t *f)
{
    ismpc_swing_pose_t p;
    p.x = f->x;
    p.y = f->y;
    p.yaw = f->theta;
    return p;
}

static void clear_ref(ismpc_swing_ref_t *r)
{
    int i;
    for (i = 0; i < 3; i++) {
        r->pos[i] = 0.0;
        r->vel[i] = 0.0;
        r->acc[i] = 0.0;
    }
    r->yaw = 0.0;
    r->yaw_rate = 0.0;
    r->yaw_acc = 0.0;
    r->progress = 0.0;
}

ismpc_status ismpc_swing_from_plan(const ismpc_footplan_t *plan, long tick, double delta,
                                   const ismpc_swing_settings_t *settings, ismpc_swing_plan_ref_t *out)
{
    const ismpc_swing_settings_t def = ismpc_swing_settings_default();
    ismpc_swing_plan_ref_t res;
    ismpc_region_t r;
    int j;
    if (!settings)
        settings = &def;
    if (!plan || !out || !isfinite(delta) || !(delta > 0.0) || plan->count < 2 ||
        plan->count > ISMPC_MAX_FOOTSTEPS)
        return ISMPC_ERR_ARG;
    if (!settings_ok(settings))
        return ISMPC_ERR_PARAM;
    if (tick < 0)
        tick = 0;
    ismpc_timeline_region(plan, tick, &r);
    res.phase = r.phase;
    res.swing_foot = 0;
    res.swing_from = -1;
    res.swing_to = -1;
    res.stance = -1;
    res.stance_foot = 0;
    res.stance_pose.x = res.stance_pose.y = res.stance_pose.yaw = 0.0;
    res.step.lift = res.stance_pose;
    res.step.land = res.stance_pose;
    res.step.t_lift = res.step.t_land = 0.0;
    clear_ref(&res.swing);
    /* single support on footstep j < count - 1 (the timeline never gives SS on the last one) */
    if (r.phase == ISMPC_PHASE_SS && r.support >= 1 && r.support + 1 < plan->count) {
        const ismpc_footstep_t *from, *to, *on;
        j = r.support;
        from = &plan->step[j - 1];
        on = &plan->step[j];
        to = &plan->step[j + 1];
        res.swing_foot = from->foot;
        res.swing_from = j - 1;
        res.swing_to = j + 1;
        res.stance = j;
        res.stance_foot = on->foot;
        res.stance_pose = footstep_pose(on);
        res.step.lift = footstep_pose(from);
        res.step.land = footstep_pose(to);
        res.step.t_lift = (double)on->ss_tick * delta;
        res.step.t_land = (double)to->land_tick * delta;
        if (!step_ok(&res.step) || !pose_finite(&res.stance_pose))
            return ISMPC_ERR_ARG;
        eval_valid(settings->apex_height, &res.step, (double)tick * delta, &res.swing);
    }
    *out = res;
    return ISMPC_OK;
}
