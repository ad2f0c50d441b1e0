/*
 * The gait generator from velocity commands (footsteps + IS-MPC with footstep variables + swing),
 * closed loop on the LIP, on the shipped scenarios. Each run asserts: every QP solved (no
 * fallback exists yet, so an unsolved QP ends the run); the predicted ZMP inside its region; KKT
 * residuals; every executed footstep inside the kinematic region (7) of its predecessor; step
 * durations equal to rule (1) at the step's start; the CoM bounded with respect to the ZMP; the
 * stop at the end brings the CoM to rest between the feet.
 */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ismpc.h"
#include "ismpc_test_util.h"

typedef struct {
    ismpc_footplan_t executed;
    ismpc_mpc_state_t last;
    int touchdowns;
    int swing_ticks;
    double max_swing_z;
    int restarts;
} gait_ctx_t;

static void keep(const ismpc_runner_t *r, const ismpc_runner_record_t *rec, void *vctx)
{
    gait_ctx_t *ctx = vctx;
    ctx->last = rec->state;
    ctx->touchdowns += rec->touchdown;
    if (rec->swing.swing_foot) {
        ctx->swing_ticks++;
        if (rec->swing.swing.pos[2] > ctx->max_swing_z)
            ctx->max_swing_z = rec->swing.swing.pos[2];
    }
    if (ismpc_runner_state(r) != ISMPC_RUN_RUNNING)
        ctx->executed = *ismpc_runner_plan(r);
}

/* Run a scenario file and check the invariants shared by every velocity-command run. */
static void run_walk(const char *file, ismpc_scenario_t *sc, gait_ctx_t *ctx)
{
    const ismpc_params_t *p = &sc->params;
    tu_run_t run;
    int j, k;
    char path[256];
    snprintf(path, sizeof path, "%s.scn", file);
    tu_load_scenario(sc, path);
    ck_assert_msg(tu_scenario_expected_end(path) == ISMPC_RUN_DONE, "%s: '# expect:' says it does not "
                  "finish", path);
    memset(ctx, 0, sizeof *ctx);
    tu_run(sc, &run, keep, ctx);
    ck_assert_msg(run.run_state == ISMPC_RUN_DONE, "%s ended '%s' at t = %g", file,
                  ismpc_run_state_str(run.run_state), run.end_t);
    ck_assert_msg(run.max_zmp_violation < 1e-8, "%s: ZMP leaves its region by %g m", file,
                  run.max_zmp_violation);
    ck_assert_msg(run.max_kkt < 1e-6, "%s: KKT residual %g", file, run.max_kkt);
    ck_assert_msg(run.max_com_minus_zmp[0] < 0.2 && run.max_com_minus_zmp[1] < 0.2,
                  "%s: |CoM - ZMP| reached (%g, %g)", file, run.max_com_minus_zmp[0],
                  run.max_com_minus_zmp[1]);
    ck_assert_msg(ctx->executed.count >= 6, "%s: only %d footsteps", file, ctx->executed.count);
    ck_assert_int_eq(ctx->touchdowns, ctx->executed.count - 2);
    ck_assert_msg(ctx->swing_ticks > 0 && fabs(ctx->max_swing_z - p->swing_height) < 1e-3,
                  "%s: swing apex %g m", file, ctx->max_swing_z);
    for (j = 2; j < ctx->executed.count; j++) {
        const ismpc_footstep_t *a = &ctx->executed.step[j - 1], *b = &ctx->executed.step[j];
        const double c = cos(a->theta), s = sin(a->theta);
        const double lx = c * (b->x - a->x) + s * (b->y - a->y);
        const double ly = -s * (b->x - a->x) + c * (b->y - a->y);
        const double side = b->foot == ISMPC_FOOT_LEFT ? 1.0 : -1.0;
        ck_assert_msg(b->foot != a->foot, "%s: footsteps %d and %d on the same foot", file, j - 1, j);
        /* kinematic region (7) of the predecessor */
        ck_assert_msg(fabs(lx) <= 0.5 * p->d_ax + 1e-8, "%s: footstep %d sagittal %g", file, j, lx);
        ck_assert_msg(fabs(ly - side * p->ell) <= 0.5 * p->d_ay + 1e-8, "%s: footstep %d coronal %g",
                      file, j, ly);
        if (j >= 3) {
            /* rule (1) at the step's start, to the sampling tick the timing is rounded to; a
             * step longer than the longest one (v = 0) follows a pause: a restart, counted */
            const double t0 = a->ss_tick * p->delta, t1 = b->ss_tick * p->delta;
            double v[3];
            if (t1 - t0 > ismpc_footsteps_step_duration(p, 0.0) + 1.01 * p->delta) {
                ctx->restarts++;
                continue;
            }
            ismpc_footsteps_velocity(sc->vel, sc->n_vel, t0, v);
            for (k = 0; k < sc->n_pause; k++)
                if (t0 >= sc->pause[k].t_start && t0 < sc->pause[k].t_end)
                    v[0] = v[1] = v[2] = 0.0; /* paused: the command counts as zero */
            ck_assert_msg(fabs((t1 - t0) - ismpc_footsteps_step_duration(p, hypot(v[0], v[1]))) <= 1.01 * p->delta,
                          "%s: step %d lasts %g s, rule (1) says %g s", file, j, t1 - t0,
                          ismpc_footsteps_step_duration(p, hypot(v[0], v[1])));
        }
    }
    ck_assert_msg(ctx->restarts <= sc->n_pause, "%s: %d steps break rule (1)", file, ctx->restarts);
    /* the stop: at rest, the CoM between the last two feet */
    {
        const ismpc_footstep_t *a = &ctx->executed.step[ctx->executed.count - 2];
        const ismpc_footstep_t *b = &ctx->executed.step[ctx->executed.count - 1];
        const double mx = 0.5 * (a->x + b->x), my = 0.5 * (a->y + b->y);
        ck_assert_msg(hypot(ctx->last.x[1], ctx->last.y[1]) < 2e-3, "%s: CoM still moving at %g m/s",
                      file, hypot(ctx->last.x[1], ctx->last.y[1]));
        ck_assert_msg(hypot(ctx->last.x[0] - mx, ctx->last.y[0] - my) < 0.5 * p->ell,
                      "%s: CoM at (%g, %g), feet centre (%g, %g)", file, ctx->last.x[0],
                      ctx->last.y[0], mx, my);
    }
}

/* NAO at 0.15 m/s: (7) caps its steps at d_ax / 2 = 0.05 m, so it walks at 0.10 m/s. */
START_TEST(nao_forward_is_capped_by_the_kinematic_region)
{
    ismpc_scenario_t *sc = malloc(sizeof *sc);
    gait_ctx_t *ctx = malloc(sizeof *ctx);
    int j, capped = 0;
    run_walk("nao_forward", sc, ctx);
    for (j = 3; j < ctx->executed.count - 1; j++) {
        const double dx = ctx->executed.step[j].x - ctx->executed.step[j - 1].x;
        if (fabs(dx - 0.05) < 1e-3)
            capped++;
    }
    ck_assert_msg(capped >= 5, "only %d steps at the 0.05 m cap", capped);
    /* template path end 0.75 m; the capped walk (and the 1 s start-up) covers about half */
    ck_assert_msg(ctx->last.x[0] > 0.3 && ctx->last.x[0] < 0.45, "CoM ends at x = %g", ctx->last.x[0]);
    free(ctx);
    free(sc);
}
END_TEST

/* Footsteps turn with the template path (the integral of omega over each step, to the rounding
 * of the step's times to the tick), within theta_max: tangent to the path on a circle. */
static void check_tangent(const char *file, const ismpc_scenario_t *sc, const gait_ctx_t *ctx)
{
    int j, turning = 0;
    for (j = 3; j < ctx->executed.count; j++) {
        const ismpc_footstep_t *a = &ctx->executed.step[j - 1], *b = &ctx->executed.step[j];
        const double t0 = a->ss_tick * sc->params.delta, t1 = b->ss_tick * sc->params.delta;
        const double zero[3] = {0.0, 0.0, 0.0};
        double v[3], turn[3];
        ismpc_footsteps_velocity(sc->vel, sc->n_vel, t0, v);
        if (v[2] == 0.0)
            continue;
        ismpc_footsteps_integrate(sc->vel, sc->n_vel, zero, t0, t1, turn);
        ck_assert_msg(fabs(ismpc_angle_diff(b->theta, a->theta) - turn[2]) <= 1e-9 + fabs(v[2]) * sc->params.delta,
                      "%s: footstep %d turns %g rad, path %g rad", file, j,
                      ismpc_angle_diff(b->theta, a->theta), turn[2]);
        ck_assert(fabs(ismpc_angle_diff(b->theta, a->theta)) <= sc->params.theta_max + 1e-12);
        turning++;
    }
    ck_assert_msg(turning >= 6, "%s: only %d turning steps", file, turning);
}

START_TEST(nao_circle_footsteps_are_tangent)
{
    ismpc_scenario_t *sc = malloc(sizeof *sc);
    gait_ctx_t *ctx = malloc(sizeof *ctx);
    run_walk("nao_circle", sc, ctx);
    check_tangent("nao_circle", sc, ctx);
    free(ctx);
    free(sc);
}
END_TEST

/* NAO paused from 3 s to 6 s: it finishes the step in progress, steps in place, stands, and
 * walks on after the pause through a new start. */
START_TEST(nao_pause_stops_and_resumes)
{
    ismpc_scenario_t *sc = malloc(sizeof *sc);
    gait_ctx_t *ctx = malloc(sizeof *ctx);
    int j, during = 0, after = 0;
    run_walk("nao_pause", sc, ctx);
    for (j = 2; j < ctx->executed.count; j++) {
        const double t = ctx->executed.step[j].land_tick * sc->params.delta;
        if (t > 4.5 && t < 7.0)
            during++;
        if (t >= 7.0)
            after++;
    }
    ck_assert_msg(during == 0, "%d footsteps land while paused", during);
    ck_assert_msg(after >= 3, "%d footsteps after the pause", after);
    ck_assert_int_eq(ctx->restarts, 1);
    free(ctx);
    free(sc);
}
END_TEST

/* NAO with footstep adaptation, standing with the feet ell apart about the origin; @return the
 * generator memory (free() it). */
static void *nao_standing(ismpc_params_t *p, ismpc_gait_start_t *start)
{
    void *mem;
    ck_assert_int_eq(ismpc_params_preset(p, "nao"), ISMPC_OK);
    p->beta = 1e4;
    memset(start, 0, sizeof *start);
    start->left[1] = 0.5 * p->ell;
    start->right[1] = -0.5 * p->ell;
    mem = malloc(ismpc_gait_work_size(p));
    ck_assert_ptr_nonnull(mem);
    return mem;
}

/* Step in place: with a zero command the robot starts, keeps stepping where it stands, and
 * stops through the gait when the flag is cleared. */
START_TEST(nao_steps_in_place_on_request)
{
    ismpc_params_t p;
    ismpc_gait_start_t start;
    ismpc_gait_output_t out;
    ismpc_mpc_state_t s, next;
    ismpc_velocity_segment_t zero = {0.0, 0.0, 0.0, 0.0};
    const ismpc_footstep_t *log;
    void *mem;
    ismpc_gait_t *g;
    long k;
    int j, n, touchdowns = 0, mode_after = -1;
    mem = nao_standing(&p, &start);
    ck_assert_int_eq(ismpc_gait_init(&g, mem, ismpc_gait_work_size(&p), &p, &start, NULL, 0), ISMPC_OK);
    ck_assert_int_eq(ismpc_gait_set_velocity(g, &zero, 1), ISMPC_OK);
    ck_assert_int_eq(ismpc_gait_set_step_in_place(g, 1), ISMPC_OK);
    ck_assert_int_eq(ismpc_gait_set_step_in_place(g, 2), ISMPC_ERR_ARG);
    memset(&s, 0, sizeof s);
    for (k = 0; k < 1200; k++) {
        if (k == 600)
            ck_assert_int_eq(ismpc_gait_set_step_in_place(g, 0), ISMPC_OK);
        ck_assert_int_eq(ismpc_gait_tick(g, k, &s, NULL, &next, NULL, &out), ISMPC_OK);
        ck_assert_msg(out.mpc.qp.status == ISMPC_QP_SOLVED, "tick %ld: QP %s", k,
                      ismpc_qp_result_str(out.mpc.qp.status));
        if (k < 600)
            touchdowns += out.touchdown;
        s = next;
        mode_after = out.mode;
    }
    ck_assert_msg(touchdowns >= 4, "%d in-place steps in 6 s", touchdowns);
    ck_assert_int_eq(mode_after, ISMPC_GAIT_STANDING);
    n = ismpc_gait_landed(g, &log);
    for (j = 0; j < n; j++)
        ck_assert_msg(fabs(log[j].x) < 0.01 && fabs(fabs(log[j].y) - 0.5 * p.ell) < 0.01,
                      "footstep %d at (%g, %g)", j, log[j].x, log[j].y);
    free(mem);
}
END_TEST

/* Commands arriving while walking (ismpc_gait_update_velocity): repeating the same command every
 * 0.2 s walks exactly as one command does; a zero command at 3 s stops the robot through the gait
 * without touching the step under way. */
static int walk_with_updates(double repeat, double stop_at, ismpc_footstep_t *steps, int cap)
{
    ismpc_params_t p;
    ismpc_gait_start_t start;
    ismpc_gait_output_t out;
    ismpc_mpc_state_t s, next;
    const ismpc_footstep_t *log;
    ismpc_velocity_segment_t cmd = {0.0, 0.1, 0.0, 0.0};
    void *mem;
    ismpc_gait_t *g;
    long k;
    int n, j;
    mem = nao_standing(&p, &start);
    ck_assert_int_eq(ismpc_gait_init(&g, mem, ismpc_gait_work_size(&p), &p, &start, NULL, 0), ISMPC_OK);
    ck_assert_int_eq(ismpc_gait_update_velocity(g, &cmd, 1), ISMPC_OK);
    memset(&s, 0, sizeof s);
    for (k = 0; k < 800; k++) {
        const double t = k * p.delta;
        if (repeat > 0.0 && k > 0 && k % lround(repeat / p.delta) == 0) {
            cmd.t = t;
            ck_assert_int_eq(ismpc_gait_update_velocity(g, &cmd, 1), ISMPC_OK);
        }
        if (stop_at > 0.0 && k == lround(stop_at / p.delta)) {
            ismpc_velocity_segment_t zero = {0.0, 0.0, 0.0, 0.0};
            zero.t = t;
            ck_assert_int_eq(ismpc_gait_update_velocity(g, &zero, 1), ISMPC_OK);
            repeat = 0.0;
        }
        ck_assert_int_eq(ismpc_gait_tick(g, k, &s, NULL, &next, NULL, &out), ISMPC_OK);
        ck_assert_msg(out.mpc.qp.status == ISMPC_QP_SOLVED, "tick %ld: QP %s", k,
                      ismpc_qp_result_str(out.mpc.qp.status));
        s = next;
    }
    n = ismpc_gait_landed(g, &log);
    ck_assert_int_le(n, cap);
    for (j = 0; j < n; j++)
        steps[j] = log[j];
    if (stop_at > 0.0)
        ck_assert_int_eq(out.mode, ISMPC_GAIT_STANDING);
    free(mem);
    return n;
}

START_TEST(nao_commands_while_walking)
{
    static ismpc_footstep_t once[ISMPC_GAIT_LOG], repeated[ISMPC_GAIT_LOG], stopped[ISMPC_GAIT_LOG];
    int n1, n2, n3, j;
    ismpc_velocity_segment_t bad[2] = {{1.0, 0, 0, 0}, {1.0, 0, 0, 0}};
    n1 = walk_with_updates(0.0, 0.0, once, ISMPC_GAIT_LOG);
    n2 = walk_with_updates(0.2, 0.0, repeated, ISMPC_GAIT_LOG);
    ck_assert_int_ge(n1, 10);
    ck_assert_int_eq(n1, n2);
    for (j = 0; j < n1; j++)
        ck_assert_msg(once[j].x == repeated[j].x && once[j].y == repeated[j].y &&
                      once[j].land_tick == repeated[j].land_tick,
                      "footstep %d differs with repeated commands", j);
    n3 = walk_with_updates(0.2, 3.0, stopped, ISMPC_GAIT_LOG);
    /* the footsteps down by the stop are the same; the robot stops within two steps */
    for (j = 0; j < n3 && stopped[j].land_tick <= 300; j++)
        ck_assert(stopped[j].x == once[j].x && stopped[j].y == once[j].y);
    ck_assert_int_le(n3, j + 3);
    ck_assert_int_lt(n3, n1);
    {
        ismpc_params_t p;
        ismpc_gait_start_t start;
        void *mem;
        ismpc_gait_t *g;
        ismpc_params_preset(&p, "nao");
        memset(&start, 0, sizeof start);
        mem = malloc(ismpc_gait_work_size(&p));
        ck_assert_int_eq(ismpc_gait_init(&g, mem, ismpc_gait_work_size(&p), &p, &start, NULL, 0), ISMPC_OK);
        ck_assert_int_eq(ismpc_gait_update_velocity(g, bad, 2), ISMPC_ERR_ARG);
        ck_assert_int_eq(ismpc_gait_update_velocity(g, bad, 0), ISMPC_ERR_ARG);
        bad[1].t = 2.0;
        bad[1].vx = NAN;
        ck_assert_int_eq(ismpc_gait_update_velocity(g, bad, 2), ISMPC_ERR_NUMERIC);
        free(mem);
    }
}
END_TEST

/* A velocity command that changes abruptly, at any phase of the gait (no preview, as a command
 * reaches ismpcd): NAO walking backward at 0.2 m/s is sent forward 0.05 m/s at each tick over more
 * than a step. Every QP solves with the hard stability constraint. A change that arrives in a
 * double support leaves the timing of the step lifting at its end as it was (the footsteps'
 * touchdown ticks of the plan before the change); once single support has begun, the next
 * steps are re-timed at once. */
START_TEST(nao_command_change_at_any_phase)
{
    ismpc_params_t p;
    ismpc_gait_start_t start;
    ismpc_gait_output_t out;
    ismpc_mpc_state_t s, next;
    void *mem;
    ismpc_gait_t *g;
    long k, k0;
    int in_ds = 0;
    mem = nao_standing(&p, &start);
    for (k0 = 600; k0 < 600 + lround(1.2 * p.Ts_bar / p.delta); k0++) {
        ismpc_velocity_segment_t back = {0.0, -0.2, 0.0, 0.0}, fwd = {0.0, 0.05, 0.0, 0.0};
        long land_before = -1;
        ck_assert_int_eq(ismpc_gait_init(&g, mem, ismpc_gait_work_size(&p), &p, &start, NULL, 0), ISMPC_OK);
        ck_assert_int_eq(ismpc_gait_update_velocity(g, &back, 1), ISMPC_OK);
        memset(&s, 0, sizeof s);
        for (k = 0; k < k0 + 300; k++) {
            if (k == k0) {
                const ismpc_footplan_t *fp = ismpc_gait_plan(g);
                ck_assert_int_eq(fp->count > 2, 1);
                if (fp->step[1].ss_tick >= k) { /* in a double support: the next landing stays */
                    land_before = fp->step[2].land_tick;
                    in_ds++;
                }
                fwd.t = k * p.delta;
                ck_assert_int_eq(ismpc_gait_update_velocity(g, &fwd, 1), ISMPC_OK);
            }
            ck_assert_int_eq(ismpc_gait_tick(g, k, &s, NULL, &next, NULL, &out), ISMPC_OK);
            ck_assert_msg(out.mpc.hard_status == ISMPC_QP_SOLVED,
                          "command changed at tick %ld: hard QP %s at tick %ld", k0,
                          ismpc_qp_result_str(out.mpc.hard_status), k);
            if (k == k0 && land_before >= 0)
                ck_assert_msg(ismpc_gait_plan(g)->step[2].land_tick == land_before,
                              "command changed in a double support at tick %ld: the next touchdown "
                              "moved from tick %ld to %ld", k0, land_before,
                              ismpc_gait_plan(g)->step[2].land_tick);
            s = next;
        }
    }
    ck_assert_msg(in_ds > 0, "the scan met no double support");
    free(mem);
}
END_TEST

/* A stop at any phase of the gait: NAO walking at 0.1 m/s is paused at each tick over more than
 * a step (lift-offs included), with and without the stop announced ahead in the profile; the step
 * in progress lands, one last step follows, every QP is solved with the hard stability
 * constraint, and the robot ends standing. The same scan for stepping in place, whose zero
 * command starts at ismpc_gait_step_boundary(). */
START_TEST(nao_pause_at_any_phase)
{
    ismpc_params_t p;
    ismpc_gait_start_t start;
    ismpc_gait_output_t out;
    ismpc_mpc_state_t s, next;
    void *mem;
    ismpc_gait_t *g;
    long k, k0;
    mem = nao_standing(&p, &start);
    for (k0 = 250; k0 < 250 + lround(1.2 * p.Ts_bar / p.delta); k0++) {
        /* odd k0: the stop is also announced in the profile ahead (a preview), as ismpc-cmd
         * sends it, and the pause comes when it is due */
        ismpc_velocity_segment_t profile[2] = {{0.0, 0.1, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0}};
        profile[1].t = k0 * p.delta;
        ck_assert_int_eq(ismpc_gait_init(&g, mem, ismpc_gait_work_size(&p), &p, &start, NULL, 0), ISMPC_OK);
        ck_assert_int_eq(ismpc_gait_update_velocity(g, profile, k0 % 2 ? 2 : 1), ISMPC_OK);
        memset(&s, 0, sizeof s);
        for (k = 0; k < k0 + 300; k++) {
            if (k == k0)
                ck_assert_int_eq(ismpc_gait_set_paused(g, 1), ISMPC_OK);
            ck_assert_int_eq(ismpc_gait_tick(g, k, &s, NULL, &next, NULL, &out), ISMPC_OK);
            ck_assert_msg(out.mpc.qp.status == ISMPC_QP_SOLVED, "paused at tick %ld: QP %s at tick %ld",
                          k0, ismpc_qp_result_str(out.mpc.qp.status), k);
            s = next;
        }
        ck_assert_msg(out.mode == ISMPC_GAIT_STANDING, "paused at tick %ld: not standing 3 s later", k0);
        ck_assert_msg(hypot(s.x[1], s.y[1]) < 1e-3, "paused at tick %ld: CoM at %g m/s", k0,
                      hypot(s.x[1], s.y[1]));
    }
    /* step in place, its zero command from the next step boundary on (as ismpcd does) */
    for (k0 = 250; k0 < 250 + lround(1.2 * p.Ts_bar / p.delta); k0++) {
        ismpc_velocity_segment_t walk = {0.0, 0.1, 0.0, 0.0}, zero = {0.0, 0.0, 0.0, 0.0};
        ck_assert_int_eq(ismpc_gait_init(&g, mem, ismpc_gait_work_size(&p), &p, &start, NULL, 0), ISMPC_OK);
        ck_assert_int_eq(ismpc_gait_update_velocity(g, &walk, 1), ISMPC_OK);
        memset(&s, 0, sizeof s);
        for (k = 0; k < k0 + 300; k++) {
            if (k == k0) {
                zero.t = ismpc_gait_step_boundary(g, k * p.delta);
                ck_assert(zero.t >= k * p.delta);
                ck_assert_int_eq(ismpc_gait_update_velocity(g, &zero, 1), ISMPC_OK);
                ck_assert_int_eq(ismpc_gait_set_step_in_place(g, 1), ISMPC_OK);
            }
            ck_assert_int_eq(ismpc_gait_tick(g, k, &s, NULL, &next, NULL, &out), ISMPC_OK);
            ck_assert_msg(out.mpc.qp.status == ISMPC_QP_SOLVED, "step in place from tick %ld: QP %s at tick %ld",
                          k0, ismpc_qp_result_str(out.mpc.qp.status), k);
            s = next;
        }
        ck_assert_msg(out.mode == ISMPC_GAIT_WALKING, "step in place from tick %ld: not stepping 3 s later", k0);
    }
    free(mem);
}
END_TEST

/* Resume at any phase of a pause: the step under way keeps the touchdown the pause gave it (the
 * walking command's shorter rule-(1) step would put it in the past), and every QP solves, also when
 * the profile turned to zero while paused (a stop sent during the pause). */
START_TEST(nao_resume_at_any_phase)
{
    ismpc_params_t p;
    ismpc_gait_start_t start;
    ismpc_gait_output_t out;
    ismpc_mpc_state_t s, next;
    void *mem;
    ismpc_gait_t *g;
    const long k_pause = 250;
    long k, k1;
    mem = nao_standing(&p, &start);
    for (k1 = k_pause + 2; k1 < k_pause + lround(2.0 * p.Ts_bar / p.delta); k1 += 3) {
        int variant;
        for (variant = 0; variant < 2; variant++) {
            /* variant 1: a zero command from two ticks before the resume */
            ismpc_velocity_segment_t profile[2] = {{0.0, 0.1, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0}};
            long land_before = -1;
            profile[1].t = (k1 - 2) * p.delta;
            ck_assert_int_eq(ismpc_gait_init(&g, mem, ismpc_gait_work_size(&p), &p, &start, NULL, 0), ISMPC_OK);
            ck_assert_int_eq(ismpc_gait_update_velocity(g, profile, 1), ISMPC_OK);
            memset(&s, 0, sizeof s);
            for (k = 0; k < k1 + 400; k++) {
                const ismpc_footplan_t *plan = ismpc_gait_plan(g);
                if (k < k_pause) {
                    /* a command heartbeat every tick (as ismpcd gets them): a full profile */
                    ismpc_velocity_segment_t beat = profile[0];
                    beat.t = k * p.delta;
                    ck_assert_int_eq(ismpc_gait_update_velocity(g, &beat, 1), ISMPC_OK);
                }
                if (k == k_pause)
                    ck_assert_int_eq(ismpc_gait_set_paused(g, 1), ISMPC_OK);
                if (variant == 1 && k == k1 - 2)
                    ck_assert_int_eq(ismpc_gait_update_velocity(g, &profile[1], 1), ISMPC_OK);
                if (k == k1) {
                    /* the step under way: its single support (swing) has begun */
                    land_before = plan->count > 2 && plan->step[1].ss_tick < k ? plan->step[2].land_tick : -1;
                    ck_assert_int_eq(ismpc_gait_set_paused(g, 0), ISMPC_OK);
                }
                ck_assert_int_eq(ismpc_gait_tick(g, k, &s, NULL, &next, NULL, &out), ISMPC_OK);
                ck_assert_msg(out.mpc.qp.status == ISMPC_QP_SOLVED,
                              "resumed at tick %ld (variant %d): QP %s at tick %ld", k1, variant,
                              ismpc_qp_result_str(out.mpc.qp.status), k);
                /* resumed while the in-place step was under way, with the walking command: that
                 * step is not a last step, the walk goes on without standing and restarting */
                if (variant == 0 && land_before > k1 && k > k1)
                    ck_assert_msg(out.mode == ISMPC_GAIT_WALKING, "resumed at tick %ld: mode %d at tick %ld",
                                  k1, out.mode, k);
                if (k == k1 && land_before > k && plan->count > 2)
                    ck_assert_msg(plan->step[2].land_tick == land_before,
                                  "resumed at tick %ld: the step under way lands at tick %ld, was %ld",
                                  k1, plan->step[2].land_tick, land_before);
                s = next;
            }
            if (variant == 1)
                ck_assert_msg(out.mode == ISMPC_GAIT_STANDING, "resumed at tick %ld: not standing", k1);
        }
    }
    free(mem);
}
END_TEST

/* HRP-4 at 0.1 then 0.3 m/s (Figs. 15-16): longer and quicker steps, then a stop. */
START_TEST(hrp4_speedup_lengthens_and_quickens_steps)
{
    ismpc_scenario_t *sc = malloc(sizeof *sc);
    gait_ctx_t *ctx = malloc(sizeof *ctx);
    int j, slow = 0, fast = 0;
    run_walk("hrp4_speedup", sc, ctx);
    for (j = 3; j < ctx->executed.count - 1; j++) {
        const ismpc_footstep_t *a = &ctx->executed.step[j - 1], *b = &ctx->executed.step[j];
        const double T = (b->ss_tick - a->ss_tick) * sc->params.delta;
        if (fabs(T - 1.0) < 0.011)
            slow++; /* rule (1) at 0.1 m/s: 1.0 s steps */
        if (fabs(T - 0.5) < 0.011)
            fast++; /* at 0.3 m/s: 0.5 s steps, 0.15 m long (the d_ax / 2 cap) */
    }
    ck_assert_msg(slow >= 3 && fast >= 8, "%d slow and %d fast steps", slow, fast);
    /* the template path ends at x = 2.0 m; the start-up second and the stop cost about 0.1 m */
    ck_assert_msg(fabs(ctx->last.x[0] - 2.0) < 0.2, "CoM ends at x = %g", ctx->last.x[0]);
    free(ctx);
    free(sc);
}
END_TEST

/* The CoM's end against the template path's end (2), integrated over the whole command. The
 * robot walks the path's shape from its own feet, so it lags by about the start-up (T_init_ds
 * plus the first single support) and, where (7) caps the steps (NAO's d_ax, the lateral d_ay),
 * by the shortfall; the bounds below are the measured distances plus a margin, per scenario. */
static void check_end(const char *file, const ismpc_scenario_t *sc, const gait_ctx_t *ctx, double tol)
{
    const double zero[3] = {0.0, 0.0, 0.0};
    double end[3];
    ismpc_footsteps_integrate(sc->vel, sc->n_vel, zero, 0.0, sc->duration, end);
    ck_assert_msg(hypot(ctx->last.x[0] - end[0], ctx->last.y[0] - end[1]) < tol,
                  "%s: CoM ends at (%g, %g), template path at (%g, %g)", file, ctx->last.x[0],
                  ctx->last.y[0], end[0], end[1]);
}

typedef struct {
    const char *file;
    double end_tol; /* m */
} walk_case_t;

static const walk_case_t NAO_CASES[] = {
    {"nao_forward_backward", 0.15}, /* back at the start: the lag cancels */
    {"nao_l", 0.45},                /* d_ax caps the forward steps, d_ay the lateral ones */
    {"nao_diagonal", 0.15},
    {"nao_rotate", 0.05},
};

static const walk_case_t HRP4_CASES[] = {
    {"hrp4_forward_backward", 0.25},
    {"hrp4_l", 0.8},        /* lateral steps capped at d_ay / 2 = 0.035 m beyond ell */
    {"hrp4_circle", 0.2},
    {"hrp4_diagonal", 0.55}, /* the lateral half of the motion is capped likewise */
    {"hrp4_rotate", 0.05},
    {"hrp4_cusp", 0.35},
};

static void walk_case(const walk_case_t *c)
{
    ismpc_scenario_t *sc = malloc(sizeof *sc);
    gait_ctx_t *ctx = malloc(sizeof *ctx);
    int j;
    run_walk(c->file, sc, ctx);
    check_end(c->file, sc, ctx, c->end_tol);
    if (strstr(c->file, "diagonal") || strstr(c->file, "forward_backward") || strstr(c->file, "_l")) {
        /* no omega: every footstep keeps the initial heading */
        for (j = 0; j < ctx->executed.count; j++)
            ck_assert_msg(fabs(ctx->executed.step[j].theta) < 1e-12, "%s: footstep %d turned to %g",
                          c->file, j, ctx->executed.step[j].theta);
    }
    if (strstr(c->file, "circle"))
        check_tangent(c->file, sc, ctx);
    if (strstr(c->file, "rotate")) {
        /* in place: the feet stay near the start and turn, with the longest steps (v = 0) */
        const ismpc_footstep_t *last = &ctx->executed.step[ctx->executed.count - 1];
        for (j = 0; j < ctx->executed.count; j++)
            ck_assert(hypot(ctx->executed.step[j].x, ctx->executed.step[j].y) < 0.1 + sc->params.ell);
        ck_assert_msg(fabs(last->theta) > 1.0, "%s: turned only %g rad", c->file, last->theta);
    }
    if (strstr(c->file, "cusp")) {
        /* two quarter turns, then straight: the last footsteps face backwards (theta = pi) */
        const ismpc_footstep_t *last = &ctx->executed.step[ctx->executed.count - 1];
        ck_assert_msg(fabs(last->theta - 3.14159265358979) < sc->params.theta_max,
                      "%s: ends facing %g rad", c->file, last->theta);
    }
    free(ctx);
    free(sc);
}

START_TEST(nao_walks)
{
    walk_case(&NAO_CASES[_i]);
}
END_TEST

START_TEST(hrp4_walks)
{
    walk_case(&HRP4_CASES[_i]);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("gait");
    TCase *tc = tcase_create("nao");
    TCase *tl = tcase_create("hrp4");
    tcase_add_test(tc, nao_forward_is_capped_by_the_kinematic_region);
    tcase_add_test(tc, nao_circle_footsteps_are_tangent);
    tcase_add_test(tc, nao_pause_stops_and_resumes);
    tcase_add_test(tc, nao_steps_in_place_on_request);
    tcase_add_test(tc, nao_commands_while_walking);
    tcase_add_test(tc, nao_command_change_at_any_phase);
    tcase_add_test(tc, nao_pause_at_any_phase);
    tcase_add_test(tc, nao_resume_at_any_phase);
    tcase_add_loop_test(tc, nao_walks, 0, (int)(sizeof NAO_CASES / sizeof NAO_CASES[0]));
    tcase_add_test(tl, hrp4_speedup_lengthens_and_quickens_steps);
    tcase_add_loop_test(tl, hrp4_walks, 0, (int)(sizeof HRP4_CASES / sizeof HRP4_CASES[0]));
    tcase_set_tags(tl, "long");
    suite_add_tcase(s, tc);
    suite_add_tcase(s, tl);
    return tu_run_suite(s);
}
