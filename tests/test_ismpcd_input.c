/* ismpcd's input checks: commands rejected or clamped with the right fault code, states out of
 * order or jumping, quaternion yaw. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "ismpc_status_t.h"
#include "ismpc_test_util.h"
#include "ismpcd_input.h"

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
    s.lfoot_quat[0] = s.rfoot_quat[0] = 1.0;
    return s;
}

START_TEST(states_in_order_jumps_and_backwards)
{
    ismpcd_state_track_t tr;
    ismpc_robot_state_t s;
    memset(&tr, 0, sizeof tr);
    s = state_at(0, 0.0);
    ck_assert_int_eq(ismpcd_check_state(&tr, &s, 10000), ISMPC_STATUS_T_FAULT_NONE);
    s = state_at(10000, 0.001);
    ck_assert_int_eq(ismpcd_check_state(&tr, &s, 10000), ISMPC_STATUS_T_FAULT_NONE);
    s = state_at(10000, 0.001); /* repeated */
    ck_assert_int_eq(ismpcd_check_state(&tr, &s, 10000), ISMPC_STATUS_T_FAULT_STATE_BACKWARDS);
    s = state_at(5000, 0.001); /* back in time */
    ck_assert_int_eq(ismpcd_check_state(&tr, &s, 10000), ISMPC_STATUS_T_FAULT_STATE_BACKWARDS);
    ck_assert_int_eq((int)tr.utime, 10000);
    s = state_at(50000, 0.002); /* three ticks missing */
    ck_assert_int_eq(ismpcd_check_state(&tr, &s, 10000), ISMPC_STATUS_T_FAULT_STATE_JUMP);
    ck_assert_int_eq((int)tr.utime, 50000); /* a jump is accepted */
    s = state_at(60000, 0.5); /* the CoM teleports */
    ck_assert_int_eq(ismpcd_check_state(&tr, &s, 10000), ISMPC_STATUS_T_FAULT_STATE_JUMP);
    s = state_at(70000, 0.5);
    s.com_vel[1] = NAN;
    ck_assert_int_eq(ismpcd_check_state(&tr, &s, 10000), ISMPC_STATUS_T_FAULT_STATE_NONFINITE);
    s = state_at(70000, 0.5);
    s.rfoot_quat[2] = INFINITY;
    ck_assert_int_eq(ismpcd_check_state(&tr, &s, 10000), ISMPC_STATUS_T_FAULT_STATE_NONFINITE);
    ck_assert_int_eq((int)tr.utime, 60000);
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

int main(void)
{
    Suite *s = suite_create("ismpcd_input");
    TCase *tc = tcase_create("input");
    tcase_add_test(tc, valid_command_with_preview);
    tcase_add_test(tc, bad_commands_are_rejected_and_kept_out);
    tcase_add_test(tc, huge_and_negative_velocities_are_clamped);
    tcase_add_test(tc, stop_pause_and_step_in_place_carry_no_velocity);
    tcase_add_test(tc, states_in_order_jumps_and_backwards);
    tcase_add_test(tc, yaw_of_a_quaternion);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
