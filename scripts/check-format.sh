#!/usr/bin/env bash
# Checks that every C++ file of the tree is formatted as .clang-format says (Debian's clang-format); fails
# with the list of files that differ. Fix one with: clang-format -i FILE.
set -euo pipefail
cd "$(dirname "$0")/.."
format=$(command -v clang-format || true)
if [ -z "$format" ]; then
  echo "check-format: clang-format is missing (scripts/install-deps.sh installs it)" >&2
  exit 1
fi

# The C++ files git tracks; in an export without git (scripts/check-fresh-machine.sh), those of the tree
# outside the build folders.
sources() {
  if command -v git >/dev/null && git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    git ls-files '*.cpp' '*.h'
  else
    find . -path './build*' -prune -o -type f \( -name '*.cpp' -o -name '*.h' \) -print | sed 's#^\./##' | sort
  fi
}

differ=()
while IFS= read -r f; do
  "$format" --style=file "$f" | cmp -s - "$f" || differ+=("$f")
done < <(sources)
if ((${#differ[@]})); then
  echo "check-format: these files differ from .clang-format (clang-format -i FILE fixes one):" >&2
  printf '  %s\n' "${differ[@]}" >&2
  exit 1
fi
echo "check-format: every C++ file is formatted"
