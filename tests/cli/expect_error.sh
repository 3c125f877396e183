#!/usr/bin/env bash
# Usage: expect_error.sh REGEX COMMAND...  Passes if COMMAND exits non-zero, prints exactly one line on
# stderr, that line matches REGEX, and nothing crashed (exit codes of 128+ are signals).
regex="$1"; shift
err=$("$@" 2>&1 >/dev/null); rc=$?
lines=$(printf '%s\n' "$err" | grep -c .)
if [ "$rc" -eq 0 ]; then echo "expected a non-zero exit: $*"; exit 1; fi
if [ "$rc" -ge 128 ]; then echo "crashed with signal $((rc - 128)): $*"; exit 1; fi
if [ "$lines" -ne 1 ]; then echo "expected one line of error, got $lines:"; printf '%s\n' "$err"; exit 1; fi
if ! printf '%s\n' "$err" | grep -Eq -- "$regex"; then echo "error line does not match /$regex/: $err"; exit 1; fi
echo "ok (rc $rc): $err"
