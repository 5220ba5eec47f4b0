#!/usr/bin/env bash
# A run interrupted by SIGINT (or SIGTERM) and resumed with --resume gives the same
# summary.json numbers, statistics.csv and events.csv as an uninterrupted run,
# and the checkpoint is refused by another scene.  With STEP the first run is
# stopped by the step limit (Loading/Maximum steps = STEP, which writes a
# checkpoint too) instead of SIGINT: a chosen moment, e.g. after an event whose
# record must come back from the checkpoint.  The CONDITIONs state what the
# stop step was placed after and are checked on the interrupted run's output as
# the interruption left it (tests/resume_precondition.py: breaks>=N, events>=N,
# soft_onset>=N, summary:KEY>=N, peak), so that a changed model that moves the
# event past the stop fails instead of testing less; STEP "-" (or empty) is the
# SIGINT variant; a CONDITION set:KEY=VALUE is a --set for the first runs (the
# resume reads it back from DIR/parameters.prm).  The SIGINT variant always checks that the interrupted run
# logged at least one event and stopped before the full run's last step.
# With INT or TERM in place of STEP the run is stopped by that signal (default INT) during
# its loading stage.
# usage: resume_test.sh CARNEIRO PRM WORKDIR [STEP|-|INT|TERM [CONDITION ...]]
set -euo pipefail
carneiro=$1 prm=$2 work=$3 stop_step=${4:-} signal=INT
shift $(( $# < 4 ? $# : 4 ))
conditions=() extra=()
for c in "$@"; do  # set:KEY=VALUE: a parameter for the first runs (e.g. an absolute file path)
  if [ "${c#set:}" != "$c" ]; then extra+=(--set "${c#set:}"); else conditions+=("$c"); fi
done
case $stop_step in
  INT | TERM) signal=$stop_step stop_step= ;;
  - | '') stop_step= ;;
  *[!0-9]*) echo "usage: resume_test.sh CARNEIRO PRM WORKDIR [STEP|-|INT|TERM [CONDITION ...]]"; exit 1 ;;
esac
here=$(cd "$(dirname "$0")" && pwd)
json=$here/json_value.py
rm -rf "$work" && mkdir -p "$work"
common=(--threads 1 --set "Output/Write VTU=false" --set "Output/Quiet=true" --set "Output/Plots=false" --set "Packing/Save to=" ${extra[@]+"${extra[@]}"})
"$carneiro" "$prm" --output "$work/full" "${common[@]}" > "$work/full.log"
if [ -n "$stop_step" ]; then
  "$carneiro" "$prm" --output "$work/cut" "${common[@]}" --set "Loading/Maximum steps=$stop_step" > "$work/cut.log" 2>&1 ||
    { echo "the run to step $stop_step failed"; cat "$work/cut.log"; exit 1; }
  [ "$(python3 "$json" "$work/cut/summary.json" steps)" = "$stop_step" ] || { echo "the run did not stop at step $stop_step"; exit 1; }
  echo "interrupted at step $stop_step (step limit)" >> "$work/cut.log"
  resume_set=(--set "Loading/Maximum steps=10000000") # the default (the scenes of this test set none)
else
  "$carneiro" "$prm" --output "$work/cut" "${common[@]}" > "$work/cut.log" 2>&1 &
  pid=$!
  # interrupt during the loading stage, after the first bond event (events.csv holds a row
  # beyond its header; the header alone came at genesis, and a signal then tested no event)
  for i in $(seq 1 1200); do
    sleep 0.1
    if [ -f "$work/cut/events.csv" ] && [ "$(wc -l < "$work/cut/events.csv")" -ge 2 ] || [ $i -eq 1200 ]; then break; fi
  done
  sleep 0.2
  kill -$signal $pid
  rc=0; wait $pid || rc=$?
  if [ $rc -ne 2 ]; then echo "run interrupted by SIG$signal exited with $rc, expected 2"; cat "$work/cut.log"; exit 1; fi
  grep -q "interrupted at step" "$work/cut.log" || { echo "no interruption message"; cat "$work/cut.log"; exit 1; }
  resume_set=()
fi
test -f "$work/cut/checkpoint.h5" || { echo "no checkpoint written"; exit 1; }
# the output as the interruption left it (the resume appends to it)
mkdir -p "$work/at_stop"
test -f "$work/cut/events.csv" || { echo "the interrupted run wrote no events.csv"; exit 1; }
cp "$work/cut/events.csv" "$work/at_stop/"
if [ -n "$stop_step" ]; then
  # a run stopped by the step limit finishes its output (a SIGINT leaves events.csv only)
  for f in summary.json statistics.csv; do
    test -f "$work/cut/$f" || { echo "the run stopped at step $stop_step wrote no $f"; exit 1; }
    cp "$work/cut/$f" "$work/at_stop/"
  done
  at=$(python3 "$json" "$work/at_stop/summary.json" steps) || exit 1
else
  # a run stopped by SIGINT writes no summary.json (the Brazilian scene); its message names the step
  at=$(sed -n 's/.*interrupted at step \([0-9][0-9]*\).*/\1/p' "$work/cut.log" | head -1)
  [ -n "$at" ] || { echo "no step in the interruption message"; cat "$work/cut.log"; exit 1; }
fi
if [ -z "$stop_step" ]; then
  # SIGINT: the run got past an event, and was interrupted before its end
  conditions+=("events>=1")
  full_steps=$(python3 "$json" "$work/full/summary.json" steps) || exit 1
  [ "$at" -lt "$full_steps" ] || { echo "interrupted at step $at, not before the full run's $full_steps steps"; exit 1; }
fi
if [ ${#conditions[@]} -gt 0 ]; then
  python3 "$here/resume_precondition.py" "$work/full" "$work/at_stop" "$at" "${conditions[@]}" ||
    { echo "the stop at step $at does not come after the events this test needs"; exit 1; }
fi
"$carneiro" --resume "$work/cut" --threads 1 "${resume_set[@]}" > "$work/resume.log"
# the resumed run says where it continued: the checkpoint's step, after the start
resumed=$(python3 "$json" "$work/cut/summary.json" resumed_from_step) || exit 1
[ "$resumed" -gt 0 ] || { echo "resumed_from_step = $resumed: the run restarted from the beginning"; exit 1; }
[ "$resumed" = "$at" ] || { echo "resumed from step $resumed, not $at (where the interrupted run stopped)"; exit 1; }
[ -z "$stop_step" ] || [ "$resumed" = "$stop_step" ] || { echo "resumed from step $resumed, not $stop_step"; exit 1; }
[ "$resumed" -lt "$(python3 "$json" "$work/full/summary.json" steps)" ] || { echo "resumed from step $resumed, not before the end"; exit 1; }
grep -q "resuming from step $resumed" "$work/resume.log" || { echo "the resumed run does not say its step"; exit 1; }
[ "$(python3 "$json" "$work/full/summary.json" resumed_from_step)" = 0 ] || { echo "a fresh run claims a resume"; exit 1; }
python3 "$json" --same "$work/full/summary.json" "$work/cut/summary.json" --ignore resumed_from_step ||
  { echo "summary.json differs"; exit 1; }
diff "$work/full/statistics.csv" "$work/cut/statistics.csv" > /dev/null || { echo "statistics.csv differs"; exit 1; }
diff "$work/full/events.csv" "$work/cut/events.csv" > /dev/null || { echo "events.csv differs"; exit 1; }
how="by SIG$signal"; [ -z "$stop_step" ] || how="by the step limit"
echo "interrupted $how at $(grep -o 'step [0-9]*' "$work/cut.log" | head -1), resumed: identical results"
# a checkpoint is refused by another scene (exit 1, a message naming the checkpoint)
other="direct tension"
if grep -qE '^[[:space:]]*set Scene[[:space:]]*=[[:space:]]*(uniaxial compression|direct tension)' "$prm"; then other=brazilian; fi
cp -r "$work/cut" "$work/other"
rc=0; "$carneiro" --resume "$work/other" --threads 1 --set "Scene=$other" > "$work/other.log" 2>&1 || rc=$?
if [ $rc -ne 1 ]; then echo "a $other resume of this checkpoint exited with $rc, expected 1"; cat "$work/other.log"; exit 1; fi
grep -q "written by another scene" "$work/other.log" || { echo "no message naming the other scene"; cat "$work/other.log"; exit 1; }
echo "Scene = $other refuses the checkpoint: $(tail -1 "$work/other.log")"
