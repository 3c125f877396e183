#!/usr/bin/env bash
# Usage: expect_trap.sh REGEX COMMAND...  Passes if COMMAND fails (the trap aborts it) and its output
# matches REGEX: the heap-free check's negative controls, which must be caught.
regex="$1"; shift
ulimit -c 0  # the abort is expected: no core file
out=$("$@" 2>&1); rc=$?
printf '%s\n' "$out" | tail -n 3
if [ "$rc" -eq 0 ]; then echo "expected the trap to end the program, but it exited 0: $*"; exit 1; fi
if ! printf '%s\n' "$out" | grep -Eq -- "$regex"; then echo "no /$regex/ in the output (rc $rc)"; exit 1; fi
echo "ok: trapped as expected (rc $rc)"
