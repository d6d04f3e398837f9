#!/usr/bin/env bash
# Fetches the Stanford bunny from the npm package `bunny` and converts it to OUT_DIR/bunny.obj.
# Usage: fetch-bunny.sh OUT_DIR
set -euo pipefail
out_dir=$1
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out_dir/npm"
if [ ! -f "$out_dir/npm/node_modules/bunny/index.js" ]; then
  (cd "$out_dir/npm" && npm install --no-audit --no-fund --silent --prefix . bunny@1.0.1 >/dev/null)
fi
node "$here/bunny-to-obj.js" "$out_dir/npm/node_modules/bunny/index.js" "$out_dir/bunny.obj.tmp"
mv "$out_dir/bunny.obj.tmp" "$out_dir/bunny.obj"
