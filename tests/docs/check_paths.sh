#!/usr/bin/env bash
# docs.paths: the repository explains itself (docs/design.md decision 12).
# 1. Every repository path that README.md, CONTRIBUTING.md or a docs/*.md page names exists:
#    tokens that start with a top-level folder of the repository (src/, docs/, fixtures/, ...),
#    and the targets of relative Markdown links, resolved against the page's own folder.
#    Paths with placeholders (<case>, NN, ...) are skipped; globs must match something.
# 2. No tracked file refers to the parent folder's "shared" tree, which a clone does not have.
# Usage: check_paths.sh REPO_ROOT. Exit 0 when both hold, 1 with one line per problem.
set -uo pipefail
root=${1:?usage: check_paths.sh REPO_ROOT}
cd "$root" || { echo "check_paths.sh: cannot enter $root" >&2; exit 2; }

pages=(README.md CONTRIBUTING.md docs/*.md)
tops='src|glsl|docs|fixtures|tests|scripts|bench|\.ci'
status=0
problem() { echo "$1"; status=1; }

exists() {  # exists PATH: a file, a folder, or a glob that matches at least one of them
  local p=$1
  [[ -e $p ]] && return 0
  if [[ $p == *'*'* ]]; then
    compgen -G "$p" >/dev/null && return 0
  fi
  return 1
}

expand_braces() {  # a/b.{h,cpp} -> a/b.h a/b.cpp (one level)
  local p=$1
  if [[ $p =~ ^(.*)\{([^{}]*)\}(.*)$ ]]; then
    local pre=${BASH_REMATCH[1]} alts=${BASH_REMATCH[2]} post=${BASH_REMATCH[3]} a
    IFS=',' read -ra parts <<<"$alts"
    for a in "${parts[@]}"; do echo "$pre$a$post"; done
  else
    echo "$p"
  fi
}

for page in "${pages[@]}"; do
  [[ -f $page ]] || { problem "$page: page missing"; continue; }
  dir=$(dirname "$page")
  # Repository-rooted paths anywhere in the text (code spans, prose, command lines).
  while IFS=: read -r line token; do
    token=${token%%[.,;:)\`\'\"]}
    token=${token%%[.,;:)\`\'\"]}
    [[ $token =~ [\<\>]|NN|MM|nnn|\.\.\. ]] && continue
    while read -r p; do
      exists "$p" || problem "$page:$line: names $p, which does not exist"
    done < <(expand_braces "$token")
  done < <(grep -noE "(^|[^A-Za-z0-9_./-])($tops)/[A-Za-z0-9_.*{},/-]*" "$page" |
           sed -E "s/^([0-9]+):[^a-z.]*/\1:/")
  # Relative Markdown link targets: [text](target), resolved against the page's folder.
  while IFS=: read -r line target; do
    target=${target%%#*}
    [[ -z $target || $target =~ ^[a-z]+: ]] && continue
    exists "$dir/$target" || problem "$page:$line: links to $target, which does not exist"
  done < <(grep -noE '\]\([^)]+\)' "$page" | sed -E 's/^([0-9]+):\]\(/\1:/; s/\)$//')
done

# Tracked files only (a build folder may hold anything); without git, every file but build/.
needle='\.\./'"shared"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  hits=$(git grep -nE "$needle" -- . ':!tests/docs/check_paths.sh' || true)
else
  hits=$(grep -rnE "$needle" --exclude-dir=build --exclude-dir=.git \
    --exclude=check_paths.sh . || true)
fi
if [[ -n $hits ]]; then
  while IFS= read -r h; do problem "$h: refers to the parent folder's shared tree"; done <<<"$hits"
fi
exit $status
