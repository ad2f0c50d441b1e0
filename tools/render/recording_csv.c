/*
 * An offline run's walk from ismpc-plan's files: the per-tick CSV (--csv) and the executed
 * footsteps (--footsteps). Columns are found by name in the header, so columns added to
 * ismpc-plan's CSV later do not matter; a missing column, a cell that is not a number, a foot
 * that is neither L nor R or a row with too few cells is an error naming the file, the line and
 * the column.
 */
#include "render/recording.h"
#include "render/recording_internal.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ismpc_number.h"

#define MAX_COLUMNS 128  /* cells of a line read; the columns after them are ignored */

typedef struct {
    const char *path;
    FILE *f;
    char *line;
    size_t cap;
    long lineno;
    char *cell[MAX_COLUMNS];
    int n_cells;
} csv_t;

/* The next non-empty line, split at commas. @return 1 a line, 0 end of file. */
static int csv_next(csv_t *c)
{
    ssize_t n;
    char *p;
    while ((n = getline(&c->line, &c->cap, c->f)) >= 0) {
        c->lineno++;
        while (n > 0 && (c->line[n - 1] == '\n' || c->line[n - 1] == '\r'))
            c->line[--n] = '\0';
        if (n == 0)
            continue;
        c->n_cells = 0;
        for (p = c->line; c->n_cells < MAX_COLUMNS; p++) {
            c->cell[c->n_cells++] = p;
            p = strchr(p, ',');
            if (!p)
                break;
            *p = '\0';
        }
        return 1;
    }
    return 0;
}

static int csv_open(csv_t *c, const char *path, char *err, size_t errlen)
{
    memset(c, 0, sizeof *c);
    c->path = path;
    errno = 0;
    c->f = fopen(path, "r");
    if (!c->f) {
        recording_say(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    if (!csv_next(c)) {
        recording_say(err, errlen, "%s: empty: no header line", path);
        return -1;
    }
    return 0;
}

static void csv_close(csv_t *c)
{
    if (c->f)
        fclose(c->f);
    free(c->line);
}

/* Column @p name of the header just read; -1 if absent. */
static int csv_column(const csv_t *c, const char *name)
{
    int i;
    for (i = 0; i < c->n_cells; i++)
        if (!strcmp(c->cell[i], name))
            return i;
    return -1;
}

static int csv_columns(const csv_t *c, const char *const *names, int *cols, int n, char *err,
                       size_t errlen)
{
    int i;
    for (i = 0; i < n; i++) {
        cols[i] = csv_column(c, names[i]);
        if (cols[i] < 0) {
            recording_say(err, errlen, "%s:%ld: no column '%s' in the header", c->path, c->lineno,
                      names[i]);
            return -1;
        }
    }
    return 0;
}

static int csv_number(const csv_t *c, int col, const char *name, double *out, char *err,
                      size_t errlen)
{
    if (col >= c->n_cells) {
        recording_say(err, errlen, "%s:%ld: %d cells, no '%s' (column %d)", c->path, c->lineno,
                      c->n_cells, name, col + 1);
        return -1;
    }
    if (ismpc_number_double(c->cell[col], out) != 0) {
        recording_say(err, errlen, "%s:%ld: %s '%s' is not a finite number", c->path, c->lineno,
                      name, c->cell[col]);
        return -1;
    }
    return 0;
}

enum { T, COM_X, COM_Y, ZMP_X, ZMP_Y, N_TRAJ };
static const char *const traj_names[N_TRAJ] = {"t", "com_x", "com_y", "zmp_x", "zmp_y"};

static int read_trajectory(recording_t *r, const char *path, double com_height, char *err,
                           size_t errlen)
{
    csv_t c;
    int cols[N_TRAJ], com_z, i, rc = -1;
    if (csv_open(&c, path, err, errlen) != 0 ||
        csv_columns(&c, traj_names, cols, N_TRAJ, err, errlen) != 0)
        goto done;
    com_z = csv_column(&c, "com_z");
    if (com_z < 0 && isnan(com_height)) {
        recording_say(err, errlen, "%s:%ld: no column 'com_z': give the CoM height (--com-height)",
                      path, c.lineno);
        goto done;
    }
    while (csv_next(&c)) {
        ismpc_robot_state_t s;
        double v[N_TRAJ], z = com_height;
        for (i = 0; i < N_TRAJ; i++)
            if (csv_number(&c, cols[i], traj_names[i], &v[i], err, errlen) != 0)
                goto done;
        if (com_z >= 0 && csv_number(&c, com_z, "com_z", &z, err, errlen) != 0)
            goto done;
        memset(&s, 0, sizeof s);
        s.utime = llround(1e6 * v[T]);
        s.com_pos[0] = v[COM_X];
        s.com_pos[1] = v[COM_Y];
        s.com_pos[2] = z;
        s.zmp[0] = v[ZMP_X];
        s.zmp[1] = v[ZMP_Y];
        s.torso_quat[0] = 1;
        if (recording_add_state(r, &s) != 0) {
            recording_say(err, errlen, "%s: out of memory", path);
            goto done;
        }
    }
    if (ferror(c.f)) {
        recording_say(err, errlen, "%s: read error after line %ld", path, c.lineno);
        goto done;
    }
    rc = 0;
done:
    csv_close(&c);
    return rc;
}

/* The footsteps: each row's foot and pose, and its landing time. */
typedef struct {
    int foot;
    double x, y, theta, t_land;
} step_row_t;

enum { S_FOOT, S_X, S_Y, S_THETA, S_T_LAND, N_STEPS };
static const char *const step_names[N_STEPS] = {"foot", "x", "y", "theta", "t_land"};

static int read_steps(recording_t *r, const char *path, char *err, size_t errlen)
{
    csv_t c;
    step_row_t *rows = NULL;
    size_t n = 0, cap = 0, i;
    int cols[N_STEPS], k, rc = -1;
    if (csv_open(&c, path, err, errlen) != 0 ||
        csv_columns(&c, step_names, cols, N_STEPS, err, errlen) != 0)
        goto done;
    while (csv_next(&c)) {
        step_row_t s;
        const char *foot = cols[S_FOOT] < c.n_cells ? c.cell[cols[S_FOOT]] : "";
        if (!strcmp(foot, "L")) {
            s.foot = ISMPC_PLAN_T_FOOT_LEFT;
        } else if (!strcmp(foot, "R")) {
            s.foot = ISMPC_PLAN_T_FOOT_RIGHT;
        } else {
            recording_say(err, errlen, "%s:%ld: foot '%s': L or R", path, c.lineno, foot);
            goto done;
        }
        if (csv_number(&c, cols[S_X], "x", &s.x, err, errlen) ||
            csv_number(&c, cols[S_Y], "y", &s.y, err, errlen) ||
            csv_number(&c, cols[S_THETA], "theta", &s.theta, err, errlen) ||
            csv_number(&c, cols[S_T_LAND], "t_land", &s.t_land, err, errlen))
            goto done;
        if (n == cap) {
            step_row_t *grown = realloc(rows, (cap ? 2 * cap : 64) * sizeof *rows);
            if (!grown) {
                recording_say(err, errlen, "%s: out of memory", path);
                goto done;
            }
            rows = grown;
            cap = cap ? 2 * cap : 64;
        }
        rows[n++] = s;
    }
    if (n == 0) {
        recording_say(err, errlen, "%s: a header and no footsteps", path);
        goto done;
    }
    /* footstep i is the support foot from its landing on: a plan then, with the steps after it */
    for (i = 0; i < n; i++) {
        ismpc_plan_t p;
        memset(&p, 0, sizeof p);
        p.utime = llround(1e6 * rows[i].t_land);
        for (k = 0; k < RECORDING_MAX_STEPS && i + (size_t)k < n; k++) {
            p.step_foot[k] = (int8_t)rows[i + k].foot;
            p.step_x[k] = rows[i + k].x;
            p.step_y[k] = rows[i + k].y;
            p.step_theta[k] = rows[i + k].theta;
        }
        p.num_steps = k;
        if (recording_add_plan(r, &p) != 0) {
            recording_say(err, errlen, "%s: out of memory", path);
            goto done;
        }
    }
    rc = 0;
done:
    free(rows);
    csv_close(&c);
    return rc;
}

int recording_read_csv(recording_t *r, const char *traj_path, const char *steps_path,
                       double com_height, char *err, size_t errlen)
{
    if (read_trajectory(r, traj_path, com_height, err, errlen) != 0)
        return -1;
    if (r->n_states == 0) {
        recording_say(err, errlen, "%s: a header and no rows", traj_path);
        return -1;
    }
    return steps_path ? read_steps(r, steps_path, err, errlen) : 0;
}
