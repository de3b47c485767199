#!/usr/bin/env bash
# The window's tour keys, injected with xdotool under Xvfb: Space pauses and plays, Right jumps to
# the next stop, Left to the previous, Escape quits with status 0. The window prints one line per
# key. Space is pressed until the tour says it paused (the window takes its keys from its first
# frame on, which follows the museum's load); then each key is tapped (0.05 s, shorter than a
# frame here: sticky keys keep the tap for the next read).
#   tests/window_keys.sh EXE LOG   (runs itself again inside xvfb-run with a third argument)
set -euo pipefail
exe=$1 log=$2
press() { xdotool keydown "$1"; sleep 0.05; xdotool keyup "$1"; sleep 0.6; }
if [[ ${3:-} == inside ]]; then
  "$exe" --width 640 --height 360 tour > "$log" 2>&1 &
  pid=$!
  xdotool search --sync --pid "$pid" > /dev/null
  for ((i = 0; i < 60; ++i)); do
    press space
    grep -q "paused at" "$log" && break
  done
  # Each key waits for the line it prints, so that a slow frame on a loaded machine cannot merge
  # two taps of the same key into one. Under ctest -j2 a tap was lost now and then (one run in
  # three; not understood: sticky keys should keep it), so a key without its line after 10 s is
  # pressed once more; no frame takes 10 s here, so this cannot act twice.
  for key in Right Right Left space; do
    lines=$(wc -l < "$log")
    for attempt in 1 2; do
      press "$key"
      for ((i = 0; i < 100 && $(wc -l < "$log") == lines; ++i)); do sleep 0.1; done
      (( $(wc -l < "$log") > lines )) && break
      echo "no line after '$key', pressing it again" >&2
    done
  done
  press Escape
  wait "$pid"
  exit
fi
timeout 120 xvfb-run -a -s "-screen 0 640x480x24" bash "$0" "$exe" "$log" inside
want=("paused at" "to stop 'culling'" "to stop 'bloom'" "to stop 'culling'" "playing at")
at=0
while IFS= read -r line; do
  [[ $at -lt ${#want[@]} && $line == *"${want[$at]}"* ]] && at=$((at + 1))
done < "$log"
if [[ $at -ne ${#want[@]} ]]; then
  echo "missing, in order: '${want[$at]}'; the window printed:"; cat "$log"; exit 1
fi
