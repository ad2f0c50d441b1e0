/**
 * @file render_options.h
 * @brief ismpc-render's command line: the walk's source, the pictures asked for, the camera.
 */
#ifndef RENDER_OPTIONS_H
#define RENDER_OPTIONS_H

#include <stddef.h>

#include "render/scene.h"

#define MAX_TIMES 256           /**< --at */
#define MAX_STROBE 200          /**< poses in one composite */
#define LIVE_WAIT 10.0          /**< s wall, --wait: the first state of a running simulation */
#define LIVE_IDLE 2.0           /**< s wall, --idle: no state for this long ends the listening */

/** Where the walk comes from. */
typedef enum { FROM_LOG, FROM_CSV, FROM_LIVE } render_source_t;

/** ismpc-render's command line. */
typedef struct {
    render_source_t kind;
    const char *source;      /* the log, the trajectory CSV or the LCM URL: named in messages */
    const char *log_path, *csv_path, *steps_path;
    const char *lcm_url;     /* --lcm-url; NULL with --live: LCM's default */
    double com_height;       /* m, --com-height; NAN: the CSV's com_z */
    double wait, idle;       /* s wall, listening to a running simulation */
    const char *urdf_path;
    const char *robot;
    const char *out;
    const char *prefix;
    const char *torso_frame;
    const char *lsole_frame, *rsole_frame;
    double at[MAX_TIMES];
    int n_at;
    int strobe_count;        /* 0: none */
    double strobe_interval;  /* s, 0: none */
    double from, to;         /* s, strobe window; NAN: the walk's ends */
    scene_view_t view;
    int width, height;
    int supersample;
    int collision;
    int need_plan;
    int no_robot;            /* 1: CoM markers instead of the robot, the model optional */
    int robot_given;         /* --robot on the command line (else the default, nao) */
    int urdf_given;
    int verbose;
} render_options_t;

/**
 * Parse the command line into @p o; the default model path (models/<robot>/<robot>.urdf of the
 * source tree) is written into @p urdf_buf.
 * @return 0 parsed, 1 usage error (reported on stderr), 2 --help (printed)
 */
int render_options_parse(int argc, char **argv, render_options_t *o, char *urdf_buf,
                         size_t urdf_len);

/** @p s names a .png file (else a directory). */
int render_options_is_png(const char *s);

#endif
