#!/bin/sh
# ESLint over the studio page's ES modules (CTest studio.page_lint):
#   sh tests/lint_studio_js.sh SOURCE_DIR WORK_DIR
# Installs the pinned ESLint (tools/eslint/package-lock.json) into WORK_DIR by `npm ci`, once per
# change of the lock file, and lints app/studio/web with tools/eslint/eslint.config.mjs. The
# config is copied beside node_modules: its imports resolve from where it lies.
set -eu
src=$1
work=$2
mkdir -p "$work"
work=$(cd "$work" && pwd)
cp "$src/tools/eslint/package.json" "$src/tools/eslint/package-lock.json" "$src/tools/eslint/eslint.config.mjs" "$work/"
if ! cmp -s "$work/package-lock.json" "$work/installed-lock.json"; then
  rm -f "$work/installed-lock.json"
  (cd "$work" && npm ci --no-audit --no-fund --loglevel=error) || {
    echo "lint_studio_js.sh: npm ci failed in $work (npm needs the registry, or its cache, once)" >&2
    exit 1
  }
  cp "$work/package-lock.json" "$work/installed-lock.json"
fi
cd "$src/app/studio/web"
exec "$work/node_modules/.bin/eslint" --config "$work/eslint.config.mjs" --max-warnings 0 .
