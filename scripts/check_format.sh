#!/usr/bin/env bash
# Fails (exit 1) when a tracked C++ file differs from what clang-format makes of it with the
# repository's .clang-format, naming each such file and its first differing lines; `make
# format` fixes them. Run by .ci/run (`make format-check`), so a formatting diff fails CI.
set -uo pipefail
cd "$(dirname "$0")/.."
if ! command -v clang-format >/dev/null; then
  echo "check_format: clang-format not installed (make deps installs it)" >&2
  exit 2
fi
bad=0
while IFS= read -r file; do
  if ! diff -q <(clang-format --style=file "$file") "$file" >/dev/null; then
    echo "check_format: $file is not clang-formatted:"
    diff <(clang-format --style=file "$file") "$file" | head -6 | sed 's/^/    /'
    bad=$((bad + 1))
  fi
done < <(git ls-files -- '*.cpp' '*.hpp' '*.h' 2>/dev/null || find core service tools tests -name '*.cpp' -o -name '*.hpp')
if [ "$bad" -gt 0 ]; then
  echo "check_format: $bad file(s) need \`make format\` ($(clang-format --version))"
  exit 1
fi
echo "check_format: every C++ file is clang-formatted ($(clang-format --version | head -1))"
