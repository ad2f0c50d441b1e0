/*
 * The working set across ticks: the last solve's active rows, keyed so that they survive the time
 * shift, mapped onto the next tick's rows as its warm start (and, on the structured path, the
 * shift announced so that the solver carries its factor).
 */
#include "ismpc_mpc_internal.h"

/* Map the working set saved at the previous tick onto this tick's rows (time shift). */
void ismpc_mpc_restore_working_set(ismpc_mpc_t *w)
{
    int q, count = 0;
    for (q = 0; q < w->n_saved; q++) {
        const active_entry_t *e = &w->saved[q];
        int row = -1;
        if (e->kind == 0) {
            const long i = e->key - w->tick;
            if (i >= 1 && i <= w->C)
                row = 2 * (int)(i - 1) + e->axis;
        } else {
            int f;
            for (f = 0; f < w->n_free; f++)
                if (w->free_land[f] == e->key)
                    row = 2 * w->C + 2 * f + e->axis;
        }
        if (row >= 0) {
            w->rows[count] = row;
            w->sides[count] = e->side;
            count++;
        }
        w->carry_row[q] = row;
    }
    if (w->structured) {
        /* the saved set is the last solve's: announce how the QP moved so that the solver can
         * carry its factor (ZMP rows lose their first ZMP velocity per tick, footsteps that
         * touched down leave the variables) */
        const int F0 = w->saved_n_free;
        int f;
        for (q = 0; q < w->saved_nf; q++) {
            w->free_map[q] = -1;
            for (f = 0; q < 2 * F0 && f < w->n_free; f++)
                if (w->free_land[f] == w->saved_land[q % F0])
                    w->free_map[q] = (q / F0) * w->n_free + f;
        }
        ismpc_qps_set_active_set(w->qps, w->rows, w->sides, count);
        if (w->tick >= w->saved_tick && w->tick - w->saved_tick <= w->C)
            ismpc_qps_set_shift(w->qps, (int)(w->tick - w->saved_tick), w->carry_row, w->n_saved,
                                w->free_map, w->saved_nf);
    } else
        ismpc_qp_set_active_set(w->qp, w->rows, w->sides, count);
}

void ismpc_mpc_save_working_set(ismpc_mpc_t *w)
{
    int q, count = w->structured ? ismpc_qps_active_set(w->qps, w->rows, w->sides, w->max_m)
                                 : ismpc_qp_active_set(w->qp, w->rows, w->sides, w->max_m);
    w->n_saved = 0;
    w->saved_tick = w->tick;
    w->saved_n_free = w->n_free;
    w->saved_nf = w->sprob.dims.nf;
    for (q = 0; q < w->n_free; q++)
        w->saved_land[q] = w->free_land[q];
    for (q = 0; q < count; q++) {
        active_entry_t *e = &w->saved[w->n_saved++];
        const int row = w->rows[q];
        e->side = w->sides[q];
        e->axis = row % 2;
        if (row < 2 * w->C) {
            e->kind = 0;
            e->key = w->tick + row / 2 + 1;
        } else {
            e->kind = 1;
            e->key = w->free_land[(row - 2 * w->C) / 2];
        }
    }
}
