#!/bin/bash
# Run one pytest file; pytest's "no tests collected" (exit 5) is reported as a failure,
# so an empty selection never passes silently.
python=$1; shift
"$python" -m pytest -q -p no:cacheprovider "$@"
rc=$?
if [ $rc -eq 5 ]; then
  echo "run_pytest: no tests were collected from $* (pytest exit 5): reported as a failure" >&2
  exit 1
fi
exit $rc
