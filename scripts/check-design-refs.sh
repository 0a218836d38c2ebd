#!/usr/bin/env bash
# Check that the code's citations of the design document are valid:
#  - every `DESIGN §n` in a .rs file names a section heading `## §n …` of
#    docs/DESIGN.md (lists and ranges count too: `DESIGN §1, §6, §9`,
#    `DESIGN §3 and §7`, `DESIGN §4–§6`);
#  - no .rs file still cites the old team document as `SPEC §`.
# Prints file:line of every offending citation and exits 1 if there is one.
# Usage: scripts/check-design-refs.sh [REPO_ROOT]   (default: this script's repo)
# Needs only bash, find, grep and sed.
set -u

root="${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}"
design="$root/docs/DESIGN.md"
if [[ ! -f "$design" ]]; then
    echo "check-design-refs: $design not found (run from the repository or pass its root)" >&2
    exit 2
fi

# Section numbers that are headings: lines starting with `## §n`.
sections=" $(sed -n 's/^## §\([0-9][0-9]*\)[^0-9].*/\1/p; s/^## §\([0-9][0-9]*\)$/\1/p' "$design" | tr '\n' ' ')"
if [[ "$sections" == " " ]]; then
    echo "check-design-refs: $design has no '## §n' headings" >&2
    exit 2
fi

failed=0
rs_files() {
    find "$root" \( -name target -o -name .git \) -prune -o -type f -name '*.rs' -print0
}

# 1. `SPEC §` anywhere in a .rs file.
while IFS= read -r -d '' file; do
    while IFS= read -r hit; do
        [[ -z "$hit" ]] && continue
        echo "${file#"$root"/}:${hit%%:*}: cites 'SPEC §' (the old team document); cite 'DESIGN §n' of docs/DESIGN.md instead" >&2
        failed=1
    done < <(grep -n 'SPEC §' "$file" || true)
done < <(rs_files)

# 2. Every section a `DESIGN §…` citation names must be a heading.
while IFS= read -r -d '' file; do
    while IFS= read -r hit; do
        [[ -z "$hit" ]] && continue
        line="${hit%%:*}"
        text="${hit#*:}"
        # Each citation with what follows it: §a, §b and §c, §d–§e, §f-§g, §h/§i.
        while IFS= read -r cite; do
            [[ -z "$cite" ]] && continue
            # Expand ranges "a–b" / "a-b" into every number between.
            nums="$(printf '%s\n' "$cite" \
                | sed -E 's/DESIGN //; s/§//g; s/([0-9]+) *(–|-) *([0-9]+)/\1:\3/g; s/, */ /g; s/ and / /g; s#/# #g')"
            for n in $nums; do
                if [[ "$n" == *:* ]]; then
                    lo="${n%%:*}"
                    hi="${n##*:}"
                    range=""
                    for ((k = lo; k <= hi; k++)); do range+="$k "; done
                else
                    range="$n"
                fi
                for k in $range; do
                    if [[ "$sections" != *" $k "* ]]; then
                        echo "${file#"$root"/}:$line: cites DESIGN §$k, which is not a heading of docs/DESIGN.md" >&2
                        failed=1
                    fi
                done
            done
        done < <(printf '%s\n' "$text" \
            | grep -oE 'DESIGN §[0-9]+( *(, *| and |–|-|/) *§[0-9]+)*' || true)
    done < <(grep -n 'DESIGN §' "$file" || true)
done < <(rs_files)

if [[ $failed -ne 0 ]]; then
    echo "check-design-refs: failed; docs/DESIGN.md has the sections:${sections}" >&2
    exit 1
fi
echo "check-design-refs: every DESIGN § citation in the .rs files is a heading of docs/DESIGN.md"
