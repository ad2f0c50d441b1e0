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
 * samples, jumps where the region jumps) and the tail at the region centre over [t_k + Tc,
 * t_k + Tp], still after Tp (the anticipative tail the paper analyses, Sec. V-B3, residual
 * truncated). Uses p->Tc, p->Tp, p->delta, eta from p.
 * @return ISMPC_ERR_UNSUPPORTED if a region within [t_k, t_k + Tp] is not axis-aligned.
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
