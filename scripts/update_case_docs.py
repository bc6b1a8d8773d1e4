#!/usr/bin/python3
"""Rewrite the generated key tables of docs/case-format.md from the field lists.

usage: /usr/bin/python3 scripts/update_case_docs.py [LVSIM] [DOC]   (defaults: build/lvsim, docs/case-format.md)

`lvsim case-keys` prints every table between its marker lines
(<!-- case-keys ID: ... --> ... <!-- end case-keys -->); each such block of DOC is replaced by the
block of the same ID. A block in DOC that the program does not print, or a table the program prints
that DOC has no block for, is an error (exit 2): every key is documented, no table is stale.
tests/io/test_run_case.cpp (RunCase.DocsTablesAreGenerated) fails when DOC differs from the output.
"""
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BLOCK = re.compile(r"^<!-- case-keys (\S+): .*?-->\n.*?^<!-- end case-keys -->\n", re.M | re.S)


def blocks(text):
    return {m.group(1): m.group(0) for m in BLOCK.finditer(text)}


def main():
    lvsim = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "build" / "lvsim")
    doc = Path(sys.argv[2] if len(sys.argv) > 2 else ROOT / "docs" / "case-format.md")
    generated = blocks(subprocess.run([lvsim, "case-keys"], check=True, capture_output=True, text=True).stdout)
    text = doc.read_text()
    present = blocks(text)
    missing, stale = sorted(set(generated) - set(present)), sorted(set(present) - set(generated))
    if missing or stale:
        print(f"{doc}: tables without a marker block: {missing}; blocks of no table: {stale} "
                 "(add or remove the marker lines: lvsim case-keys prints them)", file=sys.stderr)
        sys.exit(2)
    new = BLOCK.sub(lambda m: generated[m.group(1)], text)
    if new != text:
        doc.write_text(new)
        print(f"{doc}: {sum(present[k] != generated[k] for k in present)} tables rewritten")
    else:
        print(f"{doc}: up to date")


if __name__ == "__main__":
    main()
