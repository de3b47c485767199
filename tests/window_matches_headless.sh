#!/usr/bin/env bash
# The windowed path (GLFW under Xvfb) renders the same frame as the headless one (EGL): after
# context creation there is one code path. Both run llvmpipe here, so the pixels are identical.
set -euo pipefail
exe=$1 dir=$2
rm -f "$dir/win.png" "$dir/headless.png"
"$exe" --headless --gl-debug --no-overlay --scene test-room --width 160 --height 90 frame --out "$dir/headless.png"
xvfb-run -a -s "-screen 0 640x480x24" "$exe" --gl-debug --no-overlay --scene test-room --width 160 --height 90 frame --frames 2 --out "$dir/win.png"
cmp "$dir/headless.png" "$dir/win.png"
