#!/usr/bin/env bash
# Builds the workbench for the browser into target/web/ (index.html, the .wasm and its JS
# glue), from a clean checkout: it installs what it needs (the wasm32 target, wasm-bindgen-cli
# at exactly the lock file's wasm-bindgen version, and Debian's binaryen for wasm-opt when apt
# is there). Serve the folder with any static server, e.g.
#     python3 -m http.server -d target/web 8080 --bind 127.0.0.1
# Environment: CARGO_TARGET_DIR (default target/), AIRBAG_WEB_OUT (default target/web),
# AIRBAG_WEB_PROFILE (release, default; or dev for a quick unoptimised build).
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
target_dir=${CARGO_TARGET_DIR:-$root/target}
out=${AIRBAG_WEB_OUT:-$root/target/web}
profile=${AIRBAG_WEB_PROFILE:-release}
started=$(date +%s)

say() { echo "== web build: $*"; }

# 1. The Rust target.
if command -v rustup >/dev/null 2>&1; then
    if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
        say "rustup target add wasm32-unknown-unknown"
        rustup target add wasm32-unknown-unknown
    fi
fi

# 2. wasm-bindgen-cli: its version must be the lock file's wasm-bindgen, exactly.
want=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
have=$(wasm-bindgen --version 2>/dev/null | awk '{ print $2 }' || true)
if [ "$have" != "$want" ]; then
    say "cargo install wasm-bindgen-cli --version $want (found: ${have:-none})"
    # --locked first, as the CLI's own lock file pins; without it if a pinned crate has gone
    # from the registry.
    cargo install wasm-bindgen-cli --version "$want" --locked \
        || cargo install wasm-bindgen-cli --version "$want"
fi

# 3. wasm-opt from Debian's binaryen (optional: the site works without it, only larger).
if ! command -v wasm-opt >/dev/null 2>&1 && command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; then
    say "apt-get install binaryen"
    (apt-get install -y binaryen >/dev/null 2>&1 \
        || { apt-get update >/dev/null 2>&1 && apt-get install -y binaryen >/dev/null 2>&1; }) || true
fi

# 4. The app crate for wasm32 (the same crate as the desktop app; main.rs starts eframe's
# WebRunner there).
say "cargo build -p airbag-workbench --target wasm32-unknown-unknown ($profile)"
cargo build --profile "$profile" -p airbag-workbench --bin airbag-workbench \
    --target wasm32-unknown-unknown
dir=$profile
[ "$profile" = dev ] && dir=debug
wasm="$target_dir/wasm32-unknown-unknown/$dir/airbag-workbench.wasm"

# 5. wasm-opt (size) on rustc's output, with the features rustc's wasm32 target emits by
# default. Before wasm-bindgen, not after: Debian's binaryen 108 breaks the glue's externref
# table when it runs on wasm-bindgen's output ("WebAssembly.Table.set(): Argument 1 is
# invalid for table" at start-up).
rm -rf "$out"
mkdir -p "$out"
before=$(stat -c %s "$wasm")
input=$wasm
if command -v wasm-opt >/dev/null 2>&1; then
    say "wasm-opt -O2 ($(wasm-opt --version))"
    if wasm-opt -O2 --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext \
        --enable-mutable-globals --enable-reference-types --enable-multivalue \
        "$wasm" -o "$out/opt.wasm"; then
        input="$out/opt.wasm"
    else
        say "wasm-opt failed: the site keeps the unoptimised .wasm"
    fi
else
    say "no wasm-opt: the site keeps the unoptimised .wasm"
fi
optimised=$(stat -c %s "$input")

# 6. The JS glue.
wasm-bindgen --target web --no-typescript --out-dir "$out" --out-name airbag-workbench "$input"
rm -f "$out/opt.wasm"
cp app/web/index.html "$out/index.html"
after=$(stat -c %s "$out/airbag-workbench_bg.wasm")
say "done in $(( $(date +%s) - started )) s: $out (wasm: $before bytes from rustc, $optimised after wasm-opt, $after served after wasm-bindgen)"
ls -l "$out"
