/* ismpcd's input checks: commands rejected or clamped with the right fault code; states out of
 * order, jumping, from the future, starting a new epoch, non-finite or beyond the robot's bounds;
 * the finite check of plans; quaternion yaw; messages lost, from the gaps in their seq. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "ismpc_seq_gap.h"
#include "ismpc_status_t.h"
#include "ismpc_test_util.h"
#include "ismpcd_input.h"
#include "ismpcd_plan.h"

static ismpc_gait_command_t walk(double vx, double vy, double omega)
{
    ismpc_gait_command_t m;
    memset(&m, 0, sizeof m);
    m.mode = ISMPC_GAIT_COMMAND_T_MODE_WALK;
    m.vx = vx;
    m.vy = vy;
    m.omega = omega;
    m.seq = 7;
    return m;
}

START_TEST(valid_command_with_preview)
{
    ismpcd_limits_t lim;
    ismpcd_command_t c;
    ismpc_gait_command_t m = walk(0.1, -0.02, 0.1);
    ck_assert_int_eq(ismpcd_limits_for("nao", &lim), 0);
    m.num_segments = 2;
    m.seg_start[0] = 1.0;
    m.seg_vx[0] = 0.05;
    m.seg_start[1] = 2.5;
    ck_assert_int_eq(ismpcd_check_command(&m, &lim, &c), ISMPC_STATUS_T_FAULT_NONE);
    ck_assert_int_eq(c.n_seg, 3);
    ck_assert(c.seg[0].t == 0.0 && c.seg[0].vx == 0.1 && c.seg[0].vy == -0.02 && c.seg[0].omega == 0.1);
    ck_assert(c.seg[1].t == 1.0 && c.seg[1].vx == 0.05);
    ck_assert(c.seg[2].t == 2.5 && c.seg[2].vx == 0.0);
    ck_assert_int_eq((int)c.seq, 7);
}
END_TEST

START_TEST(bad_commands_are_rejected_and_kept_out)
{
    ismpcd_limits_t lim;
    ismpcd_command_t c, before;
    ismpc_gait_command_t m;
    ck_assert_int_eq(ismpcd_limits_for("hrp4", &lim), 0);
    memset(&c, 0x5a, sizeof c);
    before = c;
    m = walk(NAN, 0, 0);
    ck_assert_int_eq(ismpcd_check_command(&m, &lim, &c), ISMPC_STATUS_T_FAULT_CMD_NONFINITE);
    m = walk(0, INFINITY, 0);
    ck_assert_int_eq(ismpcd_check_command(&m, &lim, &c), ISMPC_STATUS_T_FAULT_CMD_NONFINITE);
    m = walk(0, 0, -INFINITY);
    ck_assert_int_eq(ismpcd_check_command(&m, &lim, &c), ISMPC_STATUS_T_FAULT_CMD_NONFINITE);
    m = walk(0.1, 0, 0);
    m.mode = 0;
    ck_assert_int_eq(ismpcd_check_command(&m, &lim, &c), ISMPC_STATUS_T_FAULT_CMD_BAD_MODE);
    m.mode = 9;
    ck_assert_int_eq(ismpcd_check_command(&m, &lim, &c), ISMPC_STATUS_T_FAULT_CMD_BAD_MODE);
    m.mode = -3;
    ck_assert_int_eq(ismpcd_check_command(&m, &lim, &c), ISMPC_STATUS_T_FAULT_CMD_BAD_MODE);
    m = walk(0.1, 0, 0);
    m.num_segments = 9;
    ck_assert_int_eq(ismpcd_check_command(&m, &lim, &c), ISMPC_STATUS_T_FAULT_CMD_BAD_MODE);
    m.num_segments = -1;
    ck_assert_int_eq(ismpcd_check_command(&m, &lim, &c), ISMPC_STATUS_T_FAULT_CMD_BAD_MODE);
    m.num_segments = 2;
    m.seg_start[0] = 1.0;
    m.seg_start[1] = 1.0; /* not increasing */
    ck_assert_int_eq(ismpcd_check_command(&m, &lim, &c), ISMPC_STATUS_T_FAULT_CMD_BAD_MODE);
    m.seg_start[1] = 2.0;
    m.seg_vy[1] = NAN;
    ck_assert_int_eq(ismpcd_check_command(&m, &lim, &c), ISMPC_STATUS_T_FAULT_CMD_NONFINITE);
    ck_assert(memcmp(&c, &before, sizeof c) == 0);
}
END_TEST

START_TEST(huge_and_negative_velocities_are_clamped)
{
    ismpcd_limits_t lim;
    ismpcd_command_t c;
    ismpc_gait_command_t m = walk(1e9, -1e9, 3.0);
    ck_assert_int_eq(ismpcd_limits_for("nao", &lim), 0);
    ck_assert_int_eq(ismpcd_check_command(&m, &lim, &c), ISMPC_STATUS_T_FAULT_CMD_CLAMPED);
    ck_assert(c.seg[0].vx == lim.vx_max && c.seg[0].vy == -lim.vy_max && c.seg[0].omega == lim.omega_max);
    m = walk(-0.05, 0, 0); /* backwards within the limits: accepted as it is */
    ck_assert_int_eq(ismpcd_check_command(&m, &lim, &c), ISMPC_STATUS_T_FAULT_NONE);
    ck_assert(c.seg[0].vx == -0.05);
    m = walk(-5.0, 0, 0);
    ck_assert_int_eq(ismpcd_check_command(&m, &lim, &c), ISMPC_STATUS_T_FAULT_CMD_CLAMPED);
    ck_assert(c.seg[0].vx == -lim.vx_max);
    /* the preview is clamped too */
    m = walk(0.1, 0, 0);
    m.num_segments = 1;
    m.seg_start[0] = 0.5;
    m.seg_omega[0] = -40.0;
    ck_assert_int_eq(ismpcd_check_command(&m, &lim, &c), ISMPC_STATUS_T_FAULT_CMD_CLAMPED);
    ck_assert(c.seg[1].omega == -lim.omega_max);
    ck_assert_int_eq(ismpcd_limits_for("atlas", &lim), -1);
}
END_TEST

START_TEST(stop_pause_and_step_in_place_carry_no_velocity)
{
    ismpcd_limits_t lim;
    ismpcd_command_t c;
    ismpc_gait_command_t m = walk(0.1, 0.0, 0.0);
    int mode;
    ck_assert_int_eq(ismpcd_limits_for("nao", &lim), 0);
    for (mode = ISMPC_GAIT_COMMAND_T_MODE_STOP; mode <= ISMPC_GAIT_COMMAND_T_MODE_STEP_IN_PLACE; mode++) {
        m.mode = (int8_t)mode;
        m.num_segments = 1;
        m.seg_start[0] = 1.0;
        m.seg_vx[0] = 0.1;
        ck_assert_int_eq(ismpcd_check_command(&m, &lim, &c), ISMPC_STATUS_T_FAULT_NONE);
        ck_assert_int_eq(c.mode, mode);
        ck_assert_int_eq(c.n_seg, 1);
        ck_assert(c.seg[0].vx == 0.0 && c.seg[0].vy == 0.0 && c.seg[0].omega == 0.0);
    }
}
END_TEST

static ismpc_robot_state_t state_at(int64_t utime, double x)
{
    ismpc_robot_state_t s;
    memset(&s, 0, sizeof s);
    s.utime = utime;
    s.seq = utime / 10000;
    s.com_pos[0] = x;
    s.com_pos[2] = 0.23;
    s.lfoot_quat[0] = s.rfoot_quat[0] = s.torso_quat[0] = 1.0;
    s.lfoot_pos[1] = 0.05;
    s.rfoot_pos[1] = -0.05;
    s.torso_pos[2] = 0.33;
    s.contact[0] = s.contact[1] = 1;
    s.support = ISMPC_ROBOT_STATE_T_SUPPORT_DOUBLE;
    return s;
}

static ismpcd_bounds_t nao_bounds(void)
{
    ismpc_params_t p;
    ismpcd_bounds_t b;
    ismpc_params_preset(&p, "nao");
    ismpcd_bounds_for(&p, &b);
    return b;
}

START_TEST(states_in_order_jumps_and_backwards)
{
    ismpcd_state_track_t tr;
    ismpc_robot_state_t s;
    const ismpcd_bounds_t b = nao_bounds();
    memset(&tr, 0, sizeof tr);
    s = state_at(0, 0.0);
    ck_assert_int_eq(ismpcd_check_state(&tr, &s, &b, 10000), ISMPC_STATUS_T_FAULT_NONE);
    s = state_at(10000, 0.001);
    ck_assert_int_eq(ismpcd_check_state(&tr, &s, &b, 10000), ISMPC_STATUS_T_FAULT_NONE);
    s = state_at(10000, 0.001); /* repeated */
    ck_assert_int_eq(ismpcd_check_state(&tr, &s, &b, 10000), ISMPC_STATUS_T_FAULT_STATE_BACKWARDS);
    s = state_at(5000, 0.001); /* back in time (seq 0 would start a new epoch) */
    s.seq = 3;
    ck_assert_int_eq(ismpcd_check_state(&tr, &s, &b, 10000), ISMPC_STATUS_T_FAULT_STATE_BACKWARDS);
    ck_assert_int_eq((int)tr.utime, 10000);
    s = state_at(50000, 0.002); /* three ticks missing */
    ck_assert_int_eq(ismpcd_check_state(&tr, &s, &b, 10000), ISMPC_STATUS_T_FAULT_STATE_JUMP);
    ck_assert_int_eq((int)tr.utime, 50000); /* a jump is accepted */
    s = state_at(60000, 0.5); /* the CoM teleports */
    ck_assert_int_eq(ismpcd_check_state(&tr, &s, &b, 10000), ISMPC_STATUS_T_FAULT_STATE_JUMP);
    s = state_at(70000, 0.5);
    s.com_vel[1] = NAN;
    ck_assert_int_eq(ismpcd_check_state(&tr, &s, &b, 10000), ISMPC_STATUS_T_FAULT_STATE_NONFINITE);
    s = state_at(70000, 0.5);
    s.rfoot_quat[2] = INFINITY;
    ck_assert_int_eq(ismpcd_check_state(&tr, &s, &b, 10000), ISMPC_STATUS_T_FAULT_STATE_NONFINITE);
    ck_assert_int_eq((int)tr.utime, 60000);
}
END_TEST

/* every field a state carries: NaN is NONFINITE, beyond the bounds IMPLAUSIBLE */
START_TEST(every_state_field_is_checked)
{
    const ismpcd_bounds_t b = nao_bounds();
    ismpc_robot_state_t s = state_at(0, 0.0);
    double *fields[] = {&s.com_pos[0], &s.com_pos[2], &s.com_vel[1], &s.zmp[0], &s.lfoot_pos[0],
                        &s.rfoot_pos[2], &s.lfoot_quat[1], &s.rfoot_quat[3], &s.torso_quat[0],
                        &s.torso_pos[1], &s.foot_force[0][2], &s.foot_force[1][0], &s.q[0], &s.qd[1]};
    const double absurd[] = {1e308, -1e308, 1e300, 1e5};
    size_t i, j;
    s.num_joints = 2;
    ck_assert_int_eq(ismpcd_check_state_fields(&s, &b), ISMPC_STATUS_T_FAULT_NONE);
    for (i = 0; i < sizeof fields / sizeof fields[0]; i++) {
        const double keep = *fields[i];
        *fields[i] = NAN;
        ck_assert_int_eq(ismpcd_check_state_fields(&s, &b), ISMPC_STATUS_T_FAULT_STATE_NONFINITE);
        *fields[i] = -INFINITY;
        ck_assert_int_eq(ismpcd_check_state_fields(&s, &b), ISMPC_STATUS_T_FAULT_STATE_NONFINITE);
        for (j = 0; j < sizeof absurd / sizeof absurd[0]; j++) {
            *fields[i] = absurd[j];
            ck_assert_msg(ismpcd_check_state_fields(&s, &b) == ISMPC_STATUS_T_FAULT_STATE_IMPLAUSIBLE,
                          "field %d = %g", (int)i, absurd[j]);
        }
        *fields[i] = keep;
    }
    /* joints past num_joints are not looked at */
    s.q[5] = NAN;
    ck_assert_int_eq(ismpcd_check_state_fields(&s, &b), ISMPC_STATUS_T_FAULT_NONE);
    s.num_joints = -1;
    ck_assert_int_eq(ismpcd_check_state_fields(&s, &b), ISMPC_STATUS_T_FAULT_STATE_IMPLAUSIBLE);
    s.num_joints = 2147483647;
    ck_assert_int_eq(ismpcd_check_state_fields(&s, &b), ISMPC_STATUS_T_FAULT_STATE_IMPLAUSIBLE);
    s.num_joints = 0;
    s.support = 9;
    ck_assert_int_eq(ismpcd_check_state_fields(&s, &b), ISMPC_STATUS_T_FAULT_STATE_IMPLAUSIBLE);
    s.support = ISMPC_ROBOT_STATE_T_SUPPORT_LEFT; /* both contacts set */
    ck_assert_int_eq(ismpcd_check_state_fields(&s, &b), ISMPC_STATUS_T_FAULT_STATE_IMPLAUSIBLE);
    s.contact[1] = 0;
    ck_assert_int_eq(ismpcd_check_state_fields(&s, &b), ISMPC_STATUS_T_FAULT_NONE);
    s.torso_quat[0] = 0.0; /* not a rotation */
    ck_assert_int_eq(ismpcd_check_state_fields(&s, &b), ISMPC_STATUS_T_FAULT_STATE_IMPLAUSIBLE);
    s.torso_quat[0] = 1.0;
    s.utime = -5;
    ck_assert_int_eq(ismpcd_check_state_fields(&s, &b), ISMPC_STATUS_T_FAULT_STATE_IMPLAUSIBLE);
}
END_TEST

/* a state far ahead is dropped without moving the clock, for any distance (no overflow) */
START_TEST(states_from_the_future_do_not_move_the_clock)
{
    const ismpcd_bounds_t b = nao_bounds();
    const int64_t ahead[] = {1000000000000LL, (int64_t)1 << 62, INT64_MAX};
    ismpcd_state_track_t tr;
    ismpc_robot_state_t s;
    size_t i;
    memset(&tr, 0, sizeof tr);
    s = state_at(10000, 0.0);
    ck_assert_int_eq(ismpcd_check_state(&tr, &s, &b, 10000), ISMPC_STATUS_T_FAULT_NONE);
    for (i = 0; i < sizeof ahead / sizeof ahead[0]; i++) {
        s = state_at(ahead[i], 0.0);
        s.seq = 5;
        ck_assert_int_eq(ismpcd_check_state(&tr, &s, &b, 10000), ISMPC_STATUS_T_FAULT_STATE_IMPLAUSIBLE);
        ck_assert(tr.utime == 10000 * (int64_t)(i + 1));
        s = state_at(10000 * (int64_t)(i + 2), 0.0);
        ck_assert_int_eq(ismpcd_check_state(&tr, &s, &b, 10000), ISMPC_STATUS_T_FAULT_NONE);
    }
    /* within the bound: a jump, used */
    s = state_at(tr.utime + b.time_step_max_us, 0.0);
    ck_assert_int_eq(ismpcd_check_state(&tr, &s, &b, 10000), ISMPC_STATUS_T_FAULT_STATE_JUMP);
    ck_assert(!tr.new_epoch);
}
END_TEST

/* a restarted robot: seq 0 at once; without it, a run of consistent out-of-order states */
START_TEST(new_epochs)
{
    const ismpcd_bounds_t b = nao_bounds();
    ismpcd_state_track_t tr;
    ismpc_robot_state_t s;
    int k;
    memset(&tr, 0, sizeof tr);
    for (k = 0; k < 100; k++) {
        s = state_at(10000 * (int64_t)k, 0.0);
        ck_assert_int_ne(ismpcd_check_state(&tr, &s, &b, 10000), ISMPC_STATUS_T_FAULT_STATE_BACKWARDS);
    }
    s = state_at(0, 0.0); /* simd reset: seq 0, utime 0 */
    ck_assert_int_eq(ismpcd_check_state(&tr, &s, &b, 10000), ISMPC_STATUS_T_FAULT_STATE_JUMP);
    ck_assert(tr.new_epoch && tr.utime == 0);
    s = state_at(0, 0.0); /* the same state again (lockstep republication): a repetition */
    ck_assert_int_eq(ismpcd_check_state(&tr, &s, &b, 10000), ISMPC_STATUS_T_FAULT_STATE_BACKWARDS);
    for (k = 1; k < 50; k++) {
        s = state_at(10000 * (int64_t)k, 0.0);
        ck_assert_int_eq(ismpcd_check_state(&tr, &s, &b, 10000), ISMPC_STATUS_T_FAULT_NONE);
        ck_assert(!tr.new_epoch);
    }
    /* a clock restarted at 0.1 s without seq 0: three states in order, the third accepted */
    s = state_at(100000, 0.0);
    s.seq = 10;
    ck_assert_int_eq(ismpcd_check_state(&tr, &s, &b, 10000), ISMPC_STATUS_T_FAULT_STATE_BACKWARDS);
    s = state_at(110000, 0.0);
    s.seq = 11;
    ck_assert_int_eq(ismpcd_check_state(&tr, &s, &b, 10000), ISMPC_STATUS_T_FAULT_STATE_BACKWARDS);
    s = state_at(120000, 0.0);
    s.seq = 12;
    ck_assert_int_eq(ismpcd_check_state(&tr, &s, &b, 10000), ISMPC_STATUS_T_FAULT_STATE_JUMP);
    ck_assert(tr.new_epoch && tr.utime == 120000);
    /* a clock that jumped far ahead for good: the same */
    for (k = 0; k < 3; k++) {
        s = state_at(1000000000 + 10000 * (int64_t)k, 0.0);
        s.seq = 13 + k;
        ck_assert_int_eq(ismpcd_check_state(&tr, &s, &b, 10000),
                         k < 2 ? ISMPC_STATUS_T_FAULT_STATE_IMPLAUSIBLE : ISMPC_STATUS_T_FAULT_STATE_JUMP);
    }
    ck_assert(tr.new_epoch && tr.utime == 1000020000);
}
END_TEST

START_TEST(a_plan_with_nan_is_not_finite)
{
    ismpc_plan_t p;
    memset(&p, 0, sizeof p);
    p.feasibility_margin = NAN; /* "not computed" */
    p.num_steps = 2;
    ck_assert(ismpcd_plan_finite(&p));
    p.step_x[5] = NAN; /* past num_steps */
    ck_assert(ismpcd_plan_finite(&p));
    p.com_acc[1] = NAN;
    ck_assert(!ismpcd_plan_finite(&p));
    p.com_acc[1] = 0.0;
    p.step_t_land[1] = INFINITY;
    ck_assert(!ismpcd_plan_finite(&p));
    p.step_t_land[1] = 0.0;
    p.num_steps = 17;
    ck_assert(!ismpcd_plan_finite(&p));
}
END_TEST

START_TEST(yaw_of_a_quaternion)
{
    const double a = 0.7;
    const double q[4] = {cos(a / 2), 0, 0, sin(a / 2)};
    const double r[4] = {cos(-2.5 / 2), 0, 0, sin(-2.5 / 2)};
    ck_assert(fabs(ismpcd_quat_yaw(q) - a) < 1e-12);
    ck_assert(fabs(ismpcd_quat_yaw(r) + 2.5) < 1e-12);
}
END_TEST

START_TEST(lost_messages_are_the_gaps_in_seq)
{
    ismpc_seq_gap_t g;
    ismpc_seq_gap_reset(&g);
    /* one sender: 1, 2, 5, 6 -> 2 lost; a repetition is not a loss */
    ck_assert_int_eq(ismpc_seq_gap_accept(&g, 1), 0);
    ck_assert_int_eq(ismpc_seq_gap_accept(&g, 2), 0);
    ck_assert_int_eq(ismpc_seq_gap_accept(&g, 5), 2);
    ck_assert_int_eq(ismpc_seq_gap_accept(&g, 6), 0);
    ck_assert_int_eq(ismpc_seq_gap_accept(&g, 6), 0);
    /* a second sender interleaved, numbering from 10^6 (beyond ISMPC_SEQ_GAP_MAX): its own stream, no false loss */
    ck_assert_int_eq(ismpc_seq_gap_accept(&g, 1000000), 0);
    ck_assert_int_eq(ismpc_seq_gap_accept(&g, 7), 0);
    ck_assert_int_eq(ismpc_seq_gap_accept(&g, 1000001), 0);
    ck_assert_int_eq(ismpc_seq_gap_accept(&g, 1000004), 2);
    ck_assert_int_eq(ismpc_seq_gap_accept(&g, 8), 0);
    /* a sender restarted from 0 (just below a stream: a repetition), then on from there */
    ck_assert_int_eq(ismpc_seq_gap_accept(&g, 0), 0);
    ck_assert_int_eq(ismpc_seq_gap_accept(&g, 9), 0);
    /* two publishers numbering alongside, one a tick ahead of the other (two ismpcd answering
     * the same states), their messages arriving in either order: no loss */
    {
        int64_t k, lost = 0;
        ismpc_seq_gap_reset(&g);
        for (k = 0; k < 200; k++) {
            if (k % 3 == 0) {
                lost += ismpc_seq_gap_accept(&g, k);
                lost += ismpc_seq_gap_accept(&g, k + 1);
            } else {
                lost += ismpc_seq_gap_accept(&g, k + 1);
                lost += ismpc_seq_gap_accept(&g, k);
            }
        }
        ck_assert_int_eq(lost, 0);
    }
    /* a jump beyond ISMPC_SEQ_GAP_MAX is a new stream, not a loss; nor is INT64_MIN .. MAX */
    ck_assert_int_eq(ismpc_seq_gap_accept(&g, 8 + 2 * ISMPC_SEQ_GAP_MAX), 0);
    ck_assert_int_eq(ismpc_seq_gap_accept(&g, INT64_MIN), 0);
    ck_assert_int_eq(ismpc_seq_gap_accept(&g, INT64_MAX), 0);
    ck_assert_int_eq(ismpc_seq_gap_accept(&g, INT64_MIN + 3), 2);
    /* rejected messages: the next seq advances its stream; any other was received, seq
     * unknown, and is not counted as lost in the next gap */
    ismpc_seq_gap_reset(&g);
    ck_assert_int_eq(ismpc_seq_gap_accept(&g, 20), 0);
    ismpc_seq_gap_reject(&g, 1, 21);      /* in sequence */
    ismpc_seq_gap_reject(&g, 1, 9021);    /* a garbage seq */
    ck_assert_int_eq(ismpc_seq_gap_accept(&g, 22), 0);
    ismpc_seq_gap_reject(&g, 0, 0);       /* undecodable: 23 perhaps */
    ck_assert_int_eq(ismpc_seq_gap_accept(&g, 26), 2);
    ismpc_seq_gap_reject(&g, 1, 26);      /* a repetition */
    ck_assert_int_eq(ismpc_seq_gap_accept(&g, 28), 1);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("ismpcd_input");
    TCase *tc = tcase_create("input");
    tcase_add_test(tc, valid_command_with_preview);
    tcase_add_test(tc, bad_commands_are_rejected_and_kept_out);
    tcase_add_test(tc, huge_and_negative_velocities_are_clamped);
    tcase_add_test(tc, stop_pause_and_step_in_place_carry_no_velocity);
    tcase_add_test(tc, states_in_order_jumps_and_backwards);
    tcase_add_test(tc, every_state_field_is_checked);
    tcase_add_test(tc, states_from_the_future_do_not_move_the_clock);
    tcase_add_test(tc, new_epochs);
    tcase_add_test(tc, a_plan_with_nan_is_not_finite);
    tcase_add_test(tc, yaw_of_a_quaternion);
    tcase_add_test(tc, lost_messages_are_the_gaps_in_seq);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
