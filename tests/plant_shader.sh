#!/usr/bin/env bash
# Plants one error in a copy of shaders/ and runs the GL tests against it (no rebuild: the
# shaders are read at run time from EDELWEISS_SHADERS). Prints the tests that fail; none means
# the suite has a hole.
#   tests/plant_shader.sh common/shadow.glsl 'lit / 9.0' 'lit / 8.0' [build/release]
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
file=$1 old=$2 new=$3 build=${4:-$top/build/release}
copy=$(mktemp -d)
trap 'rm -rf "$copy"' EXIT
cp -r "$top/shaders" "$copy/shaders"
python3 - "$copy/shaders/$file" "$old" "$new" <<'PY'
import sys
path, old, new = sys.argv[1:]
text = open(path).read()
if old not in text:
    sys.exit(f"{path}: '{old}' not found")
open(path, 'w').write(text.replace(old, new, 1))
PY
echo "$file: '$old' -> '$new'"
(cd "$build/tests" && EDELWEISS_SHADERS="$copy/shaders" ./gl_tests 2>&1 || true) | grep -E '^\[  FAILED  \] [A-Z]' | sed 's/ (.*//; s/, where.*//' | sort -u
