#!/usr/bin/env bash
# Builds the release workbench, runs it in a real window under Xvfb, takes a screenshot into
# assets/screenshot.png and checks that it is not blank.
#
# `screenshot.sh DESIGN OUT` opens the workbench on DESIGN instead (e.g.
# `app/scripts/screenshot.sh presets/tl-stream-drift.ron assets/landing.png`).
#
# Needs: xvfb, xdotool, imagemagick (apt-get install -y xvfb xdotool imagemagick).
# Uses a throw-away XDG config/data dir so no saved session changes what is shown.
set -euo pipefail
cd "$(dirname "$0")/../.."
target="${CARGO_TARGET_DIR:-target}"
cargo build --release -p airbag-workbench
bin="$target/release/airbag-workbench"
design="${1:-}"
out="${2:-assets/screenshot.png}"
[ -z "$design" ] || design="'$(realpath "$design")'"
mkdir -p assets
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
export XDG_DATA_HOME="$tmp/data" XDG_CONFIG_HOME="$tmp/config" HOME="$tmp"
export WINIT_UNIX_BACKEND=x11
unset WAYLAND_DISPLAY
xvfb-run -a -s "-screen 0 1440x900x24" sh -c "
  '$bin' $design & pid=\$!
  sleep 6
  w=\$(xdotool search --name 'Airbag Workbench' | head -1)
  [ -n \"\$w\" ] && xdotool windowfocus --sync \"\$w\" || true
  if [ -z \"$design\" ]; then
    # Pin the run as a baseline (Ctrl+B): its dashed curves and legend entry show.
    xdotool mousemove 700 400 key ctrl+b || true
    sleep 0.5
    # Move the time cursor into the stroke so the side view shows the bags compressed.
    xdotool mousemove 640 330 click 1 || true
  else
    # A given design: fold the bags (so the landing section shows), put the time cursor
    # near the largest pitch, and move the pointer off the plots.
    xdotool mousemove 41 192 click 1 || true
    sleep 0.5
    xdotool mousemove 578 300 click 1 || true
    sleep 0.3
    xdotool mousemove 1300 880 || true
  fi
  sleep 1
  import -window root '$tmp/shot.png'
  kill \$pid || true
"
cp "$tmp/shot.png" "$out"
sd="$(convert "$out" -format '%[fx:standard_deviation]' info:)"
echo "screenshot: $out, standard deviation $sd"
awk -v sd="$sd" 'BEGIN { exit !(sd > 0.02) }' || { echo "the screenshot looks blank" >&2; exit 1; }
