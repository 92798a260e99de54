#!/bin/sh
# `arbiter commonroad` on two short scenarios of ../shared/data (skips, exit 77, when absent):
#   jobs: --jobs 1 and --jobs 2 write the same results.json, timings left out;
#   shards: --shard 0/2 and 1/2, merged, print the table of one run (the timing line left out).
# usage: commonroad_batch.sh ARBITER DATA_DIR WORK_DIR jobs|shards
set -eu
arbiter=$1 data=$2 work=$3 mode=$4
a=$data/commonroad/FRA_Anglet-1_1_T-1.xml
b=$data/commonroad/USA_US101-3_3_T-1.xml
for f in "$a" "$b"; do
  [ -f "$f" ] || { echo "real data absent: $f"; exit 77; }
done
rm -rf "$work" && mkdir -p "$work"
untimed() { python3 -c 'import json,sys
d=json.load(open(sys.argv[1]))
for r in d["runs"]: r.pop("timing", None)
print(json.dumps(d, sort_keys=True, indent=1))' "$1"; }
status=0
"$arbiter" commonroad "$a" "$b" --out "$work/one" > "$work/one.txt" || status=$?
[ "$status" -le 1 ] || { echo "one run: exit $status"; cat "$work/one.txt"; exit 1; }
if [ "$mode" = jobs ]; then
  s2=0
  "$arbiter" commonroad "$a" "$b" --jobs 2 --out "$work/two" > "$work/two.txt" || s2=$?
  [ "$s2" = "$status" ] || { echo "exit $status with --jobs 1, $s2 with --jobs 2"; exit 1; }
  untimed "$work/one/results.json" > "$work/one.json"
  untimed "$work/two/results.json" > "$work/two.json"
  diff "$work/one.json" "$work/two.json"
  grep -q '"goal_reached": true' "$work/one.json"
  # Both folders hold each scenario's trace and solution.
  for d in one two; do
    for s in FRA_Anglet-1_1_T-1 USA_US101-3_3_T-1; do
      [ -s "$work/$d/$s/trace.jsonl" ] && [ -s "$work/$d/$s/solution.xml" ] || { echo "missing output in $d/$s"; exit 1; }
    done
  done
else
  "$arbiter" commonroad "$a" "$b" --shard 0/2 --out "$work/s0" > /dev/null || true
  "$arbiter" commonroad "$b" "$a" --shard 1/2 --out "$work/s1" > /dev/null || true
  # Each shard holds one of the two scenarios (every 2nd of the sorted list).
  grep -q FRA_Anglet "$work/s0/results.json" && ! grep -q USA_US101 "$work/s0/results.json"
  grep -q USA_US101 "$work/s1/results.json" && ! grep -q FRA_Anglet "$work/s1/results.json"
  sm=0
  "$arbiter" commonroad merge "$work/s1" "$work/s0" > "$work/merged.txt" || sm=$?
  [ "$sm" = "$status" ] || { echo "exit $status of one run, $sm of the merge"; exit 1; }
  grep -v '^computation per tick' "$work/one.txt" | grep -v '^wrote ' > "$work/one.table"
  grep -v '^computation per tick' "$work/merged.txt" > "$work/merged.table"
  diff "$work/one.table" "$work/merged.table"
  # A scenario in two shards is bad input.
  dup=0
  "$arbiter" commonroad merge "$work/s0" "$work/s0" > /dev/null 2>&1 || dup=$?
  [ "$dup" = 2 ] || { echo "merging a shard twice: exit $dup"; exit 1; }
fi
echo ok
