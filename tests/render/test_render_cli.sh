#!/bin/sh
# ismpc-render on logs written by render_make_log (the test biped of tests/render/biped.urdf):
# snapshots and composites, the same PNG from the same log twice, a LIP-plant log (no joint
# states) drawn with --no-robot (CoM markers, not blank, the same twice), an offline run's CSVs
# (--csv, --footsteps: not blank, the same twice; bad columns, cells and feet named by file and
# line), and bad input (a log
# without the needed channels, a missing model, an unwritable output path, a time outside the log,
# a model of another robot, a LIP log without --no-robot): each a clear error naming what is
# wrong, exit 2, and no file left.
# usage: tests/render/test_render_cli.sh ISMPC_RENDER RENDER_MAKE_LOG TESTS_RENDER_DIR PNG_CHECK
set -u
[ $# -eq 4 ] || { echo "usage: $0 ISMPC_RENDER RENDER_MAKE_LOG TESTS_RENDER_DIR PNG_CHECK" >&2
                  exit 2; }
RENDER=$1
MAKE_LOG=$2
DATA=$3
PNG_CHECK=$4
URDF=$DATA/biped.urdf
: "${GALLIUM_DRIVER:=llvmpipe}" "${LP_NUM_THREADS:=1}"
export GALLIUM_DRIVER LP_NUM_THREADS
TMP=$(mktemp -d "${TMPDIR:-/tmp}/test_render_cli.XXXXXX") || exit 2
trap 'rm -rf "$TMP"' EXIT
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }
is_png() { [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; }
# the directory holds nothing at all (no picture, no staged temporary file)
empty_dir() { [ -z "$(ls -A "$1")" ]; }

"$MAKE_LOG" "$TMP/walk.lcm" --urdf "$URDF" || { echo "FAIL: make_log" >&2; exit 1; }
"$MAKE_LOG" "$TMP/noplan.lcm" --urdf "$URDF" --without plan || exit 1
"$MAKE_LOG" "$TMP/nostate.lcm" --urdf "$URDF" --without state || exit 1
"$MAKE_LOG" "$TMP/other.lcm" --urdf "$URDF" --joints 12 || exit 1
"$MAKE_LOG" "$TMP/prefixed.lcm" --urdf "$URDF" --prefix SIM2_ || exit 1
"$MAKE_LOG" "$TMP/lip.lcm" --urdf "$URDF" --lip || exit 1

# --- pictures -------------------------------------------------------------------------------
mkdir "$TMP/a" "$TMP/b"
"$RENDER" --log "$TMP/walk.lcm" --urdf "$URDF" --out "$TMP/a" --at 0.5,1.25 --strobe 6 \
    --camera side --size 320x240 > "$TMP/list" 2> "$TMP/err"; rc=$?
[ $rc -eq 0 ] || fail "snapshots + strobe: exit $rc ($(cat "$TMP/err"))"
for f in t0.500.png t1.250.png strobe.png; do
  [ -f "$TMP/a/$f" ] && is_png "$TMP/a/$f" || fail "snapshots + strobe: no PNG $f"
  grep -qx "$TMP/a/$f" "$TMP/list" || fail "snapshots + strobe: $f not listed on stdout"
done
[ "$(ls -A "$TMP/a" | wc -l)" -eq 3 ] || fail "snapshots + strobe: extra files: $(ls -A "$TMP/a")"
# PNG size: IHDR width and height (bytes 16..23)
[ "$(head -c 24 "$TMP/a/strobe.png" | tail -c 8 | od -An -tx1 | tr -d ' \n')" = "00000140000000f0" ] \
  || fail "strobe.png is not 320x240"

# the same log twice: identical files
"$RENDER" --log "$TMP/walk.lcm" --urdf "$URDF" --out "$TMP/b" --at 0.5,1.25 --strobe 6 \
    --camera side --size 320x240 > /dev/null 2> "$TMP/err" || fail "second run: $(cat "$TMP/err")"
for f in t0.500.png t1.250.png strobe.png; do
  cmp -s "$TMP/a/$f" "$TMP/b/$f" || fail "$f differs between two runs on the same log"
done

# one file; every camera; a composite by interval; collision shapes; a prefix; no plan
for cam in side top three-quarter; do
  "$RENDER" --log "$TMP/walk.lcm" --urdf "$URDF" --out "$TMP/$cam.png" --strobe-interval 0.5 \
      --from 0.5 --to 2.5 --camera $cam --size 160x120 > /dev/null 2> "$TMP/err" \
    && is_png "$TMP/$cam.png" || fail "--camera $cam: $(cat "$TMP/err")"
done
"$RENDER" --log "$TMP/walk.lcm" --urdf "$URDF" --out "$TMP/c.png" --at 2 --collision \
    --supersample 1 --size 64x48 > /dev/null 2> "$TMP/err" && is_png "$TMP/c.png" \
  || fail "--collision --supersample 1: $(cat "$TMP/err")"
"$RENDER" --log "$TMP/prefixed.lcm" --urdf "$URDF" --out "$TMP/p.png" --at 1 \
    --channel-prefix SIM2_ --size 64x48 > /dev/null 2> "$TMP/err" && is_png "$TMP/p.png" \
  || fail "--channel-prefix SIM2_: $(cat "$TMP/err")"
"$RENDER" --log "$TMP/noplan.lcm" --urdf "$URDF" --out "$TMP/np.png" --at 1 --no-plan \
    --size 64x48 > /dev/null 2> "$TMP/err" && is_png "$TMP/np.png" \
  || fail "--no-plan: $(cat "$TMP/err")"

# --- a LIP-plant log: --no-robot ----------------------------------------------------------------
# not blank: many colours (a blank picture has one), and the orange of the CoM markers, which
# nothing else in a robot-less picture has; a picture without markers has none of it
not_blank() {  # not_blank WHAT FILE MIN_ORANGE
  # shellcheck disable=SC2046
  set -- "$1" "$2" "$3" $("$PNG_CHECK" "$2")
  [ $# -eq 9 ] || { fail "$1: png_check $2 failed"; return; }
  [ "$7" -ge 50 ] || fail "$1: $7 colours, a blank picture?"
  [ "$9" -ge "$3" ] || fail "$1: $9 marker pixels, expected at least $3"
}
mkdir "$TMP/lip_a" "$TMP/lip_b"
for d in lip_a lip_b; do
  "$RENDER" --log "$TMP/lip.lcm" --urdf "$URDF" --no-robot --out "$TMP/$d" --at 1.25 --strobe 8 \
      --size 320x240 > "$TMP/list" 2> "$TMP/err"; rc=$?
  [ $rc -eq 0 ] || fail "--no-robot ($d): exit $rc ($(cat "$TMP/err"))"
done
for f in t1.250.png strobe.png; do
  [ -f "$TMP/lip_a/$f" ] && is_png "$TMP/lip_a/$f" || { fail "--no-robot: no PNG $f"; continue; }
  cmp -s "$TMP/lip_a/$f" "$TMP/lip_b/$f" || fail "--no-robot: $f differs between two runs"
done
not_blank "--no-robot snapshot" "$TMP/lip_a/t1.250.png" 20
not_blank "--no-robot composite" "$TMP/lip_a/strobe.png" 100
# more markers in the composite than the single one of the snapshot
o1=$("$PNG_CHECK" "$TMP/lip_a/t1.250.png" | cut -d' ' -f6)
o8=$("$PNG_CHECK" "$TMP/lip_a/strobe.png" | cut -d' ' -f6)
[ "${o8:-0}" -gt "${o1:-0}" ] \
  || fail "--no-robot: composite has no more marker pixels ($o8) than a snapshot ($o1)"
# every camera, no model at all (footprints from the default table), the default --robot's model,
# and a log with joints drawn without its robot
for cam in side top three-quarter; do
  "$RENDER" --log "$TMP/lip.lcm" --no-robot --out "$TMP/lip_$cam.png" --strobe-interval 0.5 \
      --camera $cam --size 160x120 > /dev/null 2> "$TMP/err" \
    && is_png "$TMP/lip_$cam.png" || fail "--no-robot --camera $cam: $(cat "$TMP/err")"
  [ ! -s "$TMP/err" ] || fail "--no-robot --camera $cam: stderr: $(cat "$TMP/err")"
  not_blank "--no-robot --camera $cam" "$TMP/lip_$cam.png" 5
done
"$RENDER" --log "$TMP/lip.lcm" --robot nao --no-robot --out "$TMP/lip_nao.png" --strobe 4 \
    --size 160x120 > /dev/null 2> "$TMP/err" && is_png "$TMP/lip_nao.png" \
  || fail "--no-robot --robot nao: $(cat "$TMP/err")"
"$RENDER" --log "$TMP/walk.lcm" --urdf "$URDF" --no-robot --out "$TMP/walk_nr.png" --strobe 4 \
    --size 160x120 > /dev/null 2> "$TMP/err" && is_png "$TMP/walk_nr.png" \
  || fail "--no-robot on a log with joints: $(cat "$TMP/err")"
# --- an offline run: ismpc-plan's CSVs (--csv, --footsteps) --------------------------------------
# a forward walk of 2 s at 0.1 s per row, the CoM swaying between footsteps 0.1 m apart
awk 'BEGIN { print "t,com_x,com_y,zmp_x,zmp_y,support,com_z";
             for (i = 0; i <= 20; i++) { t = i / 10; y = 0.03 * sin(3.14159 * t);
               printf "%.4f,%.4f,%.4f,%.4f,%.4f,0,0.26\n", t, 0.05 * t, y, 0.05 * t, 2 * y } }' \
  > "$TMP/traj.csv"
awk 'BEGIN { print "index,foot,x,y,theta,t_land";
             for (j = 0; j < 6; j++)
               printf "%d,%s,%.3f,%.3f,0,%.4f\n", j, j % 2 ? "R" : "L", 0.05 * (j > 0 ? j - 1 : 0),
                      j % 2 ? -0.05 : 0.05, j < 2 ? 0 : 0.4 * (j - 1) }' > "$TMP/steps.csv"
mkdir "$TMP/csv_a" "$TMP/csv_b"
for d in csv_a csv_b; do
  "$RENDER" --csv "$TMP/traj.csv" --footsteps "$TMP/steps.csv" --robot nao --out "$TMP/$d" \
      --at 1 --strobe 5 --size 320x240 > /dev/null 2> "$TMP/err" || fail "--csv ($d): $(cat "$TMP/err")"
done
for f in t1.000.png strobe.png; do
  [ -f "$TMP/csv_a/$f" ] && is_png "$TMP/csv_a/$f" || { fail "--csv: no PNG $f"; continue; }
  cmp -s "$TMP/csv_a/$f" "$TMP/csv_b/$f" || fail "--csv: $f differs between two runs"
done
not_blank "--csv snapshot" "$TMP/csv_a/t1.000.png" 20
not_blank "--csv composite" "$TMP/csv_a/strobe.png" 100
# without com_z: --com-height; without footsteps: --no-plan
cut -d, -f1-6 "$TMP/traj.csv" > "$TMP/traj_noz.csv"
"$RENDER" --csv "$TMP/traj_noz.csv" --com-height 0.26 --no-plan --out "$TMP/csv_noz.png" \
    --strobe 3 --size 160x120 > /dev/null 2> "$TMP/err" && is_png "$TMP/csv_noz.png" \
  || fail "--csv --com-height --no-plan: $(cat "$TMP/err")"

# the check itself, on a picture with the robot
# shellcheck disable=SC2046
set -- $("$PNG_CHECK" "$TMP/a/strobe.png")
[ "${4:-0}" -ge 50 ] || fail "strobe.png: ${4:-?} colours, a blank picture?"

# --- bad input: exit 2, the message names the culprit, nothing written ----------------------
mkdir "$TMP/out"
expect_error() {  # expect_error WHAT PATTERN ARGS...
  what=$1; pattern=$2; shift 2
  "$RENDER" "$@" > "$TMP/stdout" 2> "$TMP/err"; rc=$?
  [ $rc -eq 2 ] || fail "$what: exit $rc, expected 2 ($(cat "$TMP/err"))"
  grep -q -- "$pattern" "$TMP/err" || fail "$what: message does not say '$pattern': $(cat "$TMP/err")"
  empty_dir "$TMP/out" || { fail "$what: files left: $(ls -A "$TMP/out")"; rm -f "$TMP/out"/* "$TMP/out"/.[!.]*; }
  [ ! -s "$TMP/stdout" ] || fail "$what: stdout lists files: $(cat "$TMP/stdout")"
}
expect_error "log without plans" "no plans.*on channel ISMPC_PLAN" \
  --log "$TMP/noplan.lcm" --urdf "$URDF" --out "$TMP/out" --at 1
expect_error "log without states" "no robot states.*on channel ISMPC_STATE" \
  --log "$TMP/nostate.lcm" --urdf "$URDF" --out "$TMP/out" --at 1
expect_error "wrong channel prefix" "channels: SIM2_STATE SIM2_PLAN); another --channel-prefix?" \
  --log "$TMP/prefixed.lcm" --urdf "$URDF" --out "$TMP/out" --at 1
expect_error "missing log" "$TMP/missing.lcm: cannot open the log" \
  --log "$TMP/missing.lcm" --urdf "$URDF" --out "$TMP/out" --at 1
printf 'not an LCM log\n' > "$TMP/junk.lcm"
expect_error "not a log" "junk.lcm: no events: an empty file, or not an LCM log" \
  --log "$TMP/junk.lcm" --urdf "$URDF" --out "$TMP/out" --at 1
expect_error "missing URDF" "$TMP/missing.urdf: cannot open the robot model" \
  --log "$TMP/walk.lcm" --urdf "$TMP/missing.urdf" --out "$TMP/out" --at 1
printf '<robot name="broken"><link name="a">\n' > "$TMP/broken.urdf"
expect_error "broken URDF" "broken.urdf: cannot load the robot model" \
  --log "$TMP/walk.lcm" --urdf "$TMP/broken.urdf" --out "$TMP/out" --at 1
expect_error "another robot's log" \
  "has 12 joints, the model .*biped.urdf has 8 (another robot's log?)" \
  --log "$TMP/other.lcm" --urdf "$URDF" --out "$TMP/out" --at 1
expect_error "LIP log without --no-robot" \
  "has 0 joints, the model .*biped.urdf has 8 (a LIP-plant log? use --no-robot)" \
  --log "$TMP/lip.lcm" --urdf "$URDF" --out "$TMP/out" --at 1
expect_error "LIP log without --no-robot, composite" "(a LIP-plant log? use --no-robot)" \
  --log "$TMP/lip.lcm" --urdf "$URDF" --out "$TMP/out" --strobe 4
expect_error "--no-robot, missing --urdf" "$TMP/missing.urdf: cannot open the robot model" \
  --log "$TMP/lip.lcm" --urdf "$TMP/missing.urdf" --no-robot --out "$TMP/out" --at 1
expect_error "no torso frame" "no frame 'chest'" \
  --log "$TMP/walk.lcm" --urdf "$URDF" --out "$TMP/out" --at 1 --torso-frame chest
expect_error "--csv without com_z" "traj_noz.csv:1: no column 'com_z': give the CoM height" \
  --csv "$TMP/traj_noz.csv" --footsteps "$TMP/steps.csv" --out "$TMP/out" --at 1
cut -d, -f1,3- "$TMP/traj.csv" > "$TMP/traj_nox.csv"
expect_error "--csv without com_x" "traj_nox.csv:1: no column 'com_x'" \
  --csv "$TMP/traj_nox.csv" --footsteps "$TMP/steps.csv" --out "$TMP/out" --at 1
sed '5s/^\([^,]*\),[^,]*/\1,oops/' "$TMP/traj.csv" > "$TMP/traj_bad.csv"
expect_error "--csv with a bad cell" "traj_bad.csv:5: com_x 'oops' is not a finite number" \
  --csv "$TMP/traj_bad.csv" --footsteps "$TMP/steps.csv" --out "$TMP/out" --at 1
sed '5s/,R,/,X,/' "$TMP/steps.csv" > "$TMP/steps_bad.csv"
expect_error "--footsteps with a bad foot" "steps_bad.csv:5: foot 'X': L or R" \
  --csv "$TMP/traj.csv" --footsteps "$TMP/steps_bad.csv" --out "$TMP/out" --at 1
head -n 1 "$TMP/steps.csv" > "$TMP/steps_empty.csv"
expect_error "--footsteps without rows" "steps_empty.csv: a header and no footsteps" \
  --csv "$TMP/traj.csv" --footsteps "$TMP/steps_empty.csv" --out "$TMP/out" --at 1
expect_error "missing --csv file" "$TMP/missing.csv: cannot open" \
  --csv "$TMP/missing.csv" --footsteps "$TMP/steps.csv" --out "$TMP/out" --at 1
expect_error "--csv, time outside the run" "--at 5: outside the walk's states (0.000 .. 2.000 s)" \
  --csv "$TMP/traj.csv" --footsteps "$TMP/steps.csv" --out "$TMP/out" --at 5
# the second time is outside the log: the first picture must not be left behind either
expect_error "time outside the log" "--at 99: outside the walk's states (0.000 .. 3.000 s)" \
  --log "$TMP/walk.lcm" --urdf "$URDF" --out "$TMP/out" --at 1,99
expect_error "composite window outside the log" "composite window" \
  --log "$TMP/walk.lcm" --urdf "$URDF" --out "$TMP/out" --strobe 4 --from 2 --to 7
expect_error "missing output directory" "$TMP/nodir: not a writable directory" \
  --log "$TMP/walk.lcm" --urdf "$URDF" --out "$TMP/nodir" --at 1
expect_error "output file in a missing directory" "cannot write into $TMP/nodir" \
  --log "$TMP/walk.lcm" --urdf "$URDF" --out "$TMP/nodir/x.png" --at 1
: > "$TMP/plainfile"
expect_error "output under a regular file" "cannot write into $TMP/plainfile" \
  --log "$TMP/walk.lcm" --urdf "$URDF" --out "$TMP/plainfile/x.png" --at 1
expect_error "one file, two pictures" "give a directory" \
  --log "$TMP/walk.lcm" --urdf "$URDF" --out "$TMP/out/x.png" --at 1,2
# the destination is a directory named like a file: rename fails after staging, nothing left
mkdir "$TMP/out/taken.png"
"$RENDER" --log "$TMP/walk.lcm" --urdf "$URDF" --out "$TMP/out/taken.png" --at 1 \
    > /dev/null 2> "$TMP/err"; rc=$?
[ $rc -eq 2 ] && grep -q "taken.png: is a directory" "$TMP/err" \
  || fail "directory as output file: exit $rc: $(cat "$TMP/err")"
rmdir "$TMP/out/taken.png"
empty_dir "$TMP/out" || fail "directory as output file: files left: $(ls -A "$TMP/out")"

# --- usage errors: exit 1 ---------------------------------------------------------------------
for args in "--camera front" "--size 10" "--size 0x10" "--strobe 0" "--strobe 2 --strobe-interval 1" \
            "--at x" "--supersample 9" "--robot asimo" "--channel-prefix a.b" "" "--bogus"; do
  # shellcheck disable=SC2086
  "$RENDER" --log "$TMP/walk.lcm" --urdf "$URDF" --out "$TMP/out" $args > /dev/null 2> "$TMP/err"
  rc=$?
  if [ -z "$args" ]; then args="(no picture asked for)"; fi
  [ $rc -eq 1 ] && [ -s "$TMP/err" ] || fail "usage '$args': exit $rc"
done
# the sources: exactly one, and the options that belong to each
for args in "--log $TMP/walk.lcm --csv $TMP/traj.csv" "--live --log $TMP/walk.lcm" \
            "--csv $TMP/traj.csv" "--log $TMP/walk.lcm --footsteps $TMP/steps.csv" \
            "--log $TMP/walk.lcm --lcm-url memq://" "--live --wait 0" "--live --idle x" \
            "--csv $TMP/traj.csv --no-plan --com-height -1"; do
  # shellcheck disable=SC2086
  "$RENDER" $args --urdf "$URDF" --out "$TMP/out" --at 1 > /dev/null 2> "$TMP/err"
  rc=$?
  [ $rc -eq 1 ] && [ -s "$TMP/err" ] || fail "usage '$args': exit $rc"
done
"$RENDER" --help > "$TMP/help" 2>&1 && grep -q -- "--strobe-interval" "$TMP/help" \
  && grep -q -- "--no-robot" "$TMP/help" || fail "--help"
empty_dir "$TMP/out" || fail "usage errors left files: $(ls -A "$TMP/out")"

# --- the binary: OSMesa before GLU, never libGL (the pictures would be blank) ------------------
if command -v readelf > /dev/null 2>&1; then
  needed=$(readelf -d "$RENDER" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p' | tr '\n' ' ')
  case " $needed" in
    *" libGL.so"*|*" libOpenGL.so"*|*" libGLX"*) fail "linked with libGL/libOpenGL: $needed" ;;
  esac
  case "$needed" in
    *libOSMesa*libGLU*) ;;
    *) fail "libOSMesa must come before libGLU: $needed" ;;
  esac
fi

if [ $failures -ne 0 ]; then
  echo "$failures failure(s)" >&2
  exit 1
fi
echo "render CLI: all checks passed"
