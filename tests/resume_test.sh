#!/usr/bin/env bash
# A run interrupted by SIGINT (or SIGTERM) and resumed with --resume gives the same
# summary.json numbers, statistics.csv and events.csv as an uninterrupted run,
# and the checkpoint is refused by another scene.  With STEP the first run is
# stopped by the step limit (Loading/Maximum steps = STEP, which writes a
# checkpoint too) instead of SIGINT: a chosen moment, e.g. after an event whose
# record must come back from the checkpoint.  With INT or TERM the run is
# stopped by that signal (default INT) during its loading stage.
# usage: resume_test.sh CARNEIRO PRM WORKDIR [STEP|INT|TERM]
set -euo pipefail
carneiro=$1 prm=$2 work=$3 stop_step=${4:-} signal=INT
case $stop_step in
  INT | TERM) signal=$stop_step stop_step= ;;
  '' | *[!0-9]*) [ -z "$stop_step" ] || { echo "usage: resume_test.sh CARNEIRO PRM WORKDIR [STEP|INT|TERM]"; exit 1; } ;;
esac
json=$(cd "$(dirname "$0")" && pwd)/json_value.py
rm -rf "$work" && mkdir -p "$work"
common=(--threads 1 --set "Output/Write VTU=false" --set "Output/Quiet=true" --set "Output/Plots=false" --set "Packing/Save to=")
"$carneiro" "$prm" --output "$work/full" "${common[@]}" > "$work/full.log"
if [ -n "$stop_step" ]; then
  "$carneiro" "$prm" --output "$work/cut" "${common[@]}" --set "Loading/Maximum steps=$stop_step" > "$work/cut.log" 2>&1 ||
    { echo "the run to step $stop_step failed"; cat "$work/cut.log"; exit 1; }
  [ "$(python3 "$json" "$work/cut/summary.json" steps)" = "$stop_step" ] || { echo "the run did not stop at step $stop_step"; exit 1; }
  echo "interrupted at step $stop_step (step limit)" >> "$work/cut.log"
  cp "$work/cut/summary.json" "$work/summary_at_step_$stop_step.json"
  grep -h damage_events "$work/summary_at_step_$stop_step.json" || true
  resume_set=(--set "Loading/Maximum steps=10000000") # the default (the scenes of this test set none)
else
  "$carneiro" "$prm" --output "$work/cut" "${common[@]}" > "$work/cut.log" 2>&1 &
  pid=$!
  # interrupt during the loading stage (after genesis: the checkpoint needs a loop state)
  for i in $(seq 1 200); do
    sleep 0.1
    if [ -s "$work/cut/events.csv" ] || [ $i -eq 200 ]; then break; fi
  done
  sleep 1
  kill -$signal $pid
  rc=0; wait $pid || rc=$?
  if [ $rc -ne 2 ]; then echo "run interrupted by SIG$signal exited with $rc, expected 2"; cat "$work/cut.log"; exit 1; fi
  grep -q "interrupted at step" "$work/cut.log" || { echo "no interruption message"; cat "$work/cut.log"; exit 1; }
  resume_set=()
fi
test -f "$work/cut/checkpoint.h5" || { echo "no checkpoint written"; exit 1; }
"$carneiro" --resume "$work/cut" --threads 1 "${resume_set[@]}" > "$work/resume.log"
# the resumed run says where it continued: the checkpoint's step, after the start
resumed=$(python3 "$json" "$work/cut/summary.json" resumed_from_step) || exit 1
[ "$resumed" -gt 0 ] || { echo "resumed_from_step = $resumed: the run restarted from the beginning"; exit 1; }
[ -z "$stop_step" ] || [ "$resumed" = "$stop_step" ] || { echo "resumed from step $resumed, not $stop_step"; exit 1; }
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
