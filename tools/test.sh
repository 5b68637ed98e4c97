#!/usr/bin/env bash
# Quick-start command 2: install what is missing, build, then run every test
# (gtest, pytest, rostest, launch checks) through catkin's run_tests, plus
# catkin_lint and clang-format. Prints "N passed, N failed, N skipped".
set -uo pipefail
. "$(dirname "$0")/common.sh"

bash "$ROOT/tools/setup.sh" || { echo "0 passed, 1 failed"; exit 1; }
source_ros

# Every test writes under one folder of this run's own, removed at the end: the
# rostests through MINOR_TEST_TMP, everything else through TMPDIR.
TEST_TMP=$(mktemp -d "${TMPDIR:-/tmp}/minor_tests.XXXXXX")
trap 'rm -rf "$TEST_TMP"' EXIT
export MINOR_TEST_TMP="$TEST_TMP" TMPDIR="$TEST_TMP"

RESULTS="$WS/build/test_results"
rm -rf "$RESULTS"
mkdir -p "$RESULTS/minor"

# Records a check that is not a catkin test as a JUnit result, so the summary counts it.
junit() {  # name status(0=pass) logfile
  local name=$1 status=$2 log=$3 body=""
  if [ "$status" -ne 0 ]; then
    body="<failure message=\"$name failed\"><![CDATA[$(head -c 20000 "$log" | sed 's/]]>/]] >/g')]]></failure>"
  fi
  printf '<?xml version="1.0" encoding="UTF-8"?>\n<testsuite name="%s" tests="1" failures="%d" errors="0" skipped="0">\n<testcase classname="minor.lint" name="%s">%s</testcase>\n</testsuite>\n' \
    "$name" "$([ "$status" -ne 0 ] && echo 1 || echo 0)" "$name" "$body" > "$RESULTS/minor/lint-$name.xml"
}

msg "catkin_lint"
catkin_lint -W2 --strict "$ROOT/minor" > "$WS/catkin_lint.log" 2>&1; st=$?
cat "$WS/catkin_lint.log"; junit catkin_lint $st "$WS/catkin_lint.log"

msg "clang-format"
mapfile -t CXX < <(cd "$ROOT" && git ls-files -co --exclude-standard 'minor/*.cpp' 'minor/*.h')
(cd "$ROOT" && clang-format --dry-run --Werror "${CXX[@]}") > "$WS/clang_format.log" 2>&1; st=$?
head -40 "$WS/clang_format.log"; junit clang_format $st "$WS/clang_format.log"

msg "running tests (gtest, pytest, rostest)"
(cd "$WS" && catkin_make run_tests -DPYTHON_EXECUTABLE=/usr/bin/python3 -j"$(nproc)") \
  > "$WS/run_tests.log" 2>&1; build_status=$?
grep -E "^\[ +(FAILED|PASSED) +\]|FAILURE|\[ROSTEST\]|^=+ .*(passed|failed)|Error [0-9]" "$WS/run_tests.log" | tail -40
if [ $build_status -ne 0 ] && ! grep -q "run_tests" "$WS/run_tests.log"; then
  tail -40 "$WS/run_tests.log"
fi

summary=$(catkin_test_results --all "$RESULTS" 2>&1); results_status=$?
echo "$summary" | grep -v "^Skipping" | tail -25
# The tail above can hide a failing file that sorts early; name every one, with its message.
failing=$(echo "$summary" | grep -E "^[^ ]+\.xml: .*(errors|failures)" | grep -vE " 0 errors, 0 failures")
if [ -n "$failing" ]; then
  echo "--- failing result files ---"
  echo "$failing"
  for f in $(echo "$failing" | cut -d: -f1); do
    echo "--- $f ---"
    grep -A25 -E "<(failure|error)" "$RESULTS/$f" | head -60
  done
fi
line=$(echo "$summary" | grep -E "^Summary:" | tail -1)
total=$(echo "$line" | sed -nE 's/.*Summary: ([0-9]+) tests.*/\1/p')
errors=$(echo "$line" | sed -nE 's/.* ([0-9]+) errors.*/\1/p')
failures=$(echo "$line" | sed -nE 's/.* ([0-9]+) failures.*/\1/p')
skipped=$(echo "$line" | sed -nE 's/.* ([0-9]+) skipped.*/\1/p')
total=${total:-0}; errors=${errors:-0}; failures=${failures:-0}; skipped=${skipped:-0}
failed=$((errors + failures))
passed=$((total - failed - skipped))
if [ $build_status -ne 0 ] && [ $failed -eq 0 ]; then
  echo "run_tests did not complete (see $WS/run_tests.log)"
  failed=1
fi
echo "$passed passed, $failed failed, $skipped skipped"
[ $failed -eq 0 ] && [ $results_status -eq 0 ] && [ "$total" -gt 0 ]
