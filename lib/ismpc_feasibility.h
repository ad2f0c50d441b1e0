/**
 * @file ismpc_feasibility.h
 * @brief Feasibility analysis of Sec. VII-B: the bounds of Proposition 4 (26), their width (27),
 *        the preview condition (28), and the exact feasible interval of the sampled QP.
 *
 * As in the paper's analysis, footsteps are fixed (beta = inf) and the ZMP regions are
 * axis-aligned, so x and y decouple; each function works on one axis (0 = x, 1 = y).
 */
#ifndef ISMPC_FEASIBILITY_H
#define ISMPC_FEASIBILITY_H

#include "ismpc_export.h"
#include "ismpc_mpc.h"
#include "ismpc_params.h"
#include "ismpc_status.h"
#include "ismpc_timeline.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Continuous-time bounds (26) at tick @p tick: x_u^{k,m} <= x_u^k <= x_u^{k,M}, with the ZMP bounds
 * x_z^m, x_z^M of the continuous-time regions over [t_k, t_k + Tc] (piecewise linear between
 * samples, jumps where the region jumps) and the tail of p->tail:
 * - anticipative, position form: the tail at the region centre over [t_k + Tc, t_k + Tp], after
 *   Tp still (tail_residual truncated: the tail the paper analyses, Sec. V-B3) or the centre's
 *   motion over [Tc, Tp) repeated (tail_residual periodic). The tail is a known function of time,
 *   so this is (26) as written; its width is (27).
 * - anticipative, velocity form: the same tail offset by x_z(t_k + Tc) - c(t_k + Tc), i.e. it
 *   starts from the last planned ZMP; truncated (20): the ZMP held at x_z(t_k + Tc). The tail then
 *   depends on the planned ZMP only through x_z(t_k + Tc), and Proposition 4's argument (multiply
 *   (24) by the weights and integrate; shift x_z^M down by a constant for sufficiency) gives the
 *   same form with the point term e^{-eta Tc} x_z(t_k + Tc) taking the bounds of the region at
 *   t_k + Tc: the width is d_z (1 - e^{-eta Tc}) + d_z e^{-eta Tc} = d_z.
 * Uses p->tail, p->tail_form, p->tail_residual, p->Tc, p->Tp, p->delta, eta from p. Assumes
 * fixed footsteps (beta = inf), as Sec. VII-B does: with footstep variables the centres are
 * decision variables and these are not the QP's bounds.
 * @param[out] xu_min, xu_max  m, the bounds along @p axis (0 = x, 1 = y)
 * @return ISMPC_ERR_UNSUPPORTED for the periodic tail (22), whose tail repeats the whole planned
 *         ZMP and whose bounds depend on the current ZMP x_z^k, which (26) has no place for (use
 *         ismpc_feasibility_sampled_interval()), or if a region within [t_k, t_k + Tp] is not
 *         axis-aligned.
 */
ISMPC_EXPORT ismpc_status ismpc_feasibility_bounds(const ismpc_params_t *p, const ismpc_footplan_t *plan,
                                                   long tick, int axis, double *xu_min, double *xu_max);

/** Width (27) of the feasible DCM range: d_z (1 - exp(-eta Tc)), m. */
ISMPC_EXPORT double ismpc_feasibility_width(double eta, double d_z, double Tc);

/**
 * Smallest preview horizon of the sufficient condition (28):
 * Tc + log(2 v_max / (eta d_z)) / eta, and never less than Tc. s.
 */
ISMPC_EXPORT double ismpc_feasibility_min_preview(double eta, double d_z, double Tc, double v_max);

/**
 * Largest speed of the region centre along @p axis over the plan's double supports (m/s): the
 * bound v_max of the tail velocity used in (28). Jumps of the region (end of the initial double
 * support, start of the final one) are not velocities and are left out.
 */
ISMPC_EXPORT double ismpc_feasibility_max_center_speed(const ismpc_footplan_t *plan, int axis,
                                                       double delta);

/**
 * Exact interval of x_u for which the QP last built by @p mpc is feasible along @p axis, from its
 * actual rows: the sampled ZMP constraints are a box on the ZMP samples, the stability constraint
 * a linear function of them, so the interval is the image of the box.
 * @param zmp  x_z^k of the state the QP was built from
 * @return ISMPC_ERR_UNSUPPORTED for the standard MPC, footstep variables, or rotated regions.
 */
ISMPC_EXPORT ismpc_status ismpc_feasibility_sampled_interval(const ismpc_mpc_t *mpc, int axis, double zmp,
                                                             double *xu_min, double *xu_max);

#ifdef __cplusplus
}
#endif

#endif
