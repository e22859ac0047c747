#!/usr/bin/env bash
# Screenshots of the desktop application on the bundled project, under a virtual X server (real
# OpenGL through Mesa, so the 3D view shows the coach): camber-gui --screenshots opens
# models/projects/quickstart.json, runs both maneuvers, an edit and its re-run (stale marking, the
# overlay), the sensitivity analysis and the project's studies, and saves a PNG of each main view.
#
#   bash tools/screenshots.sh [BUILD_DIR] [--fast]
#
# BUILD_DIR defaults to build/ (camber-gui in BUILD_DIR/gui/app/); the screenshots go to
# BUILD_DIR/screenshots/. --fast skips the sensitivity analysis and the studies (< 10 s).
# Needs xvfb-run and xauth (Debian: xvfb, xauth). Settings go to a temporary folder.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$here/build"
extra=()
for arg in "$@"; do
  case "$arg" in
    --fast) extra+=(--no-sensitivity --study none) ;;
    --full) extra+=(--study all) ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) build="$(cd "$arg" && pwd)" ;;
  esac
done
gui="$build/gui/app/camber-gui"
if [[ ! -x "$gui" ]]; then
  echo "screenshots.sh: $gui is not built (cmake --build $build --target camber-gui)" >&2
  exit 2
fi
command -v xvfb-run >/dev/null || { echo "screenshots.sh: xvfb-run is missing (apt-get install xvfb xauth)" >&2; exit 2; }
out="$build/screenshots"
rm -rf "$out"
mkdir -p "$out"
settings="$(mktemp -d)"
trap 'rm -rf "$settings"' EXIT
# A 24-bit screen larger than the window; Mesa's software GL (llvmpipe) behind GLX.
XDG_CONFIG_HOME="$settings" LIBGL_ALWAYS_SOFTWARE=1 QT_QPA_PLATFORM=xcb \
  timeout 600 xvfb-run -a -s "-screen 0 1920x1200x24 -nolisten tcp" \
  "$gui" --screenshots "$out" "${extra[@]}" "$here/models/projects/quickstart.json"
ls -1 "$out"/*.png
