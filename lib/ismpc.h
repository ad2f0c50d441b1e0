/**
 * @file ismpc.h
 * @brief Umbrella header of the IS-MPC library (Scianca et al., IEEE T-RO 36(4), 2020).
 *
 * Modules, in dependency order: status, params, lip, timeline, qp, mpc, feasibility, scenario,
 * runner, swing, footsteps, gait. Conventions: calls return ismpc_status (0 = ok); no allocation after
 * init (sizes from *_work_size, memory from the caller); no printing, no exit, no globals; SI
 * units; row-major.
 */
#ifndef ISMPC_H
#define ISMPC_H

#include "ismpc_status.h"
#include "ismpc_params.h"
#include "ismpc_lip.h"
#include "ismpc_timeline.h"
#include "ismpc_qp.h"
#include "ismpc_qps.h"
#include "ismpc_mpc.h"
#include "ismpc_feasibility.h"
#include "ismpc_scenario.h"
#include "ismpc_runner.h"
#include "ismpc_swing.h"
#include "ismpc_footsteps.h"
#include "ismpc_gait.h"

#endif
