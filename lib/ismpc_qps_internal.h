/*
 * The structured solver's private state, shared by its files; not part of the public API (no
 * ISMPC_EXPORT). ismpc_qps.c: sizes, checks, the row kernels, the inverse factor, the dual
 * iterations and the warm start; ismpc_qps_shift.c: carrying the factor through the MPC's time
 * shift; ismpc_qps_expand.c: the dense form of a problem.
 */
#ifndef ISMPC_QPS_INTERNAL_H
#define ISMPC_QPS_INTERNAL_H

#include <stddef.h>

#include "ismpc_qps.h"

/* Sparse entries of a working-set row that the time shift can carry (more: the row is re-added). */
#define CARRY_SP 8

enum { KIND_EQ = 0, KIND_IN = 1 };

struct ismpc_qps {
    ismpc_qps_dims_t max_dims;
    ismpc_qps_settings_t settings;
    int k_max;       /* working-set capacity */
    double *M;       /* [k_max(k_max+1)/2] inverse Cholesky factor L^{-1} of S, lower, packed rows */
    double *mu;      /* [k_max] oriented multipliers of the working set */
    double *v;       /* [k_max] N' D^{-1} n_p of the candidate row */
    double *wv;      /* [k_max] M v = L^{-1} v (L would get the row [wv', d] when p is appended) */
    double *r;       /* [k_max] S^{-1} v, the dual step direction */
    double *tmp;     /* [k_max] scratch */
    int *ws_kind;    /* [k_max] KIND_EQ / KIND_IN */
    int *ws_row;     /* [k_max] row index in eq or in */
    int *ws_sign;    /* [k_max] s_k */
    int *saved_row;  /* [k_max] stored working set (inequality rows) for the warm start */
    int *saved_side; /* [k_max] */
    int n_saved;
    int *in_ws;      /* [min] 0, or the side of row i in the working set */
    double *row_norm; /* [min] 2-norms of the inequality rows */
    double *x;       /* [n] current iterate */
    double *x0;      /* [n] unconstrained minimiser -D^{-1} f */
    double *dx;      /* [n] scratch: n_p - N r, primal corrections */
    double *G;       /* [np*np*(C+1)] profile Gram prefix sums */
    double *Q;       /* [np*2*(C+1)] prefix sums of the profiles times the iterate */
    double *acc;     /* [np*2*(C+1)] gradient weight of each (profile, block, len) */
    double *scat;    /* [nf] sparse part of the candidate, divided by h_free; zero between uses */
    int k;           /* working-set size */
    int k_eq;        /* equalities in the working set (at the front, or at the end after a carry) */
    /* The last solve's working set, kept for carrying its factor through a time shift:
     * row data of each inequality entry in ismpc_qps_active_set() order, the profiles and the
     * Hessian; the shift the caller announced with ismpc_qps_set_shift(). */
    int carry_ok;          /* the factor in M belongs to the last, solved, problem */
    int carry_k, carry_keq; /* its working-set size and equalities */
    int old_C, old_np, old_nf, old_k;
    double old_h_ramp;
    int *old_len, *old_prof, *old_sp_n; /* [k_max]; old_sp_n -1: too many sparse entries */
    double *old_c;         /* [2 k_max] */
    int *old_sp_idx;       /* [CARRY_SP k_max] */
    double *old_sp_val;    /* [CARRY_SP k_max] */
    double *old_profile;   /* [np C] */
    double *old_h_free;    /* [nf] */
    int shift;             /* announced ramp shift, -1: none */
    int *carry_row;        /* [k_max] new row of each old entry, -1: gone */
    int *free_map;         /* [nf] new index of each old free variable, -1: gone */
    int *mark;             /* [nf] scratch */
    double *z;             /* [k_max] downdate vector */
    /* a copy of the carry state (ismpc_qps_keep_factor()): factor, working set, sizes */
    double *kept_M;        /* [k_max(k_max+1)/2] */
    int *kept_kind, *kept_row, *kept_sign; /* [k_max] */
    int kept_k, kept_keq, have_kept;
    ismpc_qp_clock_us_fn clock; /* deadline of ismpc_qps_set_deadline(): NULL, none */
    void *clock_ctx;
    double deadline_us;
};

/* A row being added: its multiplier is not in mu yet but is part of the iterate. */
typedef struct {
    int active, kind, row, sign;
    double mu;
} pending_t;

typedef struct {
    ismpc_qp_result_t status;
    int iterations;
    int refreshed; /* the multipliers were recomputed after a failed final check */
    pending_t pend;
} run_state_t;

/* The deadline has passed (read before every working-set change: one clock call per
 * iteration, against an iteration's O(n + k^2)). */
static inline int out_of_time(const ismpc_qps_t *w)
{
    return w->clock != NULL && w->clock(w->clock_ctx) >= w->deadline_us;
}

/* Row i of M (i + 1 entries). */
static inline double *mrow(const ismpc_qps_t *w, int i)
{
    return w->M + (size_t)i * (size_t)(i + 1) / 2u;
}

/* ---- ismpc_qps.c, the pieces the carry and the expansion use (documented there) ---------- */

ismpc_status ismpc_qps_check_problem(const ismpc_qps_problem_t *p);
void ismpc_qps_update_prefix(ismpc_qps_t *w, const ismpc_qps_problem_t *p, const double *vec);
double ismpc_qps_row_value(const ismpc_qps_t *w, const ismpc_qps_problem_t *p,
                           const ismpc_qps_row_t *a, const double *vec);
void ismpc_qps_add_rows(ismpc_qps_t *w, const ismpc_qps_problem_t *p, const double *coef,
                        const ismpc_qps_row_t *extra, double extra_coef, double *out);
void ismpc_qps_apply_m(const ismpc_qps_t *w, const double *b, double *out);
void ismpc_qps_apply_mt(const ismpc_qps_t *w, const double *b, double *out);
double ismpc_qps_ws_drop(ismpc_qps_t *w, int j, int keep_dir);
int ismpc_qps_append_equality(ismpc_qps_t *w, const ismpc_qps_problem_t *p, int row, int sign);

/* ---- ismpc_qps_shift.c ---------------------------------------------------------------------- */

/* The warm start from the last solve's factor through the announced time shift. @return 1 with
 * the working set in place, 0 (k = 0) when the factor cannot be carried. */
int ismpc_qps_carry(ismpc_qps_t *w, const ismpc_qps_problem_t *p, run_state_t *st);
/* Keep what ismpc_qps_carry() needs of a solved problem: the factor stays in M. */
void ismpc_qps_keep_for_carry(ismpc_qps_t *w, const ismpc_qps_problem_t *p, const run_state_t *st);

#endif
