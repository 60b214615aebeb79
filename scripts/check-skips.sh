#!/usr/bin/env bash
# Prints the tests a CTest run skipped (from its log) and, with FACET_REQUIRE_NO_SKIPS=1 (set by
# .ci/run), fails on any skip that tests/allowed_skips.txt does not list: a test that quietly
# stops running is a test that has stopped asserting.
#   scripts/check-skips.sh CTEST_LOG
set -euo pipefail
cd "$(dirname "$0")/.."
allow_list=tests/allowed_skips.txt
# CTest lists them after "The following tests did not run:" as "  17 - NAME (Skipped)".
mapfile -t skipped < <(sed -nE 's/^[[:space:]]+[0-9]+ - ([^ ]+) \(Skipped\)$/\1/p' "$1")
if [ ${#skipped[@]} -eq 0 ]; then
  echo "skipped: none"
  exit 0
fi
echo "skipped: ${#skipped[@]} tests"
unexpected=0
for name in "${skipped[@]}"; do
  # Each allow-list line is "REGEX  reason"; the regex must match the whole name.
  reason=$(awk -v name="$name" '!/^#/ && NF { if (name ~ ("^" $1 "$")) {
             $1 = ""; sub(/^ +/, ""); print; exit } }' "$allow_list")
  if [ -n "$reason" ]; then
    echo "  $name (allowed: $reason)"
  else
    echo "  $name (NOT on $allow_list)"
    unexpected=$((unexpected + 1))
  fi
done
if [ "${FACET_REQUIRE_NO_SKIPS:-0}" = 1 ] && [ $unexpected -gt 0 ]; then
  echo "skipped tests not on $allow_list: $unexpected (FACET_REQUIRE_NO_SKIPS=1)" >&2
  exit 1
fi
