#!/bin/sh
# Regenerates tests/reference/llvmpipe/rastermodes/ (llvmpipe through libOSMesa.so.8, Debian
# libosmesa6 22.3.6; needs its headers, libosmesa6-dev) from tools/rastermodes_ref.c.
set -e
root=$(cd "$(dirname "$0")/.." && pwd)
out="$root/tests/reference/llvmpipe/rastermodes"
bin=$(mktemp)
cc -O1 -o "$bin" "$root/tools/rastermodes_ref.c" -lOSMesa -lGL
mkdir -p "$out"
GALLIUM_DRIVER=llvmpipe LP_NUM_THREADS=1 "$bin" "$out"
rm -f "$bin"
