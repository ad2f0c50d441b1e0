#!/bin/sh
# Test tools/ismpc_plot_plan.py on small synthetic runs.
# Usage: tests/test_plot.sh PYTHON SCRIPT
# Exit 0 if every check passes, 1 (with a message per failed check) otherwise.

if [ $# -ne 2 ]; then
    echo "usage: $0 PYTHON SCRIPT" >&2
    exit 1
fi
PYTHON=$1
SCRIPT=$2

WORK=$(mktemp -d "${TMPDIR:-/tmp}/test_plot.XXXXXX") || exit 1
trap 'rm -rf "$WORK"' EXIT
failures=0

fail() {
    echo "FAIL: $*" >&2
    failures=$((failures + 1))
}

HEADER='t,com_x,com_y,com_vx,com_vy,zmp_x,zmp_y,dcm_x,dcm_y,support,qp_status,qp_iterations,qp_us,com_ax,com_ay,zmp_lo_x,zmp_hi_x,zmp_lo_y,zmp_hi_y,xu_lo_x,xu_hi_x,xu_lo_y,xu_hi_y,tick_us'

# A 4 s forward walk sampled at 100 Hz: steps of 0.1 m every 0.5 s, the ZMP on the support
# foot, the CoM swaying between the feet. The DCM feasibility interval is nan for the
# first second; the last row is an infeasible QP. $1 = file, $2 = xu value override
# ("" to compute it, "nan" for an all-nan interval).
write_traj() {
    awk -v header="$HEADER" -v xu="$2" 'BEGIN {
        print header
        pi = 3.14159265358979; omega = 3.13; n = 400
        for (k = 0; k <= n; k++) {
            t = k * 0.01
            step = int(t / 0.5)
            support = (t < 0.5) ? 0 : (step % 2 ? 2 : 1)
            zx = 0.1 * step; zy = (support == 0) ? 0 : (support == 1 ? 0.08 : -0.08)
            cx = 0.2 * t - 0.05; cy = 0.05 * sin(pi * t / 0.5)
            vx = 0.2; vy = 0.05 * pi / 0.5 * cos(pi * t / 0.5)
            dx = cx + vx / omega; dy = cy + vy / omega
            if (xu == "" && t >= 1) {
                lox = dx - 0.05; hix = dx + 0.05; loy = dy - 0.04; hiy = dy + 0.04
            } else if (xu == "") {
                lox = hix = loy = hiy = "nan"
            } else {
                lox = hix = loy = hiy = xu
            }
            status = (k == n) ? "infeasible" : (k == 150 ? "fallback" : "solved")
            half = (support == 0) ? 0.1 : 0.02
            printf "%.2f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%d,%s,%d,%.1f,0,0,",
                t, cx, cy, vx, vy, zx, zy, dx, dy, support, status, 7, 42.0
            printf "%.5f,%.5f,%.5f,%.5f,%s,%s,%s,%s,%.1f\n",
                zx - half, zx + half, zy - half, zy + half, lox, hix, loy, hiy, 80.0
        }
    }' > "$1"
}

write_footsteps() {
    awk 'BEGIN {
        print "index,foot,x,y,theta,t_land"
        print "0,L,0.0,0.08,0.0,0"
        print "1,R,0.0,-0.08,0.0,0"
        for (i = 2; i < 10; i++)
            printf "%d,%s,%.3f,%.3f,%.3f,%.2f\n", i, (i % 2 ? "R" : "L"),
                0.1 * (i - 1), (i % 2 ? -0.08 : 0.08), 0.05 * (i - 1), 0.5 * (i - 1)
    }' > "$1"
}

is_png() {
    [ -s "$1" ] && [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]
}

# expect_ok NAME OUT ARGS...: the run succeeds and OUT is a PNG
expect_ok() {
    name=$1; out=$2; shift 2
    if ! "$PYTHON" "$SCRIPT" --out "$out" "$@" 2> "$WORK/stderr"; then
        fail "$name: exit status $?: $(cat "$WORK/stderr")"
    elif ! is_png "$out"; then
        fail "$name: $out is not a PNG"
    fi
}

# expect_error NAME PATTERN ARGS...: exit 2, stderr matches PATTERN, no output written
expect_error() {
    name=$1; pattern=$2; shift 2
    out="$WORK/err/out.png"
    rm -rf "$WORK/err"; mkdir "$WORK/err"
    "$PYTHON" "$SCRIPT" --out "$out" "$@" 2> "$WORK/stderr"
    status=$?
    if [ $status -ne 2 ]; then
        fail "$name: exit status $status, expected 2"
    fi
    if ! grep -q -- "$pattern" "$WORK/stderr"; then
        fail "$name: stderr does not match '$pattern': $(cat "$WORK/stderr")"
    fi
    if [ -n "$(ls -A "$WORK/err")" ]; then
        fail "$name: left files behind: $(ls -A "$WORK/err")"
    fi
}

write_traj "$WORK/traj.csv" ""
write_footsteps "$WORK/foot.csv"

# --- runs that must produce a PNG
expect_ok "default run" "$WORK/plan.png" --traj "$WORK/traj.csv" --footsteps "$WORK/foot.csv"
expect_ok "options" "$WORK/options.png" --traj "$WORK/traj.csv" --footsteps "$WORK/foot.csv" \
    --dzx 0.05 --dzy 0.03 --title "IS-MPC, T_c = 1.5 s"

write_traj "$WORK/traj_nan.csv" nan
expect_ok "all-nan feasibility interval" "$WORK/nan.png" \
    --traj "$WORK/traj_nan.csv" --footsteps "$WORK/foot.csv"

write_traj "$WORK/traj_inf.csv" inf
expect_ok "inf feasibility interval" "$WORK/inf.png" \
    --traj "$WORK/traj_inf.csv" --footsteps "$WORK/foot.csv"

# columns in another order plus a future column: looked up by name
awk -F, -v OFS=, '{ t = $1; $1 = $2; $2 = t; print $0, (NR == 1 ? "future" : "1") }' \
    "$WORK/traj.csv" > "$WORK/traj_reordered.csv"
expect_ok "reordered and extra columns" "$WORK/reordered.png" \
    --traj "$WORK/traj_reordered.csv" --footsteps "$WORK/foot.csv"

# an existing output is replaced
expect_ok "overwrite" "$WORK/plan.png" --traj "$WORK/traj.csv" --footsteps "$WORK/foot.csv"
leftovers=$(ls -A "$WORK" | grep '\.tmp$')
[ -z "$leftovers" ] || fail "temporary files left behind: $leftovers"

# --- errors: exit 2, a message naming what is wrong, no output file
sed '1s/,zmp_hi_y,/,zmp_hi_yy,/' "$WORK/traj.csv" > "$WORK/traj_nocol.csv"
expect_error "missing column" "traj_nocol.csv.*zmp_hi_y" \
    --traj "$WORK/traj_nocol.csv" --footsteps "$WORK/foot.csv"

sed '1s/theta/angle/' "$WORK/foot.csv" > "$WORK/foot_nocol.csv"
expect_error "missing footsteps column" "foot_nocol.csv.*theta" \
    --traj "$WORK/traj.csv" --footsteps "$WORK/foot_nocol.csv"

expect_error "missing traj file" "$WORK/absent.csv" \
    --traj "$WORK/absent.csv" --footsteps "$WORK/foot.csv"
expect_error "missing footsteps file" "$WORK/absent_foot.csv" \
    --traj "$WORK/traj.csv" --footsteps "$WORK/absent_foot.csv"

awk -F, -v OFS=, 'NR == 7 { $2 = "0.1x" } { print }' "$WORK/traj.csv" > "$WORK/traj_bad.csv"
expect_error "bad number" "traj_bad.csv: line 7, column com_x" \
    --traj "$WORK/traj_bad.csv" --footsteps "$WORK/foot.csv"

sed '4s/,L,/,X,/' "$WORK/foot.csv" > "$WORK/foot_bad.csv"
expect_error "bad foot name" "foot_bad.csv: line 4, column foot" \
    --traj "$WORK/traj.csv" --footsteps "$WORK/foot_bad.csv"

sed '5s/^\([^,]*\),\([^,]*\),[^,]*,/\1,\2,nan,/' "$WORK/foot.csv" > "$WORK/foot_nan.csv"
expect_error "nan footstep position" "foot_nan.csv: line 5, column x" \
    --traj "$WORK/traj.csv" --footsteps "$WORK/foot_nan.csv"

head -n 1 "$WORK/traj.csv" > "$WORK/traj_empty.csv"
expect_error "empty trajectory" "traj_empty.csv: empty trajectory" \
    --traj "$WORK/traj_empty.csv" --footsteps "$WORK/foot.csv"

: > "$WORK/traj_nothing.csv"
expect_error "empty file" "traj_nothing.csv: empty file" \
    --traj "$WORK/traj_nothing.csv" --footsteps "$WORK/foot.csv"

awk -F, -v OFS=, 'NR == 9 { NF = 5 } { print }' "$WORK/traj.csv" > "$WORK/traj_short.csv"
expect_error "short row" "traj_short.csv: line 9" \
    --traj "$WORK/traj_short.csv" --footsteps "$WORK/foot.csv"

expect_error "bad --dzx" "dzx" \
    --traj "$WORK/traj.csv" --footsteps "$WORK/foot.csv" --dzx -1

if [ $failures -ne 0 ]; then
    echo "test_plot: $failures check(s) failed" >&2
    exit 1
fi
echo "test_plot: all checks passed"
exit 0
