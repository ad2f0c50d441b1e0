/*
 * ismpc-render: off-screen pictures of the robot from an LCM log, a running simulation or an
 * offline run: snapshots at given robot times, or a stroboscopic composite of the whole walk (the
 * robot drawn at regular intervals in one image, earlier poses lighter, as in the paper's
 * Figs. 15, 17, 20 and 21).
 *
 * The walk comes from one of three sources (render/recording.h), all giving the same records:
 * an LCM log (--log), the bus of a running simulation (--live: listened to until the last time
 * asked for is reached, the bus goes quiet or SIGINT, then drawn as its log would be), or
 * ismpc-plan's CSV files (--csv, --footsteps: an offline LIP run, drawn with --no-robot).
 *
 * The log is read once: robot states (<prefix>STATE: the torso frame's pose and the joint values
 * give every body's pose through the URDF model; the CoM and the measured ZMP give the paths on
 * the ground) and plans (<prefix>PLAN: the footsteps). A picture at time T shows the robot at the
 * state nearest T, the footsteps stepped on so far (each plan's support foot) and those the plan
 * at T still has ahead (lighter), and the CoM and ZMP paths up to T.
 *
 * A log without joint states (the LIP plant's: num_joints = 0) has no robot to draw: --no-robot
 * draws the rest of the scene, with a marker at the CoM for each pose (one for a snapshot, one per
 * pose of a composite), and frames the footsteps, paths and markers instead of the robot. The
 * model is then optional: it only sizes the footprints.
 *
 * Several pictures are written all or none: each goes to a temporary file next to its
 * destination, and the files are renamed only once every picture has been drawn.
 *
 * Exit: 0 written; 1 usage; 2 errors (unreadable log or model, a log without the needed
 * channels, a time outside the log, an unwritable output path, no GL context).
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ismpc_channels.h"
#include "ismpc_clock.h"
#include "ismpc_signals.h"
#include "kin_model.h"
#include "render/png_write.h"
#include "render/recording.h"
#include "render/render_options.h"
#include "render/render.h"
#include "render/scene.h"

#define PROG "ismpc-render"
#define MAX_FOOTSTEPS 4096
#define STROBE_MIN_FADE 0.0     /* the last pose of a composite */
#define STROBE_MAX_FADE 0.65    /* the first one */
#define ERR_LEN 1024
#define SNAPSHOT_MARGIN 1.25    /* the robot takes up 1 / 1.25 of a snapshot */
#define STROBE_MARGIN 1.08
#define MARKER_PER_FOOT 0.15    /* --no-robot: CoM marker radius / footprint length */
#define TALL_COM 0.5            /* m, a CoM this high is a tall robot's: a coarser grid */

/* One picture: a time (snapshot) or a window (composite), and where it goes. */
typedef struct {
    int strobe;
    double t;              /* snapshot time; composite: end of the window */
    char path[RENDER_PNG_PATH_MAX];
    char staged[RENDER_PNG_PATH_MAX];
} picture_t;

/* ---- the walk ------------------------------------------------------------------------------- */

/* The latest robot time a picture needs (--at, --to); NAN: a composite to the walk's end. */
static double last_time_asked(const render_options_t *o)
{
    double t = isnan(o->to) ? -INFINITY : o->to;
    int i;
    if ((o->strobe_count || o->strobe_interval > 0) && isnan(o->to))
        return NAN;
    for (i = 0; i < o->n_at; i++)
        t = fmax(t, o->at[i]);
    return t;
}

/* -v: say when the subscription is in place (a test starts the simulation then) */
static void say_listening(void *user)
{
    fprintf(stderr, PROG ": listening on %s\n", (const char *)user);
}

static int listen_live(const render_options_t *o, const recording_channels_t *ch, recording_t *r,
                       char *err, size_t errlen)
{
    recording_listen_t how;
    int rc;
    ismpc_signals_catch_stop(); /* the wait for a message returns at a signal */
    how.lcm_url = o->lcm_url;
    how.until = last_time_asked(o);
    how.idle = o->idle;
    how.wait = o->wait;
    how.stop = ismpc_signals_stop_flag();
    how.subscribed = o->verbose ? say_listening : NULL;
    how.user = (void *)o->source;
    rc = recording_listen(r, ch, &how, err, errlen);
    ismpc_signals_default();
    if (o->verbose)
        fprintf(stderr, PROG ": %s: %zu states, %zu plans (%ld messages)%s\n", o->source,
                r->n_states, r->n_plans, r->events,
                ismpc_signals_stop_requested() ? ", stopped by a signal" : "");
    return rc;
}

static int read_walk(const render_options_t *o, recording_t *r)
{
    const recording_channels_t ch = {o->prefix, o->need_plan};
    char err[ERR_LEN];
    int rc;
    if (o->kind == FROM_LOG)
        rc = recording_read_log(r, &ch, o->log_path, err, sizeof err);
    else if (o->kind == FROM_CSV)
        rc = recording_read_csv(r, o->csv_path, o->steps_path, o->com_height, err, sizeof err);
    else
        rc = listen_live(o, &ch, r, err, sizeof err);
    if (rc == 0 && r->undecodable > 0)
        fprintf(stderr, PROG ": %s: %ld messages on %s" ISMPC_CHANNEL_STATE "/%s" ISMPC_CHANNEL_PLAN
                        " could not be decoded, skipped\n", o->source, r->undecodable, o->prefix,
                o->prefix);
    if (rc == 0)
        rc = recording_finish(r, &ch, o->source, err, sizeof err);
    if (rc != 0) {
        fprintf(stderr, PROG ": %s\n", err);
        return -1;
    }
    if (r->backwards)
        fprintf(stderr, PROG ": %s: robot times go backwards (a simulator reset?): the states "
                        "are taken in time order\n", o->source);
    return 0;
}

/* ---- one picture ---------------------------------------------------------------------------- */

typedef struct {
    const kin_model_t *model;   /* NULL: --no-robot without a model */
    int torso_frame;
    double foot_size[2];
    double grid_step;
    /* scratch, sized once */
    kin_pose_t *poses;          /* [MAX_STROBE * num_bodies], NULL with --no-robot */
    scene_pose_t robots[MAX_STROBE];
    scene_marker_t markers[MAX_STROBE];
    scene_footstep_t *steps;    /* [MAX_FOOTSTEPS] */
    double *com, *zmp;          /* [3 * n_states] */
} drawing_t;

static int same_step(const scene_footstep_t *s, int foot, double x, double y, double theta)
{
    return s->foot == foot && fabs(s->x - x) < 1e-4 && fabs(s->y - y) < 1e-4 &&
           fabs(s->theta - theta) < 1e-3;
}

/* Footsteps up to time @p t_end: every plan's support foot (stepped on), then the steps ahead in
 * the last plan at or before t_end. @return how many. */
static int collect_footsteps(const recording_t *r, double t_end, scene_footstep_t *steps)
{
    const rec_plan_t *last = NULL;
    int n = 0, k, j;
    size_t i;
    for (i = 0; i < r->n_plans && r->plans[i].t <= t_end + RECORDING_TIME_SLACK; i++) {
        const rec_plan_t *p = &r->plans[i];
        int known = 0;
        last = p;
        if (p->n_steps < 1)
            continue;
        /* the support foot changes once per step: look back a few entries only */
        for (j = n - 1; j >= 0 && j >= n - 4 && !known; j--)
            known = same_step(&steps[j], p->foot[0], p->x[0], p->y[0], p->theta[0]);
        if (!known && n < MAX_FOOTSTEPS) {
            scene_footstep_t *s = &steps[n++];
            s->foot = p->foot[0];
            s->x = p->x[0];
            s->y = p->y[0];
            s->theta = p->theta[0];
            s->planned = 0;
        }
    }
    for (k = 1; last && k < last->n_steps && n < MAX_FOOTSTEPS; k++) {
        scene_footstep_t *s = &steps[n++];
        s->foot = last->foot[k];
        s->x = last->x[k];
        s->y = last->y[k];
        s->theta = last->theta[k];
        s->planned = 1;
    }
    return n;
}

static int pose_robot(const render_options_t *o, drawing_t *d, const rec_state_t *s,
                      kin_pose_t *poses)
{
    const int nj = kin_model_num_joints(d->model);
    if (s->num_joints != nj) {
        fprintf(stderr, PROG ": %s: the state at t = %.3f s has %d joints, the model %s has %d "
                        "(%s)\n", o->source, s->t, s->num_joints, o->urdf_path, nj,
                s->num_joints == 0 ? "a LIP-plant log? use --no-robot" : "another robot's log?");
        return -1;
    }
    if (scene_robot_poses(d->model, d->torso_frame, s->torso_pos, s->torso_quat, s->q, poses)) {
        fprintf(stderr, PROG ": %s: the state at t = %.3f s has a non-finite torso pose or joint "
                        "value\n", o->source, s->t);
        return -1;
    }
    return 0;
}

/* Fill @p scene for picture @p pic and frame it. @return 0, -1 (reported). */
static int build_scene(const render_options_t *o, const recording_t *r, drawing_t *d,
                       const picture_t *pic, scene_t *scene, scene_camera_t *cam)
{
    const int nb = d->model ? kin_model_num_bodies(d->model) : 0;
    double t0, t1, times[MAX_STROBE];
    long first, last, k;
    int n_poses = 0, i;
    memset(scene, 0, sizeof *scene);
    scene->model = d->model;
    scene->collision_geoms = o->collision;
    scene->foot_size[0] = d->foot_size[0];
    scene->foot_size[1] = d->foot_size[1];
    scene->grid_step = d->grid_step;
    if (pic->strobe) {
        t0 = isnan(o->from) ? r->states[0].t : o->from;
        t1 = isnan(o->to) ? r->states[r->n_states - 1].t : o->to;
        if (recording_state_at(r, t0) < 0 || recording_state_at(r, t1) < 0 || t1 < t0) {
            fprintf(stderr, PROG ": %s: composite window %.3f .. %.3f s outside the walk's states "
                            "(%.3f .. %.3f s)\n", o->source, t0, t1, r->states[0].t,
                    r->states[r->n_states - 1].t);
            return -1;
        }
        if (o->strobe_count) {
            for (i = 0; i < o->strobe_count; i++)
                times[n_poses++] = o->strobe_count == 1
                                       ? t1 : t0 + (t1 - t0) * i / (o->strobe_count - 1);
        } else {
            for (i = 0; t0 + i * o->strobe_interval <= t1 + 1e-9; i++) {
                if (n_poses == MAX_STROBE) {
                    fprintf(stderr, PROG ": --strobe-interval %g: more than %d poses in %.3f .. "
                                    "%.3f s\n", o->strobe_interval, MAX_STROBE, t0, t1);
                    return -1;
                }
                times[n_poses++] = t0 + i * o->strobe_interval;
            }
        }
    } else {
        t1 = pic->t;
        if (recording_state_at(r, t1) < 0) {
            fprintf(stderr, PROG ": %s: --at %g: outside the walk's states (%.3f .. %.3f s)\n",
                    o->source, t1, r->states[0].t, r->states[r->n_states - 1].t);
            return -1;
        }
        t0 = r->states[0].t;
        times[n_poses++] = t1;
    }
    for (i = 0; i < n_poses; i++) {
        const rec_state_t *s = &r->states[recording_state_at(r, times[i])];
        const double fade = n_poses == 1 ? STROBE_MIN_FADE
                            : STROBE_MAX_FADE + (STROBE_MIN_FADE - STROBE_MAX_FADE) * i /
                                                    (n_poses - 1);
        if (o->no_robot) {
            if (!isfinite(s->com[0]) || !isfinite(s->com[1]) || !isfinite(s->com[2])) {
                fprintf(stderr, PROG ": %s: the state at t = %.3f s has a non-finite CoM\n",
                        o->source, s->t);
                return -1;
            }
            memcpy(d->markers[i].com, s->com, sizeof d->markers[i].com);
            d->markers[i].fade = fade;
            continue;
        }
        d->robots[i].poses = d->poses + (size_t)i * (size_t)nb;
        d->robots[i].fade = fade;
        if (pose_robot(o, d, s, d->poses + (size_t)i * (size_t)nb) != 0)
            return -1;
    }
    if (o->no_robot) {
        scene->markers = d->markers;
        scene->n_markers = n_poses;
        scene->marker_radius = MARKER_PER_FOOT * d->foot_size[0];
    } else {
        scene->robots = d->robots;
        scene->n_robots = n_poses;
    }
    scene->steps = d->steps;
    scene->n_steps = collect_footsteps(r, t1, d->steps);
    /* the paths over the window, up to the last pose's state */
    first = recording_state_at(r, t0);
    last = recording_state_at(r, t1);
    for (k = first; k <= last; k++) {
        memcpy(d->com + 3 * (k - first), r->states[k].com, 3 * sizeof(double));
        memcpy(d->zmp + 3 * (k - first), r->states[k].zmp, 3 * sizeof(double));
    }
    scene->com_path = d->com;
    scene->zmp_path = d->zmp;
    scene->n_com = scene->n_zmp = (int)(last - first + 1);

    /* a single robot gets some ground around it */
    scene_camera_frame(scene, o->view, (double)o->width / (double)o->height,
                       pic->strobe ? STROBE_MARGIN : SNAPSHOT_MARGIN, cam);
    return 0;
}

/* ---- set-up --------------------------------------------------------------------------------- */

/* Check that the pictures can be written before any work; fill in their paths. */
static int plan_pictures(const render_options_t *o, picture_t **out, int *n_out)
{
    const int n = o->n_at + (o->strobe_count || o->strobe_interval > 0);
    const int to_file = render_options_is_png(o->out);
    struct stat st;
    picture_t *pics;
    int i;
    *out = NULL;
    *n_out = 0;
    if (to_file && n > 1) {
        fprintf(stderr, PROG ": --out %s: one file, but %d pictures asked for: give a "
                        "directory\n", o->out, n);
        return -1;
    }
    if (to_file) {
        char dir[RENDER_PNG_PATH_MAX];
        const char *slash = strrchr(o->out, '/');
        if (slash)
            snprintf(dir, sizeof dir, "%.*s", (int)(slash - o->out) + (slash == o->out), o->out);
        else
            snprintf(dir, sizeof dir, ".");
        errno = 0;
        if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode) || access(dir, W_OK) != 0) {
            fprintf(stderr, PROG ": --out %s: cannot write into %s: %s\n", o->out, dir,
                    errno ? strerror(errno) : "not a directory");
            return -1;
        }
        if (stat(o->out, &st) == 0 && S_ISDIR(st.st_mode)) {
            fprintf(stderr, PROG ": --out %s: is a directory\n", o->out);
            return -1;
        }
    } else {
        errno = 0;
        if (stat(o->out, &st) != 0 || !S_ISDIR(st.st_mode) || access(o->out, W_OK) != 0) {
            fprintf(stderr, PROG ": --out %s: not a writable directory (%s); a single picture "
                            "may also go to a FILE.png\n", o->out,
                    errno ? strerror(errno) : "not a directory");
            return -1;
        }
    }
    pics = calloc((size_t)n, sizeof *pics);
    if (!pics) {
        fprintf(stderr, PROG ": out of memory\n");
        return -1;
    }
    for (i = 0; i < n; i++) {
        picture_t *p = &pics[i];
        int len;
        p->strobe = i >= o->n_at;
        p->t = p->strobe ? 0 : o->at[i];
        if (to_file)
            len = snprintf(p->path, sizeof p->path, "%s", o->out);
        else if (p->strobe)
            len = snprintf(p->path, sizeof p->path, "%s/strobe.png", o->out);
        else
            len = snprintf(p->path, sizeof p->path, "%s/t%.3f.png", o->out, p->t);
        if (len < 0 || len >= (int)sizeof p->path - 32) {
            fprintf(stderr, PROG ": --out %s: path too long\n", o->out);
            free(pics);
            return -1;
        }
    }
    *out = pics;
    *n_out = n;
    return 0;
}

/* Footprints without a model (--no-robot, no --urdf, and --robot's model not found or --robot not
 * given: the default robot, nao): the sole boxes of models/nao/nao.urdf and models/hrp4/hrp4.urdf,
 * NAO H25 V5 0.160 x 0.088 m (Aldebaran's documentation of the NAO's feet) and HRP-4
 * 0.224 x 0.130 m (Kaneko et al., HRP-4, IROS 2011; models/README.md), as tests/sim's ROBOTS table
 * has them. */
static const struct {
    const char *robot;
    double sole[2];  /* m, length, width */
} default_soles[] = {{"nao", {0.160, 0.088}}, {"hrp4", {0.224, 0.130}}};

/* --no-robot without a model to read: the table's footprint and the scratch space. */
static int no_model(const render_options_t *o, drawing_t *d, size_t n_states)
{
    size_t i;
    memset(d, 0, sizeof *d);
    for (i = 0; i < sizeof default_soles / sizeof default_soles[0]; i++) {
        if (!strcmp(default_soles[i].robot, o->robot)) {
            d->foot_size[0] = default_soles[i].sole[0];
            d->foot_size[1] = default_soles[i].sole[1];
        }
    }
    d->torso_frame = -1;
    d->steps = malloc(MAX_FOOTSTEPS * sizeof *d->steps);
    d->com = malloc(3 * n_states * sizeof *d->com);
    d->zmp = malloc(3 * n_states * sizeof *d->zmp);
    if (!d->steps || !d->com || !d->zmp) {
        fprintf(stderr, PROG ": out of memory\n");
        return -1;
    }
    return 0;
}

static int load_model(const render_options_t *o, kin_model_t **model, drawing_t *d, size_t n_states)
{
    static const double fallback_foot[2] = {0.16, 0.08};
    char err[ERR_LEN];
    double lsize[2], rsize[2];
    int lsole, rsole;
    kin_status st;
    FILE *f;
    if (o->no_robot && !o->urdf_given && !o->robot_given)
        return no_model(o, d, n_states);
    f = fopen(o->urdf_path, "r");
    if (!f && o->no_robot && !o->urdf_given) {
        /* only the footprint size is at stake: an installed tool may have no models/ */
        fprintf(stderr, PROG ": %s: cannot open the robot model (%s): footprints of the "
                        "default %s size\n", o->urdf_path, strerror(errno), o->robot);
        return no_model(o, d, n_states);
    }
    if (!f) {
        fprintf(stderr, PROG ": %s: cannot open the robot model: %s\n", o->urdf_path,
                strerror(errno));
        return -1;
    }
    fclose(f);
    err[0] = '\0';
    st = kin_model_load(o->urdf_path, model, err, sizeof err);
    if (st != KIN_OK) {
        fprintf(stderr, PROG ": %s: cannot load the robot model: %s\n", o->urdf_path,
                err[0] ? err : kin_status_str(st));
        return -1;
    }
    memset(d, 0, sizeof *d);
    d->model = *model;
    d->torso_frame = kin_model_find_frame(*model, o->torso_frame);
    if (d->torso_frame < 0 && !o->no_robot) {  /* --no-robot poses no robot */
        fprintf(stderr, PROG ": %s: no frame '%s' in the model (--torso-frame)\n", o->urdf_path,
                o->torso_frame);
        return -1;
    }
    lsole = kin_model_find_frame(*model, o->lsole_frame);
    rsole = kin_model_find_frame(*model, o->rsole_frame);
    if ((lsole < 0 || rsole < 0) && o->verbose)
        fprintf(stderr, PROG ": %s: no sole frame '%s': footprints of %gx%g m\n", o->urdf_path,
                lsole < 0 ? o->lsole_frame : o->rsole_frame, fallback_foot[0], fallback_foot[1]);
    scene_footprint_size(*model, lsole, fallback_foot, lsize);
    scene_footprint_size(*model, rsole, fallback_foot, rsize);
    d->foot_size[0] = 0.5 * (lsize[0] + rsize[0]);
    d->foot_size[1] = 0.5 * (lsize[1] + rsize[1]);
    if (!o->no_robot)
        d->poses = malloc((size_t)MAX_STROBE * (size_t)kin_model_num_bodies(*model) *
                          sizeof *d->poses);
    d->steps = malloc(MAX_FOOTSTEPS * sizeof *d->steps);
    d->com = malloc(3 * n_states * sizeof *d->com);
    d->zmp = malloc(3 * n_states * sizeof *d->zmp);
    if ((!d->poses && !o->no_robot) || !d->steps || !d->com || !d->zmp) {
        fprintf(stderr, PROG ": out of memory\n");
        return -1;
    }
    return 0;
}

/* Grid spacing from the robot's size (its height in the first state; without a robot, its CoM's
 * height, about half the robot's). */
static double grid_step_for(const render_options_t *o, const recording_t *r, drawing_t *d)
{
    scene_t probe;
    scene_pose_t one;
    double lo[3], hi[3];
    if (o->no_robot)
        return r->states[0].com[2] > TALL_COM ? 0.25 : 0.1;
    memset(&probe, 0, sizeof probe);
    if (scene_robot_poses(d->model, d->torso_frame, r->states[0].torso_pos,
                          r->states[0].torso_quat, r->states[0].q, d->poses) != 0 ||
        r->states[0].num_joints != kin_model_num_joints(d->model))
        return 0.1;
    one.poses = d->poses;
    one.fade = 0;
    probe.model = d->model;
    probe.collision_geoms = o->collision;
    probe.robots = &one;
    probe.n_robots = 1;
    scene_robot_bounds(&probe, lo, hi);
    return hi[2] - lo[2] > 1.0 ? 0.25 : 0.1;
}

int main(int argc, char **argv)
{
    char urdf_buf[RENDER_PNG_PATH_MAX], err[ERR_LEN];
    render_options_t o;
    recording_t rec;
    kin_model_t *model = NULL;
    drawing_t d;
    picture_t *pics = NULL;
    render_surface_t *surface = NULL;
    unsigned char *rgba = NULL;
    int n_pics = 0, i, rc, status = 2;

    rc = render_options_parse(argc, argv, &o, urdf_buf, sizeof urdf_buf);
    if (rc)
        return rc == 2 ? 0 : 1;
    memset(&rec, 0, sizeof rec);
    memset(&d, 0, sizeof d);
    if (plan_pictures(&o, &pics, &n_pics) != 0 || read_walk(&o, &rec) != 0 ||
        load_model(&o, &model, &d, rec.n_states) != 0)
        goto done;
    d.grid_step = grid_step_for(&o, &rec, &d);
    rgba = malloc((size_t)o.width * (size_t)o.height * 4);
    if (!rgba) {
        fprintf(stderr, PROG ": out of memory\n");
        goto done;
    }
    if (render_begin(o.width, o.height, o.supersample, &surface, err, sizeof err) != 0) {
        fprintf(stderr, PROG ": cannot create the GL context: %s\n", err);
        goto done;
    }
    if (o.verbose)
        fprintf(stderr, PROG ": renderer %s, %dx%d x%d\n", render_renderer(surface), o.width,
                o.height, o.supersample);
    for (i = 0; i < n_pics; i++) {
        scene_t scene;
        scene_camera_t cam;
        int gw, gh;
        const double start = ismpc_clock_mono_s();
        double drawn;
        if (build_scene(&o, &rec, &d, &pics[i], &scene, &cam) != 0)
            goto done;
        render_gl_size(surface, &gw, &gh);
        scene_draw(&scene, &cam, gw, gh, render_supersample(surface));
        if (render_read_rgba(surface, rgba, err, sizeof err) != 0) {
            fprintf(stderr, PROG ": %s: %s\n", pics[i].path, err);
            goto done;
        }
        drawn = ismpc_clock_mono_s();
        if (render_png_stage(pics[i].path, o.width, o.height, rgba, pics[i].staged, err,
                             sizeof err) != 0) {
            fprintf(stderr, PROG ": %s\n", err);
            goto done;
        }
        if (o.verbose)
            fprintf(stderr, PROG ": %s: %d pose%s, %d footsteps, %.1f ms (drawing %.1f, PNG "
                            "%.1f)\n", pics[i].path, scene.n_robots + scene.n_markers,
                    scene.n_robots + scene.n_markers == 1 ? "" : "s",
                    scene.n_steps, 1e3 * (ismpc_clock_mono_s() - start), 1e3 * (drawn - start),
                    1e3 * (ismpc_clock_mono_s() - drawn));
    }
    /* every picture is drawn: only now do they take their names */
    for (i = 0; i < n_pics; i++) {
        if (render_png_commit(pics[i].staged, pics[i].path, err, sizeof err) != 0) {
            fprintf(stderr, PROG ": %s\n", err);
            pics[i].staged[0] = '\0';
            for (rc = 0; rc < i; rc++)
                unlink(pics[rc].path);
            goto done;
        }
        pics[i].staged[0] = '\0';
    }
    for (i = 0; i < n_pics; i++)
        printf("%s\n", pics[i].path);
    status = 0;
done:
    for (i = 0; i < n_pics; i++)
        render_png_discard(pics[i].staged);
    render_end(surface);
    free(rgba);
    free(pics);
    free(d.poses);
    free(d.steps);
    free(d.com);
    free(d.zmp);
    kin_model_free(model);
    recording_free(&rec);
    return status;
}
