#!/usr/bin/env bash
# Fails when the tree tells how the project was made: numbered work sessions or rounds, issue or
# pull-request numbers, values "until" or "before/after" some change. Code, comments, tests,
# test data, scripts, config and documents say why a thing is as it is; its history is in git.
# Text files only (bags and images are skipped), .git and the outputs .gitignore names left out.
# "session" alone is no hit: the SCIP/TCP connection of the emulator, the driver and their
# tests is a session; only a session with a number (a work session) is.
# Exit status: 0 when clean, 1 with every hit printed, 2 when grep itself failed.
set -o pipefail
REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

# Extended regular expressions, matched case-insensitively. Written so that this file's own
# text does not match them.
PATTERNS=(
  '\bsessions? #?[0-9]+'
  '\brounds? #?[0-9]+\b'
  '\bissues? #?[0-9]+'
  '\b(pull request|PR) #?[0-9]+'
  '\buntil (the )?(session|round)\b'
  '\b(before|after|since|until) (this|that|the last|the previous) (change|commit|session|round)\b'
)
args=()
for pattern in "${PATTERNS[@]}"; do args+=(-e "$pattern"); done

cd "$REPO"
hits=$(grep -rnIiE "${args[@]}" \
  --exclude-dir=.git --exclude-dir=build --exclude-dir=.ws --exclude-dir=demo_output \
  --exclude-dir=soak_output --exclude-dir=evaluation_output --exclude='*.pyc' .)
status=$?
if [ "$status" -eq 1 ]; then
  exit 0
fi
if [ "$status" -ne 0 ]; then
  echo "== check_history_words: grep failed (status $status)" >&2
  exit 2
fi
echo "$hits"
echo "== $(echo "$hits" | wc -l) line(s) above tell the project's history (numbered sessions," \
  "rounds, issues, values before or after a change): say why the thing is as it is instead" >&2
exit 1
