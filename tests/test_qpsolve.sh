#!/bin/sh
# Command-line test of ismpc-qpsolve on the QP fixtures.
#
# usage: tests/test_qpsolve.sh QPSOLVE_BINARY DATA_DIR
#   DATA_DIR is tests/data/qp (or tests/, then tests/data/qp is used).
#
# Fixtures and their known answers:
#   feasible.qp    min 1/2|x|^2, x1+x2+x3 = 3, x1 <= 0.5: x = (0.5, 1.25, 1.25),
#                  objective 1.6875 (worked out in tests/test_qp.c, test_equality_and_inequality)
#   inf_bounds.qp  H = diag(1,100), x1 >= 1, x1+x2 >= 1.2, a free row: x = lam (1, 0.01) with
#                  lam = 1.2/1.01, objective 0.6 lam = 0.712871287128713 (test_drop_needed)
#   infeasible.qp  x1+x2 >= 2 and x1+x2 <= 1: status infeasible, exit 1
#   bad/*.qp       malformed files (stderr names the file and the line) and well-formed files
#                  with data the solver rejects (stderr names the file, the matrix or vector, the
#                  row and column, the value): exit 2, one line on stderr, nothing on stdout
set -u

if [ $# -ne 2 ]; then
    echo "usage: $0 QPSOLVE_BINARY DATA_DIR" >&2
    exit 2
fi
BIN=$1
DATA=$2
if [ -d "$DATA/data/qp" ]; then
    DATA=$DATA/data/qp
fi
TMP=$(mktemp -d "${TMPDIR:-/tmp}/test_qpsolve.XXXXXX") || exit 2
trap 'rm -rf "$TMP"' EXIT

failures=0
fail() {
    echo "FAIL: $*" >&2
    failures=$((failures + 1))
}

# run FILE: sets rc, stdout in $TMP/out, stderr in $TMP/err
run() {
    "$BIN" "$@" >"$TMP/out" 2>"$TMP/err"
    rc=$?
}

field() {
    sed -n "s/^$1 //p" "$TMP/out"
}

# near VALUE EXPECTED TOL
near() {
    awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= t) }'
}

check_solved() {
    file=$1
    objective=$2
    run "$DATA/$file"
    [ "$rc" -eq 0 ] || fail "$file: exit $rc, expected 0 ($(cat "$TMP/err"))"
    [ "$(field status)" = "solved" ] || fail "$file: status '$(field status)', expected solved"
    obj=$(field objective)
    near "${obj:-nan}" "$objective" 1e-9 || fail "$file: objective '$obj', expected $objective"
    for key in iterations x time_us; do
        grep -q "^$key" "$TMP/out" || fail "$file: no '$key' line"
    done
}

check_solved feasible.qp 1.6875
x=$(field x)
set -- $x
[ $# -eq 3 ] || fail "feasible.qp: x has $# entries, expected 3"
if [ $# -eq 3 ]; then
    near "$1" 0.5 1e-12 && near "$2" 1.25 1e-12 && near "$3" 1.25 1e-12 \
        || fail "feasible.qp: x = $x, expected 0.5 1.25 1.25"
fi
check_solved inf_bounds.qp 0.712871287128713

run "$DATA/infeasible.qp"
[ "$rc" -eq 1 ] || fail "infeasible.qp: exit $rc, expected 1"
[ "$(field status)" = "infeasible" ] || fail "infeasible.qp: status '$(field status)'"
grep -q "^objective " "$TMP/out" || fail "infeasible.qp: the lines must still be printed"

# a QP near the checks' limits but valid: H symmetric within ISMPC_QP_CHECK_SYM_TOL, lb = ub on a
# row, bounds of -inf and +inf
cat >"$TMP/edge.qp" <<EOF
ismpc-qp 1
dims 2 0 2
H 2 1 1.00000000001 2
f -1 0
Aeq
beq
A 1 0 0 1
lb 0.25 -inf
ub 0.25 inf
EOF
run "$TMP/edge.qp"
[ "$rc" -eq 0 ] || fail "edge.qp: exit $rc, expected 0 ($(cat "$TMP/err"))"
[ "$(field status)" = "solved" ] || fail "edge.qp: status '$(field status)', expected solved"

# malformed files: exit 2, message with file name and line number
check_bad() {
    file=$1
    line=$2
    words=$3
    run "$DATA/bad/$file"
    [ "$rc" -eq 2 ] || fail "bad/$file: exit $rc, expected 2"
    grep -q "$file:$line:" "$TMP/err" || fail "bad/$file: no '$file:$line:' in '$(cat "$TMP/err")'"
    grep -q "$words" "$TMP/err" || fail "bad/$file: no '$words' in '$(cat "$TMP/err")'"
    [ -s "$TMP/out" ] && fail "bad/$file: printed on stdout"
}
check_bad truncated.qp 6 "section H: missing numbers"
check_bad wrong_header.qp 1 "wrong header"
check_bad wrong_version.qp 1 "unsupported version"
check_bad garbage_token.qp 5 "section f: expected a number"
check_bad negative_dims.qp 2 "negative meq"
check_bad trailing.qp 10 "trailing garbage"
check_bad missing_section.qp 5 "expected section 'Aeq', found 'A'"
# counts that disagree with dims
check_bad too_many_H.qp 5 "section H: more numbers than the 4 that dims 2 0 0 gives it (n\*n): found '0' where section 'f'"
check_bad too_few_A.qp 9 "section A: 3 numbers where dims 3 0 2 needs 6 (min\*n), then section 'lb'"
check_bad too_many_ub.qp 10 "section ub: more numbers than the 1 that dims 1 0 1 gives it (min)"
check_bad extra_dims.qp 3 "section dims: three counts (n meq min) expected, found a fourth number '1'"

# well-formed files with data the solver rejects: exit 2, one line naming the file, the matrix or
# vector, the row (and column) and the value; nothing on stdout
check_invalid() {
    file=$1
    words=$2
    run "$DATA/bad/$file"
    [ "$rc" -eq 2 ] || fail "bad/$file: exit $rc, expected 2"
    grep -qF "bad/$file: $words" "$TMP/err" || fail "bad/$file: no '$words' in '$(cat "$TMP/err")'"
    [ "$(wc -l <"$TMP/err")" -eq 1 ] || fail "bad/$file: expected one line on stderr"
    [ -s "$TMP/out" ] && fail "bad/$file: printed on stdout"
}
check_invalid nan_H.qp "H row 2, column 1 is nan"
check_invalid inf_f.qp "f entry 3 is inf"
check_invalid inf_Aeq.qp "Aeq row 1, column 2 is -inf"
check_invalid nan_beq.qp "beq entry 1 is nan"
check_invalid inf_A.qp "A row 2, column 2 is inf"
check_invalid nan_ub.qp "ub entry 2 is nan"
check_invalid lb_inf.qp "lb entry 2 is inf: no x satisfies row 2 of A"
check_invalid ub_minus_inf.qp "ub entry 1 is -inf: no x satisfies row 1 of A (a bound on x1)"
check_invalid lb_above_ub_variable.qp "row 1 of A (a bound on x1) has lb 2 > ub 1"
check_invalid lb_above_ub_row.qp "row 2 of A has lb 1 > ub 0.99999999999999989"
check_invalid asymmetric_H.qp "H is not symmetric: row 1, column 3 is 0.5 but row 3, column 1 is 0"
check_invalid negative_diag_H.qp "H is not positive definite: row 2, column 2 is -1"
check_invalid indefinite_H.qp "H is not positive definite: its Cholesky factorisation fails at row 2, pivot -3 < 0"
check_invalid singular_H.qp "H is not positive definite: its Cholesky factorisation fails at row 3, pivot 0"

# usage
run --help
[ "$rc" -eq 0 ] || fail "--help: exit $rc"
grep -q "usage" "$TMP/out" || fail "--help: no usage text"
run
[ "$rc" -eq 2 ] || fail "no argument: exit $rc, expected 2"
run --bogus "$DATA/feasible.qp"
[ "$rc" -eq 2 ] || fail "unknown option: exit $rc, expected 2"
run "$DATA/feasible.qp" "$DATA/feasible.qp"
[ "$rc" -eq 2 ] || fail "two files: exit $rc, expected 2"
run "$TMP/does-not-exist.qp"
[ "$rc" -eq 2 ] || fail "missing file: exit $rc, expected 2"
grep -q "does-not-exist.qp" "$TMP/err" || fail "missing file: message does not name it"

if [ "$failures" -ne 0 ]; then
    echo "test_qpsolve: $failures failure(s)" >&2
    exit 1
fi
echo "test_qpsolve: all passed"
exit 0
