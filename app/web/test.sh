#!/usr/bin/env bash
# The web build tested in a real browser: installs Debian's chromium and chromium-driver when
# missing, builds the site (app/web/build.sh), makes a share link of presets/lee-1991-box.ron
# with `airbag share`, serves the site on 127.0.0.1 and drives headless Chromium through
# chromedriver (app/web/browser_test.py). SCREENSHOT=path keeps the browser's screenshot.
set -euo pipefail
cd "$(dirname "$0")/../.."
target_dir=${CARGO_TARGET_DIR:-$PWD/target}
out=${AIRBAG_WEB_OUT:-$PWD/target/web}

if ! command -v chromium >/dev/null 2>&1 || ! command -v chromedriver >/dev/null 2>&1; then
    echo "== browser test: apt-get install chromium chromium-driver"
    export DEBIAN_FRONTEND=noninteractive
    apt-get install -y chromium chromium-driver >/dev/null \
        || { apt-get update >/dev/null && apt-get install -y chromium chromium-driver >/dev/null; }
fi
command -v python3 >/dev/null 2>&1 || apt-get install -y python3 >/dev/null

bash app/web/build.sh
cargo build -p airbag-cli --bin airbag
link_file=$(mktemp)
trap 'rm -f "$link_file"' EXIT
"$target_dir/debug/airbag" share presets/lee-1991-box.ron >"$link_file"
echo "== browser test: share link of presets/lee-1991-box.ron, $(wc -c <"$link_file") bytes"
python3 app/web/browser_test.py "$out" "$link_file" ${SCREENSHOT:+"$SCREENSHOT"}
