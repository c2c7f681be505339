#!/usr/bin/env bash
# Refreshes the studio's charting library, uPlot, in app/studio/web/ from the npm registry at the
# pinned version below: its minified build, its stylesheet and its licence, committed as they come
# (the build embeds them; nothing is fetched at build time). To move to another version, change
# VERSION and INTEGRITY (`npm view uplot@X dist.integrity`), run this, and run ctest -R studio.
set -euo pipefail
VERSION=1.6.32
INTEGRITY=sha512-KIMVnG68zvu5XXUbC4LQEPnhwOxBuLyW1AHtpm6IKTXImkbLgkMy+jabjLgSLMasNuGGzQm/ep3tOkyTxpiQIw==
web="$(cd "$(dirname "$0")/../app/studio/web" && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
npm pack --silent "uplot@$VERSION" > /dev/null
tarball="uplot-$VERSION.tgz"
got="sha512-$(openssl dgst -sha512 -binary "$tarball" | base64 -w0)"
if [ "$got" != "$INTEGRITY" ]; then
  echo "vendor-uplot: $tarball: integrity $got, expected $INTEGRITY" >&2
  exit 1
fi
tar xzf "$tarball"
cp package/dist/uPlot.iife.min.js package/dist/uPlot.min.css "$web/"
cp package/LICENSE "$web/uPlot.LICENSE.txt"
echo "vendor-uplot: uPlot $VERSION in $web"
