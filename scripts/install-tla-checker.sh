#!/usr/bin/env bash
# Install the pinned tla-checker (binary `tla`) into a per-user tool folder,
# skipping the build when that exact version is already there.
# Usage: scripts/install-tla-checker.sh   (prints the path of the binary)
set -euo pipefail
version="${TLA_CHECKER_VERSION:-0.24.11}"
root="${DEMIRCF_TOOLS:-${XDG_DATA_HOME:-$HOME/.local/share}/demircf/tla-checker-$version}"
bin="$root/bin/tla"
if [ -x "$bin" ] && "$bin" --version 2>/dev/null | grep -q "$version"; then
  echo "$bin"
  exit 0
fi
if ! command -v cargo >/dev/null 2>&1; then
  echo "error: cargo (Rust) is needed to build tla-checker $version; install Rust first" >&2
  exit 1
fi
echo "building tla-checker $version into $root (one time, a few minutes)..." >&2
cargo install tla-checker --version "$version" --locked --root "$root" >&2
echo "$bin"
