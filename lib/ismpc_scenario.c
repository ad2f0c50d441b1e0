#include "ismpc_scenario.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ismpc_footsteps.h"
#include "ismpc_internal.h"

#define LINE_MAX_LEN 512
#define MAX_SEEN 64

static char *trim(char *s)
{
    char *e;
    while (*s && isspace((unsigned char)*s))
        s++;
    e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1]))
        *--e = '\0';
    return s;
}

/* Parse exactly `count` finite numbers from s. Returns 1 on success. */
static int parse_numbers(const char *s, double *out, int count, char *why, size_t whylen)
{
    int i;
    for (i = 0; i < count; i++) {
        char *end;
        errno = 0;
        out[i] = strtod(s, &end);
        if (end == s) {
            if (*s == '\0')
                snprintf(why, whylen, "expected %d numbers, got %d", count, i);
            else
                snprintf(why, whylen, "'%.40s' is not a number", s);
            return 0;
        }
        if (errno == ERANGE || !isfinite(out[i])) {
            snprintf(why, whylen, "number %d is out of range or not finite", i + 1);
            return 0;
        }
        s = end;
        while (*s && isspace((unsigned char)*s))
            s++;
    }
    if (*s != '\0') {
        snprintf(why, whylen, "expected %d numbers, found extra text '%.40s'", count, s);
        return 0;
    }
    return 1;
}

/* The next `key = value` line of *p (comments and blank lines skipped), split in place in
 * `line`. Returns 1 with key/value set, 0 at the end of the text, -1 with a message in err. */
static int next_key_value(const char **p, int *line_no, char line[LINE_MAX_LEN + 2], char **key,
                          char **value, const char *source, char *err, size_t errlen)
{
    while (**p) {
        size_t len = strcspn(*p, "\n");
        char *hash, *eq, *k;
        (*line_no)++;
        if (len > LINE_MAX_LEN) {
            ismpc_internal_msg(err, errlen, "%s:%d: line longer than %d characters", source, *line_no,
                    LINE_MAX_LEN);
            return -1;
        }
        memcpy(line, *p, len);
        line[len] = '\0';
        *p += len;
        if (**p == '\n')
            (*p)++;
        hash = strchr(line, '#');
        if (hash)
            *hash = '\0';
        k = trim(line);
        if (*k == '\0')
            continue;
        eq = strchr(k, '=');
        if (!eq) {
            ismpc_internal_msg(err, errlen, "%s:%d: expected 'key = value', got '%.60s'", source,
                               *line_no, k);
            return -1;
        }
        *eq = '\0';
        *value = trim(eq + 1);
        *key = trim(k);
        if (**key == '\0') {
            ismpc_internal_msg(err, errlen, "%s:%d: missing key before '='", source, *line_no);
            return -1;
        }
        if (**value == '\0') {
            ismpc_internal_msg(err, errlen, "%s:%d: key '%s': missing value", source, *line_no, *key);
            return -1;
        }
        return 1;
    }
    return 0;
}

typedef struct {
    char key[32];
    int line;
} seen_t;

ismpc_status ismpc_scenario_parse(ismpc_scenario_t *sc, const char *text, const char *source,
                                  char *err, size_t errlen)
{
    seen_t seen[MAX_SEEN];
    int n_seen = 0, line_no = 0, have_robot = 0, have_duration = 0;
    const char *p = text;
    char why[160];
    ismpc_status st;
    if (!sc || !text)
        return ISMPC_ERR_ARG;
    if (!source)
        source = "scenario";
    memset(sc, 0, sizeof *sc);
    for (;;) {
        char line[LINE_MAX_LEN + 2];
        char *key, *value;
        int k, is_repeat;
        const int got = next_key_value(&p, &line_no, line, &key, &value, source, err, errlen);
        if (got < 0)
            return ISMPC_ERR_PARSE;
        if (got == 0)
            break;
        if (!have_robot) {
            if (strcmp(key, "robot") != 0) {
                ismpc_internal_msg(err, errlen,
                        "%s:%d: key '%s': the first key must be 'robot' (nao | hrp4), which "
                        "selects the preset the other keys override",
                        source, line_no, key);
                return ISMPC_ERR_PARSE;
            }
            if (ismpc_params_preset(&sc->params, value) != ISMPC_OK) {
                ismpc_internal_msg(err, errlen, "%s:%d: key 'robot': '%s' is not a preset (nao | hrp4)",
                        source, line_no, value);
                return ISMPC_ERR_PARSE;
            }
            have_robot = 1;
            continue;
        }
        is_repeat = !strcmp(key, "vel") || !strcmp(key, "footstep") || !strcmp(key, "push") ||
                    !strcmp(key, "pause");
        if (!is_repeat) {
            for (k = 0; k < n_seen; k++) {
                if (strcmp(seen[k].key, key) == 0) {
                    ismpc_internal_msg(err, errlen, "%s:%d: key '%s' given twice (first at line %d)", source,
                            line_no, key, seen[k].line);
                    return ISMPC_ERR_PARSE;
                }
            }
            if (n_seen < MAX_SEEN && strlen(key) < sizeof seen[0].key) {
                strcpy(seen[n_seen].key, key);
                seen[n_seen].line = line_no;
                n_seen++;
            }
        }
        if (!strcmp(key, "vel")) {
            double v[4];
            if (sc->n_vel >= ISMPC_SCENARIO_MAX_VEL) {
                ismpc_internal_msg(err, errlen, "%s:%d: key 'vel': more than %d segments", source, line_no,
                        ISMPC_SCENARIO_MAX_VEL);
                return ISMPC_ERR_PARSE;
            }
            if (!parse_numbers(value, v, 4, why, sizeof why)) {
                ismpc_internal_msg(err, errlen, "%s:%d: key 'vel' (t vx vy omega): %s", source, line_no, why);
                return ISMPC_ERR_PARSE;
            }
            if (sc->n_vel > 0 && v[0] <= sc->vel[sc->n_vel - 1].t) {
                ismpc_internal_msg(err, errlen, "%s:%d: key 'vel': start time %g is not after the previous "
                                     "segment's %g", source, line_no, v[0], sc->vel[sc->n_vel - 1].t);
                return ISMPC_ERR_PARSE;
            }
            if (!(hypot(v[1], v[2]) <= ISMPC_FOOTSTEPS_SIZING_SPEED)) {
                /* the footstep generator's workspace holds the steps of the preview up to this
                 * speed (rule (1) shortens the steps as the speed grows) */
                ismpc_internal_msg(err, errlen, "%s:%d: key 'vel': speed %g m/s (vx %g, vy %g) is more than "
                                     "the %g m/s the footstep generator is sized for", source, line_no,
                                     hypot(v[1], v[2]), v[1], v[2], ISMPC_FOOTSTEPS_SIZING_SPEED);
                return ISMPC_ERR_PARAM;
            }
            if (!(fabs(v[3]) <= 2.0 * ISMPC_PI)) {
                /* the template model integrates the yaw rate: beyond any robot's it overflows */
                ismpc_internal_msg(err, errlen, "%s:%d: key 'vel': yaw rate %g rad/s is beyond 2 pi rad/s "
                                     "(a turn a second)", source, line_no, v[3]);
                return ISMPC_ERR_PARAM;
            }
            sc->vel[sc->n_vel].t = v[0];
            sc->vel[sc->n_vel].vx = v[1];
            sc->vel[sc->n_vel].vy = v[2];
            sc->vel[sc->n_vel].omega = v[3];
            sc->n_vel++;
        } else if (!strcmp(key, "footstep")) {
            double v[4];
            if (sc->n_footsteps >= ISMPC_MAX_FOOTSTEPS) {
                ismpc_internal_msg(err, errlen, "%s:%d: key 'footstep': more than %d footsteps", source,
                        line_no, ISMPC_MAX_FOOTSTEPS);
                return ISMPC_ERR_PARSE;
            }
            if (!parse_numbers(value, v, 4, why, sizeof why)) {
                ismpc_internal_msg(err, errlen, "%s:%d: key 'footstep' (x y theta t): %s", source, line_no, why);
                return ISMPC_ERR_PARSE;
            }
            if (sc->n_footsteps > 0 && v[3] < sc->footsteps[sc->n_footsteps - 1].t) {
                ismpc_internal_msg(err, errlen, "%s:%d: key 'footstep': t = %g is before the previous "
                                     "footstep's %g", source, line_no, v[3],
                        sc->footsteps[sc->n_footsteps - 1].t);
                return ISMPC_ERR_PARSE;
            }
            sc->footsteps[sc->n_footsteps].x = v[0];
            sc->footsteps[sc->n_footsteps].y = v[1];
            sc->footsteps[sc->n_footsteps].theta = v[2];
            sc->footsteps[sc->n_footsteps].t = v[3];
            sc->n_footsteps++;
        } else if (!strcmp(key, "push")) {
            double v[4];
            if (sc->n_push >= ISMPC_SCENARIO_MAX_PUSH) {
                ismpc_internal_msg(err, errlen, "%s:%d: key 'push': more than %d pushes", source, line_no,
                        ISMPC_SCENARIO_MAX_PUSH);
                return ISMPC_ERR_PARSE;
            }
            if (!parse_numbers(value, v, 4, why, sizeof why)) {
                ismpc_internal_msg(err, errlen, "%s:%d: key 'push' (t fx fy dt): %s", source, line_no, why);
                return ISMPC_ERR_PARSE;
            }
            if (v[0] < 0.0 || v[3] <= 0.0) {
                ismpc_internal_msg(err, errlen, "%s:%d: key 'push' (t fx fy dt): t must be >= 0 and dt > 0",
                        source, line_no);
                return ISMPC_ERR_PARSE;
            }
            sc->push[sc->n_push].t = v[0];
            sc->push[sc->n_push].fx = v[1];
            sc->push[sc->n_push].fy = v[2];
            sc->push[sc->n_push].duration = v[3];
            sc->n_push++;
        } else if (!strcmp(key, "pause")) {
            double v[2];
            if (sc->n_pause >= ISMPC_SCENARIO_MAX_PAUSE) {
                ismpc_internal_msg(err, errlen, "%s:%d: key 'pause': more than %d pauses", source,
                                   line_no, ISMPC_SCENARIO_MAX_PAUSE);
                return ISMPC_ERR_PARSE;
            }
            if (!parse_numbers(value, v, 2, why, sizeof why)) {
                ismpc_internal_msg(err, errlen, "%s:%d: key 'pause' (t_start t_end): %s", source,
                                   line_no, why);
                return ISMPC_ERR_PARSE;
            }
            if (v[0] < 0.0 || v[1] <= v[0]) {
                ismpc_internal_msg(err, errlen, "%s:%d: key 'pause': needs 0 <= t_start < t_end", source,
                                   line_no);
                return ISMPC_ERR_PARSE;
            }
            sc->pause[sc->n_pause].t_start = v[0];
            sc->pause[sc->n_pause].t_end = v[1];
            sc->n_pause++;
        } else if (!strcmp(key, "com")) {
            if (!parse_numbers(value, sc->com, 2, why, sizeof why)) {
                ismpc_internal_msg(err, errlen, "%s:%d: key 'com' (x y): %s", source, line_no, why);
                return ISMPC_ERR_PARSE;
            }
            sc->has_com = 1;
        } else if (!strcmp(key, "duration")) {
            if (!parse_numbers(value, &sc->duration, 1, why, sizeof why) || !(sc->duration > 0.0)) {
                ismpc_internal_msg(err, errlen, "%s:%d: key 'duration': must be a number > 0 (s)", source,
                        line_no);
                return ISMPC_ERR_PARSE;
            }
            have_duration = 1;
        } else if (!strcmp(key, "robot")) {
            ismpc_internal_msg(err, errlen, "%s:%d: key 'robot' must be the first key", source, line_no);
            return ISMPC_ERR_PARSE;
        } else {
            st = ismpc_params_set(&sc->params, key, value, why, sizeof why);
            if (st != ISMPC_OK) {
                ismpc_internal_msg(err, errlen, "%s:%d: %s", source, line_no, why);
                return ISMPC_ERR_PARSE;
            }
        }
    }
    if (!have_robot) {
        ismpc_internal_msg(err, errlen, "%s: no 'robot' key (the file is empty or holds only comments)", source);
        return ISMPC_ERR_PARSE;
    }
    if (!have_duration) {
        ismpc_internal_msg(err, errlen, "%s: missing key 'duration'", source);
        return ISMPC_ERR_PARSE;
    }
    st = ismpc_params_validate(&sc->params, why, sizeof why);
    if (st != ISMPC_OK) {
        ismpc_internal_msg(err, errlen, "%s: %s", source, why);
        return st;
    }
    if (sc->n_footsteps == 1) {
        ismpc_internal_msg(err, errlen, "%s: key 'footstep': one footstep given; the first two are the "
                             "initial feet", source);
        return ISMPC_ERR_PARAM;
    }
    if (sc->n_footsteps > 0 && sc->n_vel > 0) {
        ismpc_internal_msg(err, errlen, "%s: both 'footstep' and 'vel' lines: give explicit "
                                        "footsteps or velocity commands, not both", source);
        return ISMPC_ERR_PARAM;
    }
    if (sc->n_pause > 0 && sc->n_vel == 0) {
        ismpc_internal_msg(err, errlen, "%s: key 'pause' needs velocity commands ('vel' lines)", source);
        return ISMPC_ERR_PARAM;
    }
    if (sc->n_footsteps == 0 && sc->n_vel == 0) {
        ismpc_internal_msg(err, errlen, "%s: neither 'footstep' nor 'vel' lines: nothing to walk", source);
        return ISMPC_ERR_PARAM;
    }
    return ISMPC_OK;
}

ismpc_status ismpc_scenario_parse_params(ismpc_params_t *p, const char *text, const char *source,
                                         char *err, size_t errlen)
{
    static const char *const scenario_keys[] = {"robot", "vel", "footstep", "push", "pause", "com",
                                                "duration"};
    ismpc_params_t q;
    const char *cur = text;
    int line_no = 0;
    char why[160];
    size_t k;
    if (!p || !text)
        return ISMPC_ERR_ARG;
    if (!source)
        source = "config";
    q = *p;
    for (;;) {
        char line[LINE_MAX_LEN + 2];
        char *key, *value;
        const int got = next_key_value(&cur, &line_no, line, &key, &value, source, err, errlen);
        if (got < 0)
            return ISMPC_ERR_PARSE;
        if (got == 0)
            break;
        for (k = 0; k < sizeof scenario_keys / sizeof scenario_keys[0]; k++) {
            if (!strcmp(key, scenario_keys[k])) {
                ismpc_internal_msg(err, errlen, "%s:%d: key '%s' belongs in a scenario file, not in "
                                   "parameter overrides", source, line_no, key);
                return ISMPC_ERR_PARSE;
            }
        }
        if (ismpc_params_set(&q, key, value, why, sizeof why) != ISMPC_OK) {
            ismpc_internal_msg(err, errlen, "%s:%d: %s", source, line_no, why);
            return ISMPC_ERR_PARSE;
        }
    }
    if (ismpc_params_validate(&q, why, sizeof why) != ISMPC_OK) {
        ismpc_internal_msg(err, errlen, "%s: %s", source, why);
        return ISMPC_ERR_PARAM;
    }
    *p = q;
    return ISMPC_OK;
}
