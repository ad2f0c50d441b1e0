/*
 * The MPC's private state, shared by its files; not part of the public API (no ISMPC_EXPORT).
 * ismpc_mpc.c: the workspace, init and the tick (ismpc_mpc_solve()); ismpc_mpc_build.c: the QP
 * of a tick; ismpc_mpc_standard.c: the standard MPC's jerk cost; ismpc_mpc_feasible.c: the
 * feasibility of the stability constraint decided before solving; ismpc_mpc_warm.c: the working
 * set across ticks; ismpc_mpc_fallback.c: the answers when the hard QP fails (pullback, soft
 * fallback, the shifted plan at the deadline).
 */
#ifndef ISMPC_MPC_INTERNAL_H
#define ISMPC_MPC_INTERNAL_H

#include "ismpc_mpc.h"

#include "ismpc_lip.h"
#include "ismpc_qps.h"

/* A remembered working-set entry, keyed so that it survives the time shift to the next tick. */
typedef struct {
    long key;  /* ZMP row: absolute tick of the sample; kinematic row: the footstep's touchdown
                  tick (plan indices shift when the gait drops landed footsteps) */
    int kind;  /* 0 ZMP, 1 kinematic */
    int axis;  /* 0 / 1: the row's local axis */
    int side;  /* -1 lower, +1 upper */
} active_entry_t;

struct ismpc_mpc {
    ismpc_params_t p;
    ismpc_lip_t lip;
    int C, P, max_free, max_n, max_m;
    int beta_finite;

    int structured;      /* the QP goes to ismpc_qps (else the dense ismpc_qp) */

    /* QP in structured form (built every tick): diagonal cost, rows as ramp + sparse parts */
    ismpc_qps_row_t *rows_in, *rows_eq; /* [max_m], [2] */
    int *sp_idx;                 /* [max_sp] sparse pool */
    double *sp_val;
    int n_sp, max_sp;
    double *profile;             /* [2*C]: 0 all ones (ZMP rows), 1 the stability coefficients */
    double *h_free;              /* [2*max_free + 2] */
    ismpc_qps_problem_t sprob;
    ismpc_qps_t *qps;

    /* QP vectors, sized for max_n variables and max_m inequality rows */
    double *f, *beq, *lb, *ub, *x, *y_eq, *y_in;
    /* dense form: the dense path's problem, and for the structured path a copy expanded on demand
     * by ismpc_mpc_last_qp() (the pointers are const-correct: the struct is not written) */
    double *H, *Aeq, *A;
    int *dense_stale;            /* 1: H, Aeq, A do not hold the last structured build yet */
    ismpc_qp_problem_t prob;
    ismpc_qp_t *qp;              /* dense solver, NULL on the structured path */

    /* stability constraint (IS-MPC) */
    double *stab_a;      /* [C] */
    double *tail_w;      /* [P + 1], weight of the region centre at sample t, t = C..P */
    double kappa, rho;
    double tail_const[2];
    int tail_has_free;

    /* standard MPC: jerk_i = eta^2 (comvel_i - zdot_i) = sum_l M_il zdot_l + j0_i */
    double *jerk_MtM;    /* [C*C], 2 M'M (Hessian block per axis) */
    double *jerk_M;      /* [C*C] */
    double *jerk_free;   /* [C] scratch: free response j0 */
    double *center_sum;  /* [max_free + 1] scratch of the ZMP-centring cost: suffix sums */
    double *free_state;  /* [3] */

    /* prediction of the last answer (a solve, or the shifted plan of a deadline tick) */
    double *pred[2];     /* [(C+1)*3] each, the states at t_{pred_tick} .. t_{pred_tick + C} */
    int have_pred;
    long pred_tick;
    /* the last answer's variables, for the deadline: the plan shifted on by one tick */
    double *last_x;      /* [max_n] */
    long *last_land;     /* [max_free] touchdown ticks of its footstep variables */
    int last_n_free;
    double deadline_us;  /* on the clock; +INFINITY: none (ismpc_mpc_set_deadline()) */
    int shifted_run;     /* consecutive deadline ticks answered with the shifted plan */
    int armed;           /* the deadline applies to this tick (ismpc_mpc_arm_deadline()) */
    int factor_spent;    /* a solve of this tick failed: the kept factor is the one to carry */
    int restore_factor;  /* the last tick did not end solved: put the kept factor back first */
    /* the set of stability right-hand sides for which the last build is feasible (a zonotope,
     * ismpc_mpc_feasible_set()): centre, generators sorted by angle, and whether it is known */
    double *zono;        /* [3 * (2C + 2 max_free + 2)] generators (x, y, angle) */
    double *zono_fm;     /* [4 max_free + 4] scratch: footstep coefficients of the stability rows */
    int zono_n, zono_ok;
    double zono_c[2], zono_scale;

    /* working set across ticks */
    active_entry_t *saved;
    int n_saved;
    int *rows, *sides;   /* [max_m] scratch */
    /* the time shift for ismpc_qps_set_shift(): the saved set's tick and free footsteps (a
     * footstep is known by its touchdown tick: the gait's plans drop landed footsteps) */
    long saved_tick;
    int saved_n_free, saved_nf;
    long *free_land, *saved_land; /* [max_free] touchdown ticks of this and the saved solve's */
    int *carry_row;      /* [max_m] next row of each saved entry, -1: gone */
    int *free_map;       /* [2*max_free + 2] next index of each free variable of the saved solve */
    int built;
    int first_free, n_free;
    long tick;
    ismpc_clock_us_fn clock;
    void *clock_ctx;
};

/* ismpc_mpc.c: solve the QP last built (qp_us adds up; a failed solve marks the kept factor as
 * the one to carry). */
ismpc_status ismpc_mpc_run_solver(ismpc_mpc_t *w, ismpc_mpc_result_t *res);

/* ismpc_mpc_build.c */
void ismpc_mpc_build_stability_model(ismpc_mpc_t *w);
ismpc_status ismpc_mpc_build_qp(ismpc_mpc_t *w, long tick, const ismpc_mpc_state_t *s,
                                const ismpc_footplan_t *plan);
void ismpc_mpc_set_problem_views(ismpc_mpc_t *w, int meq);
void ismpc_mpc_expand_dense(const ismpc_mpc_t *w);

/* ismpc_mpc_standard.c */
void ismpc_mpc_build_jerk_model(ismpc_mpc_t *w);
void ismpc_mpc_standard_cost(ismpc_mpc_t *w, const ismpc_mpc_state_t *s);

/* ismpc_mpc_feasible.c */
void ismpc_mpc_feasible_set(ismpc_mpc_t *w);
int ismpc_mpc_certainly_infeasible(const ismpc_mpc_t *w, const double beq[2]);

/* ismpc_mpc_warm.c */
void ismpc_mpc_restore_working_set(ismpc_mpc_t *w);
void ismpc_mpc_save_working_set(ismpc_mpc_t *w);

/* ismpc_mpc_fallback.c */
ismpc_status ismpc_mpc_pull_back(ismpc_mpc_t *w, long tick, const ismpc_mpc_state_t *s,
                                 ismpc_mpc_result_t *res);
ismpc_status ismpc_mpc_soft_fallback(ismpc_mpc_t *w, ismpc_mpc_result_t *res);
int ismpc_mpc_past_deadline(const ismpc_mpc_t *w);
void ismpc_mpc_arm_deadline(ismpc_mpc_t *w, long tick);
void ismpc_mpc_shift_last_answer(ismpc_mpc_t *w, const ismpc_footplan_t *plan,
                                 ismpc_mpc_result_t *res);

#endif
