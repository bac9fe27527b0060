#!/usr/bin/env bash
# Formatting check: Debian 12's clang-format (14) in dry-run mode
# (--dry-run --Werror) against .clang-format, over every tracked *.h, *.cpp
# and *.h.in file (git ls-files), or over the files given as arguments.
# Changes nothing. Lists the files that would change and exits 1 on any
# drift, 2 when clang-format is missing or fails, 0 when all is formatted.
#
#   bash scripts/check-format.sh            # the whole tree
#   bash scripts/check-format.sh FILE...    # just these
set -euo pipefail
cd "$(dirname "$0")/.."

fmt=""
for candidate in clang-format-14 clang-format; do
  if command -v "$candidate" >/dev/null 2>&1; then
    fmt=$candidate
    break
  fi
done
if [ -z "$fmt" ]; then
  echo "check-format: clang-format not found; install Debian's clang-format package" \
    "(bash scripts/install-deps.sh does)" >&2
  exit 2
fi
version=$("$fmt" --version)
# Other major versions format some constructs differently: the tree is
# formatted with 14, Debian 12's.
case "$version" in
  *" version 14."*) ;;
  *) echo "check-format: warning: $version is not clang-format 14 (Debian 12's);" \
    "its verdict may differ" >&2 ;;
esac

if [ $# -gt 0 ]; then
  files=("$@")
else
  mapfile -d '' files < <(git ls-files -z -- '*.h' '*.cpp' '*.h.in')
fi

summary="check-format: ${#files[@]} file(s) formatted as .clang-format says ($version)"
# One call for the whole list (quick); file by file only to name the culprits.
if "$fmt" --dry-run --Werror --style=file "${files[@]}" >/dev/null 2>&1; then
  echo "$summary"
  exit 0
fi
drifted=()
for f in "${files[@]}"; do
  # clang-format picks the language by extension; *.h.in is read as C++ too.
  if out=$("$fmt" --dry-run --Werror --style=file "$f" 2>&1); then
    continue
  fi
  if grep -q -- '-Wclang-format-violations' <<<"$out"; then
    drifted+=("$f")
  else
    echo "check-format: $fmt failed on $f:" >&2
    echo "$out" >&2
    exit 2
  fi
done

if [ ${#drifted[@]} -eq 0 ]; then  # the batch failed, no file alone does: say so
  echo "$summary"
  exit 0
fi
echo "check-format: ${#drifted[@]} of ${#files[@]} file(s) are not formatted as .clang-format says:"
printf '  %s\n' "${drifted[@]}"
echo "Fix them with:"
printf '  %s -i' "$fmt"
printf ' %q' "${drifted[@]}"
printf '\n'
exit 1
