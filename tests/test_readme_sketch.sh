#!/bin/bash
# The library sketch of lib/README.md ("Using the library") compiles against the library and
# runs: its C block is wrapped in main() (with <stdio.h>, <stdlib.h>, free()), built with
# -std=c99 -Wall -Wextra -Werror and run; the walk must have moved the CoM forward.
# Usage: test_readme_sketch.sh CC README LIB_DIR LIBISMPC WORKDIR
set -u
cc=$1 readme=$2 inc=$3 lib=$4 work=$5
mkdir -p "$work" || exit 2
body=$(awk '/^```c$/ { on = 1; next } on && /^```$/ { exit } on' "$readme")
[ -n "$body" ] || { echo "FAIL: no \`\`\`c block in $readme"; exit 1; }
{
    echo '#include <stdio.h>'
    echo '#include <stdlib.h>'
    printf '%s\n' "$body" | grep '^#include'
    echo 'int main(void) {'
    printf '%s\n' "$body" | grep -v '^#include'
    echo 'printf("com x %.4f\n", s.x[0]);'
    echo 'free(mem);'
    echo 'return s.x[0] > 0.1 ? 0 : 1;'
    echo '}'
} >"$work/sketch.c"
"$cc" -std=c99 -Wall -Wextra -Werror -I"$inc" "$work/sketch.c" "$lib" -lm -o "$work/sketch" ||
    { echo "FAIL: the sketch does not compile ($work/sketch.c)"; exit 1; }
"$work/sketch" || { echo "FAIL: the sketch ran but the CoM did not move forward"; exit 1; }
echo "ok   the sketch of $readme compiles and walks"
