#!/usr/bin/env bash
# Writes Foxglove's published JSON schema of foxglove.SceneUpdate into $1, taken from the
# @foxglove/schemas package of the npm registry (needs npm and node). Exits non-zero when
# it cannot.
set -euo pipefail
dest="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
# bounded, so that a machine without the npm registry gives up within two minutes
timeout 120 npm pack --silent --fetch-retries 1 --fetch-timeout 30000 @foxglove/schemas@2 > /dev/null
tar xzf foxglove-schemas-*.tgz
node -e 'const j = require(process.argv[1]); process.stdout.write(JSON.stringify(j.SceneUpdate));' \
    "$work/package/dist/jsonschema/index.js" > "$work/SceneUpdate.json"
mv "$work/SceneUpdate.json" "$dest"
