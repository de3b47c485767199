#!/usr/bin/env bash
# The window's tour keys, injected with xdotool under Xvfb: Space pauses and plays, Right jumps to
# the next stop, Left to the previous, Escape quits with status 0. The window prints one line per
# key. The keys are tapped (0.05 s, shorter than a frame here) once the tour says it plays, each
# once: a lost or doubled tap fails the test.
#   tests/window_keys.sh EXE LOG   (runs itself again inside xvfb-run with a third argument)
set -euo pipefail
exe=$1 log=$2
press() { xdotool keydown "$1"; sleep 0.05; xdotool keyup "$1"; }
if [[ ${3:-} == inside ]]; then
  "$exe" --width 640 --height 360 tour > "$log" 2>&1 &
  pid=$!
  # The tour's first line comes after its first frame is on screen (a key sent before the window
  # was mapped went to the root window: under load the first Space was lost once); keys from then
  # on are counted as they arrive (gl::Context::pressed), so each tap must act exactly once,
  # however slow the frames.
  for ((i = 0; i < 600; ++i)); do
    grep -q "playing the tour" "$log" && break
    sleep 0.1
  done
  # Each key waits for the line it prints (20 s at most), so the log's order is the keys' order.
  for key in space Right Right Left space; do
    lines=$(wc -l < "$log")
    press "$key"
    for ((i = 0; i < 200 && $(wc -l < "$log") == lines; ++i)); do sleep 0.1; done
    (( $(wc -l < "$log") > lines )) || { echo "no line after '$key'" >&2; break; }
  done
  press Escape
  wait "$pid"
  exit
fi
timeout 120 xvfb-run -a -s "-screen 0 640x480x24" bash "$0" "$exe" "$log" inside
want=("paused at" "to stop 'culling'" "to stop 'bloom'" "to stop 'culling'" "playing at")
# Exactly these lines, in this order, among the key lines: a lost tap misses one, a doubled one adds one.
got=()
while IFS= read -r line; do
  [[ $line == *"paused at"* || $line == *"playing at"* || $line == *"to stop '"* ]] && got+=("$line")
done < "$log"
ok=$(( ${#got[@]} == ${#want[@]} ))
for ((i = 0; ok && i < ${#want[@]}; ++i)); do [[ ${got[$i]} == *"${want[$i]}"* ]] || ok=0; done
if (( !ok )); then
  echo "expected the key lines: ${want[*]}; the window printed:"; cat "$log"; exit 1
fi
